// The nullspace controller in whole episodes (acceptance of the efficiency
// compensation): on the redundant arm4dof the host hands it the model's
// metric and, on every frame where its base method's QP is feasible, it
// satisfies every constraint the base method enforces, as the base method
// does, while its efficiency deviation beta is nonzero where it compensates
// and, on every frame with its one constraint binding, equal to
// unified.hpp's closed form in the metric (Theorem 1 with beta != 0);
// on SCARA, which declares no metric, its episodes are its base method's
// bit for bit.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "bis/energy.hpp"
#include "bis/unified.hpp"
#include "loader/instances.h"
#include "loader/plugin_registry.h"
#include "run/run_plan.h"
#include "scenario/scenario_set.h"
#include "sim/episode.h"

namespace bis::host {
namespace {

using bis::v1::Episode;

struct Base {
  const char* name;
  int index;  // nullspace's `base` choice
  ParamSet params, nullspace_params;
  EnergyKind kind;
  double d_min, gain;
  bool gate, proportional;
  double eta, gamma;
};

ParamSet params(std::initializer_list<ParamSet::Entry> entries) {
  ParamSet p;
  for (const auto& e : entries) p.add(e);
  return p;
}

std::vector<Base> bases() {
  return {
      {"ssa", 0, params({{"d_min", 2, ""}, {"k", 1, ""}, {"eta", 2, ""}}),
       params({{"base", 0, "ssa"},
               {"d_min", 2, ""},
               {"k", 1, ""},
               {"eta", 2, ""}}),
       EnergyKind::kSafetyIndex, 2, 1, true, false, 2, 0},
      {"sss", 1, params({{"d_min", 2, ""}, {"k", 1, ""}, {"gamma", 5, ""}}),
       params({{"base", 1, "sss"},
               {"d_min", 2, ""},
               {"k", 1, ""},
               {"gamma", 5, ""}}),
       EnergyKind::kSafetyIndex, 2, 1, true, true, 0, 5},
      {"bfm", 2, params({{"d_min", 3, ""}, {"t", 1, ""}, {"gamma", 1, ""}}),
       params({{"base", 2, "bfm"},
               {"energy", 1, "zeroing_barrier"},
               {"d_min", 3, ""},
               {"t", 1, ""},
               {"gamma", 1, ""}}),
       EnergyKind::kZeroingBarrier, 3, 1, false, true, 0, 1},
  };
}

// The largest violation max_i (L_g E_i u - xi_i + L_f E_i) over the pairs
// `b` enforces, for the control u on this input (0 when none is enforced).
double violation(const Base& b, const bis_control_input& raw, const double* u) {
  const ControlInput in(raw);
  const Eigen::Map<const Eigen::VectorXd> uv(u, in.control_dim());
  double worst = 0;
  for (int i = 0; i < in.pair_count(); ++i) {
    const EnergyTerms e = energy(b.kind, in, i, b.d_min, b.gain);
    if (b.gate && e.value < 0) continue;
    const double xi = b.proportional ? -b.gamma * e.value : -b.eta;
    worst = std::max(worst, e.lg.dot(uv) + e.lf - xi);
  }
  return worst;
}

class Nullspace : public ::testing::Test {
 protected:
  void SetUp() override {
    registry_.load_directory(std::string(BIS_BUILD_DIR) + "/lib/bis/plugins");
    for (auto& s : load_scenarios(
             std::string(BIS_SOURCE_DIR) + "/scenarios/paper", ScenarioRules{}))
      if (scenarios_.size() < 3) scenarios_.push_back(s.scenario);
  }
  EpisodeRequest request(const bis::v1::Scenario& s, const std::string& robot,
                         const std::string& controller, ParamSet p) {
    EpisodeRequest r;
    r.scenario = &s;
    r.robot = &registry_.get(robot, BIS_KIND_ROBOT);
    r.controller = &registry_.get(controller, BIS_KIND_CONTROLLER);
    r.controller_params = std::move(p);
    r.human = default_human(registry_);
    r.options.trace = true;
    r.seed = 9;
    return r;
  }
  PluginRegistry registry_;
  std::vector<bis::v1::Scenario> scenarios_;
};

TEST_F(Nullspace, KeepsItsBaseMethodsConstraintsOnEveryFeasibleFrame) {
  ASSERT_EQ(scenarios_.size(), 3u);
  // Unbounded (the host clips) and bounded (the exact QP with the box, where
  // the base method's problem can be infeasible).
  for (int bounded = 0; bounded < 2; ++bounded)
    for (Base b : bases()) {
      b.params.add({"bounded", double(bounded), ""});
      b.nullspace_params.add({"bounded", double(bounded), ""});
      Controller base(registry_.get(b.name, BIS_KIND_CONTROLLER), b.params);
      int frames = 0, feasible = 0, compensated = 0, closed_form = 0;
      for (const auto& s : scenarios_) {
        Episode e;
        // The stepper keeps a reference to its request: it must outlive it.
        const EpisodeRequest req =
            request(s, "arm4dof", "nullspace", b.nullspace_params);
        EpisodeStepper stepper(req, &e);
        while (!stepper.done()) {
          stepper.step();
          const auto c = stepper.last_control();
          ASSERT_NE(c.input->metric, nullptr) << "arm4dof declares a metric";
          ++frames;
          // The base method on the very input the nullspace controller saw.
          double u[kMaxDim], lg[kMaxDim];
          bis_control_output out{};
          out.struct_size = sizeof(out);
          out.u = u;
          out.lg_phi = lg;
          base.compute_control(*c.input, out);
          if (out.solver_status == BIS_SOLVER_INFEASIBLE) continue;
          ++feasible;
          const std::string where = std::string(b.name) + " " + s.name() +
                                    " frame " +
                                    std::to_string(stepper.frame() - 1);
          EXPECT_NE(c.output->solver_status, BIS_SOLVER_INFEASIBLE) << where;
          const double tol =
              1e-9 *
              (1 + Eigen::Map<const Eigen::VectorXd>(c.output->u, 4).norm());
          EXPECT_LE(violation(b, *c.input, u), tol) << where << " (base)";
          EXPECT_LE(violation(b, *c.input, c.output->u),
                    std::max(tol, violation(b, *c.input, u)))
              << where;
          // Theorem 1 with a nonzero beta: with its one constraint binding
          // (one human, no box) the decomposition's beta is unified.hpp's
          // closed form in the metric the controller used.
          if (bounded || c.input->pair_count != 1 ||
              c.output->active_constraints != 1 || !c.output->intervened)
            continue;
          const int nu = static_cast<int>(c.input->control_dim);
          const Eigen::Map<const Eigen::MatrixXd> w(c.input->metric, nu, nu);
          Eigen::MatrixXd q = 0.5 * (w + w.transpose());
          q.diagonal().array() += 1e-3 * w.diagonal().cwiseAbs().maxCoeff();
          const Eigen::Map<const Eigen::VectorXd> un(c.output->u, nu),
              u0(c.input->u0, nu), lgn(c.output->lg_phi, nu);
          const Decomposition d = decompose(un, u0, lgn, c.output->phi,
                                            c.output->lf_phi, c.output->slack);
          const double beta =
              b.gate ? ssa_beta(d, lgn, q) : bfm_beta(d, lgn, q);
          EXPECT_NEAR(d.beta, beta, 1e-9 * (1 + u0.norm() + d.beta)) << where;
          ++closed_form;
        }
        stepper.finish();
        ASSERT_EQ(e.status(), Episode::OK) << e.reason();
        for (double beta : e.trace().beta()) compensated += beta > 1e-6;
      }
      std::printf("%s%s: %d frames, %d feasible, %d with beta > 0\n", b.name,
                  bounded ? " bounded" : "", frames, feasible, compensated);
      EXPECT_GT(feasible, frames / 2) << b.name;
      EXPECT_GT(compensated, 20) << b.name << ": no compensation at all";
      if (!bounded) EXPECT_GT(closed_form, 100) << b.name;
    }
}

TEST_F(Nullspace, OnScaraItIsItsBaseMethodBitForBit) {
  for (const Base& b : bases()) {
    for (const auto& s : scenarios_) {
      Episode base, ns;
      {
        const EpisodeRequest req = request(s, "scara", b.name, b.params);
        EpisodeStepper stepper(req, &base);
        while (!stepper.done()) stepper.step();
        stepper.finish();
      }
      {
        const EpisodeRequest req =
            request(s, "scara", "nullspace", b.nullspace_params);
        EpisodeStepper stepper(req, &ns);
        while (!stepper.done()) {
          stepper.step();
          ASSERT_EQ(stepper.last_control().input->metric, nullptr);
        }
        stepper.finish();
      }
      ASSERT_EQ(base.status(), Episode::OK);
      EXPECT_EQ(ns.trace().SerializeAsString(),
                base.trace().SerializeAsString())
          << b.name << " " << s.name();
      EXPECT_EQ(ns.metrics().SerializeAsString(),
                base.metrics().SerializeAsString());
    }
  }
}

}  // namespace
}  // namespace bis::host
