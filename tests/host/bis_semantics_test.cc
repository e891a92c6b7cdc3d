// What the world loop tells a controller about the human, per option: a
// recording controller (an in-process plugin) keeps the pair it was given
// in every frame of a tiny scenario whose recorded velocities deliberately
// differ from the differences of its positions, so that any mix-up of
// position differences, recorded velocities, frames or accelerations shows.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "bis/plugin.hpp"
#include "loader/params.h"
#include "loader/plugin_registry.h"
#include "run/run_plan.h"
#include "sim/episode.h"

namespace bis::host {
namespace {

// The human part of the pair of one controller call.
struct Seen {
  Vec3 position, velocity, acceleration;
};
std::vector<Seen> g_seen;

// Returns u0 and records pair 0's obstacle point, velocity, acceleration.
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
    g_seen.push_back({p.obstacle_point(), p.obstacle_point_velocity(),
                      p.obstacle_point_acceleration()});
  }
};

constexpr double kDt = 0.05;
constexpr int kFrames = 6;

void set_vec(bis::v1::Vec3* out, const Vec3& v) {
  out->set_x(v.x());
  out->set_y(v.y());
  out->set_z(v.z());
}

// Row r of the recording: positions that move by about 0.1-0.2 per frame
// and velocities of several m/s that have nothing to do with that motion,
// each row with its own commanded acceleration.
Vec3 row_position(int r) { return Vec3(4.0 - 0.1 * r, 3.0 + 0.2 * r, 1.0); }
Vec3 row_velocity(int r) { return Vec3(1.0 + r, -2.0 + 0.5 * r * r, 0.3 * r); }
Vec3 row_command(int r) { return Vec3(1.0 + r, 2.0 - r, 0.5 * r); }
// The human's initial state (row -1): where BIS's human starts, at rest.
const Vec3 kInitialPosition(5, 5, 0);

bis::v1::Scenario tiny_scenario() {
  bis::v1::Scenario s;
  s.set_name("tiny");
  s.set_frame_period(kDt);
  s.set_frame_count(kFrames);
  s.set_seed(11);
  s.mutable_noise()->set_measurement_sigma(0.02);
  s.mutable_noise()->set_control_sigma(0.02);
  auto* robot = s.add_agents();
  robot->set_id("robot");
  robot->set_role(bis::v1::Agent::ROBOT);
  set_vec(robot->add_goals()->mutable_position(), Vec3(0, 0, 3));
  auto* human = s.add_agents();
  human->set_id("human");
  human->set_role(bis::v1::Agent::HUMAN);
  set_vec(human->add_goals()->mutable_position(), Vec3(-3, -3, 3));
  set_vec(human->mutable_initial()->mutable_position(), kInitialPosition);
  for (int r = 0; r < kFrames; ++r) {
    auto* rec = human->add_recorded();
    set_vec(rec->mutable_position(), row_position(r));
    set_vec(rec->mutable_velocity(), row_velocity(r));
    set_vec(rec->mutable_acceleration(), row_command(r));
  }
  return s;
}

class BisSemantics : public ::testing::Test {
 protected:
  void SetUp() override {
    registry_.load_directory(std::string(BIS_BUILD_DIR) + "/lib/bis/plugins");
    recorder_.info = bis::controller_plugin<Recorder>();
    recorder_.path = "in-process";
    scenario_ = tiny_scenario();
  }
  // Runs the scenario with the recorder on ball3d; returns the episode
  // (with its trace) and leaves the calls in g_seen.
  bis::v1::Episode run(const bis::v1::Options& options) {
    EpisodeRequest req;
    req.scenario = &scenario_;
    req.robot = &registry_.get("ball3d", BIS_KIND_ROBOT);
    req.robot_params = resolve_params(*req.robot, {}, "test");
    req.controller = &recorder_;
    req.options = episode_options(options);
    req.options.trace = true;
    if (req.options.interactive) req.human = default_human(registry_);
    req.seed = 5;
    g_seen.clear();
    bis::v1::Episode e = run_episode(req);
    EXPECT_EQ(e.status(), bis::v1::Episode::OK) << e.reason();
    EXPECT_EQ(g_seen.size(), static_cast<size_t>(kFrames));
    return e;
  }
  PluginRegistry registry_;
  Plugin recorder_;
  bis::v1::Scenario scenario_;
};

