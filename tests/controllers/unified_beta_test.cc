// beta under a weighted metric: the closed forms of bis/unified.hpp
// (weighted_projection_beta, ssa_beta, bfm_beta, sss_beta) against the
// weighted projection computed independently by a dense KKT solve, and the
// cases where beta must vanish (Q = I, L_g phi an eigenvector of Q, an
// inactive constraint, SSA's gate) or be reported as NaN (Q not positive
// definite), and that the closed forms do not touch the heap.
//
// Eigen's runtime allocation check is armed only around the calls under
// test (the dense reference computations allocate freely).
// clang-format off
#include "controllers/eigen_no_malloc.hpp"  // first: before Eigen
// clang-format on

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <string>

#include "bis/unified.hpp"
#include "controllers/random_inputs.hpp"

namespace bis::testing {
namespace {

/// A random symmetric positive definite A A^T + c I.
Eigen::MatrixXd random_spd(Rng& rng, int nu) {
  const Eigen::MatrixXd a = rng.normal_matrix(nu, nu);
  return a * a.transpose() +
         rng.uniform(0.2, 2.0) * Eigen::MatrixXd::Identity(nu, nu);
}

/// Q = V diag(lambda) V^T with V orthonormal and V's first column along
/// `axis`, so that `axis` is an eigenvector of Q.
Eigen::MatrixXd spd_with_eigenvector(Rng& rng, const Eigen::VectorXd& axis) {
  const int nu = static_cast<int>(axis.size());
  Eigen::MatrixXd basis = rng.normal_matrix(nu, nu);
  basis.col(0) = axis;
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(basis);
  const Eigen::MatrixXd v = qr.householderQ();  // v.col(0) = +-axis/|axis|
  Eigen::VectorXd eig(nu);
  for (int i = 0; i < nu; ++i) eig[i] = rng.uniform(0.1, 10.0);
  return v * eig.asDiagonal() * v.transpose();
}

/// The minimiser of (u - u0)^T Q (u - u0) subject to a.u <= b, by the
/// (n_u + 1) x (n_u + 1) KKT system [Q a; a^T 0][u; lambda] = [Q u0; b]
/// when u0 violates the constraint (else u = u0, lambda = 0).
struct Projection {
  Eigen::VectorXd u;
  double lambda;
};
Projection kkt_projection(const Eigen::MatrixXd& q, const Eigen::VectorXd& a,
                          const Eigen::VectorXd& u0, double b) {
  if (a.dot(u0) <= b) return {u0, 0.0};
  const int nu = static_cast<int>(a.size());
  Eigen::MatrixXd kkt = Eigen::MatrixXd::Zero(nu + 1, nu + 1);
  kkt.topLeftCorner(nu, nu) = q;
  kkt.topRightCorner(nu, 1) = a;
  kkt.bottomLeftCorner(1, nu) = a.transpose();
  Eigen::VectorXd rhs(nu + 1);
  rhs.head(nu) = q * u0;
  rhs[nu] = b;
  const Eigen::VectorXd sol = kkt.fullPivLu().solve(rhs);
  return {sol.head(nu), sol[nu]};
}

/// |(I - a a^T / |a|^2)(u - u0)|, the orthogonal deviation formed from a
/// dense projector (not through decompose's alpha and mu).
double orthogonal_deviation(const Eigen::VectorXd& a, const Eigen::VectorXd& u,
                            const Eigen::VectorXd& u0) {
  const int nu = static_cast<int>(a.size());
  const Eigen::MatrixXd p =
      Eigen::MatrixXd::Identity(nu, nu) - a * a.transpose() / a.squaredNorm();
  return (p * (u - u0)).norm();
}

/// A random instance of the constraint L_f phi + L_g phi u <= slack.
struct Instance {
  Eigen::VectorXd u0, lg;
  double phi, lf, slack;
  double bound() const { return slack - lf; }  // gamma n
};
Instance random_instance(Rng& rng, int nu) {
  Instance in;
  in.u0 = 3.0 * rng.normal_vector(nu);
  in.lg = rng.normal_vector(nu) * std::exp(rng.uniform(-1.0, 1.0));
  in.phi = rng.normal();
  in.lf = 3.0 * rng.normal();
  in.slack = 3.0 * rng.normal();
  return in;
}

/// A scale for errors in u and beta.
double scale_of(const Instance& in, const Eigen::VectorXd& u) {
  return std::max({1.0, in.u0.norm(), u.norm(), (u - in.u0).norm()});
}

TEST(controllers_unified_beta, ClosedFormsMatchTheKktSolution) {
  Rng rng(71);
  int binding = 0, gated = 0, positive = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const std::string where = "trial " + std::to_string(trial);
    const int nu = rng.integer(1, 8);
    const Eigen::MatrixXd q = random_spd(rng, nu);
    const Instance in = random_instance(rng, nu);
    // BFM enforces the constraint always; SSA only while phi >= 0.
    const Projection bfm = kkt_projection(q, in.lg, in.u0, in.bound());
    const bool dangerous = in.phi >= 0.0;
    const Eigen::VectorXd u_ssa = dangerous ? bfm.u : in.u0;
    const double s = scale_of(in, bfm.u);

    // The truth is the weighted projection: its KKT conditions with Q.
    EXPECT_LE((q * (bfm.u - in.u0) + bfm.lambda * in.lg).norm(),
              1e-10 * q.norm() * s)
        << where;
    EXPECT_GE(bfm.lambda, 0.0) << where;
    const double residual = in.lg.dot(bfm.u) - in.bound();
    EXPECT_LE(residual, 1e-12 * in.lg.norm() * s) << where;
    EXPECT_LE(std::abs(bfm.lambda * residual), 1e-10 * q.norm() * s * s)
        << where;

    for (int method = 0; method < 2; ++method) {
      const bool is_ssa = method == 0;
      const Eigen::VectorXd& u = is_ssa ? u_ssa : bfm.u;
      const std::string what = where + (is_ssa ? " ssa" : " bfm");
      const Decomposition d =
          decompose(u, in.u0, in.lg, in.phi, in.lf, in.slack);
      const double n = in.lg.squaredNorm();
      // u - u0 = (alpha - mu) L_g phi^T + (u^e - u0^e), |u^e - u0^e| = beta.
      const Eigen::VectorXd along = (d.alpha - d.mu) * in.lg;
      const Eigen::VectorXd ortho = (u - in.u0) - along;
      EXPECT_LE(std::abs(ortho.dot(in.lg)), 1e-12 * s * in.lg.norm()) << what;
      EXPECT_NEAR(ortho.norm(), d.beta, 1e-12 * s) << what;
      EXPECT_LE((along + ortho - (u - in.u0)).norm(), 1e-12 * s) << what;
      // alpha: the Euclidean closed forms still hold.
      const double alpha = is_ssa ? ssa_alpha(d) : bfm_alpha(d);
      const double alpha_scale =
          std::max({1.0, std::abs(alpha), std::abs(d.mu), std::abs(d.gamma)});
      EXPECT_NEAR(d.alpha, alpha, 1e-12 * alpha_scale) << what;
      // beta: the closed form, decompose's, and the dense projector's agree.
      const double beta =
          is_ssa ? ssa_beta(d, in.lg, q) : bfm_beta(d, in.lg, q);
      EXPECT_NEAR(d.beta, beta, 1e-12 * s) << what;
      EXPECT_NEAR(orthogonal_deviation(in.lg, u, in.u0), beta, 1e-12 * s)
          << what;
      EXPECT_NEAR(weighted_projection_beta(d, in.lg, q),
                  orthogonal_deviation(in.lg, bfm.u, in.u0), 1e-12 * s)
          << what;
      if (is_ssa) {
        EXPECT_EQ(sss_beta(d, in.lg, q), beta) << what;
        EXPECT_EQ(sss_alpha(d), alpha) << what;
      } else if (d.indicator_a) {
        // lambda of the closed form: (mu - gamma) n / (a Q^-1 a^T).
        const double lambda =
            (d.mu - d.gamma) * n / in.lg.dot(q.llt().solve(in.lg));
        EXPECT_NEAR(bfm.lambda, lambda, 1e-10 * std::max(1.0, lambda)) << what;
      }
    }
    const bool binds = in.lg.dot(in.u0) > in.bound();
    binding += binds;
    gated += binds && !dangerous;
    positive +=
        binds && nu > 1 && orthogonal_deviation(in.lg, bfm.u, in.u0) > 1e-6;
  }
  EXPECT_GT(binding, 500);
  EXPECT_GT(gated, 200);
  EXPECT_GT(positive, 300);
}

TEST(controllers_unified_beta, VanishesForTheIdentityMetric) {
  Rng rng(72);
  int binding = 0;
  for (int trial = 0; trial < 5000; ++trial) {
    const int nu = rng.integer(1, 8);
    const Eigen::MatrixXd q = Eigen::MatrixXd::Identity(nu, nu);
    const Instance in = random_instance(rng, nu);
    const Projection p = kkt_projection(q, in.lg, in.u0, in.bound());
    const Decomposition d =
        decompose(p.u, in.u0, in.lg, in.phi, in.lf, in.slack);
    const double s = scale_of(in, p.u);
    EXPECT_LE(std::abs(weighted_projection_beta(d, in.lg, q)), 1e-12 * s);
    EXPECT_LE(std::abs(bfm_beta(d, in.lg, q)), 1e-12 * s);
    EXPECT_LE(std::abs(ssa_beta(d, in.lg, q)), 1e-12 * s);
    EXPECT_LE(d.beta, 1e-12 * s) << "trial " << trial;
    binding += d.indicator_a;
  }
  EXPECT_GT(binding, 1000);
}

TEST(controllers_unified_beta, VanishesWhenLgPhiIsAnEigenvectorOfQ) {
  Rng rng(73);
  int binding = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const int nu = rng.integer(1, 8);
    const Instance in = random_instance(rng, nu);
    const Eigen::MatrixXd q = spd_with_eigenvector(rng, in.lg);
    ASSERT_LE(
        (q * in.lg - in.lg.dot(q * in.lg) / in.lg.squaredNorm() * in.lg).norm(),
        1e-12 * q.norm() * in.lg.norm());
    const Projection p = kkt_projection(q, in.lg, in.u0, in.bound());
    const Decomposition d =
        decompose(p.u, in.u0, in.lg, in.phi, in.lf, in.slack);
    const double s = scale_of(in, p.u);
    EXPECT_LE(std::abs(bfm_beta(d, in.lg, q)), 1e-12 * s) << trial;
    EXPECT_LE(std::abs(ssa_beta(d, in.lg, q)), 1e-12 * s) << trial;
    EXPECT_LE(d.beta, 1e-12 * s) << "trial " << trial;
    binding += d.indicator_a;
  }
  EXPECT_GT(binding, 500);
}

