// Several obstacle pairs: the optimization-based methods satisfy every
// enforced pair's half-space and are the exact projection (checked against
// an independent enumeration of active sets); PFM and SMA sum the
// corrections of the pairs with phi >= 0.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <limits>
#include <vector>

#include "bis/energy.hpp"
#include "controllers/bfm/bfm.hpp"
#include "controllers/pfm/pfm.hpp"
#include "controllers/random_inputs.hpp"
#include "controllers/sma/sma.hpp"
#include "controllers/ssa/ssa.hpp"
#include "controllers/sss/sss.hpp"
#include "controllers/unified/unified.hpp"
#include "support/control_input_storage.hpp"
#include "support/dense_reference.hpp"

namespace bis::testing {
namespace {

struct Method {
  const bis_controller_plugin* plugin;
  ParamList params;
  EnergyKind energy;
  double d_min, gain;
  bool gated;
  bool constant;  // xi = -value else -value * E
  double value;
};

TEST(controllers_multi_pair, ProjectionsSatisfyEveryEnforcedPair) {
  Rng rng(51);
  int multi_active = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const int nu = rng.integer(1, 3);
    ControlInputStorage s(rng.integer(nu, 8), nu);
    randomise_dynamics(rng, s);
    const int pairs = rng.integer(2, 4);
    for (int i = 0; i < pairs; ++i) add_random_pair(rng, s, 0.3, 3.0);
    s.input();  // sets the pairs' jacobian pointers
    const std::vector<Method> methods = {
        {controller_table<controllers::Ssa>(),
         {},
         EnergyKind::kSafetyIndex,
         2.0,
         2.0,
         true,
         true,
         10.0},
        {controller_table<controllers::Bfm>(),
         {},
         EnergyKind::kZeroingBarrier,
         3.0,
         0.5,
         false,
         false,
         1.0},
        {controller_table<controllers::Sss>(),
         {},
         EnergyKind::kSafetyIndex,
         2.0,
         1.0,
         true,
         false,
         5.0},
        {controller_table<controllers::Unified>(),
         {{"gate", 0}},
         EnergyKind::kSafetyIndex,
         2.0,
         1.0,
         false,
         false,
         5.0},
    };
    for (const Method& m : methods) {
      const ControlResult r = run_controller(m.plugin, m.params, s);
      ASSERT_EQ(r.status, BIS_STATUS_OK) << r.message;
      // The half-spaces recomputed from the pairs.
      Eigen::MatrixXd rows(0, nu);
      Eigen::VectorXd rhs(0);
      double worst = -std::numeric_limits<double>::infinity();
      for (int i = 0; i < pairs; ++i) {
        const EnergyTerms e =
            energy(m.energy, s.pairs[i], m.d_min, m.gain, s.f, s.g);
        worst = std::max(worst, e.value);
        if (m.gated && e.value < 0) continue;
        const double xi = m.constant ? -m.value : -m.value * e.value;
        rows.conservativeResize(rows.rows() + 1, nu);
        rhs.conservativeResize(rhs.size() + 1);
        rows.row(rows.rows() - 1) = e.lg.transpose();
        rhs[rhs.size() - 1] = xi - e.lf;
      }
      EXPECT_DOUBLE_EQ(r.phi, worst) << "critical pair = largest energy";
      EXPECT_EQ(r.active_constraints, static_cast<uint32_t>(rows.rows()));
      const double tolerance =
          rows.rows() == 0 ? 0.0 : 1e-9 * (1 + rhs.cwiseAbs().maxCoeff());
      const EnumeratedProjection reference =
          enumerate_projection(s.u0, rows, rhs, tolerance);
      const Eigen::VectorXd& expected = reference.u;
      if (!reference.found) {
        EXPECT_EQ(r.solver_status, BIS_SOLVER_INFEASIBLE);
        continue;
      }
      if (rows.rows() > 0) {
        EXPECT_EQ(r.solver_status, BIS_SOLVER_OPTIMAL);
      }
      EXPECT_LE((r.u - expected).norm(), 1e-8 * (1 + expected.norm()))
          << m.plugin->info.name << " trial " << trial;
      if (rows.rows() > 0) {
        const double violation = (rows * r.u - rhs).maxCoeff();
        EXPECT_LE(violation, 1e-9 * (1 + rhs.cwiseAbs().maxCoeff()));
        multi_active += ((rows * r.u - rhs).array().abs() < 1e-9).count() > 1;
      }
    }
  }
  EXPECT_GT(multi_active, 10) << "too few frames with two binding pairs";
}

TEST(controllers_multi_pair, PfmAndSmaSumCorrections) {
  Rng rng(52);
  int summed = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const int nu = rng.integer(1, 4);
    ControlInputStorage s(rng.integer(nu, 8), nu);
    randomise_dynamics(rng, s);
    const int pairs = rng.integer(2, 4);
    for (int i = 0; i < pairs; ++i) add_random_pair(rng, s, 0.5, 3.5);
    s.input();  // sets the pairs' jacobian pointers
    Eigen::VectorXd pfm_u = s.u0, sma_u = s.u0;
    int corrected = 0;
    for (int i = 0; i < pairs; ++i) {
      const EnergyTerms e1 = safety_index(s.pairs[i], 2.0, 1.0, s.f, s.g);
      if (e1.value >= 0) {
        // BIS's PFM form written out: c1 g^T J^T (-grad_c phi).
        pfm_u +=
            3.0 * s.g.transpose() * s.jacobians[i].transpose() * (-e1.grad_c);
        ++corrected;
      }
      const EnergyTerms e2 = safety_index(s.pairs[i], 2.0, 2.0, s.f, s.g);
      if (e2.value >= 0) sma_u -= 10.0 * e2.lg;
    }
    summed += corrected > 1;
    const ControlResult pfm =
        run_controller(controller_table<controllers::Pfm>(), {}, s);
    const ControlResult sma =
        run_controller(controller_table<controllers::Sma>(), {}, s);
    EXPECT_LE((pfm.u - pfm_u).norm(), 1e-12 * (1 + pfm_u.norm()));
    EXPECT_LE((sma.u - sma_u).norm(), 1e-12 * (1 + sma_u.norm()));
    EXPECT_EQ(pfm.active_constraints, static_cast<uint32_t>(corrected));
    EXPECT_EQ(pfm.intervened, corrected > 0 ? 1 : 0);
  }
  EXPECT_GT(summed, 20);
}

