// Running episodes in worker processes: a plugin that crashes, aborts or
// hangs costs only its own episode.
//
// The parent starts `jobs` copies of the `bis` binary in its hidden worker
// mode (fork+exec, never a bare fork of the multi-threaded host), sends each
// the plan once and then one (configuration, scenario) task at a time over a
// pipe; the worker answers with the serialised Episode. The parent enforces
// the per-episode time limit, reaps dead workers and starts new ones.
#ifndef BIS_HOST_RUN_WORKER_POOL_H_
#define BIS_HOST_RUN_WORKER_POOL_H_

#include <sys/types.h>

#include <functional>
#include <string>
#include <vector>

#include "run/run_plan.h"

namespace bis::host {

/// The argument that starts the `bis` binary as an episode worker.
inline constexpr const char* kWorkerArgument = "__episode_worker";
/// Prefix of the worker's argument naming its host's process id: the worker
/// ends when that process does (see worker_main).
inline constexpr const char* kWorkerParentArgument = "--host_pid=";
/// Prefix of a worker's argument key=value: one key of the libraries'
/// configuration (loader/plugin_registry.h).
inline constexpr const char* kWorkerConfigArgument = "--library_config=";
/// The worker's descriptors: tasks in, episodes out.
inline constexpr int kWorkerTaskFd = 3;
inline constexpr int kWorkerEpisodeFd = 4;

/// Runs the episodes `todo` (indices configuration * scenarios + scenario)
/// in worker processes and calls `finish(index, episode)` for each, in
/// completion order, from the calling thread. A worker killed by a signal
/// gives its episode status CRASHED ("killed by signal 11 (SIGSEGV)"); one
/// that exceeds options.episode_timeout is killed and gives TIMEOUT.
void run_isolated(const RunPlan& plan, const std::vector<size_t>& todo,
                  const ExecuteOptions& options,
                  const std::function<void(size_t, bis::v1::Episode)>& finish);

/// The worker's side: reads the plan and tasks from `in_fd`, writes
/// episodes to `out_fd`, returns the process exit code (0 at end of input).
/// `plugins` is the --plugins list the parent loaded. The worker is killed
/// when `host_pid` (its parent at spawn time) ends, even by SIGKILL, so no
/// worker outlives its host; it exits at once if the host is already gone.
int worker_main(const std::string& plugins, const LibraryConfig& config,
                int in_fd, int out_fd, pid_t host_pid);

/// "SIGSEGV" for 11, and so on ("signal N" for unknown numbers).
std::string signal_name(int signal);

}  // namespace bis::host

#endif  // BIS_HOST_RUN_WORKER_POOL_H_
