// Closest points: FCL (the reference) against hand-written closed forms,
// and the host's closed forms against FCL, for every obstacle shape; the
// capsule-box closed form also against brute-force minimisation.
#include "geometry/closest_points.h"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <iomanip>
#include <limits>
#include <random>
#include <sstream>
#include <stdexcept>

namespace bis::host {
namespace {

Eigen::Vector3d closest_on_segment(const Eigen::Vector3d& a,
                                   const Eigen::Vector3d& b,
                                   const Eigen::Vector3d& p) {
  const Eigen::Vector3d ab = b - a;
  const double s = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return a + s * ab;
}

bis_segment segment(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  bis_segment s;
  for (int i = 0; i < 3; ++i) {
    s.a[i] = a[i];
    s.b[i] = b[i];
  }
  return s;
}

TEST(ClosestPoints, TwoCapsulesMatchTheClosedForm) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-5, 5);
  auto rnd = [&] { return Eigen::Vector3d(u(rng), u(rng), u(rng)); };
  const std::vector<bis_body> bodies = {{BIS_SHAPE_CAPSULE, 0.0},
                                        {BIS_SHAPE_CAPSULE, 0.0}};
  // Rigid links: the lengths stay those of the first poses.
  const Eigen::Vector3d a0(0, 0, 0), d1(4.5, 0, 0), d2(0, 4.5, 0);
  std::vector<bis_segment> poses = {segment(a0, a0 + d1),
                                    segment(a0 + d1, a0 + d1 + d2)};
  ClosestPointQuery query(bodies, poses, 0.0, ClosestPointMethod::kFcl);
  for (int trial = 0; trial < 200; ++trial) {
    // A random rigid placement: rotate both links, move the base.
    const Eigen::Vector3d base = rnd();
    const Eigen::Matrix3d rot =
        Eigen::Quaterniond::UnitRandom().toRotationMatrix();
    const Eigen::Vector3d e1 = base + rot * d1, e2 = e1 + rot * d2;
    poses = {segment(base, e1), segment(e1, e2)};
    const Eigen::Vector3d p = rnd();
    const Eigen::Vector3d c1 = closest_on_segment(base, e1, p);
    const Eigen::Vector3d c2 = closest_on_segment(e1, e2, p);
    const bool first = (c1 - p).norm() <= (c2 - p).norm();
    const Eigen::Vector3d expect = first ? c1 : c2;
    const ClosestPoints cp = query.query(poses.data(), p);
    EXPECT_NEAR(cp.distance, (expect - p).norm(), 1e-9);
    EXPECT_NEAR((cp.robot - expect).norm(), 0.0, 1e-7) << trial;
    EXPECT_NEAR((cp.obstacle - p).norm(), 0.0, 1e-9);
  }
}

TEST(ClosestPoints, SphereWithRadiiMeasuresBetweenSurfaces) {
  const std::vector<bis_body> bodies = {{BIS_SHAPE_SPHERE, 0.5}};
  std::vector<bis_segment> poses = {
      segment(Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(1, 2, 3))};
  ClosestPointQuery query(bodies, poses, 0.25, ClosestPointMethod::kFcl);
  const ClosestPoints cp = query.query(poses.data(), Eigen::Vector3d(4, 6, 3));
  EXPECT_NEAR(cp.distance, 5.0 - 0.75, 1e-12);
  EXPECT_NEAR((cp.robot - Eigen::Vector3d(1.3, 2.4, 3)).norm(), 0, 1e-9);
  EXPECT_NEAR((cp.obstacle - Eigen::Vector3d(3.85, 5.8, 3)).norm(), 0, 1e-9);
}

