// What bis writes and reads cannot be turned against the user: a link
// planted at a temporary's or a journal's name is never written through,
// files bis did not write are not replaced without --force, a result cut
// short (even exactly between two records) is refused, and no input is read
// without bound.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "io/proto_io.h"
#include "support/command.hpp"
#include "support/text.hpp"

namespace bis::host {
namespace {

using bis::testing::read_file;
using bis::testing::run_bis;
using bis::testing::run_command;
using bis::testing::scratch_dir;
namespace fs = std::filesystem;

const std::string kBis = BIS_BINARY;

void write(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

// One model, one method of two points on the four smoke scenarios.
std::string tiny_experiment(const std::string& dir) {
  const std::string path = dir + "/tiny.experiment";
  write(path, "name: \"tiny\"\nscenarios: \"" + std::string(BIS_SOURCE_DIR) +
                  "/scenarios/smoke\"\nrobots { plugin: \"ball3d\" }\n"
                  "controllers { plugin: \"sss\" grid { name: \"gamma\" "
                  "values: [1, 5] } }\n");
  return path;
}

// A regular file, not a link.
bool is_plain_file(const std::string& path) {
  return fs::is_regular_file(fs::symlink_status(path));
}

int lines(const std::string& text) {
  return static_cast<int>(std::count(text.begin(), text.end(), '\n'));
}

TEST(FileSafety, ALinkAtTheTemporaryNameIsNotWrittenThrough) {
  const std::string dir = scratch_dir("file_safety_tmp_link");
  write(dir + "/precious", "mine\n");
  // The temporary's first name is .NAME.tmp.PID.
  fs::create_symlink(dir + "/precious",
                     dir + "/.out.txt.tmp." + std::to_string(::getpid()));
  write_text_file(dir + "/out.txt", "new\n", false);
  EXPECT_EQ(read_file(dir + "/precious"), "mine\n");
  EXPECT_EQ(read_file(dir + "/out.txt"), "new\n");
  EXPECT_FALSE(fs::is_symlink(dir + "/out.txt"));

  // And in bis sweep: the shell's pid is the one bis keeps after exec.
  const std::string out = dir + "/r.binpb";
  const auto r = run_command(
      "ln -s " + dir + "/precious " + dir + "/.r.binpb.tmp.$$ && exec " + kBis +
      " sweep --quiet --jobs=1 --experiment=" + tiny_experiment(dir) +
      " --out=" + out);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(read_file(dir + "/precious"), "mine\n");
  EXPECT_TRUE(is_plain_file(out));
  EXPECT_EQ(run_bis("export " + out).exit_code, 0);
}

// A link at the output itself, even one to nothing, is refused without
// --force; with it the link is replaced, not what it points to.
TEST(FileSafety, ALinkAtTheOutputIsRefusedOrReplacedItself) {
  const std::string dir = scratch_dir("file_safety_out_link");
  fs::create_symlink(dir + "/nowhere", dir + "/out.txt");
  EXPECT_THROW(write_text_file(dir + "/out.txt", "x", false), FileError);
  EXPECT_FALSE(fs::exists(dir + "/nowhere"));
  const std::string out = dir + "/r.binpb";
  fs::create_symlink(dir + "/elsewhere.binpb", out);
  const std::string sweep =
      "sweep --quiet --jobs=1 --experiment=" + tiny_experiment(dir) +
      " --out=" + out;
  const auto r = run_bis(sweep);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_EQ(r.output, "bis sweep: " + out +
                          ": already exists (pass --force to "
                          "replace it)\n");
  EXPECT_FALSE(fs::exists(dir + "/elsewhere.binpb"));
  write(dir + "/elsewhere.binpb", "precious");
  const auto forced = run_bis(sweep + " --force");
  EXPECT_EQ(forced.exit_code, 0) << forced.output;
  EXPECT_EQ(read_file(dir + "/elsewhere.binpb"), "precious");
  EXPECT_TRUE(is_plain_file(out));
}

TEST(FileSafety, ALinkAtTheJournalsNameIsNeverFollowed) {
  const std::string dir = scratch_dir("file_safety_journal_link");
  write(dir + "/precious", "mine\n");
  const std::string out = dir + "/r.binpb";
  fs::create_symlink(dir + "/precious", out + ".journal");
  const std::string sweep =
      "sweep --quiet --jobs=1 --experiment=" + tiny_experiment(dir) +
      " --out=" + out;
  // Resuming from a link is refused with one line.
  const auto resumed = run_bis(sweep + " --resume");
  EXPECT_EQ(resumed.exit_code, 2) << resumed.output;
  EXPECT_EQ(resumed.output, "bis sweep: " + out +
                                ".journal: is a symbolic link, not a file "
                                "bis wrote (remove it)\n");
  EXPECT_EQ(read_file(dir + "/precious"), "mine\n");
  // Starting over (--force) replaces the link by a journal of its own.
  const auto forced = run_bis(sweep + " --force");
  EXPECT_EQ(forced.exit_code, 0) << forced.output;
  EXPECT_EQ(read_file(dir + "/precious"), "mine\n");
  EXPECT_FALSE(fs::exists(fs::symlink_status(out + ".journal")));
}

TEST(FileSafety, LeaderboardReplacesOnlyFilesItWrote) {
  const std::string dir = scratch_dir("file_safety_leaderboard");
  const std::string args =
      "leaderboard --jobs=1 --resamples=50 --splits=4 "
      "--experiment=" +
      tiny_experiment(dir) + " --results=" + dir + "/res";
  const std::string md = dir + "/board.md", json = dir + "/board.json",
                    html = dir + "/page.html";
  const std::string outputs = " --markdown=" + md + " --report=" + html;
  for (const std::string& user : {md, json, html}) {
    for (const auto& f : {md, json, html}) fs::remove(f);
    write(user, "my own notes\n");
    const auto r = run_bis(args + outputs);
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_EQ(r.output, "bis leaderboard: " + user +
                            ": exists and was not written by bis leaderboard "
                            "(pass --force to replace it)\n");
    EXPECT_EQ(read_file(user), "my own notes\n");
  }
  // Files it wrote are refreshed; --force replaces anything.
  const auto forced = run_bis(args + outputs + " --force");
  ASSERT_EQ(forced.exit_code, 0) << forced.output;
  const auto again = run_bis(args + outputs);
  EXPECT_EQ(again.exit_code, 0) << again.output;
  EXPECT_EQ(read_file(md).find("# Leaderboard\n"), 0u);
  // So are the published ones, as committed.
  for (const char* f : {"leaderboard.md", "leaderboard.json"})
    fs::copy_file(std::string(BIS_SOURCE_DIR) + "/results/" + f, dir + "/" + f);
  const auto published =
      run_bis(args + " --markdown=" + dir + "/leaderboard.md --report=none");
  EXPECT_EQ(published.exit_code, 0) << published.output;
}

// The top-level fields of a binary protobuf file: where each begins.
std::vector<size_t> field_starts(const std::string& data,
                                 std::vector<uint64_t>* numbers) {
  auto varint = [&](size_t* i) {
    uint64_t v = 0;
    for (int shift = 0; *i < data.size(); shift += 7) {
      const auto c = static_cast<unsigned char>(data[(*i)++]);
      v |= uint64_t{c & 0x7fu} << shift;
      if (c < 0x80) break;
    }
    return v;
  };
  std::vector<size_t> starts;
  for (size_t i = 0; i < data.size();) {
    starts.push_back(i);
    const uint64_t tag = varint(&i);
    numbers->push_back(tag >> 3);
    switch (tag & 7) {
      case 0:
        varint(&i);
        break;
      case 1:
        i += 8;
        break;
      case 2:
        i += varint(&i);
        break;
      case 5:
        i += 4;
        break;
      default:
        ADD_FAILURE() << "wire type " << (tag & 7);
        return starts;
    }
  }
  return starts;
}

TEST(FileSafety, AResultCutBetweenTwoRecordsIsRefused) {
  const std::string dir = scratch_dir("file_safety_truncated");
  const std::string full = dir + "/full.binpb";
  const auto r =
      run_bis("sweep --quiet --jobs=1 --experiment=" + tiny_experiment(dir) +
              " --out=" + full);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string data = read_file(full);
  std::vector<uint64_t> numbers;
  const auto starts = field_starts(data, &numbers);
  ASSERT_GT(starts.size(), 3u);
  size_t last_episode = 0;
  for (size_t k = 0; k < starts.size(); ++k)
    if (numbers[k] == 7) last_episode = starts[k];
  ASSERT_GT(last_episode, 0u);
  // Without its last episode, and without only what follows the last one.
  const std::vector<std::pair<std::string, size_t>> cuts = {
      {dir + "/cut_episode.binpb", last_episode},
      {dir + "/cut_end.binpb", starts.back()}};
  for (const auto& [path, size] : cuts) {
    write(path, data.substr(0, size));
    for (const std::string& cmd :
         {"diff " + path + " " + full, "diff " + full + " " + path,
          "export " + path, "frontier " + path}) {
      const auto c = run_bis(cmd);
      EXPECT_EQ(c.exit_code, 2) << cmd << "\n" << c.output;
      EXPECT_NE(c.output.find(": " + path + ": truncated"), std::string::npos)
          << cmd << "\n"
          << c.output;
      EXPECT_EQ(lines(c.output), 1) << c.output;
    }
  }
  // A text result cut after a whole record (its last line) likewise.
  const std::string text = dir + "/full.txtpb";
  ASSERT_EQ(run_bis("sweep --quiet --jobs=1 --experiment=" +
                    tiny_experiment(dir) + " --out=" + text)
                .exit_code,
            0);
  const std::string whole = read_file(text);
  const std::string cut_text = dir + "/cut.txtpb";
  write(cut_text, whole.substr(0, whole.rfind("end {")));
  const auto t = run_bis("export " + cut_text);
  EXPECT_EQ(t.exit_code, 2) << t.output;
  EXPECT_EQ(t.output, "bis export: " + cut_text +
                          ": truncated: no end marker after 8 episodes (the "
                          "file was cut short)\n");
  // The whole files still read and compare equal (format-2 goldens: the
  // Sweep tests).
  const auto same = run_bis("diff " + full + " " + text);
  EXPECT_EQ(same.exit_code, 0) << same.output;
}

TEST(FileSafety, InputsAreReadWithABound) {
  const std::string dir = scratch_dir("file_safety_bounds");
  const auto quick = [](const std::string& args) {
    const auto t0 = std::chrono::steady_clock::now();
    // timeout: so that a reader without bound fails instead of hanging.
    auto r = run_command("timeout 60 " + kBis + " " + args);
    EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(20))
        << args;
    return r;
  };
  const auto experiment =
      quick("sweep --experiment=/dev/zero --out=" + dir + "/x.binpb");
  EXPECT_EQ(experiment.exit_code, 2) << experiment.output;
  EXPECT_EQ(experiment.output,
            "bis sweep: /dev/zero: larger than 67108864 bytes (not a regular "
            "file)\n");
  const auto diff = quick("diff /dev/zero /dev/zero");
  EXPECT_EQ(diff.exit_code, 2) << diff.output;
  EXPECT_EQ(diff.output,
            "bis diff: /dev/zero: larger than 67108864 bytes (not a regular "
            "file)\n");
  // A FIFO nobody writes to reads as empty rather than waiting.
  const std::string fifo = dir + "/fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const auto from_fifo = quick("diff " + fifo + " " + fifo);
  EXPECT_EQ(from_fifo.exit_code, 2) << from_fifo.output;
  EXPECT_EQ(lines(from_fifo.output), 1) << from_fifo.output;
  // A regular file over the bound is refused by its size, unread.
  const std::string big = dir + "/big.experiment";
  write(big, "");
  fs::resize_file(big, (size_t{64} << 20) + 1);
  const auto large =
      quick("sweep --experiment=" + big + " --out=" + dir + "/y.binpb");
  EXPECT_EQ(large.exit_code, 2) << large.output;
  EXPECT_EQ(large.output,
            "bis sweep: " + big + ": larger than 67108864 bytes\n");
  EXPECT_FALSE(fs::exists(dir + "/x.binpb"));
  // So is an original benchmark's recording for bis import-original.
  fs::create_directories(dir + "/original");
  write(dir + "/original/LICENSE", "MIT\n");
  const std::string recording = dir + "/original/data_0.json";
  write(recording, "");
  fs::resize_file(recording, (size_t{64} << 20) + 1);
  const auto imported =
      quick("import-original " + dir + "/original --out=" + dir + "/imported");
  EXPECT_EQ(imported.exit_code, 2) << imported.output;
  EXPECT_EQ(imported.output, "bis import-original: " + recording +
                                 ": larger than 67108864 bytes\n");
}

}  // namespace
}  // namespace bis::host
