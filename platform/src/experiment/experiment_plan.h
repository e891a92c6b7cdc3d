// Turning an experiment file into the configurations and scenarios to run.
#ifndef BIS_HOST_EXPERIMENT_EXPERIMENT_PLAN_H_
#define BIS_HOST_EXPERIMENT_EXPERIMENT_PLAN_H_

#include <filesystem>

#include "bis/experiment.pb.h"
#include "loader/plugin_registry.h"
#include "run/run_plan.h"

namespace bis::host {

/// Expands `experiment` (read from `path`): each robot grid point x each
/// controller grid point x each point of the disturbance axes (on top of
/// options.disturbances; ConfigSpec.disturbances), in file order with the
/// last axis varying fastest.
/// Every plugin name and parameter value is checked first, and every
/// baseline (a controller grid's: the label of another method of the
/// experiment, the same for every grid of one method; none on a robot
/// grid); an error names the file, the field and what was expected
/// (ParamError, LoadError or FileError). Scenarios load from the folder named
/// relative to the file.
RunPlan plan_experiment(const bis::v1::Experiment& experiment,
                        const std::filesystem::path& path,
                        const PluginRegistry& registry);

/// Reads and plans an experiment file.
RunPlan load_experiment(const std::filesystem::path& path,
                        const PluginRegistry& registry);

}  // namespace bis::host

#endif  // BIS_HOST_EXPERIMENT_EXPERIMENT_PLAN_H_
