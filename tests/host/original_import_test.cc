// Converting the original benchmark's recorded scenarios (BIS v1.0
// data_K.json): the bundled set scenarios/original is what the committed
// converter makes of the original's files, every field comes from the file,
// malformed files fail with one exact line, and `bis import-original` writes
// all or nothing and never replaces files without --force.
#include "scenario/original_import.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>

#include "io/proto_io.h"
#include "scenario/scenario_set.h"
#include "sim/random_stream.h"
#include "support/command.hpp"

namespace bis::host {
namespace {

using bis::testing::run_bis;
using bis::testing::scratch_dir;

const std::string kFixtures =
    std::string(BIS_SOURCE_DIR) + "/tests/fixtures/original";
const std::string kData0 = kFixtures + "/data_0.json";
const std::string kBundled =
    std::string(BIS_SOURCE_DIR) + "/scenarios/original";

std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

void write_file(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

// The FileError message of `f`, or a note that it did not throw one.
std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const FileError& e) {
    return e.what();
  }
  return "(no FileError)";
}

// Every file below `dir`, for "nothing was written" checks.
size_t files_under(const std::filesystem::path& dir) {
  std::error_code ec;
  if (!std::filesystem::exists(dir, ec)) return 0;
  size_t n = 0;
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir))
    n += e.is_regular_file() ? 1 : 0;
  return n;
}

// A small well-formed original file; the broken variants replace one part.
std::string tiny_json(
    const std::string& frames = "2",
    const std::string& moves = "[[5, 5, 0, 0, 0, 0], [4.9, 5, 0, -2, 0, 0]]",
    const std::string& robot_goals =
        "\"robot_goals\": [[1, 2, 3, 0, 0, 0]], ") {
  return "{\"dt\": 0.05, \"frames\": " + frames + ", " + robot_goals +
         "\"human_goals\": [[-1, -2, 3, 0, 0, 0]], \"human_moves\": " + moves +
         "}";
}

TEST(OriginalImport, Data0ConvertsToTheBundledScenario000ByteForByte) {
  const auto s = import_original_scenario(kData0);
  const std::string bundled = read_file(kBundled + "/scenario_000.binpb");
  ASSERT_FALSE(bundled.empty());
  EXPECT_EQ(serialize_deterministic(s), bundled)
      << "scenarios/original is not what bis import-original makes of the "
         "original's files: regenerate it (see scenarios/original/README.md)";
}

TEST(OriginalImport, FieldsComeFromTheFile) {
  const std::string json = read_file(kData0);
  // The literals below are the file's own text (so the parse is exact).
  ASSERT_NE(json.find("\"dt\": 0.05, \"frames\": 600"), std::string::npos);
  ASSERT_NE(json.find("\"robot_goals\": [[-0.39914137814180073, "
                      "1.9600450082276843, 3.2696356551445827, 0.0, 0.0, "
                      "0.0]"),
            std::string::npos);
  ASSERT_NE(json.find("\"human_goals\": [[-2.056709599906098, "
                      "0.460366600726696, 4.614539252893341, 0.0, 0.0, 0.0]"),
            std::string::npos);
  ASSERT_NE(json.find("[4.184803825487542, 4.45511174835641, "
                      "0.5536908767615011, -2.0, -1.6757959860386875, "
                      "1.7001174244192865]"),
            std::string::npos);

  const auto s = import_original_scenario(kData0);
  EXPECT_EQ(s.name(), "scenario_000");
  EXPECT_EQ(s.frame_period(), 0.05);
  EXPECT_EQ(s.frame_count(), 600u);
  EXPECT_EQ(s.seed(), mix64(0xB1500000ull));
  EXPECT_EQ(s.seed(), original_scenario_seed(0));
  EXPECT_NE(original_scenario_seed(0), original_scenario_seed(1));
  EXPECT_EQ(s.noise().measurement_sigma(), 0.02);
  EXPECT_EQ(s.noise().control_sigma(), 0.02);
  EXPECT_EQ(s.source(),
            "BIS v1.0 (github.com/intelligent-control-lab/BIS) "
            "scenarios/data_0.json, MIT licence, copyright 2019 Intelligent "
            "Control Lab; converted by bis import-original");

  ASSERT_EQ(s.agents_size(), 2);
  const auto& robot = s.agents(0);
  const auto& human = s.agents(1);
  EXPECT_EQ(robot.id(), "robot");
  EXPECT_EQ(robot.role(), bis::v1::Agent::ROBOT);
  EXPECT_EQ(human.id(), "human");
  EXPECT_EQ(human.role(), bis::v1::Agent::HUMAN);
  ASSERT_EQ(robot.goals_size(), 100);
  ASSERT_EQ(human.goals_size(), 100);
  EXPECT_EQ(robot.goals(0).position().x(), -0.39914137814180073);
  EXPECT_EQ(robot.goals(0).position().y(), 1.9600450082276843);
  EXPECT_EQ(robot.goals(0).position().z(), 3.2696356551445827);
  EXPECT_EQ(robot.goals(0).velocity().x(), 0.0);
  EXPECT_EQ(human.goals(0).position().x(), -2.056709599906098);
  EXPECT_EQ(human.goals(0).position().z(), 4.614539252893341);
  EXPECT_TRUE(robot.recorded().empty());

  ASSERT_EQ(human.recorded_size(), 600);
  const auto& row = human.recorded(12);
  EXPECT_EQ(row.position().x(), 4.184803825487542);
  EXPECT_EQ(row.position().y(), 4.45511174835641);
  EXPECT_EQ(row.position().z(), 0.5536908767615011);
  EXPECT_EQ(row.velocity().x(), -2.0);
  EXPECT_EQ(row.velocity().y(), -1.6757959860386875);
  EXPECT_EQ(row.velocity().z(), 1.7001174244192865);
  // Not recorded by the original: left unset, i.e. zero.
  EXPECT_FALSE(row.has_acceleration());
  EXPECT_EQ(row.acceleration().x(), 0.0);

  EXPECT_EQ(human.initial().position().x(), 5.0);
  EXPECT_EQ(human.initial().position().y(), 5.0);
  EXPECT_EQ(human.initial().position().z(), 0.0);
  EXPECT_EQ(human.initial().velocity().x(), 0.0);
  EXPECT_NO_THROW(validate_scenario(s, kData0, ScenarioRules{}));
}

