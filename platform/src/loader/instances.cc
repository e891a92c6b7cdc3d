#include "loader/instances.h"

#include <cmath>
#include <cstddef>

namespace bis::host {
namespace {

void require_finite(const double* v, size_t n, const Plugin& plugin,
                    const char* function, const char* what) {
  for (size_t i = 0; i < n; ++i) {
    if (!std::isfinite(v[i]))
      throw PluginCallError(std::string(kind_name(plugin.kind())) + " '" +
                            std::string(plugin.name()) + "' " + function +
                            " returned a non-finite " + what + "[" +
                            std::to_string(i) + "]");
  }
}

}  // namespace

std::string status_name(bis_status status) {
  switch (status) {
    case BIS_STATUS_OK:
      return "ok";
    case BIS_STATUS_INVALID_ARGUMENT:
      return "invalid_argument";
    case BIS_STATUS_NUMERICAL_FAILURE:
      return "numerical_failure";
    case BIS_STATUS_INTERNAL:
      return "internal";
    default:
      return "unknown status " + std::to_string(status);
  }
}

Instance::Instance(const Plugin& plugin, const ParamSet& params)
    : plugin_(plugin) {
  message_.text = text_.data();
  message_.capacity = text_.size();
  const bis_status s =
      plugin_.create_in_context != nullptr
          ? plugin_.create_in_context(plugin_.context, params.data(),
                                      params.size(), &handle_, &message_)
          : plugin_.info->create(params.data(), params.size(), &handle_,
                                 &message_);
  if (s != BIS_STATUS_OK || handle_ == nullptr) {
    handle_ = nullptr;
    throw PluginCallError(std::string(kind_name(plugin_.kind())) + " '" +
                          std::string(plugin_.name()) + "' create failed (" +
                          status_name(s) +
                          "): " + (text_[0] ? text_.data() : "no message"));
  }
}

Instance::~Instance() {
  if (handle_ != nullptr) plugin_.info->destroy(handle_);
}

void Instance::check(bis_status status, const char* function) const {
  if (status == BIS_STATUS_OK) return;
  throw PluginCallError(std::string(kind_name(plugin_.kind())) + " '" +
                        std::string(plugin_.name()) + "' " + function +
                        " failed (" + status_name(status) +
                        "): " + (text_[0] ? text_.data() : "no message"));
}

RobotModel::RobotModel(const Plugin& plugin, const ParamSet& params)
    : Instance(plugin, params), api_(plugin.table<bis_robot_plugin>()) {
  check(api_.describe(handle_, &description_, message()), "describe");
  if (description_.state_dim == 0 || description_.control_dim == 0 ||
      description_.state_dim > BIS_MAX_STATE_DIM ||
      description_.control_dim > BIS_MAX_CONTROL_DIM ||
      (description_.workspace_dim != 2 && description_.workspace_dim != 3) ||
      description_.body_count == 0)
    throw PluginCallError(
        "robot '" + std::string(plugin.name()) +
        "' describe returned an invalid description (expected n_x in 1.." +
        std::to_string(BIS_MAX_STATE_DIM) + ", n_u in 1.." +
        std::to_string(BIS_MAX_CONTROL_DIM) +
        ", workspace 2 or 3, at least one body)");
  // Fields beyond struct_size are absent (a 1.0 table ends before it).
  has_control_metric_ = plugin.info->struct_size >=
                            offsetof(bis_robot_plugin, control_metric) +
                                sizeof(bis_robot_plugin::control_metric) &&
                        api_.control_metric != nullptr;
}

void RobotModel::initial_state(double* x) {
  check(api_.initial_state(handle_, x, message()), "initial_state");
  require_finite(x, state_dim(), plugin(), "initial_state", "x");
}

void RobotModel::limits(double* x_min, double* x_max, double* u_min,
                        double* u_max) {
  check(api_.limits(handle_, x_min, x_max, u_min, u_max, message()), "limits");
}

void RobotModel::dynamics(const double* x, double* f, double* g) {
  check(api_.dynamics(handle_, x, f, g, message()), "dynamics");
}

void RobotModel::dynamics_jacobian(const double* x, const double* u,
                                   double* jacobian) {
  check(api_.dynamics_jacobian(handle_, x, u, jacobian, message()),
        "dynamics_jacobian");
}

void RobotModel::project_state(double* x) {
  check(api_.project_state(handle_, x, message()), "project_state");
}

void RobotModel::bodies(bis_body* bodies) {
  check(api_.bodies(handle_, bodies, message()), "bodies");
  for (uint32_t i = 0; i < description_.body_count; ++i) {
    const bis_body& b = bodies[i];
    const std::string which = "robot '" + std::string(plugin().name()) +
                              "' bodies: body " + std::to_string(i);
    // ABI 1.2 declares mesh bodies; until the geometry measures them a
    // model that has one is refused rather than measured as a point.
    if (b.shape == BIS_SHAPE_MESH)
      throw PluginCallError(which +
                            " is a mesh (BIS_SHAPE_MESH), which this host's "
                            "geometry does not measure yet");
    if (b.shape != BIS_SHAPE_SPHERE && b.shape != BIS_SHAPE_CAPSULE)
      throw PluginCallError(which + " has unknown shape " +
                            std::to_string(b.shape));
    if (!(b.radius >= 0.0) || !std::isfinite(b.radius))
      throw PluginCallError(which + " has radius " + std::to_string(b.radius) +
                            " (expected a finite number >= 0)");
  }
}

void RobotModel::body_poses(const double* x, bis_segment* poses) {
  check(api_.body_poses(handle_, x, poses, message()), "body_poses");
}

void RobotModel::point_jacobian(const double* x, uint32_t body,
                                const double* point, double* velocity,
                                double* jacobian) {
  check(api_.point_jacobian(handle_, x, body, point, velocity, jacobian,
                            message()),
        "point_jacobian");
}

void RobotModel::end_effector(const double* x, double* position,
                              double* velocity) {
  check(api_.end_effector(handle_, x, position, velocity, message()),
        "end_effector");
}

void RobotModel::reference_control(const double* x, const double* goal_position,
                                   const double* goal_velocity, double* u0) {
  check(api_.reference_control(handle_, x, goal_position, goal_velocity, u0,
                               message()),
        "reference_control");
  require_finite(u0, control_dim(), plugin(), "reference_control", "u0");
}

void RobotModel::control_metric(const double* x, double* q) {
  if (!has_control_metric_)
    throw PluginCallError("robot '" + std::string(plugin().name()) +
                          "' declares no control_metric");
  check(api_.control_metric(handle_, x, q, message()), "control_metric");
  require_finite(q, static_cast<size_t>(control_dim()) * control_dim(),
                 plugin(), "control_metric", "metric");
}

Controller::Controller(const Plugin& plugin, const ParamSet& params)
    : Instance(plugin, params), api_(plugin.table<bis_controller_plugin>()) {}

void Controller::compute_control(const bis_control_input& input,
                                 bis_control_output& output) {
  check(api_.compute_control(handle_, &input, &output, message()),
        "compute_control");
  require_finite(output.u, input.control_dim, plugin(), "compute_control", "u");
  // The host maps the critical pair back to its human or obstacle.
  if (output.critical_pair >= input.pair_count)
    throw PluginCallError("controller '" + std::string(plugin().name()) +
                          "' compute_control reported critical_pair " +
                          std::to_string(output.critical_pair) + " of " +
                          std::to_string(input.pair_count) + " pairs");
}

AgentPolicy::AgentPolicy(const Plugin& plugin, const ParamSet& params)
    : Instance(plugin, params), api_(plugin.table<bis_agent_plugin>()) {}

void AgentPolicy::act(const bis_agent_input& input, double* acceleration) {
  check(api_.act(handle_, &input, acceleration, message()), "act");
  require_finite(acceleration, input.dim, plugin(), "act", "acceleration");
}

}  // namespace bis::host
