// none: the baseline, u = u0. It still evaluates the safety index
// phi = d_min^2 - d^2 - k d_dot of every pair and reports the critical pair's
// phi, L_f phi and L_g phi, so that traces show how close the reference
// control came. In a scaled world the defaults of d_min (m) and k (m s)
// follow the scenario's length_scale (bis::LengthParam), as the methods' do.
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
                 "Gain on d_dot of the reported safety index (m s)."),
  };

  explicit None(const Params& params)
      : d_min_(params, "d_min", 1), k_(params, "k", 1) {}

  void compute_control(const ControlInput& in, ControlOutput& out) {
    check_input(in, false);
    const double s = in.length_scale();
    const double d_min = d_min_.at(s), k = k_.at(s);
    for (int i = 0; i < in.pair_count(); ++i) {
      const EnergyTerms e = safety_index(in, i, d_min, k);
      if (i == 0 || e.value > out.phi()) {
        out.set_critical_pair(i);
        out.set_phi(e.value);
        out.set_lf_phi(e.lf);
        out.lg_phi = e.lg;
      }
    }
  }

 private:
  LengthParam d_min_, k_;
};

}  // namespace bis::controllers

#endif  // BIS_CONTROLLERS_NONE_NONE_HPP_
