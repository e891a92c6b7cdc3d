// Sweeps across processes: three shards merged, and (in a build with
// BIS_WITH_MPI) mpirun on localhost, each equal at zero tolerance to one
// process's result.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>

#include "bis/result.pb.h"
#include "io/proto_io.h"
#include "results/provenance.h"
#include "results/result_format.h"
#include "support/command.hpp"

namespace bis::host {
namespace {

using bis::testing::run_bis;
using bis::testing::run_command;
using bis::testing::scratch_dir;

const std::string kSmokeExperiment =
    std::string(BIS_SOURCE_DIR) + "/scenarios/smoke.experiment";

// The smoke experiment in one process, as the reference.
std::string single_process_result(const std::string& dir) {
  const std::string out = dir + "/single.binpb";
  const auto r = run_bis("sweep --experiment=" + kSmokeExperiment +
                         " --quiet --jobs=2 --out=" + out);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return out;
}

// Read as every command reads a result (a golden of an older format is
// brought to the current one), so that only the content is compared.
std::string content_of(const std::string& path) {
  bis::v1::ResultFile r;
  read_result(path, &r);
  return serialize_deterministic(deterministic_content(r));
}

// `out` equals the single-process result at zero tolerance, by `bis diff`
// and byte for byte in its deterministic content.
void expect_same_result(const std::string& single, const std::string& out) {
  const auto d = run_bis("diff --rtol=0 --atol=0 " + single + " " + out);
  EXPECT_EQ(d.exit_code, 0) << d.output;
  EXPECT_EQ(content_of(single), content_of(out));
}

// Runs shard i of n of the smoke experiment into dir/shard<i>of<n>.binpb.
std::string run_shard(const std::string& dir, int i, int n) {
  const std::string out =
      dir + "/shard" + std::to_string(i) + "of" + std::to_string(n) + ".binpb";
  const auto r = run_bis("sweep --experiment=" + kSmokeExperiment +
                         " --quiet --jobs=1 --shard=" + std::to_string(i) +
                         "/" + std::to_string(n) + " --out=" + out);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return out;
}

TEST(Shards, ThreeShardsMergeIntoTheSingleProcessResult) {
  const std::string dir = scratch_dir("shards_merge");
  const std::string single = single_process_result(dir);
  std::vector<std::string> shards;
  for (int i = 0; i < 3; ++i) shards.push_back(run_shard(dir, i, 3));

  // Each shard holds every third episode, and is not the whole result.
  size_t episodes = 0;
  for (int i = 0; i < 3; ++i) {
    bis::v1::ResultFile part;
    read_proto(shards[i], &part);
    EXPECT_EQ(part.shard().index(), static_cast<uint32_t>(i));
    EXPECT_EQ(part.shard().count(), 3u);
    EXPECT_EQ(part.shard().total_episodes(), 220u);
    EXPECT_EQ(part.aggregates_size(), 0);
    ASSERT_EQ(part.shard().episode_index_size(), part.episodes_size());
    for (uint64_t k : part.shard().episode_index()) EXPECT_EQ(k % 3, i);
    episodes += part.episodes_size();
  }
  EXPECT_EQ(episodes, 220u);
  EXPECT_EQ(run_bis("diff " + single + " " + shards[0]).exit_code, 1);

  // Given in any order, the shards join into the single process's file.
  const std::string merged = dir + "/merged.binpb";
  const auto m = run_bis("merge " + shards[2] + " " + shards[0] + " " +
                         shards[1] + " --out=" + merged);
  ASSERT_EQ(m.exit_code, 0) << m.output;
  expect_same_result(single, merged);
  bis::v1::ResultFile result;
  read_proto(merged, &result);
  EXPECT_FALSE(result.has_shard());
  EXPECT_EQ(result.provenance().jobs(), 3u);  // one per shard
}

TEST(Shards, MergeRefusesShardsThatDoNotMakeOneSweep) {
  const std::string dir = scratch_dir("shards_refused");
  const std::string s0 = run_shard(dir, 0, 3);
  const std::string s1 = run_shard(dir, 1, 3);
  const std::string other = run_shard(dir, 1, 2);
  const std::string single = single_process_result(dir);
  const std::string out = dir + "/merged.binpb";
  // A hand-edited shard claiming a part beyond its count.
  const std::string beyond = dir + "/beyond.binpb";
  {
    bis::v1::ResultFile r;
    read_proto(s1, &r);
    r.mutable_shard()->set_index(5);
    write_proto(beyond, r, false);
  }
  struct Case {
    std::string inputs;
    std::string message;
  };
  const std::vector<Case> cases = {
      {s0 + " " + s1,
       "bis merge: merge: shard.index: shard 2/3 is missing (expected all 3 "
       "shards of the sweep)"},
      {s0 + " " + s1 + " " + s0,
       "bis merge: " + s0 + ": shard.index: shard 0/3 is also " + s0},
      {s0 + " " + other, "bis merge: " + other +
                             ": shard.count: expected 3 (as in " + s0 +
                             "), got 2"},
      {s0 + " " + beyond,
       "bis merge: " + beyond +
           ": shard.index: expected a number below shard.count 3, got 5"},
      {s0 + " " + single,
       "bis merge: " + single +
           ": shard: expected a partial result of bis sweep --shard i/N, "
           "found a complete result"},
  };
  for (const auto& c : cases) {
    const auto r = run_bis("merge " + c.inputs + " --out=" + out);
    EXPECT_EQ(r.exit_code, 2) << c.inputs;
    EXPECT_EQ(r.output, c.message + "\n");
    EXPECT_FALSE(std::filesystem::exists(out));
  }
}

TEST(Shards, MergeDoesNotReplaceAnExistingFile) {
  const std::string dir = scratch_dir("shards_exists");
  const std::string s0 = run_shard(dir, 0, 1);
  const std::string out = dir + "/merged.binpb";
  run_command("echo keep > " + out);
  const auto r = run_bis("merge " + s0 + " --out=" + out);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.output, "bis merge: " + out +
                          ": already exists (pass --force to replace it)\n");
  EXPECT_EQ(run_command("cat " + out).output, "keep\n");
  EXPECT_EQ(run_bis("merge " + s0 + " --force --out=" + out).exit_code, 0);
  EXPECT_EQ(content_of(out), content_of(single_process_result(dir)));
}

TEST(Shards, AMalformedShardSpecIsRefused) {
  const std::string dir = scratch_dir("shards_spec");
  for (const char* spec : {"3/3", "1", "-1/3", "0/0", "a/b", "1/3x"}) {
    const auto r =
        run_bis("sweep --experiment=" + kSmokeExperiment +
                " --quiet --shard=" + spec + " --out=" + dir + "/x.binpb");
    EXPECT_EQ(r.exit_code, 2) << spec;
    EXPECT_EQ(r.output, std::string("bis sweep: --shard: expected i/N with 0 "
                                    "<= i < N (such as 0/4), got '") +
                            spec + "'\n");
  }
  EXPECT_TRUE(std::filesystem::is_empty(dir));
}

#ifdef BIS_MPIEXEC
using bis::testing::mpirun;

TEST(Mpi, RanksOnLocalhostGiveTheSingleProcessResult) {
  const std::string dir = scratch_dir("mpi_sweep");
  const std::string single = single_process_result(dir);
  for (int ranks : {2, 3}) {
    const std::string out = dir + "/mpi" + std::to_string(ranks) + ".binpb";
    const auto r = mpirun(ranks, "sweep --experiment=" + kSmokeExperiment +
                                     " --quiet --jobs=1 --out=" + out);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    expect_same_result(single, out);
    bis::v1::ResultFile result;
    read_proto(out, &result);
    EXPECT_EQ(result.provenance().jobs(), static_cast<uint32_t>(ranks));
    EXPECT_FALSE(std::filesystem::exists(out + ".journal"));
  }
}

// Replications travel through the ranks too: two ranks give the committed
// golden result of a replicated experiment, at zero tolerance.
TEST(Mpi, ReplicatedSweepGivesItsGoldenResult) {
  const std::string dir = scratch_dir("mpi_replicated");
  const std::string out = dir + "/modes_bis.binpb";
  const auto r = mpirun(2, "sweep --experiment=" + std::string(BIS_SOURCE_DIR) +
                               "/tests/fixtures/experiments/"
                               "modes_bis.experiment --quiet --jobs=1 --out=" +
                               out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  expect_same_result(
      std::string(BIS_SOURCE_DIR) + "/results/golden/modes_bis.binpb", out);
}

TEST(Mpi, AFaultyPluginFailsOnlyItsOwnEpisodesAcrossRanks) {
  const std::string dir = scratch_dir("mpi_faults");
  const std::string experiment = dir + "/faults.experiment";
  {
    std::ofstream out(experiment);
    out << "name: \"faults\"\nscenarios: \"" << BIS_SOURCE_DIR
        << "/scenarios/smoke\"\nrobots { plugin: \"ball2d\" }\n"
        << "controllers { plugin: \"ssa\" }\n"
        << "controllers { plugin: \"fault_segfault\" }\n"
        << "controllers { plugin: \"fault_nan\" }\n";
  }
  const std::string plugins = "--plugins=" + std::string(BIS_FIXTURE_DIR) +
                              "/fixture_fault_segfault.so," + BIS_FIXTURE_DIR +
                              "/fixture_fault_nan.so";
  const std::string args = "sweep --experiment=" + experiment + " " + plugins +
                           " --quiet --jobs=1 --out=" + dir;
  const auto one = run_bis(args + "/one.binpb");
  ASSERT_EQ(one.exit_code, 0) << one.output;
  const auto two = mpirun(2, args + "/two.binpb");
  ASSERT_EQ(two.exit_code, 0) << two.output;
  expect_same_result(dir + "/one.binpb", dir + "/two.binpb");
  bis::v1::ResultFile result;
  read_proto(dir + "/two.binpb", &result);
  std::map<std::string, int> statuses;
  for (const auto& e : result.episodes()) {
    const std::string status = bis::v1::Episode::Status_Name(e.status());
    ++statuses[status == "CRASHED" ? status + " " + e.reason() : status];
  }
  EXPECT_EQ(statuses["OK"], 4);
  EXPECT_EQ(statuses["FAILED"], 4);
  EXPECT_EQ(statuses["CRASHED killed by signal 11 (SIGSEGV)"], 4);
  EXPECT_EQ(result.episodes_size(), 12);
}

TEST(Mpi, AnInputErrorStopsEveryRankWithExitCode2) {
  const std::string dir = scratch_dir("mpi_error");
  const std::string missing = dir + "/missing.experiment";
  const auto r = mpirun(2, "sweep --experiment=" + missing +
                               " --quiet --out=" + dir + "/x.binpb");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("bis sweep (rank 0): " + missing), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("bis sweep (rank 1): " + missing), std::string::npos)
      << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir + "/x.binpb"));
}

TEST(Mpi, ShardsAndRanksDoNotMix) {
  const std::string dir = scratch_dir("mpi_shard");
  const auto r =
      mpirun(2, "sweep --experiment=" + kSmokeExperiment +
                    " --shard=0/2 --quiet --out=" + dir + "/x.binpb");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--shard splits a sweep for separate jobs"),
            std::string::npos)
      << r.output;
}
#endif

}  // namespace
}  // namespace bis::host
