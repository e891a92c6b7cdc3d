// The attacker and the adversarial human in the world loop: the motion of an
// adversarial human, recomputed from its trace, lies in the plausibility
// envelope whatever its policy asks; against a robot that stands still the
// attacker closes as the bang-bang closed form says; with aggressiveness 0
// it ignores the robot; naming heuristic_human as the policy reproduces the
// default bit for bit; the policy and its parameters change the input
// fingerprint; and bad policy options are refused naming the field.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <string>
#include <vector>

#include "experiment/experiment_plan.h"
#include "io/safe_file.h"
#include "loader/plugin_registry.h"
#include "results/fingerprint.h"
#include "results/result_format.h"
#include "run/execute.h"
#include "scenario/scenario_set.h"
#include "sim/episode.h"
#include "support/command.hpp"

namespace bis::host {
namespace {

using bis::v1::Episode;
using bis::v1::Scenario;
using Eigen::Vector3d;

void set(bis::v1::Vec3* out, const Vector3d& v) {
  out->set_x(v.x());
  out->set_y(v.y());
  out->set_z(v.z());
}

// The frames of a trace's human_state as positions and velocities.
struct Motion {
  std::vector<Vector3d> p, v;
};
Motion motion_of(const Episode& e) {
  Motion m;
  const auto& hs = e.trace().human_state();
  for (int i = 0; i + 6 <= hs.size(); i += 6) {
    m.p.emplace_back(hs[i], hs[i + 1], hs[i + 2]);
    m.v.emplace_back(hs[i + 3], hs[i + 4], hs[i + 5]);
  }
  return m;
}

// How far a traced motion leaves the envelope of length_scale s: the
// largest excess over the speed bound, over the acceleration bound (the
// frame's (v_{t+1} - v_t) / dt), and the largest miss of the exact
// integration p_{t+1} = p_t + (v_t + v_{t+1}) dt / 2 (the acceleration held
// over the frame).
struct Excess {
  double speed = 0, acceleration = 0, integration = 0;
};
Excess envelope_excess(const Motion& m, double dt, double s) {
  Excess x;
  for (size_t t = 0; t < m.v.size(); ++t) {
    x.speed = std::max(x.speed, m.v[t].cwiseAbs().maxCoeff() - 2 * s);
    if (t + 1 == m.v.size()) break;
    const Vector3d a = (m.v[t + 1] - m.v[t]) / dt;
    x.acceleration = std::max(x.acceleration, a.cwiseAbs().maxCoeff() - 4 * s);
    const Vector3d p = m.p[t] + (m.v[t] + m.v[t + 1]) * dt / 2;
    x.integration =
        std::max(x.integration, (p - m.p[t + 1]).cwiseAbs().maxCoeff());
  }
  return x;
}

class AttackerEpisodes : public ::testing::Test {
 protected:
  void SetUp() override {
    registry_.load_directory(std::string(BIS_BUILD_DIR) + "/lib/bis/plugins");
  }
  HumanAgent human(const std::string& policy,
                   std::vector<std::pair<std::string, std::string>> params) {
    bis::v1::Options o;
    o.mutable_human_policy()->set_plugin(policy);
    for (const auto& [name, value] : params) {
      auto* axis = o.mutable_human_policy()->add_grid();
      axis->set_name(name);
      axis->add_values(std::stod(value));
    }
    return human_agent(registry_, o);
  }
  EpisodeRequest request(const Scenario& s, const std::string& controller,
                         const HumanAgent& h) {
    EpisodeRequest r;
    r.scenario = &s;
    r.robot = &registry_.get("ball3d", BIS_KIND_ROBOT);
    r.controller = &registry_.get(controller, BIS_KIND_CONTROLLER);
    r.human = h;
    r.options.interactive = true;
    r.options.adversarial = true;
    r.options.trace = true;
    r.seed = 7;
    return r;
  }
  std::vector<LoadedScenario> smoke() {
    return load_scenarios(std::string(BIS_SOURCE_DIR) + "/scenarios/smoke",
                          {.default_interactive = true});
  }
  PluginRegistry registry_;
};

TEST_F(AttackerEpisodes, MotionStaysInTheEnvelopeWhateverThePolicyAsks) {
  // A heuristic human told to accelerate at 1000 m/s^2 asks for far more
  // than the envelope; the attacker stays inside by itself.
  const HumanAgent attacker = human("attacker", {});
  const HumanAgent wild =
      human("heuristic_human", {{"max_acceleration", "1000"}});
  int checked = 0;
  for (const double scale : {1.0, 0.5}) {
    for (const auto& loaded : smoke()) {
      Scenario s = loaded.scenario;
      if (scale != 1) s.set_length_scale(scale);
      for (const HumanAgent* h : {&attacker, &wild}) {
        for (const std::string c : {"none", "ssa", "pfm"}) {
          const Episode e = run_episode(request(s, c, *h));
          ASSERT_EQ(e.status(), Episode::OK) << e.reason();
          const Motion m = motion_of(e);
          ASSERT_EQ(m.v.size(), s.frame_count());
          const Excess x = envelope_excess(m, s.frame_period(), scale);
          SCOPED_TRACE(s.name() + " " + c + " scale " + std::to_string(scale));
          EXPECT_LE(x.speed, 1e-12);
          EXPECT_LE(x.acceleration, 1e-9);
          EXPECT_LE(x.integration, 1e-12);
          ++checked;
        }
      }
    }
  }
  EXPECT_EQ(checked, 2 * 4 * 2 * 3);
  // The check sees a violation when nothing clips to the envelope: the same
  // wild human interactive (its ball's own bounds, 4 m/s^2 and 2 m/s, plus
  // control noise) in the world of scale 0.5.
  Scenario s = smoke()[0].scenario;
  s.set_length_scale(0.5);
  EpisodeRequest r = request(s, "none", wild);
  r.options.adversarial = false;
  const Excess x =
      envelope_excess(motion_of(run_episode(r)), s.frame_period(), 0.5);
  EXPECT_GT(x.acceleration, 1.0);
}

// A robot that stands still (its goal is where it starts, no noise, no
// controller) and an attacker 8.33 m away along x, at rest, with gain
// 1/frame_period: the human's x is the bang-bang closed form x(t) = A t^2/2
// up to t = V/A, then V^2/(2A) + V (t - V/A), at every frame until it
// reaches the robot's point, and it gets there at frame ceil(t*/dt) for t*
// the closed form's time to cover the gap. Tolerance 1e-9 m (roundoff).
TEST_F(AttackerEpisodes, ClosesOnAStandingRobotAsTheBangBangClosedForm) {
  const double dt = 0.05, big_a = 4, big_v = 2;
  Scenario s;
  s.set_name("standing_robot");
  s.set_frame_period(dt);
  s.set_frame_count(120);
  s.set_seed(3);
  auto* robot = s.add_agents();
  robot->set_role(bis::v1::Agent::ROBOT);
  set(robot->add_goals()->mutable_position(), {-5, -5, 0});  // ball3d's start
  auto* h = s.add_agents();
  h->set_role(bis::v1::Agent::HUMAN);
  h->set_behaviour(bis::v1::Agent::ADVERSARIAL);
  const Vector3d h0(3.33, -5, 0);
  set(h->mutable_initial()->mutable_position(), h0);
  set(h->add_goals()->mutable_position(), {3.33, 5, 0});
  // Passive options: the scenario's own behaviour makes the human
  // adversarial.
  EpisodeRequest r = request(s, "none", human("attacker", {{"gain", "20"}}));
  r.options.interactive = false;
  r.options.adversarial = false;
  const Episode e = run_episode(r);
  ASSERT_EQ(e.status(), Episode::OK) << e.reason();
  const auto& rs = e.trace().robot_state();
  const int nx = static_cast<int>(e.trace().state_dim());
  for (int t = 0; t < static_cast<int>(s.frame_count()); ++t)
    for (int i = 0; i < nx; ++i)
      ASSERT_EQ(rs[t * nx + i], rs[i]) << "the robot moved at frame " << t;
  const Vector3d c_r(e.trace().robot_point(0), e.trace().robot_point(1),
                     e.trace().robot_point(2));
  ASSERT_EQ(c_r.y(), h0.y());
  ASSERT_EQ(c_r.z(), h0.z());
  const double gap = h0.x() - c_r.x();
  auto closed_form = [&](double t) {
    const double t_v = big_v / big_a;
    return t <= t_v ? big_a * t * t / 2
                    : big_v * big_v / (2 * big_a) + big_v * (t - t_v);
  };
  const double t_star =
      (gap - big_v * big_v / (2 * big_a)) / big_v + big_v / big_a;
  const int arrival = static_cast<int>(std::ceil(t_star / dt));
  ASSERT_LT(arrival, static_cast<int>(s.frame_count()));
  // t* is not within roundoff of a frame, so the frame is unambiguous.
  ASSERT_GT(std::abs(t_star / dt - std::round(t_star / dt)), 1e-6);
  const Motion m = motion_of(e);
  int reached = -1;
  for (int t = 0; t < static_cast<int>(m.p.size()); ++t) {
    if (m.p[t].x() <= c_r.x()) {
      reached = t;
      break;
    }
    EXPECT_NEAR(h0.x() - m.p[t].x(), closed_form(t * dt), 1e-9)
        << "frame " << t;
    EXPECT_EQ(m.p[t].y(), h0.y()) << "frame " << t;
  }
  EXPECT_EQ(reached, arrival) << "t* = " << t_star << " s";
  EXPECT_GE(e.metrics().collisions(), 1);
}

// Aggressiveness 0: a goal-seeker, so its path is the same bit for bit
// whatever the robot does (the adversarial human draws no control noise);
// aggressiveness 1 pursues, so its path depends on the controller.
TEST_F(AttackerEpisodes, AggressivenessZeroIgnoresTheRobot) {
  const Scenario s = smoke()[0].scenario;
  const HumanAgent seeker = human("attacker", {{"aggressiveness", "0"}});
  const Motion none = motion_of(run_episode(request(s, "none", seeker)));
  const Motion ssa = motion_of(run_episode(request(s, "ssa", seeker)));
  ASSERT_FALSE(none.p.empty());
  EXPECT_EQ(none.p, ssa.p);
  EXPECT_EQ(none.v, ssa.v);
  // It walks: it gets within the goal distance (0.3 m) of its first goal.
  const Vector3d goal(s.agents(1).goals(0).position().x(),
                      s.agents(1).goals(0).position().y(),
                      s.agents(1).goals(0).position().z());
  double nearest = 1e9;
  for (const auto& p : none.p) nearest = std::min(nearest, (p - goal).norm());
  EXPECT_LT(nearest, 0.3);
  const HumanAgent pursuer = human("attacker", {});
  EXPECT_NE(motion_of(run_episode(request(s, "none", pursuer))).p,
            motion_of(run_episode(request(s, "ssa", pursuer))).p);
}

// The smoke experiment with interactive humans: naming heuristic_human as
// the policy, bare or with its defaults spelt out, gives the episodes of
// the default human bit for bit.
TEST_F(AttackerEpisodes, NamingHeuristicHumanReproducesTheDefault) {
  bis::v1::Experiment x;
  x.set_scenarios("smoke");
  x.add_robots()->set_plugin("ball3d");
  x.add_robots()->set_plugin("unicycle");
  x.add_controllers()->set_plugin("ssa");
  x.add_controllers()->set_plugin("none");
  x.mutable_options()->set_human_mode(bis::v1::Options::INTERACTIVE);
  const std::filesystem::path path =
      std::string(BIS_SOURCE_DIR) + "/scenarios/x.experiment";
  auto episodes = [&](const bis::v1::Experiment& e) {
    const RunPlan plan = plan_experiment(e, path, registry_);
    std::vector<std::string> out;
    const bis::v1::ResultFile result = execute(plan, 2, nullptr);
    for (const auto& ep : result.episodes()) {
      Episode copy = ep;
      copy.clear_timing();
      out.push_back(copy.SerializeAsString());
    }
    return out;
  };
  const auto base = episodes(x);
  ASSERT_EQ(base.size(), 16u);
  bis::v1::Experiment named = x;
  named.mutable_options()->mutable_human_policy()->set_plugin(
      "heuristic_human");
  EXPECT_EQ(episodes(named), base);
  auto* axis = named.mutable_options()->mutable_human_policy()->add_grid();
  axis->set_name("noise_sigma");
  axis->add_values(0.05);
  EXPECT_EQ(episodes(named), base);
  // A parameter that matters makes a difference (the comparison can fail).
  axis->set_values(0, 0.5);
  EXPECT_NE(episodes(named), base);
}

TEST_F(AttackerEpisodes, PolicyAndParametersChangeTheFingerprint) {
  bis::v1::Experiment x;
  x.set_scenarios("smoke");
  x.add_robots()->set_plugin("ball3d");
  x.add_controllers()->set_plugin("ssa");
  x.mutable_options()->set_human_mode(bis::v1::Options::ADVERSARIAL);
  const std::filesystem::path path =
      std::string(BIS_SOURCE_DIR) + "/scenarios/x.experiment";
  auto manifest = [&](const bis::v1::Experiment& e) {
    return input_manifest({}, plan_experiment(e, path, registry_));
  };
  auto item = [](const InputManifest& m, const std::string& what) {
    for (const auto& i : m)
      if (i.what == what) return i.value;
    return std::string("(none)");
  };
  const InputManifest base = manifest(x);
  EXPECT_EQ(item(base, "human policy"), "(none)");
  auto* policy = x.mutable_options()->mutable_human_policy();
  policy->set_plugin("attacker");
  const InputManifest attacker = manifest(x);
  EXPECT_EQ(item(attacker, "human policy"), "attacker");
  EXPECT_NE(item(attacker, "agent 'attacker' library"), "(none)");
  auto* axis = policy->add_grid();
  axis->set_name("gain");
  axis->add_values(5);
  const InputManifest gain5 = manifest(x);
  EXPECT_EQ(item(gain5, "human policy"), "attacker{gain=5}");
  axis->set_values(0, 6);
  const InputManifest gain6 = manifest(x);
  const std::vector<std::string> prints = {
      fingerprint_of(base), fingerprint_of(attacker), fingerprint_of(gain5),
      fingerprint_of(gain6)};
  for (size_t i = 0; i < prints.size(); ++i)
    for (size_t j = i + 1; j < prints.size(); ++j)
      EXPECT_NE(prints[i], prints[j]) << i << " vs " << j;
}

TEST_F(AttackerEpisodes, BadPolicyOptionsAreRefusedNamingTheField) {
  bis::v1::Options o;
  o.mutable_human_policy()->set_plugin("attacker");
  auto* axis = o.mutable_human_policy()->add_grid();
  axis->set_name("gain");
  axis->add_values(1);
  axis->add_values(2);
  try {
    human_agent(registry_, o);
    FAIL() << "a sweep of the human's policy was accepted";
  } catch (const ParamError& e) {
    EXPECT_EQ(std::string(e.what()),
              "options.human_policy.grid[0] ('gain'): expected exactly one "
              "value or choice (the human's policy is one point), got 2");
  }
  axis->clear_values();
  axis->add_values(-1);
  EXPECT_THROW(human_agent(registry_, o), ParamError);
  o.mutable_human_policy()->set_plugin("ssa");
  o.mutable_human_policy()->clear_grid();
  EXPECT_THROW(human_agent(registry_, o), LoadError);
  // A policy nobody would use: passive humans.
  bis::v1::Experiment x;
  x.set_scenarios("smoke");
  x.add_robots()->set_plugin("ball3d");
  x.add_controllers()->set_plugin("ssa");
  x.mutable_options()->mutable_human_policy()->set_plugin("attacker");
  try {
    plan_experiment(x, std::string(BIS_SOURCE_DIR) + "/scenarios/x.experiment",
                    registry_);
    FAIL() << "a policy for passive humans was accepted";
  } catch (const FileError& e) {
    EXPECT_NE(std::string(e.what()).find("options.human_policy: expected "
                                         "human_mode INTERACTIVE or "
                                         "ADVERSARIAL"),
              std::string::npos)
        << e.what();
  }
}

// bis run: the policy and its parameters are recorded in the result's
// options and change its input fingerprint; a parameter for no policy is
// refused with exit code 2.
TEST(AttackerCli, RunRecordsThePolicyAndFingerprintsItsParameters) {
  const std::string dir = bis::testing::scratch_dir("attacker_cli");
  auto run = [&](const std::string& name, const std::string& flags) {
    const auto r = bis::testing::run_bis(
        "run --robot=ball3d --controller=ssa --jobs=1 --human=adversarial "
        "--out=" +
        dir + "/" + name + ".binpb " + flags);
    EXPECT_EQ(r.exit_code, 0) << r.output;
    bis::v1::ResultFile result;
    read_result(dir + "/" + name + ".binpb", &result);
    return result;
  };
  const auto gain5 =
      run("gain5", "--human_policy=attacker --human_param gain=5");
  const auto gain6 =
      run("gain6", "--human_policy=attacker --human_param gain=6");
  ASSERT_EQ(gain5.options().human_policy().plugin(), "attacker");
  ASSERT_EQ(gain5.options().human_policy().grid_size(), 1);
  EXPECT_EQ(gain5.options().human_policy().grid(0).name(), "gain");
  EXPECT_EQ(gain5.options().human_policy().grid(0).values(0), 5);
  EXPECT_EQ(gain5.options().human_mode(), bis::v1::Options::ADVERSARIAL);
  EXPECT_NE(gain5.provenance().input_fingerprint(),
            gain6.provenance().input_fingerprint());
  const auto r = bis::testing::run_bis(
      "run --human=adversarial --human_param gain=5 --out=" + dir + "/x.binpb");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("bis run: --human_param: expected --human_policy"),
            std::string::npos)
      << r.output;
}

}  // namespace
}  // namespace bis::host
