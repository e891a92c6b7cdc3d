// Certifies the projection QP solvers of bis/qp.hpp: every solution of many
// random problems satisfies its KKT conditions, small problems agree with an
// independent brute-force enumeration of active sets, the closed form equals
// the active-set solver for one half-space, and provably infeasible problems
// are reported.
#include "bis/qp.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <limits>

#include "controllers/random_inputs.hpp"
#include "support/dense_reference.hpp"

namespace bis {
namespace {

using testing::Rng;
constexpr double kTol = 1e-9;

struct Problem {
  Eigen::VectorXd u0, b, u_min, u_max;
  Eigen::MatrixXd a;
};

// A random problem that is feasible by construction: some point w satisfies
// every half-space and the box.
Problem random_feasible(Rng& rng, int n, int m, bool bounded) {
  Problem p;
  p.u0 = 4.0 * rng.normal_vector(n);
  p.a = rng.normal_matrix(m, n);
  const Eigen::VectorXd w = rng.normal_vector(n);
  p.b = p.a * w;
  for (int i = 0; i < m; ++i) p.b[i] += rng.uniform(0.0, 1.0);
  if (bounded) {
    p.u_min = p.u_max = w;
    for (int j = 0; j < n; ++j) {
      p.u_min[j] -= rng.uniform(0.0, 2.0);
      p.u_max[j] += rng.uniform(0.0, 2.0);
    }
    // Some sides unbounded, to exercise infinite bounds.
    if (rng.uniform(0, 1) < 0.3)
      p.u_min[rng.integer(0, n - 1)] = -std::numeric_limits<double>::infinity();
    if (rng.uniform(0, 1) < 0.3)
      p.u_max[rng.integer(0, n - 1)] = std::numeric_limits<double>::infinity();
  }
  return p;
}

QpSolution solve(const Problem& p) {
  return p.u_min.size() ? solve_projection_qp(p.u0, p.a, p.b, p.u_min, p.u_max)
                        : solve_projection_qp(p.u0, p.a, p.b);
}

KktResiduals residuals(const Problem& p, const QpSolution& s) {
  return p.u_min.size() ? kkt_residuals(p.u0, p.a, p.b, p.u_min, p.u_max, s)
                        : kkt_residuals(p.u0, p.a, p.b, s);
}

// Independent exact solver for tiny problems: every subset of constraints
// taken as equalities, the feasible candidate closest to u0 wins.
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
  const auto r = bis::testing::enumerate_projection(p.u0, rows, rhs, 1e-9);
  return r.found ? r.u : Eigen::VectorXd();
}

TEST(controllers_qp, RandomProblemsAreCertifiedByKkt) {
  Rng rng(1);
  int active_somewhere = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const int n = rng.integer(1, 6), m = rng.integer(1, 6);
    const bool bounded = trial % 2 == 1;
    const Problem p = random_feasible(rng, n, m, bounded);
    const QpSolution s = solve(p);
    ASSERT_EQ(s.status, QpStatus::kOptimal) << "trial " << trial;
    const KktResiduals k = residuals(p, s);
    EXPECT_LE(k.primal, kTol) << trial;
    EXPECT_LE(k.dual, kTol) << trial;
    EXPECT_LE(k.complementarity, kTol) << trial;
    EXPECT_LE(k.stationarity, kTol) << trial;
    active_somewhere += s.active_count > 1;
  }
  // The random problems must exercise multi-constraint active sets.
  EXPECT_GT(active_somewhere, 300);
}

TEST(controllers_qp, SmallProblemsMatchBruteForceEnumeration) {
  Rng rng(2);
  for (int trial = 0; trial < 600; ++trial) {
    const int n = rng.integer(1, 3), m = rng.integer(1, 4);
    const Problem p = random_feasible(rng, n, m, trial % 2 == 0);
    const QpSolution s = solve(p);
    ASSERT_EQ(s.status, QpStatus::kOptimal);
    const Eigen::VectorXd expected = brute_force(p);
    ASSERT_EQ(expected.size(), n);
    EXPECT_LE((s.u - expected).norm(), 1e-8 * (1 + expected.norm())) << trial;
  }
}

TEST(controllers_qp, FeasibleReferenceIsReturnedUnchanged) {
  Rng rng(3);
  for (int trial = 0; trial < 200; ++trial) {
    const int n = rng.integer(1, 6);
    Problem p = random_feasible(rng, n, rng.integer(1, 6), trial % 2 == 0);
    p.b = p.a * p.u0 + Eigen::VectorXd::Constant(p.b.size(), 0.1);
    if (p.u_min.size()) {
      p.u_min = p.u0.array() - 1.0;
      p.u_max = p.u0.array() + 1.0;
    }
    const QpSolution s = solve(p);
    ASSERT_EQ(s.status, QpStatus::kOptimal);
    EXPECT_TRUE((s.u.array() == p.u0.array()).all());
    EXPECT_EQ(s.active_count, 0);
  }
}

TEST(controllers_qp, ClosedFormEqualsActiveSetForOneHalfSpace) {
  Rng rng(4);
  for (int trial = 0; trial < 1000; ++trial) {
    const int n = rng.integer(1, 6);
    const Eigen::VectorXd u0 = 3.0 * rng.normal_vector(n);
    const Eigen::VectorXd a = rng.normal_vector(n);
    const double b = rng.normal() * 3.0;
    const QpSolution closed = project_halfspace(u0, a, b);
    const QpSolution general =
        solve_projection_qp(u0, a.transpose(), Eigen::VectorXd::Constant(1, b));
    ASSERT_EQ(closed.status, QpStatus::kOptimal);
    ASSERT_EQ(general.status, QpStatus::kOptimal);
    EXPECT_LE((closed.u - general.u).norm(), 1e-12 * (1 + u0.norm()));
    EXPECT_NEAR(closed.multipliers[0], general.multipliers[0],
                1e-12 * (1 + closed.multipliers[0]));
    // Closed form by hand: the violated case lands on the plane.
    if (a.dot(u0) > b) {
      EXPECT_NEAR(a.dot(closed.u), b, 1e-9 * (1 + std::abs(b)));
    }
  }
}

