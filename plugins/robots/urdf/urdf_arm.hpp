// A serial arm read from a URDF file (see urdf_chain.hpp for how the file
// is read).
//
// State x = (q, q_dot) of the chain's n movable, unlocked joints, base to
// tip (rad or m, rad/s or m/s); control u = their accelerations. Joint-space
// double integrator as arm4dof: f(x) = (q_dot, 0), g(x) = (0; I). The base
// link sits at (base_x, base_y, base_z) in the world, unrotated; a locked
// joint (bit i of locked_joints for the chain's i-th movable joint) is held
// at its initial position and is not part of the state.
//
// Kinematics are computed here in Eigen rather than with KDL's solvers: per
// frame without allocation (fixed capacity), cached for the state a frame
// asks about several times, and with the derivative of the point velocity
// J(q) q_dot with respect to q that h' needs and KDL does not offer. With
// joint i's world axis z_i and origin o_i, a material point c of a body on
// a link below joint i moves with w_i = z_i x (c - o_i) (revolute) or z_i
// (prismatic) per unit rate, v = sum_i q_dot_i w_i, and
//   dv/dq_i = [i revolute] z_i x S_i + Omega_i x w_i,
//   S_i = sum_{j >= i} q_dot_j w_j,  Omega_i = sum_{j < i, revolute} q_dot_j
//   z_j
// (the derivative of z_j x r_j by q_i is z_i x (z_j x r_j) for j >= i, by
// Jacobi's identity, and z_j x w_i for j < i). tests/robots check it, with
// everything else, against finite differences and against KDL.
//
// Limits: the file's (see urdf_chain.hpp), each a parameter. project_state
// scales the joint rates by speed_scale_factor until the end-effector speed
// is at most max_end_effector_speed (as arm4dof). The reference controller
// is arm4dof's: u = k J^T (goal - p_ee) - kv q_dot, far and near gains
// switching at reference_switch_distance. The control metric (ABI 1.1) is
// arm4dof's too: J^T J of the end-effector position Jacobian.
//
// Default reference gains: from the arm's own reach and limits, not from
// any world (ReferenceGains). With e = goal - p_ee, the end effector obeys
// p_ddot = k J J^T e - kv p_dot (+ J_dot q_dot): along a direction in which
// the joints' lever arm is r (J J^T's eigenvalue r^2) a spring of stiffness
// k r^2 with damping kv. Quantities:
//  - R, the chain's reach: the sum of the joint offsets from the first
//    unlocked movable joint to the tip (fixed joints included), the largest
//    lever arm any joint has (1 m when it is 0, a prismatic-only chain,
//    whose Jacobian columns are unit axes); prismatic travel is not counted;
//  - omega = a / v = min_i a_i / v_i over the unlocked joints, a_i and v_i
//    joint i's acceleration and speed limits (a, v: the joint with the
//    least ratio): 1 / omega is the time the slowest joint takes to reach
//    its full speed, the fastest response it can follow.
// The rule: near the goal the spring is critically damped, at frequency
// omega, at the lever arm r = R / 2, the middle of the range 0..R of the
// lever arms: k = omega^2 / r^2, near kv = 2 omega. The stiffest direction
// (lever arm R) then has damping ratio 1/2 (overshoot below 17%) and a
// direction of lever arm R / 4 still converges at rate omega / 8 (a design
// critically damped at R would have it at omega / 32: a crawl). The switch
// distance is where the spring's pull k r e at lever arm r reaches the
// acceleration limit a = omega v: d = a / (k r) = r v / omega. Beyond it the
// pull saturates, and the far damping kv = omega (far k = near k) lets the
// joint cruise at its speed limit v there: k r d / kv = v. For arm4dof (R
// 11 m, a pi, v pi/4: omega 4) the rule gives d 1.1 m, k 0.53, kv 8 and 4,
// against the paper's hand-set 2 m, 0.1 to 0.2, 2 and 1. The rule uses the
// limits as given: a given acceleration or speed limit changes the default
// gains with it; a given gain is used as given.
//
// point_jacobian: the world point is projected onto its body's segment
// (clamped); on body 0 the point stays at least min_base_offset from the
// segment's first end, as on arm4dof's link 1 (body 0 is the first link's
// body when the base link has no collision geometry, as in arm4dof written
// as URDF; on the bundled arms it is the static base, and the rule does not
// matter there: a static body's Jacobian is zero).
#ifndef BIS_ROBOTS_URDF_URDF_ARM_HPP_
#define BIS_ROBOTS_URDF_URDF_ARM_HPP_

