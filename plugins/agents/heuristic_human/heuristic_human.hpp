// heuristic_human: BIS's scripted human, which generates the passive
// human's motion (docs/original-semantics.md, "The heuristic human").
//
// The human is a ball (2 or 3 dimensions). With dp = goal_position - position
// and its distance |dp|:
//   direction = dp / max_i |dp_i|      (largest component +-1; 0 if dp = 0)
//   velocity_error = (goal_velocity - velocity) / max_i |goal_velocity_i -
//                    velocity_i|        (largest component +-1; 0 if zero)
//   |dp| > far_distance (2):          a = A * direction
//   near_distance (1) < |dp| <= far:  a = A * (0.7 direction + 0.3
//                                       velocity_error) + sigma n
//   |dp| <= near_distance:            a = A * (0.6 direction + 0.4
//                                       velocity_error) + sigma n
// with A = max_acceleration (4 m/s^2), sigma = noise_sigma (0.05 m/s^2) and
// n the episode's standard normal draws, one per component. The original's
// noise is known for the middle band; the near band is "blended" the same
// way, so it gets the same noise. Each component is finally clipped to
// [-A, A], the ball's own acceleration bound. Units: m, m/s, m/s^2.
#ifndef BIS_AGENTS_HEURISTIC_HUMAN_HEURISTIC_HUMAN_HPP_
#define BIS_AGENTS_HEURISTIC_HUMAN_HEURISTIC_HUMAN_HPP_

#include <Eigen/Core>

#include "bis/plugin.hpp"

namespace bis::agents {

class HeuristicHuman {
 public:
  static constexpr const char* kName = "heuristic_human";
  static constexpr const char* kVersion = "1.0.0";
  static constexpr const char* kSummary =
      "BIS's scripted human: head for the goal, blend in the velocity error "
      "near it, with noise.";
  static constexpr bis_param_decl kParams[] = {
      real_param("max_acceleration", 4.0, 0.0, 1e3,
                 "Acceleration scale and per-component bound (m/s^2)."),
      real_param("far_distance", 2.0, 0.0, 1e3,
                 "Goal distance beyond which the human heads straight for it "
                 "(m)."),
      real_param("near_distance", 1.0, 0.0, 1e3,
                 "Goal distance within which the near blend applies (m)."),
      real_param("middle_direction_weight", 0.7, 0.0, 1.0,
                 "Weight of the goal direction between near and far; the "
                 "velocity error gets the rest."),
      real_param("near_direction_weight", 0.6, 0.0, 1.0,
                 "Weight of the goal direction within near_distance; the "
                 "velocity error gets the rest."),
      real_param("noise_sigma", 0.05, 0.0, 1e2,
                 "Standard deviation of the acceleration noise within "
                 "far_distance (m/s^2)."),
  };

  explicit HeuristicHuman(const Params& params)
      : max_acceleration_(params.real("max_acceleration")),
        far_distance_(params.real("far_distance")),
        near_distance_(params.real("near_distance")),
        middle_direction_weight_(params.real("middle_direction_weight")),
        near_direction_weight_(params.real("near_direction_weight")),
        noise_sigma_(params.real("noise_sigma")) {
    if (!(near_distance_ <= far_distance_)) {
      throw Error(BIS_STATUS_INVALID_ARGUMENT,
                  "heuristic_human: near_distance exceeds far_distance");
    }
  }

  /// Components beyond dim are zero on input and ignored on output.
  Vec3 act(int, const Vec3& position, const Vec3& velocity,
           const Vec3& goal_position, const Vec3& goal_velocity,
           const Vec3& standard_normals) const {
    const Vec3 dp = goal_position - position;
    const Vec3 direction = unit_max_component(dp);
    const double distance = dp.norm();
    if (distance > far_distance_) return max_acceleration_ * direction;
    const double w = distance > near_distance_ ? middle_direction_weight_
                                               : near_direction_weight_;
    const Vec3 velocity_error = unit_max_component(goal_velocity - velocity);
    const Vec3 a =
        max_acceleration_ * (w * direction + (1.0 - w) * velocity_error) +
        noise_sigma_ * standard_normals;
    return a.cwiseMax(-max_acceleration_).cwiseMin(max_acceleration_);
  }

 private:
  // v scaled so that its largest component has magnitude 1; 0 for v = 0.
  static Vec3 unit_max_component(const Vec3& v) {
    const double largest = v.cwiseAbs().maxCoeff();
    return largest > 0.0 ? Vec3(v / largest) : Vec3::Zero();
  }

  double max_acceleration_;
  double far_distance_;
  double near_distance_;
  double middle_direction_weight_;
  double near_direction_weight_;
  double noise_sigma_;
};

}  // namespace bis::agents

#endif  // BIS_AGENTS_HEURISTIC_HUMAN_HEURISTIC_HUMAN_HPP_
