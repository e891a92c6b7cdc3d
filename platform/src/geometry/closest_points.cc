#include "geometry/closest_points.h"

#include <fcl/narrowphase/distance.h>

#include <Eigen/Geometry>
#include <limits>
#include <stdexcept>

namespace bis::host {

struct ClosestPointQuery::Shape {
  std::shared_ptr<fcl::CollisionGeometry<double>> geometry;  // FCL only
  double radius = 0;
  bool capsule = false;
};

namespace {

// FCL's capsule is centred at the origin along z: place it on [a, b].
fcl::Transform3d capsule_pose(const bis_segment& s) {
  const Eigen::Vector3d a(s.a), b(s.b);
  const Eigen::Vector3d axis = b - a;
  fcl::Transform3d tf = fcl::Transform3d::Identity();
  tf.translation() = 0.5 * (a + b);
  const double len = axis.norm();
  if (len > 0) {
    tf.linear() =
        Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), axis / len)
            .toRotationMatrix();
  }
  return tf;
}

// The point of [a, b] nearest to p, by the same steps as FCL's
// lineSegmentPointClosestToPoint.
Eigen::Vector3d segment_point(const Eigen::Vector3d& p,
                              const Eigen::Vector3d& a,
                              const Eigen::Vector3d& b) {
  const Eigen::Vector3d v = b - a;
  const Eigen::Vector3d w = p - a;
  const double c1 = w.dot(v);
  const double c2 = v.dot(v);
  if (c1 <= 0) return a;
  if (c2 <= c1) return b;
  return a + v * (c1 / c2);
}

}  // namespace

ClosestPointQuery::ClosestPointQuery(const std::vector<bis_body>& bodies,
                                     const std::vector<bis_segment>& poses,
                                     double obstacle_radius,
                                     ClosestPointMethod method)
    : obstacle_radius_(obstacle_radius) {
  if (bodies.size() != poses.size())
    throw std::invalid_argument("bodies and poses differ in count");
  bool simple = true;
  for (const auto& b : bodies) {
    simple =
        simple && (b.shape == BIS_SHAPE_SPHERE || b.shape == BIS_SHAPE_CAPSULE);
  }
  use_fcl_ = method == ClosestPointMethod::kFcl ||
             (method == ClosestPointMethod::kAuto && !simple);
  for (size_t i = 0; i < bodies.size(); ++i) {
    const Eigen::Vector3d a(poses[i].a), b(poses[i].b);
    const double len = (b - a).norm();
    Shape shape;
    shape.radius = bodies[i].radius;
    shape.capsule = bodies[i].shape == BIS_SHAPE_CAPSULE && len > 0;
    if (use_fcl_) {
      if (shape.capsule) {
        shape.geometry = std::make_shared<fcl::Capsuled>(bodies[i].radius, len);
      } else {
        shape.geometry = std::make_shared<fcl::Sphered>(bodies[i].radius);
      }
    }
    shapes_.push_back(std::move(shape));
  }
  if (use_fcl_) obstacle_ = std::make_shared<fcl::Sphered>(obstacle_radius);
}

ClosestPointQuery::~ClosestPointQuery() = default;
ClosestPointQuery::ClosestPointQuery(ClosestPointQuery&&) noexcept = default;
ClosestPointQuery& ClosestPointQuery::operator=(ClosestPointQuery&&) noexcept =
    default;

ClosestPoints ClosestPointQuery::query(const bis_segment* poses,
                                       const Eigen::Vector3d& center) const {
  ClosestPoints best =
      use_fcl_ ? query_fcl(poses, center) : query_closed_form(poses, center);
  // Overlapping shapes have no positive distance; the benchmark's bodies are
  // points and lines, so this only guards the division in d_dot.
  if (best.distance < 1e-12) best.distance = 1e-12;
  return best;
}

ClosestPoints ClosestPointQuery::query_closed_form(
    const bis_segment* poses, const Eigen::Vector3d& center) const {
  ClosestPoints best;
  best.distance = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < shapes_.size(); ++i) {
    const Eigen::Vector3d a(poses[i].a);
    const Eigen::Vector3d sp =
        shapes_[i].capsule
            ? segment_point(center, a, Eigen::Vector3d(poses[i].b))
            : a;
    const Eigen::Vector3d diff = center - sp;  // body towards obstacle
    const double len = diff.norm();
    const double distance = len - shapes_[i].radius - obstacle_radius_;
    if (distance < best.distance) {
      best.distance = distance;
      best.body = static_cast<uint32_t>(i);
      if (len > 0) {
        best.robot = sp + diff * (shapes_[i].radius / len);
        best.obstacle = center - diff * (obstacle_radius_ / len);
      } else {
        best.robot = sp;
        best.obstacle = center;
      }
    }
  }
  return best;
}

ClosestPoints ClosestPointQuery::query_fcl(
    const bis_segment* poses, const Eigen::Vector3d& center) const {
  ClosestPoints best;
  best.distance = std::numeric_limits<double>::infinity();
  fcl::Transform3d obstacle_tf = fcl::Transform3d::Identity();
  obstacle_tf.translation() = center;
  fcl::DistanceRequestd request;
  request.enable_nearest_points = true;
  request.enable_signed_distance = true;
  // The built-in solver has closed forms for sphere-sphere and
  // sphere-capsule; libccd would iterate GJK to ~1e-6 only.
  request.gjk_solver_type = fcl::GST_INDEP;
  for (size_t i = 0; i < shapes_.size(); ++i) {
    fcl::Transform3d tf = fcl::Transform3d::Identity();
    if (shapes_[i].capsule) {
      tf = capsule_pose(poses[i]);
    } else {
      tf.translation() = Eigen::Vector3d(poses[i].a);
    }
    fcl::DistanceResultd result;
    fcl::distance(shapes_[i].geometry.get(), tf, obstacle_.get(), obstacle_tf,
                  request, result);
    if (result.min_distance < best.distance) {
      best.distance = result.min_distance;
      best.body = static_cast<uint32_t>(i);
      best.robot = result.nearest_points[0];
      best.obstacle = result.nearest_points[1];
    }
  }
  return best;
}

}  // namespace bis::host
