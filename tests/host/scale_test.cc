// Scaling a scenario's lengths (scale_scenario, bis generate --scale): the
// identity leaves the bytes, other factors scale every length exactly and
// nothing else (length_scale records the product), bad factors are refused,
// the bundled arms set is the scaled generator's output byte for byte, and
// an episode in a scaled world applies the benchmark's own lengths (goal
// tolerance, collision distance, d_s) at the world's scale.
#include "scenario/scale.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>

#include "io/proto_io.h"
#include "loader/params.h"
#include "loader/plugin_registry.h"
#include "run/run_plan.h"
#include "scenario/generator.h"
#include "sim/episode.h"
#include "support/command.hpp"
#include "support/text.hpp"

namespace bis::host {
namespace {

using bis::testing::run_bis;
using bis::testing::scratch_dir;
using bis::v1::Scenario;

class ScaleScenario : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    registry_ = new PluginRegistry;
    registry_->load_directory(std::string(BIS_BUILD_DIR) + "/lib/bis/plugins");
  }
  static void TearDownTestSuite() {
    delete registry_;
    registry_ = nullptr;
  }
  static Scenario generate(const GeneratorOptions& o, uint32_t i) {
    return generate_scenario(*registry_, o, i);
  }
  static PluginRegistry* registry_;
};
PluginRegistry* ScaleScenario::registry_ = nullptr;

using bis::testing::read_file;

std::string last_line(const std::string& out) {
  std::string s = out;
  while (!s.empty() && s.back() == '\n') s.pop_back();
  const auto nl = s.rfind('\n');
  return nl == std::string::npos ? s : s.substr(nl + 1);
}

// A crowd with both obstacle kinds (capsule pillars, boxes), short.
GeneratorOptions crowd_options() {
  GeneratorOptions o;
  o.seed = 5;
  o.seconds = 2;
  o.humans = 2;
  o.obstacles = 2;
  return o;
}

// Every field kind the generator does not write: a sphere, a scripted path
// (its obstacle has no position), an initial acceleration, a source.
Scenario hand_made() {
  Scenario s;
  parse_text_proto(R"pb(
                     name: "hand_made"
                     frame_period: 0.05
                     frame_count: 2
                     seed: 77
                     source: "made by hand"
                     length_scale: 2
                     noise { measurement_sigma: 0.02 control_sigma: 0.03 }
                     agents {
                       id: "robot"
                       role: ROBOT
                       goals { position { x: 1 y: -2 z: 3 } }
                     }
                     agents {
                       id: "human"
                       role: HUMAN
                       radius: 0.25
                       behaviour: INTERACTIVE
                       goals {
                         position { x: -1.5 y: 2.5 z: 4 }
                         velocity { x: 0.1 y: 0 z: -0.2 }
                       }
                       initial {
                         position { x: 5 y: 5 z: 0 }
                         velocity { x: -0.3 y: 0.7 z: 0 }
                         acceleration { x: 0.9 y: -1.1 z: 0.01 }
                       }
                     }
                     obstacles {
                       id: "ball"
                       shape { sphere { radius: 0.4 } }
                       position { x: 2 y: 1 z: 3.3 }
                     }
                     obstacles {
                       id: "moving"
                       shape {
                         capsule {
                           radius: 0.2
                           half_axis { x: 0.3 y: 0 z: 1.1 }
                         }
                       }
                       path {
                         waypoints {
                           time: 0
                           position { x: -1 y: 0 z: 2 }
                         }
                         waypoints {
                           time: 4
                           position { x: 1 y: 3 z: 2 }
                         }
                         waypoints {
                           time: 8
                           position { x: -1 y: 0 z: 2 }
                         }
                         cyclic: true
                       }
                     }
                     obstacles {
                       id: "crate"
                       shape {
                         box {
                           half_extents { x: 0.4 y: 0.25 z: 2.5 }
                           yaw: 0.7
                         }
                       }
                       position { x: 0 y: -3 z: 2.5 }
                     }
                   )pb",
                   "hand_made.txtpb", &s);
  return s;
}

// scaled == factor * original within one rounding (relative 1e-15).
void expect_scaled(double scaled, double original, double factor,
                   const std::string& what) {
  const double want = factor * original;
  EXPECT_LE(std::abs(scaled - want), 1e-15 * std::abs(want)) << what;
}

