// Conformance of every bundled robot model, driven through its C ABI table:
// the analytic derivatives (dynamics Jacobian, g, h') agree with central
// finite differences, and the kinematic outputs agree with one another, at
// random admissible states.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "robots/model_cases.hpp"
#include "robots/robot_instance.hpp"

namespace bis::test {
namespace {

constexpr int kStates = 200;
constexpr double kStep = 1e-6;       // finite-difference step
constexpr double kTolerance = 1e-6;  // scale-aware relative error

// Largest |a - b| / max(1, |a|, |b|) over the entries.
double relative_error(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  double worst = 0.0;
  for (Eigen::Index i = 0; i < a.size(); ++i) {
    const double x = a.data()[i], y = b.data()[i];
    worst = std::max(
        worst, std::abs(x - y) / std::max({1.0, std::abs(x), std::abs(y)}));
  }
  return worst;
}

// Central difference of fn (R^n -> R^m) at x, one column per component.
template <class Fn>
Eigen::MatrixXd central_difference(const Eigen::VectorXd& x, Fn fn) {
  const Eigen::VectorXd f0 = fn(x);
  Eigen::MatrixXd jacobian(f0.size(), x.size());
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    Eigen::VectorXd plus = x, minus = x;
    plus[i] += kStep;
    minus[i] -= kStep;
    jacobian.col(i) = (fn(plus) - fn(minus)) / (2.0 * kStep);
  }
  return jacobian;
}

// A sample within [lo, hi]; unbounded sides are replaced by +-6 (positions
// in the benchmark stay within a few metres; angles wrap anyway).
double sample(std::mt19937_64& rng, double lo, double hi) {
  lo = std::isfinite(lo) ? lo : -6.0;
  hi = std::isfinite(hi) ? hi : 6.0;
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

class Conformance : public ::testing::TestWithParam<ModelCase> {
 protected:
  Conformance() : robot_(GetParam().info, GetParam().params) {}

  struct Sample {
    Eigen::VectorXd x, u;
  };
  // Random states within the box, projected onto the admissible set, and
  // random controls within their limits; the seed is fixed.
  std::vector<Sample> samples() {
    std::mt19937_64 rng(20240607);
    const Limits l = robot_.limits();
    std::vector<Sample> out;
    for (int k = 0; k < kStates; ++k) {
      Eigen::VectorXd x(robot_.nx()), u(robot_.nu());
      for (int i = 0; i < x.size(); ++i)
        x[i] = sample(rng, l.x_min[i], l.x_max[i]);
      for (int i = 0; i < u.size(); ++i)
        u[i] = sample(rng, l.u_min[i], l.u_max[i]);
      out.push_back({robot_.project_state(x), u});
    }
    return out;
  }

  // The parameter along a body's segment that the model itself will use
  // for the world point at parameter s.
  double effective_parameter(int body, double s, const bis_segment& pose) {
    if (body != 0 || GetParam().min_base_offset <= 0.0) return s;
    const double length = (point_of(pose.b) - point_of(pose.a)).norm();
    return std::max(s, std::min(1.0, GetParam().min_base_offset / length));
  }

  // The world point of a body at segment parameter s and state x.
  Eigen::Vector3d material_point(const Eigen::VectorXd& x, int body, double s) {
    const bis_segment pose = robot_.body_poses(x)[body];
    return point_of(pose.a) + s * (point_of(pose.b) - point_of(pose.a));
  }

  RobotInstance robot_;
};

TEST_P(Conformance, DescribesConsistentDimensions) {
  const bis_robot_description& d = robot_.description();
  EXPECT_EQ(d.state_dim, 2 * d.control_dim);
  EXPECT_TRUE(d.workspace_dim == 2 || d.workspace_dim == 3);
  EXPECT_GE(d.body_count, 1u);
  EXPECT_EQ(robot_.bodies().size(), d.body_count);
  EXPECT_NE(robot_.point_jacobian_status(robot_.initial_state(), d.body_count),
            BIS_STATUS_OK);
}

TEST_P(Conformance, DynamicsJacobianMatchesFiniteDifferences) {
  for (const Sample& s : samples()) {
    const Eigen::MatrixXd numeric = central_difference(
        s.x, [&](const Eigen::VectorXd& x) { return robot_.x_dot(x, s.u); });
    ASSERT_LE(relative_error(robot_.dynamics_jacobian(s.x, s.u), numeric),
              kTolerance)
        << "x = " << s.x.transpose();
  }
}

TEST_P(Conformance, InputMatrixMatchesFiniteDifferences) {
  for (const Sample& s : samples()) {
    Eigen::VectorXd f;
    Eigen::MatrixXd g;
    robot_.dynamics(s.x, f, g);
    const Eigen::MatrixXd numeric = central_difference(
        s.u, [&](const Eigen::VectorXd& u) { return robot_.x_dot(s.x, u); });
    ASSERT_LE(relative_error(g, numeric), kTolerance)
        << "x = " << s.x.transpose();
  }
}

TEST_P(Conformance, PlanarModelsStayInThePlane) {
  if (robot_.description().workspace_dim != 2) GTEST_SKIP();
  for (const Sample& s : samples()) {
    for (const bis_segment& pose : robot_.body_poses(s.x)) {
      ASSERT_EQ(pose.a[2], 0.0);
      ASSERT_EQ(pose.b[2], 0.0);
    }
    const auto [p, v] = robot_.end_effector(s.x);
    ASSERT_EQ(p.z(), 0.0);
    ASSERT_EQ(v.z(), 0.0);
  }
}

// The 6 x n_x point Jacobian, checked three ways for a random material
// point of every body: position rows against finite differences of the
// point's position, the velocity against J_pos x_dot, and the velocity rows
// against finite differences of the velocity output.
TEST_P(Conformance, PointJacobianMatchesFiniteDifferences) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const int bodies = static_cast<int>(robot_.description().body_count);
  for (const Sample& sample : samples()) {
    for (int body = 0; body < bodies; ++body) {
      const std::vector<bis_segment> poses = robot_.body_poses(sample.x);
      const double s = effective_parameter(body, unit(rng), poses[body]);
      const PointJacobian pj = robot_.point_jacobian(
          sample.x, body, material_point(sample.x, body, s));

      const Eigen::MatrixXd position_numeric = central_difference(
          sample.x, [&](const Eigen::VectorXd& x) -> Eigen::VectorXd {
            return material_point(x, body, s);
          });
      ASSERT_LE(relative_error(pj.jacobian.topRows(3), position_numeric),
                kTolerance)
          << "body " << body << ", s " << s << ", x " << sample.x.transpose();

      const Eigen::Vector3d velocity =
          pj.jacobian.topRows(3) * robot_.x_dot(sample.x, sample.u);
      ASSERT_LE(relative_error(pj.velocity, velocity), kTolerance)
          << "body " << body << ", s " << s << ", x " << sample.x.transpose();

      const Eigen::MatrixXd velocity_numeric = central_difference(
          sample.x, [&](const Eigen::VectorXd& x) -> Eigen::VectorXd {
            return robot_.point_jacobian(x, body, material_point(x, body, s))
                .velocity;
          });
      ASSERT_LE(relative_error(pj.jacobian.bottomRows(3), velocity_numeric),
                kTolerance)
          << "body " << body << ", s " << s << ", x " << sample.x.transpose();
    }
  }
}

TEST_P(Conformance, EndEffectorVelocityIsRateOfItsPosition) {
  for (const Sample& s : samples()) {
    const Eigen::VectorXd x_dot = robot_.x_dot(s.x, s.u);
    const Eigen::Vector3d numeric =
        (robot_.end_effector(s.x + kStep * x_dot).first -
         robot_.end_effector(s.x - kStep * x_dot).first) /
        (2.0 * kStep);
    ASSERT_LE(relative_error(robot_.end_effector(s.x).second, numeric),
              kTolerance)
        << "x = " << s.x.transpose();
  }
}

TEST_P(Conformance, EndEffectorIsTheTipOfTheLastBody) {
  for (const Sample& s : samples()) {
    const bis_segment last = robot_.body_poses(s.x).back();
    ASSERT_LE(relative_error(robot_.end_effector(s.x).first, point_of(last.b)),
              1e-12);
  }
}

TEST_P(Conformance, ProjectionIsIdempotentAndKeepsTheBox) {
  const Limits l = robot_.limits();
  for (const Sample& s : samples()) {
    const Eigen::VectorXd once = s.x;  // samples are already projected
    // Equal up to rounding: a joint lifted exactly onto the ground may sit
    // an ulp below it.
    ASSERT_LE(relative_error(robot_.project_state(once), once), 1e-12)
        << "x = " << once.transpose();
    for (int i = 0; i < once.size(); ++i) {
      ASSERT_GE(once[i], l.x_min[i]);
      ASSERT_LE(once[i], l.x_max[i]);
    }
  }
}

TEST_P(Conformance, InitialStateIsAdmissible) {
  const Eigen::VectorXd x0 = robot_.initial_state();
  const Limits l = robot_.limits();
  EXPECT_TRUE((x0.array() >= l.x_min.array()).all()) << x0.transpose();
  EXPECT_TRUE((x0.array() <= l.x_max.array()).all()) << x0.transpose();
  EXPECT_EQ(robot_.project_state(x0), x0);
}

INSTANTIATE_TEST_SUITE_P(robots, Conformance,
                         ::testing::ValuesIn(all_model_cases()),
                         [](const auto& info) { return info.param.label; });

}  // namespace
}  // namespace bis::test
