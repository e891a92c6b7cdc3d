// bis falsify's search: for one configuration and one base scenario, the
// plausible motion of its first human that brings it closest to the robot
// (or makes it collide), found by pagmo's CMA-ES or by uniform random
// sampling of the same space, episodes evaluated in batches on threads.
#ifndef BIS_HOST_FALSIFY_SEARCH_H_
#define BIS_HOST_FALSIFY_SEARCH_H_

#include <functional>
#include <string>
#include <vector>

#include "bis/falsification.pb.h"
#include "falsify/human_motion.h"
#include "run/run_plan.h"

namespace bis::host {

/// FalsificationResult.schema_version of the files this build writes.
inline constexpr uint32_t kFalsificationFormatVersion = 1;

/// What the searches of one `bis falsify` share; FalsificationOptions is its
/// record.
struct FalsifySettings {
  std::string optimizer = "cmaes";  // or "random"
  uint32_t budget = 400;            // episodes per search
  double budget_seconds = 0;        // 0: none
  uint64_t seed = 1;
  uint32_t population = 16;
  uint32_t control_points = 8;
  double max_deviation = 0;            // m at length_scale 1; 0: none
  std::string objective = "distance";  // or "deviation"
  double workspace_margin = 2.0;       // m at length_scale 1
  /// "path" (the human's path as an offset from its recording) or
  /// "attacker" (the closed-loop attacker's parameters; the world's human
  /// agent must then hold the attacker policy, falsify/attacker_space.h).
  std::string space = "path";
};

/// Throws std::invalid_argument naming the flag for a setting out of range
/// or a combination the space does not support.
void check_settings(const FalsifySettings& settings);
bis::v1::FalsificationOptions settings_record(const FalsifySettings& settings,
                                              const bis::v1::Options& options);

/// A scenario with its first HUMAN's motion replaced by `rows` and made a
/// replayed human, named `name`: what a candidate runs and a counterexample
/// file holds. Everything else (seed, noise, robot, other entities) is the
/// base scenario's, so `bis run` on it draws the same noise.
bis::v1::Scenario candidate_scenario(
    const bis::v1::Scenario& base, int human,
    const std::vector<bis::v1::PointState>& rows, const std::string& name);

/// The index of a scenario's first HUMAN agent; throws std::invalid_argument
/// when it has none.
int first_human(const bis::v1::Scenario& scenario);

/// Writes a counterexample scenario and returns its name relative to the
/// result's folder.
using CounterexampleWriter =
    std::function<std::string(const bis::v1::Scenario&)>;

/// Runs the search of `world.configs[config]` against `base`. `world` gives
/// the options, the interactive humans' plugins and the noise streams; its
/// scenarios are not used. `progress(evaluations)` after every batch.
/// Deterministic for a seed whatever exec.jobs (episodes are collected by
/// index); not isolated (exec.isolate is ignored): a plugin fault fails the
/// candidate's episode, which scores worst.
bis::v1::Search falsify_one(const RunPlan& world, size_t config,
                            const LoadedScenario& base,
                            const FalsifySettings& settings,
                            const ExecuteOptions& exec,
                            const CounterexampleWriter& write,
                            const std::function<void(size_t)>& progress);

}  // namespace bis::host

#endif  // BIS_HOST_FALSIFY_SEARCH_H_
