#include "sim/agent.h"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace bis::host {

GoalTracker::GoalTracker(
    const google::protobuf::RepeatedPtrField<bis::v1::Goal>* goals, bool planar)
    : goals_(goals), planar_(planar) {
  load();
}

void GoalTracker::load() {
  if (goals_ == nullptr || goals_->empty()) return;
  const auto& g = goals_->Get(index_);
  position_ = Vec3(g.position().x(), g.position().y(),
                   planar_ ? 0.0 : g.position().z());
  velocity_ = Vec3(g.velocity().x(), g.velocity().y(),
                   planar_ ? 0.0 : g.velocity().z());
}

bool GoalTracker::advance(const Vec3& position, const Vec3& velocity,
                          double distance, double speed) {
  if (goals_ == nullptr || goals_->empty()) return false;
  if ((position - position_).norm() < distance &&
      (velocity - velocity_).norm() < speed) {
    index_ = (index_ + 1) % goals_->size();
    load();
    return true;
  }
  return false;
}

namespace {

std::vector<ClosestPointQuery> make_queries(RobotModel& model, const VecN& x,
                                            std::vector<bis_body>* bodies,
                                            std::vector<bis_segment>* poses) {
  const auto n = model.description().body_count;
  bodies->resize(n);
  poses->resize(n);
  model.bodies(bodies->data());
  model.body_poses(x.data(), poses->data());
  std::vector<ClosestPointQuery> queries;
  queries.emplace_back(*bodies, *poses, 0.0);
  return queries;
}

bool same_matrix(const MatN& x, const MatN& y) {
  return x.rows() == y.rows() && x.cols() == y.cols() &&
         std::memcmp(x.data(), y.data(), sizeof(double) * x.size()) == 0;
}

VecN initial_state(RobotModel& model) {
  VecN x(model.state_dim());
  model.initial_state(x.data());
  return x;
}

}  // namespace

SimAgent::SimAgent(const Plugin& plugin, const ParamSet& params, double dt)
    : model_(plugin, params),
      dt_(dt),
      nx_(model_.state_dim()),
      nu_(model_.control_dim()),
      angular_(model_.description().angular_states),
      x_(initial_state(model_)),
      queries_(make_queries(model_, x_, &bodies_, &poses_)) {
  if (nx_ > bis::kMaxDim || nu_ > bis::kMaxDim)
    throw PluginCallError("robot '" + std::string(plugin.name()) +
                          "' has more than " + std::to_string(bis::kMaxDim) +
                          " states or controls");
  x_min_.resize(nx_);
  x_max_.resize(nx_);
  u_min_.resize(nu_);
  u_max_.resize(nu_);
  model_.limits(x_min_.data(), x_max_.data(), u_min_.data(), u_max_.data());
  u_last_ = VecN::Zero(nu_);
  measurement_ = x_;
  f_.resize(nx_);
  g_.resize(nx_, nu_);
  jac_.resize(nx_, nx_);
}

void SimAgent::clip_state(VecN* x) const {
  *x = x->cwiseMax(x_min_).cwiseMin(x_max_);
}

VecN SimAgent::clip_control(const VecN& u) const {
  return u.cwiseMax(u_min_).cwiseMin(u_max_);
}

void SimAgent::dynamics(const VecN& x, VecN* f, MatN* g) {
  f->resize(nx_);
  g->resize(nx_, nu_);
  model_.dynamics(x.data(), f->data(), g->data());
}

void SimAgent::control_metric(const VecN& x, MatN* q) {
  q->resize(nu_, nu_);
  model_.control_metric(x.data(), q->data());
}

