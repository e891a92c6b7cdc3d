// ssa: the safe set algorithm. For every pair whose safety index
// phi = d_min^2 - d^2 - k d_dot is >= 0, enforce phi_dot <= -eta, i.e. the
// half-space L_g phi u <= -eta - L_f phi, and return the u closest to u0
// (the projection; with `bounded`, the exact QP with the control box).
// bis_margin reproduces BIS v1.0: phi += (eta + 0.5) dt before the gate and
// the bound becomes -eta - 0.5.
// Scaled worlds (bis::LengthParam): left at their defaults, d_min (m) and k
// (m s: k d_dot is m^2) follow the scenario's length_scale s, eta (a rate of
// phi, m^2/s) and bis_margin's 0.5 follow s^2; given values are used as
// given.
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
      real_param("k", 2.0, 0.0, 100.0, "Gain on d_dot in phi (m s)."),
      real_param("eta", 10.0, -100.0, 1000.0,
                 "Required decrease rate: phi_dot <= -eta while phi >= 0 "
                 "(m^2/s)."),
      kBoundedParam,
      kFallbackParam,
      BIS_METRIC_PARAMS,
      bool_param("bis_margin", false,
                 "BIS v1.0 margins: phi += (eta + 0.5) dt, bound -eta - 0.5."),
  };

  explicit Ssa(const Params& params)
      : d_min_(params, "d_min", 1),
        k_(params, "k", 1),
        eta_(params, "eta", 2),
        bis_margin_(params.flag("bis_margin")) {
    s_.energy = EnergyKind::kSafetyIndex;
    s_.slack_rule = SlackRule::kConstant;
    s_.gate = true;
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
    s_.eta = eta_.at(s);
    if (bis_margin_) {
      const double half = LengthParam(0.5, 2).at(s);
      s_.margin_rate = s_.eta + half;
      s_.slack_offset = -half;
    }
  }
  LengthParam d_min_, k_, eta_;
  bool bis_margin_;
  double scale_ = 1.0;
  ProjectionSettings s_;
};

}  // namespace bis::controllers

#endif  // BIS_CONTROLLERS_SSA_SSA_HPP_
