// The degradation of a method under a disturbance ladder: means, the
// increase paired scenario by scenario, bootstrap intervals recomputed
// from the same resamples, and failed episodes left out rather than read
// as collision-free.
#include "analysis/degradation.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

#include "analysis/resampling.h"
#include "analysis/worst_case.h"
#include "report/robustness_page.h"
#include "report/svg.h"

namespace bis::host {
namespace {

// One method under measurement_delay_frames 0, 2 and 5, on four scenarios:
// collisions[v][s] per episode (one replication).
bis::v1::ResultFile ladder_result(
    const std::vector<std::vector<double>>& collisions) {
  bis::v1::ResultFile r;
  const int S = static_cast<int>(collisions[0].size());
  for (int s = 0; s < S; ++s) r.add_scenarios("s" + std::to_string(s));
  const double values[] = {0, 2, 5};
  for (size_t v = 0; v < collisions.size(); ++v) {
    auto* c = r.add_configurations();
    c->set_robot("ball3d");
    c->set_controller("ssa");
    c->set_controller_label("ssa");
    if (values[v] > 0)
      c->mutable_disturbances()->set_measurement_delay_frames(values[v]);
    for (int s = 0; s < S; ++s) {
      auto* e = r.add_episodes();
      e->set_configuration(static_cast<uint32_t>(v));
      e->set_scenario("s" + std::to_string(s));
      e->set_status(bis::v1::Episode::OK);
      e->mutable_metrics()->set_collisions(collisions[v][s]);
      e->mutable_metrics()->set_efficiency(10 - collisions[v][s]);
    }
  }
  return r;
}

TEST(Degradation, MeansIncreasesAndIntervalsFromTheSameResamples) {
  const std::vector<std::vector<double>> c = {
      {0, 1, 0, 3}, {1, 1, 2, 3}, {4, 2, 2, 8}};
  const auto rows =
      degradation_rows(ladder_result(c), "measurement_delay_frames", 500, 7);
  ASSERT_EQ(rows.size(), 1u);
  const DegradationRow& row = rows[0];
  EXPECT_EQ(row.scenarios, 4);
  ASSERT_EQ(row.levels.size(), 3u);
  EXPECT_DOUBLE_EQ(row.levels[0].collisions, 1.0);
  EXPECT_DOUBLE_EQ(row.levels[1].collisions, 7.0 / 4);
  EXPECT_DOUBLE_EQ(row.levels[2].collisions, 4.0);
  EXPECT_DOUBLE_EQ(row.levels[2].increase, 3.0);
  EXPECT_DOUBLE_EQ(row.levels[0].increase, 0.0);
  EXPECT_DOUBLE_EQ(row.levels[2].efficiency, 6.0);
  // Recomputed from the scenario resamples: the percentile interval of the
  // resampled means of the paired differences.
  const std::vector<double> w = bootstrap_weights(4, 500, 7);
  std::vector<double> d;
  for (int k = 0; k < 500; ++k) {
    double sum = 0;
    for (int s = 0; s < 4; ++s) sum += w[k * 4 + s] * (c[2][s] - c[0][s]);
    d.push_back(sum / 4);
  }
  const Interval expected = percentile_interval(d, 0.95);
  EXPECT_DOUBLE_EQ(row.levels[2].increase_ci.lo, expected.lo);
  EXPECT_DOUBLE_EQ(row.levels[2].increase_ci.hi, expected.hi);
  // Pairing: the differences 4, 1, 2, 5 never go below 1, so neither does
  // the interval, whereas the unpaired level intervals overlap.
  EXPECT_GE(row.levels[2].increase_ci.lo, 1.0);
  EXPECT_LE(row.levels[2].increase_ci.hi, 5.0);
  EXPECT_LE(row.levels[2].collisions_ci.lo, row.levels[2].collisions);
  EXPECT_GE(row.levels[2].collisions_ci.hi, row.levels[2].collisions);
  const std::string md = degradation_markdown(rows);
  EXPECT_NE(md.find("#### `measurement_delay_frames`"), std::string::npos);
  EXPECT_NE(md.find("| ball3d | ssa | 1.00 ["), std::string::npos);
  EXPECT_NE(md.find("| 3.00 ["), std::string::npos);
  EXPECT_NE(md.find("| 0 (off) | 2 | 5 |"), std::string::npos);
}

TEST(Degradation, AFailedEpisodeDropsItsScenarioForEveryValue) {
  bis::v1::ResultFile r =
      ladder_result({{0, 1, 0, 3}, {1, 1, 2, 3}, {4, 2, 2, 8}});
  // Scenario s3 fails at delay 5: its 8 collisions must not count, nor its
  // 3 at delay 0 (the pairs would no longer be pairs).
  for (auto& e : *r.mutable_episodes())
    if (e.configuration() == 2 && e.scenario() == "s3") {
      e.set_status(bis::v1::Episode::FAILED);
      e.mutable_metrics()->set_collisions(0);
    }
  const auto rows = degradation_rows(r, "measurement_delay_frames", 200, 1);
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].scenarios, 3);
  EXPECT_EQ(rows[0].failed, 1);
  EXPECT_DOUBLE_EQ(rows[0].levels[0].collisions, 1.0 / 3);
  EXPECT_DOUBLE_EQ(rows[0].levels[2].collisions, 8.0 / 3);
  EXPECT_NE(degradation_markdown(rows).find("(1 episodes failed)"),
            std::string::npos);
}