bis::v1::Options options(bis::v1::Options::Estimation estimation,
                         bis::v1::Options::FrameTiming timing) {
  bis::v1::Options o;
  o.set_estimation(estimation);
  o.set_frame_timing(timing);
  return o;
}

void expect_vec(const Vec3& got, const Vec3& want, const std::string& what) {
  EXPECT_LE((got - want).norm(), 1e-12 * (1 + want.norm()))
      << what << ": got (" << got.transpose() << "), want (" << want.transpose()
      << ")";
}

// The human's true state in the trace, and the robot-human distance there.
Vec3 traced_human_position(const bis::v1::Episode& e, int t) {
  const auto& h = e.trace().human_state();
  return Vec3(h[6 * t], h[6 * t + 1], h[6 * t + 2]);
}
Vec3 traced_human_velocity(const bis::v1::Episode& e, int t) {
  const auto& h = e.trace().human_state();
  return Vec3(h[6 * t + 3], h[6 * t + 4], h[6 * t + 5]);
}

// The trace (what the metrics score) shows the world, in either timing:
// the human at row t and the true distance to it.
void expect_true_world(const bis::v1::Episode& e) {
  const auto& x = e.trace().robot_state();
  for (int t = 0; t < kFrames; ++t) {
    expect_vec(traced_human_position(e, t), row_position(t),
               "traced human, frame " + std::to_string(t));
    const Vec3 robot(x[6 * t], x[6 * t + 1], x[6 * t + 2]);
    EXPECT_NEAR(e.trace().distance(t), (robot - row_position(t)).norm(), 1e-12);
  }
}

TEST_F(BisSemantics, GroundTruthGivesRecordedVelocityAndItsDifference) {
  const auto e =
      run(options(bis::v1::Options::GROUND_TRUTH, bis::v1::Options::CAUSAL));
  for (int t = 0; t < kFrames; ++t) {
    const std::string f = "frame " + std::to_string(t);
    expect_vec(g_seen[t].position, row_position(t), f + " position");
    // The recorded velocity, not (p_t - p_{t-1}) / dt.
    expect_vec(g_seen[t].velocity, row_velocity(t), f + " velocity");
    const Vec3 accel =
        t == 0 ? Vec3::Zero()
               : Vec3((row_velocity(t) - row_velocity(t - 1)) / kDt);
    expect_vec(g_seen[t].acceleration, accel, f + " acceleration");
  }
  expect_true_world(e);
}

TEST_F(BisSemantics, LookaheadPairsWithThePreviousRowAndTheNextStep) {
  const auto e = run(
      options(bis::v1::Options::GROUND_TRUTH, bis::v1::Options::BIS_LOOKAHEAD));
  for (int t = 0; t < kFrames; ++t) {
    const std::string f = "frame " + std::to_string(t);
    // Frame 0 sees the initial state, from which the first move starts.
    const Vec3 p_prev = t == 0 ? kInitialPosition : row_position(t - 1);
    const Vec3 v_prev = t == 0 ? Vec3::Zero() : row_velocity(t - 1);
    expect_vec(g_seen[t].position, p_prev, f + " position");
    expect_vec(g_seen[t].velocity, v_prev, f + " velocity");
    expect_vec(g_seen[t].acceleration, Vec3((row_velocity(t) - v_prev) / kDt),
               f + " acceleration");
  }
  // Only the controller's view moves; the world and its score do not.
  expect_true_world(e);
  const auto causal =
      run(options(bis::v1::Options::GROUND_TRUTH, bis::v1::Options::CAUSAL));
  // The recorder returns u0 either way, so the same noise gives the same
  // robot path and the same trace distances.
  for (int t = 0; t < kFrames; ++t)
    EXPECT_EQ(e.trace().distance(t), causal.trace().distance(t));
}

