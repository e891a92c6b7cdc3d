#include "sim/episode.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <optional>
#include <vector>

#include "bis/unified.hpp"
#include "metrics/episode_metrics.h"
#include "sim/agent.h"

namespace bis::host {
namespace {

using bis::v1::Episode;

const bis::v1::Agent* find_agent(const bis::v1::Scenario& s,
                                 bis::v1::Agent::Role role) {
  for (const auto& a : s.agents()) {
    if (a.role() == role) return &a;
  }
  return nullptr;
}

Vec3 to_vec(const bis::v1::Vec3& v, bool planar) {
  return Vec3(v.x(), v.y(), planar ? 0.0 : v.z());
}

// The passive human: its recorded motion and the estimate the robot keeps of
// it (a Kalman filter on (p, v) with the double-integrator model, predicting
// with the acceleration the human commanded, as each BIS agent does).
class ReplayedHuman {
 public:
  ReplayedHuman(const bis::v1::Agent& agent, bool planar, double dt)
      : agent_(agent), planar_(planar), dt_(dt) {
    MatN f = MatN::Zero(6, 6);
    f.block(0, 3, 3, 3).setIdentity();
    MatN g = MatN::Zero(6, 3);
    g.block(3, 0, 3, 3).setIdentity();
    discretize(f, g, dt, &a_, &b_);
  }
  void set_frame(int t) {
    const auto& s = agent_.recorded(t);
    position_ = to_vec(s.position(), planar_);
    velocity_ = to_vec(s.velocity(), planar_);
    command_next_ = to_vec(s.acceleration(), planar_);
  }
  void measure(RandomStream& rng, double sigma_m, double sigma_u) {
    VecN z(6);
    for (int i = 0; i < 3; ++i) {
      z[i] = position_[i] + rng.normal(sigma_m);
      z[3 + i] = velocity_[i] + rng.normal(sigma_m);
    }
    if (planar_) z[2] = z[5] = 0.0;
    if (!ready_) {
      filter_.reset(z, sigma_m, sigma_u, 0);
      ready_ = true;
    } else {
      // Fixed sizes: the human's model is always (p, v) in 3-D.
      const Eigen::Map<const Eigen::Matrix<double, 6, 6>> a(a_.data());
      const Eigen::Map<const Eigen::Matrix<double, 6, 3>> b(b_.data());
      const Eigen::Map<const Eigen::Matrix<double, 6, 1>> x(
          filter_.mean().data());
      const Eigen::Matrix<double, 6, 1> predicted = a * x + b * command_;
      filter_.predict(predicted, a_, b_);
      filter_.update(z);
    }
    command_ = command_next_;
  }
  const Vec3& position() const { return position_; }
  const Vec3& velocity() const { return velocity_; }
  Vec3 estimated_position() const { return filter_.mean().head<3>(); }
  Vec3 estimated_velocity() const { return filter_.mean().segment<3>(3); }

 private:
  const bis::v1::Agent& agent_;
  bool planar_;
  double dt_;
  MatN a_, b_;
  KalmanFilter filter_;
  bool ready_ = false;
  Vec3 position_ = Vec3::Zero(), velocity_ = Vec3::Zero();
  Vec3 command_ = Vec3::Zero(), command_next_ = Vec3::Zero();
};

// Everything the controller call needs, kept alive for the call.
struct ControlCall {
  VecN u0, f, u, lg;
  MatN g;
  bis_control_input input{};
  bis_control_output output{};
};

void prepare_call(SimAgent& agent, const VecN& x_view, double dt,
                  const PairRecord& pair, ControlCall* call) {
  agent.dynamics(x_view, &call->f, &call->g);
  const int nu = agent.control_dim();
  call->u.resize(nu);
  call->lg.resize(nu);
  bis_control_input& in = call->input;
  in.struct_size = sizeof(bis_control_input);
  in.state_dim = static_cast<uint32_t>(agent.state_dim());
  in.control_dim = static_cast<uint32_t>(nu);
  in.dt = dt;
  in.x = x_view.data();
  in.u0 = call->u0.data();
  in.f = call->f.data();
  in.g = call->g.data();
  in.u_min = agent.u_min().data();
  in.u_max = agent.u_max().data();
  in.pair_count = 1;
  in.pairs = &pair.pair;
  bis_control_output& out = call->output;
  out = bis_control_output{};
  out.struct_size = sizeof(bis_control_output);
  out.u = call->u.data();
  out.lg_phi = call->lg.data();
}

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
  void step();
  void finish();

