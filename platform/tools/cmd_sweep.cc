// bis sweep: every configuration of an experiment on every scenario.
#include <gflags/gflags.h>

#include <chrono>
#include <cstdio>
#include <thread>

#include "command.h"
#include "experiment/experiment_plan.h"
#include "io/proto_io.h"
#include "results/fingerprint.h"
#include "results/provenance.h"
#include "summary.h"

DECLARE_string(plugins);
DECLARE_string(out);
DECLARE_bool(force);
DECLARE_int32(jobs);
DECLARE_string(experiment);
DEFINE_bool(quiet, false, "Print no summary table");

namespace bis::tools {

int jobs_or_cores(int jobs) {
  return jobs > 0 ? jobs
                  : static_cast<int>(
                        std::max(1u, std::thread::hardware_concurrency()));
}

bis::v1::ResultFile sweep_experiment(const std::string& experiment,
                                     const std::string& plugins, int jobs,
                                     const std::string& reusable) {
  const auto t0 = std::chrono::steady_clock::now();
  auto registry = host::load_plugins(plugins);
  host::RunPlan plan = host::load_experiment(experiment, registry);
  const std::string fingerprint = host::input_fingerprint(experiment, plan);
  if (!reusable.empty() && std::filesystem::exists(reusable)) {
    bis::v1::ResultFile old;
    try {
      host::read_proto(reusable, &old);
    } catch (const std::exception&) {
      old.Clear();  // unreadable: run again
    }
    if (old.provenance().input_fingerprint() == fingerprint) {
      std::fprintf(stderr, "reusing %s (same inputs: %s)\n", reusable.c_str(),
                   fingerprint.c_str());
      return old;
    }
  }
  Progress progress("sweep " + plan.experiment);
  auto result = host::execute(
      plan, jobs, [&](size_t d, size_t n) { progress.update(d, n); });
  progress.finish();
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0)
          .count();
  host::fill_provenance(result.mutable_provenance(),
                        host::plugins_used(registry, result), jobs,
                        command_line(), wall);
  result.mutable_provenance()->set_input_fingerprint(fingerprint);
  return result;
}

int run_sweep(const std::vector<std::string>& args) {
  if (!args.empty()) {
    std::fprintf(stderr, "bis sweep: unexpected argument '%s'\n",
                 args[0].c_str());
    return kExitUsage;
  }
  if (FLAGS_experiment.empty() || FLAGS_out.empty()) {
    std::fprintf(stderr,
                 "bis sweep: expected --experiment=FILE and --out=FILE\n");
    return kExitUsage;
  }
  try {
    std::error_code ec;
    if (!FLAGS_force && std::filesystem::exists(FLAGS_out, ec))
      throw host::FileError(FLAGS_out +
                            ": already exists (pass --force to replace it)");
    const int jobs = jobs_or_cores(FLAGS_jobs);
    const auto result =
        sweep_experiment(FLAGS_experiment, FLAGS_plugins, jobs, "");
    host::write_proto(FLAGS_out, result, FLAGS_force);
    if (!FLAGS_quiet) print_summary(result, stdout);
    std::printf(
        "%d episodes of %d configurations in %.2f s (%d jobs); "
        "result written to %s\n",
        result.episodes_size(), result.configurations_size(),
        result.provenance().wall_seconds(), jobs, FLAGS_out.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bis sweep: %s\n", e.what());
    return kExitUsage;
  }
  return kExitOk;
}

}  // namespace bis::tools
