// The space a falsification searches: one human's motion, parameterised by
// control points of an acceleration offset from its recorded motion, kept
// inside the plausibility envelope of docs/worst-case.md by construction.
#ifndef BIS_HOST_FALSIFY_HUMAN_MOTION_H_
#define BIS_HOST_FALSIFY_HUMAN_MOTION_H_

#include <Eigen/Core>
#include <vector>

#include "bis/scenario.pb.h"

namespace bis::host {

/// The per-axis bounds of a plausible human in a scenario: 2 m/s and
/// 4 m/s^2 times its length_scale (1 when unset).
struct HumanEnvelope {
  double max_speed = 2.0;
  double max_acceleration = 4.0;
};
HumanEnvelope envelope_for(const bis::v1::Scenario& scenario);

/// A candidate motion decoded from parameters.
struct DecodedMotion {
  /// Rows as Agent.recorded holds them: row t is the state at frame t and
  /// the acceleration held from frame t to t+1.
  std::vector<bis::v1::PointState> rows;
  /// max_t |p_t - p_recorded,t| over the searched axes (m).
  double max_deviation = 0;
  /// How far (m) the human got beyond the workspace box at worst; 0 inside.
  double workspace_excess = 0;
};

/// The motion space of the human `human` (an index into scenario.agents())
/// of a base scenario. Parameters x in [-1, 1]^(axes * control_points)
/// (values outside are clamped) give per axis a piecewise-linear offset u(t)
/// through `control_points` points spread evenly over the episode; the
/// human's target is its recorded position plus u(t) times the workspace
/// box's extent, clamped to the box, and the human tracks it as fast as the
/// envelope allows (at the braking curve's speed sqrt(2 A |e|) far from it,
/// proportionally near it, the target's velocity fed forward). Every
/// commanded acceleration is clipped per axis to [-A, A] and to what keeps
/// the speed within V over the frame, so every decoded motion lies in the
/// envelope exactly; positions follow from the acceleration held over the
/// frame. x = 0 tracks the recording (or, without one, the initial state
/// moving at its initial velocity). Axes beyond `axes` (z of a planar robot)
/// keep the recording untouched.
class HumanMotionSpace {
 public:
  /// Throws std::invalid_argument when `human` is no HUMAN agent, a recording
  /// has not one row per frame, or control_points < 2.
  HumanMotionSpace(const bis::v1::Scenario& scenario, int human, int axes,
                   int control_points, double workspace_margin);

  int dimension() const { return axes_ * control_points_; }
  int human() const { return human_; }
  const HumanEnvelope& envelope() const { return envelope_; }
  /// The workspace box (searched axes; others unbounded).
  const Eigen::Vector3d& workspace_min() const { return box_min_; }
  const Eigen::Vector3d& workspace_max() const { return box_max_; }

  DecodedMotion decode(const std::vector<double>& x) const;

 private:
  // The target position at frame t (clamped to the episode).
  Eigen::Vector3d target(const std::vector<double>& x, int t) const;

  int human_;
  int axes_;
  int control_points_;
  int frames_;
  double dt_;
  HumanEnvelope envelope_;
  Eigen::Vector3d initial_position_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d initial_velocity_ = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3d> base_position_;
  std::vector<Eigen::Vector3d> base_velocity_;
  std::vector<Eigen::Vector3d> recorded_acceleration_;
  Eigen::Vector3d box_min_, box_max_;
};

}  // namespace bis::host

#endif  // BIS_HOST_FALSIFY_HUMAN_MOTION_H_
