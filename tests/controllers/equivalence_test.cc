// unified with matching settings reproduces ssa, bfm (safety index) and sss
// to 1e-12, and sss's gate choice behaves as documented.
#include <gtest/gtest.h>

#include "bis/energy.hpp"
#include "controllers/bfm/bfm.hpp"
#include "controllers/random_inputs.hpp"
#include "controllers/ssa/ssa.hpp"
#include "controllers/sss/sss.hpp"
#include "controllers/unified/unified.hpp"
#include "support/control_input_storage.hpp"

namespace bis::testing {
namespace {

void expect_same(const ControlResult& a, const ControlResult& b,
                 const char* what) {
  ASSERT_EQ(a.status, BIS_STATUS_OK) << a.message;
  ASSERT_EQ(b.status, BIS_STATUS_OK) << b.message;
  const double scale = 1 + a.u.norm();
  EXPECT_LE((a.u - b.u).norm(), 1e-12 * scale) << what;
  EXPECT_NEAR(a.phi, b.phi, 1e-12 * (1 + std::abs(a.phi))) << what;
  EXPECT_NEAR(a.slack, b.slack, 1e-12 * (1 + std::abs(a.slack))) << what;
  EXPECT_EQ(a.solver_status, b.solver_status) << what;
  EXPECT_EQ(a.intervened, b.intervened) << what;
  EXPECT_EQ(a.active_constraints, b.active_constraints) << what;
}

void random_input(Rng& rng, ControlInputStorage& s, int pairs) {
  randomise_dynamics(rng, s);
  for (int i = 0; i < pairs; ++i) add_random_pair(rng, s, 0.3, 4.0);
  s.u_min = -Eigen::VectorXd::Constant(s.nu, 5.0);
  s.u_max = Eigen::VectorXd::Constant(s.nu, 5.0);
}

TEST(controllers_equivalence, UnifiedReproducesSsaBfmSss) {
  Rng rng(41);
  int moved = 0;
  for (int trial = 0; trial < 600; ++trial) {
    const int nx = rng.integer(2, 10);
    ControlInputStorage s(nx, rng.integer(1, std::min(nx, 5)));
    random_input(rng, s, rng.integer(1, 3));
    const double d_min = rng.uniform(0.5, 4), k = rng.uniform(0.2, 3);
    const double eta = rng.uniform(0.5, 20), gamma = rng.uniform(0.1, 10);
    const double bounded = trial % 3 == 0, fallback = trial % 2;
    const double margin = trial % 5 == 0;
    const ParamList common = {{"bounded", bounded}, {"fallback", fallback}};
    auto with = [&](ParamList p) {
      p.insert(p.end(), common.begin(), common.end());
      return p;
    };
    const ControlResult ssa = run_controller(
        controller_table<controllers::Ssa>(),
        with(
            {{"d_min", d_min}, {"k", k}, {"eta", eta}, {"bis_margin", margin}}),
        s);
    const ControlResult u_ssa =
        run_controller(controller_table<controllers::Unified>(),
                       with({{"energy", 0},
                             {"d_min", d_min},
                             {"k", k},
                             {"slack", 0},
                             {"gate", 1},
                             {"eta", margin ? eta + 0.5 : eta},
                             {"margin_rate", margin ? eta + 0.5 : 0.0}}),
                       s);
    expect_same(ssa, u_ssa, "ssa");
    moved += ssa.intervened;

    const ControlResult bfm = run_controller(
        controller_table<controllers::Bfm>(),
        with({{"energy", 1}, {"d_min", d_min}, {"k", k}, {"gamma", gamma}}), s);
    const ControlResult u_bfm =
        run_controller(controller_table<controllers::Unified>(),
                       with({{"energy", 0},
                             {"d_min", d_min},
                             {"k", k},
                             {"slack", 1},
                             {"gate", 0},
                             {"gamma", gamma}}),
                       s);
    expect_same(bfm, u_bfm, "bfm");

    for (int gate = 0; gate < 2; ++gate) {
      const ControlResult sss =
          run_controller(controller_table<controllers::Sss>(),
                         with({{"d_min", d_min},
                               {"k", k},
                               {"gamma", gamma},
                               {"gate", double(gate)},
                               {"bis_margin", margin}}),
                         s);
      const ControlResult u_sss =
          run_controller(controller_table<controllers::Unified>(),
                         with({{"energy", 0},
                               {"d_min", d_min},
                               {"k", k},
                               {"slack", 1},
                               {"gate", gate == 0 ? 1.0 : 0.0},
                               {"gamma", gamma},
                               {"margin_rate", margin ? 0.5 : 0.0}}),
                         s);
      expect_same(sss, u_sss, "sss");
    }
  }
  EXPECT_GT(moved, 50);
}

// gate phi_nonnegative leaves u0 whenever phi < 0; gate none still enforces
// phi_dot <= -gamma phi there (which, with phi < 0, only binds when u0 lets
// phi rise faster than -gamma phi).
TEST(controllers_equivalence, SssGateChoices) {
  Rng rng(42);
  int safe_frames = 0, ungated_moves = 0;
  for (int trial = 0; trial < 400; ++trial) {
    ControlInputStorage s(4, 2);
    random_input(rng, s, 1);
    const ControlResult paper =
        run_controller(controller_table<controllers::Sss>(), {}, s);
    const ControlResult bis_code =
        run_controller(controller_table<controllers::Sss>(), {{"gate", 1}}, s);
    ASSERT_EQ(paper.status, BIS_STATUS_OK);
    const double rate0 = paper.lf_phi + paper.lg_phi.dot(s.u0);
    if (paper.phi < 0) {
      ++safe_frames;
      EXPECT_TRUE((paper.u.array() == s.u0.array()).all());
      EXPECT_EQ(paper.active_constraints, 0u);
      EXPECT_EQ(bis_code.active_constraints, 1u);
      const bool violated = rate0 > -5.0 * paper.phi;
      EXPECT_EQ(bis_code.intervened, violated ? 1 : 0);
      ungated_moves += violated;
    } else {
      // Where phi >= 0 both enforce the same constraint.
      EXPECT_LE((paper.u - bis_code.u).norm(), 1e-12 * (1 + paper.u.norm()));
    }
    // Whatever the gate, an enforced constraint holds at the output.
    const double rate = bis_code.lf_phi + bis_code.lg_phi.dot(bis_code.u);
    EXPECT_LE(rate, -5.0 * bis_code.phi + 1e-9 * (1 + std::abs(rate)));
  }
  EXPECT_GT(safe_frames, 20);
  EXPECT_GT(ungated_moves, 5);
}

}  // namespace
}  // namespace bis::testing
