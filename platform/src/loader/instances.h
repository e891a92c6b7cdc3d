// RAII instances of plugins, with every ABI call checked.
#ifndef BIS_HOST_LOADER_INSTANCES_H_
#define BIS_HOST_LOADER_INSTANCES_H_

#include <array>
#include <stdexcept>
#include <string>

#include "bis/plugin_abi.h"
#include "loader/params.h"
#include "loader/plugin_registry.h"

namespace bis::host {

/// A plugin call that returned a non-OK status or non-finite output; what()
/// names the plugin, the function, the status and the plugin's message.
class PluginCallError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Name of a status code ("ok", "invalid_argument", ...).
std::string status_name(bis_status status);

/// Shared part of every instance: creation, destruction, message buffer.
class Instance {
 public:
  Instance(const Plugin& plugin, const ParamSet& params);
  ~Instance();
  Instance(const Instance&) = delete;
  Instance& operator=(const Instance&) = delete;
  const Plugin& plugin() const { return plugin_; }

 protected:
  // Throws PluginCallError unless status is OK.
  void check(bis_status status, const char* function) const;
  bis_message* message() {
    text_[0] = 0;  // no stale text from an earlier call
    return &message_;
  }
  void* handle_ = nullptr;

 private:
  Plugin plugin_;  // holds the library open for the instance's lifetime
  std::array<char, 512> text_{};
  bis_message message_{};
};

/// A robot model instance.
class RobotModel : public Instance {
 public:
  RobotModel(const Plugin& plugin, const ParamSet& params);
  const bis_robot_description& description() const { return description_; }
  int state_dim() const { return static_cast<int>(description_.state_dim); }
  int control_dim() const { return static_cast<int>(description_.control_dim); }
  void initial_state(double* x);
  void limits(double* x_min, double* x_max, double* u_min, double* u_max);
  void dynamics(const double* x, double* f, double* g);
  void dynamics_jacobian(const double* x, const double* u, double* jacobian);
  void project_state(double* x);
  void bodies(bis_body* bodies);
  void body_poses(const double* x, bis_segment* poses);
  void point_jacobian(const double* x, uint32_t body, const double* point,
                      double* velocity, double* jacobian);
  void end_effector(const double* x, double* position, double* velocity);
  void reference_control(const double* x, const double* goal_position,
                         const double* goal_velocity, double* u0);
  /// Whether the model declares a control metric (ABI 1.1): its table is
  /// long enough to hold control_metric and the pointer is set. A 1.0
  /// table declares none, whatever lies beyond its struct_size.
  bool has_control_metric() const { return has_control_metric_; }
  /// The model's control metric at x into q (n_u x n_u column-major); only
  /// when has_control_metric(). Throws PluginCallError on a non-OK status
  /// or a non-finite entry.
  void control_metric(const double* x, double* q);

 private:
  const bis_robot_plugin& api_;
  bis_robot_description description_{};
  bool has_control_metric_ = false;
};

/// A controller instance.
class Controller : public Instance {
 public:
  Controller(const Plugin& plugin, const ParamSet& params);
  void compute_control(const bis_control_input& input,
                       bis_control_output& output);

 private:
  const bis_controller_plugin& api_;
};

/// An agent-policy instance.
class AgentPolicy : public Instance {
 public:
  AgentPolicy(const Plugin& plugin, const ParamSet& params);
  void act(const bis_agent_input& input, double* acceleration);

 private:
  const bis_agent_plugin& api_;
};

}  // namespace bis::host

#endif  // BIS_HOST_LOADER_INSTANCES_H_
