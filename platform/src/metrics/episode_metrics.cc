#include "metrics/episode_metrics.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace bis::host {

void EpisodeMetrics::score_pair(int frame, int k, double distance,
                                double distance_rate) {
  if (k < 0) throw std::invalid_argument("pair index must be >= 0");
  if (k >= pair_count()) pairs_.resize(k + 1);
  PairScore& p = pairs_[k];
  // The single-pair rules, unchanged. The safety expressions are the same
  // operations in the same order as before per-pair scoring, so pair 0's sum
  // (and with one pair, the total) is bit-identical to the old results.
  p.nearest = std::min(p.nearest, distance);
  if (distance < options_.safe_distance) {
    ++p.collision_frames;
    frame_in_collision_ = true;
    if (frame - p.last_collision_frame > options_.collision_gap) {
      ++p.collisions;
      p.hit_frames.push_back(frame);
    }
    p.last_collision_frame = frame;
  }
  if (distance < options_.score_distance) {
    const double weight = std::log(distance / options_.score_distance);  // < 0
    if (options_.paper_safety) {
      p.safety -= weight * distance_rate;
    } else if (distance_rate < 0) {
      p.safety += weight * std::abs(distance_rate);
    }
  }
}

void EpisodeMetrics::end_frame() {
  if (frame_in_collision_) ++collision_frames_;
  frame_in_collision_ = false;
}

void EpisodeMetrics::score_frame(int frame, double distance,
                                 double distance_rate) {
  score_pair(frame, 0, distance, distance_rate);
  end_frame();
}

int EpisodeMetrics::collisions() const {
  int n = 0;
  for (const PairScore& p : pairs_) n += p.collisions;
  return n;
}

double EpisodeMetrics::safety() const {
  if (pairs_.empty()) return 0.0;
  // Start from pair 0's value rather than from 0.0: 0.0 + x is not always x
  // (0.0 + -0.0 is +0.0), and one pair must give its own sum bit for bit.
  double s = pairs_[0].safety;
  for (size_t k = 1; k < pairs_.size(); ++k) s += pairs_[k].safety;
  return s;
}

double EpisodeMetrics::nearest_distance() const {
  double d = std::numeric_limits<double>::infinity();
  for (const PairScore& p : pairs_) d = std::min(d, p.nearest);
  return d;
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
  out->set_collisions(collisions());
  out->set_collision_frames(collision_frames_);
  out->set_safety(safety());
  const double nearest = nearest_distance();
  out->set_nearest_distance(std::isfinite(nearest) ? nearest : 0.0);
  const double frames = std::max(control_frames_, 1);
  out->set_intervention_fraction(intervened_frames_ / frames);
  out->set_mean_correction(correction_sum_ / frames);
  out->set_infeasible_frames(infeasible_frames_);
}

void EpisodeMetrics::fill_pair(int k, bis::v1::EntityResult* out) const {
  const PairScore& p = pair(k);
  out->set_collisions(p.collisions);
  out->set_collision_frames(p.collision_frames);
  out->set_safety(p.safety);
  out->set_nearest_distance(p.nearest);
  for (int f : p.hit_frames) out->add_hit_frames(static_cast<uint32_t>(f));
}

}  // namespace bis::host
