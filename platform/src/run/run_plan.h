// Running many episodes: configurations x scenarios, on all cores.
#ifndef BIS_HOST_RUN_RUN_PLAN_H_
#define BIS_HOST_RUN_RUN_PLAN_H_

#include <functional>
#include <string>
#include <vector>

#include "bis/result.pb.h"
#include "loader/params.h"
#include "loader/plugin_registry.h"
#include "scenario/scenario_set.h"
#include "sim/episode.h"

namespace bis::host {

/// One point of a grid: a robot model and a controller with parameters.
struct ConfigSpec {
  const Plugin* robot = nullptr;
  ParamSet robot_params;
  const Plugin* controller = nullptr;
  ParamSet controller_params;
  std::string label;  // display name of the controller; its name if empty
};

/// Everything one run or sweep executes.
struct RunPlan {
  std::vector<ConfigSpec> configs;
  std::vector<LoadedScenario> scenarios;
  EpisodeOptions options;
  HumanAgent human;  // interactive mode only
  bis::v1::Options options_message;
  std::string experiment;  // name, for the result file
};

/// Stable identifier of a configuration, e.g. "ball3d/ssa{d_min=2,eta=1}":
/// parameters in declaration order, only those given explicitly.
std::string configuration_id(const ConfigSpec& config);

/// Called after each finished episode with (done, total).
using ProgressFn = std::function<void(size_t, size_t)>;

/// Runs every (configuration, scenario) episode with `jobs` threads and
/// returns the result file, episodes ordered by configuration then scenario
/// so the content does not depend on `jobs`. Fills everything but the
/// provenance.
bis::v1::ResultFile execute(const RunPlan& plan, int jobs,
                            const ProgressFn& progress);

/// Recomputes the per-configuration means over OK episodes.
void compute_aggregates(bis::v1::ResultFile* result);

/// The human agent of interactive mode built from the bundled plugins
/// (ball2d/ball3d by the robot's workspace, heuristic policy, SSA d_min 1,
/// k 1).
HumanAgent default_human(const PluginRegistry& registry);

}  // namespace bis::host

#endif  // BIS_HOST_RUN_RUN_PLAN_H_
