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
// Scaled worlds (bis::LengthParam): left at their defaults, the lengths
// follow the scenario's length_scale s by their dimension: d_min (m) s; k
// (m s) s; t (s) not; eta and margin_rate (rates of E: m^2/s for phi, m/s
// for h) s^2 or s; gamma (1/s) not. Given values are used as given.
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
                 "Gain on d_dot in the safety index (m s)."),
      real_param("t", 0.5, 0.0, 100.0,
                 "Gain on d_dot in the zeroing barrier (s)."),
      choice_param("slack", 1, 2, "constant|proportional",
                   "Slack xi: -eta (SSA) or -gamma E (BFM, SSS)."),
      bool_param("gate", true,
                 "Enforce only while E >= 0 (I_B: SSA, SSS) or always (BFM)."),
      real_param("eta", 10.0, -100.0, 1000.0,
                 "xi = -eta for slack constant (m^2/s for phi, m/s for h)."),
      real_param("gamma", 5.0, 0.0, 1000.0,
                 "xi = -gamma E for slack proportional."),
      real_param("margin_rate", 0.0, 0.0, 1000.0,
                 "Adds margin_rate * dt to E before gate and slack (E/s)."),
      kBoundedParam,
      kFallbackParam,
      BIS_METRIC_PARAMS,
  };

  explicit Unified(const Params& params)
      : d_min_(params, "d_min", 1),
        gain_(index(params) ? LengthParam(params, "k", 1)
                            : LengthParam(params, "t", 0)),
        eta_(params, "eta", index(params) ? 2 : 1),
        margin_rate_(params, "margin_rate", index(params) ? 2 : 1) {
    s_.energy =
        index(params) ? EnergyKind::kSafetyIndex : EnergyKind::kZeroingBarrier;
    s_.slack_rule = params.choice("slack") == 0 ? SlackRule::kConstant
                                                : SlackRule::kProportional;
    s_.gamma = params.real("gamma");
    s_.gate = params.flag("gate");
    read_projection_params(params, s_);
    read_metric_params(params, s_);
    rescale(1.0);
  }

  void compute_control(const ControlInput& in, ControlOutput& out) {
    if (in.length_scale() != scale_) rescale(in.length_scale());
    compute_projection_control(s_, in, out);
  }

 private:
  static bool index(const Params& params) {
    return params.choice("energy") == 0;
  }
  void rescale(double s) {
    scale_ = s;
    s_.d_min = d_min_.at(s);
    s_.gain = gain_.at(s);
    s_.eta = eta_.at(s);
    s_.margin_rate = margin_rate_.at(s);
  }
  LengthParam d_min_, gain_, eta_, margin_rate_;
  double scale_ = 1.0;
  ProjectionSettings s_;
};

}  // namespace bis::controllers

#endif  // BIS_CONTROLLERS_UNIFIED_UNIFIED_HPP_
