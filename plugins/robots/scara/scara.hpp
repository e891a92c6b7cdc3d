// scara: a planar two-link arm (BIS "SCARA").
//
// State x = (theta1, theta2, theta1_dot, theta2_dot) in rad and rad/s;
// control u = (theta1_ddot, theta2_ddot) in rad/s^2. Joint space double
// integrator: f(x) = (theta_dot, 0), g(x) = (0; I).
// Geometry in the plane z = 0: link 1 (length link1_length) from the base
// (base_x, base_y) at angle theta1 from the x axis, link 2 (link2_length) from
// the elbow at angle theta1 + theta2; both counter-clockwise. With the
// defaults (base (-4, -4), links 4.5) the end effector at theta = (0, 0) is
// (5, -4, 0). Bodies: capsule 0 = link 1 (base to elbow), capsule 1 = link 2
// (elbow to end effector), radius `radius`.
// Limits: |theta_ddot_i| <= max_joint_acceleration, |theta_dot_i| <=
// max_joint_speed, angles unbounded; project_state enforces the end-effector
// speed limit by scaling the joint rates by speed_scale_factor until the
// end-effector speed is at most max_end_effector_speed (BIS's rule).
//
// Reference controller (BIS): u = k J^T dp - kv theta_dot with dp = goal -
// end effector (in the plane), J the end-effector position Jacobian,
// k = reference_far_gain (0.2) if |dp| > reference_switch_distance (2) else
// reference_near_gain (0.1), kv = reference_kv (1).
//
// point_jacobian: the point's parameter s on its link is its projection onto
// the link (clamped to [0, 1]); on link 1 it is kept at least
// min_base_offset from the base, as BIS does.
//
// bis_velocity_quirk reproduces BIS v1.0's SCARA velocity: its y component
// omits link 2's theta1_dot term, v_y = w1 cos(a1) theta1_dot + w2 cos(a2)
// theta2_dot instead of w1 cos(a1) theta1_dot + w2 cos(a2) (theta1_dot +
// theta2_dot) (w1, w2: the point's distances along links 1 and 2, a1 =
// theta1, a2 = theta1 + theta2), for every point on link 2 and the end
// effector; x is exact. BIS uses that velocity everywhere: for d_dot and its
// Jacobian (consistent with the wrong velocity), the end-effector speed
// limit, the goal rule and the safety score, and so does this model with the
// option on. The reported velocity is then not the time derivative of the
// point's position; off by default.
#ifndef BIS_ROBOTS_SCARA_SCARA_HPP_
#define BIS_ROBOTS_SCARA_SCARA_HPP_

#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <numbers>

#include "bis/plugin.hpp"
#include "robots/common/arm_params.hpp"
#include "robots/common/parameter_checks.hpp"
#include "robots/common/pitch_chain.hpp"
#include "robots/common/segment.hpp"

namespace bis::robots {

class Scara : public RobotModel<4, 2> {
 public:
  static constexpr const char* kName = "scara";
  static constexpr const char* kVersion = "1.0.0";
  static constexpr const char* kSummary =
      "Planar two-link arm with joint-space double-integrator dynamics (BIS "
      "SCARA).";
  static constexpr auto kParams =
      params(
          real_param("base_x", -4.0, -1e3, 1e3, "Base x position (m)."),
          real_param("base_y", -4.0, -1e3, 1e3, "Base y position (m)."),
          real_param("link1_length", 4.5, 1e-3, 1e2, "Length of link 1 (m)."),
          real_param("link2_length", 4.5, 1e-3, 1e2, "Length of link 2 (m)."),
          real_param("initial_theta1", 0.0, -2.0 * std::numbers::pi,
                     2.0 * std::numbers::pi, "Initial angle of joint 1 (rad)."),
          real_param("initial_theta2", 0.0, -2.0 * std::numbers::pi,
                     2.0 * std::numbers::pi, "Initial angle of joint 2 (rad)."),
          real_param("initial_theta1_rate", 0.0, -1e2, 1e2,
                     "Initial rate of joint 1 (rad/s)."),
          real_param("initial_theta2_rate", 0.0, -1e2, 1e2,
                     "Initial rate of joint 2 (rad/s)."),
          real_param("max_joint_acceleration", 2.0 * std::numbers::pi, 1e-6,
                     1e3, "Bound on each joint acceleration (rad/s^2)."),
          real_param("max_joint_speed", std::numbers::pi / 4.0, 1e-6, 1e2,
                     "Bound on each joint rate (rad/s).")) +
      kArmSpeedAndBodyParams +
      params(
          real_param("reference_switch_distance", 2.0, 0.0, 1e3,
                     "Goal distance beyond which u0 uses the far gain (m)."),
          real_param("reference_far_gain", 0.2, 0.0, 1e3,
                     "Gain k on J^T dp while far from the goal (1/(m s^2))."),
          real_param("reference_near_gain", 0.1, 0.0, 1e3,
                     "Gain k on J^T dp near the goal (1/(m s^2))."),
          real_param("reference_kv", 1.0, 0.0, 1e3,
                     "Damping gain of u0 on the joint rates (1/s)."),
          bool_param("bis_velocity_quirk", false,
                     "BIS v1.0's y velocity, without link 2's theta1_dot term "
                     "(d_dot, speed limit, goals)."));

