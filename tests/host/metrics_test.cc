// The benchmark's metrics on hand-built traces, expected values worked out
// by hand from REFERENCE.md's definitions.
#include <gtest/gtest.h>

#include <cmath>

#include "metrics/episode_metrics.h"

namespace bis::host {
namespace {

bis::v1::Metrics score(const std::vector<std::pair<double, double>>& frames,
                       bool paper = false) {
  MetricOptions o;
  o.paper_safety = paper;
  EpisodeMetrics m(o);
  for (size_t t = 0; t < frames.size(); ++t)
    m.score_frame(static_cast<int>(t), frames[t].first, frames[t].second);
  bis::v1::Metrics out;
  m.fill(&out, false);
  return out;
}

TEST(Collisions, LongContactCountsOnce) {
  // Frames 0-9 all within safe_dis = 1: one collision.
  std::vector<std::pair<double, double>> f(10, {0.5, 0.0});
  EXPECT_EQ(score(f).collisions(), 1);
  EXPECT_EQ(score(f).collision_frames(), 10);
}

TEST(Collisions, FiveFrameRule) {
  // In collision at frames 0 and 5 (gap 5: not "more than 5") -> 1;
  // then at 11 (gap 6 from 5) -> 2.
  std::vector<std::pair<double, double>> f(12, {3.0, 0.0});
  f[0] = f[5] = f[11] = {0.9, 0.0};
  EXPECT_EQ(score(f).collisions(), 2);
  EXPECT_EQ(score(f).collision_frames(), 3);
}

TEST(Collisions, ExactlySafeDistanceIsNotACollision) {
  EXPECT_EQ(score({{1.0, -1.0}}).collisions(), 0);
}

TEST(Safety, BisCountsOnlyApproachingFramesWithinTwo) {
  // d = 1, d_dot = -2: log(1/2) * 2 = -1.386294...
  // d = 1, d_dot = +2 (receding): 0 under BIS.
  // d = 3, d_dot = -2 (beyond d_s = 2): 0.
  const auto m = score({{1.0, -2.0}, {1.0, 2.0}, {3.0, -2.0}});
  EXPECT_NEAR(m.safety(), 2.0 * std::log(0.5), 1e-15);
}

TEST(Safety, PaperFormulaRewardsReceding) {
  // -sum min(0, log(d/2)) d_dot = -(log(.5) * -2) - (log(.5) * 2) = 0.
  EXPECT_NEAR(score({{1.0, -2.0}, {1.0, 2.0}}, true).safety(), 0.0, 1e-15);
  // One approaching frame at d = 0.5, d_dot = -1: -(log(.25) * -1) = log(.25).
  EXPECT_NEAR(score({{0.5, -1.0}}, true).safety(), std::log(0.25), 1e-15);
}

TEST(Nearest, IsTheMinimum) {
  EXPECT_EQ(score({{3, 0}, {1.25, 0}, {2, 0}}).nearest_distance(), 1.25);
}

TEST(Control, InterventionFractionAndMeanCorrection) {
  EpisodeMetrics m{MetricOptions{}};
  m.add_control(true, 2.0, false);
  m.add_control(false, 0.0, false);
  m.add_control(true, 1.0, true);
  m.add_control(false, 0.0, false);
  m.robot_goal_reached();
  m.robot_goal_reached();
  m.human_goal_reached();
  bis::v1::Metrics out;
  m.fill(&out, false);
  EXPECT_EQ(out.intervention_fraction(), 0.5);
  EXPECT_EQ(out.mean_correction(), 0.75);
  EXPECT_EQ(out.infeasible_frames(), 1);
  EXPECT_EQ(out.efficiency(), 2);
  m.fill(&out, true);  // interactive: the human's goals count too
  EXPECT_EQ(out.efficiency(), 3);
  EXPECT_EQ(out.human_goals(), 1);
}

}  // namespace
}  // namespace bis::host