// FCL is the reference; the closed forms the host uses by default must agree
// with it to round-off on every shape pair the ABI has.
TEST(ClosestPoints, ClosedFormsAgreeWithFcl) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-5, 5);
  std::uniform_real_distribution<double> radius(0.0, 0.3);
  auto rnd = [&] { return Eigen::Vector3d(u(rng), u(rng), u(rng)); };
  for (double obstacle_radius : {0.0, 0.25}) {
    const std::vector<bis_body> bodies = {{BIS_SHAPE_CAPSULE, radius(rng)},
                                          {BIS_SHAPE_CAPSULE, 0.0},
                                          {BIS_SHAPE_SPHERE, radius(rng)},
                                          {BIS_SHAPE_SPHERE, 0.0}};
    const Eigen::Vector3d d1(4.5, 0, 0), d2(0, 3.0, 0);
    auto placed = [&](const Eigen::Vector3d& base, const Eigen::Matrix3d& rot) {
      const Eigen::Vector3d e1 = base + rot * d1, e2 = e1 + rot * d2;
      const Eigen::Vector3d s = base + rot * Eigen::Vector3d(0, 0, 2);
      return std::vector<bis_segment>{segment(base, e1), segment(e1, e2),
                                      segment(s, s), segment(e2, e2)};
    };
    std::vector<bis_segment> poses =
        placed(Eigen::Vector3d::Zero(), Eigen::Matrix3d::Identity());
    const ClosestPointQuery fcl(bodies, poses, obstacle_radius,
                                ClosestPointMethod::kFcl);
    const ClosestPointQuery closed(bodies, poses, obstacle_radius,
                                   ClosestPointMethod::kClosedForm);
    const ClosestPointQuery automatic(bodies, poses, obstacle_radius);
    EXPECT_TRUE(fcl.uses_fcl());
    EXPECT_FALSE(closed.uses_fcl());
    EXPECT_FALSE(automatic.uses_fcl());  // spheres and capsules only
    int compared = 0;
    for (int trial = 0; trial < 500; ++trial) {
      poses =
          placed(rnd(), Eigen::Quaterniond::UnitRandom().toRotationMatrix());
      const Eigen::Vector3d p = rnd();
      const ClosestPoints a = fcl.query(poses.data(), p);
      const ClosestPoints b = closed.query(poses.data(), p);
      if (a.distance < 1e-3) continue;  // FCL reports overlap differently
      ++compared;
      EXPECT_NEAR(a.distance, b.distance, 1e-12 * (1 + a.distance)) << trial;
      // Two bodies at nearly equal distances may tie either way.
      if (a.body != b.body) continue;
      EXPECT_NEAR((a.robot - b.robot).norm(), 0.0, 1e-9) << trial;
      EXPECT_NEAR((a.obstacle - b.obstacle).norm(), 0.0, 1e-9) << trial;
    }
    EXPECT_GT(compared, 400);
  }
}

TEST(ClosestPoints, ClosedFormClampsOverlap) {
  const std::vector<bis_body> bodies = {{BIS_SHAPE_CAPSULE, 0.5}};
  const std::vector<bis_segment> poses = {
      segment(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(2, 0, 0))};
  const ClosestPointQuery q(bodies, poses, 0.25,
                            ClosestPointMethod::kClosedForm);
  const ClosestPoints cp = q.query(poses.data(), Eigen::Vector3d(1, 0.2, 0));
  EXPECT_EQ(cp.distance, 1e-12);
  const ClosestPoints on = q.query(poses.data(), Eigen::Vector3d(1, 0, 0));
  EXPECT_EQ(on.distance, 1e-12);
  EXPECT_TRUE(on.robot.allFinite());
}

// ---------------------------------------------------------------------------
// Obstacle shapes.

// A uniformly random rotation from `rng` (Eigen's UnitRandom draws from
// std::rand, whose state depends on the order the tests run in).
Eigen::Matrix3d random_rotation(std::mt19937& rng) {
  std::normal_distribution<double> n;
  return Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng))
      .normalized()
      .toRotationMatrix();
}

