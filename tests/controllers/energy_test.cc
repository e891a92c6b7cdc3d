// Checks bis/energy.hpp against central finite differences on a nonlinear
// point robot in cylindrical coordinates, x = (r, theta, z, r_dot,
// theta_dot, z_dot): c_r = (r cos theta, r sin theta, z). The energies are
// recomputed here from their definitions, independently of the library.
#include "bis/energy.hpp"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>

#include "controllers/random_inputs.hpp"

namespace bis {
namespace {

using testing::Rng;

struct Obstacle {
  Vec3 p, v, a;
};

// [c_r; c_r_dot] of the cylindrical robot at state x.
Eigen::Matrix<double, 6, 1> robot_point(const Eigen::VectorXd& x) {
  const double r = x[0], th = x[1], z = x[2];
  const double rd = x[3], thd = x[4], zd = x[5];
  Eigen::Matrix<double, 6, 1> c;
  c << r * std::cos(th), r * std::sin(th), z,
      rd * std::cos(th) - r * thd * std::sin(th),
      rd * std::sin(th) + r * thd * std::cos(th), zd;
  return c;
}

// The energy straight from its definition.
double energy_of(EnergyKind kind, double d_min, double gain,
                 const Eigen::Matrix<double, 6, 1>& c, const Vec3& o,
                 const Vec3& o_dot) {
  const Vec3 p = c.head<3>() - o, v = c.tail<3>() - o_dot;
  const double d = p.norm(), d_dot = p.dot(v) / d;
  return kind == EnergyKind::kSafetyIndex ? d_min * d_min - d * d - gain * d_dot
                                          : d_min - d - gain * d_dot;
}

Eigen::MatrixXd jacobian_fd(const Eigen::VectorXd& x) {
  Eigen::MatrixXd j(6, x.size());
  const double h = 1e-6;
  for (int i = 0; i < x.size(); ++i) {
    Eigen::VectorXd xp = x, xm = x;
    xp[i] += h;
    xm[i] -= h;
    j.col(i) = (robot_point(xp) - robot_point(xm)) / (2 * h);
  }
  return j;
}

struct Case {
  Eigen::VectorXd x, f;
  Eigen::MatrixXd g, jac;
  Obstacle obs;
  bis_obstacle_pair pair{};
};

Case random_case(Rng& rng) {
  Case k;
  k.x = Eigen::VectorXd(6);
  k.x << rng.uniform(1, 4), rng.uniform(-3, 3), rng.normal(), rng.normal(),
      rng.normal(), rng.normal();
  // Nonlinear drift and state-dependent input matrix (2 inputs).
  k.f = Eigen::VectorXd(6);
  k.f << k.x[3], k.x[4], k.x[5], k.x[0] * k.x[4] * k.x[4],
      -2 * k.x[3] * k.x[4] / k.x[0], -1.0;
  k.g = Eigen::MatrixXd::Zero(6, 2);
  k.g(3, 0) = 1.0;
  k.g(4, 1) = 1.0 / k.x[0];
  k.g(5, 0) = 0.3 * std::sin(k.x[1]);
  k.g(5, 1) = 0.5;
  k.jac = jacobian_fd(k.x);
  const Eigen::Matrix<double, 6, 1> c = robot_point(k.x);
  k.obs = {c.head<3>() + rng.uniform(0.5, 3) * rng.unit3(), rng.normal3(),
           rng.normal3()};
  for (int i = 0; i < 3; ++i) {
    k.pair.robot_point[i] = c[i];
    k.pair.robot_point_velocity[i] = c[3 + i];
    k.pair.obstacle_point[i] = k.obs.p[i];
    k.pair.obstacle_point_velocity[i] = k.obs.v[i];
    k.pair.obstacle_point_acceleration[i] = k.obs.a[i];
  }
  k.pair.jacobian = k.jac.data();
  return k;
}

class controllers_energy : public ::testing::TestWithParam<EnergyKind> {};

TEST_P(controllers_energy, ValueMatchesDefinition) {
  Rng rng(11);
  for (int trial = 0; trial < 200; ++trial) {
    const Case k = random_case(rng);
    const double d_min = rng.uniform(0.5, 4), gain = rng.uniform(0.1, 3);
    const EnergyTerms e = energy(GetParam(), k.pair, d_min, gain, k.f, k.g);
    EXPECT_NEAR(
        e.value,
        energy_of(GetParam(), d_min, gain, robot_point(k.x), k.obs.p, k.obs.v),
        1e-12 * (1 + std::abs(e.value)));
  }
}

TEST_P(controllers_energy, CartesianGradientMatchesFiniteDifferences) {
  Rng rng(12);
  for (int trial = 0; trial < 200; ++trial) {
    const Case k = random_case(rng);
    const double d_min = rng.uniform(0.5, 4), gain = rng.uniform(0.1, 3);
    const EnergyTerms e = energy(GetParam(), k.pair, d_min, gain, k.f, k.g);
    const Eigen::Matrix<double, 6, 1> c = robot_point(k.x);
    const double h = 1e-6;
    for (int i = 0; i < 6; ++i) {
      Eigen::Matrix<double, 6, 1> cp = c, cm = c;
      cp[i] += h;
      cm[i] -= h;
      const double fd =
          (energy_of(GetParam(), d_min, gain, cp, k.obs.p, k.obs.v) -
           energy_of(GetParam(), d_min, gain, cm, k.obs.p, k.obs.v)) /
          (2 * h);
      EXPECT_NEAR(e.grad_c[i], fd, 1e-6 * (1 + std::abs(fd))) << i;
    }
  }
}

TEST_P(controllers_energy, StateGradientMatchesFiniteDifferences) {
  Rng rng(13);
  for (int trial = 0; trial < 200; ++trial) {
    const Case k = random_case(rng);
    const double d_min = rng.uniform(0.5, 4), gain = rng.uniform(0.1, 3);
    const EnergyTerms e = energy(GetParam(), k.pair, d_min, gain, k.f, k.g);
    const double h = 1e-6;
    for (int i = 0; i < 6; ++i) {
      Eigen::VectorXd xp = k.x, xm = k.x;
      xp[i] += h;
      xm[i] -= h;
      const double fd = (energy_of(GetParam(), d_min, gain, robot_point(xp),
                                   k.obs.p, k.obs.v) -
                         energy_of(GetParam(), d_min, gain, robot_point(xm),
                                   k.obs.p, k.obs.v)) /
                        (2 * h);
      EXPECT_NEAR(e.grad_x[i], fd, 1e-5 * (1 + std::abs(fd))) << i;
    }
  }
}

// dE/dt along x_dot = f + g u with the obstacle moving: L_f E + L_g E u.
TEST_P(controllers_energy, LieDerivativesMatchTimeDerivative) {
  Rng rng(14);
  for (int trial = 0; trial < 200; ++trial) {
    const Case k = random_case(rng);
    const double d_min = rng.uniform(0.5, 4), gain = rng.uniform(0.1, 3);
    const EnergyTerms e = energy(GetParam(), k.pair, d_min, gain, k.f, k.g);
    ASSERT_EQ(e.lg.size(), 2);
    const double h = 1e-6;
    auto rate_fd = [&](const Eigen::Vector2d& u) {
      const Eigen::VectorXd xdot = k.f + k.g * u;
      auto at = [&](double s) {
        return energy_of(GetParam(), d_min, gain, robot_point(k.x + s * xdot),
                         k.obs.p + s * k.obs.v, k.obs.v + s * k.obs.a);
      };
      return (at(h) - at(-h)) / (2 * h);
    };
    const double lf_fd = rate_fd(Eigen::Vector2d::Zero());
    EXPECT_NEAR(e.lf, lf_fd, 1e-5 * (1 + std::abs(lf_fd)));
    for (int j = 0; j < 2; ++j) {
      const double lg_fd = rate_fd(Eigen::Vector2d::Unit(j)) - lf_fd;
      EXPECT_NEAR(e.lg[j], lg_fd, 1e-5 * (1 + std::abs(lg_fd))) << j;
    }
    // The obstacle term alone: E's rate when only the obstacle moves.
    auto obstacle_only = [&](double s) {
      return energy_of(GetParam(), d_min, gain, robot_point(k.x),
                       k.obs.p + s * k.obs.v, k.obs.v + s * k.obs.a);
    };
    const double obs_fd = (obstacle_only(h) - obstacle_only(-h)) / (2 * h);
    EXPECT_NEAR(e.obstacle_term, obs_fd, 1e-5 * (1 + std::abs(obs_fd)));
  }
}

INSTANTIATE_TEST_SUITE_P(Kinds, controllers_energy,
                         ::testing::Values(EnergyKind::kSafetyIndex,
                                           EnergyKind::kZeroingBarrier));

TEST(controllers_energy_degenerate, ZeroDistanceGivesFiniteTerms) {
  bis_obstacle_pair pair{};
  const Eigen::MatrixXd jac = Eigen::MatrixXd::Identity(6, 6);
  pair.jacobian = jac.data();
  pair.robot_point_velocity[0] = 1.0;
  const EnergyTerms e =
      safety_index(pair, 2.0, 1.0, Eigen::VectorXd::Ones(6),
                   Eigen::MatrixXd::Identity(6, 6).rightCols(3));
  EXPECT_DOUBLE_EQ(e.value, 4.0);
  EXPECT_TRUE(e.grad_c.allFinite());
  EXPECT_TRUE(e.lg.allFinite());
}

}  // namespace
}  // namespace bis