TEST(OriginalImport, TheBundledSetIsTheOriginals30WithItsLicence) {
  const auto set = load_scenarios(kBundled, ScenarioRules{});
  ASSERT_EQ(set.size(), 30u);
  for (uint32_t k = 0; k < 30; ++k) {
    const auto& s = set[k].scenario;
    char name[32];
    std::snprintf(name, sizeof(name), "scenario_%03u", k);
    EXPECT_EQ(s.name(), name);
    EXPECT_EQ(s.seed(), original_scenario_seed(k)) << name;
    EXPECT_EQ(s.source(), original_scenario_source(k)) << name;
    EXPECT_EQ(s.frame_count(), 600u) << name;
  }
  EXPECT_EQ(read_file(kBundled + "/LICENSE"),
            read_file(kFixtures + "/LICENSE"));
  EXPECT_NE(read_file(kFixtures + "/LICENSE").find("MIT License"),
            std::string::npos);
  EXPECT_NE(read_file(kBundled + "/README.md")
                .find("bis import-original DIR --out=scenarios/original"),
            std::string::npos);
}

TEST(OriginalImport, FileNamesGiveK) {
  EXPECT_EQ(original_scenario_index("a/data_0.json"), 0u);
  EXPECT_EQ(original_scenario_index("data_29.json"), 29u);
  EXPECT_EQ(original_scenario_index("data_03.json"), std::nullopt);
  EXPECT_EQ(original_scenario_index("data_.json"), std::nullopt);
  EXPECT_EQ(original_scenario_index("data_x.json"), std::nullopt);
  EXPECT_EQ(original_scenario_index("data_1.txt"), std::nullopt);
  EXPECT_EQ(original_scenario_index("data_1234567.json"), std::nullopt);
  const auto s = convert_original_scenario(tiny_json(), 7, "x.json");
  EXPECT_EQ(s.name(), "scenario_007");
  EXPECT_EQ(s.source(), original_scenario_source(7));
  EXPECT_NE(s.source().find("scenarios/data_7.json"), std::string::npos);
}

