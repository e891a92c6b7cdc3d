// sss: the sublevel safe set algorithm (the paper's proposal). For every pair
// whose safety index phi = d_min^2 - d^2 - k d_dot is >= 0, enforce
// phi_dot <= -gamma phi and return the u closest to u0.
// gate = none reproduces BIS v1.0's released code, which dropped the
// phi >= 0 gate (the constraint is then enforced always, like BFM on phi);
// bis_margin adds BIS's 0.5 dt to phi before the gate and the slack.
// Scaled worlds (bis::LengthParam): left at their defaults, d_min (m) and k
// (m s) follow the scenario's length_scale s, bis_margin's 0.5 (a rate of
// phi, m^2/s) s^2; gamma (1/s) never does; given values are used as given.
#ifndef BIS_CONTROLLERS_SSS_SSS_HPP_
#define BIS_CONTROLLERS_SSS_SSS_HPP_

#include "bis/plugin.hpp"
#include "controllers/common/energy_projection.hpp"
#include "controllers/common/projection_params.hpp"

namespace bis::controllers {

class Sss {
 public:
  static constexpr const char* kName = "sss";
  static constexpr const char* kVersion = "1.0.0";
  static constexpr const char* kSummary =
      "Sublevel safe set: project u0 onto phi_dot <= -gamma phi while phi >= "
      "0.";
  static constexpr bis_param_decl kParams[] = {
      real_param("d_min", 2.0, 0.0, 50.0, "Safe distance of phi (m)."),
      real_param("k", 1.0, 0.0, 100.0, "Gain on d_dot in phi (m s)."),
      real_param("gamma", 5.0, 0.0, 1000.0,
                 "Decay rate: phi_dot <= -gamma phi (the paper's -lambda)."),
      choice_param("gate", 0, 2, "phi_nonnegative|none",
                   "Enforce only while phi >= 0 (paper) or always (BIS code)."),
      kBoundedParam,
      kFallbackParam,
      BIS_METRIC_PARAMS,
      bool_param("bis_margin", false, "BIS v1.0 margin: phi += 0.5 dt."),
  };

  explicit Sss(const Params& params)
      : d_min_(params, "d_min", 1),
        k_(params, "k", 1),
        margin_(params.flag("bis_margin") ? 0.5 : 0.0, 2) {
    s_.energy = EnergyKind::kSafetyIndex;
    s_.slack_rule = SlackRule::kProportional;
    s_.gamma = params.real("gamma");
    s_.gate = params.choice("gate") == 0;
    read_projection_params(params, s_);
    read_metric_params(params, s_);
    rescale(1.0);
  }

  void compute_control(const ControlInput& in, ControlOutput& out) {
    if (in.length_scale() != scale_) rescale(in.length_scale());
    compute_projection_control(s_, in, out);
  }

 private:
  void rescale(double s) {
    scale_ = s;
    s_.d_min = d_min_.at(s);
    s_.gain = k_.at(s);
    s_.margin_rate = margin_.at(s);
  }
  LengthParam d_min_, k_, margin_;
  double scale_ = 1.0;
  ProjectionSettings s_;
};

}  // namespace bis::controllers

#endif  // BIS_CONTROLLERS_SSS_SSS_HPP_
