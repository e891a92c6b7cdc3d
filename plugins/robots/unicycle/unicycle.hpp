// unicycle: a planar unicycle with speed and heading states (BIS "unicycle",
// the paper's appendix model).
//
// State x = (px, py, v, theta): position (m), signed forward speed (m/s) and
// heading (rad, from the x axis, counter-clockwise). Control u = (a, omega):
// forward acceleration (m/s^2) and turn rate (rad/s). Dynamics
//   px_dot = v cos(theta), py_dot = v sin(theta), v_dot = a, theta_dot = omega,
// i.e. f(x) = (v cos theta, v sin theta, 0, 0) and g(x) = (0; I).
// Limits: |a| <= max_acceleration, |omega| <= max_turn_rate,
// |v| <= max_speed. theta has no box limit: project_state wraps it to
// (-pi, pi] (a box would clip the heading instead of wrapping it).
// One sphere body (radius `radius`) at (px, py, 0), also the end effector,
// whose velocity is (v cos theta, v sin theta, 0).
//
// Reference controller (BIS), with dp = goal - p in the plane and the
// velocity vector w = v (cos theta, sin theta):
//   a     = kp dp . (cos theta, sin theta) - kv |v| s,  s = -1 if dp . w < 0
//           else 1,
//   omega = k_heading wrap(atan2(dp_y, dp_x) - theta),
// with kp = 1, kv = 2, k_heading = 2. The |v| s term is kept as BIS has it;
// it is no symmetric damping: for v > 0 it brakes while the unicycle closes
// in and accelerates it while it recedes.
#ifndef BIS_ROBOTS_UNICYCLE_UNICYCLE_HPP_
#define BIS_ROBOTS_UNICYCLE_UNICYCLE_HPP_

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>

#include "bis/plugin.hpp"
#include "robots/common/angles.hpp"
#include "robots/common/parameter_checks.hpp"

namespace bis::robots {

class Unicycle : public RobotModel<4, 2> {
 public:
  static constexpr const char* kName = "unicycle";
  static constexpr const char* kVersion = "1.0.0";
  static constexpr const char* kSummary =
      "Planar unicycle with forward speed and heading states (BIS unicycle).";
  static constexpr auto kParams = params(
      real_param("initial_px", -5.0, -1e3, 1e3, "Initial x position (m)."),
      real_param("initial_py", -5.0, -1e3, 1e3, "Initial y position (m)."),
      real_param("initial_speed", 0.0, -1e2, 1e2,
                 "Initial signed forward speed (m/s)."),
      real_param("initial_heading", 0.0, -std::numbers::pi, std::numbers::pi,
                 "Initial heading from the x axis (rad)."),
      real_param("max_acceleration", 4.0, 1e-6, 1e3,
                 "Bound on the forward acceleration |a| (m/s^2)."),
      real_param("max_turn_rate", std::numbers::pi, 1e-6, 1e2,
                 "Bound on the turn rate |omega| (rad/s)."),
      real_param("max_speed", 2.0, 1e-6, 1e2,
                 "Bound on the forward speed |v| (m/s)."),
      real_param("radius", 0.0, 0.0, 10.0, "Radius of the body's sphere (m)."),
      real_param("reference_kp", 1.0, 0.0, 1e3,
                 "Gain of u0's acceleration on dp along the heading (1/s^2)."),
      real_param("reference_kv", 2.0, 0.0, 1e3,
                 "Gain of u0's acceleration on the speed |v| (1/s)."),
      real_param("reference_k_heading", 2.0, 0.0, 1e3,
                 "Gain of u0's turn rate on the heading error (1/s)."));

  /// theta (state 3) is an angle kept in (-pi, pi] by project_state.
  static constexpr uint64_t kAngularStates = uint64_t{1} << 3;

