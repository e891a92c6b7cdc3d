// The engine behind the optimization-based controllers (ssa, bfm, sss,
// unified): per pair an energy E_i with the constraint
//   E_i_dot = L_f E_i + L_g E_i u <= xi_i,
// enforced for every pair whose gate is open, and u the exact minimiser of
// |u - u0|^2 under those half-spaces (and the box u_min <= u <= u_max when
// `bounded`). One description covers all four methods:
//   ssa: safety index, xi = -eta,         gated by E >= 0
//   bfm: either energy, xi = -gamma E,    never gated
//   sss: safety index, xi = -gamma E,     gated by E >= 0 (or not: BIS)
// The point projected is u0 itself (the paper); `reference_scale` s != 1
// projects s u0 instead, which reproduces BIS v1.0's barrier QP: it
// minimises (1/2) u^T u - 2 u0^T u, i.e. |u - 2 u0|^2 (s = 2).
// `metric` replaces |u - u0|^2 by (u - u0)^T Q (u - u0): a diagonal Q given
// per control channel, or the weight the robot model declares, regularised
// to Q = W + eps max(diag W) I (a redundant arm's J_ee^T J_ee is singular
// along its null space). Q != I is what gives the unified framework a
// nonzero beta; the identity keeps the Euclidean path untouched.
#ifndef BIS_CONTROLLERS_COMMON_ENERGY_PROJECTION_HPP_
#define BIS_CONTROLLERS_COMMON_ENERGY_PROJECTION_HPP_

#include <algorithm>
#include <string>

#include "bis/energy.hpp"
#include "bis/plugin.hpp"
#include "bis/qp.hpp"
#include "controllers/common/input_checks.hpp"

