// Every malformed fixture file in tests/fixtures/inputs yields its expected
// one-line error (tests/fixtures/inputs/expected_errors.txt), exit code 2,
// and nothing is written.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>

#include "support/command.hpp"

namespace bis::host {
namespace {

using bis::testing::run_bis;
using bis::testing::scratch_dir;

const std::string kInputs =
    std::string(BIS_SOURCE_DIR) + "/tests/fixtures/inputs";

// file (relative to kInputs) -> expected output, "{in}" standing for kInputs.
std::map<std::string, std::string> expectations() {
  std::map<std::string, std::string> out;
  std::ifstream in(kInputs + "/expected_errors.txt");
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    const auto tab = line.find('\t');
    std::string text = line.substr(tab + 1);
    for (size_t at; (at = text.find("{in}")) != std::string::npos;)
      text.replace(at, 4, kInputs);
    out[line.substr(0, tab)] = text;
  }
  return out;
}

TEST(MalformedInput, EveryFixtureHasAnExpectedError) {
  const auto expected = expectations();
  size_t files = 0;
  for (const char* sub : {"scenarios", "experiments"}) {
    for (const auto& e :
         std::filesystem::directory_iterator(kInputs + "/" + sub)) {
      ++files;
      const std::string rel =
          std::string(sub) + "/" + e.path().filename().string();
      EXPECT_TRUE(expected.count(rel)) << rel << " has no expected error";
    }
  }
  EXPECT_EQ(files, expected.size());
  EXPECT_GE(files, 25u);
}

TEST(MalformedInput, EachFileGivesItsOneLineErrorAndWritesNothing) {
  const std::string dir = scratch_dir("malformed");
  for (const auto& [rel, text] : expectations()) {
    const std::string out = dir + "/out.binpb";
    const std::string file = kInputs + "/" + rel;
    const bool scenario = rel.rfind("scenarios/", 0) == 0;
    const auto r =
        scenario
            ? run_bis("run --robot=ball2d --controller=ssa --scenario=" + file +
                      " --out=" + out)
            : run_bis("sweep --quiet --experiment=" + file + " --out=" + out);
    EXPECT_EQ(r.exit_code, 2) << rel << "\n" << r.output;
    EXPECT_EQ(r.output, text + "\n") << rel;
    EXPECT_TRUE(std::filesystem::is_empty(dir)) << rel << " wrote a file";
  }
}

TEST(MalformedInput, TheValidTinyScenarioRuns) {
  const std::string dir = scratch_dir("malformed_valid");
  const auto r =
      run_bis("run --robot=ball2d --controller=ssa --scenario=" + kInputs +
              "/valid_tiny.txtpb --out=" + dir + "/ok.binpb");
  EXPECT_EQ(r.exit_code, 0) << r.output;
}

}  // namespace
}  // namespace bis::host
