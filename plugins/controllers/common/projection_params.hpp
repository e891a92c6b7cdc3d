// Parameter declarations shared by the optimization-based controllers, so
// that ssa, bfm, sss and unified name and document them identically.
#ifndef BIS_CONTROLLERS_COMMON_PROJECTION_PARAMS_HPP_
#define BIS_CONTROLLERS_COMMON_PROJECTION_PARAMS_HPP_

#include "bis/plugin.hpp"
#include "controllers/common/energy_projection.hpp"

namespace bis::controllers {

/// `bounded`: false = project onto the half-spaces only (the host clips to
/// the limits afterwards, as BIS); true = the exact QP with the box limits.
inline constexpr bis_param_decl kBoundedParam = bool_param(
    "bounded", false,
    "Solve the exact QP with the box u_min <= u <= u_max (else host clips).");

/// `fallback`: what an infeasible problem returns (reported as infeasible).
inline constexpr bis_param_decl kFallbackParam = choice_param(
    "fallback", 0, 2, kFallbackChoices,
    "If infeasible: clipped_projection (relax box, then other pairs) or "
    "reference (u0).");

/// Reads `bounded` and `fallback` into settings.
inline void read_projection_params(const Params& params,
                                   ProjectionSettings& settings) {
  settings.bounded = params.flag("bounded");
  settings.fallback = static_cast<Fallback>(params.choice("fallback"));
}

}  // namespace bis::controllers

#endif  // BIS_CONTROLLERS_COMMON_PROJECTION_PARAMS_HPP_