void expect_scaled(const bis::v1::Vec3& scaled, const bis::v1::Vec3& original,
                   double factor, const std::string& what) {
  expect_scaled(scaled.x(), original.x(), factor, what + ".x");
  expect_scaled(scaled.y(), original.y(), factor, what + ".y");
  expect_scaled(scaled.z(), original.z(), factor, what + ".z");
}

void expect_scaled(const bis::v1::PointState& scaled,
                   const bis::v1::PointState& original, double factor,
                   const std::string& what) {
  EXPECT_EQ(scaled.has_position(), original.has_position()) << what;
  EXPECT_EQ(scaled.has_velocity(), original.has_velocity()) << what;
  EXPECT_EQ(scaled.has_acceleration(), original.has_acceleration()) << what;
  expect_scaled(scaled.position(), original.position(), factor,
                what + ".position");
  expect_scaled(scaled.velocity(), original.velocity(), factor,
                what + ".velocity");
  expect_scaled(scaled.acceleration(), original.acceleration(), factor,
                what + ".acceleration");
}

// Every field of `scaled` against `original`: the lengths scaled, the rest
// equal (the source aside, which the caller checks).
void expect_scaled(const Scenario& scaled, const Scenario& original,
                   double factor) {
  EXPECT_EQ(scaled.name(), original.name());
  EXPECT_EQ(scaled.frame_period(), original.frame_period());
  EXPECT_EQ(scaled.frame_count(), original.frame_count());
  EXPECT_EQ(scaled.seed(), original.seed());
  expect_scaled(scaled.length_scale(),
                original.length_scale() == 0 ? 1 : original.length_scale(),
                factor, "length_scale");
  expect_scaled(scaled.noise().measurement_sigma(),
                original.noise().measurement_sigma(), factor,
                "measurement_sigma");
  EXPECT_EQ(scaled.noise().control_sigma(), original.noise().control_sigma());
  ASSERT_EQ(scaled.agents_size(), original.agents_size());
  for (int a = 0; a < original.agents_size(); ++a) {
    const auto& sa = scaled.agents(a);
    const auto& oa = original.agents(a);
    const std::string id = oa.id();
    EXPECT_EQ(sa.id(), oa.id());
    EXPECT_EQ(sa.role(), oa.role());
    EXPECT_EQ(sa.behaviour(), oa.behaviour());
    expect_scaled(sa.radius(), oa.radius(), factor, id + ".radius");
    ASSERT_EQ(sa.goals_size(), oa.goals_size()) << id;
    for (int g = 0; g < oa.goals_size(); ++g) {
      const std::string what = id + ".goals[" + std::to_string(g) + "]";
      EXPECT_EQ(sa.goals(g).has_velocity(), oa.goals(g).has_velocity());
      expect_scaled(sa.goals(g).position(), oa.goals(g).position(), factor,
                    what + ".position");
      expect_scaled(sa.goals(g).velocity(), oa.goals(g).velocity(), factor,
                    what + ".velocity");
    }
    ASSERT_EQ(sa.recorded_size(), oa.recorded_size()) << id;
    for (int t = 0; t < oa.recorded_size(); ++t)
      expect_scaled(sa.recorded(t), oa.recorded(t), factor,
                    id + ".recorded[" + std::to_string(t) + "]");
    EXPECT_EQ(sa.has_initial(), oa.has_initial()) << id;
    expect_scaled(sa.initial(), oa.initial(), factor, id + ".initial");
  }
  ASSERT_EQ(scaled.obstacles_size(), original.obstacles_size());
  for (int j = 0; j < original.obstacles_size(); ++j) {
    const auto& so = scaled.obstacles(j);
    const auto& oo = original.obstacles(j);
    const std::string id = oo.id();
    EXPECT_EQ(so.id(), oo.id());
    ASSERT_EQ(so.shape().kind_case(), oo.shape().kind_case()) << id;
    expect_scaled(so.shape().sphere().radius(), oo.shape().sphere().radius(),
                  factor, id + ".sphere.radius");
    expect_scaled(so.shape().capsule().radius(), oo.shape().capsule().radius(),
                  factor, id + ".capsule.radius");
    expect_scaled(so.shape().capsule().half_axis(),
                  oo.shape().capsule().half_axis(), factor,
                  id + ".capsule.half_axis");
    expect_scaled(so.shape().box().half_extents(),
                  oo.shape().box().half_extents(), factor,
                  id + ".box.half_extents");
    EXPECT_EQ(so.shape().box().yaw(), oo.shape().box().yaw()) << id;
    EXPECT_EQ(so.has_position(), oo.has_position()) << id;
    expect_scaled(so.position(), oo.position(), factor, id + ".position");
    EXPECT_EQ(so.has_path(), oo.has_path()) << id;
    EXPECT_EQ(so.path().cyclic(), oo.path().cyclic()) << id;
    ASSERT_EQ(so.path().waypoints_size(), oo.path().waypoints_size()) << id;
    for (int w = 0; w < oo.path().waypoints_size(); ++w) {
      EXPECT_EQ(so.path().waypoints(w).time(), oo.path().waypoints(w).time());
      expect_scaled(so.path().waypoints(w).position(),
                    oo.path().waypoints(w).position(), factor,
                    id + ".waypoints[" + std::to_string(w) + "]");
    }
  }
}

