// Scenario validation under the experiment's rules (worlds with several
// humans and obstacles), and when a plan loads the interactive human's
// plugins. The one-line messages of malformed files are pinned in
// tests/fixtures/inputs/expected_errors.txt.
#include "scenario/scenario_set.h"

#include <gtest/gtest.h>

#include "experiment/experiment_plan.h"
#include "io/proto_io.h"
#include "run/run_plan.h"

namespace bis::host {
namespace {

using bis::v1::Agent;
using bis::v1::Scenario;

const std::string kInputs =
    std::string(BIS_SOURCE_DIR) + "/tests/fixtures/inputs";

Scenario parse(const std::string& text) {
  Scenario s;
  parse_text_proto(text, "test.txtpb", &s);
  return s;
}

// The validation error, or "" when the scenario is valid.
std::string error_of(const Scenario& s, ScenarioRules rules = {}) {
  try {
    validate_scenario(s, "s.txtpb", rules);
  } catch (const FileError& e) {
    return e.what();
  }
  return "";
}

constexpr const char* kHead = R"(
  frame_period: 0.1
  frame_count: 2
  agents { id: "robot" role: ROBOT goals { position { x: 1 y: 1 } } }
)";

std::string human(const std::string& id, double x, int rows = 2,
                  const std::string& extra = "") {
  std::string out = "agents { id: '" + id +
                    "' role: HUMAN goals { position { x: -1 } } "
                    "initial { position { x: " +
                    std::to_string(x) + " y: 2 } } " + extra;
  for (int r = 0; r < rows; ++r)
    out += " recorded { position { x: " + std::to_string(x) + " y: 2 } }";
  return out + " }\n";
}

std::string sphere_at(double x) {
  return "obstacles { shape { sphere { radius: 0.5 } } position { x: " +
         std::to_string(x) + " y: 5 } }\n";
}

// Three humans (one a sphere of 0.3 m), two obstacles of each shape, one on
// a scripted path and one on a cyclic one.
const std::string kCrowd = std::string(kHead) + human("human_0", 5) +
                           human("human_1", -5, 2, "radius: 0.3") +
                           human("human_2", 0, 2, "behaviour: REPLAYED") + R"(
  obstacles { id: "ball" shape { sphere { radius: 0.4 } }
              position { x: 3 y: -3 } }
  obstacles { shape { sphere { radius: 1 } } position { x: -3 y: -3 } }
  obstacles { id: "pillar" position { x: 2 y: 6 z: 1 }
              shape { capsule { radius: 0.3 half_axis { z: 1 } } } }
  obstacles { id: "cart"
              shape { capsule { radius: 0.2 half_axis { x: 0.5 } } }
              path { waypoints { time: 0 position { x: -6 } }
                     waypoints { time: 1.5 position { x: -6 y: 3 } }
                     waypoints { time: 4 position { x: -3 y: 3 } } } }
  obstacles { id: "crate" position { x: 6 y: -6 }
              shape { box { half_extents { x: 0.4 y: 0.25 z: 1 } yaw: 0.5 } } }
  obstacles { id: "shuttle"
              shape { box { half_extents { x: 1 y: 1 z: 1 } } }
              path { waypoints { time: 0 position { x: 8 } }
                     waypoints { time: 2 position { x: 8 y: 4 } }
                     waypoints { time: 4 position { x: 8 } }
                     cyclic: true } }
)";

TEST(ScenarioValidation, ACrowdWithEveryShapeAndPathIsValid) {
  const Scenario s = parse(kCrowd);
  ASSERT_EQ(s.obstacles_size(), 6);
  EXPECT_EQ(error_of(s), "");
  // human_2 is REPLAYED and recorded, the others act in interactive mode.
  EXPECT_EQ(error_of(s, {.default_interactive = true}), "");
}

TEST(ScenarioValidation, TheOneHumanWorldIsValidAsBefore) {
  Scenario s;
  read_proto(kInputs + "/valid_tiny.txtpb", &s);
  // (Interactive mode with BIS_LOOKAHEAD is refused with the options.)
  for (const ScenarioRules rules :
       {ScenarioRules{}, ScenarioRules{.default_interactive = true},
        ScenarioRules{.lookahead = true}}) {
    EXPECT_EQ(error_of(s, rules), "");
  }
}

TEST(ScenarioValidation, ObstaclesWithoutHumansAreAWorld) {
  EXPECT_EQ(error_of(parse(std::string(kHead) + sphere_at(3))), "");
  EXPECT_EQ(error_of(parse(kHead)),
            "s.txtpb: agents, obstacles: expected at least one HUMAN agent or "
            "one obstacle (the controller needs a pair)");
}

