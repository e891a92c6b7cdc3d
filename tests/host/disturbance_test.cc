// Disturbances and faults on a hand-made world: each does what it says and
// nothing else. The robot is driven by a fixed control sequence (the
// stepper's apply), so a disturbed and an undisturbed episode share the
// true world wherever the disturbance should leave it alone, and what the
// controller is told can be compared frame by frame.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "io/proto_io.h"
#include "loader/plugin_registry.h"
#include "run/run_plan.h"
#include "sim/disturbances.h"
#include "sim/episode.h"
#include "sim/random_stream.h"

namespace bis::host {
namespace {

using bis::v1::Scenario;

constexpr int kFrames = 40;
constexpr double kDt = 0.05;

void set(bis::v1::Vec3* out, double x, double y, double z) {
  out->set_x(x);
  out->set_y(y);
  out->set_z(z);
}

// ball3d from its start (-5, -5, 0) towards a far goal (never reached in
// kFrames, so u0 depends on the robot's state only), and a human walking
// along x at 0.5 m/s, recorded with its acceleration.
Scenario world(double length_scale = 0) {
  Scenario s;
  s.set_name("disturbance_test");
  s.set_frame_period(kDt);
  s.set_frame_count(kFrames);
  s.set_seed(7);
  s.set_length_scale(length_scale);
  s.mutable_noise()->set_measurement_sigma(0.05);
  s.mutable_noise()->set_control_sigma(0.05);
  auto* robot = s.add_agents();
  robot->set_role(bis::v1::Agent::ROBOT);
  set(robot->add_goals()->mutable_position(), 50, 50, 0);
  auto* human = s.add_agents();
  human->set_id("walker");
  human->set_role(bis::v1::Agent::HUMAN);
  set(human->mutable_initial()->mutable_position(), -3, -4, 0);
  set(human->mutable_initial()->mutable_velocity(), 0.5, 0, 0);
  for (int t = 0; t < kFrames; ++t) {
    auto* row = human->add_recorded();
    const double time = (t + 1) * kDt;
    set(row->mutable_position(), -3 + 0.5 * time, -4 + 0.1 * std::sin(time),
        0.05 * time * time);
    set(row->mutable_velocity(), 0.5, 0.1 * std::cos(time), 0.1 * time);
    set(row->mutable_acceleration(), 0, -0.1 * std::sin(time), 0.1);
  }
  return s;
}

// The fixed control of frame t.
std::vector<double> control(int t) {
  return {0.3 * std::sin(0.2 * t), 0.2, -0.1 * std::cos(0.1 * t)};
}

// What the controller was told in one frame.
struct Told {
  std::vector<double> x, u0, f, g, human;  // human: position, velocity
  double distance;
  bool operator==(const Told&) const = default;
};

struct Outcome {
  std::vector<Told> told;
  bis::v1::Episode episode;  // with its trace (the true world)
};

class Disturbed : public ::testing::Test {
 protected:
  void SetUp() override {
    registry_.load_directory(std::string(BIS_BUILD_DIR) + "/lib/bis/plugins");
  }
  // Steps `scenario` with `d` under the control sequence `u` (control(t)
  // when empty).
  Outcome run(const Scenario& scenario, const Disturbances& d,
              const std::vector<std::vector<double>>& u = {}) {
    EpisodeRequest req;
    req.scenario = &scenario;
    req.robot = &registry_.get("ball3d", BIS_KIND_ROBOT);
    req.controller = &registry_.get("none", BIS_KIND_CONTROLLER);
    req.options.trace = true;
    req.options.disturbances = d;
    req.seed = 1234;
    Outcome out;
    EpisodeStepper stepper(req, &out.episode);
    while (!stepper.done()) {
      const int t = stepper.frame();
      const bis_control_input& in = stepper.prepare();
      Told told;
      told.x.assign(in.x, in.x + in.state_dim);
      told.u0.assign(in.u0, in.u0 + in.control_dim);
      told.f.assign(in.f, in.f + in.state_dim);
      told.g.assign(in.g, in.g + in.state_dim * in.control_dim);
      told.human.assign(in.pairs[0].obstacle_state,
                        in.pairs[0].obstacle_state + 6);
      told.distance = in.pairs[0].distance;
      out.told.push_back(told);
      stepper.apply(u.empty() ? control(t).data() : u[t].data());
    }
    stepper.finish();
    return out;
  }
  PluginRegistry registry_;
};

std::vector<double> column(const google::protobuf::RepeatedField<double>& f,
                           int t, int n) {
  return {f.begin() + t * n, f.begin() + (t + 1) * n};
}

// The robot's true states of a trace, all frames.
std::vector<double> states(const bis::v1::Trace& t) {
  return {t.robot_state().begin(), t.robot_state().end()};
}

// Whether two traces hold the same true world: the robot's and the
// human's states of every frame.
bool same_world(const bis::v1::Trace& a, const bis::v1::Trace& b) {
  return states(a) == states(b) &&
         std::vector<double>(a.human_state().begin(), a.human_state().end()) ==
             std::vector<double>(b.human_state().begin(),
                                 b.human_state().end());
}

TEST(Disturbances, DefaultsAreOffAndLeaveIdsAsTheyWere) {
  const Disturbances d;
  EXPECT_FALSE(d.any());
  EXPECT_FALSE(d.view());
  EXPECT_FALSE(d.actuation());
  EXPECT_EQ(to_string(d), "");
  EXPECT_EQ(episode_options(bis::v1::Options{}).disturbances, d);
  PluginRegistry registry;
  registry.load_directory(std::string(BIS_BUILD_DIR) + "/lib/bis/plugins");
  ConfigSpec c;
  c.robot = &registry.get("ball3d", BIS_KIND_ROBOT);
  c.controller = &registry.get("ssa", BIS_KIND_CONTROLLER);
  EXPECT_EQ(configuration_id(c), "ball3d/ssa");
  RunPlan plan;
  plan.configs.push_back(c);
  EXPECT_FALSE(result_skeleton(plan).configurations(0).has_disturbances());
  c.disturbances.measurement_delay_frames = 2;
  c.disturbances.dropout_probability = 0.25;
  EXPECT_EQ(configuration_id(c),
            "ball3d/ssa/disturb{measurement_delay_frames=2,"
            "dropout_probability=0.25}");
  plan.configs[0] = c;
  const auto cfg = result_skeleton(plan).configurations(0);
  EXPECT_EQ(disturbances_from(cfg.disturbances(), "test"), c.disturbances);
}

TEST(Disturbances, NamesAndRangesAreChecked) {
  Disturbances d;
  for (const auto& name : disturbance_names()) {
    set_disturbance(&d, name, 1, "test");
    EXPECT_EQ(disturbance_value(d, name), 1) << name;
  }
  auto message = [&](const std::string& name, double v) {
    try {
      set_disturbance(&d, name, v, "--disturbance");
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(message("dropout_probabilty", 0.1),
            "--disturbance: unknown disturbance 'dropout_probabilty'; did you "
            "mean 'dropout_probability'?");
  EXPECT_EQ(message("dropout_probability", 1.5),
            "--disturbance: dropout_probability: expected a number from 0 to "
            "1, got 1.5");
  EXPECT_EQ(message("measurement_delay_frames", 1.5),
            "--disturbance: measurement_delay_frames: expected an integer "
            "from 0 to 100000, got 1.5");
  EXPECT_NE(message("actuator_lag", -1), "");
  EXPECT_NE(message("control_noise_sigma", NAN), "");
  EXPECT_EQ(message("measurement_bias", -0.5), "");
}

TEST_F(Disturbed, MeasurementDelayShiftsTheViewByKFramesAndNothingElse) {
  const Scenario s = world();
  const Outcome plain = run(s, {});
  for (const int k : {1, 3}) {
    Disturbances d;
    d.measurement_delay_frames = k;
    const Outcome late = run(s, d);
    for (int t = 0; t < kFrames; ++t)
      ASSERT_EQ(late.told[t], plain.told[std::max(t - k, 0)])
          << "k " << k << " frame " << t;
    // The world itself is the same: the same controls, the same noise.
    EXPECT_TRUE(same_world(late.episode.trace(), plain.episode.trace()));
  }
}

TEST_F(Disturbed, DropoutHoldsTheLastDeliveredView) {
  const Scenario s = world();
  const Outcome plain = run(s, {});
  Disturbances d;
  d.dropout_probability = 0.5;
  const Outcome lossy = run(s, d);
  // The frames lost, from the dropout's own stream, recomputed.
  RandomStream draws(disturbance_seed(1234, kDropoutStream));
  int lost = 0, delivered = 0, last = 0;
  for (int t = 0; t < kFrames; ++t) {
    const bool drop = draws.uniform(0.0, 1.0) < 0.5 && t > 0;
    if (!drop) last = t;
    ++(drop ? lost : delivered);
    ASSERT_EQ(lossy.told[t], plain.told[last]) << "frame " << t;
  }
  EXPECT_GT(lost, 5);
  EXPECT_GT(delivered, 5);
  d.dropout_probability = 1;
  const Outcome dark = run(s, d);
  for (int t = 0; t < kFrames; ++t) ASSERT_EQ(dark.told[t], plain.told[0]);
}

TEST_F(Disturbed, BiasMovesTheObservedHumanOnly) {
  for (const double scale : {0.0, 2.0}) {
    const Scenario s = world(scale);
    const Outcome plain = run(s, {});
    Disturbances d;
    d.measurement_bias = 0.25;
    const Outcome biased = run(s, d);
    const double shift = 0.25 * (scale == 0 ? 1 : scale);
    for (int t = 0; t < kFrames; ++t) {
      const Told& a = plain.told[t];
      const Told& b = biased.told[t];
      EXPECT_EQ(b.x, a.x);
      EXPECT_EQ(b.u0, a.u0);
      for (int i = 0; i < 3; ++i) {
        EXPECT_NEAR(b.human[i], a.human[i] + shift, 1e-12);
        EXPECT_EQ(b.human[3 + i], a.human[3 + i]);
      }
    }
  }
  // An obstacle (a known map) is not moved.
  SensingFaults faults(
      [] {
        Disturbances d;
        d.measurement_bias = 1;
        return d;
      }(),
      1, {true, false});
  const VecN x = VecN::Zero(4);
  const std::vector<PairTarget> targets = {
      {0, Vec3(1, 2, 3), Vec3::Zero(), Vec3::Zero()},
      {1, Vec3(4, 5, 6), Vec3::Zero(), Vec3::Zero()}};
  const ViewFrame& v = faults.filter(0, x, x, targets);
  EXPECT_EQ(v.targets[0].center, Vec3(2, 3, 4));
  EXPECT_EQ(v.targets[1].center, Vec3(4, 5, 6));
}

TEST_F(Disturbed, ModelMismatchScalesOnlyTheControllersG) {
  const Scenario s = world();
  const Outcome plain = run(s, {});
  Disturbances d;
  d.model_mismatch_g_scale = 0.5;
  const Outcome wrong = run(s, d);
  for (int t = 0; t < kFrames; ++t) {
    const Told& a = plain.told[t];
    Told b = wrong.told[t];
    ASSERT_EQ(b.g.size(), a.g.size());
    for (size_t i = 0; i < a.g.size(); ++i) EXPECT_EQ(b.g[i], 0.5 * a.g[i]);
    b.g = a.g;
    EXPECT_EQ(b, a) << "frame " << t;
  }
  EXPECT_TRUE(same_world(wrong.episode.trace(), plain.episode.trace()));
}

TEST_F(Disturbed, ControlDelayAppliesTheCommandOfKFramesAgo) {
  const Scenario s = world();
  Disturbances d;
  d.control_delay_frames = 2;
  const Outcome late = run(s, d);
  // The undisturbed world under the delayed sequence (zero before the first
  // command arrives) moves the same.
  std::vector<std::vector<double>> shifted;
  for (int t = 0; t < kFrames; ++t)
    shifted.push_back(t < 2 ? std::vector<double>(3, 0.0) : control(t - 2));
  const Outcome replay = run(s, {}, shifted);
  EXPECT_EQ(late.episode.trace().robot_state().size(), 6 * kFrames);
  for (int t = 0; t < kFrames; ++t)
    EXPECT_EQ(column(late.episode.trace().robot_state(), t, 6),
              column(replay.episode.trace().robot_state(), t, 6));
  // What the controller commanded is what the trace records.
  EXPECT_EQ(column(late.episode.trace().u_applied(), 5, 3), control(5));
}

TEST_F(Disturbed, ActuatorLagIsAFirstOrderLag) {
  // The step response of the lag, against its closed form 1 - e^(-t/tau).
  const double tau = 0.2;
  Disturbances d;
  d.actuator_lag = tau;
  ActuationFaults faults(d, 1, kDt, 1);
  VecN step = VecN::Constant(1, 1.0);
  for (int n = 1; n <= 20; ++n)
    EXPECT_NEAR(faults.actuate(step)[0], 1 - std::exp(-n * kDt / tau), 1e-12);
  // In the world: the robot moves as under the lagged sequence.
  const Scenario s = world();
  const Outcome lagged = run(s, d);
  std::vector<std::vector<double>> filtered;
  std::vector<double> state(3, 0.0);
  const double alpha = 1 - std::exp(-kDt / tau);
  for (int t = 0; t < kFrames; ++t) {
    for (int i = 0; i < 3; ++i) state[i] += alpha * (control(t)[i] - state[i]);
    filtered.push_back(state);
  }
  const Outcome replay = run(s, {}, filtered);
  for (int t = 0; t < kFrames; ++t) {
    const auto a = column(lagged.episode.trace().robot_state(), t, 6);
    const auto b = column(replay.episode.trace().robot_state(), t, 6);
    for (int i = 0; i < 6; ++i) EXPECT_NEAR(a[i], b[i], 1e-9);
  }
}

TEST_F(Disturbed, ControlNoiseComesFromItsOwnStream) {
  const Scenario s = world();
  Disturbances d;
  d.control_noise_sigma = 0.3;
  const Outcome noisy = run(s, d);
  RandomStream draws(disturbance_seed(1234, kControlNoiseStream));
  std::vector<std::vector<double>> perturbed;
  for (int t = 0; t < kFrames; ++t) {
    std::vector<double> u = control(t);
    for (double& v : u) v += draws.normal(0.3);
    perturbed.push_back(u);
  }
  // Exactly the undisturbed world under the perturbed controls: the
  // episode's own noise is the same draws.
  const Outcome replay = run(s, {}, perturbed);
  EXPECT_TRUE(states(noisy.episode.trace()) == states(replay.episode.trace()));
  EXPECT_FALSE(states(noisy.episode.trace()) ==
               states(run(s, {}).episode.trace()));
}

TEST_F(Disturbed, MeasurementNoiseScaleScalesTheSameDraws) {
  const Scenario s = world();
  const Outcome plain = run(s, {});
  Disturbances d;
  d.measurement_noise_scale = 3;
  const Outcome noisy = run(s, d);
  // Frame 0: the estimates are the first measurements, truth + noise.
  const auto x0 = column(plain.episode.trace().robot_state(), 0, 6);
  const auto h0 = column(plain.episode.trace().human_state(), 0, 6);
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(noisy.told[0].x[i] - x0[i], 3 * (plain.told[0].x[i] - x0[i]),
                1e-12);
    EXPECT_NEAR(noisy.told[0].human[i] - h0[i],
                3 * (plain.told[0].human[i] - h0[i]), 1e-12);
  }
  EXPECT_NE(plain.told[0].x, noisy.told[0].x);
  // The true world does not change.
  EXPECT_TRUE(states(noisy.episode.trace()) == states(plain.episode.trace()));
}

TEST_F(Disturbed, HumanSpeedFactorScalesTheRecordedMotion) {
  const Scenario s = world();
  const Outcome plain = run(s, {});
  Disturbances d;
  d.human_speed_factor = 2;
  const Outcome fast = run(s, d);
  const Vec3 p0(-3, -4, 0);
  for (int t = 0; t < kFrames; ++t) {
    const auto a = column(plain.episode.trace().human_state(), t, 6);
    const auto b = column(fast.episode.trace().human_state(), t, 6);
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(b[i], p0[i] + 2 * (a[i] - p0[i]), 1e-12);
      EXPECT_EQ(b[3 + i], 2 * a[3 + i]);
    }
  }
}

// An interactive human's bounds: its per-axis speed stays within
// max_speed x s (the ball model's state limit), and exceeds the envelope's
// 2 m/s when s = 2 (it runs to a far goal).
TEST_F(Disturbed, HumanSpeedFactorScalesAnInteractiveHumansBounds) {
  Scenario live = world();
  live.set_frame_count(30);
  auto* human = live.mutable_agents(1);
  human->set_behaviour(bis::v1::Agent::INTERACTIVE);
  set(human->add_goals()->mutable_position(), 40, -4, 0);
  double fastest[2] = {0, 0};
  for (const int s : {1, 2}) {
    EpisodeRequest req;
    req.scenario = &live;
    req.robot = &registry_.get("ball3d", BIS_KIND_ROBOT);
    req.controller = &registry_.get("none", BIS_KIND_CONTROLLER);
    req.human = default_human(registry_);
    req.options.trace = true;
    req.options.disturbances.human_speed_factor = s == 1 ? 0 : s;
    const auto e = run_episode(req);
    ASSERT_EQ(e.status(), bis::v1::Episode::OK) << e.reason();
    const auto& h = e.trace().human_state();
    for (int t = 0; t < 30; ++t)
      for (int i = 3; i < 6; ++i)
        fastest[s - 1] = std::max(fastest[s - 1], std::abs(h[6 * t + i]));
  }
  EXPECT_LE(fastest[0], 2.0);
  EXPECT_GT(fastest[1], 2.5);
  EXPECT_LE(fastest[1], 4.0);
}

}  // namespace
}  // namespace bis::host
