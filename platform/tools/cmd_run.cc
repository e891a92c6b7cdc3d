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
#include "single_configuration.h"
#include "summary.h"

DECLARE_string(plugins);
DEFINE_bool(trace, false,
            "Record per-frame traces (states, u0, u, d, d_dot, phi, alpha, "
            "beta, mu, gamma, I_A, I_B)");
DECLARE_string(out);
DECLARE_bool(force);
DECLARE_int32(jobs);

namespace bis::tools {

int run_run(const std::vector<std::string>& raw_args) {
  std::vector<std::string> args = raw_args;
  const RepeatedFlags flags = take_repeated_flags(&args);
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
    host::RunPlan plan =
        single_configuration_plan(registry, flags, FLAGS_trace);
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
