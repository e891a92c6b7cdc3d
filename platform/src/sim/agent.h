// A simulated agent: a model plugin instance with its true state, its
// estimator, its goals and its collision geometry. The robot and an
// interactive human are both agents.
#ifndef BIS_HOST_SIM_AGENT_H_
#define BIS_HOST_SIM_AGENT_H_

#include <Eigen/Core>
#include <array>
#include <vector>

#include "bis/plugin.hpp"
#include "bis/scenario.pb.h"
#include "geometry/closest_points.h"
#include "loader/instances.h"
#include "sim/kalman_filter.h"
#include "sim/random_stream.h"

namespace bis::host {

/// The active goal of an agent and the rule that advances it.
class GoalTracker {
 public:
  GoalTracker() = default;
  /// `planar`: z components are read as 0.
  GoalTracker(const google::protobuf::RepeatedPtrField<bis::v1::Goal>* goals,
              bool planar);
  /// Advances to the next goal (cyclically) when (p, v) is within the
  /// tolerances of the active one; returns whether it did.
  bool advance(const Vec3& position, const Vec3& velocity, double distance,
               double speed);
  const Vec3& position() const { return position_; }
  const Vec3& velocity() const { return velocity_; }

 private:
  void load();
  const google::protobuf::RepeatedPtrField<bis::v1::Goal>* goals_ = nullptr;
  bool planar_ = false;
  int index_ = 0;
  Vec3 position_ = Vec3::Zero();
  Vec3 velocity_ = Vec3::Zero();
};

/// One robot-obstacle pair with the buffers its ABI view points into.
struct PairRecord {
  bis_obstacle_pair pair{};
  std::array<double, 6 * bis::kMaxDim> jacobian{};
  std::array<double, 6> obstacle_state{};
};

/// What a pair is measured against: an obstacle slot of the agent (see
/// SimAgent::add_obstacle) at a centre with its velocity and acceleration.
struct PairTarget {
  int slot = 0;
  Vec3 center = Vec3::Zero();
  Vec3 velocity = Vec3::Zero();
  Vec3 acceleration = Vec3::Zero();
};

class SimAgent {
 public:
  SimAgent(const Plugin& plugin, const ParamSet& params, double dt);

  /// Sets the true state (and leaves the estimator to the first measurement).
  void set_state(const VecN& x) { x_ = x; }
  /// Measures the true state with noise and, when `estimate`, updates the
  /// estimate; the first such call initialises the filter (x_est0 = first
  /// measurement). Without `estimate` (nobody reads it: controllers on the
  /// true state) only the measurement is drawn. `noise_scale`: the noise
  /// drawn has noise_scale x measurement_sigma while the filter assumes
  /// measurement_sigma (a sensor noisier than its model).
  void measure(RandomStream& rng, double measurement_sigma,
               double control_sigma, bool estimate = true,
               double noise_scale = 1.0);
  /// Applies u plus control noise for one frame (RK4 with u held), then
  /// clips to the state limits and projects onto the admissible set. With
  /// `actuated`, the actuators apply that instead of u (actuation faults),
  /// while the estimator still predicts with the command u.
  void apply(const VecN& u, RandomStream& rng, double control_sigma,
             const VecN* actuated = nullptr);
  /// Adds an obstacle shape that pairs can be measured against and returns
  /// its slot. Slot 0 is always there: a point (a sphere of radius 0).
  int add_obstacle(const ObstacleShape& shape);
  /// Measures the pairs between this agent's bodies at state `x` and each
  /// target (the body poses are computed once for all of them).
  void measure_pairs(const VecN& x, const PairTarget* targets, int count,
                     PairRecord* out);
  /// The pair between this agent's bodies at state `x` and a point at
  /// `center` moving with `velocity` and `acceleration` (slot 0).
  void measure_pair(const VecN& x, const Vec3& center, const Vec3& velocity,
                    const Vec3& acceleration, PairRecord* out);
  /// x_dot = f(x) + g(x) u at x, in f and g.
  void dynamics(const VecN& x, VecN* f, MatN* g);
  /// Whether the model declares a control metric (ABI 1.1).
  bool has_control_metric() const { return model_.has_control_metric(); }
  /// The model's n_u x n_u control metric at x, in q (fixed capacity: no
  /// allocation); only when has_control_metric().
  void control_metric(const VecN& x, MatN* q);
  /// Clips u to the control limits.
  VecN clip_control(const VecN& u) const;
  /// End-effector position and velocity at x.
  void end_effector(const VecN& x, Vec3* position, Vec3* velocity);

  RobotModel& model() { return model_; }
  const RobotModel& model() const { return model_; }
  const VecN& state() const { return x_; }
  const VecN& estimate() const { return filter_.mean(); }
  const VecN& last_measurement() const { return measurement_; }
  int state_dim() const { return nx_; }
  int control_dim() const { return nu_; }
  bool planar() const { return model_.description().workspace_dim == 2; }
  /// The model's state limits (+-inf where none).
  const VecN& x_min() const { return x_min_; }
  const VecN& x_max() const { return x_max_; }
  const VecN& u_min() const { return u_min_; }
  const VecN& u_max() const { return u_max_; }
  GoalTracker& goals() { return goals_; }
  /// The model's collision bodies.
  const std::vector<bis_body>& bodies() const { return bodies_; }
  /// The bodies' poses at x, in poses (body_count entries; no allocation
  /// once sized).
  void body_poses(const VecN& x, std::vector<bis_segment>* poses);

 private:
  void clip_state(VecN* x) const;
  // One RK4 step with u held; `have_f_g`: f_ and g_ hold f and g at *x.
  void rk4(VecN* x, const VecN& u, bool have_f_g = false);

  RobotModel model_;
  double dt_;
  int nx_, nu_;
  uint64_t angular_;
  VecN x_, measurement_, u_last_;
  VecN x_min_, x_max_, u_min_, u_max_;
  KalmanFilter filter_;
  bool filter_ready_ = false;
  std::vector<bis_body> bodies_;
  std::vector<bis_segment> poses_;
  std::vector<ClosestPointQuery> queries_;  // one per obstacle slot
  GoalTracker goals_;
  // Scratch buffers: nothing is allocated per frame.
  VecN f_, k1_, k2_, k3_, k4_, tmp_;
  MatN g_, jac_, a_, b_;
  // The F and g that a_ and b_ were discretized from.
  MatN jac_used_, g_used_;
  bool discretized_ = false;
};

}  // namespace bis::host

#endif  // BIS_HOST_SIM_AGENT_H_
