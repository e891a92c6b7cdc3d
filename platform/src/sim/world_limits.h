// The size of the world an episode can hold: a limit of the world loop
// (each entity is one pair of the controller's input), which the scenario
// loader enforces on files before any episode runs.
#ifndef BIS_HOST_SIM_WORLD_LIMITS_H_
#define BIS_HOST_SIM_WORLD_LIMITS_H_

namespace bis::host {

/// Most HUMAN agents and obstacles one scenario may hold together: each is
/// one pair of the controller's input, and so one constraint row of the
/// controllers' QPs (kMaxQpConstraints in bis/qp.hpp).
inline constexpr int kMaxEntities = 32;

}  // namespace bis::host

#endif  // BIS_HOST_SIM_WORLD_LIMITS_H_