// scale_scenario knows every field of these messages; a field added to
// scenario.proto must be looked at there (is it a length?) and here.
TEST(ScaleScenarioFields, ScenarioProtoHasTheFieldsScaleScenarioKnows) {
  const std::pair<const google::protobuf::Descriptor*, int> known[] = {
      {bis::v1::Scenario::descriptor(), 9},
      {bis::v1::Agent::descriptor(), 9},
      {bis::v1::Goal::descriptor(), 2},
      {bis::v1::PointState::descriptor(), 3},
      {bis::v1::Noise::descriptor(), 2},
      {bis::v1::Obstacle::descriptor(), 4},
      {bis::v1::Shape::descriptor(), 3},
      {bis::v1::Sphere::descriptor(), 1},
      {bis::v1::Capsule::descriptor(), 2},
      {bis::v1::Box::descriptor(), 2},
      {bis::v1::ScriptedPath::descriptor(), 2},
      {bis::v1::Waypoint::descriptor(), 2},
      {bis::v1::Vec3::descriptor(), 3}};
  for (const auto& [d, fields] : known)
    EXPECT_EQ(d->field_count(), fields)
        << d->full_name() << ": review scale_scenario (scenario/scale.cc)";
}

TEST_F(ScaleScenario, FactorOneLeavesTheScenarioByteForByte) {
  for (Scenario s : {generate(GeneratorOptions{}, 0),
                     generate(crowd_options(), 1), hand_made()}) {
    const std::string before = serialize_deterministic(s);
    scale_scenario(&s, 1.0);
    EXPECT_EQ(serialize_deterministic(s), before) << s.name();
  }
}

TEST_F(ScaleScenario, ScalesEveryLengthAndNothingElse) {
  for (const double factor : {0.1, 2.5}) {
    for (const Scenario& original :
         {generate(GeneratorOptions{}, 3), generate(crowd_options(), 0),
          hand_made()}) {
      SCOPED_TRACE(original.name() + " x " + std::to_string(factor));
      Scenario s = original;
      scale_scenario(&s, factor);
      expect_scaled(s, original, factor);
      const std::string note = "lengths scaled by " +
                               format_scale_factor(factor) +
                               " about the world origin";
      EXPECT_EQ(s.source(), original.source().empty()
                                ? note
                                : original.source() + "; " + note);
    }
  }
  // The figures of the arms' worlds: the human starts at (0.5, 0.5, 0) and
  // the goals lie in [-0.25, 0.25]^2 x [0.25, 0.5].
  Scenario s = generate(GeneratorOptions{}, 0);
  scale_scenario(&s, 0.1);
  EXPECT_EQ(s.source(), "lengths scaled by 0.1 about the world origin");
  EXPECT_EQ(s.length_scale(), 0.1);
  EXPECT_DOUBLE_EQ(s.agents(1).recorded(0).position().x(), 0.5);
  EXPECT_DOUBLE_EQ(s.agents(1).recorded(0).position().y(), 0.5);
  for (const auto& g : s.agents(0).goals()) {
    EXPECT_LE(std::abs(g.position().x()), 0.25);
    EXPECT_LE(std::abs(g.position().y()), 0.25);
    EXPECT_GE(g.position().z(), 0.25);
    EXPECT_LE(g.position().z(), 0.5);
  }
}