TEST(controllers_qp, ZeroNormalIsFeasibleOnlyWithNonnegativeBound) {
  const Eigen::VectorXd u0 = Eigen::VectorXd::Ones(2);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(2);
  EXPECT_EQ(project_halfspace(u0, zero, 0.5).status, QpStatus::kOptimal);
  EXPECT_EQ(project_halfspace(u0, zero, -0.5).status, QpStatus::kInfeasible);
  EXPECT_EQ(solve_projection_qp(u0, zero.transpose(),
                                Eigen::VectorXd::Constant(1, -0.5))
                .status,
            QpStatus::kInfeasible);
}

// Farkas: with weights w > 0, sum w_i a_i = 0 and sum w_i b_i < 0, no u
// satisfies all a_i . u <= b_i (summing them gives 0 <= negative).
TEST(controllers_qp, FarkasInfeasibleHalfSpacesAreDetected) {
  Rng rng(5);
  for (int trial = 0; trial < 1000; ++trial) {
    const int n = rng.integer(1, 6), m = rng.integer(2, 6);
    Eigen::MatrixXd a = rng.normal_matrix(m, n);
    Eigen::VectorXd w(m), b(m);
    for (int i = 0; i < m; ++i) w[i] = rng.uniform(0.1, 2.0);
    a.row(m - 1) = -(w.head(m - 1).transpose() * a.topRows(m - 1)) / w[m - 1];
    for (int i = 0; i < m - 1; ++i) b[i] = rng.normal();
    // Choose b_m so that sum w_i b_i = -margin < 0.
    const double margin = rng.uniform(0.01, 1.0);
    b[m - 1] = (-margin - w.head(m - 1).dot(b.head(m - 1))) / w[m - 1];
    const Eigen::VectorXd u0 = rng.normal_vector(n);
    EXPECT_EQ(solve_projection_qp(u0, a, b).status, QpStatus::kInfeasible)
        << trial;
  }
}

// The box forces sum u_j >= sum u_min_j, contradicting sum u_j <= b.
TEST(controllers_qp, BoxAndHalfSpaceContradictionIsDetected) {
  Rng rng(6);
  for (int trial = 0; trial < 500; ++trial) {
    const int n = rng.integer(1, 6);
    const Eigen::VectorXd u_min = rng.normal_vector(n);
    const Eigen::VectorXd u_max = u_min.array() + rng.uniform(0.1, 3.0);
    const Eigen::RowVectorXd a = Eigen::RowVectorXd::Ones(n);
    const Eigen::VectorXd b =
        Eigen::VectorXd::Constant(1, u_min.sum() - rng.uniform(0.01, 1.0));
    const QpSolution s =
        solve_projection_qp(rng.normal_vector(n), a, b, u_min, u_max);
    EXPECT_EQ(s.status, QpStatus::kInfeasible);
    // Without the box the same half-space is feasible.
    EXPECT_EQ(solve_projection_qp(rng.normal_vector(n), a, b).status,
              QpStatus::kOptimal);
  }
  const Eigen::VectorXd lo = Eigen::VectorXd::Ones(2), hi = -lo;
  EXPECT_EQ(
      solve_projection_qp(lo, Eigen::MatrixXd(0, 2), Eigen::VectorXd(0), lo, hi)
          .status,
      QpStatus::kInfeasible);
}

TEST(controllers_qp, KktResidualsDetectAWrongSolution) {
  Rng rng(7);
  const Problem p = random_feasible(rng, 3, 3, false);
  QpSolution s = solve(p);
  ASSERT_LE(residuals(p, s).max(), kTol);
  s.u += Eigen::VectorXd::Constant(3, 1e-3);
  EXPECT_GT(residuals(p, s).max(), 1e-6);
}

TEST(controllers_qp, BeyondCapacityIsInvalid) {
  const Eigen::VectorXd u0 = Eigen::VectorXd::Zero(kMaxDim + 1);
  EXPECT_EQ(solve_projection_qp(u0, Eigen::MatrixXd::Zero(1, kMaxDim + 1),
                                Eigen::VectorXd::Ones(1))
                .status,
            QpStatus::kInvalid);
  EXPECT_EQ(solve_projection_qp(Eigen::VectorXd::Zero(2),
                                Eigen::MatrixXd::Zero(kMaxQpConstraints + 1, 2),
                                Eigen::VectorXd::Ones(kMaxQpConstraints + 1))
                .status,
            QpStatus::kInvalid);
  // The solution's vectors hold at most kMaxDim entries: nothing is copied.
  EXPECT_EQ(solve_projection_qp(u0, Eigen::MatrixXd::Zero(1, kMaxDim + 1),
                                Eigen::VectorXd::Ones(1))
                .u.size(),
            0);
  const auto h = project_halfspace(u0, Eigen::VectorXd::Ones(kMaxDim + 1), 1);
  EXPECT_EQ(h.status, QpStatus::kInvalid);
  EXPECT_EQ(h.u.size(), 0);
  EXPECT_EQ(
      project_halfspace(Eigen::VectorXd::Zero(2), Eigen::VectorXd::Ones(3), 1)
          .status,
      QpStatus::kInvalid);
}

}  // namespace
}  // namespace bis
