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

/// Ranges of a scenario's numbers, checked by validate_scenario. They are
/// wide (no world of the benchmark comes near them) but bounded, so that
/// squares, products and sums of the world loop stay finite and a typo
/// (1e308, a yaw in degrees) is refused instead of making an obstacle vanish
/// or a plugin fail on a non-finite number it was not the cause of.
/// Seconds per frame: 0.1 ms (10 kHz) to 10 s.
inline constexpr double kMinFramePeriod = 1e-4;
inline constexpr double kMaxFramePeriod = 10;
/// Every coordinate and length (positions, radii, half extents), in m.
inline constexpr double kMaxLength = 1e4;
/// Every velocity component, in m/s.
inline constexpr double kMaxSpeed = 1e4;
/// Every acceleration component, in m/s^2.
inline constexpr double kMaxAcceleration = 1e6;
/// noise.measurement_sigma and noise.control_sigma (>= 0).
inline constexpr double kMaxSigma = 1e3;
/// length_scale: 0 (unset, reads as 1) or within these bounds; also the
/// range of `bis generate --scale`.
inline constexpr double kMinLengthScale = 1e-3;
inline constexpr double kMaxLengthScale = 1e3;
/// A box's yaw, in rad: within [-2 pi, 2 pi].
inline constexpr double kMaxYaw = 2 * 3.14159265358979323846;
/// A waypoint's time, in s (0 to about 115 days).
inline constexpr double kMaxWaypointTime = 1e7;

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

/// A number as validation messages show it: in fixed notation while that is
/// short ("0.0001", "10000000"), else the shortest form that reads back as
/// the same double ("1e+308", "1e-09").
std::string format_value(double value);

/// Checks a scenario's meaning under `rules`; throws FileError naming the
/// file, the field, what was expected and the value found: every enum one of
/// its named values, every number finite and within its range above, exactly
/// one ROBOT, at least one HUMAN or obstacle and at most kMaxEntities of them
/// together, ids unique among agents and obstacles, every shape and path well
/// formed. `bis run`, `bis sweep`, `bis generate` and `bis import-original`
/// all check with it.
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
