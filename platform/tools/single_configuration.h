// The plan of one configuration from the flags bis run and bis falsify
// share: --robot, --controller, --param, --robot_param, --scenario,
// --estimation, --safety_score, --human, --human_policy, --human_param and
// --disturbance.
#ifndef BIS_TOOLS_SINGLE_CONFIGURATION_H_
#define BIS_TOOLS_SINGLE_CONFIGURATION_H_

#include <string>
#include <vector>

#include "loader/plugin_registry.h"
#include "run/run_plan.h"

namespace bis::tools {

/// The name=value texts of the repeated flags, in their order.
struct RepeatedFlags {
  std::vector<std::string> params;        ///< --param
  std::vector<std::string> robot_params;  ///< --robot_param
  std::vector<std::string> human_params;  ///< --human_param
  std::vector<std::string> disturbances;  ///< --disturbance
};

/// Takes the repeated flags out of `args` (what is left is not a flag of
/// this kind).
RepeatedFlags take_repeated_flags(std::vector<std::string>* args);

/// Throws (std::invalid_argument, FileError) naming the flag or file for
/// anything unusable.
host::RunPlan single_configuration_plan(const host::PluginRegistry& registry,
                                        const RepeatedFlags& flags, bool trace);

}  // namespace bis::tools

#endif  // BIS_TOOLS_SINGLE_CONFIGURATION_H_
