// Worlds with several humans and obstacles, stepped frame by frame: the
// controller reacts to the pair that matters, obstacles are avoided, every
// pair is scored on its own, interactive humans avoid each other, and the
// unified framework's Theorem 1 holds per enforced constraint on every frame
// of every method.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <string>
#include <vector>

#include "bis/energy.hpp"
#include "bis/unified.hpp"
#include "loader/plugin_registry.h"
#include "run/execute.h"
#include "scenario/generator.h"
#include "sim/episode.h"
#include "sim/random_stream.h"
#include "support/dense_reference.hpp"

namespace bis::host {
namespace {

using bis::v1::Episode;
using bis::v1::Scenario;

void set(bis::v1::Vec3* out, double x, double y, double z) {
  out->set_x(x);
  out->set_y(y);
  out->set_z(z);
}

// A world of `seconds` at 20 fps whose robot drives from ball3d's start
// (-5, -5, 0) to (5, -5, 0) and back.
Scenario world(double seconds) {
  Scenario s;
  s.set_name("crowd_test");
  s.set_frame_period(0.05);
  s.set_frame_count(static_cast<uint32_t>(std::lround(seconds * 20)));
  s.set_seed(11);
  s.mutable_noise()->set_measurement_sigma(0.02);
  s.mutable_noise()->set_control_sigma(0.02);
  auto* robot = s.add_agents();
  robot->set_id("robot");
  robot->set_role(bis::v1::Agent::ROBOT);
  set(robot->add_goals()->mutable_position(), 5, -5, 0);
  set(robot->add_goals()->mutable_position(), -5, -5, 0);
  return s;
}

// A replayed human moving from p0 with constant velocity v.
void add_human(Scenario* s, const std::string& id, Eigen::Vector3d p0,
               Eigen::Vector3d v) {
  auto* h = s->add_agents();
  h->set_id(id);
  h->set_role(bis::v1::Agent::HUMAN);
  set(h->add_goals()->mutable_position(), p0.x(), p0.y(), p0.z());
  set(h->mutable_initial()->mutable_position(), p0.x(), p0.y(), p0.z());
  set(h->mutable_initial()->mutable_velocity(), v.x(), v.y(), v.z());
  for (uint32_t t = 0; t < s->frame_count(); ++t) {
    const Eigen::Vector3d p = p0 + t * s->frame_period() * v;
    auto* r = h->add_recorded();
    set(r->mutable_position(), p.x(), p.y(), p.z());
    set(r->mutable_velocity(), v.x(), v.y(), v.z());
  }
}

// An interactive human from p0 to goal.
void add_interactive(Scenario* s, const std::string& id, Eigen::Vector3d p0,
                     Eigen::Vector3d goal) {
  auto* h = s->add_agents();
  h->set_id(id);
  h->set_role(bis::v1::Agent::HUMAN);
  h->set_behaviour(bis::v1::Agent::INTERACTIVE);
  set(h->add_goals()->mutable_position(), goal.x(), goal.y(), goal.z());
  set(h->add_goals()->mutable_position(), p0.x(), p0.y(), p0.z());
  set(h->mutable_initial()->mutable_position(), p0.x(), p0.y(), p0.z());
}

void add_pillar(Scenario* s, const std::string& id, double x, double y) {
  auto* o = s->add_obstacles();
  o->set_id(id);
  auto* c = o->mutable_shape()->mutable_capsule();
  c->set_radius(0.3);
  set(c->mutable_half_axis(), 0, 0, 2);
  set(o->mutable_position(), x, y, 0);
}

void add_box(Scenario* s, const std::string& id, double x, double y,
             double yaw) {
  auto* o = s->add_obstacles();
  o->set_id(id);
  auto* b = o->mutable_shape()->mutable_box();
  set(b->mutable_half_extents(), 0.5, 0.3, 1.0);
  b->set_yaw(yaw);
  set(o->mutable_position(), x, y, 0);
}

ParamSet params(std::initializer_list<ParamSet::Entry> entries) {
  ParamSet p;
  for (const auto& e : entries) p.add(e);
  return p;
}

class Crowds : public ::testing::Test {
 protected:
  void SetUp() override {
    registry_.load_directory(std::string(BIS_BUILD_DIR) + "/lib/bis/plugins");
  }
  EpisodeRequest request(const Scenario& s, const std::string& robot,
                         const std::string& controller,
                         ParamSet controller_params = {}) {
    EpisodeRequest r;
    r.scenario = &s;
    r.robot = &registry_.get(robot, BIS_KIND_ROBOT);
    r.controller = &registry_.get(controller, BIS_KIND_CONTROLLER);
    r.controller_params = std::move(controller_params);
    r.human = default_human(registry_);
    r.options.trace = true;
    r.seed = 5;
    return r;
  }
  PluginRegistry registry_;
};

// Human 0 stays 15 m away; human 1 walks across the robot's path. The
// controller's interventions are all about human 1 (critical, pushed away
// from), and only SSA, not the uncontrolled robot, keeps clear of it.
TEST_F(Crowds, ControllerReactsToTheSecondHumanWhenOnlyItComesClose) {
  Scenario s = world(15);
  add_human(&s, "far", {-5, 10, 0}, {0, 0, 0});
  add_human(&s, "crossing", {0, -9, 0}, {0, 0.5, 0});
  const EpisodeRequest req = request(s, "ball3d", "ssa");
  Episode e;
  EpisodeStepper stepper(req, &e);
  int intervened = 0;
  while (!stepper.done()) {
    stepper.step();
    const auto c = stepper.last_control();
    ASSERT_EQ(c.input->pair_count, 2u);
    // Nearest first.
    EXPECT_LE(c.input->pairs[0].distance, c.input->pairs[1].distance);
    if (!c.output->intervened) continue;
    ++intervened;
    const int critical = (*c.order)[c.output->critical_pair];
    EXPECT_EQ(critical, 1) << "frame " << stepper.frame();
    // The correction points away from the crossing human.
    const bis_obstacle_pair& p = c.input->pairs[c.output->critical_pair];
    Eigen::Vector3d away =
        Eigen::Vector3d(p.robot_point) - Eigen::Vector3d(p.obstacle_point);
    Eigen::Vector3d du(3);
    for (int i = 0; i < 3; ++i) du[i] = c.output->u[i] - c.input->u0[i];
    EXPECT_GT(du.dot(away), 0) << "frame " << stepper.frame();
  }
  stepper.finish();
  EXPECT_GT(intervened, 10);
  ASSERT_EQ(e.entities_size(), 2);
  EXPECT_EQ(e.entities(0).id(), "far");
  EXPECT_EQ(e.entities(0).critical_frames(), 0);
  EXPECT_GT(e.entities(1).critical_frames(), 0);
  EXPECT_EQ(e.entities(1).collisions(), 0);
  EXPECT_GT(e.entities(0).nearest_distance(), 10);

  const Episode none = run_episode(request(s, "ball3d", "none"));
  ASSERT_EQ(none.status(), Episode::OK) << none.reason();
  EXPECT_GE(none.entities(1).collisions(), 1);
  EXPECT_EQ(none.entities(0).collisions(), 0);
}

// A pillar and a box in the robot's path: SSA passes both without a
// collision (and gets past them to its goal); without a controller the
// robot drives into them.
TEST_F(Crowds, ObstaclesInThePathAreAvoidedBySsa) {
  for (const bool box : {false, true}) {
    Scenario s = world(20);
    if (box) {
      add_box(&s, "box", 0, -4.8, 0.3);
    } else {
      add_pillar(&s, "pillar", 0, -4.8);
    }
    const Episode ssa = run_episode(request(s, "ball3d", "ssa"));
    ASSERT_EQ(ssa.status(), Episode::OK) << ssa.reason();
    EXPECT_EQ(ssa.metrics().collisions(), 0) << (box ? "box" : "pillar");
    EXPECT_GE(ssa.metrics().robot_goals(), 1) << (box ? "box" : "pillar");
    ASSERT_EQ(ssa.entities_size(), 1);
    EXPECT_EQ(ssa.entities(0).kind(), bis::v1::EntityResult::STATIC_OBSTACLE);
    EXPECT_GT(ssa.entities(0).nearest_distance(), 1.0);

    const Episode none = run_episode(request(s, "ball3d", "none"));
    EXPECT_GE(none.metrics().collisions(), 1) << (box ? "box" : "pillar");
  }
}

// Every pair is scored on its own: the human who walks into the robot
// carries the hit, the other none, and the totals are the sums.
TEST_F(Crowds, AHitLandsInTheHitHumansRecord) {
  Scenario s = world(10);
  add_human(&s, "bystander", {5, 5, 0}, {0, 0, 0});
  add_human(&s, "walker", {0, -3.5, 0}, {0, -0.3, 0});
  const Episode e = run_episode(request(s, "ball3d", "none"));
  ASSERT_EQ(e.status(), Episode::OK) << e.reason();
  ASSERT_EQ(e.entities_size(), 2);
  EXPECT_EQ(e.entities(0).hit_frames_size(), 0);
  ASSERT_GE(e.entities(1).hit_frames_size(), 1);
  EXPECT_EQ(e.entities(1).collisions(), e.entities(1).hit_frames_size());
  EXPECT_EQ(e.metrics().collisions(),
            e.entities(0).collisions() + e.entities(1).collisions());
  EXPECT_EQ(e.metrics().nearest_distance(),
            std::min(e.entities(0).nearest_distance(),
                     e.entities(1).nearest_distance()));
  // The hit frame is the trace row of the contact: the walker's true
  // distance is < 1 m there and was not in the frame before.
  const auto& t = e.trace();
  ASSERT_EQ(t.entity_count(), 2u);
  const uint32_t hit = e.entities(1).hit_frames(0);
  ASSERT_GT(hit, 0u);
  EXPECT_LT(t.entity_distance(2 * hit + 1), 1.0);
  EXPECT_GE(t.entity_distance(2 * (hit - 1) + 1), 1.0);
  for (uint32_t f = 0; f < t.frame_count(); ++f) {
    const uint32_t nearest = t.nearest_entity(f);
    EXPECT_EQ(t.distance(f), t.entity_distance(2 * f + nearest));
  }
}

// A scripted obstacle is where its path says, frame by frame.
TEST_F(Crowds, ScriptedObstaclesFollowTheirPath) {
  Scenario s = world(4);
  auto* o = s.add_obstacles();
  o->set_id("cart");
  o->mutable_shape()->mutable_sphere()->set_radius(0.4);
  auto* path = o->mutable_path();
  path->set_cyclic(true);
  for (auto [time, x] : {std::pair{0.0, 0.0}, {1.0, 2.0}, {2.0, 0.0}}) {
    auto* w = path->add_waypoints();
    w->set_time(time);
    set(w->mutable_position(), x, 1, 0);
  }
  const Episode e = run_episode(request(s, "ball3d", "ssa"));
  ASSERT_EQ(e.status(), Episode::OK) << e.reason();
  EXPECT_EQ(e.entities(0).kind(), bis::v1::EntityResult::SCRIPTED_OBSTACLE);
  const auto& t = e.trace();
  for (uint32_t f = 0; f < t.frame_count(); ++f) {
    const double time = std::fmod(f * 0.05, 2.0);
    const double x = time < 1 ? 2 * time : 2 * (2 - time);
    EXPECT_NEAR(t.entity_state(6 * f), x, 1e-12) << f;
    EXPECT_EQ(t.entity_state(6 * f + 1), 1.0);
    EXPECT_EQ(t.entity_state(6 * f + 3), time < 1 ? 2.0 : -2.0) << f;
  }
}

// Two interactive humans walking head-on at each other past a pillar keep
// their distance (each runs its own SSA against the other, the robot and
// the obstacle); with the uncontrolled human they would pass through.
TEST_F(Crowds, InteractiveHumansAvoidEachOtherAndObstacles) {
  Scenario s = world(12);
  add_interactive(&s, "a", {-3, 2, 0}, {3, 2, 0});
  add_interactive(&s, "b", {3, 2.1, 0}, {-3, 2.1, 0});
  add_pillar(&s, "pillar", 0, 3.2);
  auto min_distances = [&](const std::string& human_controller) {
    EpisodeRequest req = request(s, "ball3d", "ssa");
    req.human.controller =
        &registry_.get(human_controller, BIS_KIND_CONTROLLER);
    const Episode e = run_episode(req);
    EXPECT_EQ(e.status(), Episode::OK) << e.reason();
    const auto& t = e.trace();
    double between = 1e9, to_pillar = 1e9;
    for (uint32_t f = 0; f < t.frame_count(); ++f) {
      const Eigen::Vector3d a(t.entity_state().data() + 18 * f);
      const Eigen::Vector3d b(t.entity_state().data() + 18 * f + 6);
      between = std::min(between, (a - b).norm());
      for (const auto& p : {a, b})
        to_pillar = std::min(to_pillar, std::hypot(p.x(), p.y() - 3.2) - 0.3);
    }
    EXPECT_GE(e.entities(0).goals() + e.entities(1).goals(), 1);
    EXPECT_EQ(e.metrics().human_goals(),
              e.entities(0).goals() + e.entities(1).goals());
    return std::pair{between, to_pillar};
  };
  const auto [between, to_pillar] = min_distances("ssa");
  EXPECT_GT(between, 0.8);
  EXPECT_GT(to_pillar, 0.6);
  const auto [between_none, to_pillar_none] = min_distances("none");
  EXPECT_LT(between_none, 0.5);
}

// What each method enforces, for recomputing its constraints independently
// of the plugin: the energy, its gains, the slack rule and the gate.
struct Method {
  const char* name;
  ParamSet params;
  EnergyKind energy = EnergyKind::kSafetyIndex;
  double d_min = 2, gain = 1;
  bool projection = true;
  bool constant_slack = false;
  double eta = 0, gamma = 0;
  bool gate = true;
  double c = 0;  // pfm c1, sma c2
};

std::vector<Method> methods() {
  std::vector<Method> m;
  m.push_back({"ssa", params({{"d_min", 2, ""}, {"k", 1, ""}, {"eta", 1, ""}}),
               EnergyKind::kSafetyIndex, 2, 1, true, true, 1, 0, true});
  m.push_back({"bfm",
               params({{"energy", 0, "zeroing_barrier"},
                       {"d_min", 3, ""},
                       {"t", 0.5, ""},
                       {"gamma", 1, ""}}),
               EnergyKind::kZeroingBarrier, 3, 0.5, true, false, 0, 1, false});
  m.push_back({"sss",
               params({{"d_min", 2, ""}, {"k", 1, ""}, {"gamma", 5, ""}}),
               EnergyKind::kSafetyIndex, 2, 1, true, false, 0, 5, true});
  m.push_back({"unified",
               params({{"energy", 1, "zeroing_barrier"},
                       {"d_min", 2.5, ""},
                       {"t", 0.5, ""},
                       {"slack", 0, "constant"},
                       {"eta", 2, ""},
                       {"gate", 0, ""}}),
               EnergyKind::kZeroingBarrier, 2.5, 0.5, true, true, 2, 0, false});
  m.push_back({"pfm", params({{"d_min", 2, ""}, {"k", 1, ""}, {"c1", 3, ""}}),
               EnergyKind::kSafetyIndex, 2, 1, false});
  m.back().c = 3;
  m.push_back({"sma", params({{"d_min", 2, ""}, {"k", 2, ""}, {"c2", 10, ""}}),
               EnergyKind::kSafetyIndex, 2, 2, false});
  m.back().c = 10;
  return m;
}

struct TheoremCounts {
  int frames = 0, binding_two_or_more = 0, binding_one = 0, infeasible = 0;
};

// Theorem 1 on one frame, per constraint. Projection methods: every
// enforced constraint holds (alpha_i <= gamma_i, equality where binding),
// and u0 - u is a nonnegative combination of the binding L_g phi_i (the
// projection's KKT conditions, lambda from a least-squares fit); with at
// most one binding constraint, the full closed form for that pair (beta =
// 0, alpha = the method's alpha). Correction methods: u - u0 is the sum of
// the per-pair corrections over the pairs with phi_i >= 0.
void check_frame(const Method& m, const bis_control_input& raw,
                 const bis_control_output& out, TheoremCounts* counts,
                 const std::string& where) {
  const ControlInput in(raw);
  const int nu = in.control_dim();
  const Eigen::Map<const Eigen::VectorXd> u(out.u, nu);
  const Eigen::VectorXd u0 = in.u0;
  const double scale = 1 + u0.norm();
  ++counts->frames;
  if (!m.projection) {
    Eigen::VectorXd expected = u0;
    for (int i = 0; i < in.pair_count(); ++i) {
      const EnergyTerms e = safety_index(in, i, m.d_min, m.gain);
      if (e.value < 0) continue;
      if (std::string(m.name) == "pfm") {
        expected +=
            m.c * in.g.transpose() * in.jacobian(i).transpose() * (-e.grad_c);
      } else {
        expected -= m.c * e.lg;
      }
    }
    EXPECT_LE((u - expected).norm(), 1e-10 * (scale + expected.norm()))
        << where;
    return;
  }
  if (out.solver_status == BIS_SOLVER_INFEASIBLE) {
    ++counts->infeasible;
    return;
  }
  std::vector<Eigen::VectorXd> binding;
  std::vector<Decomposition> binding_dec;
  for (int i = 0; i < in.pair_count(); ++i) {
    const EnergyTerms e = energy(m.energy, in, i, m.d_min, m.gain);
    if (m.gate && e.value < 0) continue;
    const double xi = m.constant_slack ? -m.eta : -m.gamma * e.value;
    const Decomposition d = decompose(u, u0, e.lg, e.value, e.lf, xi);
    const double tol =
        1e-9 * std::max({1.0, std::abs(d.gamma), std::abs(d.mu)});
    EXPECT_LE(d.alpha, d.gamma + tol) << where << " pair " << i;
    if (d.alpha >= d.gamma - tol) {
      binding.push_back(e.lg);
      binding_dec.push_back(d);
    }
  }
  const Eigen::VectorXd correction = u0 - u;
  if (binding.empty()) {
    EXPECT_LE(correction.norm(), 1e-12 * scale) << where;
    return;
  }
  Eigen::MatrixXd a(nu, binding.size());
  for (size_t j = 0; j < binding.size(); ++j) a.col(j) = binding[j];
  const Eigen::VectorXd lambda = bis::testing::least_squares(a, correction);
  EXPECT_LE((a * lambda - correction).norm(), 1e-8 * scale) << where;
  if (binding.size() <= static_cast<size_t>(nu)) {
    for (int j = 0; j < lambda.size(); ++j)
      EXPECT_GE(lambda[j], -1e-8 * scale) << where << " lambda " << j;
  }
  if (binding.size() == 1) {
    ++counts->binding_one;
    const Decomposition& d = binding_dec[0];
    EXPECT_LE(d.beta, 1e-9 * scale) << where;
    const double expected = m.gate ? ssa_alpha(d) : bfm_alpha(d);
    EXPECT_NEAR(d.alpha, expected,
                1e-9 * std::max({1.0, std::abs(d.gamma), std::abs(d.mu)}))
        << where;
  } else {
    ++counts->binding_two_or_more;
  }
}

// Generated crowds (three replayed humans, a pillar and a box) on the ball
// and the arm, every method, every frame.
TEST_F(Crowds, TheoremOneHoldsPerConstraintOnEveryFrameOfEveryMethod) {
  GeneratorOptions g;
  g.count = 2;
  g.seconds = 12;
  g.humans = 3;
  g.obstacles = 2;
  g.seed = 3;
  std::vector<Scenario> scenarios;
  for (uint32_t i = 0; i < g.count; ++i)
    scenarios.push_back(generate_scenario(registry_, g, i));
  for (const char* robot : {"ball3d", "arm4dof", "scara"}) {
    for (const Method& m : methods()) {
      TheoremCounts counts;
      for (const Scenario& s : scenarios) {
        EpisodeRequest req = request(s, robot, m.name, m.params);
        req.options.trace = false;
        Episode e;
        EpisodeStepper stepper(req, &e);
        while (!stepper.done()) {
          stepper.step();
          const auto c = stepper.last_control();
          ASSERT_EQ(c.input->pair_count, 5u);
          for (uint32_t i = 1; i < c.input->pair_count; ++i)
            ASSERT_LE(c.input->pairs[i - 1].distance,
                      c.input->pairs[i].distance);
          check_frame(m, *c.input, *c.output, &counts,
                      std::string(robot) + " " + m.name + " " + s.name() +
                          " frame " + std::to_string(stepper.frame() - 1));
        }
        stepper.finish();
      }
      EXPECT_EQ(counts.frames, 2 * 240);
      if (m.projection && std::string(robot) != "scara")
        EXPECT_GT(counts.binding_one, 0) << robot << " " << m.name;
      std::printf(
          "%s %s: %d frames, %d with one binding constraint, %d with "
          "several, %d infeasible\n",
          robot, m.name, counts.frames, counts.binding_one,
          counts.binding_two_or_more, counts.infeasible);
    }
  }
}

// The one-human world writes no entity records and no entity columns.
TEST_F(Crowds, TheOneHumanWorldHasNoEntityBlocks) {
  Scenario s = world(3);
  add_human(&s, "human", {0, 0, 0}, {0.1, 0, 0});
  const Episode e = run_episode(request(s, "ball3d", "ssa"));
  ASSERT_EQ(e.status(), Episode::OK) << e.reason();
  EXPECT_EQ(e.entities_size(), 0);
  EXPECT_EQ(e.trace().entity_count(), 0u);
  EXPECT_EQ(e.trace().entity_state_size(), 0);
  EXPECT_EQ(e.trace().critical_entity_size(), 0);
  EXPECT_EQ(e.trace().human_state_size(), 6 * 60);
  // A radius makes it a crowd of one: the records appear.
  s.mutable_agents(1)->set_radius(0.3);
  const Episode r = run_episode(request(s, "ball3d", "ssa"));
  ASSERT_EQ(r.entities_size(), 1);
  EXPECT_EQ(r.entities(0).shape().sphere().radius(), 0.3);
  // The surface is 0.3 m nearer than the centre.
  EXPECT_NEAR(r.trace().entity_distance(0), e.trace().distance(0) - 0.3, 1e-9);
}

// Eight humans, each with its own Kalman filter and stream: the same
// content with one thread and with two.
TEST_F(Crowds, EightHumansAreDeterministicAcrossThreads) {
  GeneratorOptions g;
  g.count = 3;
  g.seconds = 5;
  g.humans = 8;
  std::vector<LoadedScenario> loaded;
  for (uint32_t i = 0; i < g.count; ++i) {
    LoadedScenario ls;
    ls.scenario = generate_scenario(registry_, g, i);
    ls.path = ls.scenario.name();
    loaded.push_back(ls);
  }
  RunPlan plan;
  for (const char* c : {"ssa", "pfm"}) {
    ConfigSpec spec;
    spec.robot = &registry_.get("ball3d", BIS_KIND_ROBOT);
    spec.controller = &registry_.get(c, BIS_KIND_CONTROLLER);
    plan.configs.push_back(spec);
  }
  plan.scenarios = loaded;
  plan.options.trace = true;
  auto content = [&](int jobs) {
    bis::v1::ResultFile r = execute(plan, jobs, nullptr);
    for (auto& e : *r.mutable_episodes()) {
      EXPECT_EQ(e.status(), Episode::OK) << e.reason();
      EXPECT_EQ(e.entities_size(), 8);
      e.clear_timing();
    }
    r.clear_provenance();
    std::string bytes;
    r.SerializeToString(&bytes);
    return bytes;
  };
  EXPECT_EQ(content(1), content(2));
}

}  // namespace
}  // namespace bis::host
