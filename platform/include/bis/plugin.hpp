/// \file
/// The C++ face of the plugin ABI (plugin_abi.h): a plugin author writes a
/// plain class and exports it with one macro:
/// \code
/// class MyController {
///  public:
///   static constexpr const char* kName = "my_controller";
///   static constexpr const char* kVersion = "1.0.0";
///   static constexpr const char* kSummary = "What it does, in one line.";
///   static constexpr auto kParams = bis::params(
///       bis::real_param("gain", 1.0, 0.0, 100.0, "Correction gain."));
///   explicit MyController(const bis::Params& params);
///   void compute_control(const bis::ControlInput& in,
///                        bis::ControlOutput& out);
/// };
/// BIS_PLUGIN_LIBRARY(bis::controller_plugin<MyController>())
/// \endcode
///
/// Robot models (deriving from bis::RobotModel<NX, NU>) and agent policies
/// follow the same pattern (see bis::robot_plugin() and bis::agent_plugin()
/// for the members they must have). The adapters turn every exception into
/// a status and message, so nothing throws across the boundary; throw
/// bis::Error to choose the status yourself. A library whose plugins come
/// from data (description files, Python classes) uses bis/library.hpp.
///
/// The pieces: bis/params.hpp (declarations and values), bis/control.hpp
/// (a controller's input and output), bis/agent.hpp (an agent's input),
/// bis/robot_model.hpp (the robot base and its types), bis/types.hpp (the
/// fixed-capacity Eigen types).
#ifndef BIS_PLUGIN_HPP_
#define BIS_PLUGIN_HPP_

#include <cstdint>

#include "bis/agent.hpp"
#include "bis/control.hpp"
#include "bis/detail/adapters.hpp"
#include "bis/params.hpp"
#include "bis/plugin_abi.h"
#include "bis/robot_model.hpp"
#include "bis/types.hpp"

