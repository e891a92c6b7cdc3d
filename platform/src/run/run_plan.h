// Running many episodes: configurations x scenarios, on all cores.
#ifndef BIS_HOST_RUN_RUN_PLAN_H_
#define BIS_HOST_RUN_RUN_PLAN_H_

#include <filesystem>
#include <functional>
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
  /// The label of the method this one is compared with at equal safety
  /// (PluginGrid.baseline, stored as Configuration.baseline); empty: none.
  std::string baseline;
  /// The disturbances of this configuration's episodes: everything they
  /// run with (plan_experiment folds the experiment's options.disturbances
  /// and its disturbance axes in here; the plan's options' own are not
  /// applied besides). Stored as Configuration.disturbances and, when any
  /// is on, part of the id.
  Disturbances disturbances;
};

/// Everything one run or sweep executes.
struct RunPlan {
  std::vector<ConfigSpec> configs;
  std::vector<LoadedScenario> scenarios;
  EpisodeOptions options;
  HumanAgent human;  // only when needs_human_agents(*this)
  bis::v1::Options options_message;
  std::string experiment;  // name, for the result file
  /// Runs of every (configuration, scenario), each with independent noise.
  int replications = 1;
  /// Every configuration sees the same noise for a given (scenario,
  /// replication) (Options.noise_streams COMMON), or its own.
  bool common_noise = true;
};

/// Where a global episode index points. Episodes are numbered
/// configuration-major, then scenario, then replication:
/// index = (configuration * scenarios + scenario) * replications +
/// replication.
struct EpisodeKey {
  size_t configuration = 0;
  size_t scenario = 0;
  size_t replication = 0;
};

/// Sets the plan's options and everything derived from them (episode
/// options, noise streams).
void set_options(RunPlan* plan, const bis::v1::Options& options);

/// Episodes per configuration: scenarios x replications.
size_t episodes_per_configuration(const RunPlan& plan);
/// Every episode of a plan: configurations x scenarios x replications.
size_t total_episodes(const RunPlan& plan);
/// The configuration, scenario and replication of a global index.
EpisodeKey episode_key(const RunPlan& plan, size_t index);
/// The noise seed of an episode: a function of the scenario's seed and the
/// replication, and with per-configuration streams of the configuration id
/// too, so no result depends on threads, ranks or order.
uint64_t episode_seed(const RunPlan& plan, const EpisodeKey& key);
/// An episode's identity (configuration, scenario, replication, seed)
/// without its outcome: what a lost or failed episode keeps.
bis::v1::Episode episode_identity(const RunPlan& plan, size_t index);

/// Stable identifier of a configuration, e.g. "ball3d/ssa{d_min=2,eta=1}":
/// parameters in declaration order, only those given explicitly; then, when
/// any disturbance is on, "/disturb{measurement_delay_frames=2}" (the set
/// disturbances in the order of their proto fields).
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
  /// Episodes already finished (e.g. from a journal), by global index (see
  /// EpisodeKey); they are not run again.
  std::unordered_map<size_t, bis::v1::Episode> finished;
  /// Called with (index, episode) after each episode that was run, one call
  /// at a time.
  std::function<void(size_t, const bis::v1::Episode&)> on_episode;
};

/// Stores one finished episode by its global index; called once per
/// episode, one call at a time.
using FinishFn = std::function<void(size_t, bis::v1::Episode)>;

/// 0 .. total_episodes(plan) - 1: every episode of a plan.
std::vector<size_t> all_episode_indices(const RunPlan& plan);

/// The result file without episodes and aggregates: experiment, options,
/// replications, scenario names and configurations.
bis::v1::ResultFile result_skeleton(const RunPlan& plan);

/// The request of the episode with global index `index` of a plan.
EpisodeRequest episode_request(const RunPlan& plan, size_t index);

/// Recomputes the per-configuration means over OK episodes.
void compute_aggregates(bis::v1::ResultFile* result);

/// The human agent of interactive mode built from the bundled plugins
/// (ball2d/ball3d by the robot's workspace, heuristic policy, SSA d_min 1,
/// k 1).
HumanAgent default_human(const PluginRegistry& registry);

/// The human agent of `options`: default_human with, when
/// options.human_policy names one, that agent plugin and its parameters
/// (one value per grid axis). Throws LoadError or ParamError naming `where`
/// and the field for an unknown plugin or a bad parameter.
HumanAgent human_agent(const PluginRegistry& registry,
                       const bis::v1::Options& options,
                       const std::string& where = "options.human_policy");

/// The policy of a human agent as "name{param=value,...}" (parameters given
/// explicitly, in declaration order), e.g. "attacker{gain=5}"; empty
/// without a policy.
std::string human_policy_id(const HumanAgent& human);

/// Whether a plan's episodes need the interactive human's plugins
/// (default_human): its options are INTERACTIVE, or one of its scenarios
/// has a HUMAN whose behaviour is INTERACTIVE. Only then does a plan load
/// them, so a passive plan's inputs (and fingerprint) name no human plugins.
bool needs_human_agents(const RunPlan& plan);

}  // namespace bis::host

#endif  // BIS_HOST_RUN_RUN_PLAN_H_
