// Test helpers that own the buffers behind a bis_control_input and a
// bis_control_output, and run a controller plugin through its ABI table the
// way the host does.
#ifndef BIS_TESTS_SUPPORT_CONTROL_INPUT_STORAGE_HPP_
#define BIS_TESTS_SUPPORT_CONTROL_INPUT_STORAGE_HPP_

#include <Eigen/Core>
#include <array>
#include <stdexcept>
#include <string>
#include <vector>

#include "bis/plugin.hpp"

namespace bis::testing {

/// Owns every array a bis_control_input points to. Fill the vectors, then
/// call input() (which refreshes the pointers).
struct ControlInputStorage {
  int nx = 0, nu = 0;
  double dt = 0.05;
  Eigen::VectorXd x, u0, f, u_min, u_max;
  Eigen::MatrixXd g;
  std::vector<Eigen::MatrixXd> jacobians;  // 6 x nx each
  std::vector<bis_obstacle_pair> pairs;
  /// The model's control metric (n_u x n_u); empty: the model declares none.
  Eigen::MatrixXd metric;
  double length_scale = 1.0;  // the scenario's (ABI 1.2)
  bis_control_input raw{};

  ControlInputStorage(int state_dim, int control_dim)
      : nx(state_dim), nu(control_dim) {
    x = f = Eigen::VectorXd::Zero(nx);
    u0 = Eigen::VectorXd::Zero(nu);
    u_min = Eigen::VectorXd::Constant(nu, -1e9);
    u_max = Eigen::VectorXd::Constant(nu, 1e9);
    g = Eigen::MatrixXd::Zero(nx, nu);
  }
  ControlInputStorage(const ControlInputStorage&) = delete;
  ControlInputStorage& operator=(const ControlInputStorage&) = delete;

  /// Appends a pair from its points and Jacobian; distance and rate are
  /// computed from the points.
  bis_obstacle_pair& add_pair(const Vec3& c_r, const Vec3& c_r_dot,
                              const Vec3& c_o, const Vec3& c_o_dot,
                              const Vec3& c_o_ddot,
                              const Eigen::MatrixXd& jacobian) {
    bis_obstacle_pair p{};
    const Vec3 d = c_r - c_o;
    p.distance = d.norm();
    p.distance_rate = d.dot(c_r_dot - c_o_dot) / p.distance;
    for (int i = 0; i < 3; ++i) {
      p.robot_point[i] = c_r[i];
      p.robot_point_velocity[i] = c_r_dot[i];
      p.obstacle_point[i] = c_o[i];
      p.obstacle_point_velocity[i] = c_o_dot[i];
      p.obstacle_point_acceleration[i] = c_o_ddot[i];
    }
    jacobians.push_back(jacobian);
    pairs.push_back(p);
    return pairs.back();
  }

  const bis_control_input& input() {
    for (size_t i = 0; i < pairs.size(); ++i)
      pairs[i].jacobian = jacobians[i].data();
    raw.struct_size = sizeof(bis_control_input);
    raw.state_dim = static_cast<uint32_t>(nx);
    raw.control_dim = static_cast<uint32_t>(nu);
    raw.dt = dt;
    raw.x = x.data();
    raw.u0 = u0.data();
    raw.f = f.data();
    raw.g = g.data();
    raw.u_min = u_min.data();
    raw.u_max = u_max.data();
    raw.pair_count = static_cast<uint32_t>(pairs.size());
    raw.pairs = pairs.data();
    raw.metric = metric.size() > 0 ? metric.data() : nullptr;
    raw.length_scale = length_scale;
    return raw;
  }
};

/// What a controller returned.
struct ControlResult {
  bis_status status = BIS_STATUS_INTERNAL;
  std::string message;
  Eigen::VectorXd u, lg_phi;
  double phi = 0, lf_phi = 0, slack = 0;
  uint32_t critical_pair = 0, active_constraints = 0;
  int intervened = 0, solver_status = BIS_SOLVER_NOT_RUN;
};

/// A parameter assignment by name.
using ParamList = std::vector<bis_param_value>;

/// The controller table of plugin class T, through the ABI.
template <class T>
const bis_controller_plugin* controller_table() {
  return reinterpret_cast<const bis_controller_plugin*>(
      bis::controller_plugin<T>());
}

/// Creates an instance with `params`, runs compute_control once, destroys it.
inline ControlResult run_controller(const bis_controller_plugin* plugin,
                                    const ParamList& params,
                                    ControlInputStorage& storage) {
  ControlResult r;
  char text[256] = {};
  bis_message message{text, sizeof(text)};
  void* instance = nullptr;
  if (plugin->info.create(params.data(), static_cast<uint32_t>(params.size()),
                          &instance, &message) != BIS_STATUS_OK)
    throw std::runtime_error(std::string("create failed: ") + text);
  r.u = Eigen::VectorXd::Zero(storage.nu);
  r.lg_phi = Eigen::VectorXd::Zero(storage.nu);
  bis_control_output out{};
  out.struct_size = sizeof(out);
  out.u = r.u.data();
  out.lg_phi = r.lg_phi.data();
  r.status =
      plugin->compute_control(instance, &storage.input(), &out, &message);
  plugin->info.destroy(instance);
  r.message = text;
  r.phi = out.phi;
  r.lf_phi = out.lf_phi;
  r.slack = out.slack;
  r.critical_pair = out.critical_pair;
  r.active_constraints = out.active_constraints;
  r.intervened = out.intervened;
  r.solver_status = out.solver_status;
  return r;
}

}  // namespace bis::testing

#endif  // BIS_TESTS_SUPPORT_CONTROL_INPUT_STORAGE_HPP_
