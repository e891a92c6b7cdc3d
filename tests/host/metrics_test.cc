// The benchmark's metrics on hand-built traces, expected values worked out
// by hand from the definitions in docs/original-semantics.md, "Metrics".
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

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

// Legacy path: score_frame is score_pair(frame, 0, ...) then end_frame(), and
// gives the single-pair numbers (hand-computed; safety compared exactly,
// in the order the terms are added).
TEST(Legacy, ScoreFrameMatchesHandComputedValues) {
  const auto m = score({{3.0, -1.0},
                        {1.5, -0.5},
                        {0.8, -0.25},
                        {0.6, 0.0},
                        {0.9, 1.0},
                        {2.5, 0.0},
                        {1.2, -2.0}});
  // In collision at frames 2, 3, 4: one contact, three frames.
  EXPECT_EQ(m.collisions(), 1);
  EXPECT_EQ(m.collision_frames(), 3);
  // Approaching within d_s = 2: frames 1, 2, 6 (frame 3 has d_dot = 0).
  double s = 0.0;
  s += std::log(1.5 / 2.0) * 0.5;
  s += std::log(0.8 / 2.0) * 0.25;
  s += std::log(1.2 / 2.0) * 2.0;
  EXPECT_EQ(m.safety(), s);
  EXPECT_EQ(m.nearest_distance(), 0.6);
}

TEST(Legacy, ScoreFrameIsPairZero) {
  EpisodeMetrics m{MetricOptions{}};
  m.score_frame(0, 0.5, -1.0);
  m.score_frame(7, 0.5, -1.0);
  ASSERT_EQ(m.pair_count(), 1);
  EXPECT_EQ(m.pair(0).collisions, 2);
  EXPECT_EQ(m.pair(0).hit_frames, (std::vector<int>{0, 7}));
  EXPECT_EQ(m.collision_frames(), 2);
  EXPECT_EQ(m.safety(), m.pair(0).safety);
  EXPECT_EQ(m.safety(), 2.0 * std::log(0.25));
}

TEST(Legacy, NothingScoredWritesZeros) {
  EpisodeMetrics m{MetricOptions{}};
  bis::v1::Metrics out;
  m.fill(&out, false);
  EXPECT_EQ(m.pair_count(), 0);
  EXPECT_EQ(out.collisions(), 0);
  EXPECT_EQ(out.collision_frames(), 0);
  EXPECT_EQ(out.safety(), 0.0);
  EXPECT_FALSE(std::signbit(out.safety()));
  EXPECT_EQ(out.nearest_distance(), 0.0);
}

// Two pairs, contacts interleaved. Pair 0 is in collision at frames 0, 3, 10;
// pair 1 at frames 2, 3, 4, 6. Per pair the 5-frame rule sees only its own
// frames: pair 0 counts 0 and 10 (3 is within 5 of 0); pair 1 counts 2 (its
// first contact, although inside pair 0's window from frame 0), and 3, 4, 6
// continue it.
class TwoPairs : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::vector<int> hits0 = {0, 3, 10}, hits1 = {2, 3, 4, 6};
    auto in = [](const std::vector<int>& v, int t) {
      return std::find(v.begin(), v.end(), t) != v.end();
    };
    for (int t = 0; t < 12; ++t) {
      m.score_pair(t, 0, in(hits0, t) ? 0.5 : 3.0, 0.0);
      m.score_pair(t, 1, in(hits1, t) ? 0.75 : 4.0, 0.0);
      m.end_frame();
    }
    m.fill(&out, false);
  }
  EpisodeMetrics m{MetricOptions{}};
  bis::v1::Metrics out;
};

TEST_F(TwoPairs, EachPairIsItsOwnContact) {
  ASSERT_EQ(m.pair_count(), 2);
  EXPECT_EQ(m.pair(0).collisions, 2);
  EXPECT_EQ(m.pair(1).collisions, 1);
  EXPECT_EQ(m.pair(0).collision_frames, 3);
  EXPECT_EQ(m.pair(1).collision_frames, 4);
}

TEST_F(TwoPairs, HitFramesSayWhoWasHitAndWhen) {
  EXPECT_EQ(m.pair(0).hit_frames, (std::vector<int>{0, 10}));
  EXPECT_EQ(m.pair(1).hit_frames, (std::vector<int>{2}));
  EXPECT_EQ(m.pair(0).last_collision_frame, 10);
  EXPECT_EQ(m.pair(1).last_collision_frame, 6);
}

