/// \file
/// Energy functions of one robot-obstacle pair and their Lie derivatives.
///
/// Two energies are provided, both "safe when <= 0":
///   - the Liu-Tomizuka safety index  phi = d_min^2 - d^2 - k d_dot,
///   - the zeroing barrier (used as an energy)  h = d_min - d - t d_dot,
///
/// where d = |p|, d_dot = p . v_rel / d, p = c_r - c_o, v_rel = c_r_dot -
/// c_o_dot. Both have the form E = c - A(d) - w d_dot with A(d) = d^2 or d,
/// so one kernel computes them:
/// \code{.unparsed}
///   dE/dc_r     = -A'(d) p / d - w (v_rel / d - (p . v_rel) p / d^3)
///   dE/dc_r_dot = -w p / d
///   dE/dc_o = -dE/dc_r,  dE/dc_o_dot = -dE/dc_r_dot.
/// \endcode
/// Through the pair's Jacobian J = d[c_r; c_r_dot]/dx (6 x n_x):
/// \code{.unparsed}
///   grad_x = J^T grad_c,   L_g E = grad_x^T g  (n_u),
///   L_f E  = grad_x . f + obstacle term,
///   obstacle term = dE/dc_o . c_o_dot + dE/dc_o_dot . c_o_ddot,
/// \endcode
/// so that dE/dt = L_f E + L_g E u along x_dot = f + g u while the obstacle
/// moves with the pair's velocity and acceleration.
///
/// d and d_dot are recomputed from the pair's points and velocities (the
/// pair's distance fields are not read) so that value and gradient always
/// agree. At d == 0 the direction p / d is undefined: the terms that carry it
/// are taken as zero (the value stays exact).
///
/// Everything is fixed-capacity (bis::VecN): no heap allocation.
#ifndef BIS_ENERGY_HPP_
#define BIS_ENERGY_HPP_

#include <Eigen/Core>

#include "bis/plugin.hpp"