// Random rigid placements of a chain of two capsules and two spheres (with
// and without radii), as in ClosedFormsAgreeWithFcl.
struct Robot {
  std::vector<bis_body> bodies;
  Eigen::Vector3d d1{4.5, 0, 0}, d2{0, 3.0, 0};
  std::vector<bis_segment> placed(const Eigen::Vector3d& base,
                                  const Eigen::Matrix3d& rot) const {
    const Eigen::Vector3d e1 = base + rot * d1, e2 = e1 + rot * d2;
    const Eigen::Vector3d s = base + rot * Eigen::Vector3d(0, 0, 2);
    std::vector<bis_segment> all = {segment(base, e1), segment(e1, e2),
                                    segment(s, s), segment(e2, e2)};
    std::vector<bis_segment> out;
    for (size_t i = 0; i < bodies.size(); ++i) out.push_back(all[i]);
    return out;
  }
};

// Capsules first, then spheres. With spheres only, the bodies take the
// first poses of the chain, turned into points by as_points.
Robot robot_of(std::mt19937& rng, bool capsules, bool spheres) {
  std::uniform_real_distribution<double> radius(0.0, 0.3);
  Robot r;
  if (capsules) {
    r.bodies.push_back({BIS_SHAPE_CAPSULE, radius(rng)});
    r.bodies.push_back({BIS_SHAPE_CAPSULE, 0.0});
  }
  if (spheres) {
    r.bodies.push_back({BIS_SHAPE_SPHERE, radius(rng)});
    r.bodies.push_back({BIS_SHAPE_SPHERE, 0.0});
  }
  return r;
}

// Degenerate poses (points at the segments' starts), for sphere bodies.
std::vector<bis_segment> as_points(std::vector<bis_segment> poses) {
  for (auto& p : poses)
    for (int k = 0; k < 3; ++k) p.b[k] = p.a[k];
  return poses;
}

ObstacleShape random_shape(std::mt19937& rng, ObstacleShape::Kind kind) {
  std::uniform_real_distribution<double> u(-1, 1);
  std::uniform_real_distribution<double> size(0.1, 1.5);
  std::uniform_real_distribution<double> yaw(-M_PI, M_PI);
  std::bernoulli_distribution zero_radius(0.3);
  switch (kind) {
    case ObstacleShape::Kind::kSphere:
      return ObstacleShape::sphere(zero_radius(rng) ? 0.0 : size(rng));
    case ObstacleShape::Kind::kCapsule: {
      Eigen::Vector3d axis(u(rng), u(rng), u(rng));
      axis = axis.normalized() * (0.2 + size(rng));
      return ObstacleShape::capsule(zero_radius(rng) ? 0.0 : 0.5 * size(rng),
                                    axis);
    }
    case ObstacleShape::Kind::kBox:
      return ObstacleShape::box(
          Eigen::Vector3d(size(rng), size(rng), size(rng)), yaw(rng));
  }
  return {};
}

// The distance from x to the body's core (its segment; a point for spheres).
double core_distance(const bis_body& body, const bis_segment& pose,
                     const Eigen::Vector3d& x) {
  const Eigen::Vector3d a(pose.a), b(pose.b);
  if (body.shape != BIS_SHAPE_CAPSULE || (b - a).squaredNorm() == 0)
    return (x - a).norm();
  return (x - closest_on_segment(a, b, x)).norm();
}

// The signed distance of x from the obstacle's surface (< 0 inside).
double surface_offset(const ObstacleShape& shape, const Eigen::Vector3d& center,
                      const Eigen::Vector3d& x) {
  switch (shape.kind) {
    case ObstacleShape::Kind::kSphere:
      return (x - center).norm() - shape.radius;
    case ObstacleShape::Kind::kCapsule:
      return (x - closest_on_segment(center - shape.half_axis,
                                     center + shape.half_axis, x))
                 .norm() -
             shape.radius;
    case ObstacleShape::Kind::kBox: {
      const Eigen::Vector3d b =
          Eigen::AngleAxisd(-shape.yaw, Eigen::Vector3d::UnitZ()) *
          (x - center);
      const Eigen::Vector3d h = shape.half_extents;
      const double outside = (b.cwiseMax(-h).cwiseMin(h) - b).norm();
      return outside > 0 ? outside : -(h - b.cwiseAbs()).minCoeff();
    }
  }
  return 0;
}