TEST(OriginalImport, MalformedFilesFailWithOneExactLine) {
  const std::string dir = scratch_dir("original_import_malformed");
  struct Case {
    std::string json, error;  // error without the "<file>: " prefix
  };
  const std::vector<Case> cases = {
      {tiny_json("2", "[[5, 5, 0, 0, 0, 0], [4.9, 5, 0, -2, 0]]"),
       "human_moves[1]: expected 6 numbers, got 5"},
      {tiny_json("2", "[[5, 5, 0, 0, 0, 0], [4.9, 5, 0, -2, 0, 0]]", ""),
       "robot_goals: expected a list of [x, y, z, vx, vy, vz] rows, got "
       "nothing (the field is missing)"},
      {tiny_json("3"),
       "human_moves: expected 3 rows (one per frame, as frames says), got 2"},
      {"this is not JSON", "not valid JSON: Unexpected token."},
      {tiny_json("2", "[[5, 5, 0, 0, 0, 0], [4.9, 5, 0, \"a\", 0, 0]]"),
       "human_moves[1][3]: expected a finite number, got a string"},
      {tiny_json("2", "[[5, 5, 0, 0, 0, 0], 7]"),
       "human_moves[1]: expected 6 numbers [x, y, z, vx, vy, vz], got 7"},
      {tiny_json("2.5"),
       "frames: expected a whole number 1 to 360000, got 2.5"},
      {tiny_json("2", "[[5, 5, 0, 0, 0, 0], [4.9, 5, 0, -2, 0, 0]]",
                 "\"robot_goals\": [], "),
       "robot_goals: expected at least one goal [x, y, z, vx, vy, vz], got "
       "an empty list"},
      {"[1, 2]",
       "expected a JSON object with dt, frames, robot_goals, human_goals and "
       "human_moves, got a list of 2"},
      {"{\"dt\": 0, \"frames\": 1}",
       "dt: expected a finite number > 0 (seconds per frame), got 0"},
      {"{\"dt\": 0.05, \"fram\": 1}",
       "fram: expected one of dt, frames, robot_goals, human_goals, "
       "human_moves, got an unknown field; did you mean 'frames'?"},
      {tiny_json("2", "[[5, 5, 0, 0, 0, 0], [4.9, 5, 0, -2, 0, 1e999]]"),
       "not valid JSON: Number exceeds the range of double."},
  };
  for (size_t i = 0; i < cases.size(); ++i) {
    const std::string file = dir + "/data_" + std::to_string(i) + ".json";
    write_file(file, cases[i].json);
    const std::string what = error_of([&] { import_original_scenario(file); });
    EXPECT_EQ(what, file + ": " + cases[i].error) << cases[i].json;
    EXPECT_EQ(what.find('\n'), std::string::npos);
  }
  EXPECT_EQ(error_of([&] { import_original_scenario(dir + "/data_1.jsn"); }),
            dir +
                "/data_1.jsn: expected a file named data_K.json (K = 0, 1, "
                "..., at most 999999, no leading zeros)");
  EXPECT_EQ(error_of([&] { import_original_scenario(dir + "/data_99.json"); }),
            dir + "/data_99.json: no such file");
}

// An input folder laid out as the original's data: LICENSE above the files.
std::string original_layout(const std::string& name) {
  const std::string root = scratch_dir(name);
  std::filesystem::create_directories(root + "/scenarios");
  std::filesystem::copy_file(kFixtures + "/LICENSE", root + "/LICENSE");
  std::filesystem::copy_file(kData0, root + "/scenarios/data_0.json");
  write_file(root + "/scenarios/data_10.json", tiny_json());
  write_file(root + "/scenarios/data_2.json",
             tiny_json("1", "[[1,1,1,0,0,0]]"));
  // Not an original file: ignored.
  write_file(root + "/scenarios/notes.txt", "x");
  return root;
}

TEST(OriginalImportCli, ConvertsInKOrderWithLicenceAndReadme) {
  const std::string root = original_layout("original_import_cli");
  const std::string out = root + "/out";
  const auto r = run_bis("import-original " + root + "/scenarios --out=" + out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.output, "converted 3 original scenarios of 600 frames to " + out +
                          " (with LICENSE and README.md)\n");
  EXPECT_EQ(files_under(out), 5u);
  EXPECT_EQ(read_file(out + "/scenario_000.binpb"),
            read_file(kBundled + "/scenario_000.binpb"));
  bis::v1::Scenario s;
  read_proto(out + "/scenario_002.binpb", &s);
  EXPECT_EQ(s.frame_count(), 1u);
  read_proto(out + "/scenario_010.binpb", &s);
  EXPECT_EQ(s.frame_count(), 2u);
  EXPECT_EQ(read_file(out + "/LICENSE"), read_file(kFixtures + "/LICENSE"));
  const std::string readme = read_file(out + "/README.md");
  EXPECT_NE(readme.find("bis import-original DIR --out=" + out + " --force"),
            std::string::npos);
  EXPECT_NE(readme.find("Table I"), std::string::npos);
  // K order in the list of inputs: 0, 2, 10.
  const auto at0 = readme.find("| data_0.json |");
  const auto at2 = readme.find("| data_2.json |");
  const auto at10 = readme.find("| data_10.json |");
  ASSERT_NE(at10, std::string::npos);
  EXPECT_LT(at0, at2);
  EXPECT_LT(at2, at10);

  // The LICENSE may also sit next to the files.
  std::filesystem::rename(root + "/LICENSE", root + "/scenarios/LICENSE");
  const auto next_to =
      run_bis("import-original " + root + "/scenarios --out=" + root + "/o2");
  EXPECT_EQ(next_to.exit_code, 0) << next_to.output;
  EXPECT_EQ(read_file(root + "/o2/LICENSE"), read_file(kFixtures + "/LICENSE"));
}

