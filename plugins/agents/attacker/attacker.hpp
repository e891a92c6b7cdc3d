// attacker: a closed-loop human that pursues the robot inside the
// plausibility envelope of docs/worst-case.md ("The attacker").
//
// The human is a ball (2 or 3 dimensions). With s the scenario's
// length_scale, V = 2 s (m/s) and A = 4 s (m/s^2) the envelope's per-axis
// bounds, and dir(e) = e / max_i |e_i| (largest component +-1; 0 if e = 0):
//   goal:     e_g = goal_position - position
//             v_g = goal_velocity + min(V, sqrt(A |e_g|)) dir(e_g)
//             (head for the goal, braking with A/2 to arrive: a walker)
//   pursuit:  q   = c_r + lead_time c_r_dot   (the robot's point nearest to
//                                               the human, predicted)
//             v_p = V dir(q - position)        (full speed at it, no braking:
//                                               it means to hit)
//   v_des = aggressiveness v_p + (1 - aggressiveness) v_g
//   a     = k (v_des - velocity),  k = min(gain, 1/dt)
//                                              (PD-like: proportional on the
//                                               velocity error, and through
//                                               v_g on the goal distance; k
//                                               at most 1/dt, which removes
//                                               the error in one frame, so
//                                               the loop never overshoots)
// and a is finally clipped per axis to the envelope: |a_i| <= A and
// |velocity_i + a_i dt| <= V, so that the frame's acceleration and the next
// speed are plausible (bis::clip_to_envelope). With gain >= 1/dt the
// pursuit is bang-bang: A toward the target until V, then V (along the
// largest axis of the line to it; the others in proportion). The input of
// ABI 1.2 gives c_r and its velocity (the robot's body point velocity); from
// an older host, which tells no robot, the attacker is a goal-seeker
// whatever its aggressiveness. The standard normals are not used: the
// attacker is deterministic given the world. Units: m, s, m/s, m/s^2.
#ifndef BIS_AGENTS_ATTACKER_ATTACKER_HPP_
#define BIS_AGENTS_ATTACKER_ATTACKER_HPP_

#include <Eigen/Core>
#include <algorithm>
#include <cmath>

#include "bis/envelope.hpp"
#include "bis/plugin.hpp"

namespace bis::agents {

class Attacker {
 public:
  static constexpr const char* kName = "attacker";
  static constexpr const char* kVersion = "1.0.0";
  static constexpr const char* kSummary =
      "A radical human: pursues the robot's nearest point at full speed "
      "inside the plausibility envelope (docs/worst-case.md).";
  static constexpr bis_param_decl kParams[] = {
      real_param("gain", 20.0, 0.0, 1e4,
                 "Gain on the velocity error (1/s), at most 1/frame_period "
                 "in effect; from there on the pursuit is bang-bang."),
      real_param("lead_time", 0.5, 0.0, 100.0,
                 "How far ahead the robot's point is predicted, at its "
                 "current velocity (s)."),
      real_param("aggressiveness", 1.0, 0.0, 1.0,
                 "0: a goal-seeker that ignores the robot; 1: pure pursuit; "
                 "between: the desired velocities blended."),
  };

  explicit Attacker(const Params& params)
      : gain_(params.real("gain")),
        lead_time_(params.real("lead_time")),
        aggressiveness_(params.real("aggressiveness")) {}

  /// The command of one frame, inside the envelope; components beyond
  /// dim() are zero.
  Vec3 act(const AgentInput& in) const {
    const double s = in.length_scale();
    const double big_v = kEnvelopeSpeed * s;
    const double big_a = kEnvelopeAcceleration * s;
    const Vec3 e_g = in.goal_position - in.position;
    Vec3 v_des =
        in.goal_velocity + std::min(big_v, std::sqrt(big_a * e_g.norm())) *
                               unit_max_component(e_g);
    if (in.has_robot() && aggressiveness_ > 0) {
      const Vec3 q =
          Vec3(in.robot_point()) + lead_time_ * Vec3(in.robot_point_velocity());
      Vec3 e_p = q - in.position;
      for (int i = in.dim(); i < 3; ++i) e_p[i] = 0;
      const Vec3 v_p = big_v * unit_max_component(e_p);
      v_des = aggressiveness_ * v_p + (1.0 - aggressiveness_) * v_des;
    }
    const double k = std::min(gain_, 1.0 / in.dt());
    return clip_to_envelope(k * (v_des - in.velocity), in.velocity, in.dt(), s,
                            in.dim());
  }

 private:
  // v scaled so that its largest component has magnitude 1; 0 for v = 0.
  static Vec3 unit_max_component(const Vec3& v) {
    const double largest = v.cwiseAbs().maxCoeff();
    return largest > 0.0 ? Vec3(v / largest) : Vec3::Zero();
  }

  double gain_;
  double lead_time_;
  double aggressiveness_;
};

}  // namespace bis::agents

#endif  // BIS_AGENTS_ATTACKER_ATTACKER_HPP_
