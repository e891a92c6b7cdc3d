// Parameters that the planar SCARA and the spatial arm4dof declare alike
// (in this order, between their joint limits and their reference gains):
// the end-effector speed projection and the link capsules.
#ifndef BIS_ROBOTS_COMMON_ARM_PARAMS_HPP_
#define BIS_ROBOTS_COMMON_ARM_PARAMS_HPP_

#include "bis/plugin.hpp"

namespace bis::robots {

inline constexpr auto kArmSpeedAndBodyParams = params(
    real_param("max_end_effector_speed", 2.0, 1e-3, 1e3,
               "Bound on the end-effector speed, kept by project_state (m/s)."),
    real_param("speed_scale_factor", 0.9, 0.01, 0.99,
               "Factor applied to the joint rates per step of the speed "
               "projection."),
    real_param("radius", 0.0, 0.0, 10.0, "Radius of the link capsules (m)."),
    real_param("min_base_offset", 0.1, 0.0, 1e2,
               "Least distance of a link-1 material point from the base (m)."));

}  // namespace bis::robots

#endif  // BIS_ROBOTS_COMMON_ARM_PARAMS_HPP_
