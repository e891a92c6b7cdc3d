/// \file
/// The unified framework of energy-function-based safe control: the
/// decomposition of a control u along and orthogonal to L_g phi, and the
/// closed-form safety response alpha of each method (Theorem 1 of the paper).
///
/// With n = |L_g phi|^2 and the constraint phi_dot = L_f phi + L_g phi u <= xi:
/// \code{.unparsed}
///   mu    = L_g phi . u0 / n        (u0^s = mu L_g phi^T)
///   gamma = (xi - L_f phi) / n      (u satisfies the constraint iff
///                                    L_g phi . u <= gamma n)
///   alpha = L_g phi . u / n         (u^s = alpha L_g phi^T)
///   beta  = |u^e - u0^e|, u^e = u - u^s, u0^e = u0 - u0^s.
/// \endcode
/// The paper writes u^e = u0^e + beta u_i^e with an unspecified u_i^e
/// orthogonal to L_g phi; we take u_i^e as the unit vector along
/// u^e - u0^e, so beta is the size of the efficiency deviation. With the
/// Euclidean objective |u - u0|^2 all five methods have beta = 0.
///
/// Weighted metrics. The optimisation-based methods (SSA, BFM, SSS, unified)
/// may instead minimise (u - u0)^T Q (u - u0), Q symmetric positive definite.
/// With the one constraint L_g phi u <= gamma n binding (mu > gamma), the KKT
/// conditions Q (u - u0) + lambda L_g phi^T = 0, L_g phi u = gamma n give
/// \code{.unparsed}
///   u = u0 - lambda Q^-1 L_g phi^T,
///   lambda = (mu - gamma) n / (L_g phi Q^-1 L_g phi^T) > 0.
/// \endcode
/// Along L_g phi: alpha = L_g phi . u / n = gamma, so the alpha closed forms
/// are those of the Euclidean case. Orthogonal to L_g phi, with the projector
/// P = I - L_g phi^T L_g phi / n: u^e - u0^e = -lambda P Q^-1 L_g phi^T, so
/// \code{.unparsed}
///   beta = (mu - gamma) n |P Q^-1 L_g phi^T| / (L_g phi Q^-1 L_g phi^T).
/// \endcode
/// This is the efficiency compensation of the paper's discussion: the metric
/// couples the safety correction into the orthogonal directions through
/// Q^-1, moving u^e where Q makes that cheap. beta = 0 exactly when
/// Q^-1 L_g phi^T is parallel to L_g phi^T, i.e. when L_g phi is an
/// eigenvector of Q (Q = c I in particular; n_u = 1 always). The gates are
/// those of alpha: SSA and SSS (gate I_B) compensate only when I_A I_B = 1,
/// BFM whenever I_A = 1. PFM and SMA do not optimise: their BIS forms
/// u = u0 - I_B c L_g phi^T move u along L_g phi only, so beta = 0 for them
/// whatever the metric. The closed forms hold for one active constraint; an
/// active control bound or several pairs couple more directions in.
///
/// Indicators:
/// \code{.unparsed}
///   I_B = 1 iff phi >= 0 (the state is dangerous),
///   I_A = 1 iff u0 violates the constraint, i.e. mu > gamma.
/// \endcode
/// Discrepancy with the paper: its text defines I_A as "1 if mu < gamma"
/// (after a footnote announcing a typo fix), but its own sentence "I_A
/// indicates whether u0 violates the constraint" and its proof of Theorem 1
/// (u^s = gamma L_g phi^T if mu > gamma) both require mu > gamma. We
/// implement mu > gamma; with it the closed forms below hold.
///
/// Degenerate case |L_g phi| == 0 (the control cannot change phi): there is
/// no safety direction, so mu = alpha = 0 and beta = |u - u0|. The constraint
/// reads L_f phi <= xi for every u: gamma = +inf when it holds (I_A = 0) and
/// -inf when it fails for every u (I_A = 1, an infeasible constraint).
#ifndef BIS_UNIFIED_HPP_
#define BIS_UNIFIED_HPP_

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <limits>

