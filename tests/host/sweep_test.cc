// Sweeps: the content does not depend on the thread count, and the bundled
// smoke experiment still gives the committed golden result.
#include <gtest/gtest.h>

#include "bis/result.pb.h"
#include "io/proto_io.h"
#include "results/provenance.h"
#include "support/command.hpp"

namespace bis::host {
namespace {

using bis::testing::run_bis;
using bis::testing::scratch_dir;

const std::string kSmokeExperiment =
    std::string(BIS_SOURCE_DIR) + "/scenarios/smoke.experiment";
const std::string kGolden =
    std::string(BIS_SOURCE_DIR) + "/results/golden/smoke.binpb";

TEST(Sweep, ContentIsBitIdenticalForOneAndTwoJobs) {
  const std::string dir = scratch_dir("sweep_jobs");
  for (const char* jobs : {"1", "2"}) {
    const auto r = run_bis("sweep --experiment=" + kSmokeExperiment +
                           " --quiet --jobs=" + jobs + " --out=" + dir +
                           "/jobs" + jobs + ".binpb");
    ASSERT_EQ(r.exit_code, 0) << r.output;
  }
  bis::v1::ResultFile one, two;
  read_proto(dir + "/jobs1.binpb", &one);
  read_proto(dir + "/jobs2.binpb", &two);
  EXPECT_EQ(one.provenance().jobs(), 1u);
  EXPECT_EQ(two.provenance().jobs(), 2u);
  EXPECT_EQ(one.configurations_size(), 55);
  EXPECT_EQ(one.episodes_size(), 55 * 4);
  EXPECT_EQ(serialize_deterministic(deterministic_content(one)),
            serialize_deterministic(deterministic_content(two)));
  const auto d =
      run_bis("diff " + dir + "/jobs1.binpb " + dir + "/jobs2.binpb");
  EXPECT_EQ(d.exit_code, 0) << d.output;
}

TEST(Sweep, SmokeExperimentMatchesTheGoldenResult) {
  const std::string dir = scratch_dir("sweep_golden");
  const auto r = run_bis("sweep --experiment=" + kSmokeExperiment +
                         " --quiet --out=" + dir + "/smoke.binpb");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto d = run_bis("diff " + kGolden + " " + dir + "/smoke.binpb");
  EXPECT_EQ(d.exit_code, 0)
      << "the smoke experiment no longer reproduces results/golden; if the "
         "change is intended, regenerate it (see README)\n"
      << d.output;
}

TEST(Sweep, EveryEpisodeOfTheSmokeExperimentRuns) {
  bis::v1::ResultFile golden;
  read_proto(kGolden, &golden);
  for (const auto& e : golden.episodes())
    EXPECT_EQ(e.status(), bis::v1::Episode::OK) << e.reason();
  for (const auto& a : golden.aggregates()) EXPECT_EQ(a.failed(), 0u);
}

}  // namespace
}  // namespace bis::host
