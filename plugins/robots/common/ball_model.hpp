// A point-mass ball in N = 2 or 3 dimensions: the shared part of the ball2d
// and ball3d models (see those headers for their parameters).
//
// State x = (p, v) with p, v in R^N (m, m/s); control u = a in R^N (m/s^2).
// Dynamics: the double integrator p_dot = v, v_dot = a, i.e. f(x) = (v, 0),
// g(x) = (0; I). The body is one sphere centred at p; positions are 3-vectors
// with z = 0 when N = 2.
#ifndef BIS_ROBOTS_COMMON_BALL_MODEL_HPP_
#define BIS_ROBOTS_COMMON_BALL_MODEL_HPP_

#include <Eigen/Core>
#include <limits>
#include <string>

#include "bis/plugin.hpp"

namespace bis::robots {

template <int N>
class BallModel : public RobotModel<2 * N, N> {
  static_assert(N == 2 || N == 3, "a ball lives in 2 or 3 dimensions");
  using Base = RobotModel<2 * N, N>;

 public:
  using typename Base::Control;
  using typename Base::InputMatrix;
  using typename Base::PointJacobian;
  using typename Base::State;
  using typename Base::StateMatrix;
  using Position = Eigen::Matrix<double, N, 1>;
  using Base::kStateDim;

  /// The parameters after the initial position and velocity, shared by
  /// ball2d and ball3d (in this order).
  static constexpr auto kCommonParams = params(
      real_param("max_acceleration", 4.0, 1e-6, 1e3,
                 "Bound on each acceleration component (m/s^2)."),
      real_param("max_speed", 2.0, 1e-6, 1e2,
                 "Bound on each velocity component (m/s)."),
      real_param("radius", 0.0, 0.0, 10.0, "Radius of the ball's sphere (m)."),
      real_param(
          "reference_switch_distance", 2.0, 0.0, 1e3,
          "Goal distance beyond which u0 accelerates at full scale (m)."),
      real_param("reference_far_acceleration", 4.0, 0.0, 1e3,
                 "Largest u0 component while far from the goal (m/s^2)."),
      real_param("reference_kp", 1.0, 0.0, 1e3,
                 "Position gain of u0 near the goal (1/s^2)."),
      real_param("reference_kd", 2.0, 0.0, 1e3,
                 "Velocity gain of u0 near the goal (1/s)."));

  int workspace_dim() const { return N; }
  int body_count() const { return 1; }
  void bodies(bis_body* out) const { out[0] = {BIS_SHAPE_SPHERE, radius_}; }

  State initial_state() const { return initial_state_; }

  /// Positions are unbounded; speed and acceleration are bounded per axis.
  void limits(State& x_min, State& x_max, Control& u_min,
              Control& u_max) const {
    constexpr double kInf = std::numeric_limits<double>::infinity();
    x_min.template head<N>().setConstant(-kInf);
    x_max.template head<N>().setConstant(kInf);
    x_min.template tail<N>().setConstant(-max_speed_);
    x_max.template tail<N>().setConstant(max_speed_);
    u_min.setConstant(-max_acceleration_);
    u_max.setConstant(max_acceleration_);
  }

  void dynamics(const State& x, State& f, InputMatrix& g) const {
    f.template head<N>() = x.template tail<N>();
    f.template tail<N>().setZero();
    g.setZero();
    g.template bottomRows<N>().setIdentity();
  }

  void dynamics_jacobian(const State&, const Control&, StateMatrix& a) const {
    a.setZero();
    a.template topRightCorner<N, N>().setIdentity();
  }

  /// The box limits are all a ball has; the host applies them.

  void body_poses(const State& x, bis_segment* poses) const {
    const Vec3 p = position(x);
    for (int i = 0; i < 3; ++i) poses[0].a[i] = poses[0].b[i] = p[i];
  }

  /// Every point of the sphere moves with its centre: identity on position
  /// and on velocity.
  void point_jacobian(const State& x, int, const Vec3&, Vec3& velocity,
                      PointJacobian& jacobian) const {
    velocity = this->velocity(x);
    jacobian.setZero();
    jacobian.template block<N, N>(0, 0).setIdentity();
    jacobian.template block<N, N>(3, N).setIdentity();
  }

  void end_effector(const State& x, Vec3& position, Vec3& velocity) const {
    position = this->position(x);
    velocity = this->velocity(x);
  }

  /// Far from the goal (|dp| > reference_switch_distance), full acceleration
  /// along dp scaled so that its largest component has magnitude
  /// reference_far_acceleration; near it, the PD law
  /// -(kp (p - g) + kd (v - g_v)). Only the first N goal components count.
  Control reference_control(const State& x, const Vec3& goal_position,
                            const Vec3& goal_velocity) const {
    const Position dp = goal_position.template head<N>() - x.template head<N>();
    if (dp.norm() > switch_distance_) {
      return dp / dp.cwiseAbs().maxCoeff() * far_acceleration_;
    }
    const Position dv = x.template tail<N>() - goal_velocity.template head<N>();
    return kp_ * dp - kd_ * dv;
  }

 protected:
  static constexpr const char* kAxes = "xyz";

  explicit BallModel(const Params& params)
      : max_acceleration_(params.real("max_acceleration")),
        max_speed_(params.real("max_speed")),
        radius_(params.real("radius")),
        switch_distance_(params.real("reference_switch_distance")),
        far_acceleration_(params.real("reference_far_acceleration")),
        kp_(params.real("reference_kp")),
        kd_(params.real("reference_kd")) {
    for (int i = 0; i < N; ++i) {
      const std::string axis(1, kAxes[i]);
      initial_state_[i] = params.real("initial_p" + axis);
      initial_state_[N + i] = params.real("initial_v" + axis);
    }
  }

 private:
  static Vec3 position(const State& x) {
    Vec3 p = Vec3::Zero();
    p.template head<N>() = x.template head<N>();
    return p;
  }
  static Vec3 velocity(const State& x) {
    Vec3 v = Vec3::Zero();
    v.template head<N>() = x.template tail<N>();
    return v;
  }

  State initial_state_;
  double max_acceleration_;
  double max_speed_;
  double radius_;
  double switch_distance_;
  double far_acceleration_;
  double kp_;
  double kd_;
};

}  // namespace bis::robots

#endif  // BIS_ROBOTS_COMMON_BALL_MODEL_HPP_
