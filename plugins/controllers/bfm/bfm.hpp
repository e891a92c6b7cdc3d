// bfm: the barrier function method. Always (no gate) enforce, for every pair,
// E_dot <= -gamma E, i.e. L_g E u <= -gamma E - L_f E, and return the u
// closest to u0. The energy E is, as BIS implements it, the zeroing barrier
// h = d_min - d - t d_dot (default), or the safety index
// phi = d_min^2 - d^2 - k d_dot as in the paper (whose lambda is -gamma).
//
// bis_double_reference reproduces BIS v1.0's barrier QP, which minimises
// (1/2) u^T u - 2 u0^T u: it projects 2 u0, not u0, so with the constraint
// slack u = 2 u0 (the host then clips to the control box as always); where
// the QP is infeasible BIS keeps u = u0, so the option also selects the
// `reference` fallback. The diagnostics stay those of the constraint, and u
// is reported against u0: u = 2 u0 counts as an intervention, and the
// unified decomposition shows it as alpha = 2 mu with beta = |u0^e| != 0,
// outside Theorem 1's beta = 0 form (which describes the projection of u0).
// Scaled worlds (bis::LengthParam): left at their defaults, d_min (m) and k
// (m s: k d_dot is m^2) follow the scenario's length_scale s; t (s) and
// gamma (1/s) never do; given values are used as given.
#ifndef BIS_CONTROLLERS_BFM_BFM_HPP_
#define BIS_CONTROLLERS_BFM_BFM_HPP_

#include "bis/plugin.hpp"
#include "controllers/common/energy_projection.hpp"
#include "controllers/common/projection_params.hpp"

namespace bis::controllers {

class Bfm {
 public:
  static constexpr const char* kName = "bfm";
  static constexpr const char* kVersion = "1.0.0";
  static constexpr const char* kSummary =
      "Barrier function method: project u0 onto E_dot <= -gamma E, always.";
  static constexpr bis_param_decl kParams[] = {
      choice_param("energy", 0, 2, "zeroing_barrier|safety_index",
                   "Energy E: h = d_min - d - t d_dot or phi = d_min^2 - d^2 "
                   "- k d_dot."),
      real_param("d_min", 3.0, 0.0, 50.0, "Safe distance of E (m)."),
      real_param("t", 0.5, 0.0, 100.0,
                 "Gain on d_dot in the zeroing barrier (s)."),
      real_param("k", 1.0, 0.0, 100.0,
                 "Gain on d_dot in the safety index (m s)."),
      real_param(
          "gamma", 1.0, 0.0, 1000.0,
          "Decay rate: E_dot <= -gamma E (the paper's lambda = -gamma)."),
      kBoundedParam,
      kFallbackParam,
      BIS_METRIC_PARAMS,
      bool_param("bis_double_reference", false,
                 "BIS v1.0 QP quirk: project 2 u0 (u = 2 u0 when slack); "
                 "infeasible gives u0 (overrides fallback)."),
  };

  explicit Bfm(const Params& params)
      : d_min_(params, "d_min", 1),
        gain_(params.choice("energy") == 0 ? LengthParam(params, "t", 0)
                                           : LengthParam(params, "k", 1)) {
    const bool barrier = params.choice("energy") == 0;
    s_.energy =
        barrier ? EnergyKind::kZeroingBarrier : EnergyKind::kSafetyIndex;
    s_.slack_rule = SlackRule::kProportional;
    s_.gamma = params.real("gamma");
    s_.gate = false;
    read_projection_params(params, s_);
    read_metric_params(params, s_);
    if (params.flag("bis_double_reference")) {
      s_.reference_scale = 2.0;
      s_.fallback = Fallback::kReference;
    }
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
    s_.gain = gain_.at(s);
  }
  LengthParam d_min_, gain_;
  double scale_ = 1.0;
  ProjectionSettings s_;
};

}  // namespace bis::controllers

#endif  // BIS_CONTROLLERS_BFM_BFM_HPP_
