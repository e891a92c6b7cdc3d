// Theorem 1 of the paper, checked on every frame-like input: each method's
// output decomposes with beta = 0 and the closed-form alpha, on random
// generic data and on every robot model.
#include <gtest/gtest.h>

#include "controllers/theorem_check.hpp"
#include "robots/arm4dof/arm4dof.hpp"
#include "robots/ball2d/ball2d.hpp"
#include "robots/ball3d/ball3d.hpp"
#include "robots/scara/scara.hpp"
#include "robots/unicycle/unicycle.hpp"
#include "support/pair_builder.hpp"

namespace bis::testing {
namespace {

void expect_both_branches(const BranchCounts& c) {
  EXPECT_GT(c.ib[0], 0) << "no safe state drawn";
  EXPECT_GT(c.ib[1], 0) << "no dangerous state drawn";
  EXPECT_GT(c.ia_ib[0], 0);
  EXPECT_GT(c.ia_ib[1], 0) << "SSA never projected";
}

TEST(controllers_theorem1, HoldsOnRandomGenericInputs) {
  Rng rng(21);
  BranchCounts counts;
  for (int trial = 0; trial < 400; ++trial) {
    const int nx = rng.integer(1, kMaxDim);
    ControlInputStorage s(nx, rng.integer(1, std::min(6, nx)));
    randomise_dynamics(rng, s);
    add_random_pair(rng, s, 0.3, 4.0);
    check_theorem1(rng, s, counts, "generic trial " + std::to_string(trial));
  }
  expect_both_branches(counts);
}

// A random state of `model`: uniform within finite limits, else around the
// initial state; then projected onto the admissible set.
template <class Model>
typename Model::State random_state(Rng& rng, const Model& model) {
  typename Model::State x = model.initial_state(), lo, hi;
  typename Model::Control ul, uh;
  model.limits(lo, hi, ul, uh);
  for (int i = 0; i < x.size(); ++i) {
    x[i] = std::isfinite(lo[i]) && std::isfinite(hi[i])
               ? rng.uniform(lo[i], hi[i])
               : x[i] + rng.uniform(-3, 3);
  }
  model.project_state(x);
  return x;
}

template <class Model>
void check_model(unsigned seed) {
  const Params params(Model::kParams);
  const Model model(params);
  Rng rng(seed);
  BranchCounts counts;
  for (int trial = 0; trial < 300; ++trial) {
    const typename Model::State x = random_state(rng, model);
    typename Model::Control u0;
    for (int i = 0; i < u0.size(); ++i) u0[i] = 3 * rng.normal();
    ControlInputStorage s(Model::kStateDim, Model::kControlDim);
    fill_dynamics(model, x, u0, s);
    // An obstacle near a random body point, in the model's workspace.
    std::vector<bis_segment> poses(model.body_count());
    model.body_poses(x, poses.data());
    const bis_segment& seg = poses[rng.integer(0, model.body_count() - 1)];
    const double w = rng.uniform(0, 1);
    Vec3 o = (1 - w) * Eigen::Map<const Vec3>(seg.a) +
             w * Eigen::Map<const Vec3>(seg.b) +
             rng.uniform(0.3, 4.0) * rng.unit3();
    Vec3 o_dot = rng.normal3(), o_ddot = rng.normal3();
    if (model.workspace_dim() == 2) o.z() = o_dot.z() = o_ddot.z() = 0.0;
    add_model_pair(model, x, o, o_dot, o_ddot, s);
    check_theorem1(
        rng, s, counts,
        std::string(Model::kName) + " trial " + std::to_string(trial));
  }
  expect_both_branches(counts);
}

TEST(controllers_theorem1, HoldsOnBall2d) { check_model<robots::Ball2d>(31); }
TEST(controllers_theorem1, HoldsOnBall3d) { check_model<robots::Ball3d>(32); }
TEST(controllers_theorem1, HoldsOnUnicycle) {
  check_model<robots::Unicycle>(33);
}
TEST(controllers_theorem1, HoldsOnScara) { check_model<robots::Scara>(34); }
TEST(controllers_theorem1, HoldsOnArm4dof) { check_model<robots::Arm4dof>(35); }

}  // namespace
}  // namespace bis::testing
