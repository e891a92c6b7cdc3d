/// \file
/// bis::RobotModel<NX, NU>: the base of a robot model class, with the Eigen
/// types its members take and the defaults of the optional members.
#ifndef BIS_ROBOT_MODEL_HPP_
#define BIS_ROBOT_MODEL_HPP_

#include <Eigen/Core>
#include <cstdint>

#include "bis/plugin_abi.h"
#include "bis/types.hpp"

namespace bis {

/// The Eigen types of a robot model with n_x = NX and n_u = NU:
/// fixed-size for compile-time dimensions; for NX = NU = Eigen::Dynamic
/// (dimensions known when the model is created, as for one read from a robot
/// description) dynamic-size with capacity kMaxDim, so that no call
/// allocates either way.
template <int NX, int NU>
struct RobotTypes {
  /// Whether the dimensions are known only at run time.
  static constexpr bool kDynamic = NX == Eigen::Dynamic;
  static_assert((NX == Eigen::Dynamic) == (NU == Eigen::Dynamic),
                "both dimensions are fixed, or both dynamic");
  static_assert(kDynamic ||
                    (NX >= 1 && NX <= kMaxDim && NU >= 1 && NU <= kMaxDim),
                "n_x and n_u within 1..BIS_MAX_STATE_DIM");
  static constexpr int kCapX = kDynamic ? kMaxDim : NX;  ///< capacity of n_x
  static constexpr int kCapU = kDynamic ? kMaxDim : NU;  ///< capacity of n_u
  /// n_x x 1.
  using State = Eigen::Matrix<double, NX, 1, 0, kCapX, 1>;
  /// n_u x 1.
  using Control = Eigen::Matrix<double, NU, 1, 0, kCapU, 1>;
  /// g(x): n_x x n_u.
  using InputMatrix = Eigen::Matrix<double, NX, NU, 0, kCapX, kCapU>;
  /// The dynamics' Jacobian: n_x x n_x.
  using StateMatrix = Eigen::Matrix<double, NX, NX, 0, kCapX, kCapX>;
  /// d[c_r; c_r_dot]/dx: 6 x n_x.
  using PointJacobian = Eigen::Matrix<double, 6, NX, 0, 6, kCapX>;
  /// The control metric: n_u x n_u.
  using Metric = Eigen::Matrix<double, NU, NU, 0, kCapU, kCapU>;
};

/// Base of a robot model class with n_x = NX and n_u = NU (or both
/// Eigen::Dynamic). It gives the types of bis::RobotTypes and the defaults
/// of the optional members: no angular state, no state projection beyond
/// the box limits. A model defines the members robot_plugin() lists.
template <int NX, int NU>
class RobotModel : public RobotTypes<NX, NU> {
 public:
  /// n_x (Eigen::Dynamic: the model's state_dim()).
  static constexpr int kStateDim = NX;
  /// n_u (Eigen::Dynamic: the model's control_dim()).
  static constexpr int kControlDim = NU;
  /// Bit i: state component i is an angle kept in (-pi, pi].
  static constexpr uint64_t kAngularStates = 0;
  using typename RobotTypes<NX, NU>::State;
  using typename RobotTypes<NX, NU>::Control;
  using typename RobotTypes<NX, NU>::InputMatrix;
  using typename RobotTypes<NX, NU>::StateMatrix;
  using typename RobotTypes<NX, NU>::PointJacobian;
  using typename RobotTypes<NX, NU>::Metric;

  /// No admissible set beyond the box limits.
  void project_state(State&) const {}

 protected:
  RobotModel() = default;
};

}  // namespace bis

#endif  // BIS_ROBOT_MODEL_HPP_
