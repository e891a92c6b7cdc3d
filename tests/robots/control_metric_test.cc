// The control metric of ABI 1.1, driven through the models' C ABI tables.
// arm4dof declares Q = J^T J (J the end-effector position Jacobian in the
// joint angles); it is checked against an independent truth, J from central
// finite differences of the end-effector position and velocity the model
// reports, and against its meaning: (u - u0)^T Q (u - u0) is the squared
// difference of the end-effector accelerations that u and u0 cause. The
// other bundled models declare none.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "robots/model_cases.hpp"
#include "robots/robot_instance.hpp"
#include "support/dense_reference.hpp"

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

const bis_robot_plugin& table_of(const bis_plugin_info* info) {
  return *reinterpret_cast<const bis_robot_plugin*>(info);
}

std::vector<ModelCase> cases(bool arm) {
  std::vector<ModelCase> out;
  for (const ModelCase& c : all_model_cases()) {
    if (c.declares_metric == arm) out.push_back(c);
  }
  return out;
}

// The other bundled models' tables have the 1.1 size (the wrapper writes
// every table whole) and no control_metric.
class NoControlMetric : public ::testing::TestWithParam<ModelCase> {};

TEST_P(NoControlMetric, TableDeclaresNone) {
  const bis_robot_plugin& table = table_of(GetParam().info);
  EXPECT_EQ(table.info.struct_size, sizeof(bis_robot_plugin));
  EXPECT_EQ(table.control_metric, nullptr);
}

INSTANTIATE_TEST_SUITE_P(robots, NoControlMetric,
                         ::testing::ValuesIn(cases(false)),
                         [](const auto& info) { return info.param.label; });

class ControlMetric : public ::testing::TestWithParam<ModelCase> {
 protected:
  ControlMetric()
      : robot_(GetParam().info, GetParam().params),
        table_(table_of(GetParam().info)) {
    CreateResult created =
        create_through_abi(*GetParam().info, GetParam().params);
    if (created.status != BIS_STATUS_OK)
      throw std::runtime_error("create failed: " + created.message);
    instance_ = created.instance;
  }
  ~ControlMetric() override { table_.info.destroy(instance_); }

  // Q(x) through the table (the test fails on a non-ok status).
  Eigen::MatrixXd metric(const Eigen::VectorXd& x) {
    Eigen::MatrixXd q =
        Eigen::MatrixXd::Constant(robot_.nu(), robot_.nu(), std::nan(""));
    char text[256] = {0};
    bis_message message{text, sizeof(text)};
    EXPECT_EQ(table_.control_metric(instance_, x.data(), q.data(), &message),
              BIS_STATUS_OK)
        << text;
    return q;
  }

  struct Sample {
    Eigen::VectorXd x, u, u0;
  };
  // Random states within the box, projected onto the admissible set, and
  // two random controls within their limits; the seed is fixed.
  std::vector<Sample> samples() {
    std::mt19937_64 rng(20240611);
    const Limits l = robot_.limits();
    auto within = [&](double lo, double hi) {  // a continuous joint: +-pi
      lo = std::isfinite(lo) ? lo : -std::numbers::pi;
      hi = std::isfinite(hi) ? hi : std::numbers::pi;
      return std::uniform_real_distribution<double>(lo, hi)(rng);
    };
    std::vector<Sample> out;
    for (int k = 0; k < kStates; ++k) {
      const int n = robot_.nu();
      Eigen::VectorXd x(2 * n), u(n), u0(n);
      for (int i = 0; i < 2 * n; ++i) x[i] = within(l.x_min[i], l.x_max[i]);
      for (int i = 0; i < n; ++i) {
        u[i] = within(l.u_min[i], l.u_max[i]);
        u0[i] = within(l.u_min[i], l.u_max[i]);
      }
      out.push_back({robot_.project_state(x), u, u0});
    }
    return out;
  }

  // d(end-effector position)/d(joint angles) by central differences: 3 x 4.
  Eigen::MatrixXd position_jacobian(const Eigen::VectorXd& x) {
    const int n = robot_.nu();
    Eigen::MatrixXd j(3, n);
    for (int i = 0; i < n; ++i) {
      Eigen::VectorXd plus = x, minus = x;
      plus[i] += kStep;
      minus[i] -= kStep;
      j.col(i) =
          (robot_.end_effector(plus).first - robot_.end_effector(minus).first) /
          (2.0 * kStep);
    }
    return j;
  }
  // d(end-effector velocity)/d(joint rates) by central differences: 3 x 4.
  Eigen::MatrixXd velocity_jacobian(const Eigen::VectorXd& x) {
    const int n = robot_.nu();
    Eigen::MatrixXd j(3, n);
    for (int i = 0; i < n; ++i) {
      Eigen::VectorXd plus = x, minus = x;
      plus[n + i] += kStep;
      minus[n + i] -= kStep;
      j.col(i) = (robot_.end_effector(plus).second -
                  robot_.end_effector(minus).second) /
                 (2.0 * kStep);
    }
    return j;
  }
  // The end-effector acceleration that control u causes at x: the rate of
  // the reported end-effector velocity along x_dot = f(x) + g(x) u.
  Eigen::Vector3d acceleration(const Eigen::VectorXd& x,
                               const Eigen::VectorXd& u) {
    const Eigen::VectorXd x_dot = robot_.x_dot(x, u);
    return (robot_.end_effector(x + kStep * x_dot).second -
            robot_.end_effector(x - kStep * x_dot).second) /
           (2.0 * kStep);
  }

