// The scenario generator: the bundled sets are its output byte for byte,
// and crowds (several humans, obstacles) follow the documented distribution
// with humans that keep their distance.
#include "scenario/generator.h"

#include <google/protobuf/text_format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "geometry/closest_points.h"
#include "io/proto_io.h"
#include "loader/plugin_registry.h"

namespace bis::host {
namespace {

const std::string kScenarios = std::string(BIS_SOURCE_DIR) + "/scenarios";
constexpr double kPi = 3.14159265358979323846;

class Generator : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    registry_ = new PluginRegistry;
    registry_->load_directory(std::string(BIS_BUILD_DIR) + "/lib/bis/plugins");
  }
  static void TearDownTestSuite() {
    delete registry_;
    registry_ = nullptr;
  }
  static bis::v1::Scenario generate(const GeneratorOptions& o, uint32_t i) {
    return generate_scenario(*registry_, o, i);
  }
  static PluginRegistry* registry_;
};
PluginRegistry* Generator::registry_ = nullptr;

std::string file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string scenario_file(const std::string& set, uint32_t i, const char* ext) {
  char name[32];
  std::snprintf(name, sizeof(name), "/scenario_%03u", i);
  return kScenarios + "/" + set + name + ext;
}

// The options the bundled crowd set was made with (scenarios/crowd/README.md).
GeneratorOptions crowd_options() {
  GeneratorOptions o;
  o.seed = 2019;
  o.humans = 3;
  o.obstacles = 2;
  return o;
}

// One human, no obstacle: the original distribution, unchanged. The bundled
// sets were made before crowds existed (paper: `bis generate --seed=2019`;
// smoke: `bis generate --seed=7 --count=4 --seconds=10 --format=text`), and
// the generator must still write exactly their bytes.
TEST_F(Generator, OneHumanNoObstacleWritesTheBundledSetsByteForByte) {
  GeneratorOptions paper;
  paper.seed = 2019;
  ASSERT_EQ(paper.humans, 1u);
  ASSERT_EQ(paper.obstacles, 0u);
  for (uint32_t i = 0; i < 40; ++i) {
    const auto s = generate(paper, i);
    ASSERT_EQ(serialize_deterministic(s),
              file_bytes(scenario_file("paper", i, ".binpb")))
        << "scenarios/paper scenario " << i;
  }
  GeneratorOptions smoke;
  smoke.seed = 7;
  smoke.count = 4;
  smoke.seconds = 10;
  for (uint32_t i = 0; i < smoke.count; ++i) {
    const auto s = generate(smoke, i);
    std::string text;
    google::protobuf::TextFormat::Printer().PrintToString(s, &text);
    ASSERT_EQ(text, file_bytes(scenario_file("smoke", i, ".txtpb")))
        << "scenarios/smoke scenario " << i;
  }
}

TEST_F(Generator, CrowdWritesTheBundledCrowdSetByteForByte) {
  const GeneratorOptions o = crowd_options();
  for (uint32_t i = 0; i < o.count; ++i)
    ASSERT_EQ(serialize_deterministic(generate(o, i)),
              file_bytes(scenario_file("crowd", i, ".binpb")))
        << "scenarios/crowd scenario " << i
        << ": if the change is intended, regenerate it (see its README.md)";
}

TEST_F(Generator, SameOptionsGiveTheSameBytes) {
  GeneratorOptions o = crowd_options();
  o.seed = 11;
  o.seconds = 5;
  for (uint32_t i : {0u, 3u})
    EXPECT_EQ(serialize_deterministic(generate(o, i)),
              serialize_deterministic(generate(o, i)));
  // And another seed gives another scenario.
  GeneratorOptions other = o;
  other.seed = 12;
  EXPECT_NE(serialize_deterministic(generate(o, 0)),
            serialize_deterministic(generate(other, 0)));
}