TEST(controllers_unified_beta, IsPositiveForAGenericMetricWhenBinding) {
  Rng rng(74);
  int binding = 0, positive = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const int nu = rng.integer(2, 8);  // n_u = 1 has no orthogonal direction
    const Eigen::MatrixXd q = random_spd(rng, nu);
    Instance in = random_instance(rng, nu);
    in.phi = std::abs(in.phi);
    const Projection p = kkt_projection(q, in.lg, in.u0, in.bound());
    const Decomposition d =
        decompose(p.u, in.u0, in.lg, in.phi, in.lf, in.slack);
    if (!d.indicator_a) continue;
    ++binding;
    const double beta = bfm_beta(d, in.lg, q);
    EXPECT_EQ(ssa_beta(d, in.lg, q), beta);  // phi >= 0: the gate is open
    EXPECT_NEAR(beta, d.beta, 1e-12 * scale_of(in, p.u));
    positive += beta > 1e-6;
  }
  EXPECT_GT(binding, 500);
  EXPECT_GT(positive, 0.95 * binding);
}

TEST(controllers_unified_beta, VanishesWhenTheConstraintIsInactive) {
  Rng rng(75);
  int inactive = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const int nu = rng.integer(1, 8);
    const Eigen::MatrixXd q = random_spd(rng, nu);
    Instance in = random_instance(rng, nu);
    if (in.lg.dot(in.u0) > in.bound()) continue;
    ++inactive;
    // u0 is feasible, hence the minimiser (objective 0) for every metric.
    const Decomposition d =
        decompose(in.u0, in.u0, in.lg, in.phi, in.lf, in.slack);
    EXPECT_FALSE(d.indicator_a);
    EXPECT_EQ(d.beta, 0.0);
    EXPECT_EQ(ssa_alpha(d), d.mu);
    EXPECT_EQ(bfm_alpha(d), d.mu);
    EXPECT_EQ(weighted_projection_beta(d, in.lg, q), 0.0);
    EXPECT_EQ(ssa_beta(d, in.lg, q), 0.0);
    EXPECT_EQ(bfm_beta(d, in.lg, q), 0.0);
  }
  EXPECT_GT(inactive, 500);
  // On the boundary mu == gamma exactly (integer data): u0 is feasible.
  Eigen::VectorXd lg(2), u0(2);
  lg << 1, 2;
  u0 << 3, 1;
  const Decomposition d = decompose(u0, u0, lg, 1.0, 0.0, 5.0);
  ASSERT_EQ(d.mu, d.gamma);
  Eigen::MatrixXd q(2, 2);
  q << 4, 1, 1, 1;
  EXPECT_EQ(weighted_projection_beta(d, lg, q), 0.0);
  EXPECT_EQ(bfm_beta(d, lg, q), 0.0);
  EXPECT_EQ(ssa_beta(d, lg, q), 0.0);
}

