// Angle helpers shared by the robot models.
#ifndef BIS_ROBOTS_COMMON_ANGLES_HPP_
#define BIS_ROBOTS_COMMON_ANGLES_HPP_

#include <cmath>
#include <numbers>

namespace bis::robots {

/// The angle equal to `angle` modulo 2 pi in (-pi, pi].
inline double wrap_angle(double angle) {
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  double wrapped = std::remainder(angle, kTwoPi);  // in [-pi, pi]
  if (wrapped <= -std::numbers::pi) wrapped += kTwoPi;
  return wrapped;
}

}  // namespace bis::robots

#endif  // BIS_ROBOTS_COMMON_ANGLES_HPP_
