// Defaults that work: a user's small URDF arm (tests/fixtures/urdf/
// desk_arm.urdf, not a bundled robot) in the world scaled by 0.1
// (scenarios/arms, length_scale 0.1) with nothing but its placement given.
// Its reference gains follow from its reach and limits (urdf_arm.hpp), and
// ssa's d_min, k and eta from the scenario's length_scale (bis::LengthParam),
// so that ssa keeps the arm moving (at least half the goals of the
// pass-through baseline) and away from the human (fewer collisions). Before
// either rule the arm reached 0.05 goals per episode without a safety
// controller and none with ssa, which froze it.
#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

#include "support/command.hpp"

namespace bis::test {
using bis::testing::CommandResult;
using bis::testing::run_bis;
using bis::testing::scratch_dir;
namespace {

const std::string kArm =
    std::string(BIS_SOURCE_DIR) + "/tests/fixtures/urdf/desk_arm.urdf";

struct Means {
  double efficiency = -1, collisions = -1;
};

// The means per episode of `controller` (with `params`) on the arm.
Means run_arm(const std::string& controller, const std::string& params = "") {
  // A folder per test and run: ctest runs the tests of this file in
  // parallel, and scratch_dir empties the folder it gives.
  static int runs = 0;
  const std::string out =
      scratch_dir(
          "urdf_defaults_" +
          std::string(
              ::testing::UnitTest::GetInstance()->current_test_info()->name()) +
          "_" + std::to_string(runs++)) +
      "/" + controller + ".binpb";
  const CommandResult r = run_bis(
      "run --urdf=" + kArm + " --robot=desk_arm --scenario=" + BIS_SOURCE_DIR +
      "/scenarios/arms --robot_param=base_x=-0.4 "
      "--robot_param=base_y=-0.4 --controller=" +
      controller + " " + params + " --force --out=" + out);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  const CommandResult csv =
      run_bis("export " + out + " --table=aggregates --format=csv");
  EXPECT_EQ(csv.exit_code, 0) << csv.output;
  std::istringstream lines(csv.output);
  std::string header, row;
  std::getline(lines, header);
  std::getline(lines, row);
  auto split = [](const std::string& line) {
    std::vector<std::string> cells;
    std::string cell;
    bool quoted = false;
    for (const char c : line) {
      if (c == '"') {
        quoted = !quoted;
      } else if (c == ',' && !quoted) {
        cells.push_back(cell);
        cell.clear();
      } else {
        cell += c;
      }
    }
    cells.push_back(cell);
    return cells;
  };
  const auto names = split(header), values = split(row);
  Means m;
  for (size_t i = 0; i < names.size() && i < values.size(); ++i) {
    if (names[i] == "efficiency") m.efficiency = std::stod(values[i]);
    if (names[i] == "collisions") m.collisions = std::stod(values[i]);
  }
  return m;
}

TEST(UrdfDefaults, SsaOnAUsersArmInTheScaledWorldReachesGoalsSafely) {
  const Means none = run_arm("none");
  const Means ssa = run_arm("ssa");
  // The baseline moves: the gains from the arm's own limits reach goals.
  EXPECT_GE(none.efficiency, 1.0);
  EXPECT_GE(ssa.efficiency, 0.5 * none.efficiency)
      << "ssa " << ssa.efficiency << " goals, none " << none.efficiency;
  EXPECT_LT(ssa.collisions, none.collisions)
      << "ssa " << ssa.collisions << ", none " << none.collisions;
}

// Given values are never scaled: ssa with the paper's d_min, k and eta
// given explicitly behaves as its unscaled defaults did, and freezes the
// arm in the small world (phi = 4 - d^2 - 2 d_dot stays positive there).
TEST(UrdfDefaults, GivenParametersAreNotScaled) {
  const Means paper =
      run_arm("ssa", "--param d_min=2 --param k=2 --param eta=10");
  const Means scaled = run_arm("ssa");
  EXPECT_LT(paper.efficiency, 0.5 * scaled.efficiency)
      << "paper-size " << paper.efficiency << ", scaled " << scaled.efficiency;
}

}  // namespace
}  // namespace bis::test