  using Joints = Eigen::Vector2d;

  explicit Scara(const Params& params)
      : base_(params.real("base_x"), params.real("base_y"), 0.0),
        lengths_(params.real("link1_length"), params.real("link2_length")),
        max_joint_acceleration_(params.real("max_joint_acceleration")),
        max_joint_speed_(params.real("max_joint_speed")),
        max_end_effector_speed_(params.real("max_end_effector_speed")),
        speed_scale_factor_(params.real("speed_scale_factor")),
        radius_(params.real("radius")),
        min_base_offset_(params.real("min_base_offset")),
        switch_distance_(params.real("reference_switch_distance")),
        far_gain_(params.real("reference_far_gain")),
        near_gain_(params.real("reference_near_gain")),
        kv_(params.real("reference_kv")),
        bis_velocity_quirk_(params.flag("bis_velocity_quirk")) {
    check_declared_ranges(kParams, params);
    initial_state_ << params.real("initial_theta1"),
        params.real("initial_theta2"), params.real("initial_theta1_rate"),
        params.real("initial_theta2_rate");
    require(initial_state_.tail<2>().cwiseAbs().maxCoeff() <= max_joint_speed_,
            "scara: an initial joint rate exceeds max_joint_speed");
  }

  int workspace_dim() const { return 2; }
  int body_count() const { return 2; }
  void bodies(bis_body* out) const {
    out[0] = {BIS_SHAPE_CAPSULE, radius_};
    out[1] = {BIS_SHAPE_CAPSULE, radius_};
  }
  State initial_state() const { return initial_state_; }

  void limits(State& x_min, State& x_max, Control& u_min,
              Control& u_max) const {
    constexpr double kInf = std::numeric_limits<double>::infinity();
    x_min << -kInf, -kInf, -max_joint_speed_, -max_joint_speed_;
    x_max << kInf, kInf, max_joint_speed_, max_joint_speed_;
    u_min.setConstant(-max_joint_acceleration_);
    u_max.setConstant(max_joint_acceleration_);
  }

  void dynamics(const State& x, State& f, InputMatrix& g) const {
    f << x[2], x[3], 0.0, 0.0;
    g.setZero();
    g.bottomRows<2>().setIdentity();
  }

  void dynamics_jacobian(const State&, const Control&, StateMatrix& a) const {
    a.setZero();
    a.topRightCorner<2, 2>().setIdentity();
  }

  /// Scales the joint rates by speed_scale_factor until the end-effector
  /// speed is within max_end_effector_speed. The loop ends: the speed shrinks
  /// geometrically; the cap only guards against a NaN state.
  void project_state(State& x) const {
    for (int i = 0; i < 10000; ++i) {
      if (!(end_effector_velocity(x).norm() > max_end_effector_speed_)) break;
      x.tail<2>() *= speed_scale_factor_;
    }
  }

