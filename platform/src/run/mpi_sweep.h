// Sweeps across machines on MPI: `mpirun -np N bis sweep ...` in a build
// with BIS_WITH_MPI. Rank 0 hands out chunks of episodes on request (so
// fast and slow machines both stay busy), runs a share itself, gathers the
// episodes and writes the result, which is bit-identical to a single
// process's: each episode's seed depends only on the plan and episodes are
// stored by index.
#ifndef BIS_HOST_RUN_MPI_SWEEP_H_
#define BIS_HOST_RUN_MPI_SWEEP_H_

#include <algorithm>
#include <cstdlib>
#include <string>
#include <vector>

#include "bis/result.pb.h"
#include "run/run_plan.h"

namespace bis::host {

/// Ranks an MPI launcher started this process among, read from the
/// launcher's environment (Open MPI's OMPI_COMM_WORLD_SIZE, PMI_SIZE of
/// MPICH's hydra and Slurm's srun --mpi=pmi2); 1 when not launched by one.
int launcher_world_size();

/// Ranks of this job on this machine (OMPI_COMM_WORLD_LOCAL_SIZE,
/// MPI_LOCALNRANKS), 1 when unknown: the default --jobs of a rank is the
/// machine's cores divided by it.
int launcher_local_size();

/// Whether this build distributes sweeps over MPI (built with BIS_WITH_MPI).
bool mpi_supported();

/// The MPI environment of this process: MPI_Init_thread (funneled: only the
/// constructing thread calls MPI) on construction, MPI_Finalize on
/// destruction. Throws std::runtime_error in a build without MPI.
class MpiSession {
 public:
  MpiSession();
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;

  int rank() const { return rank_; }
  int size() const { return size_; }
  /// A collective: true on every rank when `ok` is true on every rank.
  bool all(bool ok) const;
  /// A collective: the sum of `value` over the ranks, on every rank.
  int sum(int value) const;
  /// A collective: rank 0's `text` on every rank.
  std::string broadcast(const std::string& text) const;
  /// A collective: on rank 0 every rank's `text` in rank order (its own
  /// first); empty on the others. Each text below 2 GiB.
  std::vector<std::string> gather(const std::string& text) const;
  /// Ends every rank of the job with `code` (for errors after the ranks
  /// have started working together, where returning would leave the
  /// others waiting).
  [[noreturn]] void abort(int code) const;

 private:
  int rank_ = 0;
  int size_ = 1;
};

/// Runs every episode of `plan` over the ranks of `session` (a collective)
/// and returns, on rank 0, the result execute() returns; other ranks get an
/// empty result. options.finished, options.on_episode and `progress` are
/// used on rank 0 only, so resuming from rank 0's journal works as in a
/// single process; options.jobs is each rank's own thread count.
bis::v1::ResultFile execute_distributed(const MpiSession& session,
                                        const RunPlan& plan,
                                        const ExecuteOptions& options,
                                        const ProgressFn& progress);

inline int launcher_world_size() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE"}) {
    if (const char* v = std::getenv(name)) return std::max(1, std::atoi(v));
  }
  return 1;
}

inline int launcher_local_size() {
  for (const char* name : {"OMPI_COMM_WORLD_LOCAL_SIZE", "MPI_LOCALNRANKS"}) {
    if (const char* v = std::getenv(name)) return std::max(1, std::atoi(v));
  }
  return 1;
}

}  // namespace bis::host

#endif  // BIS_HOST_RUN_MPI_SWEEP_H_