namespace {

// RK4 with u held for the fixed sizes of the bundled models: the stages stay
// in registers instead of Eigen's dynamic-size kernels. `f1`, `g1`: f and g
// at x when the caller has them already (they are not evaluated again).
template <int N, int NU>
void rk4_fixed(RobotModel& model, double dt, double* xp, const double* up,
               const double* f1, const double* g1) {
  using V = Eigen::Matrix<double, N, 1>;
  using G = Eigen::Matrix<double, N, NU>;
  using U = Eigen::Matrix<double, NU, 1>;
  Eigen::Map<V> x(xp);
  const Eigen::Map<const U> u(up);
  V f;
  G g;
  auto deriv = [&](const V& s, V* out) {
    model.dynamics(s.data(), f.data(), g.data());
    *out = f + g * u;
  };
  V k1, k2, k3, k4;
  if (f1 != nullptr) {
    k1 = Eigen::Map<const V>(f1) + Eigen::Map<const G>(g1) * u;
  } else {
    deriv(x, &k1);
  }
  V tmp = x + 0.5 * dt * k1;
  deriv(tmp, &k2);
  tmp = x + 0.5 * dt * k2;
  deriv(tmp, &k3);
  tmp = x + dt * k3;
  deriv(tmp, &k4);
  x += (dt / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

}  // namespace

void SimAgent::rk4(VecN* x, const VecN& u, bool have_f_g) {
  const double* f1 = have_f_g ? f_.data() : nullptr;
  const double* g1 = have_f_g ? g_.data() : nullptr;
  if (nx_ == 4 && nu_ == 2)
    return rk4_fixed<4, 2>(model_, dt_, x->data(), u.data(), f1, g1);
  if (nx_ == 6 && nu_ == 3)
    return rk4_fixed<6, 3>(model_, dt_, x->data(), u.data(), f1, g1);
  if (nx_ == 8 && nu_ == 4)
    return rk4_fixed<8, 4>(model_, dt_, x->data(), u.data(), f1, g1);
  auto deriv = [&](const VecN& s, VecN* out) {
    model_.dynamics(s.data(), f_.data(), g_.data());
    *out = f_ + g_ * u;
  };
  if (have_f_g) {
    k1_ = f_ + g_ * u;
  } else {
    deriv(*x, &k1_);
  }
  tmp_ = *x + 0.5 * dt_ * k1_;
  deriv(tmp_, &k2_);
  tmp_ = *x + 0.5 * dt_ * k2_;
  deriv(tmp_, &k3_);
  tmp_ = *x + dt_ * k3_;
  deriv(tmp_, &k4_);
  *x += (dt_ / 6.0) * (k1_ + 2.0 * k2_ + 2.0 * k3_ + k4_);
}

void SimAgent::measure(RandomStream& rng, double measurement_sigma,
                       double control_sigma, bool estimate,
                       double noise_scale) {
  measurement_ = x_;
  // x 1.0 is exact: an unscaled measurement draws the same numbers.
  const double drawn_sigma = measurement_sigma * noise_scale;
  for (int i = 0; i < nx_; ++i) measurement_[i] += rng.normal(drawn_sigma);
  if (!estimate) return;
  if (!filter_ready_) {
    filter_.reset(measurement_, measurement_sigma, control_sigma, angular_);
    filter_ready_ = true;
  } else {
    // Predict from the last estimate with the last commanded control.
    VecN predicted = filter_.mean();
    model_.dynamics_jacobian(predicted.data(), u_last_.data(), jac_.data());
    model_.dynamics(predicted.data(), f_.data(), g_.data());
    // A and B change only with F and g (never, for double integrators).
    if (!discretized_ || !same_matrix(jac_, jac_used_) ||
        !same_matrix(g_, g_used_)) {
      discretize(jac_, g_, dt_, &a_, &b_);
      jac_used_ = jac_;
      g_used_ = g_;
      discretized_ = true;
    }
    rk4(&predicted, u_last_, /*have_f_g=*/true);  // f_, g_ are at `predicted`
    filter_.predict(predicted, a_, b_);
    filter_.update(measurement_);
  }
  VecN& est = filter_.mutable_mean();
  clip_state(&est);
  for (int i = 0; i < nx_; ++i) {
    if ((angular_ >> i) & 1u) est[i] = wrap_angle(est[i]);
  }
}

void SimAgent::apply(const VecN& u, RandomStream& rng, double control_sigma,
                     const VecN* actuated) {
  u_last_ = u;
  VecN noisy = actuated != nullptr ? *actuated : u;
  for (int i = 0; i < nu_; ++i) noisy[i] += rng.normal(control_sigma);
  rk4(&x_, noisy);
  clip_state(&x_);
  model_.project_state(x_.data());
}

void SimAgent::body_poses(const VecN& x, std::vector<bis_segment>* poses) {
  poses->resize(bodies_.size());
  model_.body_poses(x.data(), poses->data());
}

int SimAgent::add_obstacle(const ObstacleShape& shape) {
  queries_.emplace_back(bodies_, poses_, shape);
  return static_cast<int>(queries_.size()) - 1;
}

void SimAgent::measure_pairs(const VecN& x, const PairTarget* targets,
                             int count, PairRecord* out) {
  model_.body_poses(x.data(), poses_.data());
  for (int k = 0; k < count; ++k) {
    const PairTarget& target = targets[k];
    const ClosestPoints cp =
        queries_.at(target.slot).query(poses_.data(), target.center);
    bis_obstacle_pair& p = out[k].pair;
    double point_velocity[3];
    model_.point_jacobian(x.data(), cp.body, cp.robot.data(), point_velocity,
                          out[k].jacobian.data());
    const Vec3 v_r(point_velocity);
    const Vec3 rel = cp.robot - cp.obstacle;
    const double norm = std::max(rel.norm(), 1e-12);
    p.distance = cp.distance;
    p.distance_rate = rel.dot(v_r - target.velocity) / norm;
    for (int i = 0; i < 3; ++i) {
      p.robot_point[i] = cp.robot[i];
      p.robot_point_velocity[i] = v_r[i];
      p.obstacle_point[i] = cp.obstacle[i];
      p.obstacle_point_velocity[i] = target.velocity[i];
      p.obstacle_point_acceleration[i] = target.acceleration[i];
      out[k].obstacle_state[i] = target.center[i];
      out[k].obstacle_state[3 + i] = target.velocity[i];
    }
    p.body = cp.body;
    p.jacobian = out[k].jacobian.data();
    p.obstacle_state = out[k].obstacle_state.data();
    p.obstacle_state_dim = 6;
  }
}

void SimAgent::measure_pair(const VecN& x, const Vec3& center,
                            const Vec3& velocity, const Vec3& acceleration,
                            PairRecord* out) {
  const PairTarget target{0, center, velocity, acceleration};
  measure_pairs(x, &target, 1, out);
}

void SimAgent::end_effector(const VecN& x, Vec3* position, Vec3* velocity) {
  model_.end_effector(x.data(), position->data(), velocity->data());
}

}  // namespace bis::host