// Squared distance from x (box frame) to the box [-h, h].
double box_squared_distance(const Eigen::Vector3d& x,
                            const Eigen::Vector3d& h) {
  return (x.cwiseMax(-h).cwiseMin(h) - x).squaredNorm();
}

// The minimum over s in [0, 1] of the squared distance from a + s v to the
// box, by sampling s on a fine grid and refining around the best sample by
// golden-section search (f is convex, so that finds its minimum).
double brute_force_min(const Eigen::Vector3d& a, const Eigen::Vector3d& v,
                       const Eigen::Vector3d& h) {
  auto f = [&](double s) { return box_squared_distance(a + s * v, h); };
  const int n = 20000;
  int best = 0;
  double best_f = f(0);
  for (int k = 1; k <= n; ++k) {
    const double fk = f(double(k) / n);
    if (fk < best_f) best_f = fk, best = k;
  }
  double lo = std::max(0.0, double(best - 1) / n);
  double hi = std::min(1.0, double(best + 1) / n);
  const double g = 0.5 * (std::sqrt(5.0) - 1);
  for (int it = 0; it < 200; ++it) {
    const double x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo);
    if (f(x1) <= f(x2)) {
      hi = x2;
    } else {
      lo = x1;
    }
  }
  return std::min({best_f, f(lo), f(hi), f(0.5 * (lo + hi))});
}

// The distance from the bodies to a box obstacle by brute force (the
// minimum over bodies of brute_force_min, less the body radius).
double brute_force_box_distance(const std::vector<bis_body>& bodies,
                                const std::vector<bis_segment>& poses,
                                const ObstacleShape& box,
                                const Eigen::Vector3d& center) {
  const Eigen::Matrix3d rot_t =
      Eigen::AngleAxisd(-box.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  double best = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < bodies.size(); ++i) {
    const Eigen::Vector3d a(poses[i].a), b(poses[i].b);
    const Eigen::Vector3d v = bodies[i].shape == BIS_SHAPE_CAPSULE
                                  ? Eigen::Vector3d(b - a)
                                  : Eigen::Vector3d::Zero();
    const double f =
        brute_force_min(rot_t * (a - center), rot_t * v, box.half_extents);
    best = std::min(best, std::sqrt(f) - bodies[i].radius);
  }
  return best;
}