TEST(Degradation, AMethodWithoutItsUndisturbedConfigurationIsRefused) {
  bis::v1::ResultFile r = ladder_result({{0, 1}, {1, 1}, {4, 2}});
  r.mutable_configurations(0)->mutable_disturbances()->set_dropout_probability(
      0.5);
  r.mutable_configurations(0)
      ->mutable_disturbances()
      ->set_measurement_delay_frames(1);
  EXPECT_THROW(degradation_rows(r, "measurement_delay_frames", 10, 1),
               std::invalid_argument);
  EXPECT_THROW(degradation_rows(r, "no_such_disturbance", 10, 1),
               std::invalid_argument);
}

TEST(Degradation, AFactorsOffIsOneOnItsAxis) {
  EXPECT_EQ(shown_value("human_speed_factor", 0), 1.0);
  EXPECT_EQ(shown_value("model_mismatch_g_scale", 0), 1.0);
  EXPECT_EQ(shown_value("model_mismatch_g_scale", 3), 3.0);
  EXPECT_EQ(shown_value("measurement_delay_frames", 0), 0.0);
}

// The page draws what the rows say: one error bar per value with the
// row's interval, the worst case's Wilson interval, the counterexample's
// links escaped.
TEST(RobustnessPage, DrawsEveryIntervalOfTheRows) {
  const auto rows = degradation_rows(
      ladder_result({{0, 1, 0, 3}, {1, 1, 2, 3}, {4, 2, 2, 8}}),
      "measurement_delay_frames", 300, 3);
  RobustnessPage page;
  page.title = "robustness";
  page.degradation = rows;
  WorstCaseRow w;
  w.robot = "ball3d";
  w.method = "ssa";
  w.searches = 10;
  w.found = 3;
  w.p_found = wilson_interval(3, 10);
  page.worst = {w};
  page.counterexamples = {{"ball3d", "ssa", 0.5, "robustness/c<0>.binpb",
                           "robustness/replays/c0.html", "bis run"}};
  const std::string html = robustness_html(page);
  EXPECT_EQ(html.rfind("<!DOCTYPE html>\n<html lang=\"en\"><head><meta "
                       "charset=\"utf-8\"><title>bis report: robustness",
                       0),
            0u);
  EXPECT_NE(html.find("id=\"degradation-ball3d-measurement_delay_frames\""),
            std::string::npos);
  auto bar = [](double lo, double hi) {
    char buf[128];
    std::snprintf(buf, sizeof buf,
                  "class=\"errorbar\" data-lo=\"%s\" data-hi=\"%s\"",
                  svg::num(lo, 6).c_str(), svg::num(hi, 6).c_str());
    return std::string(buf);
  };
  for (const auto& l : rows[0].levels)
    EXPECT_NE(html.find(bar(l.collisions_ci.lo, l.collisions_ci.hi)),
              std::string::npos)
        << l.value;
  EXPECT_NE(html.find(bar(w.p_found.low, w.p_found.high)), std::string::npos);
  EXPECT_NE(html.find("href=\"robustness/c&lt;0&gt;.binpb\""),
            std::string::npos);
  EXPECT_NE(html.find("href=\"robustness/replays/c0.html\""),
            std::string::npos);
}

}  // namespace
}  // namespace bis::host
