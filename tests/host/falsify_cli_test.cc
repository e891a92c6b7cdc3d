// bis falsify as a user runs it: a counterexample is an ordinary scenario
// that bis run reproduces bit for bit, inside the envelope by an independent
// recomputation from the file; the same seed gives the same bytes with one
// and two jobs; bad flags are one line and exit 2 and lose nothing.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>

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

// SSA at its defaults on ball3d, whose recorded humans it keeps away from
// but which a plausible human reaches (docs/worst-case.md's figures).
const std::string kConfig = "--robot=ball3d --controller=ssa --scenario=" +
                            std::string(BIS_SOURCE_DIR) +
                            "/scenarios/smoke/scenario_003.txtpb --seed=5 ";

bis::v1::FalsificationResult read_falsification(const std::string& dir) {
  bis::v1::FalsificationResult r;
  read_proto(dir + "/falsification.binpb", &r);
  return r;
}

TEST(FalsifyCli, ACounterexampleIsAScenarioThatBisRunReproduces) {
  const std::string dir = scratch_dir("falsify_cx");
  const auto r =
      run_bis("falsify " + kConfig + "--budget=320 --out=" + dir + "/f");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto f = read_falsification(dir + "/f");
  ASSERT_EQ(f.searches_size(), 1);
  const auto& s = f.searches(0);
  ASSERT_TRUE(s.found()) << r.output;
  ASSERT_GE(s.counterexamples_size(), 1);
  EXPECT_GT(s.evaluations_to_first_collision(), 0u);
  EXPECT_LE(s.evaluations_to_first_collision(), s.evaluations());
  const std::string cx = dir + "/f/" + s.counterexamples(0);

  // Inside the envelope, recomputed from the file alone.
  bis::v1::Scenario scen;
  read_proto(cx, &scen);
  const double dt = scen.frame_period();
  const bis::v1::Agent* human = nullptr;
  for (const auto& a : scen.agents())
    if (a.role() == bis::v1::Agent::HUMAN) human = &a;
  ASSERT_NE(human, nullptr);
  ASSERT_EQ(human->recorded_size(), static_cast<int>(scen.frame_count()));
  for (int t = 0; t + 1 < human->recorded_size(); ++t) {
    const auto& a = human->recorded(t);
    const auto& b = human->recorded(t + 1);
    for (double v : {a.velocity().x(), a.velocity().y(), a.velocity().z()})
      ASSERT_LE(std::abs(v), 2.0 + 1e-12) << "frame " << t;
    for (double acc : {(b.velocity().x() - a.velocity().x()) / dt,
                       (b.velocity().y() - a.velocity().y()) / dt,
                       (b.velocity().z() - a.velocity().z()) / dt})
      ASSERT_LE(std::abs(acc), 4.0 * (1 + 1e-9)) << "frame " << t;
  }

  // bis run on it: the same episode, metric for metric, bit for bit, and
  // the same frames in contact.
  const auto run = run_bis(
      "run --robot=ball3d --controller=ssa --trace "
      "--scenario=" +
      cx + " --out=" + dir + "/run.binpb");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  bis::v1::ResultFile result;
  read_result(dir + "/run.binpb", &result);
  ASSERT_EQ(result.episodes_size(), 1);
  const auto& e = result.episodes(0);
  EXPECT_EQ(e.metrics().SerializeAsString(),
            s.best_metrics().SerializeAsString());
  EXPECT_GT(e.metrics().collision_frames(), 0);
  std::vector<uint32_t> frames;
  for (int t = 0; t < e.trace().distance_size(); ++t)
    if (e.trace().distance(t) < 1.0) frames.push_back(t);
  EXPECT_EQ(frames, std::vector<uint32_t>(s.collision_frames().begin(),
                                          s.collision_frames().end()));
}