// Compares the closed forms with FCL on random placements, and checks that
// c_r lies on the critical body, c_o on the obstacle and |c_r - c_o| is the
// distance. With `gjk` (capsule bodies against a box, where FCL iterates),
// FCL may stop well above the minimum now and then: those outliers must be
// rare, the closed form below FCL and equal to brute-force minimisation.
void expect_agreement(ObstacleShape::Kind kind, bool capsules, bool spheres,
                      double tolerance, double point_tolerance, int seed,
                      bool gjk = false) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-5, 5);
  auto rnd = [&] { return Eigen::Vector3d(u(rng), u(rng), u(rng)); };
  int compared = 0, trials = 0, outliers = 0;
  double worst = 0, worst_point = 0;
  for (int config = 0; config < 20; ++config) {
    const Robot robot = robot_of(rng, capsules, spheres);
    const ObstacleShape shape = random_shape(rng, kind);
    auto place = [&](const Eigen::Vector3d& base, const Eigen::Matrix3d& rot) {
      auto poses = robot.placed(base, rot);
      return capsules ? poses : as_points(poses);
    };
    std::vector<bis_segment> poses =
        place(Eigen::Vector3d::Zero(), Eigen::Matrix3d::Identity());
    const ClosestPointQuery fcl(robot.bodies, poses, shape,
                                ClosestPointMethod::kFcl);
    const ClosestPointQuery closed(robot.bodies, poses, shape,
                                   ClosestPointMethod::kClosedForm);
    const ClosestPointQuery automatic(robot.bodies, poses, shape);
    EXPECT_TRUE(fcl.uses_fcl());
    EXPECT_FALSE(closed.uses_fcl());
    EXPECT_FALSE(automatic.uses_fcl());
    for (int trial = 0; trial < 50; ++trial, ++trials) {
      poses = place(rnd(), random_rotation(rng));
      const Eigen::Vector3d center = rnd();
      const ClosestPoints b = closed.query(poses.data(), center);
      const ClosestPoints c = automatic.query(poses.data(), center);
      EXPECT_EQ(b.distance, c.distance);
      // c_o is on the obstacle's surface (in the obstacle on overlap), c_r
      // on the critical body: at its radius from its core (the plugins'
      // point_jacobian relies on that); inside it on overlap.
      const bis_body& body = robot.bodies[b.body];
      const double core = core_distance(body, poses[b.body], b.robot);
      const double surface = surface_offset(shape, center, b.obstacle);
      if (b.distance > 1e-12) {
        EXPECT_NEAR(surface, 0, 1e-9) << trial;
        EXPECT_NEAR(core, body.radius, 1e-9) << trial;
        EXPECT_NEAR((b.robot - b.obstacle).norm(), b.distance, 1e-9) << trial;
      } else {
        EXPECT_LE(surface, 1e-9) << trial;
        EXPECT_LE(core, body.radius + 1e-9) << trial;
      }
      // FCL must not fail on overlap, but reports it differently.
      const ClosestPoints a = fcl.query(poses.data(), center);
      if (b.distance < 1e-3) continue;
      ++compared;
      if (gjk &&
          std::abs(a.distance - b.distance) > tolerance * (1 + a.distance)) {
        ++outliers;
        EXPECT_LT(b.distance, a.distance) << trial;
        EXPECT_NEAR(
            b.distance,
            brute_force_box_distance(robot.bodies, poses, shape, center), 1e-9)
            << trial;
        continue;
      }
      worst = std::max(worst, std::abs(a.distance - b.distance));
      EXPECT_NEAR(a.distance, b.distance, tolerance * (1 + a.distance))
          << "config " << config << " trial " << trial;
      // Two bodies at nearly equal distances may tie either way.
      if (a.body != b.body) continue;
      worst_point = std::max({worst_point, (a.robot - b.robot).norm(),
                              (a.obstacle - b.obstacle).norm()});
      EXPECT_NEAR((a.robot - b.robot).norm(), 0.0, point_tolerance) << trial;
      EXPECT_NEAR((a.obstacle - b.obstacle).norm(), 0.0, point_tolerance)
          << trial;
    }
  }
  EXPECT_GT(compared, trials / 2);
  EXPECT_LE(outliers, compared / 100);
  std::ostringstream out;
  out << std::scientific << std::setprecision(2) << worst << " / "
      << worst_point << ", " << outliers << " GJK outliers in " << compared;
  ::testing::Test::RecordProperty("worst_distance_and_point_difference",
                                  out.str());
}

TEST(ObstacleShapes, SphereObstacleAgreesWithFcl) {
  expect_agreement(ObstacleShape::Kind::kSphere, true, true, 1e-12, 1e-9, 11);
}

TEST(ObstacleShapes, CapsuleObstacleVsSpheresAgreesWithFcl) {
  expect_agreement(ObstacleShape::Kind::kCapsule, false, true, 1e-12, 1e-9, 12);
}

TEST(ObstacleShapes, CapsuleObstacleVsCapsulesAgreesWithFcl) {
  expect_agreement(ObstacleShape::Kind::kCapsule, true, false, 1e-12, 1e-9, 13);
}

