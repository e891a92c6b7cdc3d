// Certifies the weighted projection solver of bis/qp.hpp: random problems in
// random metrics satisfy the KKT conditions with Q, small ones agree with an
// independent enumeration of active sets in the same metric, Q = I gives the
// Euclidean solver's result bit for bit, and a metric that is not positive
// definite is refused.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <limits>
#include <vector>

#include "bis/qp.hpp"
#include "controllers/random_inputs.hpp"
#include "support/dense_reference.hpp"

namespace bis {
namespace {

using testing::Rng;

struct Problem {
  Eigen::VectorXd u0, b, u_min, u_max;
  Eigen::MatrixXd a, q;
};

// A random symmetric positive definite metric; `spread` orders of magnitude
// between its smallest and largest eigenvalue (the regularised J^T J of an
// arm is of this kind).
Eigen::MatrixXd random_metric(Rng& rng, int n, double spread) {
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(rng.normal_matrix(n, n));
  const Eigen::MatrixXd v = qr.householderQ();
  Eigen::VectorXd eig(n);
  for (int i = 0; i < n; ++i) eig[i] = std::pow(10.0, rng.uniform(0, spread));
  Eigen::MatrixXd q = v * eig.asDiagonal() * v.transpose();
  return 0.5 * (q + q.transpose());
}

// Feasible by construction: some point w satisfies every constraint.
Problem random_feasible(Rng& rng, int n, int m, bool bounded, double spread) {
  Problem p;
  p.u0 = 4.0 * rng.normal_vector(n);
  p.a = rng.normal_matrix(m, n);
  p.q = random_metric(rng, n, spread);
  const Eigen::VectorXd w = rng.normal_vector(n);
  p.b = p.a * w;
  for (int i = 0; i < m; ++i) p.b[i] += rng.uniform(0.0, 1.0);
  if (bounded) {
    p.u_min = p.u_max = w;
    for (int j = 0; j < n; ++j) {
      p.u_min[j] -= rng.uniform(0.0, 2.0);
      p.u_max[j] += rng.uniform(0.0, 2.0);
    }
    if (rng.uniform(0, 1) < 0.3)
      p.u_min[rng.integer(0, n - 1)] = -std::numeric_limits<double>::infinity();
  }
  return p;
}

QpSolution solve(const Problem& p) {
  return p.u_min.size() ? solve_weighted_projection_qp(p.u0, p.q, p.a, p.b,
                                                       p.u_min, p.u_max)
                        : solve_weighted_projection_qp(p.u0, p.q, p.a, p.b);
}

// Independent exact solver for tiny problems: every subset of constraints
// as equalities, u = u0 - Q^-1 A_S^T (A_S Q^-1 A_S^T)^-1 (A_S u0 - b_S);
// the feasible candidate of least (u - u0)^T Q (u - u0) wins.
Eigen::VectorXd brute_force(const Problem& p) {
  const int n = static_cast<int>(p.u0.size());
  Eigen::MatrixXd rows = p.a;
  Eigen::VectorXd rhs = p.b;
  auto append = [&](const Eigen::RowVectorXd& r, double v) {
    rows.conservativeResize(rows.rows() + 1, n);
    rhs.conservativeResize(rhs.size() + 1);
    rows.row(rows.rows() - 1) = r;
    rhs[rhs.size() - 1] = v;
  };
  for (int j = 0; j < p.u_min.size(); ++j) {
    const Eigen::RowVectorXd e = Eigen::RowVectorXd::Unit(n, j);
    if (std::isfinite(p.u_min[j])) append(-e, -p.u_min[j]);
    if (std::isfinite(p.u_max[j])) append(e, p.u_max[j]);
  }
  // Empty when no candidate is feasible: the caller checks the size.
  const auto r = bis::testing::enumerate_projection(p.u0, rows, rhs, 1e-9, p.q);
  return r.found ? r.u : Eigen::VectorXd();
}

TEST(controllers_qp_weighted, RandomProblemsAreCertifiedByKktWithQ) {
  Rng rng(11);
  int active_somewhere = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const int n = rng.integer(1, 8), m = rng.integer(1, 8);
    const bool bounded = trial % 2 == 1;
    const Problem p =
        random_feasible(rng, n, m, bounded, trial % 3 == 0 ? 4 : 1);
    const QpSolution s = solve(p);
    ASSERT_EQ(s.status, QpStatus::kOptimal) << "trial " << trial;
    const VecN none(0);
    const KktResiduals k =
        bounded
            ? weighted_kkt_residuals(p.u0, p.q, p.a, p.b, p.u_min, p.u_max, s)
            : weighted_kkt_residuals(p.u0, p.q, p.a, p.b, none, none, s);
    const double scale = 1.0 + p.q.norm() * (1.0 + p.u0.norm());
    EXPECT_LE(k.primal, 1e-9 * scale) << trial;
    EXPECT_LE(k.dual, 1e-9) << trial;
    EXPECT_LE(k.complementarity, 1e-9 * scale) << trial;
    EXPECT_LE(k.stationarity, 1e-9 * scale) << trial;
    active_somewhere += s.active_count > 1;
  }
  EXPECT_GT(active_somewhere, 300);
}

TEST(controllers_qp_weighted, SmallProblemsMatchBruteForceInTheMetric) {
  Rng rng(12);
  for (int trial = 0; trial < 600; ++trial) {
    const int n = rng.integer(1, 3), m = rng.integer(1, 4);
    const Problem p = random_feasible(rng, n, m, trial % 2 == 0, 2);
    const QpSolution s = solve(p);
    ASSERT_EQ(s.status, QpStatus::kOptimal);
    const Eigen::VectorXd expected = brute_force(p);
    ASSERT_EQ(expected.size(), n);
    EXPECT_LE((s.u - expected).norm(), 1e-7 * (1 + expected.norm())) << trial;
  }
}

TEST(controllers_qp_weighted, TheMetricChangesTheAnswer) {
  // One half-space x + y <= 0 from u0 = (1, 1): the Euclidean projection is
  // (0, 0); with Q = diag(1, 4) moving y costs four times as much, so the
  // closed form u0 - lambda Q^-1 a with lambda = a.u0 / (a Q^-1 a) =
  // 2 / 1.25 = 1.6 gives u = (1 - 1.6, 1 - 0.4) = (-0.6, 0.6).
  Eigen::VectorXd u0(2), b(1);
  u0 << 1, 1;
  b << 0;
  Eigen::MatrixXd a(1, 2), q = Eigen::MatrixXd::Zero(2, 2);
  a << 1, 1;
  q.diagonal() << 1, 4;
  const QpSolution s = solve_weighted_projection_qp(u0, q, a, b);
  ASSERT_EQ(s.status, QpStatus::kOptimal);
  EXPECT_NEAR(s.u[0], -0.6, 1e-14);
  EXPECT_NEAR(s.u[1], 0.6, 1e-14);
  EXPECT_NEAR(s.multipliers[0], 1.6, 1e-14);
}

TEST(controllers_qp_weighted, ClosedFormEqualsActiveSetForOneHalfSpace) {
  Rng rng(15);
  int active = 0;
  for (int trial = 0; trial < 1000; ++trial) {
    const int n = rng.integer(1, 8);
    const Eigen::VectorXd u0 = 3.0 * rng.normal_vector(n);
    const Eigen::VectorXd a = rng.normal_vector(n);
    const double b = rng.normal();
    const Eigen::MatrixXd q = random_metric(rng, n, trial % 2 ? 3 : 1);
    const QpSolution c = project_halfspace_weighted(u0, q, a, b);
    const QpSolution g = solve_weighted_projection_qp(
        u0, q, a.transpose(), Eigen::VectorXd::Constant(1, b));
    ASSERT_EQ(c.status, QpStatus::kOptimal);
    ASSERT_EQ(g.status, QpStatus::kOptimal);
    EXPECT_LE((c.u - g.u).norm(), 1e-10 * (1 + u0.norm())) << trial;
    EXPECT_NEAR(c.multipliers[0], g.multipliers[0],
                1e-10 * (1 + g.multipliers[0]));
    active += c.active_count;
  }
  EXPECT_GT(active, 300);
  Eigen::MatrixXd semi = Eigen::MatrixXd::Identity(2, 2);
  semi(1, 1) = 0;
  EXPECT_EQ(project_halfspace_weighted(Eigen::VectorXd::Ones(2), semi,
                                       Eigen::VectorXd::Ones(2), 0)
                .status,
            QpStatus::kInvalid);
}

TEST(controllers_qp_weighted, IdentityMetricIsTheEuclideanSolverBitForBit) {
  Rng rng(13);
  for (int trial = 0; trial < 500; ++trial) {
    const int n = rng.integer(1, 6);
    Problem p = random_feasible(rng, n, rng.integer(1, 6), trial % 2 == 0, 1);
    p.q = Eigen::MatrixXd::Identity(n, n);
    const QpSolution w = solve(p);
    const QpSolution e =
        p.u_min.size() ? solve_projection_qp(p.u0, p.a, p.b, p.u_min, p.u_max)
                       : solve_projection_qp(p.u0, p.a, p.b);
    ASSERT_EQ(w.status, e.status);
    EXPECT_TRUE((w.u.array() == e.u.array()).all()) << trial;
    EXPECT_TRUE((w.multipliers.array() == e.multipliers.array()).all());
  }
}

TEST(controllers_qp_weighted, FeasibleReferenceIsReturnedUnchanged) {
  Rng rng(14);
  for (int trial = 0; trial < 200; ++trial) {
    const int n = rng.integer(1, 6);
    Problem p = random_feasible(rng, n, rng.integer(1, 6), false, 3);
    p.b = p.a * p.u0 + Eigen::VectorXd::Constant(p.b.size(), 0.1);
    const QpSolution s = solve(p);
    ASSERT_EQ(s.status, QpStatus::kOptimal);
    EXPECT_TRUE((s.u.array() == p.u0.array()).all());
  }
}

TEST(controllers_qp_weighted, MetricNotPositiveDefiniteIsInvalid) {
  Eigen::VectorXd u0 = Eigen::VectorXd::Ones(3), b = Eigen::VectorXd::Zero(1);
  Eigen::MatrixXd a = Eigen::MatrixXd::Ones(1, 3);
  Eigen::MatrixXd q = Eigen::MatrixXd::Identity(3, 3);
  q(2, 2) = 0.0;  // semi-definite
  EXPECT_EQ(solve_weighted_projection_qp(u0, q, a, b).status,
            QpStatus::kInvalid);
  q(2, 2) = -1.0;
  EXPECT_EQ(solve_weighted_projection_qp(u0, q, a, b).status,
            QpStatus::kInvalid);
  EXPECT_EQ(
      solve_weighted_projection_qp(u0, Eigen::MatrixXd::Identity(2, 2), a, b)
          .status,
      QpStatus::kInvalid);
}

TEST(controllers_qp_weighted, InfeasibleProblemsAreReported) {
  // x <= -1 and -x <= -1 (x >= 1): no point, in any metric.
  Eigen::VectorXd u0 = Eigen::VectorXd::Zero(2), b(2);
  b << -1, -1;
  Eigen::MatrixXd a(2, 2), q(2, 2);
  a << 1, 0, -1, 0;
  q << 2, 0.5, 0.5, 1;
  EXPECT_EQ(solve_weighted_projection_qp(u0, q, a, b).status,
            QpStatus::kInfeasible);
}

}  // namespace
}  // namespace bis
