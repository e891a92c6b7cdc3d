// Durability: a sweep journals every finished episode; after kill -9,
// `bis sweep --resume` finishes the rest and the result is bit-identical to
// an uninterrupted run. Torn records are dropped, journals of other inputs
// refused, and outputs are never replaced without --force.
#include "run/journal.h"

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include "bis/result.pb.h"
#include "io/input_manifest.h"
#include "io/little_endian.h"
#include "io/proto_io.h"
#include "support/command.hpp"

namespace bis::host {
namespace {

using bis::testing::run_bis;
using bis::testing::run_command;
using bis::testing::scratch_dir;

const std::string kSmokeExperiment =
    std::string(BIS_SOURCE_DIR) + "/scenarios/smoke.experiment";

bis::v1::Episode episode(const std::string& scenario, double efficiency) {
  bis::v1::Episode e;
  e.set_scenario(scenario);
  e.set_status(bis::v1::Episode::OK);
  e.mutable_metrics()->set_efficiency(efficiency);
  return e;
}

// The records' framing: least significant byte first, whatever the host's
// byte order, and the IEEE CRC-32 (its check value for "123456789").
TEST(Journal, FramingIsLittleEndianWithIeeeCrc) {
  std::string bytes;
  put_u32(&bytes, 0x04030201u);
  put_u64(&bytes, 0x0c0b0a0908070605ull);
  EXPECT_EQ(bytes, std::string("\x01\x02\x03\x04\x05\x06\x07\x08\x09\x0a"
                               "\x0b\x0c",
                               12));
  EXPECT_EQ(get_u32(bytes.data()), 0x04030201u);
  EXPECT_EQ(get_u64(bytes.data() + 4), 0x0c0b0a0908070605ull);
  std::string high;
  put_u32(&high, 0xfffffffeu);
  EXPECT_EQ(get_u32(high.data()), 0xfffffffeu);
  EXPECT_EQ(crc32("123456789"), 0xcbf43926u);
  EXPECT_EQ(crc32(""), 0u);
}

TEST(Journal, ResumeKeepsIntactRecordsAndDropsATornTail) {
  const std::string dir = scratch_dir("journal_unit");
  const std::string path = dir + "/out.binpb.journal";
  {
    Journal j = Journal::create(path, "sha1:abc", true);
    j.append(0, episode("a", 1));
    j.append(5, episode("b", 2));
    j.append(2, episode("c", 3));
  }
  // A record torn by the interruption: half of its header and payload.
  const auto full = std::filesystem::file_size(path);
  {
    std::ofstream out(path, std::ios::binary | std::ios::app);
    out.write("\x40\x00\x00\x00\x01\x02\x03", 7);
  }
  std::unordered_map<size_t, bis::v1::Episode> got;
  {
    Journal j = Journal::resume(path, "sha1:abc", 10, &got);
    EXPECT_EQ(std::filesystem::file_size(path), full);
    j.append(7, episode("d", 4));
  }
  ASSERT_EQ(got.size(), 3u);
  EXPECT_EQ(got.at(5).scenario(), "b");
  EXPECT_EQ(got.at(2).metrics().efficiency(), 3);
  // A flipped byte in the last record's payload: its checksum fails.
  {
    std::fstream f(path, std::ios::binary | std::ios::in | std::ios::out);
    f.seekp(-1, std::ios::end);
    f.put('\x7f');
  }
  got.clear();
  Journal::resume(path, "sha1:abc", 10, &got);
  EXPECT_EQ(got.size(), 3u);
  EXPECT_EQ(got.count(7), 0u);
  // Indices outside the plan end the journal too.
  got.clear();
  Journal::resume(path, "sha1:abc", 3, &got);
  EXPECT_EQ(got.size(), 1u);
  try {
    Journal::resume(path, "sha1:other", 10, &got);
    FAIL() << "a journal of other inputs was accepted";
  } catch (const FileError& e) {
    EXPECT_EQ(std::string(e.what()),
              path +
                  ": journal of other inputs (fingerprint sha1:abc, now "
                  "sha1:other); pass --force without --resume to start over");
  }
}

// A journal keeps its sweep's input manifest, so a refused resume names the
// input that changed, not only two hashes.
TEST(Journal, ARefusedResumeNamesTheInputThatChanged) {
  const std::string path = scratch_dir("journal_manifest") + "/j.journal";
  const InputManifest before = {{"host", "sha1:01"},
                                {"controller 'pyc' data /w/c.py", "sha1:aa"},
                                {"scenario 's1'", "sha1:05"}};
  InputManifest after = before;
  after[1].value = "sha1:bb";
  {
    Journal j =
        Journal::create(path, "sha1:f1\n" + manifest_text(before), true);
  }
  std::unordered_map<size_t, bis::v1::Episode> got;
  try {
    Journal::resume(path, "sha1:f2\n" + manifest_text(after), 10, &got);
    FAIL() << "a journal of other inputs was accepted";
  } catch (const FileError& e) {
    EXPECT_EQ(std::string(e.what()),
              path +
                  ": journal of other inputs (controller 'pyc' data /w/c.py: "
                  "sha1:aa, now sha1:bb); pass --force without --resume to "
                  "start over");
  }
  // The same manifest resumes.
  Journal::resume(path, "sha1:f1\n" + manifest_text(before), 10, &got);
}

// An experiment over the smoke scenarios with a controller that takes
// 100 ms per episode, so the sweep is still running when it is killed; four
// replications, so resuming must restore replication indices too.
std::string slow_experiment(const std::string& dir) {
  const std::string path = dir + "/slow.experiment";
  std::ofstream out(path);
  out << "name: \"slow\"\nreplications: 4\nscenarios: \"" << BIS_SOURCE_DIR
      << "/scenarios/smoke\"\n"
      << "robots { plugin: \"ball2d\" }\nrobots { plugin: \"scara\" }\n"
      << "controllers { plugin: \"none\" }\n"
      << "controllers { plugin: \"ssa\" grid { name: \"eta\" values: [1, 8] "
         "} }\n"
      << "controllers { plugin: \"fixture_slow\" }\n";
  return path;
}

TEST(Journal, KillNineThenResumeGivesTheUninterruptedResult) {
  const std::string dir = scratch_dir("journal_kill");
  const std::string flags = " --quiet --experiment=" + slow_experiment(dir) +
                            " --plugins=" + BIS_FIXTURE_DIR +
                            "/fixture_slow.so";
  const auto ref =
      run_bis("sweep --jobs=1" + flags + " --out=" + dir + "/ref.binpb");
  ASSERT_EQ(ref.exit_code, 0) << ref.output;
  EXPECT_FALSE(std::filesystem::exists(dir + "/ref.binpb.journal"));

  const std::string out = dir + "/cut.binpb";
  const std::string journal = out + ".journal";
  const auto started =
      run_command("(" + std::string(BIS_BINARY) + " sweep --jobs=1" + flags +
                  " --out=" + out + " > " + dir + "/cut.log 2>&1 & echo $!)");
  const std::string pid = started.output.substr(0, started.output.find('\n'));
  ASSERT_FALSE(pid.empty());
  // Wait for about ten journaled episodes, then kill -9.
  const auto give_up =
      std::chrono::steady_clock::now() + std::chrono::seconds(60);
  auto journal_size = [&] {
    std::error_code ec;
    const auto size = std::filesystem::file_size(journal, ec);
    return ec ? 0 : size;
  };
  // The header (the inputs, item by item) comes first.
  while (std::chrono::steady_clock::now() < give_up && journal_size() == 0)
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  const auto header = journal_size();
  while (std::chrono::steady_clock::now() < give_up &&
         journal_size() < header + 1500)
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  run_command("kill -9 " + pid);
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  ASSERT_FALSE(std::filesystem::exists(out))
      << "the sweep finished before it could be killed";
  ASSERT_TRUE(std::filesystem::exists(journal));
  // A torn last record, as a write cut short would leave.
  {
    std::ofstream j(journal, std::ios::binary | std::ios::app);
    j.write("\xff\x01\x00\x00\x12\x34", 6);
  }

  // Without --resume the journal is not thrown away.
  const auto refused = run_bis("sweep" + flags + " --out=" + out);
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_EQ(refused.output,
            "bis sweep: " + journal +
                ": journal of an interrupted sweep (pass --resume to finish "
                "it, or --force to start over)\n");
  EXPECT_FALSE(std::filesystem::exists(out));

  const auto resumed =
      run_bis("sweep --jobs=2 --resume" + flags + " --out=" + out);
  ASSERT_EQ(resumed.exit_code, 0) << resumed.output;
  const auto at = resumed.output.find("resuming from " + journal + ": ");
  ASSERT_NE(at, std::string::npos) << resumed.output;
  const int done = std::stoi(resumed.output.substr(
      at + std::string("resuming from " + journal + ": ").size()));
  EXPECT_GT(done, 0);
  EXPECT_LT(done, 128);
  EXPECT_FALSE(std::filesystem::exists(journal));
  const auto d = run_bis("diff --rtol=0 --atol=0 " + dir + "/ref.binpb " + out);
  EXPECT_EQ(d.exit_code, 0) << d.output;
  bis::v1::ResultFile a, b;
  read_proto(dir + "/ref.binpb", &a);
  read_proto(out, &b);
  EXPECT_EQ(b.episodes_size(), 128);
  EXPECT_EQ(a.episodes_size(), 128);
  EXPECT_EQ(b.replications(), 4u);
  // And the output now exists: it is not replaced without --force.
  const auto again = run_bis("sweep --resume" + flags + " --out=" + out);
  EXPECT_EQ(again.exit_code, 2);
  EXPECT_EQ(again.output, "bis sweep: " + out +
                              ": already exists (pass --force to replace "
                              "it)\n");
}

TEST(Journal, ResumeRefusesAJournalOfOtherInputs) {
  const std::string dir = scratch_dir("journal_other");
  const std::string out = dir + "/x.binpb";
  { Journal j = Journal::create(out + ".journal", "sha1:0000", true); }
  const auto r =
      run_bis("sweep --quiet --resume --experiment=" + kSmokeExperiment +
              " --out=" + out);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.output.find("bis sweep: " + out +
                          ".journal: journal of other inputs (fingerprint "
                          "sha1:0000, now sha1:"),
            0u)
      << r.output;
  EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1);
  EXPECT_FALSE(std::filesystem::exists(out));
}

}  // namespace
}  // namespace bis::host
