/// \file
/// A controller's view of one frame: bis::ControlInput (the host's buffers,
/// read-only) and bis::ControlOutput (the control and the unified-framework
/// diagnostics it reports), typed over the ABI's structs, which stay the
/// host's.
#ifndef BIS_CONTROL_HPP_
#define BIS_CONTROL_HPP_

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>

#include "bis/params.hpp"
#include "bis/plugin_abi.h"
#include "bis/types.hpp"

namespace bis {

namespace detail {
template <class T>
struct ControllerAdapter;
}  // namespace detail

/// One robot-obstacle pair seen from C++ (see bis_obstacle_pair for the
/// fields' meaning), valid while the input is.
class ObstaclePair {
 public:
  /// A view of the host's pair p of an input with n_x = state_dim.
  ObstaclePair(const bis_obstacle_pair& p, int state_dim)
      : p_(&p), state_dim_(state_dim) {}
  /// d = |c_r - c_o| (m).
  double distance() const { return p_->distance; }
  /// d_dot (m/s).
  double distance_rate() const { return p_->distance_rate; }
  /// c_r, the robot's closest point (world, m).
  Eigen::Map<const Vec3> robot_point() const {
    return Eigen::Map<const Vec3>(p_->robot_point);
  }
  /// c_r_dot (m/s).
  Eigen::Map<const Vec3> robot_point_velocity() const {
    return Eigen::Map<const Vec3>(p_->robot_point_velocity);
  }
  /// c_o, the obstacle's closest point (world, m).
  Eigen::Map<const Vec3> obstacle_point() const {
    return Eigen::Map<const Vec3>(p_->obstacle_point);
  }
  /// c_o_dot (m/s).
  Eigen::Map<const Vec3> obstacle_point_velocity() const {
    return Eigen::Map<const Vec3>(p_->obstacle_point_velocity);
  }
  /// c_o_ddot as estimated (m/s^2; 0 when unknown).
  Eigen::Map<const Vec3> obstacle_point_acceleration() const {
    return Eigen::Map<const Vec3>(p_->obstacle_point_acceleration);
  }
  /// The robot body that holds c_r.
  int body() const { return static_cast<int>(p_->body); }
  /// Whether the host gave the pair's Jacobian.
  bool has_jacobian() const { return p_->jacobian != nullptr; }
  /// d[c_r; c_r_dot]/dx, 6 x n_x; only when has_jacobian().
  ConstMatMap jacobian() const {
    return ConstMatMap(p_->jacobian, 6, state_dim_);
  }
  /// The obstacle's state as the robot sees it (its centre's position, then
  /// velocity); empty when the host gave none.
  ConstVecMap obstacle_state() const {
    return ConstVecMap(p_->obstacle_state, p_->obstacle_state == nullptr
                                               ? 0
                                               : p_->obstacle_state_dim);
  }

 private:
  const bis_obstacle_pair* p_;
  int state_dim_;
};

/// The controller's input seen from C++ (maps over the host's buffers,
/// valid during compute_control). See bis_control_input for the fields.
class ControlInput {
 public:
  /// Maps over in's buffers; the wrapper makes it (tests may too).
  explicit ControlInput(const bis_control_input& in)
      : x(in.x, in.state_dim),
        u0(in.u0, in.control_dim),
        f(in.f, in.state_dim),
        g(in.g, in.state_dim, in.control_dim),
        u_min(in.u_min, in.control_dim),
        u_max(in.u_max, in.control_dim),
        in_(&in) {}
  /// \var x
  /// The estimated robot state, n_x.
  /// \var u0
  /// The reference control, n_u.
  /// \var f
  /// f(x), n_x.
  ConstVecMap x, u0, f;
  ConstMatMap g;  ///< g(x), n_x x n_u
  /// \var u_min
  /// Lower control limits, n_u (-inf where none).
  /// \var u_max
  /// Upper control limits, n_u (+inf where none).
  ConstVecMap u_min, u_max;
  /// Frame period (s).
  double dt() const { return in_->dt; }
  /// n_x.
  int state_dim() const { return static_cast<int>(in_->state_dim); }
  /// n_u.
  int control_dim() const { return static_cast<int>(in_->control_dim); }
  /// Number of pairs, at least 1: one per human or obstacle.
  int pair_count() const { return static_cast<int>(in_->pair_count); }
  /// Pair i, 0 <= i < pair_count(); pair 0 is the nearest.
  ObstaclePair pair(int i) const {
    return ObstaclePair(in_->pairs[i], state_dim());
  }
  /// The 6 x n_x Jacobian d[c_r; c_r_dot]/dx of pair i.
  ConstMatMap jacobian(int i) const {
    return ConstMatMap(in_->pairs[i].jacobian, 6, in_->state_dim);
  }
  /// Whether the host gave the buffers a method reads: u0, f, g and the
  /// pairs with their Jacobians, and the control limits when needs_limits.
  bool complete(bool needs_limits) const {
    if (in_->u0 == nullptr || in_->f == nullptr || in_->g == nullptr ||
        in_->pairs == nullptr)
      return false;
    if (needs_limits && (in_->u_min == nullptr || in_->u_max == nullptr))
      return false;
    for (uint32_t i = 0; i < in_->pair_count; ++i)
      if (in_->pairs[i].jacobian == nullptr) return false;
    return true;
  }
  /// Whether the robot model declared a control metric (ABI 1.1; a 1.0
  /// host's shorter input has none).
  bool has_metric() const {
    return covers(offsetof(bis_control_input, metric) + sizeof(in_->metric)) &&
           in_->metric != nullptr;
  }
  /// The model's n_u x n_u control metric; only when has_metric().
  ConstMatMap metric() const {
    return ConstMatMap(in_->metric, in_->control_dim, in_->control_dim);
  }
  /// The scenario's length_scale (ABI 1.2; 1 from an older host).
  double length_scale() const {
    return covers(offsetof(bis_control_input, length_scale) +
                  sizeof(in_->length_scale))
               ? in_->length_scale
               : 1.0;
  }

