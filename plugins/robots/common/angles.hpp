// Angle helpers shared by the robot models.
#ifndef BIS_ROBOTS_COMMON_ANGLES_HPP_
#define BIS_ROBOTS_COMMON_ANGLES_HPP_

#include <Eigen/Core>
#include <cmath>
#include <cstring>
#include <numbers>

namespace bis::robots {

/// The angle equal to `angle` modulo 2 pi in (-pi, pi].
inline double wrap_angle(double angle) {
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  double wrapped = std::remainder(angle, kTwoPi);  // in [-pi, pi]
  if (wrapped <= -std::numbers::pi) wrapped += kTwoPi;
  return wrapped;
}

/// cos and sin of one angle, remembered for the last two angles (the
/// unicycle's heading, the 4-DoF arm's yaw), bit for bit those of computing
/// them afresh.
class AngleTrig {
 public:
  /// (cos angle, sin angle, 0).
  Eigen::Vector3d direction(double angle) const {
    for (Slot& slot : slots_) {
      if (slot.valid && std::memcmp(&slot.angle, &angle, sizeof angle) == 0)
        return slot.direction;
    }
    Slot& slot = slots_[next_];
    next_ = 1 - next_;
    slot.direction = Eigen::Vector3d(std::cos(angle), std::sin(angle), 0.0);
    slot.angle = angle;
    slot.valid = true;
    return slot.direction;
  }

 private:
  struct Slot {
    double angle = 0.0;
    Eigen::Vector3d direction;
    bool valid = false;
  };
  mutable Slot slots_[2];
  mutable int next_ = 0;
};

}  // namespace bis::robots

#endif  // BIS_ROBOTS_COMMON_ANGLES_HPP_