TEST(FalsifyCli, TheSameSeedGivesTheSameBytesWithOneAndTwoJobs) {
  const std::string dir = scratch_dir("falsify_jobs");
  for (int jobs : {1, 2}) {
    const auto r = run_bis("falsify " + kConfig +
                           "--budget=96 --jobs=" + std::to_string(jobs) +
                           " --out=" + dir + "/j" + std::to_string(jobs));
    ASSERT_EQ(r.exit_code, 0) << r.output;
  }
  auto a = read_falsification(dir + "/j1");
  auto b = read_falsification(dir + "/j2");
  a.clear_provenance();
  b.clear_provenance();
  EXPECT_EQ(serialize_deterministic(a), serialize_deterministic(b));
  ASSERT_EQ(a.searches(0).counterexamples_size(),
            b.searches(0).counterexamples_size());
  for (const auto& name : a.searches(0).counterexamples())
    EXPECT_EQ(bis::testing::read_file(dir + "/j1/" + name),
              bis::testing::read_file(dir + "/j2/" + name));
  // Another seed searches elsewhere.
  const auto r = run_bis("falsify " + kConfig +
                         "--budget=96 --seed=6 --out=" + dir + "/s4");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  auto c = read_falsification(dir + "/s4");
  c.clear_provenance();
  EXPECT_NE(serialize_deterministic(a), serialize_deterministic(c));
}

TEST(FalsifyCli, ShardsJoinIntoTheWholeRunByteForByte) {
  const std::string dir = scratch_dir("falsify_shards");
  {
    std::ofstream e(dir + "/x.experiment");
    e << "name: \"x\"\nscenarios: \"" << BIS_SOURCE_DIR
      << "/scenarios/smoke\"\nrobots { plugin: \"ball3d\" }\n"
         "controllers { plugin: \"ssa\" }\ncontrollers { plugin: \"pfm\" }\n";
  }
  const std::string common = "falsify --experiment=" + dir +
                             "/x.experiment --scenario_limit=2 --budget=48 "
                             "--seeds=2 ";
  ASSERT_EQ(run_bis(common + "--out=" + dir + "/all").exit_code, 0);
  for (int i = 0; i < 2; ++i)
    ASSERT_EQ(run_bis(common + "--jobs=1 --shard=" + std::to_string(i) +
                      "/2 --out=" + dir + "/s" + std::to_string(i))
                  .exit_code,
              0);
  const auto joined = run_bis("falsify --join=" + dir + "/s1," + dir +
                              "/s0 --out=" + dir + "/joined");
  ASSERT_EQ(joined.exit_code, 0) << joined.output;
  auto whole = read_falsification(dir + "/all");
  auto parts = read_falsification(dir + "/joined");
  EXPECT_EQ(whole.total_searches(), 8u);
  whole.clear_provenance();
  parts.clear_provenance();
  EXPECT_EQ(serialize_deterministic(whole), serialize_deterministic(parts));
  int files = 0;
  for (const auto& s : whole.searches())
    for (const auto& name : s.counterexamples()) {
      ++files;
      EXPECT_EQ(bis::testing::read_file(dir + "/all/" + name),
                bis::testing::read_file(dir + "/joined/" + name));
    }
  EXPECT_GT(files, 0);
  // A shard missing, or one of another run, is refused naming it.
  const auto missing =
      run_bis("falsify --join=" + dir + "/s0 --out=" + dir + "/j2");
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.output.find("--join: search 1 of 8 is in no shard given"),
            std::string::npos)
      << missing.output;
  // The second seed of a search is the search a run with that seed makes.
  const std::string single = "falsify --experiment=" + dir +
                             "/x.experiment --scenario_limit=2 --budget=48 ";
  ASSERT_EQ(run_bis(single + "--seed=2 --out=" + dir + "/seed2").exit_code, 0);
  auto second = read_falsification(dir + "/seed2").searches(0);
  auto from_pair = whole.searches(1);
  EXPECT_EQ(from_pair.seed(), 2u);
  EXPECT_EQ(second.seed(), 2u);
  EXPECT_EQ(from_pair.best_by_batch_size(), second.best_by_batch_size());
  EXPECT_EQ(from_pair.best_metrics().SerializeAsString(),
            second.best_metrics().SerializeAsString());
  EXPECT_EQ(from_pair.evaluations_to_first_collision(),
            second.evaluations_to_first_collision());
  ASSERT_EQ(run_bis(common + "--seed=9 --shard=1/2 --out=" + dir + "/other")
                .exit_code,
            0);
  const auto other = run_bis("falsify --join=" + dir + "/s0," + dir +
                             "/other --out=" + dir + "/j3");
  EXPECT_EQ(other.exit_code, 2);
  EXPECT_NE(other.output.find(dir + "/other: options: other search options"),
            std::string::npos)
      << other.output;
}

