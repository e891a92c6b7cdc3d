// bis leaderboard end to end: tracks with their statistics, cached results,
// outputs derived from --results, and a third party's method joined in
// (the out-of-tree example controller, and a twin of sss whose answer is
// known exactly).
#include <google/protobuf/struct.pb.h>
#include <google/protobuf/util/json_util.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "analysis/uncertainty.h"
#include "bis/leaderboard.pb.h"
#include "io/proto_io.h"
#include "results/result_merge.h"
#include "support/command.hpp"

namespace bis::host {
namespace {

using bis::testing::run_bis;
using bis::testing::scratch_dir;
namespace fs = std::filesystem;

// A small track on the smoke scenarios: two models, sss and ssa with small
// grids, two replications.
std::string track(const std::string& dir, const std::string& name) {
  const std::string path = dir + "/" + name + ".experiment";
  std::ofstream out(path);
  out << "name: \"" << name << "\"\ntitle: \"Track " << name
      << "\"\nreplications: 2\nscenarios: \"" << BIS_SOURCE_DIR
      << "/scenarios/smoke\"\n"
      << "robots { plugin: \"ball3d\" }\nrobots { plugin: \"arm4dof\" }\n"
      << "controllers { plugin: \"sss\" grid { name: \"gamma\" values: [1, "
         "5] } }\n"
      << "controllers { plugin: \"ssa\" grid { name: \"eta\" values: [1, "
         "8] } }\n";
  return path;
}

bis::v1::Leaderboard read_board(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  bis::v1::Leaderboard board;
  EXPECT_TRUE(
      google::protobuf::util::JsonStringToMessage(text.str(), &board).ok())
      << path;
  return board;
}

const bis::v1::ModelBoard& model(const bis::v1::Track& t,
                                 const std::string& robot) {
  for (const auto& m : t.models())
    if (m.robot() == robot) return m;
  ADD_FAILURE() << "no model " << robot;
  return t.models(0);
}

int method_index(const bis::v1::ModelBoard& m, const std::string& name) {
  for (int i = 0; i < m.methods_size(); ++i)
    if (m.methods(i).method() == name) return i;
  ADD_FAILURE() << "no method " << name << " on " << m.robot();
  return 0;
}

TEST(Leaderboard, PrintsEveryTrackWithItsStatisticsAndReusesResults) {
  const std::string dir = scratch_dir("leaderboard_tracks");
  const std::string args = "leaderboard --experiment=" + track(dir, "one") +
                           "," + track(dir, "two") + " --results=" + dir +
                           "/out --report=none --resamples=500";
  const auto r = run_bis(args);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("Track one: one (4 scenarios x 2 replications, 8 "
                          "configurations)"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("Track two: two"), std::string::npos);
  // One correlation line per model and track (2 x 2).
  size_t lines = 0;
  for (size_t at = r.output.find("\n  efficiency-safety correlation ");
       at != std::string::npos;
       at = r.output.find("\n  efficiency-safety correlation ", at + 1))
    ++lines;
  EXPECT_EQ(lines, 4u) << r.output;
  // Named for the experiments, so the headline leaderboard.md in a shared
  // results folder is never overwritten by a custom one.
  for (const char* f : {"one.binpb", "two.binpb", "leaderboard_one+two.md",
                        "leaderboard_one+two.json"})
    EXPECT_TRUE(fs::exists(dir + "/out/" + f)) << f;
  EXPECT_FALSE(fs::exists(dir + "/out/leaderboard.md"));
  const std::string json = dir + "/out/leaderboard_one+two.json";
  const auto board = read_board(json);
  ASSERT_EQ(board.tracks_size(), 2);
  for (const auto& t : board.tracks()) {
    EXPECT_EQ(t.replications(), 2u);
    EXPECT_EQ(t.resamples(), 500u);
    ASSERT_EQ(t.models_size(), 2);
    for (const auto& m : t.models()) {
      ASSERT_EQ(m.methods_size(), 2);
      double p_best = 0;
      for (int a = 0; a < m.methods_size(); ++a) {
        const auto& s = m.methods(a);
        p_best += s.p_best();
        ASSERT_EQ(s.p_improvement_size(), 2);
        EXPECT_DOUBLE_EQ(s.p_improvement(a), 0.5);
        for (int b = 0; b < m.methods_size(); ++b)
          EXPECT_NEAR(s.p_improvement(b) + m.methods(b).p_improvement(a), 1.0,
                      1e-12);
        if (s.has_score()) {
          EXPECT_LE(s.score_interval().lo(), s.score_interval().hi());
          EXPECT_FALSE(s.configuration().empty());
        }
        // No paper values on a track that is not the paper's benchmark.
        EXPECT_FALSE(s.has_paper());
        EXPECT_FALSE(s.has_paper_outside());
      }
      EXPECT_NEAR(p_best + m.p_no_method(), 1.0, 1e-9) << m.robot();
      EXPECT_EQ(m.configurations_size(), 4);
      // The efficiency-safety correlation: its interval and verdict agree.
      EXPECT_LE(m.correlation_resamples(), t.resamples());
      EXPECT_GE(m.p_negative_correlation(), 0.0);
      EXPECT_LE(m.p_negative_correlation(), 1.0);
      if (m.has_correlation_interval()) {
        const auto& iv = m.correlation_interval();
        EXPECT_LE(-1.0, iv.lo());
        EXPECT_LE(iv.lo(), iv.hi());
        EXPECT_LE(iv.hi(), 1.0);
        EXPECT_GT(m.correlation_resamples(), 0u);
        EXPECT_EQ(m.correlation_verdict(),
                  iv.hi() < 0   ? "trade-off (negative correlation)"
                  : iv.lo() > 0 ? "positive correlation"
                                : "no significant correlation");
      } else {
        EXPECT_EQ(m.correlation_resamples(), 0u);
        EXPECT_EQ(m.correlation_verdict(), "undefined");
      }
    }
  }
  // bis frontier --format=json carries the same statistics per method.
  const auto f = run_bis("frontier " + dir + "/out/one.binpb --format=json");
  ASSERT_EQ(f.exit_code, 0) << f.output;
  google::protobuf::ListValue methods;
  ASSERT_TRUE(
      google::protobuf::util::JsonStringToMessage(f.output, &methods).ok())
      << f.output;
  ASSERT_EQ(methods.values_size(), 4);  // 2 models x 2 methods
  for (const auto& v : methods.values()) {
    const auto& fields = v.struct_value().fields();
    const auto& u = fields.at("uncertainty").struct_value().fields();
    const auto& m = model(board.tracks(0), fields.at("robot").string_value());
    const auto& row =
        m.methods(method_index(m, fields.at("method").string_value()));
    // The held-out score uses its own splits (not the resample count, 500
    // above and the frontier's default 2000): the same number, printed to
    // six significant digits.
    ASSERT_EQ(
        u.at("held_out").kind_case() == google::protobuf::Value::kNullValue,
        !row.has_held_out());
    if (row.has_held_out()) {
      EXPECT_NEAR(u.at("held_out").number_value(), row.held_out(),
                  1e-5 * std::abs(row.held_out()) + 1e-12);
    }
    EXPECT_EQ(u.at("p_improvement").struct_value().fields_size(), 2);
    for (const auto& p : fields.at("points").list_value().values())
      EXPECT_EQ(p.struct_value()
                    .fields()
                    .at("efficiency_interval")
                    .list_value()
                    .values_size(),
                2);
  }
  // The same inputs again: both results are reused, the numbers identical.
  const std::string first = serialize_deterministic(board);
  const auto again = run_bis(args);
  ASSERT_EQ(again.exit_code, 0) << again.output;
  EXPECT_NE(again.output.find("reusing " + dir + "/out/one.binpb"),
            std::string::npos)
      << again.output;
  EXPECT_NE(again.output.find("reusing " + dir + "/out/two.binpb"),
            std::string::npos);
  EXPECT_EQ(serialize_deterministic(
                read_board(dir + "/out/leaderboard_one+two.json")),
            first);
}

// A custom --results file puts the Markdown, JSON and report beside it; the
// repository's results are not touched.
TEST(Leaderboard, OutputsFollowACustomResultsFile) {
  const std::string dir = scratch_dir("leaderboard_custom");
  const fs::path repo_md = fs::path(BIS_SOURCE_DIR) / "results/leaderboard.md";
  const auto before =
      fs::exists(repo_md) ? fs::last_write_time(repo_md) : fs::file_time_type{};
  const auto r = run_bis("leaderboard --experiment=" + track(dir, "mine") +
                         " --results=" + dir + "/custom/mine.binpb");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* f :
       {"mine.binpb", "leaderboard.md", "leaderboard.json", "report.html"})
    EXPECT_TRUE(fs::exists(dir + "/custom/" + f)) << f << "\n" << r.output;
  if (fs::exists(repo_md)) {
    EXPECT_EQ(fs::last_write_time(repo_md), before);
  }
  // Two experiments cannot share one result file.
  const auto two = run_bis("leaderboard --experiment=" + track(dir, "a") + "," +
                           track(dir, "b") + " --results=" + dir + "/x.binpb");
  EXPECT_EQ(two.exit_code, 2);
  EXPECT_EQ(two.output,
            "bis leaderboard: --results: expected a folder when there are 2 "
            "experiments (a result file takes one --experiment)\n");
}

// --tracks names bundled tracks; a name that is not one is refused with the
// list of those that are, before anything runs.
TEST(Leaderboard, TracksNameBundledExperiments) {
  const std::string dir = scratch_dir("leaderboard_track_names");
  const auto r = run_bis("leaderboard --tracks=table1,crowds --results=" + dir);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.output,
            "bis leaderboard: --tracks: no bundled track 'crowds' (" +
                std::string(BIS_SOURCE_DIR) +
                "/scenarios/crowds.experiment does not exist); expected "
                "table1, paper, crowd, interactive, efficiency, arms, "
                "paper_bis or robustness\n");
  EXPECT_FALSE(fs::exists(dir + "/table1.binpb"));
  const auto empty = run_bis("leaderboard --tracks=, --results=" + dir);
  EXPECT_EQ(empty.exit_code, 2);
  const auto twice =
      run_bis("leaderboard --tracks=crowd,crowd --results=" + dir);
  EXPECT_EQ(twice.exit_code, 2);
  EXPECT_EQ(twice.output,
            "bis leaderboard: --tracks: 'crowd' is named twice\n");
  const auto both = run_bis(
      "leaderboard --tracks=crowd --experiment=" + std::string(BIS_SOURCE_DIR) +
      "/scenarios/smoke.experiment --results=" + dir);
  EXPECT_EQ(both.exit_code, 2);
  EXPECT_EQ(both.output,
            "bis leaderboard: --tracks and --experiment: expected one of them "
            "(--tracks names bundled experiments)\n");
  for (const char* name : {"crowd", "interactive"})
    EXPECT_TRUE(fs::is_regular_file(std::string(BIS_SOURCE_DIR) +
                                    "/scenarios/" + name + ".experiment"));
}

