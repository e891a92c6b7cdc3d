// One episode: a robot with a controller in a scenario's world of humans
// and obstacles.
#ifndef BIS_HOST_SIM_EPISODE_H_
#define BIS_HOST_SIM_EPISODE_H_

#include <cstdint>
#include <memory>
#include <vector>

#include "bis/experiment.pb.h"
#include "bis/plugin_abi.h"
#include "bis/result.pb.h"
#include "bis/scenario.pb.h"
#include "loader/params.h"
#include "loader/plugin_registry.h"

namespace bis::host {

/// Options of the world loop beyond the scenario itself.
struct EpisodeOptions {
  /// What the controllers are told (Options.estimation):
  /// - false (KALMAN, the paper): the robot's and the human's Kalman
  ///   estimates; as the human's acceleration, the command the human's
  ///   estimator last predicted with (the recorded command of the previous
  ///   frame, or an interactive human's applied command of the previous
  ///   frame); u0 from the robot's estimate.
  /// - true (GROUND_TRUTH, BIS v1.0): the robot's true state; the human's
  ///   true position and recorded (or, interactive, true) velocity; as its
  ///   acceleration the finite difference of its true velocity,
  ///   (v_t - v_{t-1}) / dt, zero at the first frame; u0 from a noisy
  ///   measurement of the robot.
  bool ground_truth = false;
  /// Options.frame_timing BIS_LOOKAHEAD (passive human only): in frame t the
  /// robot's side observes the human's recorded row t-1 (row -1: the
  /// human's initial state), measured by the Kalman filter or taken as the
  /// truth per `ground_truth`, and the human's acceleration is the step to
  /// this frame's row, (v_t - v_{t-1}) / dt: BIS's one-frame look-ahead.
  /// The metrics are unchanged: frame t is scored on the true pair of frame
  /// t-1 (robot before its last move, human row t-1) in either timing.
  /// false (CAUSAL): the robot observes row t.
  bool bis_lookahead = false;
  /// BIS's safety score (approaching frames only) or the paper's formula.
  bool paper_safety = false;
  /// Options.human_mode: whether a HUMAN whose own behaviour is unspecified
  /// acts (interactive) or replays its recording (passive).
  bool interactive = false;
  /// Record per-frame traces.
  bool trace = false;
  /// A goal is reached within this distance and speed difference.
  double goal_distance = 0.3;
  double goal_speed = 0.5;
  /// The metrics' collision distance and the safety score's d_s
  /// (MetricOptions).
  double safe_distance = 1.0;
  double score_distance = 2.0;
};

/// `options` for an episode in `scenario`: the benchmark's own lengths
/// (goal_distance, goal_speed, safe_distance, score_distance) multiplied by
/// the scenario's length_scale. A length_scale of 0 (unset) or 1 returns
/// `options` as it is, so an unscaled world's episodes are the same bit for
/// bit. Every episode's options pass through here (EpisodeStepper). Throws
/// std::invalid_argument for a negative or non-finite length_scale (scenario
/// validation refuses those files first).
EpisodeOptions scaled_for(const bis::v1::Scenario& scenario,
                          EpisodeOptions options);

/// An interactive human: ball model, policy, safety controller (docs/
/// original-semantics.md, "The interactive human": SSA, d_min 1, k 1).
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
  HumanAgent human;  // needed when any human is interactive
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
  /// Runs one frame: the entities' states and views, the robot's
  /// estimation, the closest points, reference and safe control, metrics,
  /// and the step of the dynamics.
  void step();
  /// The first half of step(): the entities' states, the robot's estimation,
  /// the pairs and the reference control, up to the controller's input,
  /// which is returned (valid until apply()). For a caller that chooses the
  /// control itself (the Python episode API); apply() must follow.
  const bis_control_input& prepare();
  /// The second half of step() with `u` (control_dim values) as the control
  /// in place of the controller's: clipping, metrics, trace and dynamics as
  /// in step(). u counts as an intervention where it differs from u0.
  void apply(const double* u);
  /// The metrics of the frames so far, as finish() would write them.
  void metrics_so_far(bis::v1::Metrics* out) const;
  /// Writes metrics and timing and marks the episode OK.
  void finish();

  /// The robot controller's call of the last step(), valid until the next:
  /// its input (the pairs nearest first), its output, and order[i], the
  /// entity (human or obstacle, in scenario order) of pairs[i].
  struct ControlView {
    const bis_control_input* input = nullptr;
    const bis_control_output* output = nullptr;
    const std::vector<int>* order = nullptr;
  };
  ControlView last_control() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

/// Runs one episode. A plugin that fails (bad status, non-finite output,
/// exception) fails only this episode: the result has status FAILED and the
/// reason; this function does not throw for plugin faults.
bis::v1::Episode run_episode(const EpisodeRequest& request);

/// Episode options from an experiment's options. Throws
/// std::invalid_argument for a combination that has no meaning
/// (frame_timing BIS_LOOKAHEAD with human_mode INTERACTIVE).
EpisodeOptions episode_options(const bis::v1::Options& options);

}  // namespace bis::host

#endif  // BIS_HOST_SIM_EPISODE_H_
