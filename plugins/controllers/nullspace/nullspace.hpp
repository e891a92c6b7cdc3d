// nullspace: safety in the null space of the end effector, for redundant
// robots. The constraints are those of the base method (ssa, sss or bfm,
// one per pair, the same slack rule and gate); among the controls that
// satisfy them it returns the one whose end-effector acceleration is
// closest to the reference's: it minimises (u - u0)^T Q (u - u0) with the
// metric the robot model declares, Q = J_ee^T J_ee + eps max(diag) I for
// arm4dof, so |J_ee (u - u0)|^2 (the end effector's deviation) is what it
// pays for and a joint motion the end effector does not feel costs only
// eps. A link thus moves away from the human while the hand keeps following
// u0 (Maciejewski and Klein's obstacle avoidance for redundant manipulators,
// 1985, as a projection), and the unified framework's beta measures that
// compensation. The same controller is `<base> metric=model`; this plugin
// names the idea and gives it one parameter set for the three bases.
//
// Where the model declares no metric (ball2d, ball3d, unicycle, scara: every
// control channel moves the end effector) Q = I and the output is the base
// method's bit for bit.
//
// Scaled worlds (bis::LengthParam): left at their defaults, d_min (m) and k
// (m s) follow the scenario's length_scale s, eta (m^2/s) s^2; t (s),
// gamma (1/s) and eps never do; given values are used as given.
#ifndef BIS_CONTROLLERS_NULLSPACE_NULLSPACE_HPP_
#define BIS_CONTROLLERS_NULLSPACE_NULLSPACE_HPP_

#include "bis/plugin.hpp"
#include "controllers/common/energy_projection.hpp"
#include "controllers/common/projection_params.hpp"

namespace bis::controllers {

class Nullspace {
 public:
  static constexpr const char* kName = "nullspace";
  static constexpr const char* kVersion = "1.0.0";
  static constexpr const char* kSummary =
      "Null-space safety: the base method's constraints, end effector "
      "closest to u0's (the base method if the model has no metric).";
  static constexpr bis_param_decl kParams[] = {
      choice_param("base", 0, 3, "ssa|sss|bfm",
                   "The constraints kept: ssa (xi = -eta, gated), sss "
                   "(xi = -gamma phi, gated) or bfm (xi = -gamma E)."),
      real_param("d_min", 2.0, 0.0, 50.0, "Safe distance of the energy (m)."),
      real_param("k", 2.0, 0.0, 100.0,
                 "Gain on d_dot in the safety index phi (m s)."),
      real_param("eta", 10.0, -100.0, 1000.0,
                 "ssa: xi = -eta while phi >= 0 (m^2/s)."),
      real_param("gamma", 5.0, 0.0, 1000.0,
                 "sss, bfm: xi = -gamma E (the decay rate)."),
      choice_param("energy", 0, 2, "safety_index|zeroing_barrier",
                   "bfm: phi = d_min^2 - d^2 - k d_dot or h = d_min - d - t "
                   "d_dot (ssa and sss use phi)."),
      real_param("t", 0.5, 0.0, 100.0,
                 "bfm: gain on d_dot in the zeroing barrier (s)."),
      real_param("eps", 1e-3, 1e-9, 1e3,
                 "Q = W + eps max(diag W) I: the price of a joint motion the "
                 "end effector does not feel."),
      kBoundedParam,
      kFallbackParam,
  };

  explicit Nullspace(const Params& params)
      : d_min_(params, "d_min", 1),
        gain_(barrier(params) ? LengthParam(params, "t", 0)
                              : LengthParam(params, "k", 1)),
        eta_(params, "eta", 2) {
    const int base = params.choice("base");
    s_.energy = barrier(params) ? EnergyKind::kZeroingBarrier
                                : EnergyKind::kSafetyIndex;
    s_.slack_rule = base == 0 ? SlackRule::kConstant : SlackRule::kProportional;
    s_.gamma = params.real("gamma");
    s_.gate = base != 2;
    s_.metric = Metric::kModel;
    s_.metric_eps = params.real("eps");
    read_projection_params(params, s_);
    rescale(1.0);
  }

  void compute_control(const ControlInput& in, ControlOutput& out) {
    if (in.length_scale() != scale_) rescale(in.length_scale());
    compute_projection_control(s_, in, out);
  }

 private:
  // bfm's zeroing barrier h = d_min - d - t d_dot (else phi).
  static bool barrier(const Params& params) {
    return params.choice("base") == 2 && params.choice("energy") == 1;
  }
  void rescale(double s) {
    scale_ = s;
    s_.d_min = d_min_.at(s);
    s_.gain = gain_.at(s);
    s_.eta = eta_.at(s);
  }
  LengthParam d_min_, gain_, eta_;
  double scale_ = 1.0;
  ProjectionSettings s_;
};

}  // namespace bis::controllers

#endif  // BIS_CONTROLLERS_NULLSPACE_NULLSPACE_HPP_
