/// \file
/// The Eigen types of the SDK: fixed-capacity vectors and matrices sized by
/// the ABI's limits (plugin_abi.h), so that no call allocates.
#ifndef BIS_TYPES_HPP_
#define BIS_TYPES_HPP_

#include <Eigen/Core>

#include "bis/plugin_abi.h"

/// The bis SDK: the C++ helpers for writing plugins (plugin.hpp), energy
/// functions (energy.hpp), projection QPs (qp.hpp) and the unified
/// framework (unified.hpp).
namespace bis {

/// Largest state or control dimension the C++ helpers hold on the stack:
/// the ABI's BIS_MAX_STATE_DIM (equal to BIS_MAX_CONTROL_DIM).
inline constexpr int kMaxDim = static_cast<int>(BIS_MAX_STATE_DIM);
static_assert(BIS_MAX_STATE_DIM == BIS_MAX_CONTROL_DIM,
              "one capacity serves states and controls");

/// A point or vector in the workspace (z = 0 for planar models).
using Vec3 = Eigen::Vector3d;
/// Dynamic-size vector with fixed capacity: no heap allocation per frame.
using VecN = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxDim, 1>;
/// A 6 x n_x Jacobian of [c_r; c_r_dot] with fixed capacity.
using Jacobian6 = Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, kMaxDim>;
/// Read-only view of a vector the host owns (no copy).
using ConstVecMap = Eigen::Map<const Eigen::VectorXd>;
/// Read-only view of a column-major matrix the host owns (no copy).
using ConstMatMap = Eigen::Map<const Eigen::MatrixXd>;

}  // namespace bis

#endif  // BIS_TYPES_HPP_
