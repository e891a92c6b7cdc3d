#include "sim/episode.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "bis/unified.hpp"
#include "metrics/episode_metrics.h"
#include "sim/agent.h"
#include "sim/control_call.h"
#include "sim/disturbances.h"
#include "sim/world_entity.h"
#include "sim/world_limits.h"

namespace bis::host {
namespace {

using bis::v1::Episode;

void append(google::protobuf::RepeatedField<double>* field, const double* v,
            int n) {
  for (int i = 0; i < n; ++i) field->Add(v[i]);
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  const size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + mid, v.end());
  return v[mid];
}

}  // namespace

// Everything one episode keeps between frames.
struct EpisodeStepper::State {
  State(const EpisodeRequest& req, Episode* episode);
  // One frame is these three, in order (step()).
  void prepare();
  void control();
  void complete();
  void step() {
    prepare();
    control();
    complete();
  }
  void write_trace(const VecN& u_applied, int nearest, int critical);
  void finish();

  const EpisodeRequest& req;
  // The request's options scaled for its scenario (scaled_for).
  const EpisodeOptions opt;
  Episode* episode;
  double dt;
  int frames;
  double sigma_m, sigma_u;
  RandomStream rng;
  SimAgent robot;
  Controller controller;
  bool planar;
  // The humans, then the obstacles (entity k is pair k of the metrics).
  Entities entities;
  int n = 0;
  // Whether the world is more than the paper's one point-like human: then
  // the results carry a record per entity and the traces their columns.
  bool crowd = false;
  int first_human = -1;
  bool counts_human_goals = false;
  EpisodeMetrics metrics;
  bis::v1::Trace* trace = nullptr;
  int nx, nu;
  std::vector<double> controller_us;
  // Per entity: the robot's obstacle slot, what its pairs are measured
  // against (truth and view), the pairs, and last frame's true pair.
  std::vector<int> slot;
  std::vector<PairTarget> true_targets, view_targets;
  std::vector<PairRecord> true_pairs, view_pairs;
  std::vector<double> scored_d, scored_rate;
  std::vector<int> critical_frames;
  // The controller's pairs, nearest first: call_pairs[i] is entity
  // order[i]'s view pair.
  std::vector<int> order;
  std::vector<bis_obstacle_pair> call_pairs;
  ControlCall call;
  // Whether an entity decides (an interactive human), and the robot's body
  // poses it is told.
  bool has_deciders = false;
  std::vector<bis_segment> robot_poses;
  bool have_scored_pairs = false;
  Vec3 ee_p, ee_v;
  int t = 0;
  // The disturbances (Disturbances): the sensing and actuation faults when
  // any is on, and the factor of g in the controller's model.
  std::optional<SensingFaults> sensing;
  std::optional<ActuationFaults> actuation;
  double g_scale = 1.0;
};

namespace {

const bis::v1::Agent& require_robot(const bis::v1::Scenario& s) {
  for (const auto& a : s.agents()) {
    if (a.role() == bis::v1::Agent::ROBOT) return a;
  }
  throw std::invalid_argument("scenario needs one ROBOT agent");
}

// Checks the robot agent and the options before any plugin instance is made
// (the entities check their own agents and obstacles when they are made).
const EpisodeRequest& validated(const EpisodeRequest& req) {
  require_robot(*req.scenario);
  check_options(req.options);
  return req;
}

// Agent.initial_state, checked against the model: its dimension and its
// state limits (the host would clip a state beyond them at once).
VecN scenario_initial_state(const bis::v1::Agent& agent,
                            const SimAgent& robot) {
  const auto format_value = [](double v) {
    std::ostringstream out;
    out.precision(17);
    out << v;
    return out.str();
  };
  const int nx = robot.state_dim();
  if (agent.initial_state_size() != nx)
    throw std::invalid_argument("the ROBOT agent's initial_state has " +
                                std::to_string(agent.initial_state_size()) +
                                " entries; the model '" +
                                std::string(robot.model().plugin().name()) +
                                "' has " + std::to_string(nx) + " states");
  VecN x(nx);
  for (int i = 0; i < nx; ++i) {
    x[i] = agent.initial_state(i);
    if (!(x[i] >= robot.x_min()[i] && x[i] <= robot.x_max()[i]))
      throw std::invalid_argument("the ROBOT agent's initial_state[" +
                                  std::to_string(i) +
                                  "] = " + format_value(x[i]) +
                                  " is outside the model's state limits [" +
                                  format_value(robot.x_min()[i]) + ", " +
                                  format_value(robot.x_max()[i]) + "]");
  }
  return x;
}

MetricOptions metric_options(const EpisodeOptions& opt) {
  MetricOptions mopt;
  mopt.safe_distance = opt.safe_distance;
  mopt.score_distance = opt.score_distance;
  mopt.paper_safety = opt.paper_safety;
  return mopt;
}

}  // namespace

