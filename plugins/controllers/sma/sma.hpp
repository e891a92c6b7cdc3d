// sma: the sliding mode algorithm. When the safety index
// phi = d_min^2 - d^2 - k d_dot of a pair is >= 0,
//   u = u0 - c2 L_g phi^T,
// c2 large enough that phi_dot = L_f phi - c2 |L_g phi|^2 + L_g phi u0 < 0.
// Several pairs (one per human or obstacle): the corrections are summed,
// one switching term per violated surface phi_i >= 0, the usual reading of
// a sliding mode with several surfaces. Unlike the QP of SSA, BFM and SSS
// it does not make every phi_i_dot negative at once when their L_g phi_i
// point against each other; the benchmark measures what that costs.
// Scaled worlds (bis::LengthParam): left at their defaults, d_min (m) and k
// (m s) follow the scenario's length_scale s. c2 does not: for a robot
// whose control is a Cartesian acceleration (m/s^2) it is 1/s^3 (L_g phi is
// k n, m s), free of lengths; for a joint-space arm it also carries the
// robot's Jacobian (m/rad) squared, the robot's size and not the world's.
#ifndef BIS_CONTROLLERS_SMA_SMA_HPP_
#define BIS_CONTROLLERS_SMA_SMA_HPP_

#include "bis/energy.hpp"
#include "bis/plugin.hpp"
#include "controllers/common/correction.hpp"

namespace bis::controllers {

class Sma {
 public:
  static constexpr const char* kName = "sma";
  static constexpr const char* kVersion = "1.0.0";
  static constexpr const char* kSummary =
      "Sliding mode algorithm: u = u0 - c2 L_g phi^T while phi >= 0.";
  static constexpr bis_param_decl kParams[] = {
      real_param("d_min", 2.0, 0.0, 50.0, "Safe distance of phi (m)."),
      real_param("k", 2.0, 0.0, 100.0, "Gain on d_dot in phi (m s)."),
      real_param("c2", 10.0, 0.0, 1000.0,
                 "Gain of the correction along -L_g phi (BIS: u_p)."),
  };

  explicit Sma(const Params& params)
      : d_min_(params, "d_min", 1),
        k_(params, "k", 1),
        c2_(params.real("c2")) {}

  void compute_control(const ControlInput& in, ControlOutput& out) {
    const double s = in.length_scale();
    apply_corrections(
        in, out, d_min_.at(s), k_.at(s),
        [&](int, const EnergyTerms& e) -> VecN { return -c2_ * e.lg; });
  }

 private:
  LengthParam d_min_, k_;
  double c2_;
};

}  // namespace bis::controllers

#endif  // BIS_CONTROLLERS_SMA_SMA_HPP_