TEST(OriginalImportCli, RefusesToOverwriteWithoutForce) {
  const std::string root = original_layout("original_import_force");
  const std::string out = root + "/out";
  const std::string cmd = "import-original " + root + "/scenarios --out=" + out;
  ASSERT_EQ(run_bis(cmd).exit_code, 0);
  write_file(out + "/scenario_002.binpb", "old");
  std::filesystem::remove(out + "/README.md");
  const auto again = run_bis(cmd);
  EXPECT_EQ(again.exit_code, 2);
  EXPECT_EQ(again.output, "bis import-original: " + out +
                              "/scenario_000.binpb: already exists (pass "
                              "--force to replace it)\n");
  // Nothing was written: neither the missing README nor the old file.
  EXPECT_EQ(read_file(out + "/scenario_002.binpb"), "old");
  EXPECT_FALSE(std::filesystem::exists(out + "/README.md"));
  const auto forced = run_bis(cmd + " --force");
  EXPECT_EQ(forced.exit_code, 0) << forced.output;
  EXPECT_NE(read_file(out + "/scenario_002.binpb"), "old");
  EXPECT_TRUE(std::filesystem::exists(out + "/README.md"));
}

TEST(OriginalImportCli, BadInputExitsTwoAndWritesNothing) {
  const std::string root = original_layout("original_import_bad");
  const std::string in = root + "/scenarios";
  const std::string out = root + "/out";
  // One bad file among good ones: no file at all is written.
  write_file(in + "/data_5.json",
             tiny_json("2", "[[5, 5, 0, 0, 0, 0], [4.9, 5, 0, -2, 0]]"));
  auto r = run_bis("import-original " + in + " --out=" + out);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.output, "bis import-original: " + in +
                          "/data_5.json: human_moves[1]: expected 6 numbers, "
                          "got 5\n");
  EXPECT_EQ(files_under(out), 0u);

  write_file(in + "/data_5.json", "{");
  r = run_bis("import-original " + in + " --out=" + out + " --force");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(
      r.output.rfind(
          "bis import-original: " + in + "/data_5.json: not valid JSON: ", 0),
      0u)
      << r.output;
  EXPECT_EQ(files_under(out), 0u);

  // A misnamed original file is refused rather than skipped.
  std::filesystem::remove(in + "/data_5.json");
  write_file(in + "/data_05.json", tiny_json());
  r = run_bis("import-original " + in + " --out=" + out);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.output, "bis import-original: " + in +
                          "/data_05.json: expected a file named data_K.json "
                          "(K = 0, 1, ..., at most 999999, no leading "
                          "zeros)\n");
  std::filesystem::remove(in + "/data_05.json");

  // No licence: the MIT notice must travel with the files.
  std::filesystem::remove(root + "/LICENSE");
  r = run_bis("import-original " + in + " --out=" + out);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.output, "bis import-original: " + in +
                          "/LICENSE: no such file (the original's LICENSE "
                          "must travel with the converted files; expected it "
                          "in the folder or its parent)\n");
  EXPECT_EQ(files_under(out), 0u);

  // Usage errors.
  r = run_bis("import-original --out=" + out);
  EXPECT_EQ(r.exit_code, 2);
  r = run_bis("import-original " + in);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.output,
            "bis import-original: --out: expected an output folder\n");
  r = run_bis("import-original " + root + "/nowhere --out=" + out);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.output,
            "bis import-original: " + root + "/nowhere: no such folder\n");
  EXPECT_EQ(files_under(out), 0u);
}

}  // namespace
}  // namespace bis::host