TEST_F(ScaleScenario, RefusesFactorsThatAreNotFinitePositiveNumbers) {
  const double inf = std::numeric_limits<double>::infinity();
  const std::pair<double, const char*> bad[] = {
      {0.0, "0"},
      {-0.5, "-0.5"},
      {std::numeric_limits<double>::quiet_NaN(), "nan"},
      {inf, "inf"},
      {-inf, "-inf"}};
  for (const auto& [factor, text] : bad) {
    Scenario s = hand_made();
    const std::string before = serialize_deterministic(s);
    try {
      scale_scenario(&s, factor);
      ADD_FAILURE() << "no error for " << text;
    } catch (const std::invalid_argument& e) {
      EXPECT_EQ(
          std::string(e.what()),
          std::string("--scale: expected a finite number > 0, got ") + text);
    }
    EXPECT_EQ(serialize_deterministic(s), before) << text;
  }
  EXPECT_EQ(format_scale_factor(0.1), "0.1");
  EXPECT_EQ(format_scale_factor(2), "2");
}

TEST(ScaleScenarioLengthScale, MultipliesAnExistingScale) {
  Scenario s = hand_made();  // length_scale 2
  scale_scenario(&s, 0.25);
  EXPECT_EQ(s.length_scale(), 0.5);
  scale_scenario(&s, 0.2);
  EXPECT_EQ(s.length_scale(), 0.5 * 0.2);
  Scenario unset = hand_made();
  unset.clear_length_scale();
  scale_scenario(&unset, 1);
  EXPECT_EQ(unset.length_scale(), 0);  // factor 1 leaves it unset
  scale_scenario(&unset, 0.1);
  EXPECT_EQ(unset.length_scale(), 0.1);
}

TEST(ScaleScenarioCli, GenerateScalesTheSetAndRefusesBadFactors) {
  const std::string dir = scratch_dir("scale_cli");
  const std::string args = "generate --count=2 --seconds=1 --seed=9 --out=";
  ASSERT_EQ(run_bis(args + dir + "/plain").exit_code, 0);
  auto r = run_bis(args + dir + "/one --scale=1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = run_bis(args + dir + "/tenth --scale=0.1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* name : {"/scenario_000.binpb", "/scenario_001.binpb"}) {
    // --scale=1 is the unscaled set.
    EXPECT_EQ(read_file(dir + "/one" + name), read_file(dir + "/plain" + name));
    Scenario plain, tenth;
    read_proto(dir + "/plain" + name, &plain);
    read_proto(dir + "/tenth" + name, &tenth);
    expect_scaled(tenth, plain, 0.1);
    EXPECT_EQ(tenth.source(),
              "bis generate; lengths scaled by 0.1 about the world origin");
    EXPECT_EQ(plain.length_scale(), 0);
    EXPECT_EQ(tenth.length_scale(), 0.1);
  }
  for (const char* bad : {"0", "-2", "nan", "inf", "0.0005", "1e+308"}) {
    r = run_bis(args + dir + "/bad --scale=" + bad);
    EXPECT_EQ(r.exit_code, 2) << bad;
    EXPECT_EQ(last_line(r.output),
              std::string("bis generate: --scale: expected a number in "
                          "[0.001, 1000], got ") +
                  bad);
  }
}

// scenarios/arms (its README.md): `bis generate --count=20 --seconds=20
// --fps=20 --seed=16 --scale=0.1`.
TEST_F(ScaleScenario, WritesTheBundledArmsSetByteForByte) {
  GeneratorOptions o;
  o.count = 20;
  o.seconds = 20;
  o.fps = 20;
  o.seed = 16;
  for (uint32_t i = 0; i < o.count; ++i) {
    Scenario s = generate(o, i);
    s.set_source("bis generate");
    scale_scenario(&s, 0.1);
    char name[64];
    std::snprintf(name, sizeof(name), "/scenarios/arms/scenario_%03u.binpb", i);
    ASSERT_EQ(serialize_deterministic(s),
              read_file(std::string(BIS_SOURCE_DIR) + name))
        << name
        << ": if the change is intended, regenerate it (see its README.md)";
  }
}