TEST(ObstacleShapes, CapsuleObstacleVsMixedBodiesAgreesWithFcl) {
  expect_agreement(ObstacleShape::Kind::kCapsule, true, true, 1e-12, 1e-9, 14);
}

TEST(ObstacleShapes, BoxVsSpheresAgreesWithFcl) {
  expect_agreement(ObstacleShape::Kind::kBox, false, true, 1e-12, 1e-9, 15);
}

// FCL 0.7 has no closed form for capsule-box: it runs GJK, to the request's
// distance_tolerance (1e-12 in the host: about 1e-10 in the distance and
// 1e-6 in the points here, but now and then it stops centimetres above the
// minimum; FCL's default 1e-6 gave errors up to 1e-4).
TEST(ObstacleShapes, BoxVsCapsulesAgreesWithFclGjk) {
  expect_agreement(ObstacleShape::Kind::kBox, true, false, 1e-8, 1e-4, 16,
                   true);
}

TEST(ObstacleShapes, BoxVsMixedBodiesAgreesWithFclGjk) {
  expect_agreement(ObstacleShape::Kind::kBox, true, true, 1e-8, 1e-4, 17, true);
}

// The capsule-box closed form is exact: it matches brute-force minimisation
// over the segment parameter, including segments parallel to box faces (zero
// direction components, where the breakpoints vanish).
TEST(ObstacleShapes, CapsuleBoxMatchesBruteForce) {
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> u(-3, 3);
  std::uniform_real_distribution<double> size(0.1, 1.5);
  std::uniform_real_distribution<double> yaw(-M_PI, M_PI);
  std::uniform_real_distribution<double> radius(0.0, 0.3);
  std::uniform_int_distribution<int> zeros(0, 3);
  int separated = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const ObstacleShape box =
        ObstacleShape::box(Eigen::Vector3d(size(rng), size(rng), size(rng)),
                           trial % 4 == 0 ? 0.0 : yaw(rng));
    const Eigen::Vector3d center(u(rng), u(rng), u(rng));
    const Eigen::Vector3d a = center + Eigen::Vector3d(u(rng), u(rng), u(rng));
    Eigen::Vector3d v(u(rng), u(rng), u(rng));
    if (box.yaw == 0) {
      // Axis-aligned with the box: zero some components.
      const int z = zeros(rng);
      for (int k = 0; k < z && k < 2; ++k) v[(trial + k) % 3] = 0;
    }
    const double r = trial % 3 == 0 ? 0.0 : radius(rng);
    const std::vector<bis_body> bodies = {{BIS_SHAPE_CAPSULE, r}};
    const std::vector<bis_segment> poses = {segment(a, a + v)};
    const ClosestPointQuery q(bodies, poses, box,
                              ClosestPointMethod::kClosedForm);
    const ClosestPoints cp = q.query(poses.data(), center);
    const Eigen::Matrix3d rot =
        Eigen::AngleAxisd(box.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    const Eigen::Vector3d a_box = rot.transpose() * (a - center);
    const Eigen::Vector3d v_box = rot.transpose() * v;
    const double f_min = brute_force_min(a_box, v_box, box.half_extents);
    const double expect = std::sqrt(f_min) - r;
    if (expect <= 1e-12) {
      EXPECT_EQ(cp.distance, 1e-12) << trial;
      continue;
    }
    ++separated;
    EXPECT_NEAR(cp.distance, expect, 1e-9) << trial;
    // Never above the sampled minimum: the closed form finds the minimum.
    EXPECT_LE(cp.distance, expect + 1e-12) << trial;
    // c_o on the box's surface, c_r on the capsule's.
    const Eigen::Vector3d o_box = rot.transpose() * (cp.obstacle - center);
    EXPECT_NEAR(box_squared_distance(o_box, box.half_extents), 0, 1e-20);
    EXPECT_NEAR((o_box.cwiseAbs() - box.half_extents).cwiseAbs().minCoeff(), 0,
                1e-9);
    EXPECT_NEAR(core_distance(bodies[0], poses[0], cp.robot), r, 1e-9);
    EXPECT_NEAR((cp.robot - cp.obstacle).norm(), cp.distance, 1e-9);
  }
  EXPECT_GT(separated, 1000);
}

