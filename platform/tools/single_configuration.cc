#include "single_configuration.h"

#include <gflags/gflags.h>

#include "command.h"
#include "loader/params.h"
#include "run_options.h"

DECLARE_string(scenario);
DECLARE_string(robot);
DECLARE_string(controller);
DECLARE_string(estimation);
DECLARE_string(safety_score);
DECLARE_string(frame_timing);
DECLARE_string(human);
DECLARE_string(human_policy);

namespace bis::tools {

host::RunPlan single_configuration_plan(
    const host::PluginRegistry& registry,
    const std::vector<std::string>& params,
    const std::vector<std::string>& robot_params,
    const std::vector<std::string>& human_params, bool trace) {
  host::RunPlan plan;
  bis::v1::Options options =
      parse_run_options(FLAGS_estimation, FLAGS_safety_score, FLAGS_human);
  options.set_trace(trace);
  set_frame_timing(FLAGS_frame_timing, &options);
  set_human_policy(FLAGS_human_policy, human_params, &options);
  host::set_options(&plan, options);
  host::ConfigSpec config;
  config.robot = &registry.get(FLAGS_robot, BIS_KIND_ROBOT);
  config.controller = &registry.get(FLAGS_controller, BIS_KIND_CONTROLLER);
  std::vector<std::pair<std::string, std::string>> given;
  for (const auto& p : params)
    given.push_back(host::split_assignment(p, "--param"));
  config.controller_params =
      host::resolve_params(*config.controller, given, "--param");
  given.clear();
  for (const auto& p : robot_params)
    given.push_back(host::split_assignment(p, "--robot_param"));
  config.robot_params =
      host::resolve_params(*config.robot, given, "--robot_param");
  plan.configs.push_back(config);
  const std::string scen = FLAGS_scenario.empty()
                               ? bundled_scenarios_dir() + "/smoke"
                               : FLAGS_scenario;
  plan.scenarios = host::load_scenarios(
      scen, {.default_interactive = plan.options.interactive,
             .lookahead = plan.options.bis_lookahead});
  // After the scenarios: they may ask for interactive humans with
  // --human=passive.
  if (host::needs_human_agents(plan)) {
    plan.human = host::human_agent(registry, options, "--human_policy");
  } else if (options.has_human_policy()) {
    throw std::invalid_argument(
        "--human_policy: expected --human=interactive or adversarial (or "
        "a scenario whose humans act); no human would use it");
  }
  return plan;
}

}  // namespace bis::tools