  explicit Unicycle(const Params& params)
      : max_acceleration_(params.real("max_acceleration")),
        max_turn_rate_(params.real("max_turn_rate")),
        max_speed_(params.real("max_speed")),
        radius_(params.real("radius")),
        kp_(params.real("reference_kp")),
        kv_(params.real("reference_kv")),
        k_heading_(params.real("reference_k_heading")) {
    check_declared_ranges(kParams, params);
    initial_state_ << params.real("initial_px"), params.real("initial_py"),
        params.real("initial_speed"), params.real("initial_heading");
    require(std::abs(initial_state_[2]) <= max_speed_,
            "unicycle: initial_speed exceeds max_speed");
  }

  int workspace_dim() const { return 2; }
  int body_count() const { return 1; }
  void bodies(bis_body* out) const { out[0] = {BIS_SHAPE_SPHERE, radius_}; }
  State initial_state() const { return initial_state_; }

  void limits(State& x_min, State& x_max, Control& u_min,
              Control& u_max) const {
    constexpr double kInf = std::numeric_limits<double>::infinity();
    x_min << -kInf, -kInf, -max_speed_, -kInf;
    x_max << kInf, kInf, max_speed_, kInf;
    u_min << -max_acceleration_, -max_turn_rate_;
    u_max << max_acceleration_, max_turn_rate_;
  }

  void dynamics(const State& x, State& f, InputMatrix& g) const {
    const Vec3 h = heading_.direction(x[3]);
    f << x[2] * h.x(), x[2] * h.y(), 0.0, 0.0;
    g.setZero();
    g(2, 0) = 1.0;
    g(3, 1) = 1.0;
  }

  void dynamics_jacobian(const State& x, const Control&, StateMatrix& a) const {
    const Vec3 h = heading_.direction(x[3]);
    const double c = h.x(), s = h.y();
    a.setZero();
    a(0, 2) = c;
    a(0, 3) = -x[2] * s;
    a(1, 2) = s;
    a(1, 3) = x[2] * c;
  }

  void project_state(State& x) const { x[3] = wrap_angle(x[3]); }

  void body_poses(const State& x, bis_segment* poses) const {
    poses[0] = {{x[0], x[1], 0.0}, {x[0], x[1], 0.0}};
  }

  /// The body is a sphere, so every point moves with the centre:
  /// c_r = (px, py, 0), c_r_dot = (v cos theta, v sin theta, 0).
  void point_jacobian(const State& x, int, const Vec3&, Vec3& velocity,
                      PointJacobian& jacobian) const {
    const Vec3 h = heading_.direction(x[3]);
    const double c = h.x(), s = h.y();
    velocity << x[2] * c, x[2] * s, 0.0;
    jacobian.setZero();
    jacobian(0, 0) = 1.0;
    jacobian(1, 1) = 1.0;
    jacobian(3, 2) = c;
    jacobian(3, 3) = -x[2] * s;
    jacobian(4, 2) = s;
    jacobian(4, 3) = x[2] * c;
  }

  void end_effector(const State& x, Vec3& position, Vec3& velocity) const {
    position << x[0], x[1], 0.0;
    const Vec3 h = heading_.direction(x[3]);
    velocity << x[2] * h.x(), x[2] * h.y(), 0.0;
  }

  Control reference_control(const State& x, const Vec3& goal_position,
                            const Vec3&) const {
    const Eigen::Vector2d dp = goal_position.head<2>() - x.head<2>();
    const Eigen::Vector2d heading = heading_.direction(x[3]).head<2>();
    const double sign = dp.dot(x[2] * heading) < 0.0 ? -1.0 : 1.0;
    Control u;
    u[0] = kp_ * dp.dot(heading) - kv_ * std::abs(x[2]) * sign;
    u[1] = k_heading_ * wrap_angle(std::atan2(dp.y(), dp.x()) - x[3]);
    return u;
  }

 private:
  AngleTrig heading_;  // a cache: the values do not depend on it
  State initial_state_;
  double max_acceleration_;
  double max_turn_rate_;
  double max_speed_;
  double radius_;
  double kp_;
  double kv_;
  double k_heading_;
};

}  // namespace bis::robots

#endif  // BIS_ROBOTS_UNICYCLE_UNICYCLE_HPP_