// Inside a box: distance 1e-12 (as for every overlap), and a body core
// point inside the box is both c_r and c_o.
TEST(ObstacleShapes, BoxOverlap) {
  const ObstacleShape box =
      ObstacleShape::box(Eigen::Vector3d(1.0, 0.5, 0.25), 0.3);
  const Eigen::Vector3d center(2, -1, 0.5);
  const Eigen::Vector3d inside = center + Eigen::Vector3d(0.2, 0.1, -0.1);
  for (double r : {0.0, 0.3}) {
    const std::vector<bis_body> bodies = {{BIS_SHAPE_SPHERE, r}};
    const std::vector<bis_segment> poses = {segment(inside, inside)};
    for (auto method :
         {ClosestPointMethod::kClosedForm, ClosestPointMethod::kAuto}) {
      const ClosestPointQuery q(bodies, poses, box, method);
      const ClosestPoints cp = q.query(poses.data(), center);
      EXPECT_EQ(cp.distance, 1e-12);
      EXPECT_EQ(cp.robot, inside);
      EXPECT_EQ(cp.obstacle, inside);
    }
  }
  // A capsule through the box: the first point of the segment inside it.
  {
    const Eigen::Vector3d a = center + Eigen::Vector3d(0, 0, -2);
    const Eigen::Vector3d b = center + Eigen::Vector3d(0, 0, 2);
    const std::vector<bis_body> bodies = {{BIS_SHAPE_CAPSULE, 0.1}};
    const std::vector<bis_segment> poses = {segment(a, b)};
    const ClosestPointQuery q(bodies, poses, box);
    const ClosestPoints cp = q.query(poses.data(), center);
    EXPECT_EQ(cp.distance, 1e-12);
    EXPECT_EQ(cp.robot, cp.obstacle);
    EXPECT_NEAR((cp.robot - (center + Eigen::Vector3d(0, 0, -0.25))).norm(), 0,
                1e-12);
  }
  // A sphere whose centre is outside but within its radius: c_o on the box,
  // c_r on the sphere towards it.
  {
    const Eigen::Vector3d p = center + Eigen::Vector3d(0, 0, 0.35);
    const std::vector<bis_body> bodies = {{BIS_SHAPE_SPHERE, 0.2}};
    const std::vector<bis_segment> poses = {segment(p, p)};
    const ClosestPointQuery q(bodies, poses, box);
    const ClosestPoints cp = q.query(poses.data(), center);
    EXPECT_EQ(cp.distance, 1e-12);
    EXPECT_NEAR((cp.obstacle - (center + Eigen::Vector3d(0, 0, 0.25))).norm(),
                0, 1e-12);
    EXPECT_NEAR((cp.robot - (center + Eigen::Vector3d(0, 0, 0.15))).norm(), 0,
                1e-12);
  }
}