// A world of `frames` frames at 20 fps without control noise (the
// measurements' keeps the Kalman filters defined): the robot (ball3d,
// starting at rest at (-5, -5, 0)) has a goal `goal_offset` m along x from
// its start (with velocity `goal_speed` along x), then one 100 m away; a
// replayed human stands still `human_offset` m along y from it.
Scenario still_world(double length_scale, double goal_offset,
                     double human_offset, double goal_speed = 0,
                     uint32_t frames = 10) {
  Scenario s;
  s.set_name("still");
  s.set_frame_period(0.05);
  s.set_frame_count(frames);
  s.set_seed(3);
  s.set_length_scale(length_scale);
  s.mutable_noise()->set_measurement_sigma(0.01);
  auto set = [](bis::v1::Vec3* v, double x, double y) {
    v->set_x(x);
    v->set_y(y);
    v->set_z(0);
  };
  auto* robot = s.add_agents();
  robot->set_id("robot");
  robot->set_role(bis::v1::Agent::ROBOT);
  auto* goal = robot->add_goals();
  set(goal->mutable_position(), -5 + goal_offset, -5);
  if (goal_speed != 0) set(goal->mutable_velocity(), goal_speed, 0);
  set(robot->add_goals()->mutable_position(), 95, -5);
  auto* human = s.add_agents();
  human->set_id("human");
  human->set_role(bis::v1::Agent::HUMAN);
  set(human->add_goals()->mutable_position(), -5, -5 + human_offset);
  set(human->mutable_initial()->mutable_position(), -5, -5 + human_offset);
  for (uint32_t t = 0; t < frames; ++t)
    set(human->add_recorded()->mutable_position(), -5, -5 + human_offset);
  return s;
}

class LengthScaleEpisode : public ScaleScenario {
 protected:
  // The episode of ball3d with controller none in `s`; with `still` its
  // reference control is zero, so the robot stays where it starts.
  static bis::v1::Episode run(
      const Scenario& s, bool still = true,
      std::vector<std::pair<std::string, std::string>> robot = {}) {
    if (still)
      robot.insert(robot.end(), {{"reference_far_acceleration", "0"},
                                 {"reference_kp", "0"},
                                 {"reference_kd", "0"}});
    EpisodeRequest req;
    req.scenario = &s;
    req.robot = &registry_->get("ball3d", BIS_KIND_ROBOT);
    req.robot_params = resolve_params(*req.robot, robot, "test");
    req.controller = &registry_->get("none", BIS_KIND_CONTROLLER);
    req.controller_params = resolve_params(*req.controller, {}, "test");
    req.seed = 7;
    bis::v1::Episode e = run_episode(req);
    EXPECT_EQ(e.status(), bis::v1::Episode::OK) << e.reason();
    return e;
  }
};

// The goal tolerance (0.3 m, 0.5 m/s at scale 1) follows length_scale.
TEST_F(LengthScaleEpisode, TheGoalToleranceScalesWithTheWorld) {
  struct Case {
    double scale, goal_offset, goal_speed;
    int reached;
  };
  const Case cases[] = {
      // Unscaled (0 reads as 1): within 0.3 m and 0.5 m/s.
      {0, 0.2, 0, 1},
      {1, 0.2, 0, 1},
      {0, 0.5, 0, 0},
      {0, 0.05, 0.4, 1},
      // A tenth: within 0.03 m and 0.05 m/s. Stopping 0.05 m short, reached
      // unscaled, is a miss; 0.02 m short is a hit; a goal speed of 0.04
      // m/s is matched by the robot at rest, 0.1 m/s is not.
      {0.1, 0.02, 0, 1},
      {0.1, 0.05, 0, 0},
      {0.1, 0.2, 0, 0},
      {0.1, 0.5, 0, 0},
      {0.1, 0.01, 0.04, 1},
      {0.1, 0.01, 0.1, 0},
      // Ten times: 3 m.
      {10, 0.5, 0, 1},
      {10, 2.5, 0, 1},
      {10, 3.5, 0, 0},
  };
  for (const Case& c : cases) {
    const bis::v1::Episode e =
        run(still_world(c.scale, c.goal_offset, 50, c.goal_speed));
    EXPECT_EQ(e.metrics().robot_goals(), c.reached)
        << "length_scale " << c.scale << ", goal " << c.goal_offset
        << " m away at " << c.goal_speed << " m/s";
  }
}

