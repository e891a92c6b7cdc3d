#include "single_configuration.h"

#include <gflags/gflags.h>

#include <cstdlib>

#include "command.h"
#include "loader/params.h"
#include "run_options.h"
#include "sim/disturbances.h"

DECLARE_string(scenario);
DECLARE_string(robot);
DECLARE_string(controller);
DECLARE_string(estimation);
DECLARE_string(safety_score);
DECLARE_string(frame_timing);
DECLARE_string(human);
DECLARE_string(human_policy);

namespace bis::tools {

RepeatedFlags take_repeated_flags(std::vector<std::string>* args) {
  RepeatedFlags flags;
  flags.params = take_repeated_flag(args, "param");
  flags.robot_params = take_repeated_flag(args, "robot_param");
  flags.human_params = take_repeated_flag(args, "human_param");
  flags.disturbances = take_repeated_flag(args, "disturbance");
  return flags;
}

host::RunPlan single_configuration_plan(const host::PluginRegistry& registry,
                                        const RepeatedFlags& flags,
                                        bool trace) {
  host::RunPlan plan;
  bis::v1::Options options =
      parse_run_options(FLAGS_estimation, FLAGS_safety_score, FLAGS_human);
  options.set_trace(trace);
  set_frame_timing(FLAGS_frame_timing, &options);
  set_human_policy(FLAGS_human_policy, flags.human_params, &options);
  host::set_options(&plan, options);
  host::ConfigSpec config;
  config.robot = &registry.get(FLAGS_robot, BIS_KIND_ROBOT);
  config.controller = &registry.get(FLAGS_controller, BIS_KIND_CONTROLLER);
  std::vector<std::pair<std::string, std::string>> given;
  for (const auto& p : flags.params)
    given.push_back(host::split_assignment(p, "--param"));
  config.controller_params =
      host::resolve_params(*config.controller, given, "--param");
  given.clear();
  for (const auto& p : flags.robot_params)
    given.push_back(host::split_assignment(p, "--robot_param"));
  config.robot_params =
      host::resolve_params(*config.robot, given, "--robot_param");
  for (const auto& d : flags.disturbances) {
    const auto [name, text] = host::split_assignment(d, "--disturbance");
    char* end = nullptr;
    const double value = std::strtod(text.c_str(), &end);
    if (text.empty() || *end != '\0')
      throw std::invalid_argument("--disturbance: " + name +
                                  ": expected a number, got '" + text + "'");
    host::set_disturbance(&config.disturbances, name, value, "--disturbance");
  }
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
