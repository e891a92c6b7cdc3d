// pfm: the potential field method. When the safety index
// phi = d_min^2 - d^2 - k d_dot of a pair is >= 0, a repulsive Cartesian
// "force" -c1 grad_c phi (grad_c: the gradient with respect to [c_r; c_r_dot])
// is mapped into the control space as in BIS:
//   u = u0 + c1 g^T J^T (-grad_c phi)  ( = u0 - c1 L_g phi^T ).
// The paper maps it by one unit gradient step on
// |J (f + g u) - J g u0 + c1 grad_c phi|^2 / 2 from u = u0, which adds
// -(J g)^T J f; the two agree when (J g)^T J f = 0, as for the double
// integrators (balls, joint-space arms). This form is the one Theorem 1's
// alpha = mu - I_B c1 describes exactly on every model.
// Several pairs (one per human or obstacle): the corrections are summed.
// That is how potential fields generalise (Khatib 1986): the artificial
// potential of several obstacles is the sum of each one's, so its force,
// and the correction it maps to, is the sum of the per-obstacle ones; no
// pair's term depends on another's.
// Scaled worlds (bis::LengthParam): left at their defaults, d_min (m) and k
// (m s) follow the scenario's length_scale s. c1 does not: for a robot
// whose control is a Cartesian acceleration (m/s^2) it is 1/s^3 (grad_c phi
// is k n, m s, on c_r_dot), free of lengths; for a joint-space arm the J^T
// mapping adds the robot's Jacobian (m/rad) squared, the robot's size and
// not the world's.
#ifndef BIS_CONTROLLERS_PFM_PFM_HPP_
#define BIS_CONTROLLERS_PFM_PFM_HPP_

#include "bis/energy.hpp"
#include "bis/plugin.hpp"
#include "controllers/common/correction.hpp"

namespace bis::controllers {

class Pfm {
 public:
  static constexpr const char* kName = "pfm";
  static constexpr const char* kVersion = "1.0.0";
  static constexpr const char* kSummary =
      "Potential field method: repulsive Cartesian force mapped by g^T J^T.";
  static constexpr bis_param_decl kParams[] = {
      real_param("d_min", 2.0, 0.0, 50.0, "Safe distance of phi (m)."),
      real_param("k", 1.0, 0.0, 100.0, "Gain on d_dot in phi (m s)."),
      real_param("c1", 3.0, 0.0, 1000.0,
                 "Gain of the repulsive force -c1 grad_c phi."),
  };

  explicit Pfm(const Params& params)
      : d_min_(params, "d_min", 1),
        k_(params, "k", 1),
        c1_(params.real("c1")) {}

  void compute_control(const ControlInput& in, ControlOutput& out) {
    const double s = in.length_scale();
    apply_corrections(
        in, out, d_min_.at(s), k_.at(s), [&](int i, const EnergyTerms& e) {
          // Cartesian force, then J^T into the state space, then g^T.
          const Eigen::Matrix<double, 6, 1> force = -c1_ * e.grad_c;
          VecN state_force(in.state_dim());
          state_force.noalias() = in.jacobian(i).transpose() * force;
          VecN du(in.control_dim());
          du.noalias() = in.g.transpose() * state_force;
          return du;
        });
  }

 private:
  LengthParam d_min_, k_;
  double c1_;
};

}  // namespace bis::controllers

#endif  // BIS_CONTROLLERS_PFM_PFM_HPP_
