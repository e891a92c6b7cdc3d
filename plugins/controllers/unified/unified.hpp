// unified: the unified framework as a controller. Per pair, an energy E
// (safety index phi = d_min^2 - d^2 - k d_dot or zeroing barrier
// h = d_min - d - t d_dot), the constraint E_dot <= xi with
// xi = -eta (slack = constant) or xi = -gamma E (slack = proportional),
// enforced always or only while E >= 0 (gate, the indicator I_B), and u the
// closest control to u0. Matching settings reproduce
//   ssa: safety_index, constant, gate on;
//   bfm: either energy, proportional, gate off;
//   sss: safety_index, proportional, gate on (off: BIS's released code).
// margin_rate adds margin_rate * dt to E before the gate and the slack. To
// match ssa with bis_margin (phi += (eta_ssa + 0.5) dt, bound -eta_ssa - 0.5)
// set margin_rate = eta = eta_ssa + 0.5; to match sss with bis_margin set
// margin_rate = 0.5.
#ifndef BIS_CONTROLLERS_UNIFIED_UNIFIED_HPP_
#define BIS_CONTROLLERS_UNIFIED_UNIFIED_HPP_

#include "bis/plugin.hpp"
#include "controllers/common/energy_projection.hpp"
#include "controllers/common/projection_params.hpp"

namespace bis::controllers {

class Unified {
 public:
  static constexpr const char* kName = "unified";
  static constexpr const char* kVersion = "1.0.0";
  static constexpr const char* kSummary =
      "Unified framework: project u0 onto E_dot <= xi, gated by I_B or not.";
  static constexpr bis_param_decl kParams[] = {
      choice_param("energy", 0, 2, "safety_index|zeroing_barrier",
                   "Energy E: phi = d_min^2 - d^2 - k d_dot or h = d_min - d "
                   "- t d_dot."),
      real_param("d_min", 2.0, 0.0, 50.0, "Safe distance of E (m)."),
      real_param("k", 1.0, 0.0, 100.0,
                 "Gain on d_dot in the safety index (s)."),
      real_param("t", 0.5, 0.0, 100.0,
                 "Gain on d_dot in the zeroing barrier (s)."),
      choice_param("slack", 1, 2, "constant|proportional",
                   "Slack xi: -eta (SSA) or -gamma E (BFM, SSS)."),
      bool_param("gate", true,
                 "Enforce only while E >= 0 (I_B: SSA, SSS) or always (BFM)."),
      real_param("eta", 10.0, -100.0, 1000.0, "xi = -eta for slack constant."),
      real_param("gamma", 5.0, 0.0, 1000.0,
                 "xi = -gamma E for slack proportional."),
      real_param("margin_rate", 0.0, 0.0, 1000.0,
                 "Adds margin_rate * dt to E before gate and slack (1/s)."),
      kBoundedParam,
      kFallbackParam,
      BIS_METRIC_PARAMS,
  };

  explicit Unified(const Params& params) {
    const bool index = params.choice("energy") == 0;
    s_.energy = index ? EnergyKind::kSafetyIndex : EnergyKind::kZeroingBarrier;
    s_.d_min = params.real("d_min");
    s_.gain = index ? params.real("k") : params.real("t");
    s_.slack_rule = params.choice("slack") == 0 ? SlackRule::kConstant
                                                : SlackRule::kProportional;
    s_.eta = params.real("eta");
    s_.gamma = params.real("gamma");
    s_.gate = params.flag("gate");
    s_.margin_rate = params.real("margin_rate");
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

#endif  // BIS_CONTROLLERS_UNIFIED_UNIFIED_HPP_