EpisodeStepper::State::State(const EpisodeRequest& r, Episode* e)
    : req(validated(r)),
      opt(scaled_for(*r.scenario, r.options)),
      episode(e),
      dt(r.scenario->frame_period()),
      frames(static_cast<int>(r.scenario->frame_count())),
      sigma_m(r.scenario->noise().measurement_sigma()),
      sigma_u(r.scenario->noise().control_sigma()),
      rng(r.seed),
      robot(*r.robot, r.robot_params, dt),
      controller(*r.controller, r.controller_params),
      planar(robot.planar()),
      metrics(metric_options(opt)),
      nx(robot.state_dim()),
      nu(robot.control_dim()) {
  const bis::v1::Scenario& sc = *req.scenario;
  robot.goals() = GoalTracker(&require_robot(sc).goals(), planar);
  if (require_robot(sc).initial_state_size() > 0)
    robot.set_state(scenario_initial_state(require_robot(sc), robot));
  entities = make_entities({&req, &opt, planar, dt, sigma_m, sigma_u, &rng});
  n = static_cast<int>(entities.size());
  call.length_scale = sc.length_scale() == 0 ? 1.0 : sc.length_scale();
  for (const auto& en : entities)
    has_deciders =
        has_deciders || en->kind() == bis::v1::EntityResult::INTERACTIVE_HUMAN;
  if (n == 0)
    throw std::invalid_argument(
        "scenario needs at least one HUMAN agent or one obstacle");
  if (n > kMaxEntities)
    throw std::invalid_argument("scenario has " + std::to_string(n) +
                                " humans and obstacles; at most " +
                                std::to_string(kMaxEntities) +
                                " (the QP's constraint capacity)");
  for (int k = 0; k < n; ++k) {
    const WorldEntity& en = *entities[k];
    const bool human = en.kind() == bis::v1::EntityResult::REPLAYED_HUMAN ||
                       en.kind() == bis::v1::EntityResult::INTERACTIVE_HUMAN;
    if (human && first_human < 0) first_human = k;
    if (en.kind() == bis::v1::EntityResult::INTERACTIVE_HUMAN)
      counts_human_goals = true;
    // A point-like human is measured by the query the robot is built with,
    // the one-human world's arithmetic exactly.
    const bool point = en.shape().kind == ObstacleShape::Kind::kSphere &&
                       en.shape().radius == 0;
    slot.push_back(point ? 0 : robot.add_obstacle(en.shape()));
  }
  crowd = !(n == 1 && first_human == 0 && slot[0] == 0);
  true_targets.resize(n);
  view_targets.resize(n);
  true_pairs.resize(n);
  view_pairs.resize(n);
  scored_d.assign(n, 0);
  scored_rate.assign(n, 0);
  critical_frames.assign(n, 0);
  call_pairs.resize(n);
  trace = opt.trace ? episode->mutable_trace() : nullptr;
  if (trace) {
    trace->set_frame_count(frames);
    trace->set_state_dim(nx);
    trace->set_control_dim(nu);
    if (crowd) trace->set_entity_count(n);
  }
  controller_us.reserve(frames);
  const Disturbances& dist = opt.disturbances;
  if (dist.view()) {
    std::vector<bool> humans(n);
    for (int k = 0; k < n; ++k)
      humans[k] =
          entities[k]->kind() == bis::v1::EntityResult::REPLAYED_HUMAN ||
          entities[k]->kind() == bis::v1::EntityResult::INTERACTIVE_HUMAN;
    sensing.emplace(dist, req.seed, std::move(humans));
  }
  if (dist.actuation()) actuation.emplace(dist, req.seed, dt, nu);
  g_scale = dist.g_scale();
}

