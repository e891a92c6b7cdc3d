#include "sim/world_entity.h"

#include <cmath>
#include <optional>
#include <stdexcept>

#include "bis/envelope.hpp"
#include "loader/instances.h"
#include "sim/control_call.h"
#include "sim/disturbances.h"
#include "sim/kalman_filter.h"

namespace bis::host {
namespace {

using bis::v1::EntityResult;

Vec3 to_vec(const bis::v1::Vec3& v, bool planar) {
  return Vec3(v.x(), v.y(), planar ? 0.0 : v.z());
}

bis::v1::Shape sphere_proto(double radius) {
  bis::v1::Shape s;
  s.mutable_sphere()->set_radius(radius);
  return s;
}

std::string agent_id(const bis::v1::Agent& a, int index) {
  return a.id().empty() ? "agents[" + std::to_string(index) + "]" : a.id();
}

// What every human shares: a sphere of its agent's radius, the world's
// constants and the stream its draws come from.
class Human : public WorldEntity {
 protected:
  Human(const bis::v1::Agent& agent, int index, EntityResult::Kind kind,
        const EntitySetup& s, RandomStream* rng)
      : WorldEntity(agent_id(agent, index), kind, sphere_proto(agent.radius()),
                    s.planar),
        opt_(*s.options),
        planar_(s.planar),
        dt_(s.dt),
        sigma_m_(s.sigma_m),
        sigma_u_(s.sigma_u),
        noise_scale_(s.options->disturbances.noise_scale()),
        rng_(rng) {}

  const EpisodeOptions& opt_;
  bool planar_;
  double dt_, sigma_m_, sigma_u_;
  // The robot's measurements of the human draw noise_scale_ x sigma_m_
  // (Disturbances.measurement_noise_scale); its filter assumes sigma_m_.
  double noise_scale_;
  RandomStream* rng_;
};

// A passive human: its recorded motion and the estimate the robot keeps of
// it (a Kalman filter on (p, v) with the double-integrator model,
// predicting with the acceleration the human commanded, as each BIS agent
// does).
class ReplayedHuman : public Human {
 public:
  ReplayedHuman(const bis::v1::Agent& agent, int index, const EntitySetup& s,
                RandomStream* rng)
      : Human(agent, index, EntityResult::REPLAYED_HUMAN, s, rng),
        agent_(agent),
        speed_(s.options->disturbances.speed_factor()),
        p0_(to_vec(agent.initial().position(), s.planar)) {
    if (agent.recorded_size() <
        static_cast<int>(s.request->scenario->frame_count()))
      throw std::invalid_argument(
          id() + ": the human's recording is shorter than the frame count");
    MatN f = MatN::Zero(6, 6);
    f.block(0, 3, 3, 3).setIdentity();
    MatN g = MatN::Zero(6, 3);
    g.block(3, 0, 3, 3).setIdentity();
    discretize(f, g, dt_, &a_, &b_);
  }

  bool begin_frame(int t) override {
    const Row now = row(t);
    truth_ = {now.position, now.velocity};
    return false;
  }

  EntityView observe(int t) override {
    // The row the robot's side observes in this frame: this frame's
    // (causal), or BIS's previous one (row -1 is the initial state, from
    // which BIS's human makes its first recorded move).
    const int seen = opt_.bis_lookahead ? t - 1 : t;
    if (!opt_.ground_truth) measure(seen);
    const Row observed = row(seen);
    EntityView view;
    if (opt_.ground_truth) {
      // BIS: the true position and the recorded velocity.
      view.position = observed.position;
      view.velocity = observed.velocity;
    } else {
      view.position = filter_.mean().head<3>();
      view.velocity = filter_.mean().segment<3>(3);
    }
    const Vec3& hv = truth_.velocity;
    if (opt_.bis_lookahead) {
      // BIS's look-ahead: the step from the observed row to this frame's.
      view.acceleration = (hv - observed.velocity) / dt_;
    } else if (opt_.ground_truth) {
      // The finite difference of the true velocity, (v_t - v_{t-1}) / dt.
      // At frame 0 only a scenario's `previous` state gives one.
      if (t > 0)
        view.acceleration = (hv - row(t - 1).velocity) / dt_;
      else if (agent_.has_previous())
        view.acceleration = (hv - previous_velocity()) / dt_;
      else
        view.acceleration = Vec3::Zero();
    } else {
      // The estimator predicts with the human's commanded acceleration (as
      // every BIS agent's filter does), so the platform's model treats that
      // command as known to the robot. The controller gets exactly that
      // knowledge and no more: the command the filter's last prediction
      // used, i.e. the human's acceleration of the last frame, the same
      // information an interactive human's estimator has. (A real robot
      // would not see the command; converted BIS scenarios record 0.)
      view.acceleration = predicted_with_;
    }
    return view;
  }