#include "bis/plugin.hpp"

namespace bis {

/// The framework's quantities for one control and one energy function, with
/// n = |L_g phi|^2 (see the file's description).
struct Decomposition {
  /// \var mu
  /// u0's coefficient along L_g phi^T (u0^s = mu L_g phi^T), L_g phi u0 / n;
  /// 0 when n = 0.
  /// \var gamma
  /// The largest alpha the constraint allows: u satisfies it iff
  /// alpha <= gamma. gamma = (xi - L_f phi) / n; +-inf when n = 0.
  /// \var alpha
  /// u's coefficient along L_g phi^T (u^s = alpha L_g phi^T), the safety
  /// response; 0 when n = 0.
  /// \var beta
  /// The efficiency deviation |u^e - u0^e|, orthogonal to L_g phi
  /// (|u - u0| when n = 0).
  double mu, gamma, alpha, beta;
  /// \var indicator_a
  /// I_A: u0 violates the constraint (mu > gamma; L_f phi > xi when n = 0).
  /// \var indicator_b
  /// I_B: the state is dangerous (phi >= 0).
  bool indicator_a, indicator_b;
};

/// Decomposes u (the method's output) relative to u0 for the constraint
/// L_f phi + L_g phi u <= slack (slack is xi). All vectors have size n_u
/// (at most kMaxDim).
inline Decomposition decompose(const Eigen::Ref<const Eigen::VectorXd>& u,
                               const Eigen::Ref<const Eigen::VectorXd>& u0,
                               const Eigen::Ref<const Eigen::VectorXd>& lg_phi,
                               double phi, double lf_phi, double slack) {
  Decomposition dec{};
  dec.indicator_b = phi >= 0.0;
  const double n = lg_phi.squaredNorm();
  if (n == 0.0) {
    constexpr double kInf = std::numeric_limits<double>::infinity();
    dec.mu = dec.alpha = 0.0;
    dec.gamma = lf_phi <= slack ? kInf : -kInf;
    dec.indicator_a = lf_phi > slack;
    dec.beta = (u - u0).norm();
    return dec;
  }
  dec.mu = lg_phi.dot(u0) / n;
  dec.alpha = lg_phi.dot(u) / n;
  dec.gamma = (slack - lf_phi) / n;
  dec.indicator_a = dec.mu > dec.gamma;
  // u^e - u0^e = (u - u0) - (alpha - mu) L_g phi, without forming u^e.
  VecN deviation = u - u0;
  deviation -= (dec.alpha - dec.mu) * lg_phi;
  dec.beta = deviation.norm();
  return dec;
}

/// \name Theorem 1: the safety response alpha of each method
/// The closed forms below assume |L_g phi| > 0 (the Theorem's setting).
/// \{

/// Theorem 1, PFM in the BIS form u = u0 - I_B c1 L_g phi^T:
/// alpha = mu - I_B c1.
inline double pfm_alpha(const Decomposition& dec, double c1) {
  return dec.mu - (dec.indicator_b ? c1 : 0.0);
}

/// Theorem 1, SMA: alpha = mu - I_B c2.
inline double sma_alpha(const Decomposition& dec, double c2) {
  return dec.mu - (dec.indicator_b ? c2 : 0.0);
}

/// Theorem 1, SSA (xi = -eta): alpha = (1 - I_A I_B) mu + I_A I_B gamma.
inline double ssa_alpha(const Decomposition& dec) {
  return dec.indicator_a && dec.indicator_b ? dec.gamma : dec.mu;
}

/// Theorem 1, BFM (xi = -gamma_bfm phi): alpha = (1 - I_A) mu + I_A gamma.
inline double bfm_alpha(const Decomposition& dec) {
  return dec.indicator_a ? dec.gamma : dec.mu;
}

/// SSS (xi = -gamma_sss phi, gated by I_B): the same form as SSA.
inline double sss_alpha(const Decomposition& dec) { return ssa_alpha(dec); }

/// \}

/// An n_u x n_u matrix with fixed capacity (no heap allocation per frame).
using MatN =
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxDim, kMaxDim>;

/// The beta of the weighted projection of u0 onto L_g phi u <= gamma n.
/// Under the metric q (minimise (u - u0)^T q (u - u0)), in closed form, with
/// P = I - L_g phi^T L_g phi / n:
/// \code{.unparsed}
///   max(0, mu - gamma) n |P q^-1 L_g phi^T| / (L_g phi q^-1 L_g phi^T),
/// \endcode
/// 0 when mu <= gamma (u = u0). dec must come from decompose() with the
/// same lg_phi; only its mu and gamma are read. q must be n_u x n_u
/// (n_u = lg_phi.size() <= kMaxDim) and positive definite; only its lower
/// triangle is read (Eigen's LLT convention), so q is taken as symmetric.
/// Returns NaN when q has the wrong size or its Cholesky factorisation fails
/// (q not positive definite, e.g. zero or only semi-definite: the minimiser
/// is then not unique); q is checked whether or not the constraint binds.
/// With |L_g phi| = 0 it returns 0 if the constraint holds (u = u0) and NaN
/// if no u satisfies it (there is no projection).
inline double weighted_projection_beta(
    const Decomposition& dec, const Eigen::Ref<const Eigen::VectorXd>& lg_phi,
    const Eigen::Ref<const Eigen::MatrixXd>& q) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  const Eigen::Index nu = lg_phi.size();
  if (nu == 0 || nu > kMaxDim || q.rows() != nu || q.cols() != nu) return kNaN;
  const Eigen::LLT<MatN> llt(q);
  if (llt.info() != Eigen::Success) return kNaN;
  const double n = lg_phi.squaredNorm();
  if (n == 0.0) return dec.indicator_a ? kNaN : 0.0;
  if (!(dec.mu > dec.gamma)) return 0.0;
  const VecN w = llt.solve(lg_phi);   // q^-1 L_g phi^T
  const double lg_w = lg_phi.dot(w);  // > 0 for positive definite q
  VecN orthogonal = w;                // P q^-1 L_g phi^T
  orthogonal -= (lg_w / n) * lg_phi;
  return (dec.mu - dec.gamma) * n * orthogonal.norm() / lg_w;
}

