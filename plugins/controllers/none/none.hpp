// none: the baseline, u = u0. It still evaluates the safety index
// phi = d_min^2 - d^2 - k d_dot of every pair and reports the critical pair's
// phi, L_f phi and L_g phi, so that traces show how close the reference
// control came.
#ifndef BIS_CONTROLLERS_NONE_NONE_HPP_
#define BIS_CONTROLLERS_NONE_NONE_HPP_

#include "bis/energy.hpp"
#include "bis/plugin.hpp"
#include "controllers/common/input_checks.hpp"

namespace bis::controllers {

class None {
 public:
  static constexpr const char* kName = "none";
  static constexpr const char* kVersion = "1.0.0";
  static constexpr const char* kSummary =
      "Pass-through baseline u = u0; reports the safety index for traces.";
  static constexpr bis_param_decl kParams[] = {
      real_param("d_min", 2.0, 0.0, 50.0,
                 "Safe distance of the reported safety index (m)."),
      real_param("k", 1.0, 0.0, 100.0,
                 "Gain on d_dot of the reported safety index (s)."),
  };

  explicit None(const Params& params)
      : d_min_(params.real("d_min")), k_(params.real("k")) {}

  void compute_control(const ControlInput& in, ControlOutput& out) {
    check_input(in, false);
    for (int i = 0; i < in.pair_count(); ++i) {
      const EnergyTerms e = safety_index(in, i, d_min_, k_);
      if (i == 0 || e.value > out.phi()) {
        out.set_critical_pair(i);
        out.set_phi(e.value);
        out.set_lf_phi(e.lf);
        out.lg_phi = e.lg;
      }
    }
  }

 private:
  double d_min_, k_;
};

}  // namespace bis::controllers

#endif  // BIS_CONTROLLERS_NONE_NONE_HPP_
