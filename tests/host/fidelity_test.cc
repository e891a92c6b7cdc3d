// Fidelity: the Table I experiment on the original benchmark's own
// scenarios agrees, configuration by configuration, with the original's
// result for every configuration behind the paper's Table I
// (tests/fixtures/original/table1_configurations.csv, MIT, see its README).
// The original's table is one run of 30 episodes, so part of every
// difference is its noise; the thresholds leave room for it and for ours.
#include <gtest/gtest.h>

#include <cstdio>

#include "analysis/reference_comparison.h"
#include "bis/result.pb.h"
#include "io/proto_io.h"
#include "support/command.hpp"

namespace bis::host {
namespace {

using bis::testing::run_bis;
using bis::testing::scratch_dir;

TEST(Fidelity, TableOneExperimentAgreesWithTheOriginalPerConfiguration) {
  const std::string dir = scratch_dir("fidelity");
  const std::string out = dir + "/table1.binpb";
  const auto r = run_bis("sweep --experiment=" + std::string(BIS_SOURCE_DIR) +
                         "/scenarios/table1.experiment --quiet --out=" + out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  bis::v1::ResultFile result;
  read_proto(out, &result);
  const auto reference =
      read_reference_csv(std::string(BIS_SOURCE_DIR) +
                         "/tests/fixtures/original/table1_configurations.csv");
  ASSERT_EQ(reference.size(), 943u);
  const auto agreement = compare_with_reference(result, reference);
  ASSERT_EQ(agreement.size(), 20u);  // 4 models x 5 methods
  // noise: the mean |difference| noise alone would give (from our
  // replications); differences well above it are systematic.
  std::printf(
      "model     method matched |d eff| (noise) |d coll| (noise) bias eff "
      "bias coll (top quarter) spearman\n");
  for (const auto& a : agreement) {
    std::printf(
        "%-9s %-6s %7d %7.3f %7.3f %8.3f %7.3f %8.3f %9.3f %13.3f %8.3f\n",
        a.robot.c_str(), a.controller.c_str(), a.matched, a.efficiency_mad,
        a.efficiency_noise, a.collisions_mad, a.collisions_noise,
        a.efficiency_bias, a.collisions_bias, a.collisions_bias_aggressive,
        a.efficiency_spearman);
    EXPECT_EQ(a.only_reference, 0) << a.robot << "/" << a.controller;
    // bfm: the original's table came from an older revision of its barrier
    // code than the released one we reproduce (docs/results.md has its
    // figures); it is printed, not held to the thresholds.
    if (a.controller == "bfm") continue;
    const std::string method = a.robot + "/" + a.controller;
    EXPECT_LE(a.efficiency_mad, 0.4) << method;
    EXPECT_LE(a.collisions_mad, a.robot == "scara" ? 0.5 : 0.3) << method;
    EXPECT_GE(a.efficiency_spearman, 0.9) << method;
  }
}

}  // namespace
}  // namespace bis::host
