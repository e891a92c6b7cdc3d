// scara's bis_velocity_quirk: BIS v1.0's SCARA computes the y velocity of a
// point at distances (w1, w2) along links 1 and 2 as
//   v_y = w1 cos(t1) t1_dot + w2 cos(t1 + t2) t2_dot
// (without link 2's t1_dot term), with x exact, and uses the Jacobian of
// that velocity. Checked against those closed forms, and against the exact
// model where the quirk has no effect (points on link 1).
#include <gtest/gtest.h>

#include <cmath>

#include "robots/scara/scara.hpp"

namespace bis::robots {
namespace {

Scara make(bool quirk) {
  const bis_param_value v[] = {{"bis_velocity_quirk", quirk ? 1.0 : 0.0}};
  return Scara(Params(Scara::kParams, v, 1));
}

constexpr double kL1 = 4.5, kL2 = 4.5;
const Vec3 kBase(-4, -4, 0);

// A material point at (w1, w2) (w2 > 0 only with w1 = kL1: on link 2).
Vec3 material_point(const Scara::State& x, double w1, double w2) {
  return kBase + Vec3(w1 * std::cos(x[0]) + w2 * std::cos(x[0] + x[1]),
                      w1 * std::sin(x[0]) + w2 * std::sin(x[0] + x[1]), 0);
}

TEST(robots_scara_bis_velocity, PointOnLinkTwoFollowsBis) {
  const Scara quirk = make(true), exact = make(false);
  const Scara::State x(0.4, -0.9, 0.6, -0.3);
  const double w1 = kL1, w2 = 3.0;
  const double s1 = std::sin(x[0]), c1 = std::cos(x[0]);
  const double s12 = std::sin(x[0] + x[1]), c12 = std::cos(x[0] + x[1]);
  Vec3 v, v_exact;
  Scara::PointJacobian j, j_exact;
  quirk.point_jacobian(x, 1, material_point(x, w1, w2), v, j);
  exact.point_jacobian(x, 1, material_point(x, w1, w2), v_exact, j_exact);
  EXPECT_NEAR(v.x(), (-w1 * s1 - w2 * s12) * x[2] - w2 * s12 * x[3], 1e-12);
  EXPECT_NEAR(v.y(), w1 * c1 * x[2] + w2 * c12 * x[3], 1e-12);
  EXPECT_NEAR(v_exact.y() - v.y(), w2 * c12 * x[2], 1e-12);
  // The Jacobian of BIS's velocity, row v_y.
  EXPECT_NEAR(j(4, 0), -w1 * s1 * x[2] - w2 * s12 * x[3], 1e-12);
  EXPECT_NEAR(j(4, 1), -w2 * s12 * x[3], 1e-12);
  EXPECT_NEAR(j(4, 2), w1 * c1, 1e-12);
  EXPECT_NEAR(j(4, 3), w2 * c12, 1e-12);
  // Everything else is the exact model's.
  for (int r = 0; r < 6; ++r) {
    if (r == 4) continue;
    for (int c = 0; c < 4; ++c)
      EXPECT_EQ(j(r, c), j_exact(r, c)) << "row " << r << " col " << c;
  }
}

TEST(robots_scara_bis_velocity, LinkOneIsExact) {
  const Scara quirk = make(true), exact = make(false);
  const Scara::State x(0.4, -0.9, 0.6, -0.3);
  Vec3 v, v_exact;
  Scara::PointJacobian j, j_exact;
  quirk.point_jacobian(x, 0, material_point(x, 2.0, 0), v, j);
  exact.point_jacobian(x, 0, material_point(x, 2.0, 0), v_exact, j_exact);
  EXPECT_EQ(v, v_exact);
  EXPECT_EQ(j, j_exact);
}

TEST(robots_scara_bis_velocity, EndEffectorSpeedLimitUsesBisVelocity) {
  const Scara quirk = make(true), exact = make(false);
  // theta = (0, 0), both links along x, rates (0.5, -0.5): the exact
  // end-effector velocity is (0, (l1 + l2) 0.5 - l2 0.5) = (0, 2.25), above
  // the limit 2, BIS's is (0, l1 0.5 - l2 0.5) = 0: the exact model slows
  // the joints, the quirk sees a resting end effector and leaves them.
  Scara::State x(0.0, 0.0, 0.5, -0.5);
  Vec3 p, v;
  quirk.end_effector(x, p, v);
  EXPECT_NEAR(v.norm(), 0.0, 1e-12);
  Scara::State a = x, b = x;
  quirk.project_state(a);
  exact.project_state(b);
  EXPECT_EQ(a, x);
  EXPECT_LT(b[2], x[2]);
  exact.end_effector(b, p, v);
  EXPECT_LE(v.norm(), 2.0);
}

}  // namespace
}  // namespace bis::robots
