// Where a world point sits along a body's segment.
#ifndef BIS_ROBOTS_COMMON_SEGMENT_HPP_
#define BIS_ROBOTS_COMMON_SEGMENT_HPP_

#include <algorithm>

#include "bis/plugin.hpp"

namespace bis::robots {

/// The parameter s in [0, 1] of the point of segment [a, b] nearest to
/// `point` (the orthogonal projection, clamped); 0 for a degenerate segment.
inline double segment_parameter(const Vec3& a, const Vec3& b,
                                const Vec3& point) {
  const Vec3 axis = b - a;
  const double length_squared = axis.squaredNorm();
  if (length_squared <= 0.0) return 0.0;
  return std::clamp((point - a).dot(axis) / length_squared, 0.0, 1.0);
}

/// The segment parameter on a robot's first link, kept so that the material
/// point is at least `min_offset` from the base: BIS never lets the closest
/// point sit at the base itself, where the link's Jacobian vanishes.
inline double first_link_parameter(double s, double link_length,
                                   double min_offset) {
  if (link_length <= 0.0) return s;
  return std::max(s, std::min(1.0, min_offset / link_length));
}

}  // namespace bis::robots

#endif  // BIS_ROBOTS_COMMON_SEGMENT_HPP_
