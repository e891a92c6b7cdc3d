// The optimization-based methods with a metric other than the identity
// (the `metric` parameter) and the nullspace controller, through their ABI
// tables: every weighted output satisfies the KKT conditions of
// min (u - u0)^T Q (u - u0) over the method's half-spaces (and box) with Q,
// the metric a model does not declare leaves every method as it was bit for
// bit, nullspace is its base method where there is no metric and `<base>
// metric=model` where there is, and among the safe controls it gives the
// end-effector deviation the identity projection cannot beat.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "bis/energy.hpp"
#include "bis/unified.hpp"
#include "controllers/bfm/bfm.hpp"
#include "controllers/nullspace/nullspace.hpp"
#include "controllers/random_inputs.hpp"
#include "controllers/ssa/ssa.hpp"
#include "controllers/sss/sss.hpp"
#include "controllers/unified/unified.hpp"
#include "support/control_input_storage.hpp"
#include "support/dense_reference.hpp"

namespace bis::testing {
namespace {

// A random symmetric positive definite matrix with eigenvalues spread over
// `decades` orders of magnitude.
Eigen::MatrixXd random_spd(Rng& rng, int n, double decades) {
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(rng.normal_matrix(n, n));
  const Eigen::MatrixXd v = qr.householderQ();
  Eigen::VectorXd e(n);
  for (int i = 0; i < n; ++i) e[i] = std::pow(10.0, rng.uniform(0, decades));
  const Eigen::MatrixXd q = v * e.asDiagonal() * v.transpose();
  return 0.5 * (q + q.transpose());
}

// The metric the engine uses for a model metric w: w + eps max(diag w) I.
Eigen::MatrixXd regularised(const Eigen::MatrixXd& w, double eps) {
  Eigen::MatrixXd q = 0.5 * (w + w.transpose());
  q.diagonal().array() += eps * w.diagonal().cwiseAbs().maxCoeff();
  return q;
}

// One method's constraints, recomputed from the input: rows a_i = L_g E_i,
// bounds b_i = xi_i - L_f E_i, for the enforced pairs.
struct Rows {
  Eigen::MatrixXd a;
  Eigen::VectorXd b;
};

Rows constraints(ControlInputStorage& s, EnergyKind kind, double d_min,
                 double gain, bool gate, bool proportional, double eta,
                 double gamma) {
  const ControlInput in(s.input());
  Rows r;
  r.a.resize(0, s.nu);
  for (int i = 0; i < in.pair_count(); ++i) {
    const EnergyTerms e = energy(kind, in, i, d_min, gain);
    if (gate && e.value < 0) continue;
    const double xi = proportional ? -gamma * e.value : -eta;
    r.a.conservativeResize(r.a.rows() + 1, s.nu);
    r.b.conservativeResize(r.a.rows());
    r.a.row(r.a.rows() - 1) = e.lg.transpose();
    r.b[r.a.rows() - 1] = xi - e.lf;
  }
  return r;
}

// KKT with Q, certified without the solver's multipliers: the rows (and box
// sides when bounded) that hold with equality carry multipliers found by
// non-negative least squares on Q (u - u0) + A_act^T lambda = 0.
void expect_weighted_kkt(const Eigen::VectorXd& u, const Eigen::VectorXd& u0,
                         const Eigen::MatrixXd& q, const Rows& rows,
                         const ControlInputStorage& s, bool bounded,
                         const std::string& where) {
  const int n = static_cast<int>(u.size());
  const double scale = 1.0 + q.norm() * (1.0 + u0.norm() + u.norm());
  Eigen::MatrixXd act(0, n);
  auto add = [&](const Eigen::RowVectorXd& row) {
    act.conservativeResize(act.rows() + 1, n);
    act.row(act.rows() - 1) = row;
  };
  for (int i = 0; i < rows.a.rows(); ++i) {
    const double gap = rows.a.row(i).dot(u) - rows.b[i];
    EXPECT_LE(gap, 1e-9 * scale) << where << " row " << i;
    if (gap > -1e-8 * scale) add(rows.a.row(i));
  }
  if (bounded) {
    for (int j = 0; j < n; ++j) {
      EXPECT_GE(u[j], s.u_min[j] - 1e-9 * scale) << where;
      EXPECT_LE(u[j], s.u_max[j] + 1e-9 * scale) << where;
      if (u[j] - s.u_min[j] < 1e-8 * scale)
        add(-Eigen::RowVectorXd::Unit(n, j));
      if (s.u_max[j] - u[j] < 1e-8 * scale) add(Eigen::RowVectorXd::Unit(n, j));
    }
  }
  const Eigen::VectorXd grad = q * (u - u0);
  if (act.rows() == 0) {
    EXPECT_LE(grad.norm(), 1e-9 * scale) << where << ": inactive but u != u0";
    return;
  }
  const Eigen::VectorXd lambda =
      minimum_norm_least_squares(act.transpose(), -grad);
  EXPECT_LE((grad + act.transpose() * lambda).norm(), 1e-7 * scale)
      << where << ": not stationary in the metric";
  EXPECT_GE(lambda.minCoeff(), -1e-7 * scale) << where << ": negative lambda";
}

struct Case {
  const bis_controller_plugin* plugin;
  const char* name;
  EnergyKind kind;
  bool gate, proportional;
};

TEST(controllers_weighted, WeightedOutputsSatisfyKktWithQ) {
  Rng rng(41);
  const double d_min = 2.5, k = 1.0, eta = 2.0, gamma = 3.0;
  const Case cases[] = {
      {controller_table<controllers::Ssa>(), "ssa", EnergyKind::kSafetyIndex,
       true, false},
      {controller_table<controllers::Sss>(), "sss", EnergyKind::kSafetyIndex,
       true, true},
      {controller_table<controllers::Bfm>(), "bfm", EnergyKind::kZeroingBarrier,
       false, true},
  };
  int binding = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const int nu = rng.integer(2, 6), nx = 2 * nu;
    ControlInputStorage s(nx, nu);
    randomise_dynamics(rng, s);
    const int pairs = rng.integer(1, 3);
    for (int p = 0; p < pairs; ++p) add_random_pair(rng, s, 0.5, 3.0);
    const bool model = trial % 2 == 0, bounded = trial % 3 == 0;
    if (bounded) {
      s.u_min = -Eigen::VectorXd::Constant(nu, rng.uniform(2, 8));
      s.u_max = Eigen::VectorXd::Constant(nu, rng.uniform(2, 8));
    }
    Eigen::MatrixXd q;
    ParamList metric;
    if (model) {
      s.metric = random_spd(rng, nu, 3);
      q = regularised(s.metric, 1e-3);
      metric = {{"metric", 2}};
    } else {
      q = Eigen::MatrixXd::Zero(nu, nu);
      metric = {{"metric", 1}};
      for (int j = 0; j < nu; ++j) {
        q(j, j) = std::pow(10.0, rng.uniform(-1, 1));
        metric.push_back({controllers::kMetricWeightParams[j].name, q(j, j)});
      }
    }
    for (const Case& c : cases) {
      ParamList params = metric;
      params.push_back({"d_min", d_min});
      params.push_back({"bounded", bounded ? 1.0 : 0.0});
      if (c.kind == EnergyKind::kZeroingBarrier) {
        params.push_back({"t", k});
      } else {
        params.push_back({"k", k});
      }
      if (c.proportional) {
        params.push_back({"gamma", gamma});
      } else {
        params.push_back({"eta", eta});
      }
      const ControlResult r = run_controller(c.plugin, params, s);
      ASSERT_EQ(r.status, BIS_STATUS_OK) << c.name << " " << r.message;
      if (r.solver_status == BIS_SOLVER_INFEASIBLE) continue;
      const Rows rows =
          constraints(s, c.kind, d_min, k, c.gate, c.proportional, eta, gamma);
      expect_weighted_kkt(
          r.u, s.u0, q, rows, s, bounded,
          std::string(c.name) + " trial " + std::to_string(trial));
      binding += r.intervened;
    }
  }
  EXPECT_GT(binding, 300);
}

// The outputs of two runs are the same bits.
void expect_same(const ControlResult& a, const ControlResult& b,
                 const std::string& where) {
  EXPECT_EQ(a.status, b.status) << where;
  EXPECT_TRUE((a.u.array() == b.u.array()).all()) << where;
  EXPECT_TRUE((a.lg_phi.array() == b.lg_phi.array()).all()) << where;
  EXPECT_EQ(a.phi, b.phi) << where;
  EXPECT_EQ(a.lf_phi, b.lf_phi) << where;
  EXPECT_EQ(a.slack, b.slack) << where;
  EXPECT_EQ(a.critical_pair, b.critical_pair) << where;
  EXPECT_EQ(a.active_constraints, b.active_constraints) << where;
  EXPECT_EQ(a.intervened, b.intervened) << where;
  EXPECT_EQ(a.solver_status, b.solver_status) << where;
}

// Each base method with the nullspace controller's equivalent parameters.
struct Pairing {
  const bis_controller_plugin* base;
  ParamList base_params, nullspace_params;
};

std::vector<Pairing> pairings(double bounded) {
  const auto* ssa = controller_table<controllers::Ssa>();
  const auto* sss = controller_table<controllers::Sss>();
  const auto* bfm = controller_table<controllers::Bfm>();
  return {
      {ssa,
       {{"d_min", 2.5}, {"k", 1.5}, {"eta", 3}, {"bounded", bounded}},
       {{"base", 0},
        {"d_min", 2.5},
        {"k", 1.5},
        {"eta", 3},
        {"bounded", bounded}}},
      {sss,
       {{"d_min", 2.5}, {"k", 0.5}, {"gamma", 4}, {"bounded", bounded}},
       {{"base", 1},
        {"d_min", 2.5},
        {"k", 0.5},
        {"gamma", 4},
        {"bounded", bounded}}},
      {bfm,
       {{"energy", 0},
        {"d_min", 3},
        {"t", 0.7},
        {"gamma", 2},
        {"bounded", bounded}},
       {{"base", 2},
        {"energy", 1},
        {"d_min", 3},
        {"t", 0.7},
        {"gamma", 2},
        {"bounded", bounded}}},
      {bfm,
       {{"energy", 1},
        {"d_min", 3},
        {"k", 0.7},
        {"gamma", 2},
        {"bounded", bounded}},
       {{"base", 2},
        {"energy", 0},
        {"d_min", 3},
        {"k", 0.7},
        {"gamma", 2},
        {"bounded", bounded}}},
  };
}

// A model that declares no metric (ball, unicycle, SCARA): nullspace is its
// base method, and `metric=model` changes nothing, bit for bit.
TEST(controllers_weighted, WithoutAModelMetricNullspaceIsItsBaseBitForBit) {
  Rng rng(42);
  const auto* nullspace = controller_table<controllers::Nullspace>();
  int intervened = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const int nu = rng.integer(1, 5);
    ControlInputStorage s(2 * nu, nu);
    randomise_dynamics(rng, s);
    for (int p = rng.integer(1, 3); p > 0; --p)
      add_random_pair(rng, s, 0.5, 3.5);
    const double bounded = trial % 2;
    if (bounded) {
      s.u_min = -Eigen::VectorXd::Constant(nu, 3);
      s.u_max = Eigen::VectorXd::Constant(nu, 3);
    }
    for (const Pairing& p : pairings(bounded)) {
      const ControlResult base = run_controller(p.base, p.base_params, s);
      const ControlResult ns = run_controller(nullspace, p.nullspace_params, s);
      expect_same(base, ns, "trial " + std::to_string(trial));
      ParamList model = p.base_params;
      model.push_back({"metric", 2});
      expect_same(base, run_controller(p.base, model, s),
                  "metric=model, trial " + std::to_string(trial));
      intervened += base.intervened;
    }
  }
  EXPECT_GT(intervened, 200);
}