TEST(ScenarioValidation, AtMostThirtyTwoHumansAndObstacles) {
  std::string text = std::string(kHead) + human("h0", 0) + human("h1", 1);
  for (int j = 0; j < 30; ++j) text += sphere_at(j);
  EXPECT_EQ(error_of(parse(text)), "");
  text += sphere_at(31);
  EXPECT_EQ(error_of(parse(text)),
            "s.txtpb: obstacles: expected at most 32 humans and obstacles "
            "together (the QP's constraint capacity), got 33");
}

TEST(ScenarioValidation, WhichHumansNeedARecording) {
  const std::string text = std::string(kHead) + human("h0", 0) +
                           human("h1", 3, 0, "behaviour: INTERACTIVE") +
                           human("h2", 6, 0);
  // h2 follows human_mode: it replays unless the experiment is interactive.
  EXPECT_EQ(error_of(parse(text)),
            "s.txtpb: agents[3].recorded: expected 2 recorded states (one per "
            "frame), got 0");
  EXPECT_EQ(error_of(parse(text), {.default_interactive = true}), "");
  // An explicitly REPLAYED human replays in interactive mode too.
  const std::string replayed =
      std::string(kHead) + human("h0", 0, 1, "behaviour: REPLAYED");
  EXPECT_EQ(error_of(parse(replayed), {.default_interactive = true}),
            "s.txtpb: agents[1].recorded: expected 2 recorded states (one per "
            "frame), got 1");
}

TEST(ScenarioValidation, LookaheadNeedsEveryHumanReplayed) {
  const std::string text = std::string(kHead) + human("h0", 0) +
                           human("h1", 3, 2, "behaviour: INTERACTIVE");
  EXPECT_EQ(error_of(parse(text)), "");
  EXPECT_EQ(error_of(parse(text), {.lookahead = true}),
            "s.txtpb: agents[2].behaviour: expected REPLAYED with "
            "options.frame_timing BIS_LOOKAHEAD (an interactive human has no "
            "recording to look ahead in)");
  // Unspecified under interactive mode is interactive as well.
  EXPECT_EQ(error_of(parse(std::string(kHead) + human("h0", 0)),
                     {.default_interactive = true, .lookahead = true}),
            "s.txtpb: agents[1].behaviour: expected REPLAYED with "
            "options.frame_timing BIS_LOOKAHEAD (an interactive human has no "
            "recording to look ahead in)");
}

TEST(ScenarioValidation, IdsAreUniqueAmongAgentsAndObstacles) {
  // Unnamed agents are not compared.
  EXPECT_EQ(error_of(parse(std::string(kHead) + human("", 0) + human("", 3))),
            "");
  // An unnamed obstacle reads as obstacles[j].
  const std::string clash = std::string(kHead) + human("obstacles[1]", 0) +
                            sphere_at(3) + sphere_at(6);
  EXPECT_EQ(error_of(parse(clash)),
            "s.txtpb: obstacles[1].id: expected an id unique among agents and "
            "obstacles ('obstacles[1]' is also agents[1]'s)");
  const std::string named =
      std::string(kHead) + human("h0", 0) +
      "obstacles { id: 'robot' shape { sphere { radius: 1 } } }";
  EXPECT_EQ(error_of(parse(named)),
            "s.txtpb: obstacles[0].id: expected an id unique among agents and "
            "obstacles ('robot' is also agents[0]'s)");
}

TEST(ScenarioValidation, ShapesAndPathsAreChecked) {
  struct Case {
    const char* obstacle;
    const char* error;
  };
  const Case cases[] = {
      {"shape { sphere { radius: nan } }",
       "obstacles[0].shape.sphere.radius: expected a number in (0, 10000] "
       "(m), got nan"},
      {"shape { capsule { radius: 1 half_axis { y: inf } } }",
       "obstacles[0].shape.capsule.half_axis.y: expected a number in "
       "[-10000, 10000] (m), got inf"},
      {"shape { box { half_extents { x: 1 y: -1 z: 1 } } }",
       "obstacles[0].shape.box.half_extents.y: expected a number in (0, "
       "10000] (m), got -1"},
      {"shape { box { half_extents { x: 1 y: 1 z: 1 } yaw: inf } }",
       "obstacles[0].shape.box.yaw: expected a number in [-2 pi, 2 pi] "
       "(rad), got inf"},
      {"shape { } position { x: 1 }",
       "obstacles[0].shape: expected one of sphere, capsule, box"},
      {"shape { sphere { radius: 1 } } position { x: nan }",
       "obstacles[0].position.x: expected a number in [-10000, 10000] (m), "
       "got nan"},
      {"shape { sphere { radius: 1 } } path { waypoints { time: 0 } "
       "waypoints { time: inf } }",
       "obstacles[0].path.waypoints[1].time: expected a time > "
       "waypoints[0].time and <= 10000000 (s), got inf"},
      {"shape { sphere { radius: 1 } } path { waypoints { time: 0 } "
       "waypoints { time: 1 position { z: nan } } }",
       "obstacles[0].path.waypoints[1].position.z: expected a number in "
       "[-10000, 10000] (m), got nan"},
  };
  for (const Case& c : cases) {
    const std::string text = std::string(kHead) + human("h0", 0) +
                             "obstacles { " + c.obstacle + " }";
    EXPECT_EQ(error_of(parse(text)), std::string("s.txtpb: ") + c.error)
        << c.obstacle;
  }
  // A one-waypoint path is a static obstacle; a cyclic path closes.
  for (const char* ok :
       {"shape { sphere { radius: 1 } } path { waypoints { time: 0 } }",
        "shape { sphere { radius: 1 } } path { waypoints { time: 0 } "
        "waypoints { time: 1 position { x: 1 } } waypoints { time: 2 } "
        "cyclic: true }"}) {
    EXPECT_EQ(error_of(parse(std::string(kHead) + "obstacles { " + ok + " }")),
              "")
        << ok;
  }
}

