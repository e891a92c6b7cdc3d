#include "geometry/closest_points.h"

#include <fcl/narrowphase/distance.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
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

// The closest points of the segments [p1, q1] and [p2, q2]: the clamped
// solution of Ericson, Real-Time Collision Detection, 5.1.9 (FCL's
// closestPtSegmentSegment, which GST_INDEP uses for capsule-capsule, has the
// same steps). The parallel test is denom > 0 rather than a threshold: for
// nearly parallel segments the squared distance varies along the shared
// stretch by only denom / e times (s - s*)^2, so an s blurred by the
// cancellation in denom still gives the distance to round-off.
void segment_segment(const Eigen::Vector3d& p1, const Eigen::Vector3d& q1,
                     const Eigen::Vector3d& p2, const Eigen::Vector3d& q2,
                     Eigen::Vector3d* c1, Eigen::Vector3d* c2) {
  const Eigen::Vector3d d1 = q1 - p1, d2 = q2 - p2, r = p1 - p2;
  const double a = d1.dot(d1), e = d2.dot(d2), f = d2.dot(r);
  double s = 0, t = 0;
  if (a <= 0 && e <= 0) {
    // Both are points.
  } else if (a <= 0) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e <= 0) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2);
      const double denom = std::max(0.0, a * e - b * b);
      if (denom > 0) s = std::clamp((b * f - c * e) / denom, 0.0, 1.0);
      t = (b * s + f) / e;
      if (t < 0) {
        t = 0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1) {
        t = 1;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  *c1 = p1 + d1 * s;
  *c2 = p2 + d2 * t;
}

// The s in [0, 1] minimising the squared distance from a + s v to the box
// |x_i| <= h_i (everything in the box's frame):
//   f(s) = sum_i max(0, |a_i + s v_i| - h_i)^2.
// Each term is a convex nondecreasing function of a convex one, so f is
// convex; it is C1 and quadratic between the (at most 6) breakpoints where
// a_i + s v_i = +-h_i. So f' is continuous and nondecreasing: find the first
// breakpoint where it is >= 0 and solve the linear f' = 0 on the interval
// before it. This is the exact minimiser up to round-off (no iteration).
// Where f is 0 on a stretch (the segment passes through the box), this is
// the stretch's first point.
double segment_box_parameter(const Eigen::Vector3d& a, const Eigen::Vector3d& v,
                             const Eigen::Vector3d& h) {
  auto slope = [&](double s) {  // f'(s) / 2
    double g = 0;
    for (int i = 0; i < 3; ++i) {
      const double x = a[i] + s * v[i];
      if (x > h[i]) {
        g += v[i] * (x - h[i]);
      } else if (x < -h[i]) {
        g += v[i] * (x + h[i]);
      }
    }
    return g;
  };
  if (slope(0.0) >= 0) return 0.0;
  double knots[8];
  int n = 0;
  for (int i = 0; i < 3; ++i) {
    if (v[i] == 0) continue;
    for (double side : {h[i], -h[i]}) {
      const double t = (side - a[i]) / v[i];
      if (t > 0 && t < 1) knots[n++] = t;
    }
  }
  std::sort(knots, knots + n);
  knots[n++] = 1.0;
  double lo = 0.0;
  for (int k = 0; k < n; ++k) {
    const double hi = knots[k];
    if (slope(hi) < 0) {
      lo = hi;
      continue;
    }
    // f' changes sign in [lo, hi], where each axis stays on one side: f' / 2
    // = A s + B there, with the sides taken at the midpoint.
    const double mid = 0.5 * (lo + hi);
    double A = 0, B = 0;
    for (int i = 0; i < 3; ++i) {
      const double x = a[i] + mid * v[i];
      if (x > h[i]) {
        A += v[i] * v[i];
        B += v[i] * (a[i] - h[i]);
      } else if (x < -h[i]) {
        A += v[i] * v[i];
        B += v[i] * (a[i] + h[i]);
      }
    }
    // A is > 0 in exact arithmetic (f' < 0 at lo); if round-off says
    // otherwise, f' is ~0 on the whole interval and lo is as good as any.
    return A > 0 ? std::clamp(-B / A, lo, hi) : lo;
  }
  return 1.0;  // f' < 0 throughout: the end nearest the box
}

bool finite_nonnegative(double x) { return std::isfinite(x) && x >= 0; }

}  // namespace

ObstacleShape ObstacleShape::sphere(double radius) {
  ObstacleShape s;
  s.kind = Kind::kSphere;
  s.radius = radius;
  return s;
}

ObstacleShape ObstacleShape::capsule(double radius,
                                     const Eigen::Vector3d& half_axis) {
  ObstacleShape s;
  s.kind = Kind::kCapsule;
  s.radius = radius;
  s.half_axis = half_axis;
  return s;
}

