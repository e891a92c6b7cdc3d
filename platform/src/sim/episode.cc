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
  /// One recorded row: the state at a frame and the command the human
  /// applied from it (to the next row).
  struct Row {
    Vec3 position, velocity, command;
  };

  ReplayedHuman(const bis::v1::Agent& agent, bool planar, double dt)
      : agent_(agent), planar_(planar) {
    MatN f = MatN::Zero(6, 6);
    f.block(0, 3, 3, 3).setIdentity();
    MatN g = MatN::Zero(6, 3);
    g.block(3, 0, 3, 3).setIdentity();
    discretize(f, g, dt, &a_, &b_);
  }
  /// Row r of the recording; r = -1 is the agent's initial state, the state
  /// the first recorded move starts from.
  Row row(int r) const {
    const bis::v1::PointState& s =
        r < 0 ? agent_.initial() : agent_.recorded(r);
    return {to_vec(s.position(), planar_), to_vec(s.velocity(), planar_),
            to_vec(s.acceleration(), planar_)};
  }
  /// Measures row r with noise and updates the estimate; the first call
  /// initialises the filter, later ones predict from the last estimate with
  /// the command recorded with the previously measured row.
  void measure(int r, RandomStream& rng, double sigma_m, double sigma_u) {
    const Row now = row(r);
    VecN z(6);
    for (int i = 0; i < 3; ++i) {
      z[i] = now.position[i] + rng.normal(sigma_m);
      z[3 + i] = now.velocity[i] + rng.normal(sigma_m);
    }
    if (planar_) z[2] = z[5] = 0.0;
    if (!ready_) {
      filter_.reset(z, sigma_m, sigma_u, 0);
      ready_ = true;
      predicted_with_ = Vec3::Zero();
    } else {
      // Fixed sizes: the human's model is always (p, v) in 3-D.
      const Eigen::Map<const Eigen::Matrix<double, 6, 6>> a(a_.data());
      const Eigen::Map<const Eigen::Matrix<double, 6, 3>> b(b_.data());
      const Eigen::Map<const Eigen::Matrix<double, 6, 1>> x(
          filter_.mean().data());
      predicted_with_ = command_;
      const Eigen::Matrix<double, 6, 1> predicted = a * x + b * command_;
      filter_.predict(predicted, a_, b_);
      filter_.update(z);
    }
    command_ = now.command;
  }
  Vec3 estimated_position() const { return filter_.mean().head<3>(); }
  Vec3 estimated_velocity() const { return filter_.mean().segment<3>(3); }
  /// The command the last prediction used (zero before the first one): the
  /// human's most recent acceleration as the estimator knows it.
  const Vec3& known_acceleration() const { return predicted_with_; }

 private:
  const bis::v1::Agent& agent_;
  bool planar_;
  MatN a_, b_;
  KalmanFilter filter_;
  bool ready_ = false;
  Vec3 command_ = Vec3::Zero(), predicted_with_ = Vec3::Zero();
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
  // The interactive human's true velocity and applied command of the last
  // frame (for the finite difference and the estimator's known command).
  Vec3 human_prev_velocity = Vec3::Zero();
  Vec3 human_last_command = Vec3::Zero();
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

// BIS_LOOKAHEAD is defined by the recording it looks ahead in.
constexpr const char* kLookaheadInteractive =
    "options.frame_timing: BIS_LOOKAHEAD needs the passive human (a recording "
    "to look one frame ahead in); human_mode INTERACTIVE has none";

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
  if (req.options.interactive && req.options.bis_lookahead)
    throw std::invalid_argument(kLookaheadInteractive);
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
    const ReplayedHuman::Row now = replay->row(t);
    hp = now.position;
    hv = now.velocity;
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
  // With the true state feeding the controllers (GROUND_TRUTH) no estimate
  // is read, so no filter runs: the robot's noisy measurement is still drawn
  // (u0 is computed from it), the human's is not needed.
  robot.measure(rng, sigma_m, sigma_u, !opt.ground_truth);

  // What the controller is told about the human: position, velocity and
  // acceleration (the pair's obstacle_point_acceleration, which enters L_f
  // through the partials of d_dot with respect to the human's velocity).
  Vec3 hp_view, hv_view, ha_view;
  if (replay) {
    // The row the robot's side observes in this frame: this frame's
    // (causal), or BIS's previous one (row -1 is the initial state, from
    // which BIS's human makes its first recorded move).
    const int seen = opt.bis_lookahead ? t - 1 : t;
    if (!opt.ground_truth) replay->measure(seen, rng, sigma_m, sigma_u);
    const ReplayedHuman::Row observed = replay->row(seen);
    if (opt.ground_truth) {
      // BIS: the true position and the recorded velocity.
      hp_view = observed.position;
      hv_view = observed.velocity;
    } else {
      hp_view = replay->estimated_position();
      hv_view = replay->estimated_velocity();
    }
    if (opt.bis_lookahead) {
      // BIS's look-ahead: the step from the observed row to this frame's.
      ha_view = (hv - observed.velocity) / dt;
    } else if (opt.ground_truth) {
      // The finite difference of the true velocity, (v_t - v_{t-1}) / dt.
      ha_view =
          t == 0 ? Vec3::Zero() : Vec3((hv - replay->row(t - 1).velocity) / dt);
    } else {
      // The estimator predicts with the human's commanded acceleration (as
      // every BIS agent's filter does), so the platform's model treats that
      // command as known to the robot. The controller gets exactly that
      // knowledge and no more: the command the filter's last prediction
      // used, i.e. the human's acceleration of the last frame, the same
      // information an interactive human's estimator has. (A real robot
      // would not see the command; converted BIS scenarios record 0.)
      ha_view = replay->known_acceleration();
    }
  } else {
    if (!opt.ground_truth) human->measure(rng, sigma_m, sigma_u);
    if (opt.ground_truth) {
      hp_view = hp;
      hv_view = hv;
      ha_view = t == 0 ? Vec3::Zero() : Vec3((hv - human_prev_velocity) / dt);
    } else {
      human->end_effector(human->estimate(), &hp_view, &hv_view);
      // The command the human applied last frame, which the robot's
      // estimator of the human predicted with (see the passive case); this
      // frame's command is not decided yet when the robot acts.
      ha_view = human_last_command;
    }
    human_prev_velocity = hv;
  }

  robot.measure_pair(robot.state(), hp, hv, Vec3::Zero(), &true_pair);
  const VecN& x_view = opt.ground_truth ? robot.state() : robot.estimate();
  robot.measure_pair(x_view, hp_view, hv_view, ha_view, &view_pair);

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
  if (human) {
    human->apply(human_u, rng, sigma_u);
    human_last_command = Vec3::Zero();
    for (int i = 0; i < human->control_dim() && i < 3; ++i)
      human_last_command[i] = human_u[i];
  }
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
  out.bis_lookahead = options.frame_timing() == bis::v1::Options::BIS_LOOKAHEAD;
  out.trace = options.trace();
  if (out.interactive && out.bis_lookahead)
    throw std::invalid_argument(kLookaheadInteractive);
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
