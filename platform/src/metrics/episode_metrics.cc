#include "metrics/episode_metrics.h"

#include <algorithm>
#include <cmath>

namespace bis::host {

void EpisodeMetrics::score_frame(int frame, double distance,
                                 double distance_rate) {
  nearest_ = std::min(nearest_, distance);
  if (distance < options_.safe_distance) {
    ++collision_frames_;
    if (frame - last_collision_frame_ > options_.collision_gap) ++collisions_;
    last_collision_frame_ = frame;
  }
  if (distance < options_.score_distance) {
    const double weight = std::log(distance / options_.score_distance);  // < 0
    if (options_.paper_safety) {
      safety_ -= weight * distance_rate;
    } else if (distance_rate < 0) {
      safety_ += weight * std::abs(distance_rate);
    }
  }
}

void EpisodeMetrics::add_control(bool intervened, double correction,
                                 bool infeasible) {
  ++control_frames_;
  if (intervened) ++intervened_frames_;
  if (infeasible) ++infeasible_frames_;
  correction_sum_ += correction;
}

void EpisodeMetrics::fill(bis::v1::Metrics* out, bool count_human_goals) const {
  out->set_robot_goals(robot_goals_);
  out->set_human_goals(human_goals_);
  out->set_efficiency(robot_goals_ + (count_human_goals ? human_goals_ : 0));
  out->set_collisions(collisions_);
  out->set_collision_frames(collision_frames_);
  out->set_safety(safety_);
  out->set_nearest_distance(std::isfinite(nearest_) ? nearest_ : 0.0);
  const double frames = std::max(control_frames_, 1);
  out->set_intervention_fraction(intervened_frames_ / frames);
  out->set_mean_correction(correction_sum_ / frames);
  out->set_infeasible_frames(infeasible_frames_);
}

}  // namespace bis::host
