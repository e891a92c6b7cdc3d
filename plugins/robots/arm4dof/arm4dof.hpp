// arm4dof: a four-joint arm in space, one yaw joint and three pitch joints
// (BIS "RobotArm").
//
// State x = (yaw, theta1, theta2, theta3, yaw_dot, theta1_dot, theta2_dot,
// theta3_dot) in rad and rad/s; control u = the four joint accelerations
// (rad/s^2). Joint space double integrator: f(x) = (q_dot, 0), g(x) = (0; I).
//
// Angle convention. The yaw joint turns the arm's vertical plane about the z
// axis through the base (base_x, base_y, base_z); its heading is
// r = (cos yaw, sin yaw, 0). Link k (k = 1, 2, 3, lengths 4.5, 4.5, 2.0 by
// default) has pitch a_k = theta1 + ... + theta_k, measured from the
// horizontal plane, positive upward: its direction is
// cos(a_k) r + sin(a_k) z. So the initial (0, pi/2, -pi/2, -pi/2) has link 1
// straight up, link 2 horizontal along +x and link 3 straight down; with the
// default base (-4, -4, 0) the end effector starts at (0.5, -4, 2.5).
// Joints 1 and 2 (the yaw and first pitch joint) sit at the base; joint k+1 is
// at the end of link k. Bodies: capsule k-1 = link k, radius `radius`.
//
// Limits (BIS): |q_ddot_i| <= max_joint_acceleration (pi), |q_dot_i| <=
// max_joint_speed (pi/4), yaw in [-pi/4, 3pi/4], theta1 in [0, 3pi/4],
// theta2, theta3 in [-3pi/4, 0] (all parameters).
//
// project_state, beyond the box the host applies:
//  1. Joint heights (the ground is z = 0). When a joint is below the ground,
//     theta1 is increased by the least angle that lifts every joint to the
//     ground or above: that turns the whole chain rigidly about the shoulder
//     pitch axis, the way the reference controller lifts the arm, and keeps
//     the other joints' angles. theta1 is then clipped to its limit (if that
//     stops the lift short, the reference controller's lift continues it) and
//     a negative theta1 rate is set to 0 (an inelastic stop). BIS states the
//     rule (every joint height >= 0) but not how it is restored; lifting
//     link by link at the violated joint fails often, because theta2 and
//     theta3 <= 0 only ever bend the chain further down.
//  2. End-effector speed: the joint rates are scaled by speed_scale_factor
//     (0.9) until the end-effector speed is at most max_end_effector_speed (2).
//
// Reference controller (BIS): u = k J^T dp - kv q_dot, dp = goal - end
// effector, J the 3 x 4 end-effector position Jacobian, (k, kv) =
// (reference_far_gain, reference_far_kv) = (0.2, 1) if |dp| >
// reference_switch_distance (2) else (reference_near_gain, reference_near_kv)
// = (0.1, 2); when the end effector is below z = reference_ground_height
// (1e-3), u[theta1] is set to max_joint_acceleration to lift the arm.
//
// point_jacobian: the point's parameter s on its link is its projection onto
// the link (clamped to [0, 1]); on link 1 it is kept at least
// min_base_offset from the base, as BIS does.
//
// Control metric (ABI 1.1): Q(x) = J^T J, J the 3 x 4 end-effector position
// Jacobian. The control is the joint accelerations, so the end effector's
// acceleration is J u + J_dot q_dot, and two controls u and u0 differ there
// by J (u - u0) (the J_dot q_dot term is common): (u - u0)^T Q (u - u0) =
// |J u - J u0|^2 compares them by what they do to the end effector, in
// (m/s^2)^2, instead of by the joint accelerations' Euclidean distance. The
// arm is redundant (four joints for a 3-D end-effector position), so Q is
// symmetric positive semi-definite of rank 3 at generic states (lower at
// singular ones): joint accelerations in J's null space (self-motion) cost
// nothing. A controller that minimises this distance has to regularise Q
// (for example Q + eps I) to make its problem strictly convex.
#ifndef BIS_ROBOTS_ARM4DOF_ARM4DOF_HPP_
#define BIS_ROBOTS_ARM4DOF_ARM4DOF_HPP_

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "bis/plugin.hpp"
#include "robots/common/arm_params.hpp"
#include "robots/common/parameter_checks.hpp"
#include "robots/common/pitch_chain.hpp"
#include "robots/common/segment.hpp"

namespace bis::robots {

class Arm4dof : public RobotModel<8, 4> {
  static constexpr double kPi = std::numbers::pi;

