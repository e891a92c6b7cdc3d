// ball3d: a point-mass ball in the 3D workspace, BIS's "ball" robot in space.
//
// State x = (px, py, pz, vx, vy, vz) in m and m/s; control u = (ax, ay, az)
// in m/s^2. Dynamics x_dot = f(x) + g(x) u with f = (v, 0), g = (0; I).
// Limits: |a_i| <= max_acceleration, |v_i| <= max_speed per axis; positions
// are unbounded. One sphere body (radius `radius`) centred at p, which is
// also the end effector.
//
// Reference controller (BIS): with dp = goal - p, if |dp| > 2 accelerate
// along dp / max_i |dp_i| * 4, else u = -(1 (p - g) + 2 (v - g_v)).
#ifndef BIS_ROBOTS_BALL3D_BALL3D_HPP_
#define BIS_ROBOTS_BALL3D_BALL3D_HPP_

#include "bis/plugin.hpp"
#include "robots/common/ball_model.hpp"
#include "robots/common/parameter_checks.hpp"

namespace bis::robots {

class Ball3d : public BallModel<3> {
 public:
  static constexpr const char* kName = "ball3d";
  static constexpr const char* kVersion = "1.0.0";
  static constexpr const char* kSummary =
      "Point-mass ball in 3D, double-integrator dynamics (BIS ball).";
  static constexpr auto kParams =
      params(
          real_param("initial_px", -5.0, -1e3, 1e3, "Initial x position (m)."),
          real_param("initial_py", -5.0, -1e3, 1e3, "Initial y position (m)."),
          real_param("initial_pz", 0.0, -1e3, 1e3, "Initial z position (m)."),
          real_param("initial_vx", 0.0, -1e2, 1e2, "Initial x velocity (m/s)."),
          real_param("initial_vy", 0.0, -1e2, 1e2, "Initial y velocity (m/s)."),
          real_param("initial_vz", 0.0, -1e2, 1e2,
                     "Initial z velocity (m/s).")) +
      kCommonParams;

  explicit Ball3d(const Params& params) : BallModel<3>(params) {
    check_declared_ranges(kParams, params);
    require(initial_state().tail<3>().cwiseAbs().maxCoeff() <=
                params.real("max_speed"),
            "ball3d: the initial velocity exceeds max_speed");
  }
};

}  // namespace bis::robots

#endif  // BIS_ROBOTS_BALL3D_BALL3D_HPP_