TEST(FalsifyCli, ItsReproduceCommandReproducesUnderTheOriginalsSemantics) {
  // An experiment with the original's options (true state, one frame of
  // look-ahead) and a labelled, parameterised method: the recorded bis run
  // command carries them as flags.
  const std::string dir = scratch_dir("falsify_reproduce");
  {
    std::ofstream e(dir + "/x.experiment");
    e << "name: \"x\"\nscenarios: \"" << BIS_SOURCE_DIR
      << "/scenarios/original\"\nrobots { plugin: \"unicycle\" }\n"
         "controllers { plugin: \"ssa\" label: \"careful\" grid { name: "
         "\"d_min\" values: [2] } grid { name: \"bis_margin\" values: [1] } "
         "}\noptions { estimation: GROUND_TRUTH frame_timing: BIS_LOOKAHEAD "
         "}\n";
  }
  const auto r = run_bis(
      "falsify --experiment=" + dir +
      "/x.experiment --scenario_limit=1 --budget=64 --out=" + dir + "/f");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto f = read_falsification(dir + "/f");
  const auto& s = f.searches(0);
  ASSERT_TRUE(s.found()) << r.output;
  const std::string& cmd = s.reproduce();
  ASSERT_EQ(cmd.rfind("bis run ", 0), 0u) << cmd;
  EXPECT_NE(cmd.find("--estimation=ground_truth"), std::string::npos) << cmd;
  EXPECT_NE(cmd.find("--frame_timing=bis_lookahead"), std::string::npos) << cmd;
  EXPECT_NE(cmd.find("--param d_min=2"), std::string::npos) << cmd;
  // Run where the result is, as the record says.
  const auto run =
      bis::testing::run_command("cd '" + dir + "/f' && " + BIS_BINARY +
                                cmd.substr(3) + " --out=" + dir + "/run.binpb");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  bis::v1::ResultFile result;
  read_result(dir + "/run.binpb", &result);
  EXPECT_EQ(result.episodes(0).metrics().SerializeAsString(),
            s.best_metrics().SerializeAsString());
  // Without the look-ahead the same file is another episode: the option
  // matters, so the command must carry it.
  std::string causal = cmd.substr(4);
  causal.replace(causal.find(" --frame_timing=bis_lookahead"),
                 std::string(" --frame_timing=bis_lookahead").size(), "");
  ASSERT_EQ(
      bis::testing::run_command("cd '" + dir + "/f' && " + BIS_BINARY + " " +
                                causal + " --out=" + dir + "/causal.binpb")
          .exit_code,
      0);
  bis::v1::ResultFile other;
  read_result(dir + "/causal.binpb", &other);
  EXPECT_NE(other.episodes(0).metrics().SerializeAsString(),
            s.best_metrics().SerializeAsString());
}

