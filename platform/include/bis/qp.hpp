/// \file
/// Exact solvers for the projection problems of the optimization-based safe
/// controllers:
/// \code{.unparsed}
///   minimize |u - u0|^2  subject to  a_i . u <= b_i  (i = 1..m)
///                        and optionally u_min <= u <= u_max.
/// \endcode
///
/// - project_halfspace: the closed form for m = 1 without bounds.
/// - solve_projection_qp: the Goldfarb-Idnani dual active-set method, exact
///   in finitely many steps, with or without box bounds; it reports
///   infeasibility (with a Farkas-type argument: a violated constraint that
///   no nonnegative combination of the active ones can repair).
/// - solve_weighted_projection_qp: the same problem in the metric of a
///   symmetric positive definite Q, minimize (u - u0)^T Q (u - u0): the same
///   dual method started from J = L^{-T} (Q = L L^T) instead of the
///   identity, which is Goldfarb and Idnani's general form; the box stays a
///   box. project_halfspace_weighted is its closed form for m = 1.
/// - kkt_residuals: the four KKT residuals of a solution and its
///   multipliers, so that tests and users can certify any result
///   independently (weighted_kkt_residuals for the weighted problem).
///
/// Why hand-written: Debian 12 packages no C/C++ QP solver of this kind
/// (`apt-cache search quadprog` finds only the R package, qpOASES is absent),
/// and the problems here are tiny and dense (n_u <= kMaxDim), solved every
/// frame. With the identity Hessian the dual method needs no factorisation of
/// H, its first iterate is u0 itself (so a feasible u0 is returned bit for
/// bit), and all storage is fixed-capacity: no heap allocation per call.
///
/// Capacity: n_u <= bis::kMaxDim and m <= kMaxQpConstraints general
/// half-spaces, plus up to 2 n_u finite box bounds.
#ifndef BIS_QP_HPP_
#define BIS_QP_HPP_

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>

#include "bis/plugin.hpp"