TEST_F(Generator, RejectsEntityCountsOutsideOneToThirtyTwo) {
  GeneratorOptions o;
  o.humans = 0;
  o.obstacles = 0;
  try {
    generate(o, 0);
    ADD_FAILURE() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(),
                 "--humans, --obstacles: expected at least one human or "
                 "obstacle, got --humans=0 --obstacles=0");
  }
  o.humans = 30;
  o.obstacles = 3;
  try {
    generate(o, 0);
    ADD_FAILURE() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(),
                 "--humans, --obstacles: expected at most 32 humans and "
                 "obstacles together (the QP's constraint capacity), got 30 "
                 "+ 3");
  }
  o.humans = 32;
  o.obstacles = 0;
  o.seconds = 0.5;
  EXPECT_NO_THROW(generate(o, 0));
  o.humans = 0;
  o.obstacles = 3;
  const auto s = generate(o, 0);
  EXPECT_EQ(s.agents_size(), 1);
  EXPECT_EQ(s.obstacles_size(), 3);
}

Eigen::Vector3d vec(const bis::v1::Vec3& v) {
  return Eigen::Vector3d(v.x(), v.y(), v.z());
}

ObstacleShape shape_of(const bis::v1::Obstacle& ob) {
  if (ob.shape().has_capsule())
    return ObstacleShape::capsule(ob.shape().capsule().radius(),
                                  vec(ob.shape().capsule().half_axis()));
  return ObstacleShape::box(vec(ob.shape().box().half_extents()),
                            ob.shape().box().yaw());
}

// The distance from a point to an obstacle's surface, by the geometry's
// closest-point query (a point body).
double point_distance(const bis::v1::Obstacle& ob, const Eigen::Vector3d& p) {
  const std::vector<bis_body> bodies = {{BIS_SHAPE_SPHERE, 0.0}};
  bis_segment pose;
  for (int i = 0; i < 3; ++i) pose.a[i] = pose.b[i] = p[i];
  const std::vector<bis_segment> poses = {pose};
  const ClosestPointQuery query(bodies, poses, shape_of(ob));
  const double d = query.query(poses.data(), vec(ob.position())).distance;
  return d <= 1e-9 ? 0.0 : d;
}

double horizontal(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::hypot(a[0] - b[0], a[1] - b[1]);
}

// The share of a 21 x 21 grid over the goals' square at least goal_clearance
// (horizontally: at each obstacle centre's height) from every obstacle.
double free_share(const bis::v1::Scenario& s, const GeneratorOptions& o) {
  int free = 0;
  for (int i = 0; i < 21; ++i)
    for (int j = 0; j < 21; ++j) {
      const double x = -o.xy_range + 2 * o.xy_range * i / 20;
      const double y = -o.xy_range + 2 * o.xy_range * j / 20;
      bool clear = true;
      for (const auto& ob : s.obstacles())
        clear = clear &&
                point_distance(ob, Eigen::Vector3d(x, y, ob.position().z())) >=
                    o.goal_clearance;
      free += clear;
    }
  return free / 441.0;
}