namespace bis::controllers {

/// How the slack xi of each constraint is chosen.
enum class SlackRule {
  kConstant,      ///< xi = -eta
  kProportional,  ///< xi = -gamma * E
};

/// What an infeasible problem returns (always with
/// solver_status = BIS_SOLVER_INFEASIBLE).
enum class Fallback {
  /// The best feasible relaxation, clipped to the box when `bounded`:
  /// the projection onto all enforced half-spaces without the box if that
  /// exists, else onto the critical pair's half-space alone, else u0.
  kClippedProjection,
  /// u0 unchanged.
  kReference,
};

/// The choices string of the `fallback` parameter, in enum order.
inline constexpr const char* kFallbackChoices = "clipped_projection|reference";

/// The metric of the projection: which Q the objective
/// (u - u0)^T Q (u - u0) uses.
enum class Metric {
  kIdentity,  ///< Q = I (the paper's five methods)
  kDiagonal,  ///< Q = diag(weights), one weight per control channel
  kModel,     ///< Q = W + eps max(diag W) I, W the model's control metric;
              ///< Q = I where the model declares none
};

/// The choices string of the `metric` parameter, in enum order.
inline constexpr const char* kMetricChoices = "identity|diagonal|model";

/// Most control channels a diagonal metric has weights for.
inline constexpr int kMaxMetricWeights = 8;

struct ProjectionSettings {
  EnergyKind energy = EnergyKind::kSafetyIndex;
  double d_min = 2.0;
  double gain = 1.0;  ///< k for the safety index, t for the zeroing barrier
  SlackRule slack_rule = SlackRule::kConstant;
  double eta = 0.0;
  double gamma = 0.0;
  bool gate = true;           ///< enforce a pair's constraint only if E >= 0
  double margin_rate = 0.0;   ///< E += margin_rate * dt before gate and xi
  double slack_offset = 0.0;  ///< xi += slack_offset (BIS's SSA bound)
  bool bounded = false;       ///< include the box u_min <= u <= u_max
  Fallback fallback = Fallback::kClippedProjection;
  /// The point projected is reference_scale * u0 (1: the paper's
  /// projection of u0; 2: BIS v1.0's barrier QP). kReference still returns
  /// u0 itself, and the diagnostics keep describing u against u0: with
  /// s != 1 even an inactive constraint gives u = s u0 != u0, reported as
  /// intervened, and the decomposition's beta is (s - 1) |u0^e|, not 0.
  double reference_scale = 1.0;
  Metric metric = Metric::kIdentity;
  double weights[kMaxMetricWeights] = {1, 1, 1, 1, 1, 1, 1, 1};  ///< diagonal
  double metric_eps = 1e-3;  ///< model: relative regularisation
};

namespace projection_steps {

inline VecN clip(const VecN& u, const ControlInput& in) {
  return u.cwiseMax(in.u_min).cwiseMin(in.u_max);
}

// The metric of `settings` for this input in *q; false when it is the
// identity (no metric, or the model declares none), so that the Euclidean
// path runs unchanged.
inline bool metric_of(const ProjectionSettings& settings,
                      const ControlInput& in, QpSquare* q) {
  const int nu = in.control_dim();
  switch (settings.metric) {
    case Metric::kIdentity:
      return false;
    case Metric::kDiagonal:
      if (nu > kMaxMetricWeights)
        throw Error(BIS_STATUS_INVALID_ARGUMENT,
                    "metric diagonal: weights for at most " +
                        std::to_string(kMaxMetricWeights) +
                        " control channels, the model has " +
                        std::to_string(nu));
      *q = QpSquare::Zero(nu, nu);
      for (int j = 0; j < nu; ++j) (*q)(j, j) = settings.weights[j];
      return true;
    case Metric::kModel: {
      if (!in.has_metric()) return false;
      *q = in.metric();
      if (!q->allFinite())
        throw Error(BIS_STATUS_NUMERICAL_FAILURE,
                    "the model's control metric is not finite");
      // Symmetrise (the model's matrix may differ from its transpose by
      // rounding) and regularise relative to its scale, so eps is unitless.
      // (eval: q's transpose must not be read while q is being written.)
      *q = (0.5 * (*q + q->transpose())).eval();
      const double scale = q->diagonal().cwiseAbs().maxCoeff();
      q->diagonal().array() += settings.metric_eps * (scale > 0 ? scale : 1.0);
      return true;
    }
  }
  return false;
}

// The projection of `target` in metric q (null: Euclidean) onto the rows,
// within the box when `bounded`.
template <class Rows, class Rhs>
QpSolution project(const VecN& target, const QpSquare* q, const Rows& rows,
                   const Rhs& rhs, bool bounded, const ControlInput& in) {
  const VecN none(0);
  if (q != nullptr) {
    if (!bounded && rows.rows() == 1) {
      const VecN normal = rows.row(0).transpose();
      return project_halfspace_weighted(target, *q, normal, rhs[0]);
    }
    return bounded ? solve_weighted_projection_qp(target, *q, rows, rhs,
                                                  in.u_min, in.u_max)
                   : solve_weighted_projection_qp(target, *q, rows, rhs, none,
                                                  none);
  }
  if (!bounded && rows.rows() == 1) {
    const VecN normal = rows.row(0).transpose();  // contiguous: no copy in Ref
    return project_halfspace(target, normal, rhs[0]);
  }
  return bounded ? solve_projection_qp(target, rows, rhs, in.u_min, in.u_max)
                 : solve_projection_qp(target, rows, rhs);
}

}  // namespace projection_steps

/// Computes the safe control of `settings` and fills every diagnostic of
/// `out`: the critical pair is the one with the largest (margined) energy;
/// active_constraints counts the pairs whose constraint is enforced;
/// intervened is 1 iff u differs from u0.
inline void compute_projection_control(const ProjectionSettings& settings,
                                       const ControlInput& in,
                                       ControlOutput& out) {
  check_input(in, settings.bounded);
  const int pairs = in.pair_count();
  if (pairs > kMaxQpConstraints)
    throw Error(BIS_STATUS_INVALID_ARGUMENT, "too many obstacle pairs");
  const int nu = in.control_dim();
  QpMatrix a(pairs, nu);
  QpVec b(pairs);
  int enforced = 0;
  int critical = -1;
  double critical_value = 0.0;
  double critical_xi = 0.0;
  QpVec::Index critical_row = -1;
  for (int i = 0; i < pairs; ++i) {
    const EnergyTerms e =
        energy(settings.energy, in, i, settings.d_min, settings.gain);
    const double value = e.value + settings.margin_rate * in.dt();
    const double xi = (settings.slack_rule == SlackRule::kConstant
                           ? -settings.eta
                           : -settings.gamma * value) +
                      settings.slack_offset;
    const bool on = !settings.gate || value >= 0.0;
    if (critical < 0 || value > critical_value) {
      critical = i;
      critical_value = value;
      critical_xi = xi;
      critical_row = on ? enforced : -1;
      out.lg_phi = e.lg;
      out.set_lf_phi(e.lf);
    }
    if (on) {
      a.row(enforced) = e.lg.transpose();
      b[enforced] = xi - e.lf;
      ++enforced;
    }
  }
  out.set_critical_pair(critical);
  out.set_phi(critical_value);
  out.set_slack(critical_xi);
  out.set_active_constraints(enforced);
  // The point to project: u0 (the paper) or BIS's scaled reference. Exactly
  // u0 when the scale is 1, so the default path is unchanged bit for bit.
  const VecN target = settings.reference_scale == 1.0
                          ? VecN(in.u0)
                          : VecN(settings.reference_scale * in.u0);
  if (enforced == 0 && !settings.bounded) {  // solver not run
    out.u = target;
    out.set_intervened((out.u.array() != in.u0.array()).any());
    return;
  }

  const auto rows = a.topRows(enforced);
  const auto rhs = b.head(enforced);
  QpSquare metric;
  const QpSquare* q =
      projection_steps::metric_of(settings, in, &metric) ? &metric : nullptr;
  const QpSolution sol =
      projection_steps::project(target, q, rows, rhs, settings.bounded, in);
  if (sol.status == QpStatus::kOptimal) {
    out.set_solver_status(SolverStatus::kOptimal);
    out.u = sol.u;
  } else if (sol.status == QpStatus::kInfeasible) {
    out.set_solver_status(SolverStatus::kInfeasible);
    if (settings.fallback == Fallback::kReference) {
      out.u = in.u0;
    } else {
      // Relax the box first, then keep only the critical pair.
      QpSolution relaxed =
          q != nullptr ? solve_weighted_projection_qp(target, *q, rows, rhs)
                       : solve_projection_qp(target, rows, rhs);
      if (relaxed.status != QpStatus::kOptimal && critical_row >= 0) {
        relaxed = projection_steps::project(
            target, q, rows.middleRows(critical_row, 1),
            rhs.segment(critical_row, 1), false, in);
      }
      VecN u = relaxed.status == QpStatus::kOptimal ? relaxed.u : VecN(in.u0);
      out.u = settings.bounded ? projection_steps::clip(u, in) : u;
    }
  } else if (sol.status == QpStatus::kInvalid && q != nullptr) {
    throw Error(BIS_STATUS_NUMERICAL_FAILURE,
                "the control metric is not positive definite");
  } else {
    throw Error(BIS_STATUS_NUMERICAL_FAILURE, "projection QP did not converge");
  }
  out.set_intervened((out.u.array() != in.u0.array()).any());
}

}  // namespace bis::controllers

#endif  // BIS_CONTROLLERS_COMMON_ENERGY_PROJECTION_HPP_
