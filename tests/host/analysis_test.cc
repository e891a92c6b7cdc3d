// Trade-off frontier, hybrid scores, areas and ranking on small hand-worked
// point sets.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "analysis/frontier.h"
#include "analysis/hybrid_score.h"
#include "analysis/method_analysis.h"
#include "analysis/method_points.h"
#include "analysis/score_table.h"
#include "run/run_plan.h"

namespace bis::host {
namespace {

using bis::v1::ResultFile;

TradeoffPoint pt(double safety, double efficiency, int configuration = -1) {
  TradeoffPoint p;
  p.safety = safety;
  p.efficiency = efficiency;
  p.configuration = configuration;
  p.episodes = 30;
  return p;
}

std::vector<std::pair<double, double>> coords(
    const std::vector<TradeoffPoint>& points) {
  std::vector<std::pair<double, double>> out;
  for (const auto& p : points) out.emplace_back(p.safety, p.efficiency);
  return out;
}

using Coords = std::vector<std::pair<double, double>>;

// The worked example. Hull slopes from T: A->B -1/4, B->C -3/2, C->R -5/3
// (decreasing, so all are corners); D(-2, 2) lies below C-R (2.67 there),
// H(-5, 7.5) is exactly on B-C, F is inside, G is left of T (on the upper
// hull, but not its upper-right part).
std::vector<TradeoffPoint> worked_example() {
  return {pt(-6, 9, 0),   pt(-2, 2, 1), pt(-10, 10, 2), pt(-7, 5, 3),
          pt(-5, 7.5, 4), pt(-1, 1, 5), pt(-12, 4, 6),  pt(-4, 6, 7)};
}

TEST(Frontier, WorkedExampleHasTheHandComputedCorners) {
  const auto f = upper_right_frontier(worked_example());
  EXPECT_EQ(coords(f), (Coords{{-10, 10}, {-6, 9}, {-4, 6}, {-1, 1}}));
  ASSERT_EQ(f.size(), 4u);
  EXPECT_EQ(f[0].configuration, 2);
  EXPECT_EQ(f[1].configuration, 0);
  EXPECT_EQ(f[2].configuration, 7);
  EXPECT_EQ(f[3].configuration, 5);
}

TEST(Frontier, EmptyAndSinglePoint) {
  EXPECT_TRUE(upper_right_frontier({}).empty());
  const auto f = upper_right_frontier({pt(-3, 5, 9)});
  EXPECT_EQ(coords(f), (Coords{{-3, 5}}));
  EXPECT_EQ(f[0].configuration, 9);
}

TEST(Frontier, CollinearPointsKeepOnlyTheEnds) {
  EXPECT_EQ(coords(upper_right_frontier({pt(-2, 2), pt(-3, 3), pt(-1, 1)})),
            (Coords{{-3, 3}, {-1, 1}}));
  // Same safety: only the most efficient counts. Same efficiency: only the
  // safest.
  EXPECT_EQ(coords(upper_right_frontier({pt(-2, 1), pt(-2, 3), pt(-2, 2)})),
            (Coords{{-2, 3}}));
  EXPECT_EQ(coords(upper_right_frontier({pt(-3, 2), pt(-1, 2), pt(-2, 2)})),
            (Coords{{-1, 2}}));
}

TEST(Frontier, TiesAtTheEndsAndDuplicates) {
  // Two share the top efficiency: T is the safer one. Two share the best
  // safety: R is the more efficient one. A duplicate keeps the first index.
  const auto f =
      upper_right_frontier({pt(-8, 10, 0), pt(-5, 10, 1), pt(-2, 1, 2),
                            pt(-2, 3, 3), pt(-5, 10, 4)});
  EXPECT_EQ(coords(f), (Coords{{-5, 10}, {-2, 3}}));
  EXPECT_EQ(f[0].configuration, 1);
  EXPECT_EQ(f[1].configuration, 3);
}

TEST(Frontier, APointDominatingAllIsTheWholeFrontier) {
  EXPECT_EQ(coords(upper_right_frontier(
                {pt(-5, 3), pt(-1, 10), pt(-3, 8), pt(-9, 9.5)})),
            (Coords{{-1, 10}}));
}

TEST(Frontier, EfficiencyAtInterpolatesAndExtends) {
  const auto f = upper_right_frontier(worked_example());
  EXPECT_DOUBLE_EQ(frontier_efficiency_at(f, -20), 10);  // left: first
  EXPECT_DOUBLE_EQ(frontier_efficiency_at(f, -8), 9.5);  // on A-B
  EXPECT_DOUBLE_EQ(frontier_efficiency_at(f, -5), 7.5);  // on B-C
  EXPECT_DOUBLE_EQ(frontier_efficiency_at(f, -1), 1);    // last vertex
  EXPECT_DOUBLE_EQ(frontier_efficiency_at(f, -0.5), 0);  // safer than all
  EXPECT_DOUBLE_EQ(frontier_efficiency_at({}, -3), 0);
}

TEST(Frontier, AreaIsTheSumOfTrapezoids) {
  const auto f = upper_right_frontier(worked_example());
  // [-10,-6]: 38, [-6,-4]: 15, [-4,-1]: 10.5, [-1,0]: 0.
  EXPECT_DOUBLE_EQ(frontier_area(f, -10, 0), 63.5);
  // From -5 (E = 7.5): 6.75 + 10.5.
  EXPECT_DOUBLE_EQ(frontier_area(f, -5, 0), 17.25);
  // Left of the first vertex the curve stays at 10: 2 * 10 more.
  EXPECT_DOUBLE_EQ(frontier_area(f, -12, 0), 83.5);
  EXPECT_DOUBLE_EQ(frontier_area(f, -10, -6), 38);
  EXPECT_DOUBLE_EQ(frontier_area(f, 0, 0), 0);
  EXPECT_DOUBLE_EQ(frontier_area(f, 0, -1), 0);
  EXPECT_DOUBLE_EQ(frontier_area({}, -10, 0), 0);
  // A single point: its efficiency up to its own safety, 0 after.
  const auto one = upper_right_frontier({pt(-3, 5)});
  EXPECT_DOUBLE_EQ(frontier_area(one, -5, 0), 10);
  EXPECT_DOUBLE_EQ(frontier_area(one, -3, 0), 0);
}

// A configuration with 30 episodes, its aggregate computed from them by the
// platform's own compute_aggregates.
int add_configuration(ResultFile* r, const std::string& robot,
                      const std::string& label, double efficiency,
                      double safety, int collision_episodes, int failed = 0) {
  const int c = r->configurations_size();
  auto* cfg = r->add_configurations();
  cfg->set_id(robot + "/" + label + "{" + std::to_string(c) + "}");
  cfg->set_robot(robot);
  cfg->set_controller(label);
  for (int e = 0; e < 30; ++e) {
    auto* ep = r->add_episodes();
    ep->set_configuration(c);
    ep->set_scenario("s" + std::to_string(e));
    ep->set_status(e < failed ? bis::v1::Episode::FAILED
                              : bis::v1::Episode::OK);
    ep->mutable_metrics()->set_efficiency(efficiency);
    ep->mutable_metrics()->set_safety(safety);
    ep->mutable_metrics()->set_collisions(e < collision_episodes ? 1 : 0);
  }
  return c;
}

TEST(HybridScore, OneCollisionIn30EpisodesPassesTwoFail) {
  ResultFile r;
  add_configuration(&r, "ball3d", "ssa", 20, -1, 2);  // 2/30 = 0.067
  const int one = add_configuration(&r, "ball3d", "ssa", 15, -2, 1);  // 0.033
  const int zero = add_configuration(&r, "ball3d", "ssa", 10, -3, 0);
  compute_aggregates(&r);
  const auto methods = group_by_method(r);
  ASSERT_EQ(methods.size(), 1u);
  ASSERT_EQ(methods[0].points.size(), 3u);
  EXPECT_DOUBLE_EQ(methods[0].points[1].collisions, 1.0 / 30);
  const auto bis = hybrid_score(methods[0].points, HybridRule::kBis);
  ASSERT_TRUE(bis.value.has_value());
  EXPECT_EQ(*bis.value, 15);
  EXPECT_EQ(bis.configuration, one);
  const auto strict = hybrid_score(methods[0].points, HybridRule::kStrict);
  ASSERT_TRUE(strict.value.has_value());
  EXPECT_EQ(*strict.value, 10);
  EXPECT_EQ(strict.configuration, zero);
}

TEST(HybridScore, NullWhenNothingQualifies) {
  EXPECT_FALSE(hybrid_score({}, HybridRule::kBis).value.has_value());
  auto p = pt(-1, 9, 0);
  p.collisions = 0.05;  // not strictly below the threshold
  const auto s = hybrid_score({p}, HybridRule::kBis);
  EXPECT_FALSE(s.value.has_value());
  EXPECT_EQ(s.configuration, -1);
}

TEST(HybridScore, FailedEpisodesDisqualify) {
  ResultFile r;
  add_configuration(&r, "ball3d", "ssa", 20, -1, 0, /*failed=*/1);
  const int ok = add_configuration(&r, "ball3d", "ssa", 12, -1, 0);
  compute_aggregates(&r);
  const auto points = group_by_method(r)[0].points;
  EXPECT_EQ(points[0].failed, 1);
  EXPECT_EQ(points[0].episodes, 29);
  const auto s = hybrid_score(points, HybridRule::kBis);
  EXPECT_EQ(s.value, 12);
  EXPECT_EQ(s.configuration, ok);
}

TEST(HybridScore, TiesPreferSaferThenFewerCollisionsThenFirst) {
  auto a = pt(-3, 10, 0), b = pt(-2, 10, 1), c = pt(-2, 10, 2),
       d = pt(-2, 10, 3);
  b.collisions = 0.03;
  c.collisions = 0.01;
  d.collisions = 0.01;
  EXPECT_EQ(hybrid_score({a, b, c, d}, HybridRule::kBis).configuration, 2);
}

TEST(GroupByMethod, LabelsOrderAndLeftOutConfigurations) {
  ResultFile r;
  for (auto [robot, controller, label] :
       {std::tuple{"ball3d", "ssa", ""}, std::tuple{"ball3d", "sss", "sss-b"},
        std::tuple{"unicycle", "ssa", ""}, std::tuple{"ball3d", "ssa", ""}}) {
    auto* c = r.add_configurations();
    c->set_robot(robot);
    c->set_controller(controller);
    c->set_controller_label(label);
  }
  auto* agg = r.add_aggregates();
  agg->set_configuration(3);
  agg->set_episodes(30);
  agg->mutable_mean()->set_efficiency(7);
  agg = r.add_aggregates();
  agg->set_configuration(1);  // no OK episode: no point
  agg->set_failed(30);
  const auto m = group_by_method(r);
  ASSERT_EQ(m.size(), 3u);
  EXPECT_EQ(m[0].robot, "ball3d");
  EXPECT_EQ(m[0].controller_label, "ssa");
  ASSERT_EQ(m[0].points.size(), 1u);
  EXPECT_EQ(m[0].points[0].configuration, 3);
  EXPECT_EQ(m[0].points[0].efficiency, 7);
  EXPECT_EQ(m[1].controller_label, "sss-b");
  EXPECT_TRUE(m[1].points.empty());
  EXPECT_EQ(m[2].robot, "unicycle");
  EXPECT_TRUE(m[2].points.empty());
}

TEST(GroupByMethod, BadAggregateIndexNamesTheField) {
  ResultFile r;
  r.add_configurations()->set_robot("ball3d");
  r.add_aggregates()->set_configuration(4);
  try {
    group_by_method(r);
    FAIL() << "expected AnalysisError";
  } catch (const AnalysisError& e) {
    EXPECT_EQ(std::string(e.what()),
              "aggregates[0].configuration: 4 is out of range (1 "
              "configurations)");
  }
  r.mutable_aggregates(0)->set_configuration(0);
  r.add_aggregates()->set_configuration(0);
  EXPECT_THROW(group_by_method(r), AnalysisError);
}

TEST(AnalyzeResults, CommonRangeStartsAtTheLargestFirstVertex) {
  ResultFile r;
  // ssa: frontier (-10, 10), (-6, 9), (-4, 6), (-1, 1) as in the worked
  // example (collisions 0 everywhere).
  for (const auto& p : worked_example())
    add_configuration(&r, "ball3d", "ssa", p.efficiency, p.safety, 0);
  // sss: one point (-5, 4); its first vertex, -5, is the larger.
  add_configuration(&r, "ball3d", "sss", 4, -5, 3);
  // pfm on another robot only.
  add_configuration(&r, "unicycle", "pfm", 2, -2, 0);
  compute_aggregates(&r);
  const auto robots = analyze_results(r);
  ASSERT_EQ(robots.size(), 2u);
  const auto& ball = robots[0];
  EXPECT_EQ(ball.robot, "ball3d");
  EXPECT_EQ(ball.safety_lo, -5);
  EXPECT_EQ(ball.safety_hi, 0);
  ASSERT_EQ(ball.methods.size(), 2u);
  EXPECT_EQ(ball.methods[0].frontier.size(), 4u);
  EXPECT_DOUBLE_EQ(*ball.methods[0].frontier_area, 17.25);
  EXPECT_DOUBLE_EQ(*ball.methods[1].frontier_area, 0);
  EXPECT_EQ(ball.methods[0].hybrid.value, 10);
  EXPECT_EQ(ball.methods[0].hybrid.configuration, 2);
  EXPECT_FALSE(ball.methods[1].hybrid.value.has_value());
  const auto& uni = robots[1];
  EXPECT_EQ(uni.safety_lo, -2);
  EXPECT_DOUBLE_EQ(*uni.methods[0].frontier_area, 0);
}

TEST(ScoreTable, ModelsByMethodsWithAnAllNullColumn) {
  ResultFile r;
  add_configuration(&r, "ball3d", "ssa", 10, -1, 0);
  add_configuration(&r, "ball3d", "pfm", 30, -9, 5);  // never qualifies
  add_configuration(&r, "ball3d", "sss", 12, -1, 1);  // BIS yes, strict no
  add_configuration(&r, "unicycle", "pfm", 30, -9, 9);
  add_configuration(&r, "unicycle", "ssa", 8, -1, 0);
  compute_aggregates(&r);
  const auto robots = analyze_results(r);
  const auto table = hybrid_score_table(robots, HybridRule::kBis);
  EXPECT_EQ(table.models, (std::vector<std::string>{"ball3d", "unicycle"}));
  EXPECT_EQ(table.methods, (std::vector<std::string>{"ssa", "pfm", "sss"}));
  using Row = std::vector<std::optional<double>>;
  ASSERT_EQ(table.scores.size(), 2u);
  EXPECT_EQ(table.scores[0], (Row{10, std::nullopt, 12}));
  EXPECT_EQ(table.scores[1], (Row{8, std::nullopt, std::nullopt}));
  const auto ranks = rank_table(table);
  EXPECT_EQ(ranks[0],
            (std::vector<Rank>{Rank::kSecond, Rank::kNone, Rank::kBest}));
  EXPECT_EQ(ranks[1],
            (std::vector<Rank>{Rank::kBest, Rank::kNone, Rank::kNone}));
  const auto strict = hybrid_score_table(robots, HybridRule::kStrict);
  EXPECT_EQ(strict.scores[0], (Row{10, std::nullopt, std::nullopt}));
}

TEST(ScoreTable, DenseRanksWithTies) {
  using R = Rank;
  EXPECT_EQ(
      rank_row({5, 7, 7, std::nullopt, 3}),
      (std::vector<R>{R::kSecond, R::kBest, R::kBest, R::kNone, R::kNone}));
  EXPECT_EQ(rank_row({4, 4}), (std::vector<R>{R::kBest, R::kBest}));
  EXPECT_EQ(rank_row({std::nullopt, std::nullopt}),
            (std::vector<R>{R::kNone, R::kNone}));
  EXPECT_EQ(rank_row({1, 3, 2, 2}),
            (std::vector<R>{R::kNone, R::kBest, R::kSecond, R::kSecond}));
  EXPECT_TRUE(rank_row({}).empty());
}

}  // namespace
}  // namespace bis::host
