// A result is what it claims to be: a worker that finds a swapped plugin
// library refuses its episodes and says which hash changed (the provenance
// keeps the one that was loaded), replay finds the scenario file a result ran
// on by its content hash and refuses a same-named other one, and a
// contender's result run on other scenario files is not joined to a track.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "bis/result.pb.h"
#include "io/input_manifest.h"
#include "io/proto_io.h"
#include "loader/content_hash.h"
#include "support/command.hpp"

namespace bis::host {
namespace {

using bis::testing::run_bis;
using bis::testing::run_command;
using bis::testing::scratch_dir;
namespace fs = std::filesystem;

const std::string kSource = BIS_SOURCE_DIR;

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Replaces `path` by a new file (a new inode, as an install or a rebuild
// does) holding `bytes`.
void replace_file(const std::string& path, const std::string& bytes) {
  const std::string tmp = path + ".new";
  {
    std::ofstream out(tmp, std::ios::binary);
    out << bytes;
  }
  fs::permissions(tmp, fs::perms::owner_all | fs::perms::group_read |
                           fs::perms::others_read);
  fs::rename(tmp, path);
}

TEST(Identity, AWorkerRefusesALibrarySwappedSinceTheSweepLoadedIt) {
  const std::string dir = scratch_dir("identity_swap");
  const std::string lib = dir + "/loop.so";
  const std::string original =
      read_file(std::string(BIS_FIXTURE_DIR) + "/fixture_fault_loop.so");
  replace_file(lib, original);
  const std::string loaded_hash = content_hash(lib);
  {
    std::ofstream e(dir + "/swap.experiment");
    e << "name: \"swap\"\nscenarios: \"" << kSource
      << "/scenarios/smoke/scenario_000.txtpb\"\n"
      << "robots { plugin: \"ball2d\" }\n"
      << "controllers { plugin: \"fault_loop\" }\n"
      << "controllers { plugin: \"ssa\" }\n";
  }
  // One worker: it hangs in the first episode until the time limit kills
  // it; meanwhile the library is swapped, and the replacement worker loads
  // the new file.
  const std::string out = dir + "/swap.binpb";
  const std::string command = std::string(BIS_BINARY) +
                              " sweep --quiet --jobs=1 --episode_timeout=2s "
                              "--experiment=" +
                              dir + "/swap.experiment --plugins=" + lib +
                              " --out=" + out + " > " + dir + "/log 2>&1";
  std::thread sweep([&] { std::system(command.c_str()); });
  // The worker is running once a process names the library in its
  // arguments besides the host (the host started it after loading). The
  // bracket keeps pgrep's own shell, whose arguments hold the pattern, from
  // matching.
  bool running = false;
  for (int i = 0; i < 400 && !running; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(25));
    running = run_command("pgrep -f '[_]_episode_worker --plugins=" + lib + "'")
                  .exit_code == 0;
  }
  // A byte appended keeps the library loadable with the same plugins.
  replace_file(lib, original + std::string(1, '\0'));
  const std::string swapped_hash = content_hash(lib);
  sweep.join();
  ASSERT_TRUE(running) << read_file(dir + "/log");
  bis::v1::ResultFile result;
  read_proto(out, &result);
  // The provenance records the library the sweep loaded.
  bool recorded = false;
  for (const auto& p : result.provenance().plugins())
    if (p.name() == "fault_loop") recorded = p.content_hash() == loaded_hash;
  EXPECT_TRUE(recorded);
  ASSERT_EQ(result.episodes_size(), 2);
  // The ssa episode ran in the replacement worker: refused, naming both.
  const auto& ssa = result.episodes(1);
  EXPECT_EQ(ssa.status(), bis::v1::Episode::FAILED);
  EXPECT_EQ(ssa.reason(),
            "not run: this worker loaded other code than the sweep's "
            "provenance records (controller 'fault_loop' library " +
                lib + ": " + loaded_hash + ", now " + swapped_hash + ")");
  EXPECT_NE(read_file(dir + "/log").find("bis sweep: the first, "),
            std::string::npos)
      << read_file(dir + "/log");
}

// A scenario file's bytes with another seed: the same name, another world
// (other noise draws).
std::string reseeded_copy(const std::string& from, const std::string& to) {
  std::string text = read_file(from);
  const size_t at = text.find("\nseed: ");
  EXPECT_NE(at, std::string::npos) << from;
  const size_t end = text.find('\n', at + 1);
  text.replace(at, end - at, "\nseed: 12345");
  std::ofstream(to) << text;
  return to;
}

TEST(Identity, ReplayRunsTheScenarioFileTheResultRanOnAndNoOther) {
  const std::string dir = scratch_dir("identity_replay");
  // The arms set's scenario_000 (20 s) shares its name with the paper's
  // (30 s): found by content, not by name in a default folder.
  auto r = run_bis("run --scenario=" + kSource +
                   "/scenarios/arms/scenario_000.binpb --robot=arm4dof "
                   "--controller=ssa --param d_min=0.2 --out=" +
                   dir + "/arms.binpb");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = run_bis("replay " + dir + "/arms.binpb --episode=0 --out=" + dir +
              "/arms.html");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("(400 frames)"), std::string::npos) << r.output;