 private:
  bool covers(std::size_t end) const { return in_->struct_size >= end; }
  const bis_control_input* in_;
};

/// bis_control_output::solver_status as a type.
enum class SolverStatus : int32_t {
  kNotRun = BIS_SOLVER_NOT_RUN,        ///< the method ran no solver
  kOptimal = BIS_SOLVER_OPTIMAL,       ///< the solver found its optimum
  kInfeasible = BIS_SOLVER_INFEASIBLE  ///< no control meets the constraints
};

/// The controller's output seen from C++: u and L_g phi as vectors, the
/// other unified-framework quantities through typed setters (the host's
/// struct stays the host's). Before compute_control the wrapper sets u to u0
/// and every diagnostic to zero (status kNotRun), so a controller writes only
/// what it changes. See bis_control_output for their meaning.
class ControlOutput {
 public:
  /// Maps over out's u and lg_phi (control_dim entries); the wrapper makes
  /// it (tests may too).
  ControlOutput(bis_control_output& out, int control_dim)
      : u(out.u, control_dim), lg_phi(out.lg_phi, control_dim), out_(&out) {}
  Eigen::Map<Eigen::VectorXd> u;       ///< the control, n_u
  Eigen::Map<Eigen::VectorXd> lg_phi;  ///< L_g phi at the critical pair, n_u

  /// The energy at the critical pair: its index into the input's pairs, phi,
  /// L_f phi, L_g phi (n_u) and the slack xi of phi_dot <= xi (0 for methods
  /// without one).
  template <class Lg>
  void set_energy(int critical_pair, double phi, double lf_phi, const Lg& lg,
                  double slack = 0.0) {
    set_critical_pair(critical_pair);
    set_phi(phi);
    set_lf_phi(lf_phi);
    lg_phi = lg;
    set_slack(slack);
  }
  /// phi at the critical pair.
  void set_phi(double phi) { out_->phi = phi; }
  /// L_f phi at the critical pair.
  void set_lf_phi(double lf_phi) { out_->lf_phi = lf_phi; }
  /// The slack xi of phi_dot <= xi.
  void set_slack(double slack) { out_->slack = slack; }
  /// The index of the pair the diagnostics describe (the host refuses one
  /// beyond the input's pairs).
  void set_critical_pair(int pair) {
    out_->critical_pair = static_cast<uint32_t>(pair);
  }
  /// Whether u differs from u0 by the method's rule.
  void set_intervened(bool intervened) { out_->intervened = intervened; }
  /// The constraints the method enforced this frame (diagnostic).
  void set_active_constraints(int count) {
    out_->active_constraints = static_cast<uint32_t>(count);
  }
  /// How the method's solver ended (the host counts kInfeasible frames).
  void set_solver_status(SolverStatus status) {
    out_->solver_status = static_cast<int32_t>(status);
  }

  /// phi as set so far.
  double phi() const { return out_->phi; }
  /// L_f phi as set so far.
  double lf_phi() const { return out_->lf_phi; }
  /// The slack as set so far.
  double slack() const { return out_->slack; }
  /// The critical pair as set so far.
  int critical_pair() const { return static_cast<int>(out_->critical_pair); }
  /// Whether set_intervened(true) was called.
  bool intervened() const { return out_->intervened != 0; }
  /// The active constraints as set so far.
  int active_constraints() const {
    return static_cast<int>(out_->active_constraints);
  }
  /// The solver status as set so far.
  SolverStatus solver_status() const {
    return static_cast<SolverStatus>(out_->solver_status);
  }

 private:
  template <class T>
  friend struct detail::ControllerAdapter;
  // Zeroes the diagnostics and sets u to u0 (the wrapper, before the call).
  void reset(const ControlInput& in) {
    u = in.u0;
    lg_phi.setZero();
    out_->phi = out_->lf_phi = out_->slack = 0.0;
    out_->critical_pair = 0;
    out_->intervened = 0;
    out_->active_constraints = 0;
    out_->solver_status = BIS_SOLVER_NOT_RUN;
  }
  bis_control_output* out_;
};

}  // namespace bis

#endif  // BIS_CONTROL_HPP_
