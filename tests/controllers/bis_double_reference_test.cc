// bfm's bis_double_reference: BIS v1.0's barrier QP minimises
// (1/2) u^T u - 2 u0^T u, i.e. projects 2 u0 onto the half-space
// L_g E u <= -gamma E - L_f E. Checked by hand on the ball2d frame of
// hand_example_test.cc and by the projection's optimality conditions on
// random inputs; the infeasible case keeps u0, as BIS does.
#include <gtest/gtest.h>

#include "controllers/bfm/bfm.hpp"
#include "controllers/hand_frame.hpp"
#include "controllers/random_inputs.hpp"
#include "robots/ball2d/ball2d.hpp"
#include "support/control_input_storage.hpp"
#include "support/pair_builder.hpp"

namespace bis::testing {
namespace {

ControlResult run_bfm(ControlInputStorage& s, ParamList params) {
  return run_controller(controller_table<controllers::Bfm>(), params, s);
}

TEST(controllers_bis_double_reference, BindingConstraintProjectsTwiceU0) {
  // Obstacle at 1.5: h = 2, L_f = 1, L_g = (0.5, 0), so the half-space is
  // 0.5 u_x <= -1 * 2 - 1, u_x <= -6. 2 u0 = (2, 1) violates it; its
  // projection is (-6, 1) (the paper's projection of u0 gives (-6, 0.5)).
  ControlInputStorage s(4, 2);
  build_hand_frame(s, 1.5);
  const ControlResult paper = run_bfm(s, {});
  EXPECT_NEAR(paper.u[0], -6, 1e-12);
  EXPECT_NEAR(paper.u[1], 0.5, 1e-12);
  const ControlResult r = run_bfm(s, {{"bis_double_reference", 1}});
  ASSERT_EQ(r.status, BIS_STATUS_OK) << r.message;
  EXPECT_NEAR(r.u[0], -6, 1e-12);
  EXPECT_NEAR(r.u[1], 1, 1e-12);
  EXPECT_EQ(r.solver_status, BIS_SOLVER_OPTIMAL);
  EXPECT_EQ(r.intervened, 1);
  // The diagnostics are the constraint's, unchanged by the option.
  EXPECT_NEAR(r.phi, 2.0, 1e-12);
  EXPECT_NEAR(r.lf_phi, 1.0, 1e-12);
  EXPECT_NEAR(r.slack, -2.0, 1e-12);
  EXPECT_NEAR(r.lg_phi[0], 0.5, 1e-12);
  EXPECT_NEAR(r.lg_phi[1], 0.0, 1e-12);
}

TEST(controllers_bis_double_reference, SlackConstraintReturnsTwiceU0) {
  // Obstacle at 10: h = 3 - 10 + 0.5 = -6.5, so u_x <= (6.5 - 1) / 0.5 =
  // 11 holds at 2 u0 = (2, 1), which comes back exactly: an intervention
  // (u != u0) although the constraint is slack.
  ControlInputStorage s(4, 2);
  build_hand_frame(s, 10.0);
  const ControlResult paper = run_bfm(s, {});
  EXPECT_EQ(paper.u, s.u0);
  EXPECT_EQ(paper.intervened, 0);
  const ControlResult r = run_bfm(s, {{"bis_double_reference", 1}});
  ASSERT_EQ(r.status, BIS_STATUS_OK) << r.message;
  EXPECT_EQ(r.u, Eigen::VectorXd(2 * s.u0));
  EXPECT_EQ(r.solver_status, BIS_SOLVER_OPTIMAL);
  EXPECT_EQ(r.intervened, 1);
  EXPECT_NEAR(r.phi, -6.5, 1e-12);
}

TEST(controllers_bis_double_reference, InfeasibleKeepsU0) {
  // With g = 0 the constraint reads 0 <= -gamma h - L_f = -3: no u meets it.
  // BIS keeps u = u0 where its solver fails (not 2 u0).
  ControlInputStorage s(4, 2);
  build_hand_frame(s, 1.5);
  s.g.setZero();
  const ControlResult r = run_bfm(s, {{"bis_double_reference", 1}});
  ASSERT_EQ(r.status, BIS_STATUS_OK) << r.message;
  EXPECT_EQ(r.solver_status, BIS_SOLVER_INFEASIBLE);
  EXPECT_EQ(r.u, s.u0);
  EXPECT_EQ(r.intervened, 0);
}

TEST(controllers_bis_double_reference, IsTheExactProjectionOfTwiceU0) {
  // On random inputs, with a = L_g E and b = slack - L_f E as reported:
  // where 2 u0 satisfies a . u <= b, u = 2 u0 bit for bit; else the KKT
  // conditions of min |u - 2 u0|^2 hold: a . u = b (active) and
  // u - 2 u0 = -lambda a with lambda >= 0.
  Rng rng(77);
  int slack = 0, binding = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const int nx = rng.integer(1, kMaxDim);
    ControlInputStorage s(nx, rng.integer(1, std::min(6, nx)));
    randomise_dynamics(rng, s);
    add_random_pair(rng, s, 0.3, 4.0);
    const double energy = rng.integer(0, 1);
    const ControlResult r = run_bfm(s, {{"energy", energy},
                                        {"d_min", rng.uniform(0.5, 4.0)},
                                        {"gamma", rng.uniform(0.1, 10)},
                                        {"bis_double_reference", 1}});
    ASSERT_EQ(r.status, BIS_STATUS_OK) << r.message;
    ASSERT_EQ(r.solver_status, BIS_SOLVER_OPTIMAL);
    const Eigen::VectorXd target = 2 * s.u0;
    const Eigen::VectorXd& a = r.lg_phi;
    const double b = r.slack - r.lf_phi;
    const double scale = 1 + std::abs(b) + a.norm() * target.norm();
    if (a.dot(target) <= b) {
      EXPECT_EQ(r.u, target) << "trial " << trial;
      ++slack;
    } else {
      EXPECT_NEAR(a.dot(r.u), b, 1e-9 * scale) << "trial " << trial;
      const Eigen::VectorXd step = r.u - target;
      const double lambda = -a.dot(step) / a.squaredNorm();
      EXPECT_GE(lambda, 0.0) << "trial " << trial;
      EXPECT_LE((step + lambda * a).norm(), 1e-9 * (1 + target.norm()))
          << "trial " << trial << ": u - 2 u0 is not along L_g E";
      ++binding;
    }
    EXPECT_EQ(r.intervened, (r.u.array() != s.u0.array()).any() ? 1 : 0);
  }
  EXPECT_GT(slack, 0);
  EXPECT_GT(binding, 0);
}

}  // namespace
}  // namespace bis::testing