#include <Eigen/Geometry>
#include <array>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "bis/plugin.hpp"
#include "robots/common/segment.hpp"
#include "robots/urdf/urdf_chain.hpp"

namespace bis::robots {

class UrdfArm : public RobotModel<Eigen::Dynamic, Eigen::Dynamic> {
 public:
  /// Movable joints a URDF robot declares parameters for (5 each, beside
  /// kGlobalParams, within Params' 64).
  static constexpr int kMaxJoints = 8;
  static constexpr int kGlobalParams = 15;
  /// Joints of a chain, fixed ones included.
  static constexpr int kMaxChainJoints = 31;

  /// The parameter declarations of a file's robot (written to `decls`,
  /// whose strings live in `strings`).
  static void declare_params(
      const UrdfFile& file, std::vector<bis_param_decl>* decls,
      std::vector<std::unique_ptr<std::string>>* strings);

  UrdfArm(const UrdfFile& file, const Params& params);

  /// The default reference gains of a chain (see the header comment).
  struct ReferenceGains {
    double switch_distance, gain, far_kv, near_kv;
  };
  /// reach: R (m); acceleration, speed: a and v of the joint with the
  /// least a / v (omega = a / v).
  static ReferenceGains reference_gains(double reach, double acceleration,
                                        double speed);
  /// R of the chain's joints from the first one that `moves` says moves.
  static double chain_reach(const std::vector<UrdfJoint>& joints,
                            const std::vector<bool>& moves);

  int state_dim() const { return 2 * n_; }
  int control_dim() const { return n_; }
  int workspace_dim() const { return 3; }
  int body_count() const { return static_cast<int>(bodies_.size()); }
  void bodies(bis_body* out) const;
  State initial_state() const { return initial_state_; }
  void limits(State& x_min, State& x_max, Control& u_min, Control& u_max) const;
  // The SDK hands these three outputs over as the host's own buffers.
  void dynamics(const State& x, Eigen::Ref<Eigen::VectorXd> f,
                Eigen::Ref<Eigen::MatrixXd> g) const;
  void dynamics_jacobian(const State& x, const Control& u,
                         Eigen::Ref<Eigen::MatrixXd> a) const;
  void project_state(State& x) const;
  void body_poses(const State& x, bis_segment* poses) const;
  void point_jacobian(const State& x, int body, const Vec3& world_point,
                      Vec3& velocity,
                      Eigen::Ref<Eigen::MatrixXd> jacobian) const;
  void end_effector(const State& x, Vec3& position, Vec3& velocity) const;
  void control_metric(const State& x, Metric& metric) const;
  Control reference_control(const State& x, const Vec3& goal_position,
                            const Vec3& goal_velocity) const;

 private:
  struct Step {  // one joint of the chain
    Eigen::Isometry3d origin;
    Vec3 axis;
    int index = -1;  // state index; -1: fixed or locked
    bool prismatic = false;
    // The axis is +-e_k (k = 0, 1, 2; -1: another axis): a rotation about
    // it only mixes two columns of the frame (what URDF files mostly have).
    int coordinate_axis = -1;
    double locked = 0.0;  // the position of a locked joint
  };
  struct Body {
    int link = 0;  // 0: base; k: the child of step k-1
    bool sphere = false;
    Vec3 a, b;
    double radius = 0;
  };
  // World frames of the links and the joints' world axes and origins at one
  // state.
  struct Pose {
    State q;
    bool valid = false;
    std::array<Eigen::Isometry3d, kMaxChainJoints + 1> link;
    std::array<Vec3, kMaxChainJoints> axis, origin;
  };
  const Pose& pose(const State& x) const;
  // c's velocity per unit rate of each movable joint above `link` (columns
  // of the n state joints; zero for the others).
  void point_rates(
      const Pose& p, int link, const Vec3& c,
      Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, kMaxDim>& w) const;
  Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, kMaxDim> end_effector_jacobian(
      const State& x) const;
  void segment(const Pose& p, int body, Vec3& a, Vec3& b) const;

  int n_ = 0;
  Vec3 base_;
  std::vector<Step> steps_;
  std::vector<Body> bodies_;
  State initial_state_, x_min_, x_max_;
  Control u_min_, u_max_;
  double max_end_effector_speed_, speed_scale_factor_, min_base_offset_;
  double switch_distance_, far_gain_, far_kv_, near_gain_, near_kv_;
  mutable std::array<Pose, 2> cache_;  // the last two states asked about
  mutable int next_ = 0;
};

}  // namespace bis::robots

#endif  // BIS_ROBOTS_URDF_URDF_ARM_HPP_
