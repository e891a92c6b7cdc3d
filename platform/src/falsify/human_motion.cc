#include "falsify/human_motion.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace bis::host {
namespace {

Eigen::Vector3d vec(const bis::v1::Vec3& v) { return {v.x(), v.y(), v.z()}; }

void set(bis::v1::Vec3* out, const Eigen::Vector3d& v) {
  out->set_x(v.x());
  out->set_y(v.y());
  out->set_z(v.z());
}

void grow(Eigen::Vector3d* lo, Eigen::Vector3d* hi, const Eigen::Vector3d& p) {
  *lo = lo->cwiseMin(p);
  *hi = hi->cwiseMax(p);
}

}  // namespace

HumanEnvelope envelope_for(const bis::v1::Scenario& scenario) {
  const double s = scenario.length_scale() > 0 ? scenario.length_scale() : 1.0;
  return {2.0 * s, 4.0 * s};
}

HumanMotionSpace::HumanMotionSpace(const bis::v1::Scenario& scenario, int human,
                                   int axes, int control_points,
                                   double workspace_margin)
    : human_(human),
      axes_(axes),
      control_points_(control_points),
      frames_(static_cast<int>(scenario.frame_count())),
      dt_(scenario.frame_period()),
      envelope_(envelope_for(scenario)) {
  if (human < 0 || human >= scenario.agents_size() ||
      scenario.agents(human).role() != bis::v1::Agent::HUMAN)
    throw std::invalid_argument("agent " + std::to_string(human) +
                                " of the scenario is no HUMAN");
  if (axes < 1 || axes > 3)
    throw std::invalid_argument("the workspace has 1 to 3 axes");
  if (control_points < 2)
    throw std::invalid_argument("control_points: expected at least 2");
  const auto& agent = scenario.agents(human);
  const bool recorded = agent.recorded_size() > 0;
  if (recorded && agent.recorded_size() != frames_)
    throw std::invalid_argument("human '" + agent.id() + "' has " +
                                std::to_string(agent.recorded_size()) +
                                " recorded rows for " +
                                std::to_string(frames_) + " frames");
  base_position_.resize(frames_);
  base_velocity_.resize(frames_);
  recorded_acceleration_.assign(frames_, Eigen::Vector3d::Zero());
  if (recorded) {
    for (int t = 0; t < frames_; ++t) {
      base_position_[t] = vec(agent.recorded(t).position());
      base_velocity_[t] = vec(agent.recorded(t).velocity());
      recorded_acceleration_[t] = vec(agent.recorded(t).acceleration());
    }
    initial_position_ = base_position_.front();
    initial_velocity_ = base_velocity_.front();
  } else {
    initial_position_ = vec(agent.initial().position());
    initial_velocity_ = vec(agent.initial().velocity());
    Eigen::Vector3d p = initial_position_;
    for (int t = 0; t < frames_; ++t) {
      base_position_[t] = p;
      base_velocity_[t] = initial_velocity_;
      p += initial_velocity_ * dt_;
    }
  }
  // The box of everything the scenario places: every agent's positions and
  // goals, the obstacles' centres and waypoints, grown by the margin.
  box_min_ = box_max_ = initial_position_;
  for (const auto& p : base_position_) grow(&box_min_, &box_max_, p);
  for (const auto& a : scenario.agents()) {
    if (a.has_initial())
      grow(&box_min_, &box_max_, vec(a.initial().position()));
    for (const auto& g : a.goals())
      grow(&box_min_, &box_max_, vec(g.position()));
  }
  for (const auto& o : scenario.obstacles()) {
    if (o.has_position()) grow(&box_min_, &box_max_, vec(o.position()));
    for (const auto& w : o.path().waypoints())
      grow(&box_min_, &box_max_, vec(w.position()));
  }
  const double margin =
      workspace_margin *
      (scenario.length_scale() > 0 ? scenario.length_scale() : 1.0);
  box_min_.array() -= margin;
  box_max_.array() += margin;
}

Eigen::Vector3d HumanMotionSpace::target(const std::vector<double>& x,
                                         int t) const {
  const int frame = std::clamp(t, 0, frames_ - 1);
  const double span = frames_ > 1 ? frames_ - 1 : 1;
  const double s = frame / span * (control_points_ - 1);
  const int k = std::min(static_cast<int>(s), control_points_ - 2);
  const double w = s - k;
  Eigen::Vector3d q = base_position_[frame];
  for (int i = 0; i < axes_; ++i) {
    const double x0 = std::clamp(x[i * control_points_ + k], -1.0, 1.0);
    const double x1 = std::clamp(x[i * control_points_ + k + 1], -1.0, 1.0);
    const double extent = box_max_[i] - box_min_[i];
    q[i] = std::clamp(q[i] + extent * ((1.0 - w) * x0 + w * x1), box_min_[i],
                      box_max_[i]);
  }
  return q;
}

DecodedMotion HumanMotionSpace::decode(const std::vector<double>& x) const {
  if (static_cast<int>(x.size()) != dimension())
    throw std::invalid_argument("expected " + std::to_string(dimension()) +
                                " parameters");
  const double A = envelope_.max_acceleration, V = envelope_.max_speed;
  DecodedMotion m;
  m.rows.resize(frames_);
  Eigen::Vector3d p = initial_position_, v = initial_velocity_;
  for (int t = 0; t < frames_; ++t) {
    const Eigen::Vector3d q1 = target(x, t + 1);
    const Eigen::Vector3d q_dot = (q1 - target(x, t)) / dt_;
    Eigen::Vector3d a = Eigen::Vector3d::Zero();
    for (int i = 0; i < axes_; ++i) {
      // Track the target as fast as the envelope allows: far from it at the
      // braking curve's speed sqrt(2 A |e|) (so the human can stop on it),
      // near it proportionally; the target's own velocity fed forward.
      const double e = q1[i] - (p[i] + v[i] * dt_);
      const double approach = std::copysign(
          std::min(std::abs(e) / (2.0 * dt_), std::sqrt(2.0 * A * std::abs(e))),
          e);
      const double v_wanted = std::clamp(q_dot[i] + approach, -V, V);
      // The envelope: |a| <= A, and v + a dt within [-V, V]. A speed already
      // beyond V (an initial state) is brought back at A.
      double lo = std::max(-A, (-V - v[i]) / dt_);
      double hi = std::min(A, (V - v[i]) / dt_);
      if (lo > hi) lo = hi = v[i] > 0 ? -A : A;
      a[i] = std::clamp((v_wanted - v[i]) / dt_, lo, hi);
    }
    for (int i = axes_; i < 3; ++i) {
      // Unsearched axes: the recording itself.
      p[i] = base_position_[t][i];
      v[i] = base_velocity_[t][i];
      a[i] = recorded_acceleration_[t][i];
    }
    auto& row = m.rows[t];
    set(row.mutable_position(), p);
    set(row.mutable_velocity(), v);
    set(row.mutable_acceleration(), a);
    m.max_deviation =
        std::max(m.max_deviation, (p - base_position_[t]).head(axes_).norm());
    for (int i = 0; i < axes_; ++i)
      m.workspace_excess = std::max(
          {m.workspace_excess, box_min_[i] - p[i], p[i] - box_max_[i]});
    p += v * dt_ + 0.5 * a * dt_ * dt_;
    v += a * dt_;
  }
  return m;
}

}  // namespace bis::host
