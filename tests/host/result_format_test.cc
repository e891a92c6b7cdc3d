// The result format's version: a file written by format 1 (committed from
// the build that wrote it) is upgraded when read and still read by bis
// diff, export and report; newer and unversioned files are refused.
#include "results/result_format.h"

#include <gtest/gtest.h>

#include <set>
#include <sstream>

#include "io/proto_io.h"
#include "support/command.hpp"

namespace bis::host {
namespace {

using bis::testing::run_bis;
using bis::testing::scratch_dir;

const std::string kFormat1 =
    std::string(BIS_SOURCE_DIR) + "/tests/fixtures/results/format1_smoke.binpb";

TEST(ResultFormat, TheFixtureIsAFormatOneFile) {
  bis::v1::ResultFile raw;
  read_proto(kFormat1, &raw);
  EXPECT_EQ(raw.schema_version(), 1u);
  EXPECT_EQ(raw.replications(), 0u);
  EXPECT_EQ(raw.options().noise_streams(),
            bis::v1::Options::NOISE_STREAMS_UNSPECIFIED);
}

TEST(ResultFormat, FormatOneIsUpgradedToTheCurrentFormat) {
  bis::v1::ResultFile r;
  read_result(kFormat1, &r);
  EXPECT_EQ(r.schema_version(), kResultFormatVersion);
  EXPECT_EQ(r.replications(), 1u);
  // Format 1 seeded every configuration on its own stream.
  EXPECT_EQ(r.options().noise_streams(), bis::v1::Options::PER_CONFIGURATION);
  // One episode per (configuration, scenario), in that order.
  ASSERT_EQ(r.episodes_size(), r.configurations_size() * r.scenarios_size());
  for (int i = 0; i < r.episodes_size(); ++i) {
    EXPECT_EQ(r.episodes(i).configuration(),
              static_cast<uint32_t>(i / r.scenarios_size()));
    EXPECT_EQ(r.episodes(i).scenario(), r.scenarios(i % r.scenarios_size()));
    EXPECT_EQ(r.episodes(i).replication(), 0u);
  }
}

TEST(ResultFormat, AFormatOneFileWithReplicationsKeepsItsContent) {
  bis::v1::ResultFile r;
  r.set_schema_version(1);
  r.set_replications(4);
  bis::v1::ResultFile upgraded = r;
  upgrade_result(&upgraded, "r.binpb");
  EXPECT_EQ(upgraded.schema_version(), kResultFormatVersion);
  EXPECT_EQ(upgraded.replications(), 4u);
  EXPECT_EQ(upgraded.options().noise_streams(),
            bis::v1::Options::NOISE_STREAMS_UNSPECIFIED);
}

TEST(ResultFormat, NewerAndUnversionedFilesAreRefusedWithOneLine) {
  bis::v1::ResultFile r;
  r.set_schema_version(kResultFormatVersion + 1);
  try {
    upgrade_result(&r, "new.binpb");
    FAIL() << "a newer format was read";
  } catch (const FileError& e) {
    EXPECT_EQ(std::string(e.what()),
              "new.binpb: schema_version: 4 is a newer result format than "
              "this bis reads (1 to 3); read it with a newer bis");
  }
  r.set_schema_version(0);
  try {
    upgrade_result(&r, "none.txtpb");
    FAIL() << "an unversioned file was read";
  } catch (const FileError& e) {
    EXPECT_EQ(std::string(e.what()),
              "none.txtpb: schema_version: expected 1 to 3, got 0 (missing: "
              "not a result file?)");
  }
}

// The upgrade is the whole difference between the formats: a format-1 file
// and the same content written in the current format compare equal (what
// changes between the builds' results is their content: CHANGELOG.md).
TEST(ResultFormat, DiffSeesNoDifferenceBetweenFormatsOfTheSameContent) {
  const std::string dir = scratch_dir("result_format_diff");
  bis::v1::ResultFile r;
  read_result(kFormat1, &r);
  write_result(dir + "/current.binpb", r, false);
  const auto same = run_bis("diff " + kFormat1 + " " + dir + "/current.binpb");
  EXPECT_EQ(same.exit_code, 0) << same.output;
  EXPECT_NE(same.output.find(" agree"), std::string::npos) << same.output;
  // And a real difference in an old file is still found.
  r.mutable_episodes(5)->mutable_metrics()->set_collisions(99);
  write_result(dir + "/changed.binpb", r, false);
  const auto changed =
      run_bis("diff " + kFormat1 + " " + dir + "/changed.binpb");
  EXPECT_EQ(changed.exit_code, 1) << changed.output;
  EXPECT_NE(changed.output.find("collisions"), std::string::npos)
      << changed.output;
}

TEST(ResultFormat, ExportReadsEveryEpisodeOfAFormatOneFile) {
  bis::v1::ResultFile r;
  read_proto(kFormat1, &r);
  const auto out = run_bis("export " + kFormat1 + " --table=episodes");
  ASSERT_EQ(out.exit_code, 0) << out.output;
  std::istringstream lines(out.output);
  std::string line;
  std::getline(lines, line);
  EXPECT_EQ(line.rfind("configuration,robot,controller,", 0), 0u) << line;
  int rows = 0;
  std::set<std::string> seeds;
  while (std::getline(lines, line)) {
    ++rows;
    for (const auto& e : r.episodes())
      if (line.find("," + std::to_string(e.seed()) + ",") != std::string::npos)
        seeds.insert(std::to_string(e.seed()));
  }
  EXPECT_EQ(rows, r.episodes_size());
  EXPECT_EQ(seeds.size(), static_cast<size_t>(r.episodes_size()));
  const auto agg = run_bis("export " + kFormat1 + " --table=intervals");
  ASSERT_EQ(agg.exit_code, 0) << agg.output;
  EXPECT_NE(agg.output.find("arm4dof/sss{d_min=2,k=1,gamma=5}"),
            std::string::npos);
}

TEST(ResultFormat, ReportRendersAFormatOneFile) {
  const std::string dir = scratch_dir("result_format_report");
  const auto out = run_bis("report " + kFormat1 + " --out=" + dir);
  ASSERT_EQ(out.exit_code, 0) << out.output;
  const auto html = bis::testing::run_command("cat " + dir + "/report.html");
  bis::v1::ResultFile r;
  read_proto(kFormat1, &r);
  for (const auto& c : r.configurations())
    EXPECT_NE(html.output.find(c.controller_label()), std::string::npos)
        << c.controller_label();
  EXPECT_NE(html.output.find("<svg"), std::string::npos);
}

TEST(ResultFormat, ANewerFileFailsTheCommandsWithExitTwo) {
  const std::string dir = scratch_dir("result_format_newer");
  bis::v1::ResultFile r;
  read_result(kFormat1, &r);
  r.set_schema_version(kResultFormatVersion + 1);
  write_proto(dir + "/newer.binpb", r, false);
  for (const std::string cmd :
       {"diff " + kFormat1 + " ", std::string("export "),
        std::string("report --out=" + dir + " ")}) {
    const auto out = run_bis(cmd + dir + "/newer.binpb");
    EXPECT_EQ(out.exit_code, 2) << cmd << out.output;
    EXPECT_NE(out.output.find(dir + "/newer.binpb: schema_version: 4 is a "
                                    "newer result format"),
              std::string::npos)
        << cmd << out.output;
  }
}

}  // namespace
}  // namespace bis::host