namespace bis {

/// One energy function evaluated at one pair.
struct EnergyTerms {
  double value = 0;                    ///< phi (or h)
  double distance = 0;                 ///< d = |c_r - c_o| (m)
  double distance_rate = 0;            ///< d_dot (m/s; 0 when d = 0)
  Eigen::Matrix<double, 6, 1> grad_c;  ///< dE/d[c_r; c_r_dot]
  VecN grad_x;                         ///< J^T grad_c (n_x)
  double obstacle_term = 0;  ///< dE/dc_o . c_o_dot + dE/dc_o_dot . c_o_ddot
  double lf = 0;             ///< L_f E = grad_x . f + obstacle_term
  VecN lg;                   ///< L_g E = g^T grad_x (n_u)
  /// dE/dt under control u: L_f E + L_g E u.
  double rate(const Eigen::Ref<const Eigen::VectorXd>& u) const {
    return lf + lg.dot(u);
  }
};

/// Which energy a controller uses.
enum class EnergyKind {
  kSafetyIndex,    ///< phi = d_min^2 - d^2 - k d_dot (safety_index)
  kZeroingBarrier  ///< h = d_min - d - t d_dot (zeroing_barrier)
};

namespace detail {

// E = c - A(d) - w d_dot, with dA/dd = a_prime(d).
template <class APrime>
EnergyTerms energy_kernel(const ObstaclePair& op, double constant,
                          double (*a_of_d)(double), APrime a_prime, double w,
                          const Eigen::Ref<const Eigen::VectorXd>& f,
                          const Eigen::Ref<const Eigen::MatrixXd>& g) {
  const int nx = static_cast<int>(f.size());
  if (nx < 1 || nx > kMaxDim || g.rows() != nx || g.cols() > kMaxDim ||
      g.cols() < 1)
    throw Error(BIS_STATUS_INVALID_ARGUMENT, "energy: bad dimensions");
  if (!op.has_jacobian())
    throw Error(BIS_STATUS_INVALID_ARGUMENT, "energy: pair without jacobian");
  const Vec3 p = op.robot_point() - op.obstacle_point();
  const Vec3 v = op.robot_point_velocity() - op.obstacle_point_velocity();
  const double d = p.norm();
  EnergyTerms e;
  e.distance = d;
  Vec3 dd_dcr = Vec3::Zero(), ddot_dcr = Vec3::Zero();
  if (d > 0.0) {
    e.distance_rate = p.dot(v) / d;
    dd_dcr = p / d;
    ddot_dcr = v / d - p.dot(v) * p / (d * d * d);
  }
  e.value = constant - a_of_d(d) - w * e.distance_rate;
  const Vec3 de_dcr = -a_prime(d) * dd_dcr - w * ddot_dcr;
  const Vec3 de_dcrdot = -w * dd_dcr;  // dd_dot/dc_r_dot = p / d
  e.grad_c << de_dcr, de_dcrdot;
  e.obstacle_term = -de_dcr.dot(op.obstacle_point_velocity()) -
                    de_dcrdot.dot(op.obstacle_point_acceleration());
  const ConstMatMap jac = op.jacobian();
  e.grad_x.resize(nx);
  e.grad_x.noalias() = jac.transpose() * e.grad_c;
  e.lf = e.grad_x.dot(f) + e.obstacle_term;
  e.lg.resize(g.cols());
  e.lg.noalias() = g.transpose() * e.grad_x;
  return e;
}

}  // namespace detail

/// The Liu-Tomizuka safety index phi = d_min^2 - d^2 - k d_dot of one pair,
/// with its gradients and Lie derivatives for x_dot = f + g u (f: n_x, g:
/// n_x x n_u; the pair's jacobian must be 6 x n_x). Throws Error
/// (BIS_STATUS_INVALID_ARGUMENT) unless 1 <= n_x, n_u <= kMaxDim and g has
/// n_x rows.
inline EnergyTerms safety_index(const bis_obstacle_pair& pair, double d_min,
                                double k,
                                const Eigen::Ref<const Eigen::VectorXd>& f,
                                const Eigen::Ref<const Eigen::MatrixXd>& g) {
  return detail::energy_kernel(
      ObstaclePair(pair, static_cast<int>(f.size())), d_min * d_min,
      +[](double d) { return d * d; }, [](double d) { return 2.0 * d; }, k, f,
      g);
}

/// The zeroing barrier h = d_min - d - t d_dot of one pair (as an energy:
/// safe when <= 0), with its gradients and Lie derivatives; arguments and
/// errors as for safety_index.
inline EnergyTerms zeroing_barrier(const bis_obstacle_pair& pair, double d_min,
                                   double t,
                                   const Eigen::Ref<const Eigen::VectorXd>& f,
                                   const Eigen::Ref<const Eigen::MatrixXd>& g) {
  return detail::energy_kernel(
      ObstaclePair(pair, static_cast<int>(f.size())), d_min,
      +[](double d) { return d; }, [](double) { return 1.0; }, t, f, g);
}

/// safety_index (gain = k) or zeroing_barrier (gain = t).
inline EnergyTerms energy(EnergyKind kind, const bis_obstacle_pair& pair,
                          double d_min, double gain,
                          const Eigen::Ref<const Eigen::VectorXd>& f,
                          const Eigen::Ref<const Eigen::MatrixXd>& g) {
  return kind == EnergyKind::kSafetyIndex
             ? safety_index(pair, d_min, gain, f, g)
             : zeroing_barrier(pair, d_min, gain, f, g);
}

/// safety_index of pair i of a controller input.
inline EnergyTerms safety_index(const ControlInput& in, int i, double d_min,
                                double k) {
  return detail::energy_kernel(
      in.pair(i), d_min * d_min, +[](double d) { return d * d; },
      [](double d) { return 2.0 * d; }, k, in.f, in.g);
}

/// zeroing_barrier of pair i of a controller input.
inline EnergyTerms zeroing_barrier(const ControlInput& in, int i, double d_min,
                                   double t) {
  return detail::energy_kernel(
      in.pair(i), d_min, +[](double d) { return d; },
      [](double) { return 1.0; }, t, in.f, in.g);
}

/// energy of pair i of a controller input.
inline EnergyTerms energy(EnergyKind kind, const ControlInput& in, int i,
                          double d_min, double gain) {
  return kind == EnergyKind::kSafetyIndex ? safety_index(in, i, d_min, gain)
                                          : zeroing_barrier(in, i, d_min, gain);
}

/// Reports e, the energy of pair `pair`, as out's critical pair: phi, L_f
/// phi, L_g phi and the slack xi of phi_dot <= xi.
inline void report_energy(ControlOutput& out, int pair, const EnergyTerms& e,
                          double slack = 0.0) {
  out.set_energy(pair, e.value, e.lf, e.lg, slack);
}

}  // namespace bis

#endif  // BIS_ENERGY_HPP_
