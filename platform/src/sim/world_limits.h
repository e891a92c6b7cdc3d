// The size of the world an episode can hold: a limit of the world loop
// (each entity is one pair of the controller's input), which the scenario
// loader enforces on files before any episode runs.
#ifndef BIS_HOST_SIM_WORLD_LIMITS_H_
#define BIS_HOST_SIM_WORLD_LIMITS_H_

#include "bis/plugin_abi.h"

namespace bis::host {

/// Most HUMAN agents and obstacles one scenario may hold together: each is
/// one pair of the controller's input (the ABI's BIS_MAX_PAIRS), and so one
/// constraint row of the controllers' QPs (BIS_MAX_CONSTRAINTS).
inline constexpr int kMaxEntities = static_cast<int>(BIS_MAX_PAIRS);
static_assert(BIS_MAX_PAIRS <= BIS_MAX_CONSTRAINTS,
              "every pair can be a constraint of one projection");

}  // namespace bis::host

#endif  // BIS_HOST_SIM_WORLD_LIMITS_H_
