// Comparing result files: tolerances, presence, status, what is ignored.
#include <gtest/gtest.h>

#include <limits>
#include <string>
#include <vector>

#include "diff/result_diff.h"
#include "host/result_fixture.hpp"

namespace bis::host {
namespace {

using bis::test::small_result;
using Kind = Difference::Kind;

TEST(ResultDiff, IdenticalFilesAreTheSame) {
  const auto a = small_result();
  EXPECT_TRUE(diff_results(a, a, {}).same());
}

TEST(ResultDiff, ProvenanceAndTimingAreIgnored) {
  const auto a = small_result();
  auto b = a;
  b.mutable_provenance()->set_host("machine-b");
  b.mutable_provenance()->set_wall_seconds(99);
  b.mutable_episodes(0)->mutable_timing()->set_episode_seconds(42);
  EXPECT_TRUE(diff_results(a, b, {}).same());
}

TEST(ResultDiff, ToleranceBelowAndAboveTheDelta) {
  const auto a = small_result();
  auto b = a;
  // Episode 1 is ssa on s001: safety -0.2 becomes -0.2 + 1e-9.
  const double before = a.episodes(1).metrics().safety();
  b.mutable_episodes(1)->mutable_metrics()->set_safety(before + 1e-9);

  const auto exact = diff_results(a, b, {});
  ASSERT_EQ(exact.differences.size(), 1u);
  const auto& d = exact.differences[0];
  EXPECT_EQ(d.kind, Kind::kEpisodeMetric);
  EXPECT_EQ(d.configuration, "ball3d/ssa{d_min=2,eta=1}");
  EXPECT_EQ(d.scenario, "s001");
  EXPECT_EQ(d.field, "safety");
  EXPECT_EQ(d.a, before);
  EXPECT_EQ(d.b, before + 1e-9);
  EXPECT_EQ(d.text.rfind("episode ball3d/ssa{d_min=2,eta=1} scenario s001: "
                         "safety -0.2 -> ",
                         0),
            0u)
      << d.text;

  DiffOptions loose;
  loose.atol = 2e-9;  // above the delta
  EXPECT_TRUE(diff_results(a, b, loose).same());
  DiffOptions tight;
  tight.atol = 0.5e-9;  // below it
  EXPECT_EQ(diff_results(a, b, tight).differences.size(), 1u);
  DiffOptions relative;
  relative.rtol = 1e-8;  // 1e-8 * 0.2 = 2e-9 > 1e-9
  EXPECT_TRUE(diff_results(a, b, relative).same());
  relative.rtol = 1e-9;  // 2e-10 < 1e-9
  EXPECT_FALSE(diff_results(a, b, relative).same());
}

TEST(ResultDiff, AggregatesAreComparedToo) {
  const auto a = small_result();
  auto b = a;
  b.mutable_aggregates(1)->mutable_mean()->set_efficiency(11.5);
  const auto r = diff_results(a, b, {});
  ASSERT_EQ(r.differences.size(), 1u);
  EXPECT_EQ(r.differences[0].kind, Kind::kAggregateMetric);
  EXPECT_EQ(r.differences[0].text,
            "aggregate ball3d/bfm{form=zeroing_barrier}: efficiency 12 -> "
            "11.5 (delta -0.5)");
}

TEST(ResultDiff, ConfigurationsAndEpisodesInOnlyOneFile) {
  const auto a = small_result();
  auto b = a;
  // Drop the bfm configuration (index 1) from b entirely, and an ssa
  // episode; add a new configuration to b.
  b.mutable_configurations()->RemoveLast();
  b.mutable_episodes()->DeleteSubrange(3, 3);
  b.mutable_aggregates()->RemoveLast();
  b.mutable_episodes()->DeleteSubrange(2, 1);  // ssa on s002
  auto* extra = b.add_configurations();
  extra->set_id("ball3d/sss{}");
  DiffOptions o;
  o.name_a = "a.binpb";
  o.name_b = "b.binpb";
  const auto r = diff_results(a, b, o);
  std::vector<std::string> lines;
  for (const auto& d : r.differences) lines.push_back(d.text);
  EXPECT_EQ(lines,
            (std::vector<std::string>{
                "episode ball3d/ssa{d_min=2,eta=1} scenario s002: only in "
                "a.binpb",
                "configuration ball3d/bfm{form=zeroing_barrier}: only in "
                "a.binpb",
                "configuration ball3d/sss{}: only in b.binpb",
            }));
  EXPECT_EQ(r.differences[0].kind, Kind::kOnlyInA);
  EXPECT_EQ(r.differences[2].kind, Kind::kOnlyInB);
}

TEST(ResultDiff, StatusAndReasonChanges) {
  const auto a = small_result();
  auto b = a;
  b.mutable_episodes(4)->set_status(bis::v1::Episode::FAILED);
  b.mutable_episodes(4)->set_reason("qp infeasible");
  DiffOptions o;
  o.metrics = {"efficiency"};
  const auto r = diff_results(a, b, o);
  ASSERT_EQ(r.differences.size(), 2u);
  EXPECT_EQ(r.differences[0].kind, Kind::kStatus);
  EXPECT_EQ(r.differences[0].text,
            "episode ball3d/bfm{form=zeroing_barrier} scenario s001: status "
            "OK -> FAILED");
  EXPECT_EQ(r.differences[1].kind, Kind::kReason);
  EXPECT_EQ(r.differences[1].text,
            "episode ball3d/bfm{form=zeroing_barrier} scenario s001: reason "
            "\"\" -> \"qp infeasible\"");
}

TEST(ResultDiff, EpisodesAreMatchedByScenarioNotPosition) {
  const auto a = small_result();
  auto b = a;
  b.mutable_episodes()->SwapElements(0, 2);
  b.mutable_configurations()->SwapElements(0, 1);
  for (auto& e : *b.mutable_episodes())
    e.set_configuration(1 - e.configuration());
  for (auto& g : *b.mutable_aggregates())
    g.set_configuration(1 - g.configuration());
  EXPECT_TRUE(diff_results(a, b, {}).same());
}

TEST(ResultDiff, MetricsRestrictTheComparison) {
  const auto a = small_result();
  auto b = a;
  b.mutable_episodes(0)->mutable_metrics()->set_nearest_distance(0);
  b.mutable_episodes(0)->set_seed(7);
  b.set_experiment("other");
  DiffOptions o;
  o.metrics = {"efficiency", "safety"};
  EXPECT_TRUE(diff_results(a, b, o).same());
  const auto all = diff_results(a, b, {});
  std::vector<std::string> fields;
  for (const auto& d : all.differences) fields.push_back(d.field);
  EXPECT_EQ(fields, (std::vector<std::string>{"experiment", "nearest_distance",
                                              "seed"}));
}

TEST(ResultDiff, ConfigurationDefinitionUnderTheSameId) {
  const auto a = small_result();
  auto b = a;
  b.mutable_configurations(0)->mutable_controller_params(1)->set_value(4);
  const auto r = diff_results(a, b, {});
  ASSERT_EQ(r.differences.size(), 1u);
  EXPECT_EQ(r.differences[0].kind, Kind::kField);
  EXPECT_EQ(r.differences[0].field, "definition");
  EXPECT_EQ(
      r.differences[0].text.rfind(
          "configuration ball3d/ssa{d_min=2,eta=1}: definition differs: ", 0),
      0u)
      << r.differences[0].text;
  EXPECT_NE(r.differences[0].text.find("controller_params[1].value: 1 -> 4"),
            std::string::npos)
      << r.differences[0].text;
}

TEST(ResultDiff, TracesAreSummarisedPerColumn) {
  auto a = small_result();
  for (int i = 0; i < 4; ++i)
    a.mutable_episodes(0)->mutable_trace()->add_distance(i);
  auto b = a;
  b.mutable_episodes(0)->mutable_trace()->set_distance(2, 2.5);
  const auto r = diff_results(a, b, {});
  ASSERT_EQ(r.differences.size(), 1u);
  EXPECT_EQ(r.differences[0].text,
            "episode ball3d/ssa{d_min=2,eta=1} scenario s000: trace.distance: "
            "1 of 4 values differ (first [2] 2 -> 2.5)");
}

TEST(ResultDiff, UnknownMetricSuggestsTheNearest) {
  const auto a = small_result();
  DiffOptions o;
  o.metrics = {"efficency"};
  try {
    diff_results(a, a, o);
    FAIL() << "expected DiffError";
  } catch (const DiffError& e) {
    EXPECT_EQ(std::string(e.what()),
              "--metrics: unknown metric 'efficency' (did you mean "
              "'efficiency'?)");
  }
  DiffOptions negative;
  negative.atol = -1;
  EXPECT_THROW(diff_results(a, a, negative), DiffError);
}

TEST(ResultDiff, InconsistentFileNamesTheField) {
  const auto a = small_result();
  auto b = a;
  b.mutable_episodes(3)->set_configuration(9);
  DiffOptions o;
  o.name_b = "b.binpb";
  try {
    diff_results(a, b, o);
    FAIL() << "expected DiffError";
  } catch (const DiffError& e) {
    EXPECT_EQ(std::string(e.what()),
              "b.binpb: episodes[3].configuration: 9 is out of range (2 "
              "configurations)");
  }
}

TEST(WithinTolerance, Rule) {
  EXPECT_TRUE(within_tolerance(1, 1, 0, 0));
  EXPECT_FALSE(within_tolerance(1, 1.0000001, 0, 0));
  EXPECT_TRUE(within_tolerance(1, 1.5, 0, 0.5));
  EXPECT_FALSE(within_tolerance(1, 1.5, 0, 0.4999));
  EXPECT_TRUE(within_tolerance(1, 2, 0.5, 0));   // 0.5 * |2| = 1
  EXPECT_FALSE(within_tolerance(2, 1, 0.5, 0));  // 0.5 * |1| < 1
  const double inf = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(within_tolerance(inf, inf, 0, 0));
  EXPECT_FALSE(within_tolerance(inf, -inf, 1, 1));
  EXPECT_FALSE(within_tolerance(1e300, inf, 1, 0));
  EXPECT_TRUE(within_tolerance(nan, nan, 0, 0));
  EXPECT_FALSE(within_tolerance(nan, 1, 1, 1));
}

}  // namespace
}  // namespace bis::host
