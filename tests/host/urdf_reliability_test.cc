// URDF files that once gave a wrong model (a collision body left out) or
// crashed every command (loops, long names, deep nesting) stop `bis` with
// one line naming the file and the element, exit 2, no signal: through
// --urdf and through BIS_URDF, for `bis plugins` and `bis run`.
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <string>

#include "support/command.hpp"

namespace bis::test {
using bis::testing::CommandResult;
using bis::testing::run_bis;
using bis::testing::run_command;
using bis::testing::scratch_dir;
namespace {

const std::string kFixtures =
    std::string(BIS_SOURCE_DIR) + "/tests/fixtures/urdf/";

int lines(const std::string& text) {
  int n = 0;
  for (const char c : text) n += c == '\n';
  return n;
}

// The first 400 characters of the output, for failure messages (a crash's
// output, or a 50,000-character name, would be long).
std::string head(const std::string& text) { return text.substr(0, 400); }

void expect_one_line_exit_2(const CommandResult& r, const std::string& file,
                            const std::string& element) {
  EXPECT_EQ(r.exit_code, 2) << head(r.output);
  EXPECT_EQ(lines(r.output), 1) << head(r.output);
  EXPECT_LT(r.output.size(), 1000u) << head(r.output);
  EXPECT_NE(r.output.find(file), std::string::npos) << head(r.output);
  EXPECT_NE(r.output.find(element), std::string::npos) << head(r.output);
}

// Through --urdf, for both commands, and through BIS_URDF, where the
// built-in robots are what the command asks for.
void expect_refused(const std::string& file, const std::string& element) {
  for (const char* command : {"plugins", "run --robot=ur5e --controller=ssa"})
    expect_one_line_exit_2(run_bis(std::string(command) + " --urdf=" + file),
                           file, element);
  expect_one_line_exit_2(run_command("BIS_URDF=" + file + " " + BIS_BINARY +
                                     " run --robot=arm4dof --controller=ssa"),
                         file, element);
}

std::string arm_with(const std::string& from, const std::string& to) {
  std::ifstream in(kFixtures + "missing_tip.urdf", std::ios::binary);
  std::string bytes(std::istreambuf_iterator<char>(in), {});
  bytes.replace(bytes.find(from), from.size(), to);
  return bytes;
}

std::string write(const std::string& dir, const std::string& name,
                  const std::string& bytes) {
  const std::string path = dir + "/" + name;
  std::ofstream(path, std::ios::binary) << bytes;
  return path;
}

TEST(UrdfCliReliability, BadValuesAreRefused) {
  // urdfdom read nan_radius.urdf without link2's body: `ssa` then saw no
  // collision where the intact arm has them.
  expect_refused(kFixtures + "nan_radius.urdf", "radius [nan]");
  expect_refused(kFixtures + "negative_radius.urdf",
                 "link 'link2': <cylinder radius>");
  expect_refused(kFixtures + "nan_mass.urdf", "mass");
}

TEST(UrdfCliReliability, FormatCharactersInValuesAreRefused) {
  const std::string dir = scratch_dir("urdf_cli_reliability_format");
  expect_refused(write(dir, "format.urdf",
                       arm_with("radius=\"0.05\"",
                                "radius=\"%s%s%s%s%s%s%s%s%s%s%s%s%n\"")),
                 "<cylinder radius> contains '%'");
}

TEST(UrdfCliReliability, LoopsAreRefused) {
  expect_refused(kFixtures + "kinematic_loop.urdf", "joint 'loop_joint'");
  expect_refused(kFixtures + "self_loop.urdf", "joint 'self_joint'");
  expect_refused(kFixtures + "joint_cycle.urdf", "joint 'cycle_ab'");
}

TEST(UrdfCliReliability, LongNamesAndDeepNestingAreRefused) {
  const std::string dir = scratch_dir("urdf_cli_reliability");
  expect_refused(
      write(dir, "long_name.urdf",
            arm_with("<link name=\"flange\"/>",
                     "<link name=\"" + std::string(50000, 'a') + "\"/>")),
      "<link name> has 50000 characters");
  std::string deep;
  for (int k = 0; k < 50000; ++k) deep += "<x>";
  for (int k = 0; k < 50000; ++k) deep += "</x>";
  expect_refused(
      write(dir, "deep.urdf", arm_with("<link name=\"flange\"/>", deep)),
      "nested deeper than 100");
}

}  // namespace
}  // namespace bis::test