// The collision distance (1 m at scale 1) and the safety score's d_s (2 m)
// follow length_scale.
TEST_F(LengthScaleEpisode, TheCollisionAndScoreDistancesScaleWithTheWorld) {
  struct Case {
    double scale, human_offset;
    bool collides;
  };
  const Case cases[] = {
      {0, 0.5, true},     {1, 0.5, true},    {0, 1.5, false}, {0.1, 0.5, false},
      {0.1, 0.15, false}, {0.1, 0.05, true}, {10, 5, true},   {10, 15, false}};
  for (const Case& c : cases) {
    const bis::v1::Episode e = run(still_world(c.scale, 50, c.human_offset));
    // Every frame but the first is scored (on the previous frame's pair).
    EXPECT_EQ(e.metrics().collision_frames(), c.collides ? 9 : 0)
        << "length_scale " << c.scale << ", human " << c.human_offset
        << " m away";
    EXPECT_EQ(e.metrics().collisions(), c.collides ? 1 : 0);
  }
  // A human walking straight at the robot from 3 m (0.3 m scaled) to
  // 0.15 m (0.015 m), approaching in every frame: the safety score (every
  // frame within d_s) in the world scaled by a tenth is a tenth of the
  // unscaled one (log(d / d_s) is the same, the approach speed a tenth), and
  // the collision frames are the same.
  auto approaching = [](double scale) {
    Scenario s = still_world(0, 50, 3, 0, 40);
    auto* human = s.mutable_agents(1);
    for (int t = 0; t < 40; ++t) {
      const double y = -5 + 3 - t * 2.85 / 39;
      human->mutable_recorded(t)->mutable_position()->set_y(y);
      human->mutable_recorded(t)->mutable_velocity()->set_y(-2.85 / 39 / 0.05);
    }
    human->mutable_initial()->mutable_velocity()->set_y(-2.85 / 39 / 0.05);
    if (scale != 1) {
      scale_scenario(&s, scale);
      EXPECT_EQ(s.length_scale(), scale);
    }
    return s;
  };
  const std::vector<std::pair<std::string, std::string>> tenth = {
      {"initial_px", "-0.5"}, {"initial_py", "-0.5"}};
  const bis::v1::Episode one = run(approaching(1));
  const bis::v1::Episode scaled = run(approaching(0.1), true, tenth);
  EXPECT_GT(one.metrics().collision_frames(), 5);
  EXPECT_LT(one.metrics().collision_frames(), 39);
  EXPECT_EQ(scaled.metrics().collision_frames(),
            one.metrics().collision_frames());
  EXPECT_EQ(scaled.metrics().collisions(), one.metrics().collisions());
  EXPECT_LT(one.metrics().safety(), 0);
  EXPECT_NEAR(scaled.metrics().safety(), 0.1 * one.metrics().safety(),
              1e-9 * std::abs(one.metrics().safety()));
  EXPECT_NEAR(scaled.metrics().nearest_distance(),
              0.1 * one.metrics().nearest_distance(), 1e-12);
}

// Through the whole of scaled_for: 0 and 1 return the options as they are,
// other scales multiply the four lengths and nothing else, a negative or
// non-finite scale is refused.
TEST(ScaledFor, MultipliesTheBenchmarksOwnLengthsOnly) {
  EpisodeOptions o;
  o.ground_truth = true;
  o.trace = true;
  Scenario s;
  for (const double unscaled : {0.0, 1.0}) {
    s.set_length_scale(unscaled);
    const EpisodeOptions same = scaled_for(s, o);
    EXPECT_EQ(same.goal_distance, 0.3);
    EXPECT_EQ(same.goal_speed, 0.5);
    EXPECT_EQ(same.safe_distance, 1.0);
    EXPECT_EQ(same.score_distance, 2.0);
  }
  s.set_length_scale(0.1);
  const EpisodeOptions tenth = scaled_for(s, o);
  EXPECT_EQ(tenth.goal_distance, 0.3 * 0.1);
  EXPECT_EQ(tenth.goal_speed, 0.5 * 0.1);
  EXPECT_EQ(tenth.safe_distance, 1.0 * 0.1);
  EXPECT_EQ(tenth.score_distance, 2.0 * 0.1);
  EXPECT_TRUE(tenth.ground_truth);
  EXPECT_TRUE(tenth.trace);
  EXPECT_FALSE(tenth.paper_safety);
  for (const double bad : {-0.1, std::numeric_limits<double>::infinity(),
                           std::numeric_limits<double>::quiet_NaN()}) {
    s.set_length_scale(bad);
    EXPECT_THROW(scaled_for(s, o), std::invalid_argument) << bad;
  }
}

}  // namespace
}  // namespace bis::host
