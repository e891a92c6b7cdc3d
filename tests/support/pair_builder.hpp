// Builds controller inputs from a robot model class (the header-only classes
// of plugins/robots): f and g from the model's dynamics, and one obstacle
// pair per obstacle point, whose robot point c_r is the closest point over
// the model's segment bodies (found analytically: the closest point of a
// segment to a point) and whose Jacobian is the model's point_jacobian.
// Radii are ignored (d is the centre-line distance, as in BIS).
#ifndef BIS_TESTS_SUPPORT_PAIR_BUILDER_HPP_
#define BIS_TESTS_SUPPORT_PAIR_BUILDER_HPP_

#include <Eigen/Core>
#include <algorithm>
#include <limits>
#include <vector>

#include "bis/plugin.hpp"
#include "support/control_input_storage.hpp"

namespace bis::testing {

/// The point of segment [a, b] nearest to o (a == b: the point a).
inline Vec3 closest_point_on_segment(const Vec3& a, const Vec3& b,
                                     const Vec3& o) {
  const Vec3 ab = b - a;
  const double len2 = ab.squaredNorm();
  if (len2 == 0.0) return a;
  const double s = std::clamp((o - a).dot(ab) / len2, 0.0, 1.0);
  return a + s * ab;
}

/// The closest robot point to o over all bodies of a model.
struct ClosestPoint {
  int body = -1;
  Vec3 point = Vec3::Zero();
  double distance = std::numeric_limits<double>::infinity();
};

/// The closest robot point to o over all bodies of `model` at x.
template <class Model>
ClosestPoint closest_robot_point(const Model& model,
                                 const typename Model::State& x,
                                 const Vec3& o) {
  std::vector<bis_segment> poses(static_cast<size_t>(model.body_count()));
  model.body_poses(x, poses.data());
  ClosestPoint best;
  for (int i = 0; i < model.body_count(); ++i) {
    const Vec3 a = Eigen::Map<const Vec3>(poses[i].a);
    const Vec3 b = Eigen::Map<const Vec3>(poses[i].b);
    const Vec3 c = closest_point_on_segment(a, b, o);
    const double d = (c - o).norm();
    if (d < best.distance) best = {i, c, d};
  }
  return best;
}

/// An input for `model` at x: f, g from the dynamics, u0 given, and the
/// model's control limits.
template <class Model>
void fill_dynamics(const Model& model, const typename Model::State& x,
                   const typename Model::Control& u0,
                   ControlInputStorage& storage) {
  typename Model::State f, x_min, x_max;
  typename RobotTypes<Model::kStateDim, Model::kControlDim>::InputMatrix g;
  typename Model::Control u_min, u_max;
  model.dynamics(x, f, g);
  model.limits(x_min, x_max, u_min, u_max);
  storage.x = x;
  storage.f = f;
  storage.g = g;
  storage.u0 = u0;
  storage.u_min = u_min;
  storage.u_max = u_max;
}

/// Appends the pair between `model` at x and an obstacle point o moving
/// with velocity o_dot and acceleration o_ddot.
template <class Model>
void add_model_pair(const Model& model, const typename Model::State& x,
                    const Vec3& o, const Vec3& o_dot, const Vec3& o_ddot,
                    ControlInputStorage& storage) {
  const ClosestPoint c = closest_robot_point(model, x, o);
  Vec3 velocity;
  typename RobotTypes<Model::kStateDim, Model::kControlDim>::PointJacobian jac;
  model.point_jacobian(x, c.body, c.point, velocity, jac);
  bis_obstacle_pair& p =
      storage.add_pair(c.point, velocity, o, o_dot, o_ddot, jac);
  p.body = static_cast<uint32_t>(c.body);
}

}  // namespace bis::testing

#endif  // BIS_TESTS_SUPPORT_PAIR_BUILDER_HPP_