TEST_F(Generator, CrowdFollowsTheDocumentedDistribution) {
  GeneratorOptions o = crowd_options();
  o.seconds = 10;
  for (uint32_t i = 0; i < 8; ++i) {
    SCOPED_TRACE("scenario " + std::to_string(i));
    const auto s = generate(o, i);
    ASSERT_EQ(s.frame_count(), 200u);
    ASSERT_EQ(s.agents_size(), 4);
    EXPECT_EQ(s.agents(0).id(), "robot");
    std::vector<Eigen::Vector3d> starts;
    for (int k = 0; k < 3; ++k) {
      const auto& h = s.agents(k + 1);
      EXPECT_EQ(h.id(), "human_" + std::to_string(k));
      EXPECT_EQ(h.role(), bis::v1::Agent::HUMAN);
      EXPECT_EQ(h.recorded_size(), 200);
      EXPECT_EQ(h.goals_size(), 100);
      const double angle = 2 * kPi * k / 3;
      const Eigen::Vector3d start = vec(h.initial().position());
      EXPECT_NEAR(start[0], 5 * std::cos(angle) - 5 * std::sin(angle), 1e-12);
      EXPECT_NEAR(start[1], 5 * std::sin(angle) + 5 * std::cos(angle), 1e-12);
      EXPECT_EQ(start[2], 0.0);
      EXPECT_EQ(vec(h.recorded(0).position()), start);
      starts.push_back(start);
    }
    ASSERT_EQ(s.obstacles_size(), 2);
    const auto& pillar = s.obstacles(0);
    const auto& box = s.obstacles(1);
    EXPECT_EQ(pillar.id(), "obstacle_0");
    EXPECT_EQ(box.id(), "obstacle_1");
    ASSERT_TRUE(pillar.shape().has_capsule());
    EXPECT_EQ(pillar.shape().capsule().radius(), 0.3);
    EXPECT_EQ(vec(pillar.shape().capsule().half_axis()),
              Eigen::Vector3d(0, 0, 1.25));
    EXPECT_EQ(pillar.position().z(), 3.75);
    ASSERT_TRUE(box.shape().has_box());
    EXPECT_EQ(vec(box.shape().box().half_extents()),
              Eigen::Vector3d(0.4, 0.25, 2.5));
    EXPECT_EQ(box.position().z(), 2.5);
    EXPECT_GE(box.shape().box().yaw(), 0.0);
    EXPECT_LT(box.shape().box().yaw(), kPi);
    std::vector<Eigen::Vector3d> keep_out = {Eigen::Vector3d::Zero(),
                                             Eigen::Vector3d(-4, -4, 0),
                                             Eigen::Vector3d(-5, -5, 0)};
    keep_out.insert(keep_out.end(), starts.begin(), starts.end());
    for (const auto& ob : s.obstacles()) {
      const Eigen::Vector3d c = vec(ob.position());
      EXPECT_LE(std::abs(c[0]), 4.0);
      EXPECT_LE(std::abs(c[1]), 4.0);
      EXPECT_FALSE(ob.has_path());
      for (const auto& k : keep_out) EXPECT_GE(horizontal(c, k), 1.5);
      EXPECT_GE(horizontal(c, Eigen::Vector3d(-4, -4, 0)), 3.0);
      keep_out.push_back(c);
    }
    EXPECT_GE(free_share(s, o), 0.4);
    ASSERT_EQ(o.goal_clearance, 2.5);
    for (const auto& agent : s.agents())
      for (const auto& g : agent.goals())
        for (const auto& ob : s.obstacles())
          EXPECT_GE(point_distance(ob, vec(g.position())), o.goal_clearance)
              << agent.id() << " goal at (" << g.position().x() << ", "
              << g.position().y() << ", " << g.position().z() << "), "
              << ob.id();
  }
}

// The ball robots start at (-5, -5), which the obstacles keep clear of.
TEST_F(Generator, BallRobotsStartWhereTheObstaclesKeepClear) {
  for (const char* robot : {"ball3d", "ball2d"}) {
    const Plugin& plugin = registry_->get(robot, BIS_KIND_ROBOT);
    const auto value = [&](const std::string& name) {
      for (uint32_t i = 0; i < plugin.info->param_count; ++i)
        if (plugin.info->params[i].name == name)
          return plugin.info->params[i].default_value;
      ADD_FAILURE() << robot << " has no parameter " << name;
      return 0.0;
    };
    EXPECT_EQ(value("initial_px"), -5.0) << robot;
    EXPECT_EQ(value("initial_py"), -5.0) << robot;
  }
}

// Every obstacle leaves at least 40% of the goals' square free: the rule
// binds (four obstacles come close to it), and a set that cannot keep it
// fails at the draw limit.
TEST_F(Generator, ObstaclesLeaveFortyPercentOfTheGoalSquareFree) {
  GeneratorOptions o;
  o.humans = 0;
  o.obstacles = 4;
  o.seconds = 1;
  double least = 1;
  for (uint32_t i = 0; i < 10; ++i)
    least = std::min(least, free_share(generate(o, i), o));
  EXPECT_GE(least, 0.4);
  EXPECT_LT(least, 0.45);
  o.obstacles = 12;
  try {
    generate(o, 0);
    ADD_FAILURE() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(),
                 "--obstacles: cannot place obstacle 7 at least 1.5 m from "
                 "the origin, (-5, -5), the humans' starts and the other "
                 "obstacles and 3 m from (-4, -4), leaving 40% of the goals' "
                 "square at least 2.5 m from every obstacle (10000 draws); "
                 "use fewer obstacles");
  }
}