  // A same-named scenario of other content, in another folder.
  fs::create_directories(dir + "/mine");
  reseeded_copy(kSource + "/scenarios/smoke/scenario_000.txtpb",
                dir + "/mine/scenario_000.txtpb");
  r = run_bis("run --scenario=" + dir +
              "/mine/scenario_000.txtpb --robot=ball3d --controller=ssa "
              "--out=" +
              dir + "/mine.binpb");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  bis::v1::ResultFile mine;
  read_proto(dir + "/mine.binpb", &mine);
  const std::string hash = content_hash(dir + "/mine/scenario_000.txtpb");
  EXPECT_EQ(*find_input(stored_manifest(mine.provenance()),
                        "scenario 'scenario_000'"),
            hash);
  // Not in the bundled sets: refused, naming the same-named bundled files'
  // difference; nothing written.
  r = run_bis("replay " + dir + "/mine.binpb --episode=0 --out=" + dir +
              "/mine.html");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_EQ(r.output.find("bis replay: scenario 'scenario_000' (" + hash +
                          "): no file with the content it was run on in the "
                          "bundled sets ("),
            0u)
      << r.output;
  EXPECT_NE(r.output.find("has its name but other content"), std::string::npos)
      << r.output;
  EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1);
  EXPECT_FALSE(fs::exists(dir + "/mine.html"));
  // bis report re-simulates its trajectory figures the same way.
  r = run_bis("report " + dir + "/mine.binpb --out=" + dir + "/report");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_EQ(r.output.find("bis report: scenario 'scenario_000' (" + hash +
                          "): no file with the content it was run on"),
            0u)
      << r.output;
  EXPECT_FALSE(fs::exists(dir + "/report/report.html"));
  r = run_bis("report " + dir + "/mine.binpb --scenarios=" + dir +
              "/mine --out=" + dir + "/report");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  // Given the folder holding it, it replays.
  r = run_bis("replay " + dir + "/mine.binpb --episode=0 --scenarios=" + dir +
              "/mine --out=" + dir + "/mine.html");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  // And a folder with only the other one is refused.
  r = run_bis("replay " + dir + "/mine.binpb --episode=0 --scenarios=" +
              kSource + "/scenarios/smoke --out=" + dir + "/other.html");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(kSource + "/scenarios/smoke/scenario_000.txtpb has "
                                    "its name but other content"),
            std::string::npos)
      << r.output;
}

TEST(Identity, AContenderResultRunOnOtherScenarioFilesIsNotJoined) {
  const std::string dir = scratch_dir("identity_contender");
  // Two copies of the smoke set, one with scenario_000 reseeded.
  fs::copy(kSource + "/scenarios/smoke", dir + "/smoke");
  fs::copy(kSource + "/scenarios/smoke", dir + "/world");
  reseeded_copy(kSource + "/scenarios/smoke/scenario_000.txtpb",
                dir + "/world/scenario_000.txtpb");
  auto experiment = [&](const std::string& name, const std::string& scenarios,
                        const std::string& controller) {
    const std::string path = dir + "/" + name + ".experiment";
    std::ofstream(path) << "name: \"" << name << "\"\nscenarios: \""
                        << scenarios << "\"\nrobots { plugin: \"ball3d\" }\n"
                        << "controllers { plugin: \"" << controller << "\" }\n";
    return path;
  };
  const std::string track = experiment("track", dir + "/smoke", "ssa");
  auto r = run_bis("sweep --quiet --experiment=" +
                   experiment("same", dir + "/smoke", "pfm") + " --out=" + dir +
                   "/same.binpb");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = run_bis("sweep --quiet --experiment=" +
              experiment("moved", dir + "/world", "pfm") + " --out=" + dir +
              "/moved.binpb");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string board = "leaderboard --experiment=" + track +
                            " --results=" + dir +
                            "/out --report=none --resamples=50 --splits=10 ";
  r = run_bis(board + "--contender_results=" + dir + "/same.binpb");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  r = run_bis(board + "--contender_results=" + dir + "/moved.binpb");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(
      r.output.find(dir +
                    "/moved.binpb: provenance.inputs: scenario "
                    "'scenario_000': " +
                    content_hash(dir + "/smoke/scenario_000.txtpb") + ", now " +
                    content_hash(dir + "/world/scenario_000.txtpb")),
      std::string::npos)
      << r.output;
}

}  // namespace
}  // namespace bis::host