 public:
  static constexpr const char* kName = "arm4dof";
  static constexpr const char* kVersion = "1.0.0";
  static constexpr const char* kSummary =
      "Spatial arm with a yaw and three pitch joints, joint-space "
      "double-integrator dynamics (BIS RobotArm).";
  static constexpr auto kParams =
      params(
          real_param("base_x", -4.0, -1e3, 1e3, "Base x position (m)."),
          real_param("base_y", -4.0, -1e3, 1e3, "Base y position (m)."),
          real_param("base_z", 0.0, 0.0, 1e2,
                     "Base height above the ground z = 0 (m)."),
          real_param("link1_length", 4.5, 1e-3, 1e2, "Length of link 1 (m)."),
          real_param("link2_length", 4.5, 1e-3, 1e2, "Length of link 2 (m)."),
          real_param("link3_length", 2.0, 1e-3, 1e2, "Length of link 3 (m)."),
          real_param("initial_yaw", 0.0, -2.0 * kPi, 2.0 * kPi,
                     "Initial yaw angle (rad)."),
          real_param("initial_theta1", kPi / 2.0, -2.0 * kPi, 2.0 * kPi,
                     "Initial pitch joint 1 angle (rad)."),
          real_param("initial_theta2", -kPi / 2.0, -2.0 * kPi, 2.0 * kPi,
                     "Initial pitch joint 2 angle (rad)."),
          real_param("initial_theta3", -kPi / 2.0, -2.0 * kPi, 2.0 * kPi,
                     "Initial pitch joint 3 angle (rad)."),
          real_param("initial_yaw_rate", 0.0, -1e2, 1e2,
                     "Initial yaw rate (rad/s)."),
          real_param("initial_theta1_rate", 0.0, -1e2, 1e2,
                     "Initial rate of pitch joint 1 (rad/s)."),
          real_param("initial_theta2_rate", 0.0, -1e2, 1e2,
                     "Initial rate of pitch joint 2 (rad/s)."),
          real_param("initial_theta3_rate", 0.0, -1e2, 1e2,
                     "Initial rate of pitch joint 3 (rad/s)."),
          real_param("yaw_min", -kPi / 4.0, -2.0 * kPi, 2.0 * kPi,
                     "Lower limit of the yaw angle (rad)."),
          real_param("yaw_max", 3.0 * kPi / 4.0, -2.0 * kPi, 2.0 * kPi,
                     "Upper limit of the yaw angle (rad)."),
          real_param("theta1_min", 0.0, -2.0 * kPi, 2.0 * kPi,
                     "Lower limit of pitch joint 1 (rad)."),
          real_param("theta1_max", 3.0 * kPi / 4.0, -2.0 * kPi, 2.0 * kPi,
                     "Upper limit of pitch joint 1 (rad)."),
          real_param("theta2_min", -3.0 * kPi / 4.0, -2.0 * kPi, 2.0 * kPi,
                     "Lower limit of pitch joint 2 (rad)."),
          real_param("theta2_max", 0.0, -2.0 * kPi, 2.0 * kPi,
                     "Upper limit of pitch joint 2 (rad)."),
          real_param("theta3_min", -3.0 * kPi / 4.0, -2.0 * kPi, 2.0 * kPi,
                     "Lower limit of pitch joint 3 (rad)."),
          real_param("theta3_max", 0.0, -2.0 * kPi, 2.0 * kPi,
                     "Upper limit of pitch joint 3 (rad)."),
          real_param("max_joint_acceleration", kPi, 1e-6, 1e3,
                     "Bound on each joint acceleration (rad/s^2)."),
          real_param("max_joint_speed", kPi / 4.0, 1e-6, 1e2,
                     "Bound on each joint rate (rad/s).")) +
      kArmSpeedAndBodyParams +
      params(
          real_param("reference_switch_distance", 2.0, 0.0, 1e3,
                     "Goal distance beyond which u0 uses the far gains (m)."),
          real_param("reference_far_gain", 0.2, 0.0, 1e3,
                     "Gain k on J^T dp while far from the goal (1/(m s^2))."),
          real_param("reference_far_kv", 1.0, 0.0, 1e3,
                     "Damping gain on the joint rates while far from the goal "
                     "(1/s)."),
          real_param("reference_near_gain", 0.1, 0.0, 1e3,
                     "Gain k on J^T dp near the goal (1/(m s^2))."),
          real_param("reference_near_kv", 2.0, 0.0, 1e3,
                     "Damping gain on the joint rates near the goal (1/s)."),
          real_param(
              "reference_ground_height", 1e-3, 0.0, 1e2,
              "End-effector height below which u0 lifts pitch joint 1 (m)."));

  using Joints = Eigen::Vector4d;
  using Pitches = Eigen::Vector3d;

