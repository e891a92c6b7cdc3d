// The engine behind the correction-based controllers (pfm, sma): for every
// pair whose safety index phi_i is >= 0, add a correction along -L_g phi_i,
// summed over pairs. No constraint is solved, so slack stays 0 and
// solver_status BIS_SOLVER_NOT_RUN.
#ifndef BIS_CONTROLLERS_COMMON_CORRECTION_HPP_
#define BIS_CONTROLLERS_COMMON_CORRECTION_HPP_

#include "bis/energy.hpp"
#include "bis/plugin.hpp"
#include "controllers/common/input_checks.hpp"

namespace bis::controllers {

/// Applies u += correction(in, i, terms_i) for every pair i with phi_i >= 0
/// and fills the diagnostics (critical pair = largest phi; active_constraints
/// = pairs corrected; intervened = 1 when any pair was corrected).
template <class Correction>
void apply_corrections(const ControlInput& in, ControlOutput& out, double d_min,
                       double k, Correction&& correction) {
  check_input(in, false);
  int corrected = 0;
  for (int i = 0; i < in.pair_count(); ++i) {
    const EnergyTerms e = safety_index(in, i, d_min, k);
    if (i == 0 || e.value > out.phi()) {
      out.set_critical_pair(i);
      out.set_phi(e.value);
      out.set_lf_phi(e.lf);
      out.lg_phi = e.lg;
    }
    if (e.value >= 0.0) {
      out.u += correction(i, e);
      ++corrected;
    }
  }
  out.set_active_constraints(corrected);
  out.set_intervened(corrected > 0);
}

}  // namespace bis::controllers

#endif  // BIS_CONTROLLERS_COMMON_CORRECTION_HPP_
