// The discriminating kernel solver against a closed form and itself: on a
// line, a robot chased by a human at speed W < V_r survives exactly when
// it can reach the human's speed before the gap closes,
//   r - d_c > (W - v)^2 / (2 U)   (v < W; and r > d_c for v >= W),
// mirrored for r < 0. The solver's boundary approaches it as the grid and
// the step are refined; the plane's kernel agrees with the line's along an
// axis, its share settles under refinement, and threads change no bit.
#include "certify/viability_kernel.h"

#include <gtest/gtest.h>

#include <cmath>

#include "bis/certificate.pb.h"
#include "io/proto_io.h"
#include "support/command.hpp"

namespace bis::host {
namespace {

KernelProblem line(int points, double step) {
  KernelProblem p;
  p.axes = 1;
  p.robot_acceleration = 4;
  p.robot_speed = 2;
  p.human_speed = 1;
  p.collision_distance = 1;
  p.step = step;
  p.extent = 6;
  p.points = points;
  return p;
}

// The closed form's boundary on the r > 0 side at robot velocity v: in
// continuous time d_c + (W - v)^2 / (2 U); in the solver's discrete time
// (r moves with the velocity of the step's start, then v gains U h) the
// gap closes by h (W - v_k) at each step k while v_k = v + k U h < W.
double boundary(const KernelProblem& p, double v, bool discrete) {
  const double gap = p.human_speed - v;
  if (gap <= 0) return p.collision_distance;
  if (!discrete)
    return p.collision_distance + gap * gap / (2 * p.robot_acceleration);
  double loss = 0;
  for (double g = gap; g > 0; g -= p.robot_acceleration * p.step)
    loss += p.step * g;
  return p.collision_distance + loss;
}

// The solver's boundary at v on the side `side` (+1: r > 0; -1: r < 0,
// read at -v, the mirror image): the least |r| > d_c found inside, by
// bisection on the interpolated value between d_c and the extent.
double solved_boundary(const ViabilityKernel& k, double v, int side = 1) {
  double lo = k.problem().collision_distance, hi = k.problem().extent - 0.5;
  const double vs = side * v;
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi), r = side * mid;
    (k.contains(&r, &vs) ? hi : lo) = mid;
  }
  return hi;
}

// The largest distance between the solver's boundary and the closed
// form's over robot velocities, on both sides (r < 0 mirrors r > 0).
double largest_error(const ViabilityKernel& k, bool discrete) {
  double worst = 0;
  for (double v = -1.9; v <= 1.9; v += 0.1) {
    const double truth = boundary(k.problem(), v, discrete);
    worst = std::max(worst, std::abs(solved_boundary(k, v) - truth));
    worst = std::max(worst, std::abs(solved_boundary(k, v, -1) - truth));
  }
  return worst;
}

TEST(ViabilityKernel, TheLineReproducesTheDiscreteClosedFormToGridAccuracy) {
  const ViabilityKernel k = solve_viability_kernel(line(401, 0.02), 2);
  ASSERT_TRUE(k.converged());
  const double spacing = 2 * k.problem().extent / (k.problem().points - 1);
  EXPECT_LE(largest_error(k, true), 2 * spacing) << spacing;
  // Far states at rest are safe; a state closing fast at the edge is not.
  const double far = 5.0, rest = 0.0, edge = 1.05, closing = -2.0;
  EXPECT_TRUE(k.contains(&far, &rest));
  EXPECT_FALSE(k.contains(&edge, &closing));
}

TEST(ViabilityKernel, TheLineConvergesToTheContinuousClosedForm) {
  // Grid and step refined together (the step's own lag, about
  // (W - v) h / 2, is the larger part at first).
  const double coarse =
      largest_error(solve_viability_kernel(line(61, 0.05), 2), false);
  const double middle =
      largest_error(solve_viability_kernel(line(201, 0.02), 2), false);
  const double fine =
      largest_error(solve_viability_kernel(line(601, 0.01), 2), false);
  EXPECT_LT(middle, coarse);
  EXPECT_LT(fine, middle);
  EXPECT_LT(fine, 0.05);
}

