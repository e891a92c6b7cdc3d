// bis sweep: every configuration of an experiment on every scenario.
#include <gflags/gflags.h>

#include <chrono>
#include <cstdio>
#include <map>
#include <optional>
#include <thread>

#include "command.h"
#include "execution.h"
#include "experiment/experiment_plan.h"
#include "io/proto_io.h"
#include "results/fingerprint.h"
#include "results/provenance.h"
#include "run/journal.h"
#include "summary.h"

DECLARE_string(plugins);
DECLARE_string(out);
DECLARE_bool(force);
DECLARE_int32(jobs);
DECLARE_string(experiment);
DEFINE_bool(quiet, false, "Print no summary table");
DEFINE_bool(resume, false,
            "Finish an interrupted sweep from its journal (OUT.journal): only "
            "the episodes it lacks are run; the result equals an "
            "uninterrupted run");

namespace bis::tools {
namespace {

// Journaling of one sweep: where the journal goes and whether to continue
// an existing one.
struct JournalRequest {
  std::filesystem::path path;  // empty: no journal
  bool resume = false;
};

bis::v1::ResultFile sweep(const std::string& experiment,
                          const std::string& plugins, int jobs,
                          const std::string& reusable,
                          const JournalRequest& journaling) {
  const auto t0 = std::chrono::steady_clock::now();
  host::ExecuteOptions exec = execution_options(plugins, jobs);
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
  std::optional<host::Journal> journal;
  if (!journaling.path.empty()) {
    std::error_code ec;
    if (journaling.resume && std::filesystem::exists(journaling.path, ec)) {
      const size_t total = plan.configs.size() * plan.scenarios.size();
      journal.emplace(host::Journal::resume(journaling.path, fingerprint, total,
                                            &exec.finished));
      std::fprintf(stderr, "resuming from %s: %zu of %zu episodes done\n",
                   journaling.path.c_str(), exec.finished.size(), total);
    } else {
      journal.emplace(host::Journal::create(journaling.path, fingerprint));
    }
    exec.on_episode = [&](size_t k, const bis::v1::Episode& e) {
      journal->append(k, e);
    };
  }
  Progress progress("sweep " + plan.experiment);
  auto result = host::execute(
      plan, exec, [&](size_t d, size_t n) { progress.update(d, n); });
  progress.finish();
  if (journal) journal->sync();
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0)
          .count();
  host::fill_provenance(result.mutable_provenance(),
                        host::plugins_used(registry, result), jobs,
                        command_line(), wall);
  result.mutable_provenance()->set_input_fingerprint(fingerprint);
  return result;
}

// "2 FAILED, 1 CRASHED" for the episodes that are not OK (empty if none).
std::string not_ok_summary(const bis::v1::ResultFile& result) {
  std::map<int, int> counts;
  for (const auto& e : result.episodes())
    if (e.status() != bis::v1::Episode::OK) ++counts[e.status()];
  std::string out;
  for (const auto& [status, n] : counts) {
    if (!out.empty()) out += ", ";
    out += std::to_string(n) + " " +
           bis::v1::Episode::Status_Name(
               static_cast<bis::v1::Episode::Status>(status));
  }
  return out;
}

}  // namespace

int jobs_or_cores(int jobs) {
  return jobs > 0 ? jobs
                  : static_cast<int>(
                        std::max(1u, std::thread::hardware_concurrency()));
}

bis::v1::ResultFile sweep_experiment(const std::string& experiment,
                                     const std::string& plugins, int jobs,
                                     const std::string& reusable) {
  return sweep(experiment, plugins, jobs, reusable, JournalRequest{});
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
    JournalRequest journaling{host::Journal::path_for(FLAGS_out), FLAGS_resume};
    if (!FLAGS_resume && !FLAGS_force &&
        std::filesystem::exists(journaling.path, ec))
      throw host::FileError(journaling.path.string() +
                            ": journal of an interrupted sweep (pass --resume "
                            "to finish it, or --force to start over)");
    const int jobs = jobs_or_cores(FLAGS_jobs);
    const auto result =
        sweep(FLAGS_experiment, FLAGS_plugins, jobs, "", journaling);
    host::write_proto(FLAGS_out, result, FLAGS_force);
    std::filesystem::remove(journaling.path, ec);
    if (!FLAGS_quiet) print_summary(result, stdout);
    const std::string not_ok = not_ok_summary(result);
    if (!not_ok.empty())
      std::fprintf(stderr, "bis sweep: %s episodes (reasons in the result)\n",
                   not_ok.c_str());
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
