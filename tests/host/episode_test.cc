// Whole episodes through the host library: the unified framework checked on
// every frame of real traces, and the interactive human.
#include <gtest/gtest.h>

#include <cmath>

#include "bis/unified.hpp"
#include "loader/plugin_registry.h"
#include "run/execute.h"
#include "scenario/scenario_set.h"

namespace bis::host {
namespace {

class Episodes : public ::testing::Test {
 protected:
  void SetUp() override {
    registry_.load_directory(std::string(BIS_BUILD_DIR) + "/lib/bis/plugins");
    scenarios_ = load_scenarios(
        std::string(BIS_SOURCE_DIR) + "/scenarios/smoke", ScenarioRules{});
  }
  bis::v1::ResultFile run(const std::string& robot,
                          const std::string& controller,
                          bool interactive = false) {
    RunPlan plan;
    ConfigSpec c;
    c.robot = &registry_.get(robot, BIS_KIND_ROBOT);
    c.controller = &registry_.get(controller, BIS_KIND_CONTROLLER);
    plan.configs.push_back(c);
    plan.scenarios = scenarios_;
    plan.options.trace = true;
    plan.options.interactive = interactive;
    if (interactive) {
      plan.human = default_human(registry_);
      plan.options_message.set_human_mode(bis::v1::Options::INTERACTIVE);
    }
    return execute(plan, 2, nullptr);
  }
  PluginRegistry registry_;
  std::vector<LoadedScenario> scenarios_;
};

// Theorem 1 on every frame of real episodes: the recorded control
// decomposes with beta = 0 and alpha equal to the method's closed form.
TEST_F(Episodes, TracesSatisfyTheoremOneOnEveryFrame) {
  struct Method {
    const char* name;
    double gain;  // c1 or c2 at their defaults
  };
  for (const char* robot : {"ball3d", "unicycle", "scara", "arm4dof"}) {
    for (const Method m :
         {Method{"pfm", 3.0}, Method{"sma", 10.0}, Method{"ssa", 0},
          Method{"bfm", 0}, Method{"sss", 0}}) {
      const auto result = run(robot, m.name);
      int checked = 0, corrected = 0;
      for (const auto& e : result.episodes()) {
        ASSERT_EQ(e.status(), bis::v1::Episode::OK) << e.reason();
        const auto& t = e.trace();
        for (uint32_t f = 0; f < t.frame_count(); ++f) {
          Decomposition d;
          d.mu = t.mu(f);
          d.gamma = t.gamma(f);
          d.alpha = t.alpha(f);
          d.beta = t.beta(f);
          d.indicator_a = t.indicator_a(f);
          d.indicator_b = t.indicator_b(f);
          double expected = 0;
          const std::string n = m.name;
          if (n == "pfm") expected = pfm_alpha(d, m.gain);
          if (n == "sma") expected = sma_alpha(d, m.gain);
          if (n == "ssa") expected = ssa_alpha(d);
          if (n == "bfm") expected = bfm_alpha(d);
          if (n == "sss") expected = sss_alpha(d);
          const double scale =
              std::max({1.0, std::abs(d.alpha), std::abs(expected)});
          ASSERT_LE(std::abs(d.alpha - expected), 1e-9 * scale)
              << robot << " " << n << " " << e.scenario() << " frame " << f;
          ASSERT_LE(std::abs(d.beta), 1e-9 * scale)
              << robot << " " << n << " frame " << f;
          ++checked;
          if (t.intervened(f)) ++corrected;
        }
      }
      EXPECT_EQ(checked, 4 * 200);
      // The check covers frames where the method acted, not just u = u0.
      EXPECT_GT(corrected, 0) << robot << " " << m.name;
    }
  }
}

TEST_F(Episodes, InteractiveHumanActsAndItsGoalsCount) {
  const auto passive = run("ball3d", "ssa");
  const auto interactive = run("ball3d", "ssa", true);
  double human_goals = 0;
  for (int i = 0; i < interactive.episodes_size(); ++i) {
    const auto& e = interactive.episodes(i);
    ASSERT_EQ(e.status(), bis::v1::Episode::OK) << e.reason();
    EXPECT_EQ(e.metrics().efficiency(),
              e.metrics().robot_goals() + e.metrics().human_goals());
    human_goals += e.metrics().human_goals();
    // The human is simulated, not replayed: its path departs from the
    // recording (same start, its own noise and safety controller).
    const auto& a = e.trace().human_state();
    const auto& b = passive.episodes(i).trace().human_state();
    ASSERT_EQ(a.size(), b.size());
    EXPECT_EQ(a[0], b[0]);
    double gap = 0;
    for (int k = 0; k < a.size(); ++k)
      gap = std::max(gap, std::abs(a[k] - b[k]));
    EXPECT_GT(gap, 1e-3);
  }
  EXPECT_GT(human_goals, 0);
  for (const auto& e : passive.episodes())
    EXPECT_EQ(e.metrics().efficiency(), e.metrics().robot_goals());
}

}  // namespace
}  // namespace bis::host