namespace bis {

/// Most general half-spaces a_i . u <= b_i one problem may hold.
inline constexpr int kMaxQpConstraints = static_cast<int>(BIS_MAX_CONSTRAINTS);

/// An n x n matrix with n <= kMaxDim (fixed capacity): the metric Q.
using QpSquare =
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxDim, kMaxDim>;
/// A vector with one entry per general half-space (fixed capacity).
using QpVec = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxQpConstraints, 1>;
/// The m x n matrix whose row i is a_i (fixed capacity).
using QpMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0,
                               kMaxQpConstraints, kMaxDim>;

/// The outcome of a projection.
enum class QpStatus {
  kOptimal,         ///< u is the unique minimiser.
  kInfeasible,      ///< no u satisfies all constraints; u is u0.
  kIterationLimit,  ///< numerical trouble (should not happen); u is the last
                    ///< iterate.
  kInvalid,         ///< dimensions beyond capacity or inconsistent, or a metric
                    ///< that is not positive definite; u is u0 or empty.
};

/// A solution with its Lagrange multipliers (all >= 0 when optimal):
/// u - u0 + sum_i multipliers_i a_i - lower_multipliers + upper_multipliers
/// = 0. Box multipliers are 0 (and sized 0) when no bounds were given.
struct QpSolution {
  QpStatus status = QpStatus::kInvalid;  ///< read it before anything else
  VecN u;                                ///< the control, n entries
  QpVec multipliers;       ///< one per general half-space (m entries)
  VecN lower_multipliers;  ///< one per bound u_min <= u (n entries, or none)
  VecN upper_multipliers;  ///< one per bound u <= u_max (n entries, or none)
  int active_count = 0;    ///< constraints (general and box) in the final
                           ///< active set
  int iterations = 0;      ///< dual active-set steps (0 for closed forms)
};

/// Projects u0 onto one half-space, in closed form. For a . u <= b:
/// u = u0 - max(0, a . u0 - b) / |a|^2 a, multiplier max(0, a . u0 - b)/|a|^2.
/// With a == 0 the constraint reads 0 <= b: u0 when b >= 0, else infeasible.
/// kInvalid (u empty) when u0 is empty or has more than kMaxDim entries, or
/// a has another size.
inline QpSolution project_halfspace(const Eigen::Ref<const Eigen::VectorXd>& u0,
                                    const Eigen::Ref<const Eigen::VectorXd>& a,
                                    double b) {
  QpSolution s;
  if (u0.size() < 1 || u0.size() > kMaxDim || a.size() != u0.size()) {
    s.status = QpStatus::kInvalid;
    return s;
  }
  s.u = u0;
  s.multipliers = QpVec::Zero(1);
  const double norm2 = a.squaredNorm();
  const double violation = a.dot(u0) - b;
  if (norm2 == 0.0) {
    s.status = b >= 0.0 ? QpStatus::kOptimal : QpStatus::kInfeasible;
    return s;
  }
  s.status = QpStatus::kOptimal;
  if (violation > 0.0) {
    const double lambda = violation / norm2;
    s.u -= lambda * a;
    s.multipliers[0] = lambda;
    s.active_count = 1;
  }
  return s;
}

namespace detail {

// The problem in Goldfarb-Idnani's form: n_i . x >= c_i, with n_i = -a_i,
// c_i = -b_i for half-spaces, +e_j / u_min_j and -e_j / -u_max_j for bounds.
struct GiProblem {
  static constexpr int kCapacity = kMaxQpConstraints + 2 * kMaxDim;
  Eigen::Matrix<double, kCapacity, kMaxDim> normals;
  Eigen::Matrix<double, kCapacity, 1> rhs;
  int count = 0;
};

// Applies the Givens rotation (c, s) to columns i, j of m (first `rows`
// rows); the callers choose c and s to map an entry pair (x, y) to
// (hypot, 0).
template <class M>
void rotate_columns(M& m, int i, int j, double c, double s, int rows) {
  for (int r = 0; r < rows; ++r) {
    const double a = m(r, i), b = m(r, j);
    m(r, i) = c * a + s * b;
    m(r, j) = -s * a + c * b;
  }
}

}  // namespace detail

namespace detail {

// The dual active-set method for min (u - u0)^T Q (u - u0) subject to the
// half-spaces and the box. `l_inv_t` is L^{-T} for Q = L L^T, or null for
// Q = I (then J starts as the identity and every operation is the one of
// the Euclidean solver, so its results stay bit for bit what they were).
inline QpSolution solve_gi(const Eigen::Ref<const Eigen::VectorXd>& u0,
                           const QpSquare* l_inv_t,
                           const Eigen::Ref<const Eigen::MatrixXd>& a,
                           const Eigen::Ref<const Eigen::VectorXd>& b,
                           const Eigen::Ref<const Eigen::VectorXd>& u_min,
                           const Eigen::Ref<const Eigen::VectorXd>& u_max) {
  QpSolution s;
  const int n = static_cast<int>(u0.size());
  const int m = static_cast<int>(a.rows());
  const bool bounded = u_min.size() > 0 || u_max.size() > 0;
  if (n < 1 || n > kMaxDim || m > kMaxQpConstraints || a.cols() != n ||
      b.size() != m || (bounded && (u_min.size() != n || u_max.size() != n))) {
    // u stays empty when u0 does not fit: VecN holds at most kMaxDim.
    if (n <= kMaxDim) s.u = u0;
    s.status = QpStatus::kInvalid;
    return s;
  }
  s.u = u0;
  s.multipliers = QpVec::Zero(m);
  s.lower_multipliers = VecN::Zero(bounded ? n : 0);
  s.upper_multipliers = VecN::Zero(bounded ? n : 0);

  // Collect the constraints; origin[k] >= 0 is a half-space index, -1 - j a
  // lower bound on u_j, -1 - kMaxDim - j an upper bound.
  detail::GiProblem p;
  int origin[detail::GiProblem::kCapacity];
  auto add = [&](const auto& normal, double rhs, int from) {
    p.normals.row(p.count).head(n) = normal;
    p.rhs[p.count] = rhs;
    origin[p.count] = from;
    ++p.count;
  };
  for (int i = 0; i < m; ++i) add(-a.row(i), -b[i], i);
  if (bounded) {
    for (int j = 0; j < n; ++j) {
      if (u_min[j] > u_max[j]) {
        s.status = QpStatus::kInfeasible;
        return s;
      }
      VecN e = VecN::Zero(n);
      e[j] = 1.0;
      if (std::isfinite(u_min[j])) add(e.transpose(), u_min[j], -1 - j);
      if (std::isfinite(u_max[j]))
        add(-e.transpose(), -u_max[j], -1 - kMaxDim - j);
    }
  }
  // A zero normal is either always or never satisfied.
  for (int i = 0; i < p.count; ++i) {
    if (p.normals.row(i).head(n).squaredNorm() == 0.0 && p.rhs[i] > 0.0) {
      s.status = QpStatus::kInfeasible;
      return s;
    }
  }

  constexpr double kEps = 1e-12;
  Eigen::Matrix<double, kMaxDim, kMaxDim> jmat =
      Eigen::Matrix<double, kMaxDim, kMaxDim>::Identity();
  // |J| scales the step z = J_2 J_2^T n: the test for a normal dependent on
  // the active ones must scale with it (1 for Q = I, as before).
  double j_scale = 1.0;
  if (l_inv_t != nullptr) {
    jmat.topLeftCorner(n, n) = *l_inv_t;
    j_scale = l_inv_t->colwise().norm().maxCoeff();
  }
  Eigen::Matrix<double, kMaxDim, kMaxDim> r =
      Eigen::Matrix<double, kMaxDim, kMaxDim>::Zero();
  int active[kMaxDim];
  double mult[kMaxDim + 1];
  bool in_active[detail::GiProblem::kCapacity] = {};
  int q = 0;
  Eigen::Matrix<double, kMaxDim, 1> x =
      Eigen::Matrix<double, kMaxDim, 1>::Zero();
  x.head(n) = u0;

  auto slack = [&](int i) {
    return p.normals.row(i).head(n).dot(x.head(n)) - p.rhs[i];
  };
  auto tolerance = [&](int i) {
    return kEps * (1.0 + std::abs(p.rhs[i]) +
                   p.normals.row(i).head(n).norm() * x.head(n).norm());
  };
  // Removes active constraint k and restores R to upper-triangular form.
  auto drop = [&](int k) {
    in_active[active[k]] = false;
    for (int c = k; c < q - 1; ++c) {
      r.col(c).head(q) = r.col(c + 1).head(q);
      active[c] = active[c + 1];
      mult[c] = mult[c + 1];
    }
    --q;
    for (int j = k; j < q; ++j) {
      const double h = std::hypot(r(j, j), r(j + 1, j));
      if (h == 0.0) continue;
      const double c = r(j, j) / h, sn = r(j + 1, j) / h;
      for (int col = j; col < q; ++col) {
        const double r1 = r(j, col), r2 = r(j + 1, col);
        r(j, col) = c * r1 + sn * r2;
        r(j + 1, col) = -sn * r1 + c * r2;
      }
      r(j + 1, j) = 0.0;
      detail::rotate_columns(jmat, j, j + 1, c, sn, n);
    }
  };

  const int max_iterations = 10 * (p.count + n) + 20;
  for (s.iterations = 0; s.iterations < max_iterations;) {
    // Step 1: the most violated constraint, relative to its tolerance.
    int viol = -1;
    double worst = 0.0;
    for (int i = 0; i < p.count; ++i) {
      if (in_active[i]) continue;
      const double si = slack(i);
      if (si < -tolerance(i) && si < worst) {
        worst = si;
        viol = i;
      }
    }
    if (viol < 0) {
      s.status = QpStatus::kOptimal;
      break;
    }
    const Eigen::Matrix<double, kMaxDim, 1> np = [&] {
      Eigen::Matrix<double, kMaxDim, 1> v =
          Eigen::Matrix<double, kMaxDim, 1>::Zero();
      v.head(n) = p.normals.row(viol).head(n).transpose();
      return v;
    }();
    double new_mult = 0.0;
    // Step 2: move until viol is satisfied (added) or an active one drops.
    for (;;) {
      ++s.iterations;
      if (s.iterations > max_iterations) break;
      Eigen::Matrix<double, kMaxDim, 1> d =
          Eigen::Matrix<double, kMaxDim, 1>::Zero();
      d.head(n).noalias() = jmat.topLeftCorner(n, n).transpose() * np.head(n);
      Eigen::Matrix<double, kMaxDim, 1> z =
          Eigen::Matrix<double, kMaxDim, 1>::Zero();
      if (q < n)
        z.head(n).noalias() = jmat.block(0, q, n, n - q) * d.segment(q, n - q);
      Eigen::Matrix<double, kMaxDim, 1> rv =
          Eigen::Matrix<double, kMaxDim, 1>::Zero();
      if (q > 0) {
        rv.head(q) = d.head(q);
        r.topLeftCorner(q, q).triangularView<Eigen::Upper>().solveInPlace(
            rv.head(q));
      }
      constexpr double kInf = std::numeric_limits<double>::infinity();
      double t1 = kInf;
      int k_drop = -1;
      // q <= n <= kMaxDim always (a constraint is added only when z != 0,
      // i.e. q < n); the second bound tells the compiler so.
      for (int j = 0; j < q && j < kMaxDim; ++j) {
        if (rv[j] > 0.0 && mult[j] / rv[j] < t1) {
          t1 = mult[j] / rv[j];
          k_drop = j;
        }
      }
      const bool dependent =
          z.head(n).norm() <= 1e-10 * j_scale * j_scale * np.head(n).norm();
      const double t2 =
          dependent ? kInf : -slack(viol) / z.head(n).dot(np.head(n));
      const double t = std::min(t1, t2);
      if (t == kInf) {
        s.status = QpStatus::kInfeasible;
        s.u = u0;
        s.multipliers.setZero();
        s.lower_multipliers.setZero();
        s.upper_multipliers.setZero();
        s.active_count = 0;
        return s;
      }
      for (int j = 0; j < q; ++j) mult[j] -= t * rv[j];
      new_mult += t;
      if (!dependent) x.head(n) += t * z.head(n);
      if (t == t2) {
        // Add viol: rotate d so that only its first q + 1 entries remain.
        for (int j = n - 1; j > q; --j) {
          const double h = std::hypot(d[j - 1], d[j]);
          if (d[j] == 0.0) continue;
          const double c = d[j - 1] / h, sn = d[j] / h;
          d[j - 1] = h;
          d[j] = 0.0;
          detail::rotate_columns(jmat, j - 1, j, c, sn, n);
        }
        r.col(q).head(q + 1) = d.head(q + 1);
        active[q] = viol;
        mult[q] = new_mult;
        in_active[viol] = true;
        ++q;
        break;
      }
      drop(k_drop);
    }
    if (s.iterations > max_iterations) break;
  }
  if (s.status != QpStatus::kOptimal) {
    s.status = QpStatus::kIterationLimit;
  }
  s.u = x.head(n);
  s.active_count = q;
  for (int j = 0; j < q; ++j) {
    const int from = origin[active[j]];
    const double value = std::max(0.0, mult[j]);
    if (from >= 0) {
      s.multipliers[from] = value;
    } else if (from >= -kMaxDim) {
      s.lower_multipliers[-1 - from] = value;
    } else {
      s.upper_multipliers[-1 - kMaxDim - from] = value;
    }
  }
  return s;
}

}  // namespace detail

/// Projects u0 onto half-spaces and an optional box, exactly.
/// Solves min |u - u0|^2 subject to a.row(i) . u <= b_i (a: m x n with
/// m <= kMaxQpConstraints, b: m) and, when u_min and u_max have size n (size
/// 0: no bounds; infinite entries: no bound on that side),
/// u_min <= u <= u_max. Exact up to rounding; reports kInfeasible when the
/// constraints admit no point and kInvalid when the sizes do not fit.
inline QpSolution solve_projection_qp(
    const Eigen::Ref<const Eigen::VectorXd>& u0,
    const Eigen::Ref<const Eigen::MatrixXd>& a,
    const Eigen::Ref<const Eigen::VectorXd>& b,
    const Eigen::Ref<const Eigen::VectorXd>& u_min,
    const Eigen::Ref<const Eigen::VectorXd>& u_max) {
  return detail::solve_gi(u0, nullptr, a, b, u_min, u_max);
}

/// Solves min (u - u0)^T q (u - u0) under the constraints of
/// solve_projection_qp, for q symmetric positive definite (n x n; the
/// factorisation reads its lower triangle). The multipliers satisfy
/// q (u - u0) + sum_i multipliers_i a_i - lower_multipliers +
/// upper_multipliers = 0. kInvalid when q has another size or its Cholesky
/// factorisation fails (not positive definite).
inline QpSolution solve_weighted_projection_qp(
    const Eigen::Ref<const Eigen::VectorXd>& u0,
    const Eigen::Ref<const Eigen::MatrixXd>& q,
    const Eigen::Ref<const Eigen::MatrixXd>& a,
    const Eigen::Ref<const Eigen::VectorXd>& b,
    const Eigen::Ref<const Eigen::VectorXd>& u_min,
    const Eigen::Ref<const Eigen::VectorXd>& u_max) {
  const int n = static_cast<int>(u0.size());
  if (n < 1 || n > kMaxDim || q.rows() != n || q.cols() != n) {
    QpSolution s;
    if (n <= kMaxDim) s.u = u0;
    s.status = QpStatus::kInvalid;
    return s;
  }
  const QpSquare qn = q;
  const Eigen::LLT<QpSquare> llt(qn);
  QpSquare l_inv_t = QpSquare::Identity(n, n);
  const auto l = llt.matrixL();
  if (llt.info() != Eigen::Success ||
      !(llt.matrixLLT().diagonal().array() > 0.0).all()) {
    QpSolution s;
    s.u = u0;
    s.status = QpStatus::kInvalid;
    return s;
  }
  // L^T J = I gives J = L^{-T}.
  l.transpose().solveInPlace(l_inv_t);
  return detail::solve_gi(u0, &l_inv_t, a, b, u_min, u_max);
}

/// Projects u0 onto one half-space in the metric q, in closed form. For
/// a . u <= b and q symmetric positive definite: u = u0 - lambda q^-1 a with
/// lambda = max(0, a . u0 - b) / (a . q^-1 a), the multiplier. a == 0 as in
/// project_halfspace; kInvalid when the sizes disagree or q is not positive
/// definite.
inline QpSolution project_halfspace_weighted(
    const Eigen::Ref<const Eigen::VectorXd>& u0,
    const Eigen::Ref<const Eigen::MatrixXd>& q,
    const Eigen::Ref<const Eigen::VectorXd>& a, double b) {
  QpSolution s;
  const int n = static_cast<int>(u0.size());
  if (n < 1 || n > kMaxDim || a.size() != n || q.rows() != n || q.cols() != n) {
    s.status = QpStatus::kInvalid;
    return s;
  }
  s.u = u0;
  s.multipliers = QpVec::Zero(1);
  const QpSquare qn = q;
  const Eigen::LLT<QpSquare> llt(qn);
  if (llt.info() != Eigen::Success ||
      !(llt.matrixLLT().diagonal().array() > 0.0).all()) {
    s.status = QpStatus::kInvalid;
    return s;
  }
  const VecN w = llt.solve(VecN(a));
  const double norm = a.dot(w);
  const double violation = a.dot(u0) - b;
  if (a.squaredNorm() == 0.0) {
    s.status = b >= 0.0 ? QpStatus::kOptimal : QpStatus::kInfeasible;
    return s;
  }
  s.status = QpStatus::kOptimal;
  if (violation > 0.0) {
    const double lambda = violation / norm;
    s.u -= lambda * w;
    s.multipliers[0] = lambda;
    s.active_count = 1;
  }
  return s;
}

/// solve_weighted_projection_qp without box bounds.
inline QpSolution solve_weighted_projection_qp(
    const Eigen::Ref<const Eigen::VectorXd>& u0,
    const Eigen::Ref<const Eigen::MatrixXd>& q,
    const Eigen::Ref<const Eigen::MatrixXd>& a,
    const Eigen::Ref<const Eigen::VectorXd>& b) {
  const VecN none(0);
  return solve_weighted_projection_qp(u0, q, a, b, none, none);
}

/// solve_projection_qp without box bounds.
inline QpSolution solve_projection_qp(
    const Eigen::Ref<const Eigen::VectorXd>& u0,
    const Eigen::Ref<const Eigen::MatrixXd>& a,
    const Eigen::Ref<const Eigen::VectorXd>& b) {
  const VecN none(0);
  return solve_projection_qp(u0, a, b, none, none);
}

/// The KKT residuals of (u, multipliers) for a projection problem: all
/// are >= 0 and all vanish exactly at the optimum.
struct KktResiduals {
  double primal = 0;  ///< max violation of a_i . u <= b_i and of the box
  double dual = 0;    ///< max negative part of any multiplier
  double complementarity = 0;  ///< max |multiplier * constraint slack|
  double stationarity = 0;     ///< inf-norm of the Lagrangian's gradient
  /// The largest of the four, to compare with one tolerance.
  double max() const {
    return std::max({primal, dual, complementarity, stationarity});
  }
};

namespace detail {

// The residuals for a given gradient of the objective at s.u (u - u0 for
// the Euclidean problem, Q (u - u0) for the weighted one).
inline KktResiduals kkt_residuals_at(
    VecN grad, const Eigen::Ref<const Eigen::VectorXd>& u0,
    const Eigen::Ref<const Eigen::MatrixXd>& a,
    const Eigen::Ref<const Eigen::VectorXd>& b,
    const Eigen::Ref<const Eigen::VectorXd>& u_min,
    const Eigen::Ref<const Eigen::VectorXd>& u_max, const QpSolution& s) {
  KktResiduals k;
  const int n = static_cast<int>(u0.size());
  for (int i = 0; i < a.rows(); ++i) {
    const double lambda = s.multipliers[i];
    const double gap = a.row(i).dot(s.u) - b[i];
    k.primal = std::max(k.primal, gap);
    k.dual = std::max(k.dual, -lambda);
    k.complementarity = std::max(k.complementarity, std::abs(lambda * gap));
    grad += lambda * a.row(i).transpose();
  }
  if (u_min.size() == n) {
    for (int j = 0; j < n; ++j) {
      const double lo = s.lower_multipliers[j], hi = s.upper_multipliers[j];
      k.dual = std::max({k.dual, -lo, -hi});
      if (std::isfinite(u_min[j])) {
        k.primal = std::max(k.primal, u_min[j] - s.u[j]);
        k.complementarity =
            std::max(k.complementarity, std::abs(lo * (s.u[j] - u_min[j])));
      } else if (lo != 0.0) {
        k.dual = std::numeric_limits<double>::infinity();
      }
      if (std::isfinite(u_max[j])) {
        k.primal = std::max(k.primal, s.u[j] - u_max[j]);
        k.complementarity =
            std::max(k.complementarity, std::abs(hi * (u_max[j] - s.u[j])));
      } else if (hi != 0.0) {
        k.dual = std::numeric_limits<double>::infinity();
      }
      grad[j] += hi - lo;
    }
  }
  k.stationarity = grad.cwiseAbs().maxCoeff();
  return k;
}

}  // namespace detail

/// Residuals of a solution of solve_projection_qp (same arguments). Infinite
/// bounds must carry zero multipliers (else dual residual +inf).
inline KktResiduals kkt_residuals(
    const Eigen::Ref<const Eigen::VectorXd>& u0,
    const Eigen::Ref<const Eigen::MatrixXd>& a,
    const Eigen::Ref<const Eigen::VectorXd>& b,
    const Eigen::Ref<const Eigen::VectorXd>& u_min,
    const Eigen::Ref<const Eigen::VectorXd>& u_max, const QpSolution& s) {
  return detail::kkt_residuals_at(s.u - u0, u0, a, b, u_min, u_max, s);
}

/// Residuals of a solution of solve_weighted_projection_qp with metric q:
/// stationarity is that of q (u - u0) + A^T lambda + the box terms.
inline KktResiduals weighted_kkt_residuals(
    const Eigen::Ref<const Eigen::VectorXd>& u0,
    const Eigen::Ref<const Eigen::MatrixXd>& q,
    const Eigen::Ref<const Eigen::MatrixXd>& a,
    const Eigen::Ref<const Eigen::VectorXd>& b,
    const Eigen::Ref<const Eigen::VectorXd>& u_min,
    const Eigen::Ref<const Eigen::VectorXd>& u_max, const QpSolution& s) {
  const VecN grad = q * (s.u - u0);
  return detail::kkt_residuals_at(grad, u0, a, b, u_min, u_max, s);
}

/// kkt_residuals without box bounds.
inline KktResiduals kkt_residuals(const Eigen::Ref<const Eigen::VectorXd>& u0,
                                  const Eigen::Ref<const Eigen::MatrixXd>& a,
                                  const Eigen::Ref<const Eigen::VectorXd>& b,
                                  const QpSolution& s) {
  const VecN none(0);
  return kkt_residuals(u0, a, b, none, none, s);
}

/// Applies a projection's solution to a controller's output: when optimal,
/// u = s.u, the status kOptimal, intervened when a constraint is active and
/// the active count; when infeasible, the status kInfeasible and u kept.
/// Returns whether it was optimal; throws Error (numerical failure) for a
/// solution that is neither (an invalid problem or no convergence).
inline bool apply_solution(ControlOutput& out, const QpSolution& s) {
  if (s.status == QpStatus::kInfeasible) {
    out.set_solver_status(SolverStatus::kInfeasible);
    return false;
  }
  if (s.status != QpStatus::kOptimal)
    throw Error(BIS_STATUS_NUMERICAL_FAILURE,
                "the projection has no solution (invalid or not converged)");
  out.u = s.u;
  out.set_solver_status(SolverStatus::kOptimal);
  out.set_intervened(s.active_count > 0);
  out.set_active_constraints(s.active_count);
  return true;
}

}  // namespace bis

#endif  // BIS_QP_HPP_