void EpisodeStepper::State::prepare() {
  // 1. Every entity's true state of this frame (and interactive goals).
  for (int k = 0; k < n; ++k) {
    if (entities[k]->begin_frame(t)) metrics.human_goal_reached();
  }

  // 2. The robot: score last frame's pairs (under that frame's number, so
  // that a hit's frame is the trace row of the contact; the 5-frame rule
  // sees only differences of frames), advance its goal, estimate.
  if (have_scored_pairs) {
    for (int k = 0; k < n; ++k)
      metrics.score_pair(t - 1, k, scored_d[k], scored_rate[k]);
    metrics.end_frame();
  }
  robot.end_effector(robot.state(), &ee_p, &ee_v);
  if (robot.goals().advance(ee_p, ee_v, opt.goal_distance, opt.goal_speed))
    metrics.robot_goal_reached();
  // With the true state feeding the controllers (GROUND_TRUTH) no estimate
  // is read, so no filter runs: the robot's noisy measurement is still drawn
  // (u0 is computed from it), the humans' are not needed.
  robot.measure(rng, sigma_m, sigma_u, !opt.ground_truth,
                opt.disturbances.noise_scale());

  // 3. What the robot's side observes of every entity, and the pairs: the
  // true ones (scored) and the observed ones (the controller's).
  for (int k = 0; k < n; ++k) {
    const EntityView view = entities[k]->observe(t);
    const EntityState& truth = entities[k]->truth();
    true_targets[k] = {slot[k], truth.position, truth.velocity, Vec3::Zero()};
    view_targets[k] = {slot[k], view.position, view.velocity,
                       view.acceleration};
  }
  robot.measure_pairs(robot.state(), true_targets.data(), n, true_pairs.data());
  // What the controller is told of the robot itself, and what u0 is
  // computed from.
  const VecN* x_view = opt.ground_truth ? &robot.state() : &robot.estimate();
  const VecN* x_ref =
      opt.ground_truth ? &robot.last_measurement() : &robot.estimate();
  const PairTarget* seen = view_targets.data();
  if (sensing) {
    // Sensing faults (bias, delay, dropout) change all of that at once.
    const ViewFrame& v = sensing->filter(t, *x_view, *x_ref, view_targets);
    x_view = &v.x_view;
    x_ref = &v.x_ref;
    seen = v.targets.data();
  }
  robot.measure_pairs(*x_view, seen, n, view_pairs.data());
  // The controller gets every pair, nearest first (the copies point into
  // view_pairs' buffers, which stay put).
  order_by_distance(view_pairs.data(), n, &order);
  for (int i = 0; i < n; ++i) call_pairs[i] = view_pairs[order[i]].pair;

  // 4. Reference control from the robot's observation of itself, then the
  // safe control.
  call.u0.resize(nu);
  robot.model().reference_control(
      x_ref->data(), robot.goals().position().data(),
      robot.goals().velocity().data(), call.u0.data());
  prepare_call(robot, *x_view, dt, call_pairs.data(), static_cast<uint32_t>(n),
               &call);
  // Model mismatch: the controller's g only (the world and the estimators
  // use the model's own).
  if (g_scale != 1.0) call.g *= g_scale;
}

void EpisodeStepper::State::control() {
  const auto start = std::chrono::steady_clock::now();
  controller.compute_control(call.input, call.output);
  const auto stop = std::chrono::steady_clock::now();
  controller_us.push_back(
      std::chrono::duration<double, std::micro>(stop - start).count());
}

void EpisodeStepper::State::complete() {
  const VecN u_applied = robot.clip_control(call.u);
  const bool infeasible = call.output.solver_status == BIS_SOLVER_INFEASIBLE;
  metrics.add_control(call.output.intervened != 0, (call.u - call.u0).norm(),
                      infeasible);
  const int critical = order[call.output.critical_pair];
  ++critical_frames[critical];

  // 5. Interactive humans decide on the true world.
  if (has_deciders) {
    robot.body_poses(robot.state(), &robot_poses);
    const RobotTruth truth{&robot.state(), &robot.bodies(), &robot_poses,
                           call.length_scale, t};
    for (int k = 0; k < n; ++k)
      entities[k]->decide(entities, true_pairs, truth);
  }

  if (trace) {
    int nearest = 0;
    for (int k = 1; k < n; ++k) {
      if (true_pairs[k].pair.distance < true_pairs[nearest].pair.distance)
        nearest = k;
    }
    write_trace(u_applied, nearest, critical);
  }

  // 6. Apply the controls (plus control noise) for one frame.
  // Actuation faults (delay, lag, extra noise) change what the actuators
  // apply, not what the estimator predicts with.
  robot.apply(u_applied, rng, sigma_u,
              actuation ? &actuation->actuate(u_applied) : nullptr);
  for (int k = 0; k < n; ++k) entities[k]->apply();
  for (int k = 0; k < n; ++k) {
    scored_d[k] = true_pairs[k].pair.distance;
    scored_rate[k] = true_pairs[k].pair.distance_rate;
  }
  have_scored_pairs = true;
  ++t;
}