TEST(ScenarioValidation, LengthScaleIsUnsetOrWithinItsRange) {
  const std::string world = std::string(kHead) + human("h0", 0);
  for (const char* ok :
       {"", "length_scale: 0", "length_scale: 0.1", "length_scale: 2",
        "length_scale: 0.001", "length_scale: 1000"})
    EXPECT_EQ(error_of(parse(world + ok)), "") << ok;
  for (const char* bad : {"-0.1", "-inf", "inf", "nan", "0.0001", "1001"})
    EXPECT_EQ(error_of(parse(world + "length_scale: " + bad)),
              std::string("s.txtpb: length_scale: expected 0 (unset: 1) or a "
                          "number in [0.001, 1000], got ") +
                  bad)
        << bad;
}

TEST(ScenarioValidation, TheRobotLeavesTheHumanFieldsUnset) {
  const std::string world = "obstacles { shape { sphere { radius: 1 } } }";
  auto robot = [&](const std::string& fields) {
    return parse(
        "frame_period: 0.1 frame_count: 2 agents { role: ROBOT "
        "goals { } " +
        fields + " } " + world);
  };
  EXPECT_EQ(error_of(robot("radius: -0")), "");
  EXPECT_EQ(error_of(robot("radius: 0.5")),
            "s.txtpb: agents[0].radius: expected 0 for the ROBOT agent (its "
            "bodies come from its model), got 0.5");
  EXPECT_EQ(error_of(robot("behaviour: INTERACTIVE")),
            "s.txtpb: agents[0].behaviour: expected unspecified for the ROBOT "
            "agent, got INTERACTIVE");
}

TEST(ScenarioValidation, AHumansBehaviourIsOneItKnows) {
  const std::string text =
      std::string(kHead) + human("h0", 0, 2, "behaviour: 7");
  EXPECT_EQ(error_of(parse(text)),
            "s.txtpb: agents[1].behaviour: expected REPLAYED, INTERACTIVE or "
            "ADVERSARIAL (or unset), got 7");
}

// Whether a plan loads the interactive human's plugins.
class HumanPlugins : public ::testing::Test {
 protected:
  void SetUp() override {
    registry_.load_directory(std::string(BIS_BUILD_DIR) + "/lib/bis/plugins");
  }
  RunPlan plan(const std::string& scenario, const std::string& options = "") {
    bis::v1::Experiment e;
    parse_text_proto("scenarios: '" + scenario +
                         "' robots { plugin: 'ball2d' } "
                         "controllers { plugin: 'ssa' } options { " +
                         options + " }",
                     "e.experiment", &e);
    return plan_experiment(e, kInputs + "/e.experiment", registry_);
  }
  PluginRegistry registry_;
};

TEST_F(HumanPlugins, OnlyForInteractiveHumans) {
  // Passive, every human replayed: no human plugins (and so none in the
  // input fingerprint).
  RunPlan p = plan("valid_tiny.txtpb");
  EXPECT_FALSE(needs_human_agents(p));
  EXPECT_EQ(p.human.policy, nullptr);
  EXPECT_EQ(p.human.planar_model, nullptr);
  // Interactive mode.
  p = plan("valid_tiny.txtpb", "human_mode: INTERACTIVE");
  EXPECT_TRUE(needs_human_agents(p));
  EXPECT_NE(p.human.policy, nullptr);
  // A passive experiment whose scenario has an INTERACTIVE human.
  p = plan("interactive_human.txtpb");
  EXPECT_TRUE(needs_human_agents(p));
  EXPECT_NE(p.human.policy, nullptr);
  EXPECT_NE(p.human.planar_model, nullptr);
  EXPECT_NE(p.human.controller, nullptr);
}

}  // namespace
}  // namespace bis::host