TEST_F(TwoPairs, Totals) {
  EXPECT_EQ(out.collisions(), 3);  // 2 + 1
  // Frames 0, 2, 3, 4, 6, 10: frame 3 has both pairs in collision, once.
  EXPECT_EQ(out.collision_frames(), 6);
  EXPECT_EQ(m.collision_frames(), 6);
  EXPECT_EQ(out.nearest_distance(), 0.5);
  EXPECT_EQ(m.pair(0).nearest, 0.5);
  EXPECT_EQ(m.pair(1).nearest, 0.75);
}

TEST(Pairs, ASingleFrameWithBothInCollisionCountsOnce) {
  EpisodeMetrics m{MetricOptions{}};
  m.score_pair(4, 0, 0.5, 0.0);
  m.score_pair(4, 1, 0.5, 0.0);
  m.end_frame();
  m.score_pair(5, 0, 3.0, 0.0);
  m.score_pair(5, 1, 3.0, 0.0);
  m.end_frame();
  EXPECT_EQ(m.collisions(), 2);
  EXPECT_EQ(m.collision_frames(), 1);
  EXPECT_EQ(m.pair(0).hit_frames, (std::vector<int>{4}));
  EXPECT_EQ(m.pair(1).hit_frames, (std::vector<int>{4}));
}

TEST(Pairs, SafetyIsPairZeroThenTheOthersInOrder) {
  EpisodeMetrics m{MetricOptions{}};
  // Pair 0 approaches at 1.0 and 1.5, pair 1 at 0.5, pair 2 recedes (0
  // under BIS), pair 3 approaches beyond d_s (0).
  m.score_pair(0, 0, 1.0, -2.0);
  m.score_pair(0, 1, 0.5, -1.0);
  m.score_pair(0, 2, 1.0, 3.0);
  m.score_pair(0, 3, 2.5, -1.0);
  m.end_frame();
  m.score_pair(1, 0, 1.5, -0.5);
  m.score_pair(1, 1, 1.9, 0.0);
  m.score_pair(1, 2, 1.0, 3.0);
  m.score_pair(1, 3, 2.5, -1.0);
  m.end_frame();
  double p0 = 0.0;
  p0 += std::log(0.5) * 2.0;
  p0 += std::log(0.75) * 0.5;
  const double p1 = 0.0 + std::log(0.25) * 1.0;
  EXPECT_EQ(m.pair(0).safety, p0);
  EXPECT_EQ(m.pair(1).safety, p1);
  EXPECT_EQ(m.pair(2).safety, 0.0);
  EXPECT_EQ(m.pair(3).safety, 0.0);
  double total = p0;
  total += p1;
  total += 0.0;
  total += 0.0;
  EXPECT_EQ(m.safety(), total);
  bis::v1::Metrics out;
  m.fill(&out, false);
  EXPECT_EQ(out.safety(), total);
  // Only pair 1 at d = 0.5 (d = 1 is not < safe_dis).
  EXPECT_EQ(out.collisions(), 1);
  EXPECT_EQ(out.collision_frames(), 1);
  EXPECT_EQ(out.nearest_distance(), 0.5);
}

TEST(Pairs, PaperFormulaPerPair) {
  MetricOptions o;
  o.paper_safety = true;
  EpisodeMetrics m(o);
  m.score_pair(0, 0, 1.0, 2.0);   // receding: -(log(.5) * 2) > 0
  m.score_pair(0, 1, 0.5, -1.0);  // approaching: -(log(.25) * -1) < 0
  m.end_frame();
  EXPECT_EQ(m.pair(0).safety, -(std::log(0.5) * 2.0));
  EXPECT_EQ(m.pair(1).safety, 0.0 - std::log(0.25) * -1.0);
  EXPECT_EQ(m.safety(), m.pair(0).safety + m.pair(1).safety);
}

TEST(Pairs, ANeverScoredPairHasNoMetrics) {
  EpisodeMetrics m{MetricOptions{}};
  m.score_pair(0, 2, 1.5, 0.0);  // pairs 0 and 1 exist, unscored
  m.end_frame();
  ASSERT_EQ(m.pair_count(), 3);
  EXPECT_EQ(m.pair(0).collisions, 0);
  EXPECT_TRUE(m.pair(0).hit_frames.empty());
  EXPECT_EQ(m.pair(0).nearest, std::numeric_limits<double>::infinity());
  EXPECT_EQ(m.nearest_distance(), 1.5);
  EXPECT_THROW(m.score_pair(1, -1, 1.0, 0.0), std::invalid_argument);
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
