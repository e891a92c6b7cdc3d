// `bis diff` end to end: the built binary on files written here, its exit
// codes (0 same, 1 differs, 2 unreadable or usage) and its messages.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "host/result_fixture.hpp"
#include "io/proto_io.h"
#include "results/result_format.h"
#include "support/command.hpp"

namespace bis::host {
namespace {

namespace fs = std::filesystem;

using bis::testing::run_bis;

class DiffCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("bis_diff_cli_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string write(const std::string& name, const bis::v1::ResultFile& r) {
    const fs::path path = dir_ / name;
    write_result(path, r, true);
    return path.string();
  }
  fs::path dir_;
};

TEST_F(DiffCli, IdenticalExceptProvenanceExitsZero) {
  auto r = bis::test::small_result();
  const auto a = write("a.binpb", r);
  r.mutable_provenance()->set_host("elsewhere");
  r.mutable_episodes(2)->mutable_timing()->set_episode_seconds(9);
  const auto b = write("b.txtpb", r);  // text and binary compare alike
  const auto out = run_bis("diff " + a + " " + b);
  EXPECT_EQ(out.exit_code, 0) << out.output;
  EXPECT_EQ(out.output, "same: " + a + " and " + b + " agree\n");
}

TEST_F(DiffCli, SlightDifferenceExitsOneUnlessTolerated) {
  auto r = bis::test::small_result();
  const auto a = write("a.binpb", r);
  r.mutable_episodes(0)->mutable_metrics()->set_efficiency(10.001);
  const auto b = write("b.binpb", r);
  auto out = run_bis("diff " + a + " " + b);
  EXPECT_EQ(out.exit_code, 1) << out.output;
  EXPECT_EQ(out.output,
            "episode ball3d/ssa{d_min=2,eta=1} scenario s000: efficiency 10 "
            "-> 10.001 (delta 0.0009999999999994458)\n1 difference\n");
  out = run_bis("diff " + a + " " + b + " --atol=0.01");
  EXPECT_EQ(out.exit_code, 0) << out.output;
  out = run_bis("diff " + a + " " + b + " --rtol=1e-5");
  EXPECT_EQ(out.exit_code, 1) << out.output;
  out = run_bis("diff " + a + " " + b + " --metrics=safety,collisions");
  EXPECT_EQ(out.exit_code, 0) << out.output;
}

TEST_F(DiffCli, CorruptFileExitsTwoNamingIt) {
  const auto a = write("a.binpb", bis::test::small_result());
  const fs::path bad = dir_ / "corrupt.binpb";
  std::ofstream(bad) << "\xff\xff\xff not a protocol buffer";
  const auto out = run_bis("diff " + a + " " + bad.string());
  EXPECT_EQ(out.exit_code, 2) << out.output;
  EXPECT_EQ(out.output.rfind("bis diff: " + bad.string() + ": ", 0), 0u)
      << out.output;
  EXPECT_EQ(out.output.find('\n'), out.output.size() - 1) << "one line";
  const auto missing =
      run_bis("diff " + a + " " + (dir_ / "nope.binpb").string());
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.output.find("nope.binpb: no such file"), std::string::npos)
      << missing.output;
}

TEST_F(DiffCli, UsageErrorsExitTwo) {
  const auto a = write("a.binpb", bis::test::small_result());
  auto out = run_bis("diff " + a);
  EXPECT_EQ(out.exit_code, 2);
  EXPECT_EQ(out.output,
            "bis diff: expected two result files (bis diff A B), got 1 "
            "argument\n");
  out = run_bis("diff " + a + " " + a + " --metrics=safty");
  EXPECT_EQ(out.exit_code, 2);
  EXPECT_EQ(out.output,
            "bis diff: --metrics: unknown metric 'safty' (did you mean "
            "'safety'?)\n");
  out = run_bis("diff " + a + " " + a + " --rtol=-1");
  EXPECT_EQ(out.exit_code, 2) << out.output;
}

}  // namespace
}  // namespace bis::host