 private:
  // One recorded row: the state at a frame and the command the human
  // applied from it (to the next row).
  struct Row {
    Vec3 position, velocity, command;
  };
  // Row r of the recording; r = -1 is the agent's initial state, the state
  // the first recorded move starts from.
  Row row(int r) const {
    const bis::v1::PointState& s =
        r < 0 ? agent_.initial() : agent_.recorded(r);
    Row out{to_vec(s.position(), planar_), to_vec(s.velocity(), planar_),
            to_vec(s.acceleration(), planar_)};
    if (speed_ != 1.0) {
      // Disturbances.human_speed_factor: the recording's motion s times as
      // fast, its path stretched about the start to stay consistent.
      out.position = p0_ + speed_ * (out.position - p0_);
      out.velocity *= speed_;
      out.command *= speed_;
    }
    return out;
  }
  // Agent.previous's velocity, as row() would read it.
  Vec3 previous_velocity() const {
    return speed_ * to_vec(agent_.previous().velocity(), planar_);
  }
  // Measures row r with noise and updates the estimate; the first call
  // initialises the filter, later ones predict from the last estimate with
  // the command recorded with the previously measured row.
  void measure(int r) {
    const Row now = row(r);
    VecN z(6);
    const double drawn_sigma = sigma_m_ * noise_scale_;  // x 1.0 is exact
    for (int i = 0; i < 3; ++i) {
      z[i] = now.position[i] + rng_->normal(drawn_sigma);
      z[3 + i] = now.velocity[i] + rng_->normal(drawn_sigma);
    }
    if (planar_) z[2] = z[5] = 0.0;
    if (!ready_) {
      filter_.reset(z, sigma_m_, sigma_u_, 0);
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

  const bis::v1::Agent& agent_;
  double speed_;  // Disturbances.speed_factor()
  Vec3 p0_;       // the initial position, about which the path stretches
  MatN a_, b_;
  KalmanFilter filter_;
  bool ready_ = false;
  // The command recorded with the last measured row, and the one the last
  // prediction used (zero before the first): the human's most recent
  // acceleration as the estimator knows it.
  Vec3 command_ = Vec3::Zero(), predicted_with_ = Vec3::Zero();
};

// An interactive human: a ball agent with its policy and its own safety
// controller, avoiding the robot, the other humans and the obstacles. An
// adversarial one applies its policy's command clipped to the plausibility
// envelope instead, with neither the controller nor control noise, so that
// its motion stays inside the envelope exactly.
class InteractiveHuman : public Human {
 public:
  InteractiveHuman(const bis::v1::Agent& agent, int index, const EntitySetup& s,
                   RandomStream* rng, bool adversarial)
      : Human(agent, index, EntityResult::INTERACTIVE_HUMAN, s, rng),
        adversarial_(adversarial) {
    const HumanAgent& plugins = s.request->human;
    const Plugin* model =
        planar_ ? plugins.planar_model : plugins.spatial_model;
    if (model == nullptr || !plugins.policy ||
        (!adversarial_ && !plugins.controller))
      throw std::invalid_argument("interactive mode needs a human agent");
    if (opt_.bis_lookahead)
      throw std::invalid_argument(
          id() +
          ": options.frame_timing BIS_LOOKAHEAD needs replayed humans (an "
          "interactive human has no recording to look ahead in)");
    // A radius of 0 keeps the model's own defaults, the one-human world.
    ParamSet params;
    if (agent.radius() > 0) params.add({"radius", agent.radius(), ""});
    ParamSet policy_params = plugins.policy_params;
    const double speed = opt_.disturbances.speed_factor();
    if (speed != 1.0) {
      // Disturbances.human_speed_factor: the ball's speed and acceleration
      // limits and the policy's acceleration, all s times.
      for (const char* bound : {"max_speed", "max_acceleration"})
        params = with_scaled_param(*model, params, bound, speed, id());
      policy_params = with_scaled_param(*plugins.policy, policy_params,
                                        "max_acceleration", speed, id());
    }
    human_ = std::make_unique<SimAgent>(*model, params, dt_);
    if (!adversarial_)
      safety_ = std::make_unique<Controller>(*plugins.controller,
                                             plugins.controller_params);
    policy_ = std::make_unique<AgentPolicy>(*plugins.policy, policy_params);
    VecN hx = VecN::Zero(human_->state_dim());
    const int half = human_->state_dim() / 2;
    const Vec3 p0 = to_vec(agent.initial().position(), planar_);
    const Vec3 v0 = to_vec(agent.initial().velocity(), planar_);
    for (int i = 0; i < half; ++i) {
      hx[i] = p0[i];
      hx[half + i] = v0[i];
    }
    human_->set_state(hx);
    human_->goals() = GoalTracker(&agent.goals(), planar_);
  }

  void connect(const Entities& all, int self) override {
    self_ = self;
    // Target 0 is the robot's closest point, a point (slot 0); then every
    // other entity with its own shape.
    slots_.assign(all.size(), 0);
    for (size_t k = 0; k < all.size(); ++k) {
      if (static_cast<int>(k) == self) continue;
      const ObstacleShape& shape = all[k]->shape();
      if (shape.kind != ObstacleShape::Kind::kSphere || shape.radius > 0)
        slots_[k] = human_->add_obstacle(shape);
    }
    targets_.resize(all.size());
    pairs_.resize(all.size());
  }

  bool begin_frame(int /*t*/) override {
    human_->end_effector(human_->state(), &truth_.position, &truth_.velocity);
    const bool reached = human_->goals().advance(
        truth_.position, truth_.velocity, opt_.goal_distance, opt_.goal_speed);
    if (reached) ++goals_;
    // An adversarial human's goals are its own record's only: the robot's
    // efficiency is not credited with what its attacker achieves.
    return reached && !adversarial_;
  }

  EntityView observe(int t) override {
    EntityView view;
    if (opt_.ground_truth) {
      view.position = truth_.position;
      view.velocity = truth_.velocity;
      view.acceleration = t == 0
                              ? Vec3::Zero()
                              : Vec3((truth_.velocity - prev_velocity_) / dt_);
    } else {
      human_->measure(*rng_, sigma_m_, sigma_u_, true, noise_scale_);
      human_->end_effector(human_->estimate(), &view.position, &view.velocity);
      // The command the human applied last frame, which the robot's
      // estimator of the human predicted with (see ReplayedHuman); this
      // frame's command is not decided yet when the robot acts.
      view.acceleration = last_command_;
    }
    prev_velocity_ = truth_.velocity;
    return view;
  }

  void decide(const Entities& all, const std::vector<PairRecord>& robot_pairs,
              const RobotTruth& robot_truth) override {
    // The human reacts to the true world: the robot's current closest point
    // and every other entity's centre, nearest first.
    const bis_obstacle_pair& robot = robot_pairs[self_].pair;
    int n = 0;
    targets_[n++] = {0, Vec3(robot.robot_point),
                     Vec3(robot.robot_point_velocity), Vec3::Zero()};
    for (size_t k = 0; k < all.size(); ++k) {
      if (static_cast<int>(k) == self_) continue;
      targets_[n++] = {slots_[k], all[k]->truth().position,
                       all[k]->truth().velocity, Vec3::Zero()};
    }
    human_->measure_pairs(human_->state(), targets_.data(), n, pairs_.data());
    order_by_distance(pairs_.data(), n, &order_);
    call_pairs_.resize(n);
    for (int i = 0; i < n; ++i) call_pairs_[i] = pairs_[order_[i]].pair;

    Vec3 gp = human_->goals().position(), gv = human_->goals().velocity();
    Vec3 normals;
    for (int i = 0; i < 3; ++i) normals[i] = rng_->normal(1.0);
    const int dim = planar_ ? 2 : 3;
    // ABI 1.2: the robot and the others as they truly are.
    neighbours_.clear();
    for (size_t k = 0; k < all.size(); ++k) {
      if (static_cast<int>(k) == self_) continue;
      const WorldEntity& e = *all[k];
      bis_neighbour nb{};
      for (int i = 0; i < 3; ++i) {
        nb.position[i] = e.truth().position[i];
        nb.velocity[i] = e.truth().velocity[i];
      }
      nb.radius = e.bounding_radius();
      nb.kind = e.kind() == EntityResult::REPLAYED_HUMAN ||
                        e.kind() == EntityResult::INTERACTIVE_HUMAN
                    ? BIS_NEIGHBOUR_HUMAN
                    : BIS_NEIGHBOUR_OBSTACLE;
      neighbours_.push_back(nb);
    }
    robot_pair_ = robot;
    robot_pair_.jacobian = nullptr;
    robot_pair_.obstacle_state = nullptr;
    robot_pair_.obstacle_state_dim = 0;
    bis_agent_input ain{};
    ain.struct_size = sizeof(bis_agent_input);
    ain.dim = static_cast<uint32_t>(dim);
    ain.dt = dt_;
    ain.position = truth_.position.data();
    ain.velocity = truth_.velocity.data();
    ain.goal_position = gp.data();
    ain.goal_velocity = gv.data();
    ain.standard_normals = normals.data();
    ain.length_scale = robot_truth.length_scale;
    ain.frame = static_cast<uint32_t>(robot_truth.frame);
    if (robot_truth.state != nullptr) {
      ain.robot_state_dim = static_cast<uint32_t>(robot_truth.state->size());
      ain.robot_state = robot_truth.state->data();
      ain.robot_body_count = static_cast<uint32_t>(robot_truth.bodies->size());
      ain.robot_bodies = robot_truth.bodies->data();
      ain.robot_body_poses = robot_truth.poses->data();
      ain.robot_pair = &robot_pair_;
    }
    ain.neighbour_count = static_cast<uint32_t>(neighbours_.size());
    ain.neighbours = neighbours_.empty() ? nullptr : neighbours_.data();
    double accel[3] = {0, 0, 0};
    policy_->act(ain, accel);
    if (adversarial_) {
      const Vec3 a =
          clip_to_envelope(Vec3(accel[0], accel[1], accel[2]), truth_.velocity,
                           dt_, robot_truth.length_scale, dim);
      u_ = VecN::Zero(human_->control_dim());
      for (int i = 0; i < human_->control_dim() && i < 3; ++i) u_[i] = a[i];
      u_ = human_->clip_control(u_);
      return;
    }
    call_.u0 = VecN::Zero(human_->control_dim());
    for (int i = 0; i < human_->control_dim() && i < 3; ++i)
      call_.u0[i] = accel[i];
    call_.length_scale = robot_truth.length_scale;
    prepare_call(*human_, human_->state(), dt_, call_pairs_.data(),
                 static_cast<uint32_t>(n), &call_);
    safety_->compute_control(call_.input, call_.output);
    u_ = human_->clip_control(call_.u);
  }

  void apply() override {
    human_->apply(u_, *rng_, adversarial_ ? 0.0 : sigma_u_);
    last_command_ = Vec3::Zero();
    for (int i = 0; i < human_->control_dim() && i < 3; ++i)
      last_command_[i] = u_[i];
  }

 private:
  bool adversarial_;
  std::unique_ptr<SimAgent> human_;
  std::unique_ptr<Controller> safety_;  // none when adversarial
  std::unique_ptr<AgentPolicy> policy_;
  int self_ = 0;
  std::vector<int> slots_, order_;
  std::vector<PairTarget> targets_;
  std::vector<PairRecord> pairs_;
  std::vector<bis_obstacle_pair> call_pairs_;
  std::vector<bis_neighbour> neighbours_;
  bis_obstacle_pair robot_pair_{};
  ControlCall call_;
  VecN u_;
  // The true velocity and applied command of the last frame (for the finite
  // difference and the estimator's known command).
  Vec3 prev_velocity_ = Vec3::Zero();
  Vec3 last_command_ = Vec3::Zero();
};

// A static obstacle (or a path of one waypoint), or one following a
// scripted path. The map is known: the robot is told the truth, in every
// estimation and timing mode.
class ScriptedObstacle : public WorldEntity {
 public:
  ScriptedObstacle(const bis::v1::Obstacle& o, int index, const EntitySetup& s)
      : WorldEntity(o.id().empty() ? "obstacles[" + std::to_string(index) + "]"
                                   : o.id(),
                    o.path().waypoints_size() > 1
                        ? EntityResult::SCRIPTED_OBSTACLE
                        : EntityResult::STATIC_OBSTACLE,
                    o.shape(), s.planar),
        dt_(s.dt),
        cyclic_(o.path().cyclic()) {
    if (o.shape().kind_case() == bis::v1::Shape::KIND_NOT_SET)
      throw std::invalid_argument(id() + ": an obstacle needs a shape");
    for (const auto& w : o.path().waypoints())
      waypoints_.push_back({w.time(), to_vec(w.position(), s.planar)});
    // Loading a scenario checks all of this with the field's name; a world
    // built in code (tests, benchmarks) gets the same guarantees here.
    for (size_t i = 0; i < waypoints_.size(); ++i) {
      const double t = waypoints_[i].time;
      const bool ok = std::isfinite(t) &&
                      (i == 0 ? t == 0 : t > waypoints_[i - 1].time) &&
                      waypoints_[i].position.allFinite();
      if (!ok)
        throw std::invalid_argument(
            id() +
            ": path: expected finite waypoints whose times start at 0 "
            "and increase");
    }
    if (cyclic_ && (waypoints_.size() < 2 ||
                    waypoints_.back().position != waypoints_.front().position))
      throw std::invalid_argument(
          id() +
          ": path: a cyclic path needs at least 2 waypoints and its "
          "last one at the first one's position");
    if (waypoints_.empty())
      waypoints_.push_back({0, to_vec(o.position(), s.planar)});
  }

  bool begin_frame(int t) override {
    double time = t * dt_;
    const double period = waypoints_.back().time;
    if (cyclic_ && period > 0) time = std::fmod(time, period);
    truth_ = {waypoints_.back().position, Vec3::Zero()};
    for (size_t i = 0; i + 1 < waypoints_.size(); ++i) {
      const Waypoint& a = waypoints_[i];
      const Waypoint& b = waypoints_[i + 1];
      if (time < b.time) {
        const double span = b.time - a.time;
        truth_.velocity = (b.position - a.position) / span;
        truth_.position = a.position + (time - a.time) * truth_.velocity;
        break;
      }
    }
    return false;
  }

  EntityView observe(int /*t*/) override {
    return {truth_.position, truth_.velocity, Vec3::Zero()};
  }

 private:
  struct Waypoint {
    double time;
    Vec3 position;
  };
  double dt_;
  bool cyclic_;
  std::vector<Waypoint> waypoints_;
};

}  // namespace

WorldEntity::WorldEntity(std::string id, EntityResult::Kind kind,
                         const bis::v1::Shape& shape, bool planar)
    : id_(std::move(id)),
      kind_(kind),
      shape_proto_(shape),
      shape_(obstacle_shape(shape, planar)) {}

double WorldEntity::bounding_radius() const {
  switch (shape_.kind) {
    case ObstacleShape::Kind::kSphere:
      return shape_.radius;
    case ObstacleShape::Kind::kCapsule:
      return shape_.radius + shape_.half_axis.norm();
    case ObstacleShape::Kind::kBox:
      return shape_.half_extents.norm();
  }
  return 0;
}

uint64_t entity_seed(uint64_t episode_seed, int k) {
  // "entity" in the tag's high bytes.
  return mix64(episode_seed ^ mix64(0x656e746974790000ull + k));
}

bool is_interactive(const bis::v1::Agent& agent,
                    const EpisodeOptions& options) {
  switch (agent.behaviour()) {
    case bis::v1::Agent::REPLAYED:
      return false;
    case bis::v1::Agent::INTERACTIVE:
    case bis::v1::Agent::ADVERSARIAL:
      return true;
    default:
      return options.interactive;
  }
}

bool is_adversarial(const bis::v1::Agent& agent,
                    const EpisodeOptions& options) {
  switch (agent.behaviour()) {
    case bis::v1::Agent::ADVERSARIAL:
      return true;
    case bis::v1::Agent::BEHAVIOUR_UNSPECIFIED:
      return options.adversarial;
    default:
      return false;
  }
}

ObstacleShape obstacle_shape(const bis::v1::Shape& shape, bool planar) {
  switch (shape.kind_case()) {
    case bis::v1::Shape::kCapsule:
      return ObstacleShape::capsule(
          shape.capsule().radius(),
          to_vec(shape.capsule().half_axis(), planar));
    case bis::v1::Shape::kBox: {
      const auto& h = shape.box().half_extents();
      return ObstacleShape::box(Vec3(h.x(), h.y(), h.z()), shape.box().yaw());
    }
    default:
      return ObstacleShape::sphere(shape.sphere().radius());
  }
}

void order_by_distance(const PairRecord* pairs, int n,
                       std::vector<int>* order) {
  // Insertion sort: n is small (at most the QP's 32 constraints) and it is
  // stable, so equal distances keep the entity order.
  order->resize(n);
  for (int i = 0; i < n; ++i) {
    int j = i;
    while (j > 0 &&
           pairs[(*order)[j - 1]].pair.distance > pairs[i].pair.distance) {
      (*order)[j] = (*order)[j - 1];
      --j;
    }
    (*order)[j] = i;
  }
}

Entities make_entities(const EntitySetup& s) {
  const bis::v1::Scenario& sc = *s.request->scenario;
  Entities out;
  for (int i = 0; i < sc.agents_size(); ++i) {
    const bis::v1::Agent& a = sc.agents(i);
    if (a.role() != bis::v1::Agent::HUMAN) continue;
    std::unique_ptr<RandomStream> own;
    RandomStream* rng = s.episode_rng;
    if (!out.empty()) {
      own = std::make_unique<RandomStream>(
          entity_seed(s.request->seed, static_cast<int>(out.size())));
      rng = own.get();
    }
    if (is_interactive(a, *s.options)) {
      out.push_back(std::make_unique<InteractiveHuman>(
          a, i, s, rng, is_adversarial(a, *s.options)));
    } else {
      out.push_back(std::make_unique<ReplayedHuman>(a, i, s, rng));
    }
    out.back()->keep_stream(std::move(own));
  }
  for (int j = 0; j < sc.obstacles_size(); ++j)
    out.push_back(std::make_unique<ScriptedObstacle>(sc.obstacles(j), j, s));
  for (size_t k = 0; k < out.size(); ++k)
    out[k]->connect(out, static_cast<int>(k));
  return out;
}

}  // namespace bis::host
