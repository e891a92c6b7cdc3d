// Agreement with a reference table: Spearman's correlation against values
// computed by hand, configuration matching by parameters, and the reader's
// errors.
#include "analysis/reference_comparison.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "host/result_fixture.hpp"
#include "io/proto_io.h"
#include "run/run_plan.h"

namespace bis::host {
namespace {

TEST(Spearman, MatchesHandComputedValues) {
  EXPECT_DOUBLE_EQ(spearman({1, 2, 3, 4}, {10, 20, 30, 40}), 1.0);
  EXPECT_DOUBLE_EQ(spearman({1, 2, 3, 4}, {4, 3, 2, 1}), -1.0);
  // Ranks (1, 2, 3, 4) and (2, 1, 4, 3): 1 - 6 * 4 / (4 * 15) = 0.6.
  EXPECT_NEAR(spearman({1, 2, 3, 4}, {2, 1, 4, 3}), 0.6, 1e-12);
  // Ties take average ranks: y ranks (1.5, 1.5, 3, 4); Pearson of the
  // ranks is 4.5 / sqrt(5 * 4.5).
  EXPECT_NEAR(spearman({1, 2, 3, 4}, {5, 5, 6, 7}), 4.5 / std::sqrt(22.5),
              1e-12);
  EXPECT_EQ(spearman({1, 1, 1}, {1, 2, 3}), 0.0);  // no spread
  EXPECT_EQ(spearman({1}, {1}), 0.0);
}

TEST(ReferenceComparison, MatchesConfigurationsByTheirParameters) {
  const bis::v1::ResultFile result = bis::test::small_result();
  // small_result: ball3d/ssa{d_min=2,eta=1} (mean efficiency 11, mean
  // collisions 1/3) and a bfm.
  std::vector<ReferenceRow> reference(2);
  reference[0] = {"ball3d", "ssa", {{"d_min", 2}, {"eta", 1}}, 10.5, 0.0, 0};
  reference[1] = {"ball3d", "ssa", {{"d_min", 3}, {"eta", 1}}, 9.0, 0.0, 0};
  const auto a = compare_with_reference(result, reference);
  ASSERT_EQ(a.size(), 1u);
  EXPECT_EQ(a[0].matched, 1);
  EXPECT_EQ(a[0].only_reference, 1);
  const auto& agg = result.aggregates(0).mean();
  EXPECT_DOUBLE_EQ(a[0].efficiency_mad, std::abs(agg.efficiency() - 10.5));
  EXPECT_DOUBLE_EQ(a[0].efficiency_bias, agg.efficiency() - 10.5);
  EXPECT_DOUBLE_EQ(a[0].collisions_bias, agg.collisions());
}

// The noise estimate from replications: two runs with mean efficiency 4 and
// 6 (variance 2 of a one-run mean), compared with a one-run reference:
// E|d| = sqrt(2 / pi) sqrt(2 (1 + 1/2)).
TEST(ReferenceComparison, NoiseFloorComesFromTheReplications) {
  bis::v1::ResultFile r;
  r.set_replications(2);
  r.add_scenarios("s0");
  r.add_scenarios("s1");
  auto* c = r.add_configurations();
  c->set_id("ball3d/ssa{d_min=2}");
  c->set_robot("ball3d");
  c->set_controller("ssa");
  auto* p = c->add_controller_params();
  p->set_name("d_min");
  p->set_value(2);
  const double efficiency[2][2] = {{3, 5}, {5, 7}};  // [scenario][rep]
  for (int s = 0; s < 2; ++s)
    for (int rep = 0; rep < 2; ++rep) {
      auto* e = r.add_episodes();
      e->set_scenario(r.scenarios(s));
      e->set_replication(rep);
      e->set_status(bis::v1::Episode::OK);
      e->mutable_metrics()->set_efficiency(efficiency[s][rep]);
    }
  compute_aggregates(&r);
  const auto a = compare_with_reference(
      r, {{"ball3d", "ssa", {{"d_min", 2}}, 5.0, 0.0, 0}});
  ASSERT_EQ(a.size(), 1u);
  EXPECT_NEAR(a[0].efficiency_noise, std::sqrt(2.0 / M_PI) * std::sqrt(3.0),
              1e-12);
  EXPECT_EQ(a[0].collisions_noise, 0.0);
  EXPECT_EQ(a[0].efficiency_mad, 0.0);  // mean 5 both
}

TEST(ReferenceComparison, ReaderNamesTheLineAndColumnOfBadCells) {
  const std::string path = std::string(BIS_TEST_SCRATCH) + "/bad_reference.csv";
  std::filesystem::create_directories(BIS_TEST_SCRATCH);
  {
    std::ofstream out(path);
    out << "robot,controller,d_min,efficiency,collisions,safety\n"
        << "ball3d,ssa,2,5.5,0,-1\n"
        << "ball3d,ssa,x,5.5,0,-1\n";
  }
  try {
    read_reference_csv(path);
    FAIL() << "expected an error";
  } catch (const FileError& e) {
    EXPECT_EQ(std::string(e.what()),
              path + ":3: d_min: expected a finite number, got 'x'");
  }
  {
    std::ofstream out(path);
    out << "robot,controller,efficiency,collisions\nball3d,ssa,1,0\n";
  }
  try {
    read_reference_csv(path);
    FAIL() << "expected an error";
  } catch (const FileError& e) {
    EXPECT_EQ(std::string(e.what()), path + ":1: expected a column 'safety'");
  }
  const auto rows =
      read_reference_csv(std::string(BIS_SOURCE_DIR) +
                         "/tests/fixtures/original/table1_configurations.csv");
  ASSERT_EQ(rows.size(), 943u);
  EXPECT_EQ(rows[0].robot, "ball3d");
  EXPECT_EQ(rows[0].params.at("c1"), 1);
  EXPECT_EQ(rows[0].params.count("eta"), 0u);
}

}  // namespace
}  // namespace bis::host