// A ball (x = (p, v), u = acceleration) with three people approaching from
// three non-orthogonal directions: SSA's three constraints are all active,
// and its control is the exact projection, certified by the KKT conditions
// recomputed here (lambda from the three active rows, all positive; the
// rows hold with equality). Two people closing in from opposite sides make
// the constraints contradict each other: the solver reports INFEASIBLE and
// the declared fallback is applied.
// s: a 6-state, 3-control storage with no pairs yet.
void add_three_people(ControlInputStorage& s,
                      const std::vector<Vec3>& directions, double speed) {
  s.g.bottomRows(3).setIdentity();
  const Eigen::MatrixXd jacobian = Eigen::MatrixXd::Identity(6, 6);
  for (const Vec3& d : directions) {
    const Vec3 n = d.normalized();
    s.add_pair(Vec3::Zero(), Vec3::Zero(), 1.5 * n, -speed * n, Vec3::Zero(),
               jacobian);
  }
  s.input();
}

TEST(controllers_multi_pair, ThreeActiveHalfSpacesAreSolvedToKkt) {
  ControlInputStorage s(6, 3);
  add_three_people(s, {Vec3(1, 0, 0), Vec3(0.5, 0.8, 0), Vec3(0.2, 0.3, 0.9)},
                   0.5);
  s.u0 = Vec3(4, 4, 4);
  const double eta = 1;
  const ControlResult r =
      run_controller(controller_table<controllers::Ssa>(),
                     {{"d_min", 2.0}, {"k", 1.0}, {"eta", eta}}, s);
  ASSERT_EQ(r.status, BIS_STATUS_OK) << r.message;
  EXPECT_EQ(r.solver_status, BIS_SOLVER_OPTIMAL);
  EXPECT_EQ(r.active_constraints, 3u);
  Eigen::Matrix3d a;
  Eigen::Vector3d b;
  for (int i = 0; i < 3; ++i) {
    const EnergyTerms e = safety_index(s.pairs[i], 2.0, 1.0, s.f, s.g);
    ASSERT_GE(e.value, 0) << "pair " << i << " must be enforced";
    a.row(i) = e.lg.transpose();
    b[i] = -eta - e.lf;
  }
  // u0 violates all three; the projection with all three active is
  // u = u0 - A^T lambda with A A^T lambda = A u0 - b.
  EXPECT_TRUE(((a * s.u0 - b).array() > 0).all());
  const Eigen::Vector3d lambda =
      solve_symmetric(a * a.transpose(), a * s.u0 - b);
  EXPECT_TRUE((lambda.array() > 0).all()) << lambda.transpose();
  const Eigen::Vector3d expected = s.u0 - a.transpose() * lambda;
  EXPECT_LE((r.u - expected).norm(), 1e-12 * (1 + expected.norm()));
  // KKT at the controller's own u: primal feasibility with equality
  // (complementarity: every multiplier is positive), stationarity.
  const Eigen::Vector3d slack = b - a * r.u;
  EXPECT_LE(slack.cwiseAbs().maxCoeff(), 1e-12 * (1 + b.cwiseAbs().maxCoeff()));
  const Eigen::Vector3d mult =
      least_squares(a.transpose(), Eigen::Vector3d(s.u0 - r.u));
  EXPECT_LE((a.transpose() * mult - (s.u0 - r.u)).norm(), 1e-12 * 10);
  EXPECT_TRUE((mult.array() > 0).all());
}

