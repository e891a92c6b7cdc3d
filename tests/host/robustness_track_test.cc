// bis leaderboard --tracks=robustness end to end: the worst case and the
// disturbance ladders of every method at its Table I configuration, their
// files, their reuse, and the worst-case and feasibility columns a track in
// the same world shows only while those results are current.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "analysis/worst_case.h"
#include "bis/certificate.pb.h"
#include "bis/falsification.pb.h"
#include "bis/result.pb.h"
#include "io/proto_io.h"
#include "results/result_format.h"
#include "support/command.hpp"
#include "support/text.hpp"

namespace bis::host {
namespace {

using bis::testing::run_bis;
using bis::testing::scratch_dir;
namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  return bis::testing::read_file(p.string());
}

// ball3d/ssa at the robustness track's configuration, in the Table I world
// (the original's scenarios and options), one replication: a track the
// worst-case column can join.
std::string table1_world_track(const std::string& dir) {
  const std::string path = dir + "/tiny.experiment";
  std::ofstream out(path);
  out << "name: \"tiny\"\nreplications: 1\nscenarios: \"" << BIS_SOURCE_DIR
      << "/scenarios/original\"\nrobots { plugin: \"ball3d\" }\n"
      << "controllers { plugin: \"ssa\" grid { name: \"d_min\" values: [2.5] "
         "} grid { name: \"k\" values: [2] } grid { name: \"eta\" values: "
         "[4] } grid { name: \"bis_margin\" values: [1] } }\n"
      << "options { estimation: GROUND_TRUTH safety_score: BIS human_mode: "
         "PASSIVE noise_streams: COMMON frame_timing: BIS_LOOKAHEAD }\n";
  return path;
}

TEST(RobustnessTrack, RunsIsReusedAndFeedsTheWorstCaseColumnWhileCurrent) {
  const std::string dir = scratch_dir("robustness_track");
  const std::string tiny = table1_world_track(dir);
  const std::string headline = "leaderboard --experiment=" + tiny +
                               " --results=" + dir + " --report=none";
  // Before the robustness track: no worst-case column.
  auto r = run_bis(headline);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.output.find("worst case"), std::string::npos) << r.output;