// A contender identical to sss under another label sees the same noise
// (common random numbers), so every episode equals sss's: the same score,
// the same P(best), and a probability of improvement of exactly one half.
TEST(Leaderboard, ATwinOfSssTiesWithItExactly) {
  const std::string dir = scratch_dir("leaderboard_twin");
  const std::string twin = dir + "/twin.experiment";
  {
    std::ofstream out(twin);
    out << "name: \"twin\"\nrobots { plugin: \"ball3d\" }\n"
        << "controllers { plugin: \"sss\" label: \"sss_twin\" grid { name: "
           "\"gamma\" values: [1, 5] } }\n";
  }
  const auto r = run_bis("leaderboard --experiment=" + track(dir, "base") +
                         " --contender=" + twin + " --results=" + dir +
                         "/out --report=none --resamples=400");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto board = read_board(dir + "/out/leaderboard_base.json");
  const auto& ball = model(board.tracks(0), "ball3d");
  ASSERT_EQ(ball.methods_size(), 3);
  const int sss = method_index(ball, "sss");
  const int twin_index = method_index(ball, "sss_twin");
  const auto& a = ball.methods(sss);
  const auto& b = ball.methods(twin_index);
  EXPECT_EQ(a.has_score(), b.has_score());
  if (a.has_score()) {
    EXPECT_EQ(a.score(), b.score());
  }
  EXPECT_EQ(a.p_best(), b.p_best());
  EXPECT_EQ(b.p_improvement(sss), 0.5);
  EXPECT_EQ(a.p_improvement(twin_index), 0.5);
  // The twin ran on ball3d only (its experiment names that model).
  EXPECT_EQ(model(board.tracks(0), "arm4dof").methods_size(), 2);
  EXPECT_TRUE(fs::exists(dir + "/out/base+twin.experiment"));
  EXPECT_TRUE(fs::exists(dir + "/out/base+twin.binpb"));
  // A contender for no model of any track is refused, not ignored.
  const std::string stray = dir + "/stray.experiment";
  {
    std::ofstream out(stray);
    out << "name: \"stray\"\nrobots { plugin: \"ball2d\" }\n"
        << "controllers { plugin: \"sss\" label: \"sss_twin\" }\n";
  }
  const auto refused = run_bis("leaderboard --experiment=" + dir +
                               "/base.experiment --contender=" + stray +
                               " --results=" + dir + "/out --report=none");
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_NE(
      refused.output.find(stray + ": robots: expected at least one robot model "
                                  "of a track"),
      std::string::npos)
      << refused.output;
}

