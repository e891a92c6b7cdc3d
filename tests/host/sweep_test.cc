// Sweeps: the content does not depend on the thread count, and the bundled
// smoke experiment still gives the committed golden result.
#include <gtest/gtest.h>

#include <fstream>
#include <set>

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

// The other world-loop modes, pinned the same way: the interactive human,
// the original's data flow (true state, recorded velocity,
// finite-difference acceleration, look-ahead) with replications, and worlds
// of several humans (replayed and interactive) and obstacles (static and
// scripted).
TEST(Sweep, OtherModesMatchTheirGoldenResults) {
  const std::string dir = scratch_dir("sweep_golden_modes");
  for (const std::string name :
       {"modes_interactive", "modes_bis", "modes_crowd"}) {
    const std::string out = dir + "/" + name + ".binpb";
    const auto r = run_bis("sweep --experiment=" + std::string(BIS_SOURCE_DIR) +
                           "/tests/fixtures/experiments/" + name +
                           ".experiment --quiet --out=" + out);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const auto d =
        run_bis("diff --rtol=0 --atol=0 " + std::string(BIS_SOURCE_DIR) +
                "/results/golden/" + name + ".binpb " + out);
    EXPECT_EQ(d.exit_code, 0)
        << name
        << " no longer reproduces its golden result; if the change is "
           "intended, regenerate it (see README)\n"
        << d.output;
  }
}

// Three models, a few configurations, four replications on the smoke
// scenarios; `streams` is the noise_streams option.
std::string replicated_experiment(const std::string& dir,
                                  const std::string& streams) {
  const std::string path = dir + "/replicated_" + streams + ".experiment";
  std::ofstream out(path);
  out << "name: \"replicated\"\nreplications: 4\nscenarios: \""
      << BIS_SOURCE_DIR << "/scenarios/smoke\"\n"
      << "robots { plugin: \"ball3d\" }\nrobots { plugin: \"unicycle\" }\n"
      << "robots { plugin: \"arm4dof\" }\n"
      << "controllers { plugin: \"sss\" grid { name: \"gamma\" values: [1, "
         "5] } }\n"
      << "controllers { plugin: \"pfm\" robots: [\"ball3d\"] }\n"
      << "options { noise_streams: " << streams << " }\n";
  return path;
}

TEST(Sweep, ReplicatedSweepsAreBitIdenticalAcrossRunsJobsAndShards) {
  const std::string dir = scratch_dir("sweep_replicated");
  const std::string experiment = replicated_experiment(dir, "COMMON");
  for (const char* run : {"a", "b"}) {
    for (const char* jobs : {"1", "2"}) {
      const auto r = run_bis("sweep --experiment=" + experiment +
                             " --quiet --jobs=" + jobs + " --out=" + dir + "/" +
                             run + jobs + ".binpb");
      ASSERT_EQ(r.exit_code, 0) << r.output;
    }
  }
  for (int i = 0; i < 3; ++i) {
    const auto r =
        run_bis("sweep --experiment=" + experiment +
                " --quiet --shard=" + std::to_string(i) + "/3 --out=" + dir +
                "/part" + std::to_string(i) + ".binpb");
    ASSERT_EQ(r.exit_code, 0) << r.output;
  }
  const auto m =
      run_bis("merge " + dir + "/part2.binpb " + dir + "/part0.binpb " + dir +
              "/part1.binpb --out=" + dir + "/merged.binpb");
  ASSERT_EQ(m.exit_code, 0) << m.output;
  bis::v1::ResultFile a1;
  read_proto(dir + "/a1.binpb", &a1);
  const std::string reference =
      serialize_deterministic(deterministic_content(a1));
  for (const char* other : {"a2", "b1", "b2", "merged"}) {
    bis::v1::ResultFile r;
    read_proto(dir + "/" + other + ".binpb", &r);
    EXPECT_EQ(serialize_deterministic(deterministic_content(r)), reference)
        << other;
  }
  // ball3d: sss x 2 and pfm; unicycle, arm4dof: sss x 2 (pfm is ball3d's).
  ASSERT_EQ(a1.configurations_size(), 7);
  EXPECT_EQ(a1.replications(), 4u);
  EXPECT_EQ(a1.episodes_size(), 7 * 4 * 4);
  // Ordered by configuration, scenario, replication.
  for (int i = 0; i < a1.episodes_size(); ++i) {
    const auto& e = a1.episodes(i);
    EXPECT_EQ(e.configuration(), static_cast<uint32_t>(i / 16));
    EXPECT_EQ(e.scenario(), a1.scenarios((i / 4) % 4));
    EXPECT_EQ(e.replication(), static_cast<uint32_t>(i % 4));
  }
  for (const auto& g : a1.aggregates()) EXPECT_EQ(g.episodes(), 16u);
}

// Common random numbers: every configuration sees the noise of (scenario,
// replication), and replications differ; per-configuration streams differ
// between configurations. Two copies of one controller under different
// labels are the sharpest check: with common noise they are the same
// episodes, bit for bit; with their own streams they are not.
TEST(Sweep, NoiseStreamsAreCommonAcrossConfigurationsUnlessAskedOtherwise) {
  const std::string dir = scratch_dir("sweep_streams");
  for (const std::string streams : {"COMMON", "PER_CONFIGURATION"}) {
    const std::string path = dir + "/" + streams + ".experiment";
    {
      std::ofstream out(path);
      out << "name: \"twins\"\nreplications: 3\nscenarios: \"" << BIS_SOURCE_DIR
          << "/scenarios/smoke\"\n"
          << "robots { plugin: \"ball3d\" }\n"
          << "controllers { plugin: \"ssa\" label: \"ssa_a\" }\n"
          << "controllers { plugin: \"ssa\" label: \"ssa_b\" }\n"
          << "options { noise_streams: " << streams << " }\n";
    }
    const std::string out = dir + "/" + streams + ".binpb";
    const auto r =
        run_bis("sweep --experiment=" + path + " --quiet --out=" + out);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    bis::v1::ResultFile result;
    read_proto(out, &result);
    ASSERT_EQ(result.episodes_size(), 2 * 4 * 3);
    const bool common = streams == "COMMON";
    int same_metrics = 0;
    for (int k = 0; k < 12; ++k) {
      const auto& a = result.episodes(k);
      const auto& b = result.episodes(12 + k);
      EXPECT_EQ(a.seed() == b.seed(), common) << streams << " episode " << k;
      same_metrics += serialize_deterministic(a.metrics()) ==
                      serialize_deterministic(b.metrics());
    }
    EXPECT_EQ(same_metrics, common ? 12 : 0) << streams;
    std::set<uint64_t> seeds;
    for (int k = 0; k < 12; ++k) seeds.insert(result.episodes(k).seed());
    EXPECT_EQ(seeds.size(), 12u) << streams;
  }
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
