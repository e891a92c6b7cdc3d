// Loading and validating scenarios.
#ifndef BIS_HOST_SCENARIO_SCENARIO_SET_H_
#define BIS_HOST_SCENARIO_SCENARIO_SET_H_

#include <filesystem>
#include <string>
#include <vector>

#include "bis/scenario.pb.h"
#include "sim/world_limits.h"

namespace bis::host {

/// Largest frame count a scenario may declare (an hour at 100 fps): a guard
/// against files that would exhaust memory.
inline constexpr uint32_t kMaxFrameCount = 360000;

/// A scenario with the file it came from.
struct LoadedScenario {
  std::filesystem::path path;
  bis::v1::Scenario scenario;
};

/// What an experiment's options demand of its scenarios.
struct ScenarioRules {
  /// Options.human_mode INTERACTIVE: a HUMAN whose behaviour is unspecified
  /// acts instead of replaying its recording (and so needs none). Otherwise
  /// it replays and needs a recorded state per frame, as a REPLAYED one
  /// always does.
  bool default_interactive = false;
  /// Options.frame_timing BIS_LOOKAHEAD: every HUMAN must replay (an
  /// interactive one has no recording to look one frame ahead in).
  bool lookahead = false;
};

/// Checks a scenario's meaning under `rules`; throws FileError naming the
/// file, the field and what was expected: exactly one ROBOT, at least one
/// HUMAN or obstacle and at most kMaxEntities of them together, ids unique
/// among agents and obstacles, every shape and path well formed.
void validate_scenario(const bis::v1::Scenario& scenario,
                       const std::filesystem::path& path,
                       const ScenarioRules& rules);

/// Loads one scenario file, or every scenario file (*.txtpb, *.binpb) of a
/// folder in name order; each is validated under `rules`. An unnamed
/// scenario takes its file's stem as name.
std::vector<LoadedScenario> load_scenarios(const std::filesystem::path& path,
                                           const ScenarioRules& rules);

}  // namespace bis::host

#endif  // BIS_HOST_SCENARIO_SCENARIO_SET_H_
