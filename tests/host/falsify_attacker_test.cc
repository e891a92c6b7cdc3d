// bis falsify --space=attacker: the closed-loop attacker's parameters as
// the search space. Its counterexample, run with the recorded command,
// is the search's episode bit for bit; the attacker's motion stays in the
// envelope (recomputed from the trace); the same seed gives the same bytes
// with one and two jobs; worlds an attacker cannot act in are refused.
#include <gtest/gtest.h>

#include <cmath>

#include "bis/falsification.pb.h"
#include "bis/result.pb.h"
#include "falsify/attacker_space.h"
#include "io/proto_io.h"
#include "results/result_format.h"
#include "support/command.hpp"

namespace bis::host {
namespace {

using bis::testing::run_bis;
using bis::testing::run_command;
using bis::testing::scratch_dir;

const std::string kWorld = "--robot=unicycle --controller=ssa --scenario=" +
                           std::string(BIS_SOURCE_DIR) +
                           "/scenarios/smoke/scenario_003.txtpb ";

TEST(AttackerSpace, ParametersSpanTheirRangesAndReadBack) {
  const auto lo = attacker_params({-1, -1, -1});
  const auto hi = attacker_params({1, 1, 1});
  const auto mid = attacker_params({0, 0, 0});
  EXPECT_EQ(lo[0].second, "0.5");
  EXPECT_EQ(hi[0].second, "20");
  EXPECT_DOUBLE_EQ(std::stod(mid[0].second), 0.5 * std::sqrt(40.0));
  EXPECT_EQ(lo[1].second, "0");
  EXPECT_EQ(hi[1].second, "3");
  EXPECT_EQ(mid[2].second, "0.5");
  // Clamped outside the box.
  EXPECT_EQ(attacker_params({5, -9, 2})[0].second, "20");
  EXPECT_EQ(attacker_params({5, -9, 2})[1].second, "0");
}

TEST(FalsifyAttacker, ItsCounterexampleReproducesAndStaysInTheEnvelope) {
  const std::string dir = scratch_dir("falsify_attacker");
  const auto r = run_bis("falsify " + kWorld +
                         "--space=attacker --budget=64 --out=" + dir + "/f");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  bis::v1::FalsificationResult f;
  read_proto(dir + "/f/falsification.binpb", &f);
  EXPECT_EQ(f.options().space(), "attacker");
  ASSERT_EQ(f.searches_size(), 1);
  const auto& s = f.searches(0);
  ASSERT_TRUE(s.found()) << r.output;
  ASSERT_EQ(s.human_params_size(), 3);
  EXPECT_GT(s.robustness_margin(), 0);
  const std::string& cmd = s.reproduce();
  EXPECT_NE(cmd.find("--human_policy=attacker --human_param gain="),
            std::string::npos)
      << cmd;
  const auto run =
      run_command("cd '" + dir + "/f' && " + BIS_BINARY + cmd.substr(3) +
                  " --trace --out=" + dir + "/run.binpb");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  bis::v1::ResultFile result;
  read_result(dir + "/run.binpb", &result);
  const auto& e = result.episodes(0);
  EXPECT_EQ(e.metrics().SerializeAsString(),
            s.best_metrics().SerializeAsString());
  // The frames in contact, recomputed from the trace (1 m: the collision
  // distance of the unscaled world).
  std::vector<uint32_t> contact;
  for (int t = 0; t < e.trace().distance_size(); ++t)
    if (e.trace().distance(t) < 1.0) contact.push_back(t);
  EXPECT_EQ(contact, std::vector<uint32_t>(s.collision_frames().begin(),
                                           s.collision_frames().end()));
  // The envelope, per axis, from the traced positions and velocities.
  const auto& h = e.trace().human_state();
  const double dt = 0.05;
  ASSERT_GT(h.size(), 12);
  for (int t = 0; t + 1 < h.size() / 6; ++t)
    for (int i = 0; i < 3; ++i) {
      EXPECT_LE(std::abs(h[6 * t + 3 + i]), 2.0 + 1e-9) << t;
      EXPECT_LE(std::abs(h[6 * (t + 1) + 3 + i] - h[6 * t + 3 + i]) / dt,
                4.0 + 1e-6)
          << t;
    }
  // The world is ordinary otherwise: without the parameters it is another
  // episode.
  const std::string plain = cmd.substr(0, cmd.find(" --human_policy"));
  ASSERT_EQ(
      run_command("cd '" + dir + "/f' && " + BIS_BINARY + plain.substr(3) +
                  " --human_policy=attacker --human_param gain=0.5 "
                  "--out=" +
                  dir + "/other.binpb")
          .exit_code,
      0);
  bis::v1::ResultFile other;
  read_result(dir + "/other.binpb", &other);
  EXPECT_NE(other.episodes(0).metrics().SerializeAsString(),
            s.best_metrics().SerializeAsString());
}

TEST(FalsifyAttacker, TheSameSeedGivesTheSameBytesWithOneAndTwoJobs) {
  const std::string dir = scratch_dir("falsify_attacker_jobs");
  for (int jobs : {1, 2})
    ASSERT_EQ(run_bis("falsify " + kWorld + "--space=attacker --budget=48 " +
                      "--jobs=" + std::to_string(jobs) + " --out=" + dir +
                      "/j" + std::to_string(jobs))
                  .exit_code,
              0);
  bis::v1::FalsificationResult a, b;
  read_proto(dir + "/j1/falsification.binpb", &a);
  read_proto(dir + "/j2/falsification.binpb", &b);
  a.clear_provenance();
  b.clear_provenance();
  EXPECT_EQ(serialize_deterministic(a), serialize_deterministic(b));
}

TEST(FalsifyAttacker, WorldsItCannotActInAreRefused) {
  const std::string dir = scratch_dir("falsify_attacker_bad");
  struct Case {
    std::string flags, message;
  } cases[] = {
      {"--space=attacker --frame_timing=bis_lookahead",
       "bis falsify: --space=attacker: the world's frame_timing is "
       "BIS_LOOKAHEAD, which needs replayed humans (an attacker acts; use "
       "causal)"},
      {"--space=attacker --human_policy=heuristic_human --human=adversarial",
       "bis falsify: --space=attacker: the world's options name a human "
       "policy already (the search sets the attacker's)"},
      {"--space=attacker --objective=deviation",
       "bis falsify: --objective: the attacker's space takes distance only "
       "(its humans have no recording to deviate from by choice)"},
      {"--space=wander",
       "bis falsify: --space: expected path or attacker, got 'wander'"},
  };
  for (const auto& c : cases) {
    const auto r = run_bis("falsify " + kWorld + c.flags + " --out=" + dir);
    EXPECT_EQ(r.exit_code, 2) << c.flags;
    EXPECT_EQ(r.output, c.message + "\n") << c.flags;
  }
}

}  // namespace
}  // namespace bis::host
