// Validation of a model's parameters at create() time.
//
// The host checks experiments against the declarations before anything runs,
// but a model may also be created directly (tests, third-party hosts), so the
// models re-check their declared ranges and the relations between parameters
// (a minimum below its maximum) and refuse to construct otherwise.
#ifndef BIS_ROBOTS_COMMON_PARAMETER_CHECKS_HPP_
#define BIS_ROBOTS_COMMON_PARAMETER_CHECKS_HPP_

#include <cstddef>
#include <cstdio>
#include <string>

#include "bis/plugin.hpp"

namespace bis::robots {

/// Throws bis::Error(INVALID_ARGUMENT, message) unless condition holds.
inline void require(bool condition, const std::string& message) {
  if (!condition) throw Error(BIS_STATUS_INVALID_ARGUMENT, message);
}

/// Throws unless every declared parameter lies within its declared range.
template <class List>
void check_declared_ranges(const List& decls, const Params& params) {
  for (const bis_param_decl& decl : decls) {
    const double value = params.real(decl.name);
    if (value >= decl.min_value && value <= decl.max_value) continue;
    char text[256];
    std::snprintf(text, sizeof(text),
                  "parameter '%s' = %g is outside its range [%g, %g]",
                  decl.name, value, decl.min_value, decl.max_value);
    throw Error(BIS_STATUS_INVALID_ARGUMENT, text);
  }
}

}  // namespace bis::robots

#endif  // BIS_ROBOTS_COMMON_PARAMETER_CHECKS_HPP_
