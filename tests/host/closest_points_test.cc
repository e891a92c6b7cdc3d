// Closest points: FCL (the reference) against hand-written closed forms,
// and the host's closed forms against FCL.
#include "geometry/closest_points.h"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <random>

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

}  // namespace
}  // namespace bis::host