// --track searches the configuration behind each method's hybrid score,
// recomputed here from the track's episodes: the largest mean efficiency
// among the configurations with fewer than 0.05 collisions per episode and
// every episode OK.
TEST(FalsifyCli, ATracksHybridScoreConfigurationsAreTheOnesSearched) {
  const std::string dir = scratch_dir("falsify_track");
  {
    std::ofstream e(dir + "/t.experiment");
    e << "name: \"t\"\nscenarios: \"" << BIS_SOURCE_DIR
      << "/scenarios/smoke\"\nrobots { plugin: \"ball3d\" }\n"
      << "controllers { plugin: \"ssa\" grid { name: \"eta\" values: [1, 4, "
         "8] } grid { name: \"d_min\" values: [1, 3] } }\n"
      << "controllers { plugin: \"pfm\" grid { name: \"d_min\" values: [1, "
         "3] } }\n";
  }
  ASSERT_EQ(run_bis("sweep --experiment=" + dir + "/t.experiment --out=" + dir +
                    "/t.binpb")
                .exit_code,
            0);
  bis::v1::ResultFile track;
  read_result(dir + "/t.binpb", &track);
  std::map<std::string, std::pair<double, std::string>> best;  // by method
  const int S = track.scenarios_size();
  for (int c = 0; c < track.configurations_size(); ++c) {
    double eff = 0, coll = 0;
    int ok = 0;
    for (const auto& e : track.episodes())
      if (static_cast<int>(e.configuration()) == c &&
          e.status() == bis::v1::Episode::OK) {
        eff += e.metrics().efficiency();
        coll += e.metrics().collisions();
        ++ok;
      }
    const auto& cfg = track.configurations(c);
    if (ok != S || coll / S >= 0.05) continue;
    auto& b = best[cfg.controller_label()];
    if (b.second.empty() || eff / S > b.first) b = {eff / S, cfg.id()};
  }
  ASSERT_FALSE(best.empty());
  const auto r = run_bis("falsify --track=" + dir + "/t.binpb --budget=32 " +
                         "--scenario_limit=1 --out=" + dir + "/f");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto f = read_falsification(dir + "/f");
  std::set<std::string> searched, expected;
  for (const auto& s : f.searches()) searched.insert(s.configuration().id());
  for (const auto& [method, b] : best) expected.insert(b.second);
  EXPECT_EQ(searched, expected) << r.output;
  for (const char* method : {"ssa", "pfm"})
    if (best.count(method) == 0)
      EXPECT_NE(r.output.find(std::string("ball3d/") + method +
                              ": no hybrid score (null)"),
                std::string::npos)
          << r.output;
  // The track's bytes are an input of the result.
  bool recorded = false;
  for (const auto& i : f.provenance().inputs())
    recorded = recorded || i.what() == "experiment";
  EXPECT_TRUE(recorded);
  // One of --experiment and --track.
  const auto both =
      run_bis("falsify --track=" + dir + "/t.binpb --experiment=" + dir +
              "/t.experiment --out=" + dir + "/g");
  EXPECT_EQ(both.exit_code, 2);
  EXPECT_EQ(both.output,
            "bis falsify: --experiment and --track: expected one of them\n");
}

TEST(FalsifyCli, BadRequestsAreOneLineAndLoseNothing) {
  const std::string dir = scratch_dir("falsify_bad");
  struct Case {
    std::string flags, message;
  } cases[] = {
      {"--optimizer=annealing",
       "bis falsify: --optimizer: expected cmaes or random, got 'annealing'"},
      {"--budget=3",
       "bis falsify: --budget: expected at least --population (16) and at "
       "most 100000000, got 3"},
      {"--objective=speed",
       "bis falsify: --objective: expected distance or deviation, got "
       "'speed'"},
      {"--population=4",
       "bis falsify: --population: expected 5 to 10000, got 4"},
  };
  for (const auto& c : cases) {
    const auto r = run_bis("falsify " + kConfig + c.flags + " --out=" + dir);
    EXPECT_EQ(r.exit_code, 2) << c.flags;
    EXPECT_EQ(r.output, c.message + "\n") << c.flags;
  }
  // An existing result is not replaced without --force.
  ASSERT_EQ(
      run_bis("falsify " + kConfig + "--budget=32 --out=" + dir).exit_code, 0);
  const std::string before =
      bis::testing::read_file(dir + "/falsification.binpb");
  const auto again = run_bis("falsify " + kConfig + "--budget=48 --out=" + dir);
  EXPECT_EQ(again.exit_code, 2);
  EXPECT_NE(again.output.find("falsification.binpb: already exists (pass "
                              "--force to replace it)"),
            std::string::npos)
      << again.output;
  EXPECT_EQ(bis::testing::read_file(dir + "/falsification.binpb"), before);
}

}  // namespace
}  // namespace bis::host