  explicit Arm4dof(const Params& params)
      : base_(params.real("base_x"), params.real("base_y"),
              params.real("base_z")),
        lengths_(params.real("link1_length"), params.real("link2_length"),
                 params.real("link3_length")),
        max_joint_acceleration_(params.real("max_joint_acceleration")),
        max_joint_speed_(params.real("max_joint_speed")),
        max_end_effector_speed_(params.real("max_end_effector_speed")),
        speed_scale_factor_(params.real("speed_scale_factor")),
        radius_(params.real("radius")),
        min_base_offset_(params.real("min_base_offset")),
        switch_distance_(params.real("reference_switch_distance")),
        far_gain_(params.real("reference_far_gain")),
        far_kv_(params.real("reference_far_kv")),
        near_gain_(params.real("reference_near_gain")),
        near_kv_(params.real("reference_near_kv")),
        ground_height_(params.real("reference_ground_height")) {
    check_declared_ranges(kParams, params);
    static constexpr const char* kJoints[] = {"yaw", "theta1", "theta2",
                                              "theta3"};
    for (int i = 0; i < 4; ++i) {
      const std::string joint = kJoints[i];
      angle_min_[i] = params.real(joint + "_min");
      angle_max_[i] = params.real(joint + "_max");
      initial_state_[i] = params.real("initial_" + joint);
      initial_state_[4 + i] = params.real("initial_" + joint + "_rate");
      require(angle_min_[i] <= angle_max_[i],
              "arm4dof: " + joint + "_min exceeds " + joint + "_max");
      require(initial_state_[i] >= angle_min_[i] &&
                  initial_state_[i] <= angle_max_[i],
              "arm4dof: initial_" + joint + " is outside its joint limits");
      require(std::abs(initial_state_[4 + i]) <= max_joint_speed_,
              "arm4dof: initial_" + joint + "_rate exceeds max_joint_speed");
    }
  }

  int workspace_dim() const { return 3; }
  int body_count() const { return 3; }
  void bodies(bis_body* out) const {
    for (int k = 0; k < 3; ++k) out[k] = {BIS_SHAPE_CAPSULE, radius_};
  }
  State initial_state() const { return initial_state_; }

  void limits(State& x_min, State& x_max, Control& u_min,
              Control& u_max) const {
    x_min << angle_min_, Joints::Constant(-max_joint_speed_);
    x_max << angle_max_, Joints::Constant(max_joint_speed_);
    u_min.setConstant(-max_joint_acceleration_);
    u_max.setConstant(max_joint_acceleration_);
  }

  void dynamics(const State& x, State& f, InputMatrix& g) const {
    f << x.tail<4>(), Joints::Zero();
    g.setZero();
    g.bottomRows<4>().setIdentity();
  }

  void dynamics_jacobian(const State&, const Control&, StateMatrix& a) const {
    a.setZero();
    a.topRightCorner<4, 4>().setIdentity();
  }

  void project_state(State& x) const {
    lift_joints_above_ground(x);
    for (int i = 0; i < 10000; ++i) {
      if (!(end_effector_velocity(x).norm() > max_end_effector_speed_)) break;
      x.tail<4>() *= speed_scale_factor_;
    }
  }

  void body_poses(const State& x, bis_segment* poses) const {
    Vec3 a = base_;
    for (int k = 0; k < 3; ++k) {
      const Vec3 b = point(x, k, 1.0);
      for (int i = 0; i < 3; ++i) {
        poses[k].a[i] = a[i];
        poses[k].b[i] = b[i];
      }
      a = b;
    }
  }

  void point_jacobian(const State& x, int body, const Vec3& world_point,
                      Vec3& velocity, PointJacobian& jacobian) const {
    const Vec3 a = body == 0 ? base_ : point(x, body - 1, 1.0);
    const Vec3 b = point(x, body, 1.0);
    double s = segment_parameter(a, b, world_point);
    if (body == 0) s = first_link_parameter(s, lengths_[0], min_base_offset_);

    const PitchChainPoint<3> c = chain(x, body, s);
    const double yaw_rate = x[4];
    const Vec3 r = yaw_trig_.direction(x[0]);
    const Vec3 r_prime(-r.y(), r.x(), 0.0);  // d r / d yaw
    const Vec3 up = Vec3::UnitZ();
    velocity =
        yaw_rate * c.reach * r_prime - c.height_rate * r + c.reach_rate * up;

    jacobian.setZero();
    jacobian.block<3, 1>(0, 0) = c.reach * r_prime;
    jacobian.block<3, 1>(3, 0) =
        -yaw_rate * c.reach * r - c.height_rate * r_prime;
    jacobian.block<3, 1>(3, 4) = c.reach * r_prime;
    for (int i = 0; i < 3; ++i) {
      const Vec3 dp_dtheta = -c.height_tail[i] * r + c.reach_tail[i] * up;
      jacobian.block<3, 1>(0, 1 + i) = dp_dtheta;
      jacobian.block<3, 1>(3, 1 + i) = -yaw_rate * c.height_tail[i] * r_prime -
                                       c.reach_rate_tail[i] * r -
                                       c.height_rate_tail[i] * up;
      jacobian.block<3, 1>(3, 5 + i) = dp_dtheta;
    }
  }