  const EpisodeRequest& req;
  const EpisodeOptions& opt;
  Episode* episode;
  double dt;
  int frames;
  double sigma_m, sigma_u;
  RandomStream rng;
  SimAgent robot;
  Controller controller;
  bool planar;
  // The human: replayed (passive) or a ball agent of its own (interactive).
  std::optional<ReplayedHuman> replay;
  std::unique_ptr<SimAgent> human;
  std::unique_ptr<Controller> human_safety;
  std::unique_ptr<AgentPolicy> human_policy;
  EpisodeMetrics metrics;
  bis::v1::Trace* trace = nullptr;
  int nx, nu;
  std::vector<double> controller_us;
  PairRecord true_pair, view_pair, human_pair;
  ControlCall call, human_call;
  bool have_scored_pair = false;
  double scored_d = 0, scored_rate = 0;
  Vec3 human_prev_position = Vec3::Zero();
  Vec3 ee_p, ee_v, hp, hv;
  int t = 0;
};

namespace {

const bis::v1::Agent& require_agent(const bis::v1::Scenario& s,
                                    bis::v1::Agent::Role role) {
  const bis::v1::Agent* a = find_agent(s, role);
  if (a == nullptr)
    throw std::invalid_argument("scenario needs one ROBOT and one HUMAN agent");
  return *a;
}

// Checks the scenario before any plugin instance is made.
const EpisodeRequest& validated(const EpisodeRequest& req) {
  const bis::v1::Scenario& sc = *req.scenario;
  require_agent(sc, bis::v1::Agent::ROBOT);
  const bis::v1::Agent& human = require_agent(sc, bis::v1::Agent::HUMAN);
  if (!req.options.interactive &&
      human.recorded_size() < static_cast<int>(sc.frame_count()))
    throw std::invalid_argument(
        "the human's recording is shorter than the "
        "frame count");
  return req;
}

MetricOptions metric_options(const EpisodeOptions& opt) {
  MetricOptions mopt;
  mopt.paper_safety = opt.paper_safety;
  return mopt;
}

}  // namespace

EpisodeStepper::State::State(const EpisodeRequest& r, Episode* e)
    : req(validated(r)),
      opt(r.options),
      episode(e),
      dt(r.scenario->frame_period()),
      frames(static_cast<int>(r.scenario->frame_count())),
      sigma_m(r.scenario->noise().measurement_sigma()),
      sigma_u(r.scenario->noise().control_sigma()),
      rng(r.seed),
      robot(*r.robot, r.robot_params, dt),
      controller(*r.controller, r.controller_params),
      planar(robot.planar()),
      metrics(metric_options(r.options)),
      nx(robot.state_dim()),
      nu(robot.control_dim()) {
  const bis::v1::Scenario& sc = *req.scenario;
  const bis::v1::Agent& robot_agent = require_agent(sc, bis::v1::Agent::ROBOT);
  const bis::v1::Agent& human_agent = require_agent(sc, bis::v1::Agent::HUMAN);
  robot.goals() = GoalTracker(&robot_agent.goals(), planar);
  if (opt.interactive) {
    const Plugin* model =
        planar ? req.human.planar_model : req.human.spatial_model;
    if (model == nullptr || !req.human.policy || !req.human.controller)
      throw std::invalid_argument("interactive mode needs a human agent");
    human = std::make_unique<SimAgent>(*model, ParamSet(), dt);
    human_safety = std::make_unique<Controller>(*req.human.controller,
                                                req.human.controller_params);
    human_policy = std::make_unique<AgentPolicy>(*req.human.policy,
                                                 req.human.policy_params);
    VecN hx = VecN::Zero(human->state_dim());
    const int half = human->state_dim() / 2;
    const Vec3 p0 = to_vec(human_agent.initial().position(), planar);
    const Vec3 v0 = to_vec(human_agent.initial().velocity(), planar);
    for (int i = 0; i < half; ++i) {
      hx[i] = p0[i];
      hx[half + i] = v0[i];
    }
    human->set_state(hx);
    human->goals() = GoalTracker(&human_agent.goals(), planar);
  } else {
    replay.emplace(human_agent, planar, dt);
  }
  trace = opt.trace ? episode->mutable_trace() : nullptr;
  if (trace) {
    trace->set_frame_count(frames);
    trace->set_state_dim(nx);
    trace->set_control_dim(nu);
  }
  controller_us.reserve(frames);
}

void EpisodeStepper::State::step() {
  // 1. The human: its goal, then its state of this frame.
  if (replay) {
    replay->set_frame(t);
    hp = replay->position();
    hv = replay->velocity();
  } else {
    human->end_effector(human->state(), &hp, &hv);
    if (human->goals().advance(hp, hv, opt.goal_distance, opt.goal_speed))
      metrics.human_goal_reached();
  }

  // 2. The robot: score last frame's pair, advance its goal, estimate.
  if (have_scored_pair) metrics.score_frame(t, scored_d, scored_rate);
  robot.end_effector(robot.state(), &ee_p, &ee_v);
  if (robot.goals().advance(ee_p, ee_v, opt.goal_distance, opt.goal_speed))
    metrics.robot_goal_reached();
  robot.measure(rng, sigma_m, sigma_u);
  Vec3 hp_view, hv_view;
  if (replay) {
    replay->measure(rng, sigma_m, sigma_u);
    hp_view = replay->estimated_position();
    hv_view = replay->estimated_velocity();
  } else {
    human->measure(rng, sigma_m, sigma_u);
    human->end_effector(human->estimate(), &hp_view, &hv_view);
  }
  if (opt.ground_truth) {
    // BIS: true positions, finite-difference velocities of the true state.
    hp_view = hp;
    hv_view = t == 0 ? hv : Vec3((hp - human_prev_position) / dt);
  }
  human_prev_position = hp;

  robot.measure_pair(robot.state(), hp, hv, Vec3::Zero(), &true_pair);
  const VecN& x_view = opt.ground_truth ? robot.state() : robot.estimate();
  robot.measure_pair(x_view, hp_view, hv_view, Vec3::Zero(), &view_pair);

  // Reference control from the robot's observation of itself.
  call.u0.resize(nu);
  const VecN& x_ref =
      opt.ground_truth ? robot.last_measurement() : robot.estimate();
  robot.model().reference_control(x_ref.data(), robot.goals().position().data(),
                                  robot.goals().velocity().data(),
                                  call.u0.data());
  prepare_call(robot, x_view, dt, view_pair, &call);
  const auto start = std::chrono::steady_clock::now();
  controller.compute_control(call.input, call.output);
  const auto stop = std::chrono::steady_clock::now();
  controller_us.push_back(
      std::chrono::duration<double, std::micro>(stop - start).count());
  const VecN u_applied = robot.clip_control(call.u);
  const bool infeasible = call.output.solver_status == BIS_SOLVER_INFEASIBLE;
  metrics.add_control(call.output.intervened != 0, (call.u - call.u0).norm(),
                      infeasible);

  // The interactive human acts on the robot's current closest point.
  VecN human_u;
  if (human) {
    const Vec3 c_r(true_pair.pair.robot_point);
    const Vec3 v_r(true_pair.pair.robot_point_velocity);
    human->measure_pair(human->state(), c_r, v_r, Vec3::Zero(), &human_pair);
    Vec3 gp = human->goals().position(), gv = human->goals().velocity();
    Vec3 normals;
    for (int i = 0; i < 3; ++i) normals[i] = rng.normal(1.0);
    const int dim = planar ? 2 : 3;
    bis_agent_input ain{sizeof(bis_agent_input),
                        static_cast<uint32_t>(dim),
                        dt,
                        hp.data(),
                        hv.data(),
                        gp.data(),
                        gv.data(),
                        normals.data()};
    double accel[3] = {0, 0, 0};
    human_policy->act(ain, accel);
    human_call.u0 = VecN::Zero(human->control_dim());
    for (int i = 0; i < human->control_dim() && i < 3; ++i)
      human_call.u0[i] = accel[i];
    prepare_call(*human, human->state(), dt, human_pair, &human_call);
    human_safety->compute_control(human_call.input, human_call.output);
    human_u = human->clip_control(human_call.u);
  }

  if (trace) {
    append(trace->mutable_robot_state(), robot.state().data(), nx);
    const double hs[6] = {hp[0], hp[1], hp[2], hv[0], hv[1], hv[2]};
    append(trace->mutable_human_state(), hs, 6);
    append(trace->mutable_u0(), call.u0.data(), nu);
    append(trace->mutable_u(), call.u.data(), nu);
    append(trace->mutable_u_applied(), u_applied.data(), nu);
    trace->add_distance(true_pair.pair.distance);
    trace->add_distance_rate(true_pair.pair.distance_rate);
    trace->add_phi(call.output.phi);
    const Decomposition dec =
        decompose(call.u, call.u0, call.lg, call.output.phi, call.output.lf_phi,
                  call.output.slack);
    trace->add_alpha(dec.alpha);
    trace->add_beta(dec.beta);
    trace->add_mu(dec.mu);
    trace->add_gamma(dec.gamma);
    trace->add_indicator_a(dec.indicator_a);
    trace->add_indicator_b(dec.indicator_b);
    trace->add_intervened(call.output.intervened != 0);
    append(trace->mutable_robot_point(), true_pair.pair.robot_point, 3);
    append(trace->mutable_obstacle_point(), true_pair.pair.obstacle_point, 3);
    append(trace->mutable_robot_goal(), robot.goals().position().data(), 3);
    append(trace->mutable_end_effector(), ee_p.data(), 3);
  }

  // 3. Apply the controls (plus control noise) for one frame.
  robot.apply(u_applied, rng, sigma_u);
  if (human) human->apply(human_u, rng, sigma_u);
  scored_d = true_pair.pair.distance;
  scored_rate = true_pair.pair.distance_rate;
  have_scored_pair = true;
  ++t;
}

void EpisodeStepper::State::finish() {
  metrics.fill(episode->mutable_metrics(), opt.interactive);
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
void EpisodeStepper::finish() { state_->finish(); }

namespace {

void run(const EpisodeRequest& req, Episode* episode) {
  EpisodeStepper stepper(req, episode);
  while (!stepper.done()) stepper.step();
  stepper.finish();
}

}  // namespace

EpisodeOptions episode_options(const bis::v1::Options& options) {
  EpisodeOptions out;
  out.ground_truth = options.estimation() == bis::v1::Options::GROUND_TRUTH;
  out.paper_safety = options.safety_score() == bis::v1::Options::PAPER;
  out.interactive = options.human_mode() == bis::v1::Options::INTERACTIVE;
  out.trace = options.trace();
  return out;
}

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
    episode.set_status(Episode::FAILED);
    episode.set_reason(e.what());
  }
  episode.mutable_timing()->set_episode_seconds(
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
          .count());
  return episode;
}

}  // namespace bis::host