TEST(controllers_unified_beta, TheGateSilencesSsaOnly) {
  Rng rng(76);
  int binding = 0;
  for (int trial = 0; trial < 1000; ++trial) {
    const int nu = rng.integer(2, 8);
    const Eigen::MatrixXd q = random_spd(rng, nu);
    Instance in = random_instance(rng, nu);
    in.phi = -std::abs(in.phi) - 1e-3;  // safe: I_B = 0
    const Projection p = kkt_projection(q, in.lg, in.u0, in.bound());
    if (p.lambda == 0.0) continue;
    ++binding;
    const Decomposition d_bfm =
        decompose(p.u, in.u0, in.lg, in.phi, in.lf, in.slack);
    const Decomposition d_ssa =
        decompose(in.u0, in.u0, in.lg, in.phi, in.lf, in.slack);
    ASSERT_TRUE(d_bfm.indicator_a && !d_bfm.indicator_b);
    EXPECT_EQ(ssa_beta(d_ssa, in.lg, q), 0.0);
    EXPECT_EQ(sss_beta(d_ssa, in.lg, q), 0.0);
    EXPECT_EQ(d_ssa.beta, 0.0);
    // The gate is in the formula, not in the decomposition: the same data
    // the BFM output decomposes into give 0 for SSA, beta for BFM.
    EXPECT_EQ(ssa_beta(d_bfm, in.lg, q), 0.0);
    const double beta = bfm_beta(d_bfm, in.lg, q);
    EXPECT_GT(beta, 1e-6);
    EXPECT_NEAR(beta, orthogonal_deviation(in.lg, p.u, in.u0),
                1e-12 * scale_of(in, p.u));
  }
  EXPECT_GT(binding, 200);
}