  void end_effector(const State& x, Vec3& position, Vec3& velocity) const {
    position = point(x, 2, 1.0);
    velocity = end_effector_velocity(x);
  }

  // See the header comment.
  void control_metric(const State& x,
                      Eigen::Matrix<double, 4, 4>& metric) const {
    const Eigen::Matrix<double, 3, 4> jacobian = end_effector_jacobian(x);
    for (int i = 0; i < 4; ++i) {  // exactly symmetric
      for (int j = 0; j <= i; ++j)
        metric(i, j) = metric(j, i) = jacobian.col(i).dot(jacobian.col(j));
    }
  }

  Control reference_control(const State& x, const Vec3& goal_position,
                            const Vec3&) const {
    const Eigen::Matrix<double, 3, 4> jacobian = end_effector_jacobian(x);
    const Vec3 tip = point(x, 2, 1.0);
    const Vec3 dp = goal_position - tip;
    const bool far = dp.norm() > switch_distance_;
    const double k = far ? far_gain_ : near_gain_;
    const double kv = far ? far_kv_ : near_kv_;
    Control u = k * jacobian.transpose() * dp - kv * x.tail<4>();
    if (tip.z() < ground_height_) u[1] = max_joint_acceleration_;
    return u;
  }

 private:
  PitchChainPoint<3> chain(const State& x, int link, double s) const {
    return evaluate_pitch_chain<3>(x.segment<3>(1), x.segment<3>(5),
                                   pitch_chain_weights<3>(lengths_, link, s),
                                   &pitch_trig_);
  }
  Vec3 point(const State& x, int link, double s) const {
    const PitchChainPoint<3> c = chain(x, link, s);
    const Vec3 r = yaw_trig_.direction(x[0]);
    return base_ + c.reach * r + c.height * Vec3::UnitZ();
  }
  Eigen::Matrix<double, 3, 4> end_effector_jacobian(const State& x) const {
    const PitchChainPoint<3> c = chain(x, 2, 1.0);
    const Vec3 r = yaw_trig_.direction(x[0]);
    Eigen::Matrix<double, 3, 4> jacobian;
    jacobian.col(0) = c.reach * Vec3(-r.y(), r.x(), 0.0);
    for (int i = 0; i < 3; ++i) {
      jacobian.col(1 + i) =
          -c.height_tail[i] * r + c.reach_tail[i] * Vec3::UnitZ();
    }
    return jacobian;
  }
  Vec3 end_effector_velocity(const State& x) const {
    return end_effector_jacobian(x) * x.tail<4>();
  }

  // Step 1 of project_state (see the header comment).
  void lift_joints_above_ground(State& x) const {
    double lift = 0.0;
    for (int k = 0; k < 3; ++k) {
      const PitchChainPoint<3> c = chain(x, k, 1.0);
      if (base_.z() + c.height >= 0.0) continue;
      // The joint sits at polar angle phi in the arm's plane, at distance rho
      // from the shoulder; turning by delta puts it at height
      // base_z + rho sin(phi + delta), which first reaches 0 going
      // counter-clockwise at phi + delta = -asin(base_z / rho).
      const double rho = std::hypot(c.reach, c.height);
      const double phi = std::atan2(c.height, c.reach);
      const double target = -std::asin(std::min(1.0, base_.z() / rho));
      double delta = std::fmod(target - phi, 2.0 * kPi);
      if (delta < 0.0) delta += 2.0 * kPi;
      lift = std::max(lift, delta);
    }
    if (lift <= 0.0) return;
    x[1] = std::min(x[1] + lift, angle_max_[1]);
    x[5] = std::max(x[5], 0.0);
  }

  Vec3 base_;
  Pitches lengths_;
  Joints angle_min_;
  Joints angle_max_;
  State initial_state_;
  double max_joint_acceleration_;
  double max_joint_speed_;
  double max_end_effector_speed_;
  double speed_scale_factor_;
  double radius_;
  double min_base_offset_;
  double switch_distance_;
  double far_gain_;
  double far_kv_;
  double near_gain_;
  double near_kv_;
  double ground_height_;
  // Caches: the values do not depend on them.
  PitchChainTrig<3> pitch_trig_;
  AngleTrig yaw_trig_;
};

}  // namespace bis::robots

#endif  // BIS_ROBOTS_ARM4DOF_ARM4DOF_HPP_
