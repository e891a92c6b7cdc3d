// Scenario files and `bis generate` never give a silently wrong world, an
// error blamed on the wrong party, or a set that `bis run` refuses:
// exact sensing (measurement sigma 0) runs, out-of-range enums and numbers
// are refused naming the scenario field, and generate checks its flags and
// what it writes with `bis run`'s checks.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "bis/plugin.hpp"
#include "io/proto_io.h"
#include "loader/params.h"
#include "loader/plugin_registry.h"
#include "run/run_plan.h"
#include "scenario/scenario_set.h"
#include "sim/episode.h"
#include "support/command.hpp"

namespace bis::host {
namespace {

using bis::testing::run_bis;
using bis::testing::scratch_dir;

const std::string kInputs =
    std::string(BIS_SOURCE_DIR) + "/tests/fixtures/inputs";

// What the controller was told in each frame: the robot's state and the
// human's point and velocity (pair 0).
struct Seen {
  VecN x;
  Vec3 position, velocity;
};
std::vector<Seen> g_seen;

// Returns u0 and records what it is given.
class Recorder {
 public:
  static constexpr const char* kName = "recorder";
  static constexpr const char* kVersion = "0.0.1";
  static constexpr const char* kSummary = "Records what it is given.";
  static constexpr bis_param_decl kParams[] = {
      real_param("unused", 0.0, 0.0, 1.0, "No effect."),
  };
  explicit Recorder(const Params&) {}
  void compute_control(const ControlInput& in, ControlOutput&) {
    const ObstaclePair p = in.pair(0);
    g_seen.push_back({in.x, p.obstacle_point(), p.obstacle_point_velocity()});
  }
};

constexpr int kFrames = 20;

void set_vec(bis::v1::Vec3* out, double x, double y, double z) {
  out->set_x(x);
  out->set_y(y);
  out->set_z(z);
}

// The robot chases a goal past a human walking across; measurement noise
// sigma_m, control noise sigma_u.
bis::v1::Scenario exact_sensing_scenario(double sigma_m, double sigma_u) {
  bis::v1::Scenario s;
  s.set_name("exact");
  s.set_frame_period(0.05);
  s.set_frame_count(kFrames);
  s.set_seed(3);
  s.mutable_noise()->set_measurement_sigma(sigma_m);
  s.mutable_noise()->set_control_sigma(sigma_u);
  auto* robot = s.add_agents();
  robot->set_id("robot");
  robot->set_role(bis::v1::Agent::ROBOT);
  set_vec(robot->add_goals()->mutable_position(), 2, 1, 3);
  auto* human = s.add_agents();
  human->set_id("human");
  human->set_role(bis::v1::Agent::HUMAN);
  set_vec(human->add_goals()->mutable_position(), -3, -3, 3);
  set_vec(human->mutable_initial()->mutable_position(), 4, 3, 1);
  for (int r = 0; r < kFrames; ++r) {
    auto* rec = human->add_recorded();
    set_vec(rec->mutable_position(), 4 - 0.1 * r, 3 + 0.05 * r * r, 1);
    set_vec(rec->mutable_velocity(), -2, 2 * r, 0);
    set_vec(rec->mutable_acceleration(), 0, 40, 0);
  }
  return s;
}

class ExactSensing : public ::testing::TestWithParam<double> {
 protected:
  void SetUp() override {
    registry_.load_directory(std::string(BIS_BUILD_DIR) + "/lib/bis/plugins");
    recorder_.info = bis::controller_plugin<Recorder>();
    recorder_.path = "in-process";
  }
  PluginRegistry registry_;
  Plugin recorder_;
};

// With sigma_m = 0 the Kalman estimate (the paper's estimation) is the
// measurement, which is the truth: the controller sees the traced state.
// The innovation covariance is 0 there; it used to give NaN and fail every
// episode ("reference_control returned a non-finite u0[0]").
TEST_P(ExactSensing, EpisodeRunsAndItsEstimatesEqualTheTruth) {
  const bis::v1::Scenario scenario = exact_sensing_scenario(0, GetParam());
  validate_scenario(scenario, "exact.txtpb", ScenarioRules{});
  EpisodeRequest req;
  req.scenario = &scenario;
  req.robot = &registry_.get("ball3d", BIS_KIND_ROBOT);
  req.robot_params = resolve_params(*req.robot, {}, "test");
  req.controller = &recorder_;
  bis::v1::Options options;
  options.set_estimation(bis::v1::Options::KALMAN);
  req.options = episode_options(options);
  req.options.trace = true;
  req.seed = 5;
  g_seen.clear();
  const bis::v1::Episode e = run_episode(req);
  ASSERT_EQ(e.status(), bis::v1::Episode::OK) << e.reason();
  ASSERT_EQ(g_seen.size(), static_cast<size_t>(kFrames));
  const auto& x = e.trace().robot_state();
  const auto& h = e.trace().human_state();
  ASSERT_EQ(x.size(), 6 * kFrames);
  ASSERT_EQ(h.size(), 6 * kFrames);
  for (int t = 0; t < kFrames; ++t) {
    const std::string f = "frame " + std::to_string(t);
    ASSERT_EQ(g_seen[t].x.size(), 6) << f;
    for (int i = 0; i < 6; ++i)
      EXPECT_EQ(g_seen[t].x[i], x[6 * t + i]) << f << " robot x[" << i << "]";
    for (int i = 0; i < 3; ++i) {
      EXPECT_EQ(g_seen[t].position[i], h[6 * t + i]) << f << " human p";
      EXPECT_EQ(g_seen[t].velocity[i], h[6 * t + 3 + i]) << f << " human v";
    }
  }
  // The robot moved (the check is not of a world standing still).
  EXPECT_NE(x[6 * (kFrames - 1)], x[0]);
}

INSTANTIATE_TEST_SUITE_P(ControlNoise, ExactSensing,
                         ::testing::Values(0.0, 0.02));

// `bis run` on a malformed scenario: exit code 2, exactly one line naming
// the file and the field, nothing written.
std::string refused_line(const std::string& fixture, const std::string& dir) {
  const std::string file = kInputs + "/scenarios/" + fixture;
  const auto r =
      run_bis("run --robot=ball3d --controller=ssa --scenario=" + file +
              " --out=" + dir + "/out.binpb");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
  EXPECT_TRUE(std::filesystem::is_empty(dir)) << fixture << " wrote a file";
  const std::string prefix = "bis run: " + file + ": ";
  EXPECT_EQ(r.output.rfind(prefix, 0), 0u) << r.output;
  return r.output.substr(0, r.output.find('\n'));
}

// An agent of role 99 was neither ROBOT nor HUMAN and silently left the
// world.
TEST(ScenarioRanges, RoleOutOfRangeIsRefusedNamingTheField) {
  const std::string dir = scratch_dir("integrity_role");
  EXPECT_EQ(refused_line("role_out_of_range.txtpb", dir),
            "bis run: " + kInputs +
                "/scenarios/role_out_of_range.txtpb: agents[2].role: "
                "expected ROBOT or HUMAN, got 99");
}

// A half axis of 1e308 overflowed the distance and the obstacle vanished.
TEST(ScenarioRanges, HugeHalfAxisIsRefused) {
  const std::string dir = scratch_dir("integrity_half_axis");
  EXPECT_EQ(refused_line("huge_half_axis.txtpb", dir),
            "bis run: " + kInputs +
                "/scenarios/huge_half_axis.txtpb: "
                "obstacles[0].shape.capsule.half_axis.z: expected a number in "
                "[-10000, 10000] (m), got 1e+308");
}

// A frame period of 1e308 failed the episode in the robot plugin.
TEST(ScenarioRanges, HugeFramePeriodIsRefusedNamingTheScenarioField) {
  const std::string dir = scratch_dir("integrity_frame_period");
  const std::string line = refused_line("huge_frame_period.txtpb", dir);
  EXPECT_EQ(line, "bis run: " + kInputs +
                      "/scenarios/huge_frame_period.txtpb: frame_period: "
                      "expected a number in [0.0001, 10] (seconds per "
                      "frame), got 1e+308");
  EXPECT_EQ(line.find("robot '"), std::string::npos) << line;
}

// Every other range, on the values the world loop cannot take.
TEST(ScenarioRanges, EveryNumberIsRangeChecked) {
  const struct {
    const char* fixture;
    const char* field;
  } cases[] = {
      {"huge_noise.txtpb",
       "noise.measurement_sigma: expected a number in [0, "
       "1000] (state units), got 1e+200"},
      {"huge_goal_velocity.txtpb",
       "agents[1].goals[0].velocity.x: expected a number in [-10000, 10000] "
       "(m/s), got 1e+300"},
      {"huge_waypoint_time.txtpb",
       "obstacles[0].path.waypoints[1].time: expected a time > "
       "waypoints[0].time and <= 10000000 (s), got 1e+300"},
      {"box_yaw_in_degrees.txtpb",
       "obstacles[0].shape.box.yaw: expected a number in [-2 pi, 2 pi] (rad), "
       "got 45"},
  };
  const std::string dir = scratch_dir("integrity_ranges");
  for (const auto& c : cases) {
    EXPECT_EQ(
        refused_line(c.fixture, dir),
        "bis run: " + kInputs + "/scenarios/" + c.fixture + ": " + c.field);
  }
}

// Each bad flag: exit code 2, exactly the one line naming the flag and its
// range, and nothing written (not even the output folder).
TEST(GenerateFlags, EachOutOfRangeFlagIsRefusedAndWritesNothing) {
  const struct {
    const char* flags;
    const char* line;
  } cases[] = {
      {"--fps=1e-9", "--fps: expected a number in [0.1, 10000], got 1e-09"},
      {"--seconds=18001",
       "--seconds: expected a number > 0 giving 1 to 360000 frames at "
       "--fps=20 (at most 18000 s), got 18001"},
      {"--seconds=0.01",
       "--seconds: expected a number > 0 giving 1 to 360000 frames at "
       "--fps=20 (at most 18000 s), got 0.01"},
      {"--scale=1e308",
       "--scale: expected a number in [0.001, 1000], got "
       "1e+308"},
      {"--count=0", "--count: expected 1 to 100000, got 0"},
  };
  const std::string dir = scratch_dir("integrity_generate_flags");
  for (const auto& c : cases) {
    const auto r = run_bis(std::string("generate --count=1 ") + c.flags +
                           " --out=" + dir + "/set");
    EXPECT_EQ(r.exit_code, 2) << c.flags << "\n" << r.output;
    EXPECT_EQ(r.output, std::string("bis generate: ") + c.line + "\n")
        << c.flags;
    EXPECT_TRUE(std::filesystem::is_empty(dir)) << c.flags << " wrote";
  }
}

// Whatever the flags, generate either refuses (exit code 2, nothing
// written) or writes a set that `bis run` loads: the same validation.
TEST(GenerateFlags, AGeneratedSetAlwaysPassesTheRunValidation) {
  const char* flag_sets[] = {
      "--fps=1e-9",
      "--fps=0.1 --seconds=20",
      "--fps=10000 --seconds=0.001",
      "--seconds=0.01",
      "--scale=1e308",
      "--scale=1000 --humans=2 --obstacles=2",
      "--scale=0.001 --obstacles=1",
      "--scale=1e-300",
  };
  const std::string dir = scratch_dir("integrity_generate_valid");
  int k = 0;
  for (const char* flags : flag_sets) {
    const std::string out = dir + "/set" + std::to_string(k++);
    const auto r = run_bis(std::string("generate --count=2 --seconds=1 ") +
                           flags + " --out=" + out);
    if (r.exit_code != 0) {
      EXPECT_EQ(r.exit_code, 2) << flags << "\n" << r.output;
      EXPECT_FALSE(std::filesystem::exists(out)) << flags;
      continue;
    }
    try {
      const auto set = load_scenarios(out, ScenarioRules{});
      EXPECT_EQ(set.size(), 2u) << flags;
    } catch (const std::exception& e) {
      ADD_FAILURE() << flags << ": bis generate wrote a set bis run refuses: "
                    << e.what();
    }
  }
}

// A set is written whole or not at all: a target folder holding one file of
// the set is refused and left as it was, with no staging folder beside it;
// a folder holding other files gets the set beside them.
TEST(GenerateFlags, ASetIsWrittenWholeOrNotAtAll) {
  const std::string dir = scratch_dir("integrity_generate_atomic");
  const std::string set = dir + "/set";
  std::filesystem::create_directories(set);
  write_text_file(set + "/scenario_001.binpb", "keep", false);
  auto r = run_bis("generate --count=3 --seconds=1 --out=" + set);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    names.push_back(e.path().filename().string());
  EXPECT_EQ(names, std::vector<std::string>{"set"});
  names.clear();
  for (const auto& e : std::filesystem::directory_iterator(set))
    names.push_back(e.path().filename().string());
  EXPECT_EQ(names, std::vector<std::string>{"scenario_001.binpb"});
  std::filesystem::rename(set + "/scenario_001.binpb", set + "/notes.txt");
  r = run_bis("generate --count=2 --seconds=1 --out=" + set);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(load_scenarios(set, ScenarioRules{}).size(), 2u);
  EXPECT_TRUE(std::filesystem::exists(set + "/notes.txt"));
  names.clear();
  for (const auto& e : std::filesystem::directory_iterator(dir))
    names.push_back(e.path().filename().string());
  EXPECT_EQ(names, std::vector<std::string>{"set"});
}

}  // namespace
}  // namespace bis::host
