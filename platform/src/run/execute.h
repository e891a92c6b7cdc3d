// Running a plan's episodes: on threads or in worker processes
// (worker_pool.h), each handed back by its global index, and collected into
// the result file. Apart from the plan (run_plan.h) so that the worker pool,
// which needs the plan, and the executor, which needs the worker pool, do
// not include each other.
#ifndef BIS_HOST_RUN_EXECUTE_H_
#define BIS_HOST_RUN_EXECUTE_H_

#include <mutex>
#include <vector>

#include "bis/result.pb.h"
#include "run/run_plan.h"

namespace bis::host {

/// Runs the episodes `todo` (global indices, see EpisodeKey) of a plan on
/// `options.jobs` threads, or isolated worker processes, and hands each to
/// `finish` with its configuration set. The building block of execute(), shards
/// and MPI ranks.
void run_episodes(const RunPlan& plan, const ExecuteOptions& options,
                  const std::vector<size_t>& todo, const FinishFn& finish);

/// The episodes one process is responsible for, by global index: those
/// already in options.finished at construction, the rest as store() hands
/// them in. Shared by execute(), shards and MPI rank 0.
class EpisodeCollector {
 public:
  /// `indices`: ascending global indices; progress counts against their
  /// number.
  EpisodeCollector(std::vector<size_t> indices, const ExecuteOptions& options,
                   ProgressFn progress);

  /// The indices not finished yet, ascending.
  const std::vector<size_t>& todo() const { return todo_; }
  /// Stores one finished episode, then tells options.on_episode and the
  /// progress. Thread-safe: calls are serialised.
  void store(size_t index, bis::v1::Episode episode);
  /// Appends the episodes to `result` in index order (once, at the end).
  void move_into(bis::v1::ResultFile* result);

 private:
  std::vector<size_t> indices_;
  std::vector<size_t> todo_;
  std::vector<bis::v1::Episode> episodes_;
  const ExecuteOptions& options_;
  ProgressFn progress_;
  size_t done_ = 0;
  std::mutex mutex_;
};

/// Runs every (configuration, scenario, replication) episode and returns the
/// result file, episodes ordered by global index so the content
/// does not depend on `jobs` or isolation. Fills everything but the
/// provenance.
bis::v1::ResultFile execute(const RunPlan& plan, const ExecuteOptions& options,
                            const ProgressFn& progress);

/// execute() on `jobs` threads in this process.
bis::v1::ResultFile execute(const RunPlan& plan, int jobs,
                            const ProgressFn& progress);

}  // namespace bis::host

#endif  // BIS_HOST_RUN_EXECUTE_H_
