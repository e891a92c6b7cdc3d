// Every bundled experiment (the leaderboard's tracks and the examples of
// scenarios/) plans without an error, so a typo in a track file fails here
// and not after a user's minutes of sweeping; and the efficiency track holds
// the comparison its comment promises.
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <set>
#include <string>

#include "experiment/experiment_plan.h"
#include "loader/plugin_registry.h"
#include "run/run_plan.h"

namespace bis::host {
namespace {

namespace fs = std::filesystem;

class BundledExperiments : public ::testing::Test {
 protected:
  void SetUp() override {
    registry_.load_directory(std::string(BIS_BUILD_DIR) + "/lib/bis/plugins");
  }
  PluginRegistry registry_;
};

TEST_F(BundledExperiments, EveryOnePlans) {
  int count = 0;
  for (const auto& entry :
       fs::directory_iterator(std::string(BIS_SOURCE_DIR) + "/scenarios")) {
    if (entry.path().extension() != ".experiment") continue;
    SCOPED_TRACE(entry.path().string());
    const RunPlan plan = load_experiment(entry.path(), registry_);
    EXPECT_GT(plan.configs.size(), 0u);
    EXPECT_GT(plan.scenarios.size(), 0u);
    ++count;
  }
  EXPECT_GE(count, 8);
}

// Each of ssa, sss and bfm on arm4dof and scara in three versions over the
// same grids: the weighted version (a diagonal metric) and nullspace with
// the grids of its base (times its eps axis on the arm), in the metric the
// comment states.
TEST_F(BundledExperiments, TheEfficiencyTrackComparesEachMethodInThreeMetrics) {
  const RunPlan plan = load_experiment(
      std::string(BIS_SOURCE_DIR) + "/scenarios/efficiency.experiment",
      registry_);
  std::map<std::string, int> per;  // robot/label -> configurations
  for (const ConfigSpec& c : plan.configs) {
    const std::string label =
        c.label.empty() ? std::string(c.controller->name()) : c.label;
    ++per[std::string(c.robot->name()) + "/" + label];
    if (label.find("_weighted") != std::string::npos) {
      bool diagonal = false;
      for (const auto& e : c.controller_params.entries())
        diagonal |= e.name == "metric" && e.choice == "diagonal";
      EXPECT_TRUE(diagonal) << label;
    }
  }
  for (const char* m : {"ssa", "sss", "bfm"}) {
    const std::string base = m;
    EXPECT_GT(per["arm4dof/" + base], 0) << m;
    EXPECT_EQ(per["arm4dof/" + base + "_weighted"], per["arm4dof/" + base]);
    EXPECT_EQ(per["arm4dof/nullspace_" + base], 3 * per["arm4dof/" + base])
        << "three values of eps on the arm";
    EXPECT_EQ(per["scara/" + base + "_weighted"], per["scara/" + base]);
    EXPECT_EQ(per["scara/nullspace_" + base], per["scara/" + base]);
  }
}

}  // namespace
}  // namespace bis::host
