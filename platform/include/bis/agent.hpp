/// \file
/// An agent policy's view of one frame (bis::AgentInput): its own ball's
/// state and goal, and since ABI 1.2 the robot and the world's other
/// entities as they truly are.
#ifndef BIS_AGENT_HPP_
#define BIS_AGENT_HPP_

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>

#include "bis/plugin_abi.h"
#include "bis/types.hpp"

namespace bis {

/// Another entity of the agent's world (see bis_neighbour).
struct Neighbour {
  Vec3 position = Vec3::Zero();  ///< its centre (m)
  Vec3 velocity = Vec3::Zero();  ///< its centre's velocity (m/s)
  double radius = 0;             ///< radius of a sphere about it holding it
  bool is_human = true;          ///< a human, else an obstacle
};

/// The agent's input seen from C++. The ball's vectors have dim() entries
/// and zeros beyond; the 1.2 fields read as absent (no robot, no
/// neighbours, length scale 1) from an older host.
class AgentInput {
 public:
  /// Copies the ball's vectors out of in (3 entries each, zero beyond dim)
  /// and keeps in for the rest; the wrapper makes it (tests may too).
  explicit AgentInput(const bis_agent_input& in) : in_(&in) {
    const int n = dim();
    for (int i = 0; i < n; ++i) {
      position[i] = in.position[i];
      velocity[i] = in.velocity[i];
      goal_position[i] = in.goal_position[i];
      goal_velocity[i] = in.goal_velocity[i];
      standard_normals[i] = in.standard_normals[i];
    }
  }
  Vec3 position = Vec3::Zero();          ///< the ball's centre (m)
  Vec3 velocity = Vec3::Zero();          ///< its velocity (m/s)
  Vec3 goal_position = Vec3::Zero();     ///< its goal (m)
  Vec3 goal_velocity = Vec3::Zero();     ///< its goal's velocity (m/s)
  Vec3 standard_normals = Vec3::Zero();  ///< dim draws of N(0, 1)

  /// 2 or 3.
  int dim() const { return static_cast<int>(in_->dim); }
  /// Frame period (s).
  double dt() const { return in_->dt; }
  /// The scenario's length_scale (1 from a host before ABI 1.2).
  double length_scale() const {
    return has(offsetof(bis_agent_input, length_scale), sizeof(double))
               ? in_->length_scale
               : 1.0;
  }
  /// The frame's index (0 from a host before ABI 1.2).
  int frame() const {
    return has(offsetof(bis_agent_input, frame), sizeof(uint32_t))
               ? static_cast<int>(in_->frame)
               : 0;
  }
  /// Whether the host told the robot (ABI 1.2).
  bool has_robot() const {
    return has(offsetof(bis_agent_input, neighbours), sizeof(void*)) &&
           in_->robot_state != nullptr && in_->robot_pair != nullptr;
  }
  /// The robot's true state; only when has_robot().
  ConstVecMap robot_state() const {
    return ConstVecMap(in_->robot_state, in_->robot_state_dim);
  }
  /// The robot's collision bodies; only when has_robot().
  int robot_body_count() const {
    return static_cast<int>(in_->robot_body_count);
  }
  /// Body i's shape; only when has_robot().
  const bis_body& robot_body(int i) const { return in_->robot_bodies[i]; }
  /// Body i's segment [a, b] at robot_state(); only when has_robot().
  const bis_segment& robot_body_pose(int i) const {
    return in_->robot_body_poses[i];
  }
  /// The robot's point closest to this agent, c_r (m); only when
  /// has_robot().
  Eigen::Map<const Vec3> robot_point() const {
    return Eigen::Map<const Vec3>(in_->robot_pair->robot_point);
  }
  /// c_r's velocity (m/s); only when has_robot().
  Eigen::Map<const Vec3> robot_point_velocity() const {
    return Eigen::Map<const Vec3>(in_->robot_pair->robot_point_velocity);
  }
  /// The distance between the robot and this agent (m); only when
  /// has_robot().
  double robot_distance() const { return in_->robot_pair->distance; }
  /// The world's other entities (0 from a host before ABI 1.2).
  int neighbour_count() const {
    return has(offsetof(bis_agent_input, neighbours), sizeof(void*)) &&
                   in_->neighbours != nullptr
               ? static_cast<int>(in_->neighbour_count)
               : 0;
  }
  /// Neighbour i, 0 <= i < neighbour_count().
  Neighbour neighbour(int i) const {
    const bis_neighbour& n = in_->neighbours[i];
    return {Vec3(n.position[0], n.position[1], n.position[2]),
            Vec3(n.velocity[0], n.velocity[1], n.velocity[2]), n.radius,
            n.kind == BIS_NEIGHBOUR_HUMAN};
  }

 private:
  bool has(std::size_t offset, std::size_t size) const {
    return in_->struct_size >= offset + size;
  }
  const bis_agent_input* in_;
};

}  // namespace bis

#endif  // BIS_AGENT_HPP_