void EpisodeStepper::State::write_trace(const VecN& u_applied, int nearest,
                                        int critical) {
  append(trace->mutable_robot_state(), robot.state().data(), nx);
  if (first_human >= 0) {
    const EntityState& h = entities[first_human]->truth();
    const double hs[6] = {h.position[0], h.position[1], h.position[2],
                          h.velocity[0], h.velocity[1], h.velocity[2]};
    append(trace->mutable_human_state(), hs, 6);
  }
  append(trace->mutable_u0(), call.u0.data(), nu);
  append(trace->mutable_u(), call.u.data(), nu);
  append(trace->mutable_u_applied(), u_applied.data(), nu);
  const bis_obstacle_pair& near = true_pairs[nearest].pair;
  trace->add_distance(near.distance);
  trace->add_distance_rate(near.distance_rate);
  trace->add_phi(call.output.phi);
  const Decomposition dec = decompose(call.u, call.u0, call.lg, call.output.phi,
                                      call.output.lf_phi, call.output.slack);
  trace->add_alpha(dec.alpha);
  trace->add_beta(dec.beta);
  trace->add_mu(dec.mu);
  trace->add_gamma(dec.gamma);
  trace->add_indicator_a(dec.indicator_a);
  trace->add_indicator_b(dec.indicator_b);
  trace->add_intervened(call.output.intervened != 0);
  append(trace->mutable_robot_point(), near.robot_point, 3);
  append(trace->mutable_obstacle_point(), near.obstacle_point, 3);
  append(trace->mutable_robot_goal(), robot.goals().position().data(), 3);
  append(trace->mutable_end_effector(), ee_p.data(), 3);
  if (!crowd) return;
  for (int k = 0; k < n; ++k) {
    const EntityState& s = entities[k]->truth();
    append(trace->mutable_entity_state(), s.position.data(), 3);
    append(trace->mutable_entity_state(), s.velocity.data(), 3);
    trace->add_entity_distance(true_pairs[k].pair.distance);
    trace->add_entity_distance_rate(true_pairs[k].pair.distance_rate);
  }
  trace->add_nearest_entity(static_cast<uint32_t>(nearest));
  trace->add_critical_entity(static_cast<uint32_t>(critical));
}

void EpisodeStepper::State::finish() {
  metrics.fill(episode->mutable_metrics(), counts_human_goals);
  if (crowd) {
    for (int k = 0; k < n; ++k) {
      const WorldEntity& en = *entities[k];
      bis::v1::EntityResult* out = episode->add_entities();
      out->set_id(en.id());
      out->set_kind(en.kind());
      *out->mutable_shape() = en.shape_proto();
      if (k < metrics.pair_count()) metrics.fill_pair(k, out);
      out->set_critical_frames(critical_frames[k]);
      out->set_goals(en.goals());
    }
  }
  auto* timing = episode->mutable_timing();
  timing->set_controller_median_us(median(controller_us));
  timing->set_controller_max_us(
      controller_us.empty()
          ? 0
          : *std::max_element(controller_us.begin(), controller_us.end()));
  episode->set_status(Episode::OK);
}

EpisodeStepper::EpisodeStepper(const EpisodeRequest& request,
                               bis::v1::Episode* episode)
    : state_(std::make_unique<State>(request, episode)) {}
EpisodeStepper::~EpisodeStepper() = default;
int EpisodeStepper::frame() const { return state_->t; }
int EpisodeStepper::frame_count() const { return state_->frames; }
void EpisodeStepper::step() { state_->step(); }
const bis_control_input& EpisodeStepper::prepare() {
  state_->prepare();
  return state_->call.input;
}
void EpisodeStepper::apply(const double* u) {
  State& s = *state_;
  // As a pass-through controller reports: no energy, the nearest pair.
  for (int i = 0; i < s.nu; ++i) s.call.u[i] = u[i];
  bis_control_output& out = s.call.output;
  out.intervened = (s.call.u.array() != s.call.u0.array()).any() ? 1 : 0;
  s.complete();
}
void EpisodeStepper::metrics_so_far(bis::v1::Metrics* out) const {
  state_->metrics.fill(out, state_->counts_human_goals);
}
void EpisodeStepper::finish() { state_->finish(); }
EpisodeStepper::ControlView EpisodeStepper::last_control() const {
  return {&state_->call.input, &state_->call.output, &state_->order};
}

namespace {

void run(const EpisodeRequest& req, Episode* episode) {
  EpisodeStepper stepper(req, episode);
  while (!stepper.done()) stepper.step();
  stepper.finish();
}

}  // namespace

Episode run_episode(const EpisodeRequest& request) {
  Episode episode;
  episode.set_scenario(request.scenario->name());
  episode.set_seed(request.seed);
  const auto start = std::chrono::steady_clock::now();
  try {
    run(request, &episode);
  } catch (const std::exception& e) {
    // A fault costs this episode only: keep the status and the reason, drop
    // partial metrics and traces.
    episode.clear_metrics();
    episode.clear_trace();
    episode.clear_entities();
    episode.set_status(Episode::FAILED);
    episode.set_reason(e.what());
  }
  episode.mutable_timing()->set_episode_seconds(
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
          .count());
  return episode;
}

}  // namespace bis::host