TEST(controllers_unified_beta, ReportsNanForAMetricThatIsNotPositiveDefinite) {
  Eigen::VectorXd lg(3), u0(3);
  lg << 1.0, -2.0, 0.5;
  u0 << 2.0, -1.0, 3.0;
  const Decomposition d = decompose(u0, u0, lg, 1.0, 0.0, -4.0);  // binding
  ASSERT_TRUE(d.indicator_a && d.indicator_b);
  Eigen::MatrixXd good(3, 3);
  good << 3, 1, 0, 1, 2, 0, 0, 0, 1;
  ASSERT_TRUE(std::isfinite(weighted_projection_beta(d, lg, good)));
  ASSERT_GT(weighted_projection_beta(d, lg, good), 0.0);

  const Eigen::MatrixXd zero = Eigen::MatrixXd::Zero(3, 3);
  const Eigen::MatrixXd semi = Eigen::Vector3d(1, 1, 0).asDiagonal();
  const Eigen::MatrixXd indefinite = Eigen::Vector3d(1, -1, 2).asDiagonal();
  const Eigen::MatrixXd negative = -good;
  for (const Eigen::MatrixXd* q : {&zero, &semi, &indefinite, &negative}) {
    EXPECT_TRUE(std::isnan(weighted_projection_beta(d, lg, *q)));
    EXPECT_TRUE(std::isnan(ssa_beta(d, lg, *q)));
    EXPECT_TRUE(std::isnan(bfm_beta(d, lg, *q)));
    EXPECT_TRUE(std::isnan(sss_beta(d, lg, *q)));
  }
  // A metric of the wrong size.
  EXPECT_TRUE(std::isnan(
      weighted_projection_beta(d, lg, Eigen::MatrixXd::Identity(2, 2))));
  // weighted_projection_beta checks q even when the constraint is inactive;
  // the gated forms do not read it then (u = u0 whatever the metric).
  const Decomposition inactive = decompose(u0, u0, lg, 1.0, 0.0, 100.0);
  ASSERT_FALSE(inactive.indicator_a);
  EXPECT_TRUE(std::isnan(weighted_projection_beta(inactive, lg, zero)));
  EXPECT_EQ(bfm_beta(inactive, lg, zero), 0.0);
  EXPECT_EQ(ssa_beta(inactive, lg, zero), 0.0);
}

