// bis leaderboard on a track that declares baselines
// (tests/fixtures/experiments/equal_safety.experiment) beside one that does
// not: the "Efficiency at equal safety" section in the Markdown, the JSON
// and the report of the first only, its numbers those of the stored result
// analysed directly and paired with the hybrid scores' bootstrap; and the
// committed leaderboard (tracks without baselines) still its results
// analysed, byte for byte.
#include <google/protobuf/util/json_util.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "analysis/equal_safety.h"
#include "analysis/track_report.h"
#include "bis/experiment.pb.h"
#include "bis/leaderboard.pb.h"
#include "io/proto_io.h"
#include "support/command.hpp"

namespace bis::host {
namespace {

using bis::testing::run_bis;
using bis::testing::scratch_dir;
namespace fs = std::filesystem;

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

bis::v1::Leaderboard read_board(const std::string& path) {
  bis::v1::Leaderboard board;
  EXPECT_TRUE(
      google::protobuf::util::JsonStringToMessage(read_text(path), &board).ok())
      << path;
  return board;
}

int method_index(const bis::v1::ModelBoard& m, const std::string& name) {
  for (int i = 0; i < m.methods_size(); ++i)
    if (m.methods(i).method() == name) return i;
  ADD_FAILURE() << "no method " << name << " on " << m.robot();
  return 0;
}

size_t count(const std::string& text, const std::string& what) {
  size_t n = 0;
  for (size_t at = text.find(what); at != std::string::npos;
       at = text.find(what, at + 1))
    ++n;
  return n;
}

TEST(EqualSafetyLeaderboard, TheSectionIsThereForATrackWithBaselinesOnly) {
  const std::string dir = scratch_dir("equal_safety_leaderboard");
  const std::string fixture = std::string(BIS_SOURCE_DIR) +
                              "/tests/fixtures/experiments/"
                              "equal_safety.experiment";
  const std::string plain = dir + "/plain.experiment";
  {
    std::ofstream out(plain);
    out << "name: \"plain\"\ntitle: \"Track plain\"\nreplications: 2\n"
        << "scenarios: \"" << BIS_SOURCE_DIR << "/scenarios/smoke\"\n"
        << "robots { plugin: \"ball3d\" }\n"
        << "controllers { plugin: \"sss\" grid { name: \"gamma\" values: [1, "
           "5] } }\n"
        << "controllers { plugin: \"ssa\" grid { name: \"eta\" values: [1, "
           "8] } }\n";
  }
  const int resamples = 300;
  const auto r =
      run_bis("leaderboard --experiment=" + fixture + "," + plain +
              " --results=" + dir + "/out --report=" + dir +
              "/out/report.html --resamples=" + std::to_string(resamples));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(count(r.output, "  ssa vs sss at equal safety: < 0.05 "), 2u)
      << r.output;
  EXPECT_EQ(count(r.output, " at equal safety: "), 4u);  // 2 models x 2

  // Markdown: the section in the first track, none in the second.
  const std::string md =
      read_text(dir + "/out/leaderboard_equal_safety+plain.md");
  const size_t second = md.find("\n## Track plain (`plain`)\n");
  ASSERT_NE(second, std::string::npos) << md;
  const std::string first_track = md.substr(0, second);
  EXPECT_EQ(count(first_track, "\n### Efficiency at equal safety\n"), 1u);
  EXPECT_EQ(md.find("equal safety", second), std::string::npos);
  for (const char* robot : {"ball3d", "arm4dof"})
    EXPECT_NE(first_track.find(std::string("\n") + robot +
                               ":\n\n| method vs baseline | collisions < |"),
              std::string::npos)
        << robot;
  for (const char* pair : {"ssa vs sss", "sss_twin vs sss"})
    for (const char* tau : {"0.05", "0.1", "0.2", "0.5"})
      EXPECT_EQ(
          count(first_track, std::string("| ") + pair + " | " + tau + " | "),
          2u)
          << pair << " " << tau;  // one row per model

  // JSON: the same pairs, with known answers for the twin.
  const auto board =
      read_board(dir + "/out/leaderboard_equal_safety+plain.json");
  ASSERT_EQ(board.tracks_size(), 2);
  for (const auto& m : board.tracks(1).models())
    EXPECT_FALSE(m.has_equal_safety()) << m.robot();
  const auto& track = board.tracks(0);
  ASSERT_EQ(track.models_size(), 2);
  for (const auto& m : track.models()) {
    SCOPED_TRACE(m.robot());
    ASSERT_TRUE(m.has_equal_safety());
    const auto& es = m.equal_safety();
    ASSERT_EQ(es.thresholds_size(), 4);
    EXPECT_EQ(es.thresholds(0), 0.05);
    EXPECT_EQ(es.thresholds(3), 0.5);
    ASSERT_EQ(es.pairs_size(), 2);
    EXPECT_EQ(es.pairs(0).method(), "ssa");
    EXPECT_EQ(es.pairs(0).baseline(), "sss");
    const auto& twin = es.pairs(1);
    EXPECT_EQ(twin.method(), "sss_twin");
    ASSERT_EQ(twin.thresholds_size(), 4);
    for (const auto& c : twin.thresholds()) {
      EXPECT_EQ(c.p_improvement(), 0.5);
      EXPECT_EQ(c.method().has_score(), c.baseline().has_score());
      EXPECT_EQ(c.method().p_null(), c.baseline().p_null());
      if (c.has_delta()) {
        EXPECT_EQ(c.delta(), 0.0);
      }
      if (c.has_delta_interval()) {
        EXPECT_EQ(c.delta_interval().lo(), 0.0);
        EXPECT_EQ(c.delta_interval().hi(), 0.0);
      } else {
        EXPECT_EQ(c.delta_resamples(), 0u);
      }
      // Twins qualify together: a verdict from the interval where both
      // scores are defined, none where neither is.
      EXPECT_EQ(c.verdict(), c.has_delta() ? "within noise" : "undefined");
    }
    // At 0.05 the comparison is the hybrid scores' own bootstrap.
    const auto& at_bis = es.pairs(0).thresholds(0);
    const int ssa = method_index(m, "ssa"), sss = method_index(m, "sss");
    EXPECT_EQ(at_bis.p_improvement(), m.methods(ssa).p_improvement(sss));
    EXPECT_EQ(at_bis.method().p_null(), m.methods(ssa).p_null());
    EXPECT_EQ(at_bis.baseline().p_null(), m.methods(sss).p_null());
    EXPECT_EQ(at_bis.method().score_interval().lo(),
              m.methods(ssa).score_interval().lo());
    EXPECT_EQ(at_bis.method().score_interval().hi(),
              m.methods(ssa).score_interval().hi());
  }

  // The stored result carries each configuration's baseline, and analysing
  // it directly gives the JSON's numbers.
  bis::v1::ResultFile result;
  read_proto(dir + "/out/equal_safety.binpb", &result);
  for (const auto& c : result.configurations())
    EXPECT_EQ(c.baseline(), c.controller_label() == "sss" ? "" : "sss")
        << c.id();
  UncertaintyOptions options;
  options.resamples = resamples;
  const auto samples = model_samples(result);
  ASSERT_EQ(samples.size(), 2u);
  for (size_t i = 0; i < samples.size(); ++i) {
    const auto es = analyze_equal_safety(
        samples[i], baseline_pairs(result, samples[i]), options);
    const auto& json = track.models(static_cast<int>(i)).equal_safety();
    ASSERT_EQ(static_cast<int>(es.pairs.size()), json.pairs_size());
    for (size_t p = 0; p < es.pairs.size(); ++p) {
      for (size_t t = 0; t < 4; ++t) {
        const auto& a = es.pairs[p].thresholds[t];
        const auto& b =
            json.pairs(static_cast<int>(p)).thresholds(static_cast<int>(t));
        EXPECT_EQ(a.p_improvement, b.p_improvement());
        EXPECT_EQ(a.delta.has_value(), b.has_delta());
        if (a.delta) {
          EXPECT_EQ(*a.delta, b.delta());
        }
        EXPECT_EQ(a.delta_resamples, static_cast<int>(b.delta_resamples()));
        EXPECT_EQ(equal_safety_verdict_text(a.verdict), b.verdict());
      }
    }
  }

  // The report of the first track has the table; the second's has none.
  const std::string report = read_text(dir + "/out/report.html");
  EXPECT_NE(report.find("<h2>Efficiency at equal safety</h2>"),
            std::string::npos);
  EXPECT_NE(report.find("<table class=\"scores\" id=\"equal-safety\">"),
            std::string::npos);
  EXPECT_EQ(count(report, " data-method=\"sss_twin\" "), 8u);  // 2 x 4
  // After the hybrid scores.
  EXPECT_LT(report.find("id=\"scores-strict\""),
            report.find("id=\"equal-safety\""));
  const std::string plain_report = read_text(dir + "/out/report_plain.html");
  ASSERT_FALSE(plain_report.empty());
  EXPECT_EQ(plain_report.find("equal-safety"), std::string::npos);
  EXPECT_EQ(plain_report.find("Efficiency at equal safety"), std::string::npos);
}

}  // namespace
}  // namespace bis::host