// With a model metric W = J^T J (an arm's: J is 3 x n_u, n_u > 3, so W is
// singular), nullspace is `<base> metric=model` bit for bit; and it is the
// optimum in its metric: no safe control the identity projection finds has
// a smaller (u - u0)^T Q (u - u0), so its end-effector deviation |J (u - u0)|
// is at most the identity projection's, up to the regularisation.
TEST(controllers_weighted,
     WithAModelMetricNullspaceMinimisesTheEndEffectorDeviation) {
  Rng rng(43);
  const auto* nullspace = controller_table<controllers::Nullspace>();
  int better = 0, compared = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const int nu = rng.integer(4, 7);
    ControlInputStorage s(2 * nu, nu);
    randomise_dynamics(rng, s);
    for (int p = rng.integer(1, 3); p > 0; --p)
      add_random_pair(rng, s, 0.5, 3.5);
    const Eigen::MatrixXd j = rng.normal_matrix(3, nu);
    s.metric = j.transpose() * j;
    const Eigen::MatrixXd q = regularised(s.metric, 1e-3);
    for (const Pairing& p : pairings(0)) {
      const ControlResult base = run_controller(p.base, p.base_params, s);
      const ControlResult ns = run_controller(nullspace, p.nullspace_params, s);
      ParamList model = p.base_params;
      model.push_back({"metric", 2});
      expect_same(ns, run_controller(p.base, model, s),
                  "trial " + std::to_string(trial));
      if (base.solver_status == BIS_SOLVER_INFEASIBLE ||
          ns.solver_status == BIS_SOLVER_INFEASIBLE || !base.intervened)
        continue;
      const Eigen::VectorXd dn = ns.u - s.u0, db = base.u - s.u0;
      const double cost_n = dn.dot(q * dn), cost_b = db.dot(q * db);
      EXPECT_LE(cost_n, cost_b * (1 + 1e-9) + 1e-12) << trial;
      const double slack = (q - s.metric).diagonal()[0];  // eps max(diag W)
      EXPECT_LE((j * dn).squaredNorm(),
                (j * db).squaredNorm() + slack * db.squaredNorm() + 1e-9)
          << trial;
      ++compared;
      better += (j * dn).norm() < 0.5 * (j * db).norm();
    }
  }
  // Redundancy is used: often the end effector deviates far less.
  EXPECT_GT(compared, 200);
  EXPECT_GT(better, compared / 4);
}