  // A size out of range is refused before anything runs.
  r = run_bis("leaderboard --tracks=robustness --results=" + dir +
              " --robustness_budget=3");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.output,
            "bis leaderboard: --robustness_budget: expected at least "
            "--population (16) and at most 100000000, got 3\n");
  EXPECT_FALSE(fs::exists(fs::path(dir) / "robustness"));

  // A small falsification (the ladders are the track's own): 2 scenarios,
  // 1 seed, 32 episodes per search.
  const std::string small =
      " --robustness_scenarios=2 --robustness_seeds=1 --robustness_budget=32";
  r = run_bis("leaderboard --tracks=robustness --results=" + dir + small);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const fs::path folder = fs::path(dir) / "robustness";
  bis::v1::FalsificationResult f;
  read_proto(folder / "falsification.binpb", &f);
  // 20 configurations x 2 scenarios x 1 seed, every counterexample there.
  ASSERT_EQ(f.searches_size(), 40);
  int ssa_found = 0, ssa_searches = 0;
  for (const auto& s : f.searches()) {
    EXPECT_EQ(s.evaluations(), 32u);
    for (const auto& c : s.counterexamples())
      EXPECT_TRUE(fs::is_regular_file(folder / c)) << c;
    if (s.configuration().robot() == "ball3d" &&
        s.configuration().controller_label() == "ssa") {
      ++ssa_searches;
      ssa_found += s.found();
    }
  }
  EXPECT_EQ(ssa_searches, 2);
  // Every ladder: each method at 0 and three values of its disturbance,
  // and nothing else disturbed.
  for (const char* name : {"measurement_noise_scale", "actuator_lag",
                           "human_speed_factor", "model_mismatch_g_scale"}) {
    bis::v1::ResultFile ladder;
    read_result(folder / ("ladder_" + std::string(name) + ".binpb"), &ladder);
    EXPECT_EQ(ladder.configurations_size(), 80) << name;
    EXPECT_EQ(ladder.episodes_size(), 80 * 30) << name;
    int disturbed = 0;
    for (const auto& c : ladder.configurations())
      if (c.has_disturbances()) {
        ++disturbed;
        EXPECT_NE(c.id().find(std::string("/disturb{") + name + "="),
                  std::string::npos)
            << c.id();
      }
    EXPECT_EQ(disturbed, 60) << name;
  }
  const fs::path md = fs::path(dir) / "leaderboard_robustness.md";
  const std::string text = slurp(md);
  for (const char* part :
       {"### Worst case", "### Counterexamples",
        "### Degradation under disturbances", "#### `human_speed_factor`",
        "#### `control_delay_frames`", "| ball3d | ssa | 2 | ",
        "40 searches (2 scenarios x 1 seeds per configuration) of 32 "
        "episodes each (cmaes)"})
    EXPECT_NE(text.find(part), std::string::npos) << part;
  EXPECT_FALSE(fs::exists(fs::path(dir) / "leaderboard_robustness.json"));
  // Every counterexample the leaderboard links has its replay, and the
  // report links the same ones.
  const std::string report = slurp(fs::path(dir) / "report_robustness.html");
  EXPECT_EQ(report.rfind("<!DOCTYPE html>", 0), 0u);
  int replays = 0;
  for (size_t at = text.find("](robustness/replays/"); at != std::string::npos;
       at = text.find("](robustness/replays/", at + 1)) {
    const size_t end = text.find(')', at);
    const std::string link = text.substr(at + 2, end - at - 2);
    EXPECT_TRUE(fs::is_regular_file(fs::path(dir) / link)) << link;
    EXPECT_NE(report.find("href=\"" + link + "\""), std::string::npos) << link;
    ++replays;
  }
  EXPECT_GE(replays, 3);

  // A rerun reuses it and writes the same leaderboard.
  r = run_bis("leaderboard --tracks=robustness --results=" + dir + small +
              " --report=none");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("reusing"), std::string::npos);
  EXPECT_EQ(slurp(md), text);

  // Another size is another falsification: not reused.
  r = run_bis("leaderboard --tracks=robustness --results=" + dir +
              " --robustness_scenarios=1 --robustness_seeds=1 "
              "--robustness_budget=16 --report=none");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(
      r.output.find("reusing " + (folder / "falsification.binpb").string()),
      std::string::npos)
      << r.output;
  read_proto(folder / "falsification.binpb", &f);
  ASSERT_EQ(f.searches_size(), 20);
  ssa_found = ssa_searches = 0;
  for (const auto& s : f.searches())
    if (s.configuration().robot() == "ball3d" &&
        s.configuration().controller_label() == "ssa") {
      ++ssa_searches;
      ssa_found += s.found();
    }
  EXPECT_EQ(ssa_searches, 1);

  // Now the track in the same world shows ssa's P(found) with its interval.
  r = run_bis(headline);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const Proportion p = wilson_interval(ssa_found, ssa_searches);
  char cell[64];
  std::snprintf(cell, sizeof cell, "%.2f [%.2f, %.2f]", p.value, p.low, p.high);
  EXPECT_NE(r.output.find("worst case"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(cell), std::string::npos) << cell << r.output;
  EXPECT_NE(slurp(fs::path(dir) / "leaderboard_tiny.md").find(cell),
            std::string::npos);

  // And its feasibility: the certificate of ssa's configuration, its cell
  // recomputed from the certificate's counts.
  bis::v1::CertificateSet certs;
  read_proto(folder / "certificates.binpb", &certs);
  ASSERT_EQ(certs.certificates_size(), 20);
  const bis::v1::CertificateResult* ssa = nullptr;
  for (const auto& c : certs.certificates())
    if (c.configuration().robot() == "ball3d" &&
        c.configuration().controller_label() == "ssa")
      ssa = &c;
  ASSERT_NE(ssa, nullptr);
  ASSERT_EQ(ssa->verdict(), bis::v1::CertificateResult::INFEASIBLE);
  const Proportion q =
      wilson_interval(static_cast<int>(ssa->infeasible_samples()),
                      static_cast<int>(ssa->enforced_samples()));
  char feasibility[96];
  std::snprintf(feasibility, sizeof feasibility, "infeasible %.2f [%.2f, %.2f]",
                q.value, q.low, q.high);
  EXPECT_NE(r.output.find("feasibility"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(feasibility), std::string::npos)
      << feasibility << r.output;
  EXPECT_NE(slurp(fs::path(dir) / "leaderboard_tiny.md").find(feasibility),
            std::string::npos);
  EXPECT_NE(slurp(md).find("### Feasibility"), std::string::npos);
  // Stale certificates: the worst case stays, the feasibility goes.
  bis::v1::CertificateSet stale = certs;
  stale.mutable_provenance()->set_input_fingerprint("sha256:0");
  write_proto(folder / "certificates.binpb", stale, true);
  r = run_bis(headline);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("worst case"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("feasibility"), std::string::npos) << r.output;
  write_proto(folder / "certificates.binpb", certs, true);

  // A falsification of other inputs (here: another fingerprint) is stale:
  // no column.
  f.mutable_provenance()->set_input_fingerprint("sha256:0");
  write_proto(folder / "falsification.binpb", f, true);
  r = run_bis(headline);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.output.find("worst case"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("feasibility"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace bis::host
