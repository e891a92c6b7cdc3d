#include "scenario/generator.h"

#include <cmath>
#include <cstdio>

#include "loader/instances.h"
#include "sim/agent.h"
#include "sim/random_stream.h"

namespace bis::host {
namespace {

void set_vec(bis::v1::Vec3* out, const Vec3& v) {
  out->set_x(v[0]);
  out->set_y(v[1]);
  out->set_z(v[2]);
}

void add_goals(bis::v1::Agent* agent, const GeneratorOptions& o,
               RandomStream& rng) {
  for (uint32_t i = 0; i < o.goals_per_agent; ++i) {
    auto* g = agent->add_goals();
    const double x = rng.uniform(-o.xy_range, o.xy_range);
    const double y = rng.uniform(-o.xy_range, o.xy_range);
    const double z = rng.uniform(o.z_min, o.z_max);
    set_vec(g->mutable_position(), Vec3(x, y, z));
    set_vec(g->mutable_velocity(), Vec3::Zero());
  }
}

}  // namespace

bis::v1::Scenario generate_scenario(const PluginRegistry& registry,
                                    const GeneratorOptions& o, uint32_t index) {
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

  RandomStream rng(s.seed());
  auto* robot = s.add_agents();
  robot->set_id("robot");
  robot->set_role(bis::v1::Agent::ROBOT);
  add_goals(robot, o, rng);
  auto* human = s.add_agents();
  human->set_id("human");
  human->set_role(bis::v1::Agent::HUMAN);
  add_goals(human, o, rng);
  const Vec3 start(5, 5, 0);
  set_vec(human->mutable_initial()->mutable_position(), start);
  set_vec(human->mutable_initial()->mutable_velocity(), Vec3::Zero());

  // The human moves as a ball agent driven by its policy.
  const Plugin& model = registry.get(o.human_model, BIS_KIND_ROBOT);
  const Plugin& policy_plugin = registry.get(o.human_policy, BIS_KIND_AGENT);
  SimAgent ball(model, ParamSet(), dt);
  AgentPolicy policy(policy_plugin, ParamSet());
  if (ball.state_dim() != 6 || ball.control_dim() != 3)
    throw std::invalid_argument("human model '" + o.human_model +
                                "' is not a 3D ball (6 states, 3 controls)");
  VecN x(6);
  x << start, Vec3::Zero();
  ball.set_state(x);
  ball.goals() = GoalTracker(&human->goals(), false);
  for (uint32_t t = 0; t < frames; ++t) {
    const Vec3 p = ball.state().head<3>(), v = ball.state().tail<3>();
    ball.goals().advance(p, v, 0.3, 0.5);
    const Vec3 gp = ball.goals().position(), gv = ball.goals().velocity();
    Vec3 normals;
    for (int i = 0; i < 3; ++i) normals[i] = rng.normal(1.0);
    bis_agent_input in{sizeof(bis_agent_input),
                       3,
                       dt,
                       p.data(),
                       v.data(),
                       gp.data(),
                       gv.data(),
                       normals.data()};
    double a[3];
    policy.act(in, a);
    VecN u(3);
    u << a[0], a[1], a[2];
    u = ball.clip_control(u);
    auto* rec = human->add_recorded();
    set_vec(rec->mutable_position(), p);
    set_vec(rec->mutable_velocity(), v);
    set_vec(rec->mutable_acceleration(), u.head<3>());
    ball.apply(u, rng, o.control_sigma);
  }
  return s;
}

}  // namespace bis::host