// Theorem 1 with a metric: on one pair every optimization-based method keeps
// its closed-form alpha, and its beta is the closed form of unified.hpp
// (nonzero wherever the constraint binds and L_g phi is not an eigenvector
// of Q), for diagonal and model metrics alike.
TEST(controllers_weighted, TheoremOneHoldsWithItsBetaInAnyMetric) {
  Rng rng(46);
  int nonzero_beta = 0, binding = 0;
  for (int trial = 0; trial < 1000; ++trial) {
    const int nu = rng.integer(2, 6);
    ControlInputStorage s(2 * nu, nu);
    randomise_dynamics(rng, s);
    add_random_pair(rng, s, 0.5, 3.5);
    ParamList metric;
    Eigen::MatrixXd q;
    if (trial % 2 == 0) {
      s.metric = random_spd(rng, nu, 2);
      q = regularised(s.metric, 1e-3);
      metric = {{"metric", 2}};
    } else {
      q = Eigen::MatrixXd::Zero(nu, nu);
      metric = {{"metric", 1}};
      for (int j = 0; j < nu; ++j) {
        q(j, j) = std::pow(10.0, rng.uniform(-1, 1));
        metric.push_back({controllers::kMetricWeightParams[j].name, q(j, j)});
      }
    }
    const double d_min = rng.uniform(1, 3), k = rng.uniform(0.3, 2);
    const double eta = rng.uniform(0.5, 10), gamma = rng.uniform(0.2, 5);
    struct Method {
      const bis_controller_plugin* plugin;
      ParamList params;
      bool gated;
    };
    const Method methods[] = {
        {controller_table<controllers::Ssa>(),
         {{"d_min", d_min}, {"k", k}, {"eta", eta}},
         true},
        {controller_table<controllers::Sss>(),
         {{"d_min", d_min}, {"k", k}, {"gamma", gamma}},
         true},
        {controller_table<controllers::Bfm>(),
         {{"d_min", d_min}, {"t", k}, {"gamma", gamma}},
         false},
        {controller_table<controllers::Unified>(),
         {{"d_min", d_min}, {"k", k}, {"slack", 0}, {"eta", eta}},
         true},
    };
    for (const Method& m : methods) {
      ParamList params = m.params;
      params.insert(params.end(), metric.begin(), metric.end());
      const ControlResult r = run_controller(m.plugin, params, s);
      ASSERT_EQ(r.status, BIS_STATUS_OK) << r.message;
      const Decomposition d =
          decompose(r.u, s.u0, r.lg_phi, r.phi, r.lf_phi, r.slack);
      const double scale =
          std::max({1.0, std::abs(d.mu), std::abs(d.gamma), s.u0.norm()});
      const double alpha = m.gated ? ssa_alpha(d) : bfm_alpha(d);
      const double beta =
          m.gated ? ssa_beta(d, r.lg_phi, q) : bfm_beta(d, r.lg_phi, q);
      EXPECT_NEAR(d.alpha, alpha, 1e-9 * scale) << trial;
      EXPECT_NEAR(d.beta, beta, 1e-9 * scale) << trial;
      binding += r.intervened;
      nonzero_beta += d.beta > 1e-6;
    }
  }
  EXPECT_GT(binding, 800);
  EXPECT_GT(nonzero_beta, 700);
}

