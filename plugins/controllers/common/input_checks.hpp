// Validation of a controller input before any arithmetic: the dimensions fit
// the fixed-capacity types and every buffer a method reads is present.
#ifndef BIS_CONTROLLERS_COMMON_INPUT_CHECKS_HPP_
#define BIS_CONTROLLERS_COMMON_INPUT_CHECKS_HPP_

#include "bis/plugin.hpp"

namespace bis::controllers {

/// Throws bis::Error(INVALID_ARGUMENT) unless the input is usable; the box
/// limits are required only when `needs_limits`.
inline void check_input(const ControlInput& in, bool needs_limits) {
  const bis_control_input& raw = *in.raw;
  if (raw.state_dim < 1 || raw.state_dim > static_cast<uint32_t>(kMaxDim) ||
      raw.control_dim < 1 || raw.control_dim > static_cast<uint32_t>(kMaxDim))
    throw Error(BIS_STATUS_INVALID_ARGUMENT,
                "state or control dimension outside 1..16");
  if (raw.u0 == nullptr || raw.f == nullptr || raw.g == nullptr ||
      raw.pairs == nullptr)
    throw Error(BIS_STATUS_INVALID_ARGUMENT, "missing u0, f, g or pairs");
  if (needs_limits && (raw.u_min == nullptr || raw.u_max == nullptr))
    throw Error(BIS_STATUS_INVALID_ARGUMENT,
                "bounded = true needs u_min and u_max");
  for (uint32_t i = 0; i < raw.pair_count; ++i) {
    if (raw.pairs[i].jacobian == nullptr)
      throw Error(BIS_STATUS_INVALID_ARGUMENT, "pair without jacobian");
  }
}

}  // namespace bis::controllers

#endif  // BIS_CONTROLLERS_COMMON_INPUT_CHECKS_HPP_