TEST(ViabilityKernel,
     ThePlaneAgreesWithTheLineAlongAnAxisAndThreadsChangeNoBit) {
  KernelProblem plane = line(17, 0.1);
  plane.extent = 4;
  plane.max_iterations = 300;
  plane.axes = 2;
  const ViabilityKernel one = solve_viability_kernel(plane, 1);
  const ViabilityKernel two = solve_viability_kernel(plane, 2);
  ASSERT_EQ(one.values(), two.values());
  // Along r_2 = 0, v_2 = 0 the plane's human may also push sideways, so
  // the plane's kernel lies inside the line's (same grid) up to a cell, and
  // close to it.
  KernelProblem straight = plane;
  straight.axes = 1;
  const ViabilityKernel on_line = solve_viability_kernel(straight, 1);
  int plane_inside = 0, line_inside = 0;
  for (int i = 0; i < plane.points; ++i)
    for (int j = 0; j < plane.points; ++j) {
      const double r[2] = {on_line.coordinate(0, i), 0.0};
      const double v[2] = {on_line.coordinate(1, j), 0.0};
      const bool in_plane = one.contains(r, v);
      const bool in_line = on_line.contains(r, v);
      // Where the two disagree it is at the line's boundary: a cell away
      // the line's kernel holds the state (the grids' interpolation
      // differs there, nothing else).
      if (in_plane && !in_line) {
        const double spacing =
            on_line.coordinate(0, 1) - on_line.coordinate(0, 0);
        const double nearer = r[0] + (r[0] > 0 ? spacing : -spacing);
        EXPECT_TRUE(on_line.contains(&nearer, v)) << r[0] << " " << v[0];
      }
      plane_inside += in_plane;
      line_inside += in_line;
    }
  EXPECT_GT(plane_inside, 0);
  EXPECT_GE(plane_inside, line_inside * 0.7);
}

TEST(ViabilityKernel, ThePlanesFiniteHorizonKernelHasSettledByThreeSeconds) {
  // The robot matches any velocity within (V_r + W) / U = 1 s; surviving
  // 1.5 s and 3 s are then the same states (the default horizon is 3 s).
  KernelProblem p = line(13, 0.1);
  p.axes = 2;
  p.human_speed = 2;
  p.extent = 6;  // room to flee: the clamped edge is no wall
  p.horizon = 1.5;
  const ViabilityKernel short_one = solve_viability_kernel(p, 2);
  p.horizon = 3;
  const ViabilityKernel long_one = solve_viability_kernel(p, 2);
  EXPECT_EQ(short_one.iterations(), 15);
  EXPECT_EQ(long_one.iterations(), 30);
  size_t differ = 0;
  for (size_t i = 0; i < long_one.values().size(); ++i)
    differ += (short_one.values()[i] > 0) != (long_one.values()[i] > 0);
  EXPECT_EQ(differ, 0u);
  EXPECT_GT(long_one.kernel_fraction(), 0.5);
  EXPECT_LT(long_one.kernel_fraction(), 1.0);
}

TEST(ViabilityKernel, TheCommandReadsBall2dsBoundsAndRefusesOtherModels) {
  const std::string dir = bis::testing::scratch_dir("kernel_cli");
  const auto r = bis::testing::run_bis(
      "kernel --robot=ball2d --robot_param max_acceleration=8 --points=9 "
      "--out=" +
      dir + "/k.binpb");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  bis::v1::ViabilityKernelFile file;
  read_proto(dir + "/k.binpb", &file);
  // The same game set up by hand: U from the parameter, V_r and W 2 m/s,
  // d_c the collision distance of 1 m (radii 0), the defaults' grid.
  KernelProblem p;
  p.axes = 2;
  p.robot_acceleration = 8;
  p.robot_speed = 2;
  p.human_speed = 2;
  p.collision_distance = 1;
  p.step = 0.1;
  p.horizon = 3;
  p.extent = 6;
  p.points = 9;
  const ViabilityKernel k = solve_viability_kernel(p, 1);
  ASSERT_EQ(file.values_size(), static_cast<int>(k.values().size()));
  for (size_t i = 0; i < k.values().size(); ++i)
    ASSERT_EQ(file.values(static_cast<int>(i)), k.values()[i]) << i;
  EXPECT_EQ(file.robot_acceleration(), 8);
  EXPECT_DOUBLE_EQ(file.kernel_fraction(), k.kernel_fraction());
  const auto refused = bis::testing::run_bis(
      "kernel --robot=unicycle --points=9 --out=" + dir + "/u.binpb");
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_NE(refused.output.find("needs a planar double integrator"),
            std::string::npos)
      << refused.output;
}

TEST(ViabilityKernel, BadProblemsNameTheirField) {
  KernelProblem p = line(60, 0.05);  // even
  EXPECT_THROW(solve_viability_kernel(p, 1), std::invalid_argument);
  p = line(61, 0.0);
  EXPECT_THROW(solve_viability_kernel(p, 1), std::invalid_argument);
  p = line(61, 0.05);
  p.axes = 3;
  EXPECT_THROW(solve_viability_kernel(p, 1), std::invalid_argument);
}

}  // namespace
}  // namespace bis::host