/// SSA under the metric q: beta = I_A I_B weighted_projection_beta (q is
/// not read when I_A I_B = 0: u = u0 whatever the metric).
inline double ssa_beta(const Decomposition& dec,
                       const Eigen::Ref<const Eigen::VectorXd>& lg_phi,
                       const Eigen::Ref<const Eigen::MatrixXd>& q) {
  return dec.indicator_a && dec.indicator_b
             ? weighted_projection_beta(dec, lg_phi, q)
             : 0.0;
}

/// BFM under the metric q (no gate): beta = I_A weighted_projection_beta.
inline double bfm_beta(const Decomposition& dec,
                       const Eigen::Ref<const Eigen::VectorXd>& lg_phi,
                       const Eigen::Ref<const Eigen::MatrixXd>& q) {
  return dec.indicator_a ? weighted_projection_beta(dec, lg_phi, q) : 0.0;
}

/// SSS (gated by I_B) under the metric q: the same form as SSA. Without the
/// gate (BIS's released code) it is bfm_beta.
inline double sss_beta(const Decomposition& dec,
                       const Eigen::Ref<const Eigen::VectorXd>& lg_phi,
                       const Eigen::Ref<const Eigen::MatrixXd>& q) {
  return ssa_beta(dec, lg_phi, q);
}

// PFM and SMA: beta = 0 for every metric (see the header comment).

}  // namespace bis

#endif  // BIS_UNIFIED_HPP_
