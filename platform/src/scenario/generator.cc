#include "scenario/generator.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string_view>
#include <utility>

#include "geometry/closest_points.h"
#include "loader/instances.h"
#include "loader/params.h"
#include "sim/agent.h"
#include "sim/control_call.h"
#include "sim/random_stream.h"

namespace bis::host {
namespace {

constexpr double kPi = 3.14159265358979323846;
// Obstacle placement and goal clearance (see generator.h).
constexpr double kKeepOutRadius = 1.5;      // m, horizontal, around centres
constexpr double kBaseKeepOutRadius = 3.0;  // m, around the arms' base
constexpr double kObstacleMargin = 1.5;  // m, centres beyond the goals' square
constexpr int kFreeGrid = 21;            // points a side of the free-area grid
// The goals' square keeps at least kMinFreeShare / kFreeShareOf of its grid
// points free (40%).
constexpr int kMinFreeShare = 2, kFreeShareOf = 5;
constexpr double kPillarRadius = 0.3;
constexpr double kBoxHalfX = 0.4, kBoxHalfY = 0.25;
constexpr int kMaxDraws = 10000;

void set_vec(bis::v1::Vec3* out, const Vec3& v) {
  out->set_x(v[0]);
  out->set_y(v[1]);
  out->set_z(v[2]);
}

Vec3 get_vec(const bis::v1::Vec3& v) { return Vec3(v.x(), v.y(), v.z()); }

Vec3 draw_goal(const GeneratorOptions& o, RandomStream& rng) {
  const double x = rng.uniform(-o.xy_range, o.xy_range);
  const double y = rng.uniform(-o.xy_range, o.xy_range);
  const double z = rng.uniform(o.z_min, o.z_max);
  return Vec3(x, y, z);
}

void add_goals(bis::v1::Agent* agent, const GeneratorOptions& o,
               RandomStream& rng) {
  for (uint32_t i = 0; i < o.goals_per_agent; ++i) {
    auto* g = agent->add_goals();
    set_vec(g->mutable_position(), draw_goal(o, rng));
    set_vec(g->mutable_velocity(), Vec3::Zero());
  }
}

// A generated obstacle: its shape (about the centre) and its centre.
struct PlacedObstacle {
  ObstacleShape shape;
  Vec3 center;
};

// The distance from `point` to the obstacle's surface, 0 inside: for a
// capsule the distance to its axis segment less the radius, for a box the
// distance to the point clamped into the box (in the box's frame).
double surface_distance(const PlacedObstacle& ob, const Vec3& point) {
  const Vec3 rel = point - ob.center;
  if (ob.shape.kind == ObstacleShape::Kind::kBox) {
    const double c = std::cos(ob.shape.yaw), s = std::sin(ob.shape.yaw);
    const Vec3 local(c * rel[0] + s * rel[1], -s * rel[0] + c * rel[1], rel[2]);
    const Vec3& h = ob.shape.half_extents;
    Vec3 outside;
    for (int i = 0; i < 3; ++i)
      outside[i] = local[i] - std::clamp(local[i], -h[i], h[i]);
    return outside.norm();
  }
  // Sphere or capsule: the nearest point of the axis segment.
  const Vec3& a = ob.shape.half_axis;
  const double aa = a.squaredNorm();
  const double s =
      aa > 0 ? std::clamp(rel.dot(a) / aa, -1.0, 1.0) : 0.0;  // along a
  return std::max(0.0, (rel - s * a).norm() - ob.shape.radius);
}

double horizontal_distance(const Vec3& a, const Vec3& b) {
  return std::hypot(a[0] - b[0], a[1] - b[1]);
}

// The horizontal distance from (x, y) to the obstacle's surface: the point
// is taken at the obstacle centre's height.
double horizontal_surface_distance(const PlacedObstacle& ob, double x,
                                   double y) {
  return surface_distance(ob, Vec3(x, y, ob.center[2]));
}

// The points of the fixed kFreeGrid x kFreeGrid grid over the goals' square
// that lie at least goal_clearance (horizontally) from every obstacle.
int free_points(const std::vector<PlacedObstacle>& obstacles,
                const GeneratorOptions& o) {
  int free = 0;
  for (int i = 0; i < kFreeGrid; ++i) {
    const double x = -o.xy_range + 2 * o.xy_range * i / (kFreeGrid - 1);
    for (int j = 0; j < kFreeGrid; ++j) {
      const double y = -o.xy_range + 2 * o.xy_range * j / (kFreeGrid - 1);
      bool clear = true;
      for (const auto& ob : obstacles)
        if (horizontal_surface_distance(ob, x, y) < o.goal_clearance) {
          clear = false;
          break;
        }
      free += clear;
    }
  }
  return free;
}

std::string format_metres(double m) {
  char text[32];
  std::snprintf(text, sizeof(text), "%g m", m);
  return text;
}

// Draws the obstacles (generator.h, step 2) into the scenario.
std::vector<PlacedObstacle> add_obstacles(bis::v1::Scenario* s,
                                          const GeneratorOptions& o,
                                          const std::vector<Vec3>& starts,
                                          RandomStream& rng) {
  // The origin, the arms' bases and the ball robots' start (ball2d's and
  // ball3d's initial_px, initial_py defaults), then the humans' starts.
  // The arms' base keeps a wider berth: an obstacle nearer than d_min to
  // the base is one the links near it can never keep clear of.
  std::vector<std::pair<Vec3, double>> keep_out = {
      {Vec3::Zero(), kKeepOutRadius},
      {Vec3(-4, -4, 0), kBaseKeepOutRadius},
      {Vec3(-5, -5, 0), kKeepOutRadius}};
  for (const Vec3& start : starts) keep_out.push_back({start, kKeepOutRadius});
  const double range = o.xy_range + kObstacleMargin;
  std::vector<PlacedObstacle> placed;
  for (uint32_t j = 0; j < o.obstacles; ++j) {
    PlacedObstacle p;
    Vec3 half_axis = Vec3::Zero(), half_extents = Vec3::Zero();
    if (j % 2 == 0) {
      p.center[2] = 0.5 * (o.z_min + o.z_max);
      half_axis = Vec3(0, 0, 0.5 * (o.z_max - o.z_min));
    } else {
      p.center[2] = 0.5 * o.z_max;
      half_extents = Vec3(kBoxHalfX, kBoxHalfY, 0.5 * o.z_max);
    }
    double yaw = 0;
    placed.push_back(p);  // the candidate, last
    for (int draw = 0;; ++draw) {
      if (draw == kMaxDraws)
        throw std::invalid_argument(
            "--obstacles: cannot place obstacle " + std::to_string(j) +
            " at least 1.5 m from the origin, (-5, -5), the humans' starts and "
            "the other obstacles and 3 m from (-4, -4), leaving 40% of the "
            "goals' square "
            "at least " +
            format_metres(o.goal_clearance) + " from every obstacle (" +
            std::to_string(kMaxDraws) + " draws); use fewer obstacles");
      PlacedObstacle& c = placed.back();
      c.center[0] = rng.uniform(-range, range);
      c.center[1] = rng.uniform(-range, range);
      if (j % 2 == 0) {
        c.shape = ObstacleShape::capsule(kPillarRadius, half_axis);
      } else {
        yaw = rng.uniform(0.0, kPi);
        c.shape = ObstacleShape::box(half_extents, yaw);
      }
      bool clear = true;
      for (const auto& [k, radius] : keep_out)
        if (horizontal_distance(c.center, k) < radius) clear = false;
      if (clear && kFreeShareOf * free_points(placed, o) >=
                       kMinFreeShare * kFreeGrid * kFreeGrid)
        break;
    }
    const Vec3 center = placed.back().center;
    keep_out.push_back({center, kKeepOutRadius});
    auto* ob = s->add_obstacles();
    ob->set_id("obstacle_" + std::to_string(j));
    if (j % 2 == 0) {
      auto* capsule = ob->mutable_shape()->mutable_capsule();
      capsule->set_radius(kPillarRadius);
      set_vec(capsule->mutable_half_axis(), half_axis);
    } else {
      auto* box = ob->mutable_shape()->mutable_box();
      set_vec(box->mutable_half_extents(), half_extents);
      box->set_yaw(yaw);
    }
    set_vec(ob->mutable_position(), center);
  }
  return placed;
}

// Draws again every goal closer than goal_clearance to an obstacle
// (generator.h, step 3).
void clear_goals(bis::v1::Agent* agent,
                 const std::vector<PlacedObstacle>& obstacles,
                 const GeneratorOptions& o, RandomStream& rng) {
  const auto clear = [&](const Vec3& g) {
    for (const auto& ob : obstacles)
      if (surface_distance(ob, g) < o.goal_clearance) return false;
    return true;
  };
  for (int i = 0; i < agent->goals_size(); ++i) {
    auto* position = agent->mutable_goals(i)->mutable_position();
    for (int draw = 0; !clear(get_vec(*position)); ++draw) {
      if (draw == kMaxDraws)
        throw std::invalid_argument(
            "--obstacles: cannot draw a goal at least " +
            format_metres(o.goal_clearance) + " from every obstacle (" +
            std::to_string(kMaxDraws) + " draws); use fewer obstacles");
      set_vec(position, draw_goal(o, rng));
    }
  }
}

// The safety controller's parameters: d_min 1 and k 1 where it declares
// them (as the interactive human's, run_plan.cc default_human).
ParamSet safety_params(const Plugin& plugin) {
  std::vector<std::pair<std::string, std::string>> given;
  for (uint32_t i = 0; i < plugin.info->param_count; ++i) {
    const std::string_view name = plugin.info->params[i].name;
    if (name == "d_min" || name == "k") given.emplace_back(name, "1");
  }
  return resolve_params(plugin, given, "the generated humans' safety");
}

// One generated human: its ball agent and policy, its slots for the
// obstacles and its buffers for the safety call.
struct Walker {
  bis::v1::Agent* agent;
  std::unique_ptr<SimAgent> ball;
  std::unique_ptr<AgentPolicy> policy;
  std::unique_ptr<Controller> safety;
  std::vector<int> obstacle_slots;
  std::vector<PairTarget> targets;
  std::vector<PairRecord> records;
  std::vector<int> order;
  std::vector<bis_obstacle_pair> pairs;
  ControlCall call;
  VecN u;
};

}  // namespace

void check_generator_options(const GeneratorOptions& o) {
  const uint64_t total = uint64_t{o.humans} + o.obstacles;
  if (total == 0)
    throw std::invalid_argument(
        "--humans, --obstacles: expected at least one human or obstacle, got "
        "--humans=0 --obstacles=0");
  if (total > kMaxGeneratedEntities)
    throw std::invalid_argument(
        "--humans, --obstacles: expected at most " +
        std::to_string(kMaxGeneratedEntities) +
        " humans and obstacles together (the QP's constraint capacity), got " +
        std::to_string(o.humans) + " + " + std::to_string(o.obstacles));
}

bis::v1::Scenario generate_scenario(const PluginRegistry& registry,
                                    const GeneratorOptions& o, uint32_t index) {
  check_generator_options(o);
  bis::v1::Scenario s;
  char name[32];
  std::snprintf(name, sizeof(name), "scenario_%03u", index);
  s.set_name(name);
  const double dt = 1.0 / o.fps;
  const auto frames = static_cast<uint32_t>(std::lround(o.seconds * o.fps));
  s.set_frame_period(dt);
  s.set_frame_count(frames);
  s.set_seed(mix64(o.seed ^ mix64(0x5ce7a210ull + index)));
  s.mutable_noise()->set_measurement_sigma(o.measurement_sigma);
  s.mutable_noise()->set_control_sigma(o.control_sigma);

  // 1. Goals and starts.
  RandomStream rng(s.seed());
  auto* robot = s.add_agents();
  robot->set_id("robot");
  robot->set_role(bis::v1::Agent::ROBOT);
  add_goals(robot, o, rng);
  const int n = static_cast<int>(o.humans);
  std::vector<Vec3> starts;
  for (int k = 0; k < n; ++k) {
    auto* human = s.add_agents();
    human->set_id(n == 1 ? "human" : "human_" + std::to_string(k));
    human->set_role(bis::v1::Agent::HUMAN);
    add_goals(human, o, rng);
    Vec3 start(5, 5, 0);
    if (k > 0) {
      const double angle = 2 * kPi * k / n;
      const double c = std::cos(angle), sn = std::sin(angle);
      start = Vec3(5 * c - 5 * sn, 5 * sn + 5 * c, 0);
    }
    set_vec(human->mutable_initial()->mutable_position(), start);
    set_vec(human->mutable_initial()->mutable_velocity(), Vec3::Zero());
    starts.push_back(start);
  }

  // 2. Obstacles; 3. goals clear of them.
  const std::vector<PlacedObstacle> obstacles =
      add_obstacles(&s, o, starts, rng);
  if (!obstacles.empty())
    for (auto& agent : *s.mutable_agents())
      clear_goals(&agent, obstacles, o, rng);
  if (n == 0) return s;

  // 4. The frames. Each human moves as a ball agent driven by its policy.
  const Plugin& model = registry.get(o.human_model, BIS_KIND_ROBOT);
  const Plugin& policy_plugin = registry.get(o.human_policy, BIS_KIND_AGENT);
  const bool joint = n > 1 || !obstacles.empty();
  const Plugin* safety_plugin =
      joint ? &registry.get(o.human_controller, BIS_KIND_CONTROLLER) : nullptr;
  const ParamSet safety =
      safety_plugin ? safety_params(*safety_plugin) : ParamSet();
  const int pair_count = n - 1 + static_cast<int>(obstacles.size());
  std::vector<Walker> walkers(n);
  for (int k = 0; k < n; ++k) {
    Walker& w = walkers[k];
    w.agent = s.mutable_agents(k + 1);
    w.ball = std::make_unique<SimAgent>(model, ParamSet(), dt);
    w.policy = std::make_unique<AgentPolicy>(policy_plugin, ParamSet());
    if (w.ball->state_dim() != 6 || w.ball->control_dim() != 3)
      throw std::invalid_argument("human model '" + o.human_model +
                                  "' is not a 3D ball (6 states, 3 controls)");
    VecN x(6);
    x << starts[k], Vec3::Zero();
    w.ball->set_state(x);
    w.ball->goals() = GoalTracker(&w.agent->goals(), false);
    if (joint) {
      w.safety = std::make_unique<Controller>(*safety_plugin, safety);
      for (const auto& ob : obstacles)
        w.obstacle_slots.push_back(w.ball->add_obstacle(ob.shape));
      w.targets.resize(pair_count);
      w.records.resize(pair_count);
      w.order.resize(pair_count);
      w.pairs.resize(pair_count);
    }
  }
  std::vector<Vec3> p(n), v(n);
  for (uint32_t t = 0; t < frames; ++t) {
    // Every policy, in human order.
    for (int k = 0; k < n; ++k) {
      Walker& w = walkers[k];
      p[k] = w.ball->state().head<3>();
      v[k] = w.ball->state().tail<3>();
      w.ball->goals().advance(p[k], v[k], 0.3, 0.5);
      const Vec3 gp = w.ball->goals().position(),
                 gv = w.ball->goals().velocity();
      Vec3 normals;
      for (int i = 0; i < 3; ++i) normals[i] = rng.normal(1.0);
      bis_agent_input in{sizeof(bis_agent_input),
                         3,
                         dt,
                         p[k].data(),
                         v[k].data(),
                         gp.data(),
                         gv.data(),
                         normals.data()};
      double a[3];
      w.policy->act(in, a);
      w.u.resize(3);
      w.u << a[0], a[1], a[2];
    }
    // Every human's safety against the others and the obstacles.
    if (joint) {
      for (int k = 0; k < n; ++k) {
        Walker& w = walkers[k];
        int m = 0;
        for (int j = 0; j < n; ++j)
          if (j != k) w.targets[m++] = PairTarget{0, p[j], v[j], Vec3::Zero()};
        for (size_t j = 0; j < obstacles.size(); ++j)
          w.targets[m++] = PairTarget{w.obstacle_slots[j], obstacles[j].center,
                                      Vec3::Zero(), Vec3::Zero()};
        w.ball->measure_pairs(w.ball->state(), w.targets.data(), pair_count,
                              w.records.data());
        for (int i = 0; i < pair_count; ++i) w.order[i] = i;
        std::stable_sort(w.order.begin(), w.order.end(), [&](int a, int b) {
          return w.records[a].pair.distance < w.records[b].pair.distance;
        });
        // Struct copies: their pointers still point into the records.
        for (int i = 0; i < pair_count; ++i)
          w.pairs[i] = w.records[w.order[i]].pair;
        w.call.u0 = w.u;
        prepare_call(*w.ball, w.ball->state(), dt, w.pairs.data(),
                     static_cast<uint32_t>(pair_count), &w.call);
        w.safety->compute_control(w.call.input, w.call.output);
        w.u = w.call.u;
      }
    }
    // Record and apply every human's command, in order.
    for (int k = 0; k < n; ++k) {
      Walker& w = walkers[k];
      const VecN u = w.ball->clip_control(w.u);
      auto* rec = w.agent->add_recorded();
      set_vec(rec->mutable_position(), p[k]);
      set_vec(rec->mutable_velocity(), v[k]);
      set_vec(rec->mutable_acceleration(), u.head<3>());
      w.ball->apply(u, rng, o.control_sigma);
    }
  }
  return s;
}

}  // namespace bis::host