// The sphere constructor keeps exactly the arithmetic it had (results of the
// legacy world must stay bit-identical). This is the expression it had.
ClosestPoints legacy_sphere(const std::vector<bis_body>& bodies,
                            const bis_segment* poses,
                            const std::vector<bool>& capsule,
                            const Eigen::Vector3d& center,
                            double obstacle_radius) {
  ClosestPoints best;
  best.distance = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < bodies.size(); ++i) {
    const Eigen::Vector3d a(poses[i].a);
    Eigen::Vector3d sp = a;
    if (capsule[i]) {
      const Eigen::Vector3d b(poses[i].b);
      const Eigen::Vector3d v = b - a;
      const Eigen::Vector3d w = center - a;
      const double c1 = w.dot(v);
      const double c2 = v.dot(v);
      sp = c1 <= 0 ? a : c2 <= c1 ? b : Eigen::Vector3d(a + v * (c1 / c2));
    }
    const Eigen::Vector3d diff = center - sp;
    const double len = diff.norm();
    const double distance = len - bodies[i].radius - obstacle_radius;
    if (distance < best.distance) {
      best.distance = distance;
      best.body = static_cast<uint32_t>(i);
      if (len > 0) {
        best.robot = sp + diff * (bodies[i].radius / len);
        best.obstacle = center - diff * (obstacle_radius / len);
      } else {
        best.robot = sp;
        best.obstacle = center;
      }
    }
  }
  if (best.distance < 1e-12) best.distance = 1e-12;
  return best;
}

bool bit_equal(double x, double y) { return std::memcmp(&x, &y, 8) == 0; }
bool bit_equal(const Eigen::Vector3d& x, const Eigen::Vector3d& y) {
  return bit_equal(x[0], y[0]) && bit_equal(x[1], y[1]) &&
         bit_equal(x[2], y[2]);
}

TEST(ObstacleShapes, SphereConstructorIsBitIdenticalToBefore) {
  std::mt19937 rng(31);
  std::uniform_real_distribution<double> u(-5, 5);
  auto rnd = [&] { return Eigen::Vector3d(u(rng), u(rng), u(rng)); };
  for (double obstacle_radius : {0.0, 0.25}) {
    const Robot robot = robot_of(rng, true, true);
    std::vector<bis_segment> poses =
        robot.placed(Eigen::Vector3d::Zero(), Eigen::Matrix3d::Identity());
    const std::vector<bool> capsule = {true, true, false, false};
    const ClosestPointQuery by_radius(robot.bodies, poses, obstacle_radius);
    const ClosestPointQuery by_shape(robot.bodies, poses,
                                     ObstacleShape::sphere(obstacle_radius));
    for (int trial = 0; trial < 2000; ++trial) {
      poses = robot.placed(rnd(), random_rotation(rng));
      // Some centres on a body's core, to cover len == 0.
      const Eigen::Vector3d center =
          trial % 50 == 0 ? Eigen::Vector3d(poses[2].a) : rnd();
      const ClosestPoints expect = legacy_sphere(
          robot.bodies, poses.data(), capsule, center, obstacle_radius);
      for (const ClosestPointQuery* q : {&by_radius, &by_shape}) {
        const ClosestPoints cp = q->query(poses.data(), center);
        EXPECT_TRUE(bit_equal(cp.distance, expect.distance)) << trial;
        EXPECT_EQ(cp.body, expect.body) << trial;
        EXPECT_TRUE(bit_equal(cp.robot, expect.robot)) << trial;
        EXPECT_TRUE(bit_equal(cp.obstacle, expect.obstacle)) << trial;
      }
    }
  }
}

TEST(ObstacleShapes, RejectsInvalidSizes) {
  const std::vector<bis_body> bodies = {{BIS_SHAPE_SPHERE, 0.0}};
  const std::vector<bis_segment> poses = {
      segment(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero())};
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const ObstacleShape& bad :
       {ObstacleShape::sphere(-1), ObstacleShape::sphere(nan),
        ObstacleShape::capsule(-0.1, Eigen::Vector3d(1, 0, 0)),
        ObstacleShape::capsule(0.1, Eigen::Vector3d(nan, 0, 0)),
        ObstacleShape::box(Eigen::Vector3d(1, -1, 1)),
        ObstacleShape::box(Eigen::Vector3d(1, 1, 1), nan)}) {
    EXPECT_THROW(ClosestPointQuery(bodies, poses, bad), std::invalid_argument);
  }
}

}  // namespace
}  // namespace bis::host
