// End-to-end: the `bis` binary run the way a user runs it.
#include <gtest/gtest.h>

#include <fstream>

#include "bis/result.pb.h"
#include "bis/scenario.pb.h"
#include "io/proto_io.h"
#include "results/provenance.h"
#include "results/result_format.h"
#include "support/command.hpp"

namespace bis::host {
namespace {

using bis::testing::run_bis;
using bis::testing::scratch_dir;

const std::string kSmoke = std::string(BIS_SOURCE_DIR) + "/scenarios/smoke";
const std::string kPaper = std::string(BIS_SOURCE_DIR) + "/scenarios/paper";

std::string fixture(const std::string& name) {
  return std::string(BIS_FIXTURE_DIR) + "/fixture_" + name + ".so";
}

// The last line of the output (the error line of a failed command).
std::string last_line(const std::string& out) {
  std::string s = out;
  while (!s.empty() && s.back() == '\n') s.pop_back();
  const auto nl = s.rfind('\n');
  return nl == std::string::npos ? s : s.substr(nl + 1);
}

TEST(Cli, PluginsJsonListsEveryBundledPluginWithParameters) {
  const auto r = run_bis("plugins --format=json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* name :
       {"ball2d", "ball3d", "unicycle", "scara", "arm4dof", "none", "pfm",
        "sma", "ssa", "bfm", "sss", "unified", "heuristic_human"}) {
    EXPECT_NE(r.output.find(std::string("\"name\": \"") + name + "\""),
              std::string::npos)
        << name;
  }
  for (const char* param : {"\"d_min\"", "\"eta\"", "\"c1\"", "\"c2\"",
                            "\"gamma\"", "\"default\"", "\"min\"", "\"max\""})
    EXPECT_NE(r.output.find(param), std::string::npos) << param;
}

TEST(Cli, HelpPerSubcommand) {
  const auto r = run_bis("run --help");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.output.find("--controller"), std::string::npos);
  EXPECT_NE(r.output.find("--trace"), std::string::npos);
  EXPECT_EQ(r.output.find("--count"), std::string::npos);  // generate's
}

// The three versions a user reports, from the sources they come from.
TEST(Cli, VersionPrintsPackageAbiAndResultFormat) {
  const auto r = run_bis("--version");
  EXPECT_EQ(r.exit_code, 0);
  const std::string abi =
      std::to_string(BIS_ABI_MAJOR) + "." + std::to_string(BIS_ABI_MINOR);
  const std::string format = std::to_string(host::kResultFormatVersion);
  EXPECT_EQ(r.output.rfind("bis " + host::platform_version() + " (commit ", 0),
            0u)
      << r.output;
  EXPECT_NE(r.output.find("\nplugin ABI " + abi +
                          " (loads plugins built for "
                          "ABI " +
                          std::to_string(BIS_ABI_MAJOR) + ".x)\n"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("\nresult format " + format + " (reads formats " +
                          std::to_string(host::kOldestResultFormatVersion) +
                          " to " + format + ")\n"),
            std::string::npos)
      << r.output;
  // The package version is CMake's project version.
  std::ifstream cmake(std::string(BIS_SOURCE_DIR) + "/CMakeLists.txt");
  std::string text((std::istreambuf_iterator<char>(cmake)), {});
  EXPECT_NE(text.find("project(bis VERSION " + host::platform_version() + " "),
            std::string::npos);
}

TEST(Cli, UnknownFlagAndCommand) {
  auto r = run_bis("run --controler=ssa");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(last_line(r.output),
            "bis run: unknown flag --controler (did you mean --controller?); "
            "see bis run --help");
  r = run_bis("rn");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(last_line(r.output), "bis: unknown command 'rn' (see bis --help)");
}

// A file that exists but is not a regular file is read, not called
// missing: /dev/null is an empty experiment.
TEST(Cli, DevNullIsReadAsAnEmptyExperiment) {
  const std::string out = std::string(BIS_TEST_SCRATCH) + "/devnull.binpb";
  const auto r = run_bis("sweep --experiment=/dev/null --out=" + out);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.output,
            "bis sweep: /dev/null: robots: expected at least one robot "
            "model\n");
  const auto folder =
      run_bis("sweep --experiment=" + std::string(BIS_SOURCE_DIR) +
              "/scenarios --out=" + out);
  EXPECT_EQ(folder.exit_code, 2);
  EXPECT_EQ(folder.output, "bis sweep: " + std::string(BIS_SOURCE_DIR) +
                               "/scenarios: is a folder, expected a file\n");
}

TEST(Cli, RunTwiceGivesIdenticalContent) {
  const std::string dir = scratch_dir("cli_run_twice");
  for (const char* name : {"a", "b"}) {
    const auto r = run_bis("run --scenario=" + kSmoke +
                           " --robot=scara --controller=ssa --param eta=4"
                           " --trace --jobs=2 --out=" +
                           dir + "/" + name + ".binpb");
    ASSERT_EQ(r.exit_code, 0) << r.output;
  }
  bis::v1::ResultFile a, b;
  read_proto(dir + "/a.binpb", &a);
  read_proto(dir + "/b.binpb", &b);
  ASSERT_GT(a.episodes_size(), 0);
  EXPECT_TRUE(a.episodes(0).has_trace());
  EXPECT_EQ(a.episodes(0).trace().alpha_size(),
            static_cast<int>(a.episodes(0).trace().frame_count()));
  EXPECT_EQ(serialize_deterministic(deterministic_content(a)),
            serialize_deterministic(deterministic_content(b)));
  EXPECT_EQ(a.configurations(0).id(), "scara/ssa{eta=4}");
}

TEST(Cli, RunRefusesToOverwriteWithoutForce) {
  const std::string dir = scratch_dir("cli_overwrite");
  const std::string out = dir + "/r.binpb";
  ASSERT_EQ(run_bis("run --scenario=" + kSmoke + " --out=" + out).exit_code, 0);
  const auto r = run_bis("run --scenario=" + kSmoke + " --out=" + out);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(
      last_line(r.output),
      "bis run: " + out + ": already exists (pass --force to replace it)");
}

TEST(Cli, BadParameterIsRejectedBeforeRunning) {
  const std::string dir = scratch_dir("cli_bad_param");
  const auto r =
      run_bis("run --scenario=" + kSmoke +
              " --controller=ssa --param etta=2 --out=" + dir + "/r.binpb");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(last_line(r.output),
            "bis run: --param: controller 'ssa' has no parameter 'etta'; did "
            "you mean 'eta'?");
  EXPECT_FALSE(std::ifstream(dir + "/r.binpb").good());
}

TEST(Cli, ThirdPartyPluginRunsAndBrokenOnesAreNamed) {
  const std::string dir = scratch_dir("cli_plugins");
  auto r = run_bis(
      "run --scenario=" + kSmoke + " --plugins=" + fixture("valid") +
      " --controller=fixture_valid --param gain=2 --out=" + dir + "/r.binpb");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  r = run_bis("plugins --plugins=" + fixture("wrong_abi"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(last_line(r.output),
            "bis plugins: " + fixture("wrong_abi") +
                ": built for plugin ABI 2.3, this host speaks ABI " +
                std::to_string(BIS_ABI_MAJOR) + "." +
                std::to_string(BIS_ABI_MINOR));
  r = run_bis("run --scenario=" + kSmoke + " --plugins=" + fixture("valid") +
              " --controller=fixture_valid --param gain=11 --out=" + dir +
              "/s.binpb");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(last_line(r.output),
            "bis run: --param: parameter 'gain' of controller "
            "'fixture_valid': expected a value in [0, 10], got 11");
}

TEST(Cli, GenerateWritesAValidSetAndRefusesToReplaceIt) {
  const std::string dir = scratch_dir("cli_generate");
  auto r = run_bis(
      "generate --count=2 --seconds=2 --fps=20 --seed=5 --out=" + dir + "/set");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  bis::v1::Scenario s;
  read_proto(dir + "/set/scenario_001.binpb", &s);
  EXPECT_EQ(s.frame_count(), 40u);
  EXPECT_EQ(s.agents(1).recorded_size(), 40);
  EXPECT_EQ(s.agents(0).goals_size(), 100);
  for (const auto& g : s.agents(0).goals()) {
    EXPECT_LE(std::abs(g.position().x()), 2.5);
    EXPECT_GE(g.position().z(), 2.5);
    EXPECT_LE(g.position().z(), 5.0);
  }
  r = run_bis("generate --count=2 --seconds=2 --fps=20 --seed=5 --out=" + dir +
              "/set");
  EXPECT_EQ(r.exit_code, 2);
  // Generation is a function of the seed: the same set again.
  const std::string dir2 = scratch_dir("cli_generate2");
  ASSERT_EQ(
      run_bis("generate --count=2 --seconds=2 --fps=20 --seed=5 --out=" + dir2)
          .exit_code,
      0);
  bis::v1::Scenario s2;
  read_proto(dir2 + "/scenario_001.binpb", &s2);
  EXPECT_EQ(serialize_deterministic(s), serialize_deterministic(s2));
}

TEST(Cli, GenerateCrowdsAndRejectsBadEntityCounts) {
  const std::string dir = scratch_dir("cli_generate_crowd");
  auto r = run_bis(
      "generate --count=1 --seconds=1 --humans=2 --obstacles=1 --out=" + dir);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  bis::v1::Scenario s;
  read_proto(dir + "/scenario_000.binpb", &s);
  ASSERT_EQ(s.agents_size(), 3);
  EXPECT_EQ(s.agents(1).id(), "human_0");
  EXPECT_EQ(s.agents(2).id(), "human_1");
  EXPECT_EQ(s.agents(2).recorded_size(), 20);
  ASSERT_EQ(s.obstacles_size(), 1);
  EXPECT_TRUE(s.obstacles(0).shape().has_capsule());
  r = run_bis("generate --humans=0 --out=" + dir + "/none");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(last_line(r.output),
            "bis generate: --humans, --obstacles: expected at least one human "
            "or obstacle, got --humans=0 --obstacles=0");
  r = run_bis("generate --humans=20 --obstacles=13 --out=" + dir + "/many");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(last_line(r.output),
            "bis generate: --humans, --obstacles: expected at most 32 humans "
            "and obstacles together (the QP's constraint capacity), got 20 + "
            "13");
  r = run_bis("generate --obstacles=-1 --out=" + dir + "/negative");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(last_line(r.output),
            "bis generate: --obstacles: expected a number >= 0, got -1");
}

// The benchmark is neither trivially safe nor stuck: without a safe
// controller every model collides with the human somewhere in the paper's
// set, and reaches goals.
TEST(Benchmark, PassThroughCollidesAndReachesGoalsOnEveryModel) {
  const std::string dir = scratch_dir("benchmark_none");
  for (const char* robot :
       {"ball2d", "ball3d", "unicycle", "scara", "arm4dof"}) {
    const std::string out = dir + "/" + robot + ".binpb";
    const auto r = run_bis("run --scenario=" + kPaper + " --robot=" + robot +
                           " --controller=none --jobs=2 --out=" + out);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    bis::v1::ResultFile res;
    read_proto(out, &res);
    ASSERT_EQ(res.aggregates_size(), 1);
    EXPECT_EQ(res.aggregates(0).episodes(), 40u) << robot;
    EXPECT_GT(res.aggregates(0).mean().collisions(), 0.0) << robot;
    EXPECT_GT(res.aggregates(0).mean().efficiency(), 1.0) << robot;
  }
}

}  // namespace
}  // namespace bis::host
