// What one episode is asked to run: the scenario, the robot and its
// controller with their parameters, the plugins of interactive humans and
// the options of the world loop. Its own header so that the world's parts
// (world_entity.h) and the loop that drives them (episode.h) both build on
// it without including each other.
#ifndef BIS_HOST_SIM_EPISODE_REQUEST_H_
#define BIS_HOST_SIM_EPISODE_REQUEST_H_

#include <cstdint>

#include "bis/experiment.pb.h"
#include "bis/scenario.pb.h"
#include "loader/params.h"
#include "loader/plugin_registry.h"
#include "sim/disturbances.h"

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
  /// Options.human_mode ADVERSARIAL: the humans that act (`interactive` is
  /// set too) apply their policy's command clipped to the plausibility
  /// envelope, without the avoidance controller or control noise.
  bool adversarial = false;
  /// The episode's disturbances and faults (Options.disturbances, then a
  /// configuration's own; see sim/disturbances.h); all off by default.
  Disturbances disturbances;
};

/// `options` for an episode in `scenario`: the benchmark's own lengths
/// (goal_distance, goal_speed, safe_distance, score_distance and the
/// disturbances' measurement_bias) multiplied by
/// the scenario's length_scale. A length_scale of 0 (unset) or 1 returns
/// `options` as it is, so an unscaled world's episodes are the same bit for
/// bit. Every episode's options pass through here (EpisodeStepper). Throws
/// std::invalid_argument for a negative or non-finite length_scale (scenario
/// validation refuses those files first).
EpisodeOptions scaled_for(const bis::v1::Scenario& scenario,
                          EpisodeOptions options);

/// The plugins an interactive human is made of: a ball model, its policy
/// and its safety controller (docs/original-semantics.md, "The interactive
/// human": SSA with d_min 1, k 1). An adversarial human uses the model and
/// the policy only.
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

/// Episode options from an experiment's options. Throws
/// std::invalid_argument for a combination that has no meaning
/// (frame_timing BIS_LOOKAHEAD with human_mode INTERACTIVE).
EpisodeOptions episode_options(const bis::v1::Options& options);

/// Throws std::invalid_argument for options the world loop cannot run
/// together (BIS_LOOKAHEAD with interactive humans): what episode_options
/// refuses, for options set directly.
void check_options(const EpisodeOptions& options);

}  // namespace bis::host

#endif  // BIS_HOST_SIM_EPISODE_REQUEST_H_
