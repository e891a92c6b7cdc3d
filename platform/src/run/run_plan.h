// Running many episodes: configurations x scenarios, on all cores.
#ifndef BIS_HOST_RUN_RUN_PLAN_H_
#define BIS_HOST_RUN_RUN_PLAN_H_

#include <filesystem>
#include <functional>
#include <mutex>
#include <string>
#include <unordered_map>
#include <vector>

#include "bis/result.pb.h"
#include "loader/params.h"
#include "loader/plugin_registry.h"
#include "scenario/scenario_set.h"
#include "sim/episode.h"

namespace bis::host {

/// One point of a grid: a robot model and a controller with parameters.
struct ConfigSpec {
  const Plugin* robot = nullptr;
  ParamSet robot_params;
  const Plugin* controller = nullptr;
  ParamSet controller_params;
  std::string label;  // display name of the controller; its name if empty
};

/// Everything one run or sweep executes.
struct RunPlan {
  std::vector<ConfigSpec> configs;
  std::vector<LoadedScenario> scenarios;
  EpisodeOptions options;
  HumanAgent human;  // interactive mode only
  bis::v1::Options options_message;
  std::string experiment;  // name, for the result file
};

/// Stable identifier of a configuration, e.g. "ball3d/ssa{d_min=2,eta=1}":
/// parameters in declaration order, only those given explicitly.
std::string configuration_id(const ConfigSpec& config);

/// Called after each finished episode with (done, total).
using ProgressFn = std::function<void(size_t, size_t)>;

/// How `execute` runs the episodes.
struct ExecuteOptions {
  /// Worker threads, or worker processes when isolated.
  int jobs = 1;
  /// Runs each episode in a worker process (the `bis` binary in its hidden
  /// worker mode) so a plugin that crashes or hangs costs only its episode:
  /// CRASHED with the signal, or TIMEOUT after `episode_timeout` seconds.
  bool isolate = false;
  std::filesystem::path worker_binary;  // the `bis` binary
  std::string plugins;                  // what workers load (--plugins)
  double episode_timeout = 60;
  /// Episodes already finished (e.g. from a journal), by index
  /// (configuration * scenario count + scenario); they are not run again.
  std::unordered_map<size_t, bis::v1::Episode> finished;
  /// Called with (index, episode) after each episode that was run, one call
  /// at a time.
  std::function<void(size_t, const bis::v1::Episode&)> on_episode;
};

/// Stores one finished episode by its global index; called once per
/// episode, one call at a time.
using FinishFn = std::function<void(size_t, bis::v1::Episode)>;

/// Runs the episodes `todo` (global indices: configuration * scenario count
/// + scenario) of a plan on `options.jobs` threads, or isolated worker
/// processes, and hands each to `finish` with its configuration set. The
/// building block of execute(), shards and MPI ranks.
void run_episodes(const RunPlan& plan, const ExecuteOptions& options,
                  const std::vector<size_t>& todo, const FinishFn& finish);

/// 0 .. configurations x scenarios - 1: every episode of a plan.
std::vector<size_t> all_episode_indices(const RunPlan& plan);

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

/// Runs every (configuration, scenario) episode and returns the result
/// file, episodes ordered by configuration then scenario so the content
/// does not depend on `jobs` or isolation. Fills everything but the
/// provenance.
bis::v1::ResultFile execute(const RunPlan& plan, const ExecuteOptions& options,
                            const ProgressFn& progress);

/// execute() on `jobs` threads in this process.
bis::v1::ResultFile execute(const RunPlan& plan, int jobs,
                            const ProgressFn& progress);

/// The result file without episodes and aggregates: experiment, options,
/// scenario names and configurations.
bis::v1::ResultFile result_skeleton(const RunPlan& plan);

/// The request of episode (configuration `c`, scenario `s`) of a plan.
EpisodeRequest episode_request(const RunPlan& plan, size_t c, size_t s);

/// Recomputes the per-configuration means over OK episodes.
void compute_aggregates(bis::v1::ResultFile* result);

/// The human agent of interactive mode built from the bundled plugins
/// (ball2d/ball3d by the robot's workspace, heuristic policy, SSA d_min 1,
/// k 1).
HumanAgent default_human(const PluginRegistry& registry);

}  // namespace bis::host

#endif  // BIS_HOST_RUN_RUN_PLAN_H_
