// ssa: the safe set algorithm. For every pair whose safety index
// phi = d_min^2 - d^2 - k d_dot is >= 0, enforce phi_dot <= -eta, i.e. the
// half-space L_g phi u <= -eta - L_f phi, and return the u closest to u0
// (the projection; with `bounded`, the exact QP with the control box).
// bis_margin reproduces BIS v1.0: phi += (eta + 0.5) dt before the gate and
// the bound becomes -eta - 0.5.
#ifndef BIS_CONTROLLERS_SSA_SSA_HPP_
#define BIS_CONTROLLERS_SSA_SSA_HPP_

#include "bis/plugin.hpp"
#include "controllers/common/energy_projection.hpp"
#include "controllers/common/projection_params.hpp"

namespace bis::controllers {

class Ssa {
 public:
  static constexpr const char* kName = "ssa";
  static constexpr const char* kVersion = "1.0.0";
  static constexpr const char* kSummary =
      "Safe set algorithm: project u0 onto phi_dot <= -eta while phi >= 0.";
  static constexpr bis_param_decl kParams[] = {
      real_param("d_min", 2.0, 0.0, 50.0, "Safe distance of phi (m)."),
      real_param("k", 2.0, 0.0, 100.0, "Gain on d_dot in phi (s)."),
      real_param("eta", 10.0, -100.0, 1000.0,
                 "Required decrease rate: phi_dot <= -eta while phi >= 0."),
      kBoundedParam,
      kFallbackParam,
      BIS_METRIC_PARAMS,
      bool_param("bis_margin", false,
                 "BIS v1.0 margins: phi += (eta + 0.5) dt, bound -eta - 0.5."),
  };

  explicit Ssa(const Params& params) {
    s_.energy = EnergyKind::kSafetyIndex;
    s_.d_min = params.real("d_min");
    s_.gain = params.real("k");
    s_.slack_rule = SlackRule::kConstant;
    s_.eta = params.real("eta");
    s_.gate = true;
    if (params.flag("bis_margin")) {
      s_.margin_rate = s_.eta + 0.5;
      s_.slack_offset = -0.5;
    }
    read_projection_params(params, s_);
    read_metric_params(params, s_);
  }

  void compute_control(const ControlInput& in, ControlOutput& out) {
    compute_projection_control(s_, in, out);
  }

 private:
  ProjectionSettings s_;
};

}  // namespace bis::controllers

#endif  // BIS_CONTROLLERS_SSA_SSA_HPP_