TEST(controllers_multi_pair,
     ContradictoryHalfSpacesReportInfeasibleAndFallBack) {
  // Two people rushing in from +x and -x, one from +y: keeping away from
  // both x-neighbours needs u_x below one bound and above a larger one.
  ControlInputStorage s(6, 3);
  add_three_people(s, {Vec3(1, 0, 0), Vec3(-1, 0, 0), Vec3(0, 1, 0)}, 3.0);
  s.u0 = Vec3(1, 1, 0);
  const double eta = 1;
  Eigen::Vector3d rows[3];
  double rhs[3];
  for (int i = 0; i < 3; ++i) {
    const EnergyTerms e = safety_index(s.pairs[i], 2.0, 1.0, s.f, s.g);
    rows[i] = e.lg;
    rhs[i] = -eta - e.lf;
  }
  // rows 0 and 1 are opposite: a u <= b0 and -a u <= b1 with b0 + b1 < 0.
  ASSERT_LE((rows[0] + rows[1]).norm(), 1e-12);
  ASSERT_LT(rhs[0] + rhs[1], 0);
  for (const int fallback : {0, 1}) {
    const ControlResult r = run_controller(controller_table<controllers::Ssa>(),
                                           {{"d_min", 2.0},
                                            {"k", 1.0},
                                            {"eta", eta},
                                            {"fallback", double(fallback)}},
                                           s);
    ASSERT_EQ(r.status, BIS_STATUS_OK) << r.message;
    EXPECT_EQ(r.solver_status, BIS_SOLVER_INFEASIBLE);
    if (fallback == 1) {  // reference: u0
      EXPECT_EQ(r.u, s.u0);
      continue;
    }
    // clipped_projection: with no box to relax, the projection onto the
    // critical pair's half-space alone (the largest phi).
    const int c = static_cast<int>(r.critical_pair);
    ASSERT_LT(c, 3);
    const Eigen::Vector3d& n = rows[c];
    const double excess = std::max(0.0, n.dot(s.u0) - rhs[c]);
    const Eigen::Vector3d expected = s.u0 - excess / n.squaredNorm() * n;
    EXPECT_LE((r.u - expected).norm(), 1e-12 * (1 + expected.norm()));
  }
}

}  // namespace
}  // namespace bis::testing