  RobotInstance robot_;
  const bis_robot_plugin& table_;
  void* instance_ = nullptr;
};

TEST_P(ControlMetric, TableDeclaresIt) {
  EXPECT_EQ(table_.info.struct_size, sizeof(bis_robot_plugin));
  EXPECT_GE(table_.info.abi_minor, 1u);
  EXPECT_NE(table_.control_metric, nullptr);
}

TEST_P(ControlMetric, IsJacobianGramianFromFiniteDifferences) {
  for (const Sample& s : samples()) {
    const Eigen::MatrixXd j = position_jacobian(s.x);
    ASSERT_LE(relative_error(metric(s.x), j.transpose() * j), kTolerance)
        << "x = " << s.x.transpose();
  }
}

// Velocity = J q_dot: the same J from the velocity output; so |J (u - u0)|^2
// with that J is the metric's quadratic form too.
TEST_P(ControlMetric, VelocityJacobianGivesTheSameForm) {
  for (const Sample& s : samples()) {
    const Eigen::MatrixXd jp = position_jacobian(s.x);
    const Eigen::MatrixXd jv = velocity_jacobian(s.x);
    ASSERT_LE(relative_error(jv, jp), kTolerance) << "x = " << s.x.transpose();
    const Eigen::VectorXd du = s.u - s.u0;
    const Eigen::MatrixXd q = metric(s.x);
    const double form = du.dot(q * du);
    const double squared = (jv * du).squaredNorm();
    ASSERT_LE(std::abs(form - squared) / std::max({1.0, form, squared}),
              kTolerance)
        << "x = " << s.x.transpose();
  }
}

// The meaning: (u - u0)^T Q (u - u0) = |a(u) - a(u0)|^2, a(u) the
// end-effector acceleration u causes (the J_dot q_dot part is common), here
// from finite differences of the reported velocity along the dynamics.
TEST_P(ControlMetric, FormIsSquaredEndEffectorAccelerationDifference) {
  for (const Sample& s : samples()) {
    const Eigen::VectorXd du = s.u - s.u0;
    const double form = du.dot(metric(s.x) * du);
    const double squared =
        (acceleration(s.x, s.u) - acceleration(s.x, s.u0)).squaredNorm();
    ASSERT_LE(std::abs(form - squared) / std::max({1.0, form, squared}),
              kTolerance)
        << "x = " << s.x.transpose();
  }
}

// Symmetric (exactly), positive semi-definite, and of rank 3 at generic
// states: n - 3 eigenvalues ~0, whose eigenvectors are self-motions (the
// end-effector position does not move to first order along them), and three
// clearly positive ones. The metric does not depend on the joint rates.
TEST_P(ControlMetric, IsSymmetricPsdOfRankThree) {
  const int n = robot_.nu();
  for (const Sample& s : samples()) {
    const Eigen::MatrixXd q = metric(s.x);
    ASSERT_EQ(q, q.transpose()) << "x = " << s.x.transpose();
    const bis::testing::SymmetricEigen eig = bis::testing::symmetric_eigen(q);
    ASSERT_TRUE(eig.ok);
    const Eigen::VectorXd& lambda = eig.values;  // ascending
    const double largest = lambda[n - 1];
    ASSERT_GT(largest, 0.0);
    for (int i = 0; i < n - 3; ++i) {
      EXPECT_LE(std::abs(lambda[i]), 1e-12 * largest)
          << "x = " << s.x.transpose();
      EXPECT_LE((position_jacobian(s.x) * eig.vectors.col(i)).norm(), 1e-6)
          << "x = " << s.x.transpose();
    }
    EXPECT_GT(lambda[n - 3], 1e-8 * largest) << "x = " << s.x.transpose();

    Eigen::VectorXd moving = s.x;
    for (int i = 0; i < n; ++i) moving[n + i] = 0.1 * (i % 3) - s.x[n + i];
    ASSERT_EQ(metric(moving), q);
  }
}

// At a singular state the rank drops: the arm straight up (theta1 = pi/2,
// theta2 = theta3 = 0) has its end effector on the yaw axis, so yaw does
// not move it, and every pitch joint moves it along the same horizontal
// direction: rank 1. The metric stays PSD and equal to J^T J.
TEST_P(ControlMetric, LosesRankAtASingularState) {
  // arm4dof's geometry (built in or as URDF) only.
  if (GetParam().label.rfind("arm4dof", 0) != 0) GTEST_SKIP();
  Eigen::VectorXd x = Eigen::VectorXd::Zero(8);
  x[1] = std::numbers::pi / 2.0;
  const Eigen::MatrixXd q = metric(x);
  const bis::testing::SymmetricEigen eig = bis::testing::symmetric_eigen(q);
  ASSERT_TRUE(eig.ok);
  const Eigen::VectorXd& lambda = eig.values;
  ASSERT_GT(lambda[3], 1.0);
  for (int i = 0; i < 3; ++i)
    EXPECT_LE(std::abs(lambda[i]), 1e-12 * lambda[3]) << i;
  const Eigen::MatrixXd j = position_jacobian(x);
  EXPECT_LE(relative_error(q, j.transpose() * j), kTolerance);
}

INSTANTIATE_TEST_SUITE_P(robots, ControlMetric,
                         ::testing::ValuesIn(cases(true)),
                         [](const auto& info) { return info.param.label; });

}  // namespace
}  // namespace bis::test