// The out-of-tree example controller (built in-tree from the same source)
// joins the leaderboard; its row's statistics are those of the merged
// result analysed directly, and its result file joins again with
// --contender_results.
TEST(Leaderboard, TheExampleControllerJoinsAsAThirdPartysMethod) {
  const std::string dir = scratch_dir("leaderboard_contender");
  const std::string plugin =
      " --plugins=" + std::string(BIS_FIXTURE_DIR) + "/cautious_ssa.so";
  const std::string base = "leaderboard --experiment=" + track(dir, "base") +
                           plugin + " --results=" + dir +
                           "/out --report=none --resamples=600";
  const auto r = run_bis(base + " --contender=" + BIS_SOURCE_DIR +
                         "/examples/custom_controller/leaderboard.experiment");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("cautious_ssa"), std::string::npos) << r.output;
  const auto board = read_board(dir + "/out/leaderboard_base.json");
  for (const char* robot : {"ball3d", "arm4dof"}) {
    const auto& m = model(board.tracks(0), robot);
    ASSERT_EQ(m.methods_size(), 3) << robot;
    const int c = method_index(m, "cautious_ssa");
    const int sss = method_index(m, "sss");
    const auto& row = m.methods(c);
    EXPECT_GE(row.p_best(), 0.0);
    EXPECT_LE(row.p_best(), 1.0);
    EXPECT_NEAR(row.p_improvement(sss) + m.methods(sss).p_improvement(c), 1.0,
                1e-12);

    // Independently: merge the two result files and bootstrap the model.
    bis::v1::ResultFile merged, extra;
    read_proto(dir + "/out/base.binpb", &merged);
    read_proto(dir + "/out/base+cautious.binpb", &extra);
    append_configurations(&merged, extra, "extra");
    UncertaintyOptions options;
    options.resamples = 600;
    for (const auto& samples : model_samples(merged)) {
      if (samples.robot != robot) continue;
      const ModelUncertainty u = analyze_uncertainty(samples, options);
      int uc = -1, us = -1;
      for (int i = 0; i < static_cast<int>(u.methods.size()); ++i) {
        if (u.methods[i].method == "cautious_ssa") uc = i;
        if (u.methods[i].method == "sss") us = i;
      }
      ASSERT_GE(uc, 0);
      ASSERT_GE(us, 0);
      EXPECT_EQ(row.p_best(), u.methods[uc].p_best) << robot;
      EXPECT_EQ(row.p_improvement(sss), u.p_improvement[uc][us]) << robot;
      EXPECT_EQ(row.has_score(), u.methods[uc].score.has_value());
      if (row.has_score()) {
        EXPECT_EQ(row.score(), *u.methods[uc].score);
      }
    }
  }
  // The contender's result file alone brings the same row.
  const std::string first = serialize_deterministic(board);
  const auto again =
      run_bis(base + " --markdown=" + dir +
              "/again/leaderboard.md --contender_results=" + dir +
              "/out/base+cautious.binpb");
  ASSERT_EQ(again.exit_code, 0) << again.output;
  EXPECT_EQ(
      serialize_deterministic(read_board(dir + "/again/leaderboard.json")),
      first);
  // A result of another sweep joins no track, and the line says why.
  const auto wrong = run_bis(base + " --contender_results=" + BIS_SOURCE_DIR +
                             "/results/golden/smoke.binpb");
  EXPECT_EQ(wrong.exit_code, 2);
  EXPECT_NE(wrong.output.find("smoke.binpb: fits no track (base: its "
                              "replications differ)"),
            std::string::npos)
      << wrong.output;
}

}  // namespace
}  // namespace bis::host
