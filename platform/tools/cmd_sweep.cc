// bis sweep: every configuration of an experiment on every scenario, in one
// process, as one shard of N (--shard i/N), or over the ranks of mpirun.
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
#include "results/result_format.h"
#include "run/execute.h"
#include "run/journal.h"
#include "run/mpi_sweep.h"
#include "run/shard.h"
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
DECLARE_string(shard);

namespace bis::tools {
namespace {

// Journaling of one sweep: where the journal goes and whether to continue
// an existing one.
struct JournalRequest {
  std::filesystem::path path;  // empty: no journal
  bool resume = false;
};

// The inputs of a sweep, loaded and checked. Built in place: the plan
// points into the registry.
struct Loaded {
  Loaded(const std::string& experiment, const std::string& plugins)
      : registry(host::load_plugins(plugins)),
        plan(host::load_experiment(experiment, registry)),
        manifest(host::input_manifest(experiment, plan)),
        fingerprint(host::fingerprint_of(manifest)) {}
  host::PluginRegistry registry;
  host::RunPlan plan;
  host::InputManifest manifest;
  std::string fingerprint;
};

// How one process takes part: alone, as a shard, or as an MPI rank.
struct Part {
  std::optional<host::ShardSpec> shard;
  const host::MpiSession* mpi = nullptr;
};

// Opens (or resumes) the journal in `journal` and hooks it to the episodes
// as they end.
void open_journal(const JournalRequest& journaling,
                  const std::string& fingerprint, size_t total,
                  host::ExecuteOptions* exec,
                  std::optional<host::Journal>* journal) {
  if (journaling.path.empty()) return;
  std::error_code ec;
  // A link counts as there (and resume refuses it): it is never followed.
  if (journaling.resume &&
      std::filesystem::exists(
          std::filesystem::symlink_status(journaling.path, ec))) {
    journal->emplace(host::Journal::resume(journaling.path, fingerprint, total,
                                           &exec->finished));
    std::fprintf(stderr, "resuming from %s: %zu episodes done\n",
                 journaling.path.c_str(), exec->finished.size());
  } else {
    journal->emplace(
        host::Journal::create(journaling.path, fingerprint, FLAGS_force));
  }
  exec->on_episode = [&j = **journal](size_t k, const bis::v1::Episode& e) {
    j.append(k, e);
  };
}

// Runs the loaded sweep (this process's part of it) and fills the
// provenance. On MPI ranks other than 0 the result is empty.
bis::v1::ResultFile run_loaded(Loaded& in, const std::string& plugins, int jobs,
                               const JournalRequest& journaling,
                               const Part& part) {
  const auto t0 = std::chrono::steady_clock::now();
  host::ExecuteOptions exec = execution_options(plugins, jobs);
  const bool root = part.mpi == nullptr || part.mpi->rank() == 0;
  const size_t total = total_episodes(in.plan);
  // A shard's journal holds only its own part: its fingerprint says which.
  const std::string journal_fingerprint =
      (part.shard ? in.fingerprint + " shard " + host::shard_name(*part.shard)
                  : in.fingerprint) +
      "\n" + host::manifest_text(in.manifest);
  std::optional<host::Journal> journal;
  if (root)
    open_journal(journaling, journal_fingerprint, total, &exec, &journal);
  std::string what = "sweep " + in.plan.experiment;
  if (part.shard) what += " shard " + host::shard_name(*part.shard);
  if (part.mpi != nullptr)
    what += " on " + std::to_string(part.mpi->size()) + " ranks";
  Progress progress(what);
  auto on_progress = [&](size_t d, size_t n) { progress.update(d, n); };
  bis::v1::ResultFile result;
  if (part.mpi != nullptr) {
    result = host::execute_distributed(*part.mpi, in.plan, exec, on_progress);
  } else if (part.shard) {
    result = host::execute_shard(in.plan, exec, *part.shard, on_progress);
  } else {
    result = host::execute(in.plan, exec, on_progress);
  }
  // A collective: every rank takes part before the others return.
  const int all_jobs = part.mpi != nullptr ? part.mpi->sum(jobs) : jobs;
  if (!root) return result;
  progress.finish();
  if (journal) journal->sync();
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0)
          .count();
  host::fill_provenance(result.mutable_provenance(),
                        host::plugins_used(in.registry, result, in.plan.human),
                        all_jobs, command_line(), wall);
  result.mutable_provenance()->set_input_fingerprint(in.fingerprint);
  host::store_manifest(in.manifest, result.mutable_provenance());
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

// Refuses to replace a result or an interrupted sweep's journal unasked.
JournalRequest check_outputs() {
  // Links (dangling ones too) count as existing files: none is followed.
  const auto there = [](const std::filesystem::path& p) {
    std::error_code ec;
    return std::filesystem::exists(std::filesystem::symlink_status(p, ec));
  };
  if (!FLAGS_force && there(FLAGS_out))
    throw host::FileError(FLAGS_out +
                          ": already exists (pass --force to replace it)");
  JournalRequest journaling{host::Journal::path_for(FLAGS_out), FLAGS_resume};
  if (!FLAGS_resume && !FLAGS_force && there(journaling.path))
    throw host::FileError(journaling.path.string() +
                          ": journal of an interrupted sweep (pass --resume "
                          "to finish it, or --force to start over)");
  return journaling;
}

// Writes the result, drops the journal and tells what was done.
void finish_sweep(const bis::v1::ResultFile& result,
                  const JournalRequest& journaling, int jobs) {
  const std::string what =
      result.has_shard() ? "partial result (shard " +
                               host::shard_name({result.shard().index(),
                                                 result.shard().count()}) +
                               ")"
                         : std::string("result");
  host::write_result(FLAGS_out, result, FLAGS_force);
  std::error_code ec;
  std::filesystem::remove(journaling.path, ec);
  if (!FLAGS_quiet && !result.has_shard()) print_summary(result, stdout);
  const std::string not_ok = not_ok_summary(result);
  if (!not_ok.empty()) {
    std::fprintf(stderr, "bis sweep: %s episodes (reasons in the result)\n",
                 not_ok.c_str());
    // The first reason, so a sweep that could not run (a worker refusing
    // swapped code, a plugin failing everywhere) says why at once.
    for (const auto& e : result.episodes()) {
      if (e.status() == bis::v1::Episode::OK) continue;
      const auto& c =
          result.configurations(static_cast<int>(e.configuration()));
      std::fprintf(stderr, "bis sweep: the first, %s on %s: %s\n",
                   c.id().c_str(), e.scenario().c_str(), e.reason().c_str());
      break;
    }
  }
  std::printf(
      "%d episodes of %d configurations in %.2f s (%d jobs); "
      "%s written to %s\n",
      result.episodes_size(), result.configurations_size(),
      result.provenance().wall_seconds(), jobs, what.c_str(),
      FLAGS_out.c_str());
}

// One rank of `mpirun -np N bis sweep`. Input errors are agreed on by all
// ranks before any work, so every rank exits 2 together; after that an
// error ends the whole job.
int run_sweep_mpi(int jobs_flag) {
  host::MpiSession mpi;
  const bool root = mpi.rank() == 0;
  const std::string who =
      mpi.size() > 1 ? "bis sweep (rank " + std::to_string(mpi.rank()) + "): "
                     : "bis sweep: ";
  std::string error;
  JournalRequest journaling;
  std::optional<Loaded> in;
  try {
    if (root) journaling = check_outputs();
    in.emplace(FLAGS_experiment, FLAGS_plugins);
  } catch (const std::exception& e) {
    error = e.what();
  }
  if (!mpi.all(error.empty())) {
    if (!error.empty())
      std::fprintf(stderr, "%s%s\n", who.c_str(), error.c_str());
    return kExitUsage;
  }
  const std::string root_manifest =
      mpi.broadcast(host::manifest_text(in->manifest));
  const bool same = root_manifest == host::manifest_text(in->manifest);
  if (!mpi.all(same)) {
    if (!same) {
      host::InputManifest theirs;
      host::parse_manifest(root_manifest, &theirs);
      std::fprintf(stderr,
                   "%sinputs differ from rank 0's (%s): every rank needs the "
                   "same bis build, plugins, experiment and scenarios\n",
                   who.c_str(),
                   host::manifest_change(theirs, in->manifest).c_str());
    }
    return kExitUsage;
  }
  // One thread per core of this machine, shared by its ranks.
  const int jobs =
      jobs_flag > 0
          ? jobs_flag
          : std::max(1, jobs_or_cores(0) / host::launcher_local_size());
  try {
    const auto result =
        run_loaded(*in, FLAGS_plugins, jobs, journaling, Part{{}, &mpi});
    if (root) finish_sweep(result, journaling, result.provenance().jobs());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s%s\n", who.c_str(), e.what());
    mpi.abort(kExitUsage);
  }
  return kExitOk;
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
  Loaded in(experiment, plugins);
  if (!reusable.empty() && std::filesystem::exists(reusable)) {
    bis::v1::ResultFile old;
    try {
      host::read_result(reusable, &old);
    } catch (const std::exception&) {
      old.Clear();  // unreadable: run again
    }
    if (old.provenance().input_fingerprint() == in.fingerprint &&
        !old.has_shard()) {
      std::fprintf(stderr, "reusing %s (same inputs: %s)\n", reusable.c_str(),
                   in.fingerprint.c_str());
      return old;
    }
    // A stored result of other inputs is run again; say which input changed.
    const std::string change =
        old.provenance().inputs_size() > 0
            ? host::manifest_change(host::stored_manifest(old.provenance()),
                                    in.manifest)
            : std::string();
    if (!change.empty())
      std::fprintf(stderr, "rerunning %s: %s\n", reusable.c_str(),
                   change.c_str());
  }
  return run_loaded(in, plugins, jobs, JournalRequest{}, Part{});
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
  const int ranks = host::launcher_world_size();
  if (ranks > 1 && !FLAGS_shard.empty()) {
    std::fprintf(stderr,
                 "bis sweep: --shard splits a sweep for separate jobs; under "
                 "mpirun (%d ranks) the ranks share the work already: drop "
                 "one of the two\n",
                 ranks);
    return kExitUsage;
  }
  if (ranks > 1) {
    if (!host::mpi_supported()) {
      std::fprintf(stderr,
                   "bis sweep: started by an MPI launcher with %d ranks, but "
                   "this bis was built without MPI (configure with "
                   "-DBIS_WITH_MPI=ON), so each rank would run the whole "
                   "sweep; use --shard i/N for separate jobs instead\n",
                   ranks);
      return kExitUsage;
    }
    return run_sweep_mpi(FLAGS_jobs);
  }
  try {
    Part part;
    if (!FLAGS_shard.empty())
      part.shard = host::parse_shard(FLAGS_shard, "--shard");
    const JournalRequest journaling = check_outputs();
    const int jobs = jobs_or_cores(FLAGS_jobs);
    Loaded in(FLAGS_experiment, FLAGS_plugins);
    const auto result = run_loaded(in, FLAGS_plugins, jobs, journaling, part);
    finish_sweep(result, journaling, jobs);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bis sweep: %s\n", e.what());
    return kExitUsage;
  }
  return kExitOk;
}

}  // namespace bis::tools