TEST(controllers_weighted, ADiagonalMetricBeyondItsWeightsIsAnError) {
  ControlInputStorage s(9, 9);
  Rng rng(44);
  randomise_dynamics(rng, s);
  add_random_pair(rng, s, 0.5, 1.0);
  const ControlResult r =
      run_controller(controller_table<controllers::Ssa>(), {{"metric", 1}}, s);
  EXPECT_EQ(r.status, BIS_STATUS_INVALID_ARGUMENT);
  EXPECT_NE(r.message.find("metric diagonal: weights for at most 8"),
            std::string::npos)
      << r.message;
}

// The engine reads a model's metric as its symmetric part: a metric plus an
// antisymmetric matrix gives the same control (up to rounding of the sum).
TEST(controllers_weighted, AModelMetricIsReadAsItsSymmetricPart) {
  Rng rng(47);
  const auto* ssa = controller_table<controllers::Ssa>();
  int intervened = 0;
  for (int trial = 0; trial < 200; ++trial) {
    ControlInputStorage s(8, 4);
    randomise_dynamics(rng, s);
    add_random_pair(rng, s, 0.5, 3.0);
    const Eigen::MatrixXd sym = random_spd(rng, 4, 2);
    const Eigen::MatrixXd skew = rng.normal_matrix(4, 4);
    s.metric = sym;
    const ControlResult a =
        run_controller(ssa, {{"metric", 2}, {"d_min", 3}}, s);
    s.metric = sym + (skew - skew.transpose());
    const ControlResult b =
        run_controller(ssa, {{"metric", 2}, {"d_min", 3}}, s);
    ASSERT_EQ(a.status, BIS_STATUS_OK);
    ASSERT_EQ(b.status, BIS_STATUS_OK);
    EXPECT_LE((a.u - b.u).norm(), 1e-9 * (1 + a.u.norm())) << trial;
    intervened += a.intervened;
  }
  EXPECT_GT(intervened, 50);
}

TEST(controllers_weighted, AModelMetricThatIsNotFiniteIsAnError) {
  ControlInputStorage s(8, 4);
  Rng rng(45);
  randomise_dynamics(rng, s);
  add_random_pair(rng, s, 0.5, 1.0);
  s.metric = Eigen::MatrixXd::Identity(4, 4);
  s.metric(1, 2) = std::numeric_limits<double>::quiet_NaN();
  const ControlResult r = run_controller(
      controller_table<controllers::Nullspace>(), {{"d_min", 3}}, s);
  EXPECT_EQ(r.status, BIS_STATUS_NUMERICAL_FAILURE);
  EXPECT_NE(r.message.find("not finite"), std::string::npos) << r.message;
}

}  // namespace
}  // namespace bis::testing
