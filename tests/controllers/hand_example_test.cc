// One ball2d frame worked out by hand for every method.
//
// Ball at p = (0, 0), v = (1, 0); static obstacle at c_o = (1.5, 0);
// u0 = (1, 0.5). Then p_rel = c_r - c_o = (-1.5, 0), v_rel = (1, 0),
// d = 1.5, d_dot = p_rel . v_rel / d = -1. The velocity is radial, so
// dd_dot/dc_r = v_rel / d - (p_rel . v_rel) p_rel / d^3 = (2/3, 0) - (2/3, 0)
// = 0, and dd/dc_r = p_rel / d = (-1, 0) = dd_dot/dc_r_dot.
// ball2d: f = (v, 0) = (1, 0, 0, 0), g = (0; I), J = identity on (p, v), so
// L_f E = dE/dc_r . v and L_g E = dE/dc_r_dot.
//
// Safety index phi = d_min^2 - d^2 - k d_dot, dphi/dc_r = -2 p_rel = (3, 0),
// dphi/dc_r_dot = -k p_rel / d = (k, 0):
//   d_min 2, k 1: phi = 4 - 2.25 + 1 = 2.75, L_f = 3, L_g = (1, 0)
//   d_min 2, k 2: phi = 3.75,               L_f = 3, L_g = (2, 0)
// Zeroing barrier h = d_min - d - t d_dot (d_min 3, t 0.5): h = 3 - 1.5 + 0.5
//   = 2, dh/dc_r = -p_rel / d = (1, 0), dh/dc_r_dot = (t, 0): L_f = 1,
//   L_g = (0.5, 0).
//
// none: u = u0 = (1, 0.5), reports phi 2.75, L_f 3, L_g (1, 0).
// pfm (k 1, c1 3): u = u0 - 3 (1, 0) = (-2, 0.5).
// sma (k 2, c2 10): u = u0 - 10 (2, 0) = (-19, 0.5).
// ssa (k 2, eta 10): 2 u_x <= -10 - 3 -> u_x <= -6.5: u = (-6.5, 0.5).
// bfm (h, gamma 1): 0.5 u_x <= -1 * 2 - 1 -> u_x <= -6: u = (-6, 0.5).
// sss (k 1, gamma 5): u_x <= -5 * 2.75 - 3 = -16.75: u = (-16.75, 0.5).
// Far away (obstacle at (10, 0)) phi < 0: pfm, sma, ssa, sss return u0.
#include <gtest/gtest.h>

#include "controllers/bfm/bfm.hpp"
#include "controllers/hand_frame.hpp"
#include "controllers/none/none.hpp"
#include "controllers/pfm/pfm.hpp"
#include "controllers/sma/sma.hpp"
#include "controllers/ssa/ssa.hpp"
#include "controllers/sss/sss.hpp"
#include "controllers/unified/unified.hpp"
#include "robots/ball2d/ball2d.hpp"
#include "support/control_input_storage.hpp"
#include "support/pair_builder.hpp"