  void body_poses(const State& x, bis_segment* poses) const {
    const Vec3 elbow = point(x, 0, 1.0);
    const Vec3 tip = point(x, 1, 1.0);
    for (int i = 0; i < 3; ++i) {
      poses[0].a[i] = base_[i];
      poses[0].b[i] = poses[1].a[i] = elbow[i];
      poses[1].b[i] = tip[i];
    }
  }

  void point_jacobian(const State& x, int body, const Vec3& world_point,
                      Vec3& velocity, PointJacobian& jacobian) const {
    const Vec3 a = body == 0 ? base_ : point(x, 0, 1.0);
    const Vec3 b = point(x, body, 1.0);
    double s = segment_parameter(a, b, world_point);
    if (body == 0) s = first_link_parameter(s, lengths_[0], min_base_offset_);
    const PitchChainPoint<2> c = chain(x, body, s);
    velocity << -c.height_rate, c.reach_rate, 0.0;
    jacobian.setZero();
    for (int i = 0; i < 2; ++i) {
      // Position rows: d p / d theta_i.
      jacobian(0, i) = -c.height_tail[i];
      jacobian(1, i) = c.reach_tail[i];
      // Velocity rows: d v / d theta_i, and d v / d theta_dot_i = J_p.
      jacobian(3, i) = -c.reach_rate_tail[i];
      jacobian(4, i) = -c.height_rate_tail[i];
      jacobian(3, 2 + i) = -c.height_tail[i];
      jacobian(4, 2 + i) = c.reach_tail[i];
    }
    if (bis_velocity_quirk_) {
      // v_y loses -w2 cos(a2) theta1_dot = -reach_tail[1] theta1_dot; its
      // partials: d/dtheta_i (i = 1, 2) = height_tail[1] theta1_dot,
      // d/dtheta1_dot = -reach_tail[1].
      velocity.y() -= c.reach_tail[1] * x[2];
      jacobian(4, 0) += c.height_tail[1] * x[2];
      jacobian(4, 1) += c.height_tail[1] * x[2];
      jacobian(4, 2) -= c.reach_tail[1];
    }
  }

  void end_effector(const State& x, Vec3& position, Vec3& velocity) const {
    position = point(x, 1, 1.0);
    velocity = end_effector_velocity(x);
  }

  Control reference_control(const State& x, const Vec3& goal_position,
                            const Vec3&) const {
    const PitchChainPoint<2> c = chain(x, 1, 1.0);
    const Eigen::Vector2d dp =
        goal_position.head<2>() -
        (base_.head<2>() + Eigen::Vector2d(c.reach, c.height));
    Eigen::Matrix2d jacobian;  // end-effector position Jacobian (x, y rows)
    jacobian.row(0) = -c.height_tail.transpose();
    jacobian.row(1) = c.reach_tail.transpose();
    const double k = dp.norm() > switch_distance_ ? far_gain_ : near_gain_;
    return k * jacobian.transpose() * dp - kv_ * x.tail<2>();
  }

 private:
  PitchChainPoint<2> chain(const State& x, int link, double s) const {
    return evaluate_pitch_chain<2>(x.head<2>(), x.tail<2>(),
                                   pitch_chain_weights<2>(lengths_, link, s),
                                   &trig_);
  }
  Vec3 point(const State& x, int link, double s) const {
    const PitchChainPoint<2> c = chain(x, link, s);
    return base_ + Vec3(c.reach, c.height, 0.0);
  }
  Vec3 end_effector_velocity(const State& x) const {
    const PitchChainPoint<2> c = chain(x, 1, 1.0);
    const double quirk = bis_velocity_quirk_ ? c.reach_tail[1] * x[2] : 0.0;
    return Vec3(-c.height_rate, c.reach_rate - quirk, 0.0);
  }

  Vec3 base_;
  Joints lengths_;
  State initial_state_;
  double max_joint_acceleration_;
  double max_joint_speed_;
  double max_end_effector_speed_;
  double speed_scale_factor_;
  double radius_;
  double min_base_offset_;
  double switch_distance_;
  double far_gain_;
  double near_gain_;
  double kv_;
  bool bis_velocity_quirk_;
  PitchChainTrig<2> trig_;  // a cache: the values do not depend on it
};

}  // namespace bis::robots

#endif  // BIS_ROBOTS_SCARA_SCARA_HPP_