TEST(controllers_unified_beta, DegenerateLgPhi) {
  const Eigen::VectorXd lg = Eigen::VectorXd::Zero(2),
                        u0 = Eigen::Vector2d(1, 2);
  const Eigen::MatrixXd q = Eigen::Matrix2d{{2.0, 0.5}, {0.5, 1.0}};
  const Decomposition holds = decompose(u0, u0, lg, 1.0, -1.0, 0.0);
  EXPECT_EQ(weighted_projection_beta(holds, lg, q), 0.0);
  EXPECT_EQ(bfm_beta(holds, lg, q), 0.0);
  const Decomposition fails = decompose(u0, u0, lg, 1.0, 1.0, 0.0);
  ASSERT_TRUE(fails.indicator_a);
  EXPECT_TRUE(std::isnan(weighted_projection_beta(fails, lg, q)));
}

TEST(controllers_unified_beta, DoesNotAllocate) {
  Rng rng(77);
  for (int trial = 0; trial < 200; ++trial) {
    const int nu = rng.integer(1, kMaxDim);
    const Eigen::MatrixXd q = random_spd(rng, nu);
    const Instance in = random_instance(rng, nu);
    const Decomposition d =
        decompose(in.u0, in.u0, in.lg, 1.0, in.lf, in.slack);
    const MatN q_fixed = q;
    const VecN lg_fixed = in.lg;
    double sum = 0.0;
    eigen_failures = 0;
    Eigen::internal::set_is_malloc_allowed(false);
    sum += weighted_projection_beta(d, in.lg, q);
    sum += bfm_beta(d, lg_fixed, q_fixed);
    sum += ssa_beta(d, lg_fixed, q_fixed);
    sum += sss_beta(d, in.lg, q_fixed);
    Eigen::internal::set_is_malloc_allowed(true);
    EXPECT_EQ(eigen_failures.load(), 0) << "trial " << trial << " allocated";
    EXPECT_TRUE(std::isfinite(sum));
  }
}

}  // namespace
}  // namespace bis::testing