ObstacleShape ObstacleShape::box(const Eigen::Vector3d& half_extents,
                                 double yaw) {
  ObstacleShape s;
  s.kind = Kind::kBox;
  s.half_extents = half_extents;
  s.yaw = yaw;
  return s;
}

ClosestPointQuery::ClosestPointQuery(const std::vector<bis_body>& bodies,
                                     const std::vector<bis_segment>& poses,
                                     double obstacle_radius,
                                     ClosestPointMethod method)
    : ClosestPointQuery(bodies, poses, ObstacleShape::sphere(obstacle_radius),
                        method) {}

ClosestPointQuery::ClosestPointQuery(const std::vector<bis_body>& bodies,
                                     const std::vector<bis_segment>& poses,
                                     const ObstacleShape& obstacle,
                                     ClosestPointMethod method)
    : obstacle_shape_(obstacle), obstacle_radius_(obstacle.radius) {
  using Kind = ObstacleShape::Kind;
  switch (obstacle.kind) {
    case Kind::kSphere:
      if (!finite_nonnegative(obstacle.radius))
        throw std::invalid_argument("sphere radius: expected finite >= 0");
      break;
    case Kind::kCapsule:
      if (!finite_nonnegative(obstacle.radius) ||
          !obstacle.half_axis.allFinite())
        throw std::invalid_argument(
            "capsule: expected a finite radius >= 0 and a finite half axis");
      break;
    case Kind::kBox:
      if (!(obstacle.half_extents.array() >= 0).all() ||
          !obstacle.half_extents.allFinite() || !std::isfinite(obstacle.yaw))
        throw std::invalid_argument(
            "box: expected finite half extents >= 0 and a finite yaw");
      obstacle_radius_ = 0;  // a box has no radius
      cos_yaw_ = std::cos(obstacle.yaw);
      sin_yaw_ = std::sin(obstacle.yaw);
      break;
    default:
      throw std::invalid_argument("unknown obstacle shape");
  }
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
  if (use_fcl_) {
    switch (obstacle.kind) {
      case Kind::kSphere:
        obstacle_ = std::make_shared<fcl::Sphered>(obstacle.radius);
        break;
      case Kind::kCapsule:
        obstacle_ = std::make_shared<fcl::Capsuled>(
            obstacle.radius, 2 * obstacle.half_axis.norm());
        break;
      case Kind::kBox:
        obstacle_ = std::make_shared<fcl::Boxd>(2 * obstacle.half_extents);
        break;
    }
  }
}

ClosestPointQuery::~ClosestPointQuery() = default;
ClosestPointQuery::ClosestPointQuery(ClosestPointQuery&&) noexcept = default;
ClosestPointQuery& ClosestPointQuery::operator=(ClosestPointQuery&&) noexcept =
    default;

ClosestPoints ClosestPointQuery::query(const bis_segment* poses,
                                       const Eigen::Vector3d& center) const {
  ClosestPoints best;
  if (use_fcl_) {
    best = query_fcl(poses, center);
  } else {
    switch (obstacle_shape_.kind) {
      case ObstacleShape::Kind::kSphere:
        best = query_closed_form(poses, center);
        break;
      case ObstacleShape::Kind::kCapsule:
        best = query_capsule(poses, center);
        break;
      case ObstacleShape::Kind::kBox:
        best = query_box(poses, center);
        break;
    }
  }
  // Overlapping shapes have no positive distance; the benchmark's bodies are
  // points and lines, so this only guards the division in d_dot.
  if (best.distance < 1e-12) best.distance = 1e-12;
  return best;
}

namespace {

// Body i's cores are nearest at sp (on the body's core) and op (on the
// obstacle's): with the radii taken off, keeps it in `best` when it is
// nearer than what `best` holds.
void keep_nearer(size_t i, const Eigen::Vector3d& sp, const Eigen::Vector3d& op,
                 double body_radius, double obstacle_radius,
                 ClosestPoints* best) {
  const Eigen::Vector3d diff = op - sp;  // body towards obstacle
  const double len = diff.norm();
  const double distance = len - body_radius - obstacle_radius;
  if (!(distance < best->distance)) return;
  best->distance = distance;
  best->body = static_cast<uint32_t>(i);
  if (len > 0) {
    best->robot = sp + diff * (body_radius / len);
    best->obstacle = op - diff * (obstacle_radius / len);
  } else {
    best->robot = sp;
    best->obstacle = op;
  }
}

}  // namespace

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
    keep_nearer(i, sp, center, shapes_[i].radius, obstacle_radius_, &best);
  }
  return best;
}