// Goals and starts of the robot and human 0 are the original distribution's
// draws: only goals near an obstacle are drawn again.
TEST_F(Generator, CrowdKeepsTheRobotsAndFirstHumansDraws) {
  GeneratorOptions legacy;
  legacy.seed = 2019;
  legacy.seconds = 1;
  GeneratorOptions crowd = crowd_options();
  crowd.seconds = 1;
  crowd.obstacles = 0;  // no redraws
  const auto a = generate(legacy, 5), b = generate(crowd, 5);
  EXPECT_EQ(a.seed(), b.seed());
  EXPECT_EQ(b.agents(1).id(), "human_0");
  EXPECT_EQ(serialize_deterministic(a.agents(1).initial()),
            serialize_deterministic(b.agents(1).initial()));
  for (int k = 0; k < 2; ++k)
    for (int g = 0; g < 100; ++g)
      ASSERT_EQ(serialize_deterministic(a.agents(k).goals(g)),
                serialize_deterministic(b.agents(k).goals(g)))
          << "agent " << k << " goal " << g;
  // With obstacles, the goals clear of them stay the same draws, and only
  // those.
  crowd.obstacles = 2;
  const auto c = generate(crowd, 5);
  int same = 0, clear = 0;
  for (int g = 0; g < 100; ++g) {
    same += serialize_deterministic(a.agents(0).goals(g)) ==
            serialize_deterministic(c.agents(0).goals(g));
    bool far = true;
    for (const auto& ob : c.obstacles())
      far = far && point_distance(ob, vec(a.agents(0).goals(g).position())) >=
                       crowd.goal_clearance;
    clear += far;
  }
  EXPECT_EQ(same, clear);
  EXPECT_GT(same, 20);
  EXPECT_LT(same, 100);
}

struct CrowdDistances {
  double min_between_humans = std::numeric_limits<double>::infinity();
  int close_frames = 0;  // human pairs closer than 0.5 m, summed over frames
  double min_to_obstacles = std::numeric_limits<double>::infinity();
};

CrowdDistances distances(const bis::v1::Scenario& s) {
  CrowdDistances out;
  std::vector<const bis::v1::Agent*> humans;
  for (const auto& a : s.agents())
    if (a.role() == bis::v1::Agent::HUMAN) humans.push_back(&a);
  for (uint32_t t = 0; t < s.frame_count(); ++t) {
    for (size_t i = 0; i < humans.size(); ++i) {
      const Eigen::Vector3d pi = vec(humans[i]->recorded(t).position());
      for (size_t j = i + 1; j < humans.size(); ++j) {
        const double d = (pi - vec(humans[j]->recorded(t).position())).norm();
        out.min_between_humans = std::min(out.min_between_humans, d);
        out.close_frames += d < 0.5;
      }
      for (const auto& ob : s.obstacles())
        out.min_to_obstacles =
            std::min(out.min_to_obstacles, point_distance(ob, pi));
    }
  }
  return out;
}

// The humans' safety controller keeps them apart and off the obstacles:
// without it (the pass-through controller) they walk through each other.
TEST_F(Generator, CrowdHumansKeepTheirDistance) {
  GeneratorOptions safe = crowd_options();
  safe.seconds = 30;
  GeneratorOptions unsafe = safe;
  unsafe.human_controller = "none";
  CrowdDistances with, without;
  for (uint32_t i = 0; i < 6; ++i) {
    const CrowdDistances a = distances(generate(safe, i));
    const CrowdDistances b = distances(generate(unsafe, i));
    with.min_between_humans =
        std::min(with.min_between_humans, a.min_between_humans);
    with.close_frames += a.close_frames;
    with.min_to_obstacles = std::min(with.min_to_obstacles, a.min_to_obstacles);
    without.min_between_humans =
        std::min(without.min_between_humans, b.min_between_humans);
    without.close_frames += b.close_frames;
    without.min_to_obstacles =
        std::min(without.min_to_obstacles, b.min_to_obstacles);
  }
  std::printf(
      "humans' nearest approach %.3f m with the safety controller, %.3f m "
      "without; pair-frames under 0.5 m: %d, %d; nearest obstacle %.3f m, "
      "%.3f m\n",
      with.min_between_humans, without.min_between_humans, with.close_frames,
      without.close_frames, with.min_to_obstacles, without.min_to_obstacles);
  // d_min is 1 m; noise and the acceleration limits leave some slack.
  EXPECT_GT(with.min_between_humans, 0.9);
  EXPECT_EQ(with.close_frames, 0);
  EXPECT_GT(with.min_to_obstacles, 0.9);
  EXPECT_LT(without.min_between_humans, 0.5);
  EXPECT_GT(without.close_frames, 10);
  EXPECT_LT(without.min_to_obstacles, 0.5);
}

}  // namespace
}  // namespace bis::host
