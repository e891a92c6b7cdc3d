// Every controller's compute_control runs without touching the heap: Eigen's
// runtime allocation check is armed around the calls (this file is its own
// test program so that the check's macros apply to everything it compiles).
// clang-format off
#include "controllers/eigen_no_malloc.hpp"  // first: before Eigen
// clang-format on

#include <gtest/gtest.h>

#include "controllers/bfm/bfm.hpp"
#include "controllers/none/none.hpp"
#include "controllers/nullspace/nullspace.hpp"
#include "controllers/pfm/pfm.hpp"
#include "controllers/random_inputs.hpp"
#include "controllers/sma/sma.hpp"
#include "controllers/ssa/ssa.hpp"
#include "controllers/sss/sss.hpp"
#include "controllers/unified/unified.hpp"
#include "support/control_input_storage.hpp"

namespace bis::testing {
namespace {

template <class T>
void expect_no_allocation(const ParamList& params) {
  Rng rng(61);
  const bis_controller_plugin* plugin = controller_table<T>();
  void* instance = nullptr;
  ASSERT_EQ(
      plugin->info.create(params.data(), static_cast<uint32_t>(params.size()),
                          &instance, nullptr),
      BIS_STATUS_OK);
  for (int trial = 0; trial < 50; ++trial) {
    ControlInputStorage s(kMaxDim, 6);
    randomise_dynamics(rng, s);
    for (int i = 0; i < 1 + trial % 4; ++i) add_random_pair(rng, s, 0.3, 3.0);
    s.u_min = -Eigen::VectorXd::Constant(6, 2.0);
    s.u_max = Eigen::VectorXd::Constant(6, 2.0);
    // A model metric (used by metric=model and nullspace, ignored else).
    const Eigen::MatrixXd j = rng.normal_matrix(3, 6);
    s.metric = j.transpose() * j;
    Eigen::VectorXd u(6), lg(6);
    bis_control_output out{};
    out.struct_size = sizeof(out);
    out.u = u.data();
    out.lg_phi = lg.data();
    const bis_control_input& in = s.input();
    eigen_failures = 0;
    Eigen::internal::set_is_malloc_allowed(false);
    const bis_status status =
        plugin->compute_control(instance, &in, &out, nullptr);
    Eigen::internal::set_is_malloc_allowed(true);
    EXPECT_EQ(status, BIS_STATUS_OK);
    EXPECT_EQ(eigen_failures.load(), 0) << T::kName << " allocated";
  }
  plugin->info.destroy(instance);
}

TEST(controllers_no_allocation, None) {
  expect_no_allocation<controllers::None>({});
}
TEST(controllers_no_allocation, Pfm) {
  expect_no_allocation<controllers::Pfm>({});
}
TEST(controllers_no_allocation, Sma) {
  expect_no_allocation<controllers::Sma>({});
}
TEST(controllers_no_allocation, Ssa) {
  expect_no_allocation<controllers::Ssa>({});
  expect_no_allocation<controllers::Ssa>({{"bounded", 1}});
}
TEST(controllers_no_allocation, Bfm) {
  expect_no_allocation<controllers::Bfm>({});
  expect_no_allocation<controllers::Bfm>({{"bounded", 1}});
}
TEST(controllers_no_allocation, Sss) {
  expect_no_allocation<controllers::Sss>({{"gate", 1}});
  expect_no_allocation<controllers::Sss>({{"bounded", 1}});
}
TEST(controllers_no_allocation, Unified) {
  expect_no_allocation<controllers::Unified>({{"gate", 0}, {"bounded", 1}});
}
// The weighted metrics: the Cholesky factor, the closed form and the
// active-set solver in the metric all live in fixed-capacity storage.
TEST(controllers_no_allocation, WeightedMetrics) {
  expect_no_allocation<controllers::Ssa>({{"metric", 1}, {"metric_w0", 3}});
  expect_no_allocation<controllers::Ssa>({{"metric", 2}, {"bounded", 1}});
  expect_no_allocation<controllers::Bfm>({{"metric", 2}});
  expect_no_allocation<controllers::Nullspace>({});
  expect_no_allocation<controllers::Nullspace>({{"base", 1}, {"bounded", 1}});
}

// The check is armed: an allocating Eigen operation is counted.
TEST(controllers_no_allocation, CheckDetectsAllocation) {
  eigen_failures = 0;
  Eigen::internal::set_is_malloc_allowed(false);
  Eigen::VectorXd v(100);
  Eigen::internal::set_is_malloc_allowed(true);
  v.setZero();
  EXPECT_GT(eigen_failures.load(), 0);
}

}  // namespace
}  // namespace bis::testing