namespace bis {

/// The ABI table of a robot model class T.
///
/// T derives from bis::RobotModel<NX, NU> (n_x and n_u; it gives the types
/// below and the defaults of project_state and kAngularStates), declares
/// kName, kVersion, kSummary and optionally kParams (as for
/// controller_plugin), a constructor from Params and the members below,
/// which back the bis_robot_plugin functions of the same names
/// (workspace_dim and body_count fill describe). State, Control,
/// InputMatrix, StateMatrix and PointJacobian are the base's Eigen matrices
/// of n_x x 1, n_u x 1, n_x x n_u, n_x x n_x and 6 x n_x. A model whose
/// dimensions are known only once it is created derives from
/// RobotModel<Eigen::Dynamic, Eigen::Dynamic> and declares
/// `int state_dim() const` and `int control_dim() const`
/// (each at most kMaxDim); its types are then dynamic-size with capacity
/// kMaxDim (no allocation), the outputs of limits, control_metric and
/// reference_control arrive sized, and dynamics, dynamics_jacobian and
/// point_jacobian write straight into the host's buffers: take those outputs
/// as Eigen::Ref<Eigen::VectorXd> / Eigen::Ref<Eigen::MatrixXd> (sized;
/// every entry must be written). The members:
/// \code
/// int workspace_dim() const;  // 2 or 3
/// int body_count() const;
/// void bodies(bis_body*) const;
/// State initial_state() const;
/// void limits(State& x_min, State& x_max, Control& u_min,
///             Control& u_max) const;
/// void dynamics(const State&, State& f, InputMatrix& g) const;
/// void dynamics_jacobian(const State&, const Control&, StateMatrix&) const;
/// void project_state(State&) const;
/// void body_poses(const State&, bis_segment*) const;
/// void point_jacobian(const State&, int body, const Vec3& point,
///                     Vec3& velocity, PointJacobian&) const;
/// void end_effector(const State&, Vec3& position, Vec3& velocity) const;
/// Control reference_control(const State&, const Vec3& goal_position,
///                           const Vec3& goal_velocity) const;
/// \endcode
/// Optionally, `static constexpr uint64_t kAngularStates` (bit i: state
/// component i is an angle in (-pi, pi]), and (ABI 1.1) the control metric
/// the model declares, n_u x n_u symmetric positive semi-definite (see
/// bis_robot_plugin::control_metric); the table exports it only when T has
/// it:
/// \code
/// void control_metric(const State&, Metric&) const;
/// \endcode
/// and (ABI 1.2) the full pose of every body and, for BIS_SHAPE_MESH
/// bodies, their meshes (arrays the instance owns), exported only when T has
/// them:
/// \code
/// void body_frames(const State&, bis_frame*) const;
/// void body_mesh(int body, bis_mesh*) const;
/// \endcode
template <class T>
const bis_plugin_info* robot_plugin() {
  static const bis_robot_plugin table = detail::robot_table<T>(
      detail::info<T>(BIS_KIND_ROBOT, sizeof(bis_robot_plugin)));
  return &table.info;
}

/// The ABI table of a controller class T.
///
/// T declares `static constexpr const char*` kName ([a-z0-9_]+, unique among
/// loaded plugins), kVersion and kSummary, optionally `static constexpr auto
/// kParams = bis::params(...)` (or a C array of bis_param_decl; at most
/// BIS_MAX_PARAMS; none: no parameters), a constructor from Params and
/// \code
/// void compute_control(const ControlInput&, ControlOutput&);
/// \endcode
/// output.u starts equal to u0 and the diagnostics at zero. The wrapper
/// refuses (BIS_STATUS_INVALID_ARGUMENT) an input without pairs, shorter
/// than ABI 1.0's, with n_x or n_u outside 1 to kMaxDim, or with more than
/// BIS_MAX_PAIRS pairs.
template <class T>
const bis_plugin_info* controller_plugin() {
  static const bis_controller_plugin table = {
      detail::info<T>(BIS_KIND_CONTROLLER, sizeof(bis_controller_plugin)),
      &detail::ControllerAdapter<T>::compute_control, nullptr, nullptr};
  return &table.info;
}

/// The ABI table of an agent policy class T.
///
/// T declares kName, kVersion, kSummary and optionally kParams (as for
/// controller_plugin), a constructor from Params and
/// \code
/// Vec3 act(const AgentInput& input);
/// \endcode
/// returning the acceleration (components beyond input.dim() are ignored);
/// the input holds the agent's ball and goal and (ABI 1.2) the robot and the
/// other entities. The 1.0 form, which sees only the ball, is accepted too:
/// \code
/// Vec3 act(int dim, const Vec3& position, const Vec3& velocity,
///          const Vec3& goal_position, const Vec3& goal_velocity,
///          const Vec3& standard_normals);
/// \endcode
template <class T>
const bis_plugin_info* agent_plugin() {
  static const bis_agent_plugin table = {
      detail::info<T>(BIS_KIND_AGENT, sizeof(bis_agent_plugin)),
      &detail::AgentAdapter<T>::act, nullptr, nullptr};
  return &table.info;
}

}  // namespace bis

/// Exports the plugins of this library:
/// `BIS_PLUGIN_LIBRARY(bis::robot_plugin<A>(), bis::controller_plugin<B>())`.
/// Use it once per library, at global scope: it defines the entry function
/// bis_plugin_library, whose table lists the given plugins in order.
#define BIS_PLUGIN_LIBRARY(...)                                              \
  extern "C" BIS_PLUGIN_EXPORT const bis_library* bis_plugin_library(void) { \
    static const bis_plugin_info* const plugins[] = {__VA_ARGS__};           \
    static const bis_library library = {                                     \
        BIS_ABI_MAJOR,                                                       \
        BIS_ABI_MINOR,                                                       \
        sizeof(bis_library),                                                 \
        static_cast<uint32_t>(sizeof(plugins) / sizeof(plugins[0])),         \
        plugins,                                                             \
        0,                                                                   \
        nullptr};                                                            \
    return &library;                                                         \
  }

#endif  // BIS_PLUGIN_HPP_
