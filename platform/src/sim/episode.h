// One episode: a robot with a controller sharing a scenario with a human.
#ifndef BIS_HOST_SIM_EPISODE_H_
#define BIS_HOST_SIM_EPISODE_H_

#include <cstdint>

#include "bis/experiment.pb.h"
#include "bis/result.pb.h"
#include "bis/scenario.pb.h"
#include "loader/params.h"
#include "loader/plugin_registry.h"

namespace bis::host {

/// Options of the world loop beyond the scenario itself.
struct EpisodeOptions {
  /// Kalman estimates (paper) or the true state (BIS) feed the controllers.
  bool ground_truth = false;
  /// BIS's safety score (approaching frames only) or the paper's formula.
  bool paper_safety = false;
  /// The human replays its recording (passive) or acts (interactive).
  bool interactive = false;
  /// Record per-frame traces.
  bool trace = false;
  /// A goal is reached within this distance and speed difference.
  double goal_distance = 0.3;
  double goal_speed = 0.5;
};

/// The plugins an interactive human is made of: a ball model, its policy
/// and its safety controller (REFERENCE.md: SSA with d_min 1, k 1).
struct HumanAgent {
  const Plugin* planar_model = nullptr;   // for robots with workspace_dim 2
  const Plugin* spatial_model = nullptr;  // for robots with workspace_dim 3
  const Plugin* policy = nullptr;
  ParamSet policy_params;
  const Plugin* controller = nullptr;
  ParamSet controller_params;
};

struct EpisodeRequest {
  const bis::v1::Scenario* scenario = nullptr;
  const Plugin* robot = nullptr;
  ParamSet robot_params;
  const Plugin* controller = nullptr;
  ParamSet controller_params;
  HumanAgent human;  // used in interactive mode only
  EpisodeOptions options;
  uint64_t seed = 0;
};

/// Runs one episode. A plugin that fails (bad status, non-finite output,
/// exception) fails only this episode: the result has status FAILED and the
/// reason; this function does not throw for plugin faults.
bis::v1::Episode run_episode(const EpisodeRequest& request);

/// Episode options from an experiment's options.
EpisodeOptions episode_options(const bis::v1::Options& options);

}  // namespace bis::host

#endif  // BIS_HOST_SIM_EPISODE_H_
