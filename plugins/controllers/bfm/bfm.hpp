// bfm: the barrier function method. Always (no gate) enforce, for every pair,
// E_dot <= -gamma E, i.e. L_g E u <= -gamma E - L_f E, and return the u
// closest to u0. The energy E is, as BIS implements it, the zeroing barrier
// h = d_min - d - t d_dot (default), or the safety index
// phi = d_min^2 - d^2 - k d_dot as in the paper (whose lambda is -gamma).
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
                 "Gain on d_dot in the safety index (s)."),
      real_param(
          "gamma", 1.0, 0.0, 1000.0,
          "Decay rate: E_dot <= -gamma E (the paper's lambda = -gamma)."),
      kBoundedParam,
      kFallbackParam,
  };

  explicit Bfm(const Params& params) {
    const bool barrier = params.choice("energy") == 0;
    s_.energy =
        barrier ? EnergyKind::kZeroingBarrier : EnergyKind::kSafetyIndex;
    s_.d_min = params.real("d_min");
    s_.gain = barrier ? params.real("t") : params.real("k");
    s_.slack_rule = SlackRule::kProportional;
    s_.gamma = params.real("gamma");
    s_.gate = false;
    read_projection_params(params, s_);
  }

  void compute_control(const ControlInput& in, ControlOutput& out) {
    compute_projection_control(s_, in, out);
  }

 private:
  ProjectionSettings s_;
};

}  // namespace bis::controllers

#endif  // BIS_CONTROLLERS_BFM_BFM_HPP_
