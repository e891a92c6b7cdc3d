// One episode: a robot with a controller sharing a scenario with a human.
#ifndef BIS_HOST_SIM_EPISODE_H_
#define BIS_HOST_SIM_EPISODE_H_

#include <cstdint>
#include <memory>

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

/// One episode frame by frame: run_episode drives it from the first frame to
/// the last; the benchmarks time single frames. Construction and step()
/// throw on invalid input and plugin faults (run_episode turns them into a
/// FAILED episode).
class EpisodeStepper {
 public:
  /// Makes the plugin instances and the agents; `request` and `episode`
  /// must outlive the stepper. Metrics, timing and status go to `episode`
  /// at finish(), traces (when requested) frame by frame.
  EpisodeStepper(const EpisodeRequest& request, bis::v1::Episode* episode);
  ~EpisodeStepper();
  EpisodeStepper(const EpisodeStepper&) = delete;
  EpisodeStepper& operator=(const EpisodeStepper&) = delete;

  /// The next frame to run, and the episode's length.
  int frame() const;
  int frame_count() const;
  bool done() const { return frame() >= frame_count(); }
  /// Runs one frame: both agents' estimation, closest points, reference and
  /// safe control, metrics, and the step of the dynamics.
  void step();
  /// Writes metrics and timing and marks the episode OK.
  void finish();

 private:
  struct State;
  std::unique_ptr<State> state_;
};

/// Runs one episode. A plugin that fails (bad status, non-finite output,
/// exception) fails only this episode: the result has status FAILED and the
/// reason; this function does not throw for plugin faults.
bis::v1::Episode run_episode(const EpisodeRequest& request);

/// Episode options from an experiment's options.
EpisodeOptions episode_options(const bis::v1::Options& options);

}  // namespace bis::host

#endif  // BIS_HOST_SIM_EPISODE_H_
