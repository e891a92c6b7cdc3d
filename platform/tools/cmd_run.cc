// bis run: one robot model, one controller, a scenario (set) -> a result.
#include <gflags/gflags.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <thread>

#include "command.h"
#include "execution.h"
#include "io/proto_io.h"
#include "loader/params.h"
#include "loader/plugin_registry.h"
#include "results/fingerprint.h"
#include "results/provenance.h"
#include "results/result_format.h"
#include "run/execute.h"
#include "run_options.h"
#include "summary.h"

DECLARE_string(plugins);
DEFINE_string(scenario, "",
              "Scenario file or folder (default: the bundled smoke set)");
DEFINE_string(robot, "ball3d", "Robot model plugin");
DEFINE_string(controller, "none", "Controller plugin");
DEFINE_bool(trace, false,
            "Record per-frame traces (states, u0, u, d, d_dot, phi, alpha, "
            "beta, mu, gamma, I_A, I_B)");
DECLARE_string(out);
DECLARE_bool(force);
DECLARE_int32(jobs);
DEFINE_string(estimation, "kalman",
              "What controllers see: kalman (estimates, the paper) or "
              "ground_truth (the original benchmark)");
DEFINE_string(safety_score, "bis",
              "Safety score: bis (approaching frames) or paper");
DEFINE_string(human, "passive",
              "Human: passive (replays its recording) or interactive");

namespace bis::tools {

int run_run(const std::vector<std::string>& raw_args) {
  std::vector<std::string> args = raw_args;
  const auto params = take_repeated_flag(&args, "param");
  const auto robot_params = take_repeated_flag(&args, "robot_param");
  const auto disturbances = take_repeated_flag(&args, "disturbance");
  if (!args.empty()) {
    std::fprintf(stderr, "bis run: unexpected argument '%s'\n",
                 args[0].c_str());
    return kExitUsage;
  }
  const auto t0 = std::chrono::steady_clock::now();
  if (FLAGS_out.empty()) FLAGS_out = "run.binpb";
  try {
    const int jobs = FLAGS_jobs > 0
                         ? FLAGS_jobs
                         : static_cast<int>(std::max(
                               1u, std::thread::hardware_concurrency()));
    const host::ExecuteOptions exec = execution_options(FLAGS_plugins, jobs);
    auto registry = host::load_plugins(FLAGS_plugins);
    host::RunPlan plan;
    bis::v1::Options options =
        parse_run_options(FLAGS_estimation, FLAGS_safety_score, FLAGS_human);
    options.set_trace(FLAGS_trace);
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
    for (const auto& d : disturbances) {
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
    if (host::needs_human_agents(plan))
      plan.human = host::default_human(registry);
    plan.experiment = "run";
    std::error_code ec;
    if (!FLAGS_force && std::filesystem::exists(FLAGS_out, ec))
      throw host::FileError(FLAGS_out +
                            ": already exists (pass --force to replace it)");
    Progress progress("run");
    auto result = host::execute(
        plan, exec, [&](size_t d, size_t n) { progress.update(d, n); });
    progress.finish();
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0)
            .count();
    host::fill_provenance(result.mutable_provenance(),
                          host::plugins_used(registry, result, plan.human),
                          jobs, command_line(), wall);
    // What replay needs to find the scenario files again by their content.
    const host::InputManifest inputs = host::input_manifest({}, plan);
    result.mutable_provenance()->set_input_fingerprint(
        host::fingerprint_of(inputs));
    host::store_manifest(inputs, result.mutable_provenance());
    host::write_result(FLAGS_out, result, FLAGS_force);
    print_summary(result, stdout);
    std::printf("%zu episodes in %.2f s; result written to %s\n",
                static_cast<size_t>(result.episodes_size()), wall,
                FLAGS_out.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bis run: %s\n", e.what());
    return kExitUsage;
  }
  return kExitOk;
}

}  // namespace bis::tools
