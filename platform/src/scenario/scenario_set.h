// Loading and validating scenarios.
#ifndef BIS_HOST_SCENARIO_SCENARIO_SET_H_
#define BIS_HOST_SCENARIO_SCENARIO_SET_H_

#include <filesystem>
#include <string>
#include <vector>

#include "bis/scenario.pb.h"

namespace bis::host {

/// Largest frame count a scenario may declare (an hour at 100 fps): a guard
/// against files that would exhaust memory.
inline constexpr uint32_t kMaxFrameCount = 360000;

/// A scenario with the file it came from.
struct LoadedScenario {
  std::filesystem::path path;
  bis::v1::Scenario scenario;
};

/// Checks a scenario's meaning; throws FileError naming the file, the field
/// and what was expected. `needs_recording`: passive humans need a recorded
/// state per frame.
void validate_scenario(const bis::v1::Scenario& scenario,
                       const std::filesystem::path& path, bool needs_recording);

/// Loads one scenario file, or every scenario file (*.txtpb, *.binpb) of a
/// folder in name order; each is validated. An unnamed scenario takes its
/// file's stem as name.
std::vector<LoadedScenario> load_scenarios(const std::filesystem::path& path,
                                           bool needs_recording);

}  // namespace bis::host

#endif  // BIS_HOST_SCENARIO_SCENARIO_SET_H_
