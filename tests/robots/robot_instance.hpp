// Test support: a robot model driven only through its C ABI table, the way
// the host drives it.
#ifndef BIS_TESTS_ROBOTS_ROBOT_INSTANCE_HPP_
#define BIS_TESTS_ROBOTS_ROBOT_INSTANCE_HPP_

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "bis/plugin_abi.h"

namespace bis::test {

/// Parameter values by name, as an experiment would give them.
using ParamList = std::vector<std::pair<std::string, double>>;

/// The outcome of create() through the ABI.
struct CreateResult {
  bis_status status = BIS_STATUS_OK;
  std::string message;
  void* instance = nullptr;
};

inline CreateResult create_through_abi(const bis_plugin_info& info,
                                       const ParamList& params) {
  std::vector<bis_param_value> values;
  for (const auto& [name, value] : params)
    values.push_back({name.c_str(), value});
  CreateResult result;
  std::array<char, 512> text{};
  bis_message message{text.data(), text.size()};
  // As the host does: a 1.2 table's context-taking create when it has one.
  const auto& robot = reinterpret_cast<const bis_robot_plugin&>(info);
  const bool in_context =
      info.kind == BIS_KIND_ROBOT &&
      info.struct_size >= offsetof(bis_robot_plugin, create_in_context) +
                              sizeof(robot.create_in_context) &&
      robot.create_in_context != nullptr;
  result.status =
      in_context
          ? robot.create_in_context(robot.context, values.data(),
                                    static_cast<uint32_t>(values.size()),
                                    &result.instance, &message)
          : info.create(values.data(), static_cast<uint32_t>(values.size()),
                        &result.instance, &message);
  result.message = text.data();
  return result;
}

/// The box limits of a model.
struct Limits {
  Eigen::VectorXd x_min, x_max, u_min, u_max;
};

/// The material point's velocity and the 6 x n_x Jacobian of [c_r; c_r_dot].
struct PointJacobian {
  Eigen::Vector3d velocity;
  Eigen::MatrixXd jacobian;
};

/// One instance of a robot plugin; every call goes through the table and
/// throws std::runtime_error (failing the test) on a non-ok status.
class RobotInstance {
 public:
  RobotInstance(const bis_plugin_info* info, const ParamList& params)
      : table_(*reinterpret_cast<const bis_robot_plugin*>(info)) {
    if (info->kind != BIS_KIND_ROBOT) throw std::runtime_error("not a robot");
    CreateResult created = create_through_abi(*info, params);
    if (created.status != BIS_STATUS_OK) {
      throw std::runtime_error("create failed: " + created.message);
    }
    instance_ = created.instance;
    check(table_.describe(instance_, &description_, message()), "describe");
  }
  ~RobotInstance() { table_.info.destroy(instance_); }
  RobotInstance(const RobotInstance&) = delete;
  RobotInstance& operator=(const RobotInstance&) = delete;

  int nx() const { return static_cast<int>(description_.state_dim); }
  int nu() const { return static_cast<int>(description_.control_dim); }
  const bis_robot_description& description() const { return description_; }

  Eigen::VectorXd initial_state() {
    Eigen::VectorXd x(nx());
    check(table_.initial_state(instance_, x.data(), message()),
          "initial_state");
    return x;
  }
  Limits limits() {
    Limits l{Eigen::VectorXd(nx()), Eigen::VectorXd(nx()),
             Eigen::VectorXd(nu()), Eigen::VectorXd(nu())};
    check(table_.limits(instance_, l.x_min.data(), l.x_max.data(),
                        l.u_min.data(), l.u_max.data(), message()),
          "limits");
    return l;
  }
  /// f(x) + g(x) u, and f and g themselves.
  Eigen::VectorXd x_dot(const Eigen::VectorXd& x, const Eigen::VectorXd& u) {
    Eigen::VectorXd f;
    Eigen::MatrixXd g;
    dynamics(x, f, g);
    return f + g * u;
  }
  void dynamics(const Eigen::VectorXd& x, Eigen::VectorXd& f,
                Eigen::MatrixXd& g) {
    f.resize(nx());
    g.resize(nx(), nu());
    check(table_.dynamics(instance_, x.data(), f.data(), g.data(), message()),
          "dynamics");
  }
  Eigen::MatrixXd dynamics_jacobian(const Eigen::VectorXd& x,
                                    const Eigen::VectorXd& u) {
    Eigen::MatrixXd a(nx(), nx());
    check(table_.dynamics_jacobian(instance_, x.data(), u.data(), a.data(),
                                   message()),
          "dynamics_jacobian");
    return a;
  }
  Eigen::VectorXd project_state(Eigen::VectorXd x) {
    check(table_.project_state(instance_, x.data(), message()),
          "project_state");
    return x;
  }
  std::vector<bis_body> bodies() {
    std::vector<bis_body> out(description_.body_count);
    check(table_.bodies(instance_, out.data(), message()), "bodies");
    return out;
  }
  std::vector<bis_segment> body_poses(const Eigen::VectorXd& x) {
    std::vector<bis_segment> out(description_.body_count);
    check(table_.body_poses(instance_, x.data(), out.data(), message()),
          "body_poses");
    return out;
  }
  PointJacobian point_jacobian(const Eigen::VectorXd& x, int body,
                               const Eigen::Vector3d& point) {
    PointJacobian out{Eigen::Vector3d::Zero(), Eigen::MatrixXd(6, nx())};
    check(table_.point_jacobian(
              instance_, x.data(), static_cast<uint32_t>(body), point.data(),
              out.velocity.data(), out.jacobian.data(), message()),
          "point_jacobian");
    return out;
  }
  std::pair<Eigen::Vector3d, Eigen::Vector3d> end_effector(
      const Eigen::VectorXd& x) {
    Eigen::Vector3d p, v;
    check(
        table_.end_effector(instance_, x.data(), p.data(), v.data(), message()),
        "end_effector");
    return {p, v};
  }
  Eigen::VectorXd reference_control(const Eigen::VectorXd& x,
                                    const Eigen::Vector3d& goal_position,
                                    const Eigen::Vector3d& goal_velocity) {
    Eigen::VectorXd u(nu());
    check(table_.reference_control(instance_, x.data(), goal_position.data(),
                                   goal_velocity.data(), u.data(), message()),
          "reference_control");
    return u;
  }

  /// Calls point_jacobian with an out-of-range body index; returns status.
  bis_status point_jacobian_status(const Eigen::VectorXd& x, uint32_t body) {
    Eigen::Vector3d point = Eigen::Vector3d::Zero(), velocity;
    Eigen::MatrixXd jacobian(6, nx());
    return table_.point_jacobian(instance_, x.data(), body, point.data(),
                                 velocity.data(), jacobian.data(), message());
  }

 private:
  bis_message* message() {
    text_[0] = '\0';
    message_ = {text_.data(), text_.size()};
    return &message_;
  }
  void check(bis_status status, const char* what) const {
    if (status != BIS_STATUS_OK) {
      throw std::runtime_error(std::string(what) + " failed (status " +
                               std::to_string(status) + "): " + text_.data());
    }
  }

  const bis_robot_plugin& table_;
  void* instance_ = nullptr;
  bis_robot_description description_{};
  std::array<char, 512> text_{};
  bis_message message_{};
};

/// A segment endpoint as an Eigen vector.
inline Eigen::Vector3d point_of(const double (&p)[3]) {
  return Eigen::Vector3d(p[0], p[1], p[2]);
}

}  // namespace bis::test

#endif  // BIS_TESTS_ROBOTS_ROBOT_INSTANCE_HPP_