// As query_closed_form, with the obstacle's core the segment
// centre +- half_axis instead of the centre.
ClosestPoints ClosestPointQuery::query_capsule(
    const bis_segment* poses, const Eigen::Vector3d& center) const {
  ClosestPoints best;
  best.distance = std::numeric_limits<double>::infinity();
  const Eigen::Vector3d p2 = center - obstacle_shape_.half_axis;
  const Eigen::Vector3d q2 = center + obstacle_shape_.half_axis;
  for (size_t i = 0; i < shapes_.size(); ++i) {
    const Eigen::Vector3d a(poses[i].a);
    Eigen::Vector3d sp, op;  // the nearest points of the two cores
    if (shapes_[i].capsule) {
      segment_segment(a, Eigen::Vector3d(poses[i].b), p2, q2, &sp, &op);
    } else {
      sp = a;
      op = segment_point(a, p2, q2);
    }
    keep_nearer(i, sp, op, shapes_[i].radius, obstacle_radius_, &best);
  }
  return best;
}

// In the box's frame (origin at the centre, axes Rz(yaw)) the nearest box
// point to a point is its clamp to [-h, h]. A capsule body's segment point
// comes from segment_box_parameter. The offset clamp - point is formed in
// the box frame, so it is exactly 0 for a core point inside the box, and
// c_o = sp + R offset (rather than centre + R clamp) then is sp itself.
ClosestPoints ClosestPointQuery::query_box(
    const bis_segment* poses, const Eigen::Vector3d& center) const {
  const double c = cos_yaw_, s = sin_yaw_;
  auto to_box = [c, s](const Eigen::Vector3d& w) {  // R^T w
    return Eigen::Vector3d(c * w.x() + s * w.y(), -s * w.x() + c * w.y(),
                           w.z());
  };
  auto to_world = [c, s](const Eigen::Vector3d& b) {  // R b
    return Eigen::Vector3d(c * b.x() - s * b.y(), s * b.x() + c * b.y(), b.z());
  };
  const Eigen::Vector3d& h = obstacle_shape_.half_extents;
  ClosestPoints best;
  best.distance = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < shapes_.size(); ++i) {
    const Eigen::Vector3d a(poses[i].a);
    const Eigen::Vector3d a_box = to_box(a - center);
    Eigen::Vector3d sp = a, p_box = a_box;  // the core's nearest point
    if (shapes_[i].capsule) {
      const Eigen::Vector3d v = Eigen::Vector3d(poses[i].b) - a;
      const Eigen::Vector3d v_box = to_box(v);
      const double t = segment_box_parameter(a_box, v_box, h);
      sp = a + v * t;
      p_box = a_box + v_box * t;
    }
    const Eigen::Vector3d offset_box = p_box.cwiseMax(-h).cwiseMin(h) - p_box;
    const double len = offset_box.norm();
    const double distance = len - shapes_[i].radius;
    if (distance < best.distance) {
      best.distance = distance;
      best.body = static_cast<uint32_t>(i);
      const Eigen::Vector3d diff = to_world(offset_box);  // body to obstacle
      best.obstacle = sp + diff;
      best.robot =
          len > 0 ? Eigen::Vector3d(sp + diff * (shapes_[i].radius / len)) : sp;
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
  if (obstacle_shape_.kind == ObstacleShape::Kind::kCapsule) {
    // FCL's capsule lies along its z axis.
    const double half_length = obstacle_shape_.half_axis.norm();
    if (half_length > 0) {
      obstacle_tf.linear() =
          Eigen::Quaterniond::FromTwoVectors(
              Eigen::Vector3d::UnitZ(), obstacle_shape_.half_axis / half_length)
              .toRotationMatrix();
    }
  } else if (obstacle_shape_.kind == ObstacleShape::Kind::kBox) {
    obstacle_tf.linear() =
        Eigen::AngleAxisd(obstacle_shape_.yaw, Eigen::Vector3d::UnitZ())
            .toRotationMatrix();
  }
  fcl::DistanceRequestd request;
  request.enable_nearest_points = true;
  // The built-in solver has closed forms for sphere-sphere, sphere-capsule,
  // capsule-capsule and sphere-box; libccd would iterate GJK to ~1e-6 only.
  request.gjk_solver_type = fcl::GST_INDEP;
  if (obstacle_shape_.kind == ObstacleShape::Kind::kSphere) {
    // The legacy request, unchanged.
    request.enable_signed_distance = true;
  } else {
    // Capsule-box has no closed form in FCL 0.7, so it runs GJK, which
    // stops at distance_tolerance: the default 1e-6 left errors up to 1e-4
    // (and an occasional 0.07); 1e-12 leaves ~1e-10 in the distance and
    // ~1e-6 in the points. No other pair here reads the tolerance.
    request.distance_tolerance = 1e-12;
    // On penetration, the signed distance falls back to collide() and
    // asserts (reads contact -1 without asserts) when no contact it finds
    // has a positive depth, which penetrating capsules hit in the tests.
    // The unsigned distance reports penetration as a distance <= 0
    // (clamped in query()), with FCL's points.
    request.enable_signed_distance = false;
  }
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
