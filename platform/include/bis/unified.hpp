// The unified framework of energy-function-based safe control: the
// decomposition of a control u along and orthogonal to L_g phi, and the
// closed-form safety response alpha of each method (Theorem 1 of the paper).
//
// With n = |L_g phi|^2 and the constraint phi_dot = L_f phi + L_g phi u <= xi:
//   mu    = L_g phi . u0 / n        (u0^s = mu L_g phi^T)
//   gamma = (xi - L_f phi) / n      (u satisfies the constraint iff
//                                    L_g phi . u <= gamma n)
//   alpha = L_g phi . u / n         (u^s = alpha L_g phi^T)
//   beta  = |u^e - u0^e|, u^e = u - u^s, u0^e = u0 - u0^s.
// The paper writes u^e = u0^e + beta u_i^e with an unspecified u_i^e
// orthogonal to L_g phi; we take u_i^e as the unit vector along
// u^e - u0^e, so beta is the size of the efficiency deviation. All five
// methods have beta = 0.
//
// Indicators:
//   I_B = 1 iff phi >= 0 (the state is dangerous),
//   I_A = 1 iff u0 violates the constraint, i.e. mu > gamma.
// Discrepancy with the paper: its text defines I_A as "1 if mu < gamma"
// (after a footnote announcing a typo fix), but its own sentence "I_A
// indicates whether u0 violates the constraint" and its proof of Theorem 1
// (u^s = gamma L_g phi^T if mu > gamma) both require mu > gamma. We implement
// mu > gamma; with it the closed forms below hold.
//
// Degenerate case |L_g phi| == 0 (the control cannot change phi): there is
// no safety direction, so mu = alpha = 0 and beta = |u - u0|. The constraint
// reads L_f phi <= xi for every u: gamma = +inf when it holds (I_A = 0) and
// -inf when it fails for every u (I_A = 1, an infeasible constraint).
#ifndef BIS_UNIFIED_HPP_
#define BIS_UNIFIED_HPP_

#include <Eigen/Core>
#include <limits>

#include "bis/plugin.hpp"

namespace bis {

/// The framework's quantities for one control and one energy function.
struct Decomposition {
  double mu, gamma, alpha, beta;
  bool indicator_a, indicator_b;
};

/// Decomposes u (the method's output) relative to u0 for the constraint
/// L_f phi + L_g phi u <= slack (slack is xi). All vectors have size n_u.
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

/// The closed forms below assume |L_g phi| > 0 (the Theorem's setting).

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

}  // namespace bis

#endif  // BIS_UNIFIED_HPP_
