// Validation of a controller input before any arithmetic: the dimensions fit
// the fixed-capacity types and every buffer a method reads is present.
#ifndef BIS_CONTROLLERS_COMMON_INPUT_CHECKS_HPP_
#define BIS_CONTROLLERS_COMMON_INPUT_CHECKS_HPP_

#include "bis/plugin.hpp"

namespace bis::controllers {

/// Throws bis::Error(INVALID_ARGUMENT) unless the input is usable; the box
/// limits are required only when `needs_limits`.
inline void check_input(const ControlInput& in, bool needs_limits) {
  if (in.state_dim() < 1 || in.state_dim() > kMaxDim || in.control_dim() < 1 ||
      in.control_dim() > kMaxDim)
    throw Error(
        BIS_STATUS_INVALID_ARGUMENT,
        "state or control dimension outside 1.." + std::to_string(kMaxDim));
  if (!in.complete(false))
    throw Error(BIS_STATUS_INVALID_ARGUMENT,
                "missing u0, f, g, pairs or a pair's jacobian");
  if (needs_limits && !in.complete(true))
    throw Error(BIS_STATUS_INVALID_ARGUMENT,
                "bounded = true needs u_min and u_max");
}

}  // namespace bis::controllers

#endif  // BIS_CONTROLLERS_COMMON_INPUT_CHECKS_HPP_
