// The plan of one configuration from the flags bis run and bis falsify
// share: --robot, --controller, --param, --robot_param, --scenario,
// --estimation, --safety_score, --human, --human_policy and --human_param.
#ifndef BIS_TOOLS_SINGLE_CONFIGURATION_H_
#define BIS_TOOLS_SINGLE_CONFIGURATION_H_

#include <string>
#include <vector>

#include "loader/plugin_registry.h"
#include "run/run_plan.h"

namespace bis::tools {

/// `params`, `robot_params` and `human_params` are the name=value texts of
/// the repeated --param, --robot_param and --human_param flags. Throws
/// (std::invalid_argument, FileError) naming the flag or file for anything
/// unusable.
host::RunPlan single_configuration_plan(
    const host::PluginRegistry& registry,
    const std::vector<std::string>& params,
    const std::vector<std::string>& robot_params,
    const std::vector<std::string>& human_params, bool trace);

}  // namespace bis::tools

#endif  // BIS_TOOLS_SINGLE_CONFIGURATION_H_