namespace bis::testing {
namespace {

void expect_u(const ControlResult& r, double ux, double uy) {
  ASSERT_EQ(r.status, BIS_STATUS_OK) << r.message;
  EXPECT_NEAR(r.u[0], ux, 1e-12);
  EXPECT_NEAR(r.u[1], uy, 1e-12);
}

TEST(controllers_hand_example, Ball2dFrame) {
  ControlInputStorage s(4, 2);
  build_hand_frame(s, 1.5);
  const ControlResult none =
      run_controller(controller_table<controllers::None>(), {}, s);
  expect_u(none, 1, 0.5);
  EXPECT_NEAR(none.phi, 2.75, 1e-12);
  EXPECT_NEAR(none.lf_phi, 3.0, 1e-12);
  EXPECT_NEAR(none.lg_phi[0], 1.0, 1e-12);
  EXPECT_NEAR(none.lg_phi[1], 0.0, 1e-12);

  expect_u(run_controller(controller_table<controllers::Pfm>(), {}, s), -2,
           0.5);
  expect_u(run_controller(controller_table<controllers::Sma>(), {}, s), -19,
           0.5);
  const ControlResult ssa =
      run_controller(controller_table<controllers::Ssa>(), {}, s);
  expect_u(ssa, -6.5, 0.5);
  EXPECT_NEAR(ssa.phi, 3.75, 1e-12);
  EXPECT_EQ(ssa.intervened, 1);
  EXPECT_EQ(ssa.active_constraints, 1u);
  EXPECT_EQ(ssa.solver_status, BIS_SOLVER_OPTIMAL);
  const ControlResult bfm =
      run_controller(controller_table<controllers::Bfm>(), {}, s);
  expect_u(bfm, -6, 0.5);
  EXPECT_NEAR(bfm.phi, 2.0, 1e-12);
  EXPECT_NEAR(bfm.slack, -2.0, 1e-12);
  expect_u(run_controller(controller_table<controllers::Sss>(), {}, s), -16.75,
           0.5);
  // unified's defaults are SSS's.
  expect_u(run_controller(controller_table<controllers::Unified>(), {}, s),
           -16.75, 0.5);
}

TEST(controllers_hand_example, Ball2dFarAwayLeavesU0) {
  ControlInputStorage s(4, 2);
  build_hand_frame(s, 10.0);
  for (const bis_controller_plugin* p :
       {controller_table<controllers::Pfm>(),
        controller_table<controllers::Sma>(),
        controller_table<controllers::Ssa>(),
        controller_table<controllers::Sss>()}) {
    const ControlResult r = run_controller(p, {}, s);
    expect_u(r, 1, 0.5);
    EXPECT_LT(r.phi, 0.0);
    EXPECT_EQ(r.intervened, 0) << p->info.name;
    EXPECT_EQ(r.active_constraints, 0u) << p->info.name;
  }
}

TEST(controllers_hand_example, BisMarginsMoveTheGateAndTheBound) {
  // Obstacle at (5, 0) approached at v = (1, 0): d = 5, d_dot = -1. With
  // d_min 2, k 2: phi = 4 - 25 + 2 = -19. A BIS margin of (eta + 0.5) dt =
  // (400 + 0.5) * 0.05 = 20.025 makes phi = 1.025 >= 0: SSA acts, with the
  // bound -eta - 0.5: L_g = (2, 0), L_f = dphi/dc_r . v = 10 (dphi/dc_r =
  // -2 p_rel = (10, 0)), so 2 u_x <= -400.5 - 10 -> u_x = -205.25.
  ControlInputStorage s(4, 2);
  build_hand_frame(s, 5.0);
  const ControlResult plain =
      run_controller(controller_table<controllers::Ssa>(), {{"eta", 400}}, s);
  expect_u(plain, 1, 0.5);
  const ControlResult margin =
      run_controller(controller_table<controllers::Ssa>(),
                     {{"eta", 400}, {"bis_margin", 1}}, s);
  expect_u(margin, -205.25, 0.5);
  EXPECT_NEAR(margin.phi, 1.025, 1e-9);
  EXPECT_NEAR(margin.slack, -400.5, 1e-12);
}

TEST(controllers_hand_example, BoundedSsaSolvesTheBoxQp) {
  // ssa's half-space u_x <= -6.5 against ball2d's box |u_i| <= 4: infeasible.
  ControlInputStorage s(4, 2);
  build_hand_frame(s, 1.5);
  const ControlResult clipped =
      run_controller(controller_table<controllers::Ssa>(), {{"bounded", 1}}, s);
  ASSERT_EQ(clipped.status, BIS_STATUS_OK);
  EXPECT_EQ(clipped.solver_status, BIS_SOLVER_INFEASIBLE);
  // clipped_projection: the projection (-6.5, 0.5) clipped to (-4, 0.5).
  expect_u(clipped, -4, 0.5);
  EXPECT_EQ(clipped.intervened, 1);
  const ControlResult reference =
      run_controller(controller_table<controllers::Ssa>(),
                     {{"bounded", 1}, {"fallback", 1}}, s);
  EXPECT_EQ(reference.solver_status, BIS_SOLVER_INFEASIBLE);
  expect_u(reference, 1, 0.5);
  // With eta 1 the bound is u_x <= (-1 - 3) / 2 = -2: feasible in the box.
  const ControlResult feasible = run_controller(
      controller_table<controllers::Ssa>(), {{"bounded", 1}, {"eta", 1}}, s);
  EXPECT_EQ(feasible.solver_status, BIS_SOLVER_OPTIMAL);
  expect_u(feasible, -2, 0.5);
}

}  // namespace
}  // namespace bis::testing
