// The inner problem of a certificate: at one state of robot and human, is
// there a control in the box that satisfies the method's constraint
// against the worst human acceleration in the bound?
//
// The method is asked, through its ABI, exactly as the world loop asks it
// (the same pair measurement, the same input): it reports the constraint
// it enforces at its critical pair as phi_dot = L_f phi + L_g phi u <= xi
// (bis_control_output), and whether it enforced one. L_f phi depends on the
// human's acceleration a (the obstacle term) and on nothing else of it that
// the state does not fix; for every bundled method it is affine in a, so
// the worst human and the best control separate:
//   violation = max_a L_f phi(a) + min_{u in box} L_g phi u - xi,
// the first a corner of the one-frame acceleration set, the second
// sum_j min(L_g phi_j u_min_j, L_g phi_j u_max_j). The probe measures the
// coefficients of a by asking the method at a = 0 and at a unit step per
// axis, and checks the affinity at the worst a (a method whose L_f phi is
// not affine in a is refused, not mis-certified).
//
// With one human the world gives the controller one pair, so this is the
// whole constraint set: no LP is needed. "For every a there is a u" and
// "there is a u for every a" are then the same question (the terms
// separate).
#ifndef BIS_HOST_CERTIFY_FEASIBILITY_H_
#define BIS_HOST_CERTIFY_FEASIBILITY_H_

#include <vector>

#include "bis/plugin.hpp"
#include "loader/instances.h"
#include "sim/agent.h"
#include "sim/control_call.h"

namespace bis::host {

/// The human the constraint must hold against (in the scenario's units):
/// per workspace axis |v_i| <= speed, |a_i| <= acceleration.
struct HumanBound {
  double speed = 2.0;
  double acceleration = 4.0;
  double radius = 0.0;  ///< the human's sphere (m)
};

/// The acceleration a human may have had over the frame that brought it to
/// velocity v (what ground-truth estimation tells the robot): |a_i| <= A
/// and |v_i - a_i dt| <= V, per axis i < dim; [lo_i, hi_i] contains 0
/// whenever |v_i| <= V.
void observed_acceleration_set(const Vec3& v, double dt,
                               const HumanBound& bound, int dim, Vec3* lo,
                               Vec3* hi);

/// What the method says at one state, and the verdict of the inner problem.
struct Feasibility {
  bool enforced = false;  ///< the method enforced a constraint here
  /// It ran a solver (solver status other than NOT_RUN): a method that
  /// intervenes without one (a correction law) has no constraint to meet.
  bool solved = false;
  double distance = 0;   ///< surface to surface (m)
  double phi = 0;        ///< the reported energy at the critical pair
  double slack = 0;      ///< xi
  double violation = 0;  ///< > tolerance: no control in the box suffices
  double tolerance = 0;  ///< rounding scale of violation
  Vec3 worst_acceleration = Vec3::Zero();
  bool infeasible() const { return enforced && violation > tolerance; }
};

/// One robot model and one controller instance, asked at chosen states.
class FeasibilityProbe {
 public:
  FeasibilityProbe(const Plugin& robot, const ParamSet& robot_params,
                   const Plugin& controller, const ParamSet& controller_params,
                   double dt, double length_scale, const HumanBound& bound);

  /// The inner problem at robot state x (used as given: call
  /// project_state first) with the human's centre at p moving at v.
  Feasibility evaluate(const VecN& x, const Vec3& p, const Vec3& v);

  /// The method's energy (phi) at x against a human at p moving at v
  /// (its acceleration 0): what it would call safe (<= 0) or not.
  double phi(const VecN& x, const Vec3& p, const Vec3& v) {
    return ask(x, p, v, Vec3::Zero()).phi;
  }

  SimAgent& robot() { return robot_; }
  int workspace_dim() const { return dim_; }
  double dt() const { return dt_; }
  const HumanBound& bound() const { return bound_; }
  /// Controller calls made so far.
  long calls() const { return calls_; }

 private:
  // One call of the controller with the human's acceleration a.
  const bis_control_output& ask(const VecN& x, const Vec3& p, const Vec3& v,
                                const Vec3& a);

  SimAgent robot_;
  Controller controller_;
  double dt_;
  HumanBound bound_;
  int dim_;
  int slot_ = 0;
  PairRecord pair_;
  ControlCall call_;
  long calls_ = 0;
};

}  // namespace bis::host

#endif  // BIS_HOST_CERTIFY_FEASIBILITY_H_
