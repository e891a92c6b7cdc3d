#include "certify/feasibility.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace bis::host {

void observed_acceleration_set(const Vec3& v, double dt,
                               const HumanBound& bound, int dim, Vec3* lo,
                               Vec3* hi) {
  *lo = Vec3::Zero();
  *hi = Vec3::Zero();
  const double a = bound.acceleration, s = bound.speed;
  for (int i = 0; i < dim && i < 3; ++i) {
    // v_prev = v - a dt must lie in [-s, s].
    (*lo)[i] = std::max(-a, (v[i] - s) / dt);
    (*hi)[i] = std::min(a, (v[i] + s) / dt);
    if ((*lo)[i] > (*hi)[i]) (*lo)[i] = (*hi)[i] = 0.0;
  }
}

FeasibilityProbe::FeasibilityProbe(const Plugin& robot,
                                   const ParamSet& robot_params,
                                   const Plugin& controller,
                                   const ParamSet& controller_params, double dt,
                                   double length_scale, const HumanBound& bound)
    : robot_(robot, robot_params, dt),
      controller_(controller, controller_params),
      dt_(dt),
      bound_(bound),
      dim_(robot_.planar() ? 2 : 3) {
  if (!(dt > 0)) throw std::invalid_argument("frame period: expected > 0");
  if (bound.radius > 0)
    slot_ = robot_.add_obstacle(ObstacleShape::sphere(bound.radius));
  call_.length_scale = length_scale;
  call_.u0 = VecN::Zero(robot_.control_dim());
}

const bis_control_output& FeasibilityProbe::ask(const VecN& x, const Vec3& p,
                                                const Vec3& v, const Vec3& a) {
  const PairTarget target{slot_, p, v, a};
  robot_.measure_pairs(x, &target, 1, &pair_);
  // The reference does not enter the constraint; a u0 inside the box keeps
  // every method on its ordinary path.
  call_.u0 = robot_.clip_control(VecN::Zero(robot_.control_dim()));
  prepare_call(robot_, x, dt_, &pair_.pair, 1, &call_);
  controller_.compute_control(call_.input, call_.output);
  ++calls_;
  return call_.output;
}

Feasibility FeasibilityProbe::evaluate(const VecN& x, const Vec3& p,
                                       const Vec3& v) {
  Feasibility f;
  const bis_control_output& zero = ask(x, p, v, Vec3::Zero());
  f.distance = pair_.pair.distance;
  f.phi = zero.phi;
  f.slack = zero.slack;
  f.enforced = zero.active_constraints > 0;
  f.solved = zero.solver_status != BIS_SOLVER_NOT_RUN;
  if (!f.enforced) return f;
  const double lf0 = zero.lf_phi;
  const int nu = robot_.control_dim();
  const VecN lg = call_.lg.head(nu);
  // d L_f phi / d a_i, measured with a step of the bound's size (L_f phi
  // is affine in a, so the step's size changes only the rounding).
  const double step = bound_.acceleration > 0 ? bound_.acceleration : 1.0;
  Vec3 c = Vec3::Zero();
  for (int i = 0; i < dim_; ++i) {
    const bis_control_output& o = ask(x, p, v, step * Vec3::Unit(i));
    c[i] = (o.lf_phi - lf0) / step;
  }
  Vec3 lo, hi;
  observed_acceleration_set(v, dt_, bound_, dim_, &lo, &hi);
  for (int i = 0; i < dim_; ++i)
    f.worst_acceleration[i] = c[i] >= 0 ? hi[i] : lo[i];
  const double predicted = lf0 + c.dot(f.worst_acceleration);
  const bis_control_output& worst = ask(x, p, v, f.worst_acceleration);
  const double scale = 1.0 + std::abs(lf0) + std::abs(predicted) +
                       std::abs(f.slack) +
                       c.cwiseAbs().sum() * bound_.acceleration;
  if (std::abs(worst.lf_phi - predicted) > 1e-7 * scale ||
      worst.slack != f.slack || worst.active_constraints == 0)
    throw std::invalid_argument(
        "controller '" + std::string(controller_.plugin().name()) +
        "': its constraint is not affine in the human's acceleration (L_f "
        "phi " +
        std::to_string(worst.lf_phi) + " where " + std::to_string(predicted) +
        " was expected), which the certifier's closed form needs");
  // The best control: each channel at the end of its box that lowers
  // phi_dot the most; an unbounded channel that moves phi_dot makes any
  // constraint satisfiable.
  double best = 0.0, magnitude = 0.0;
  const VecN& u_min = robot_.u_min();
  const VecN& u_max = robot_.u_max();
  for (int j = 0; j < nu; ++j) {
    if (lg[j] == 0.0) continue;
    const double end = lg[j] > 0 ? u_min[j] : u_max[j];
    if (!std::isfinite(end)) {
      best = -INFINITY;
      break;
    }
    best += lg[j] * end;
    magnitude += std::abs(lg[j] * end);
  }
  f.violation = worst.lf_phi + best - f.slack;
  f.tolerance = 1e-9 * (scale + magnitude);
  return f;
}

}  // namespace bis::host