TEST_F(BisSemantics, KalmanGivesTheCommandTheEstimatorPredictedWith) {
  run(options(bis::v1::Options::KALMAN, bis::v1::Options::CAUSAL));
  for (int t = 0; t < kFrames; ++t) {
    const std::string f = "frame " + std::to_string(t);
    const Vec3 known = t == 0 ? Vec3::Zero() : row_command(t - 1);
    expect_vec(g_seen[t].acceleration, known, f + " acceleration");
    // An estimate, not the truth.
    EXPECT_GT((g_seen[t].position - row_position(t)).norm(), 0.0) << f;
  }
  // The filter starts from its first measurement: of row 0.
  EXPECT_LT((g_seen[0].position - row_position(0)).norm(), 0.1);
  // With the look-ahead the filter watches row t-1 and the acceleration is
  // the recorded step to row t.
  run(options(bis::v1::Options::KALMAN, bis::v1::Options::BIS_LOOKAHEAD));
  for (int t = 1; t < kFrames; ++t) {
    const std::string f = "frame " + std::to_string(t);
    expect_vec(g_seen[t].acceleration,
               Vec3((row_velocity(t) - row_velocity(t - 1)) / kDt),
               f + " acceleration");
  }
  // Its first measurement is of row -1, the initial state.
  EXPECT_LT((g_seen[0].position - kInitialPosition).norm(), 0.1);
  expect_vec(g_seen[0].acceleration, Vec3((row_velocity(0)) / kDt),
             "frame 0 acceleration");
}

TEST_F(BisSemantics, InteractiveHumanInGroundTruthAndKalman) {
  auto interactive =
      options(bis::v1::Options::GROUND_TRUTH, bis::v1::Options::CAUSAL);
  interactive.set_human_mode(bis::v1::Options::INTERACTIVE);
  const auto e = run(interactive);
  for (int t = 0; t < kFrames; ++t) {
    const std::string f = "frame " + std::to_string(t);
    expect_vec(g_seen[t].position, traced_human_position(e, t), f);
    expect_vec(g_seen[t].velocity, traced_human_velocity(e, t), f);
    const Vec3 accel = t == 0 ? Vec3::Zero()
                              : Vec3((traced_human_velocity(e, t) -
                                      traced_human_velocity(e, t - 1)) /
                                     kDt);
    expect_vec(g_seen[t].acceleration, accel, f + " acceleration");
  }
  // Kalman: the command the human applied last frame, which its true
  // velocity followed up to the control noise (sigma 0.02) while no
  // velocity limit clipped it.
  interactive.set_estimation(bis::v1::Options::KALMAN);
  const auto k = run(interactive);
  expect_vec(g_seen[0].acceleration, Vec3::Zero(), "frame 0");
  for (int t = 1; t < kFrames; ++t) {
    const Vec3 v = traced_human_velocity(k, t);
    if (v.cwiseAbs().maxCoeff() > 1.99) continue;
    const Vec3 step = (v - traced_human_velocity(k, t - 1)) / kDt;
    EXPECT_LT((g_seen[t].acceleration - step).cwiseAbs().maxCoeff(), 0.12)
        << "frame " << t;
    EXPECT_GT(g_seen[t].acceleration.norm(), 0.5) << "frame " << t;
  }
}

TEST(BisSemanticsOptions, LookaheadNeedsThePassiveHuman) {
  bis::v1::Options o;
  o.set_frame_timing(bis::v1::Options::BIS_LOOKAHEAD);
  EXPECT_TRUE(episode_options(o).bis_lookahead);
  o.set_human_mode(bis::v1::Options::INTERACTIVE);
  try {
    episode_options(o);
    ADD_FAILURE() << "BIS_LOOKAHEAD with an interactive human was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("frame_timing"), std::string::npos)
        << e.what();
  }
  bis::v1::Options plain;
  EXPECT_FALSE(episode_options(plain).bis_lookahead);
  EXPECT_FALSE(episode_options(plain).ground_truth);
}

}  // namespace
}  // namespace bis::host
