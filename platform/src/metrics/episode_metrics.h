// The per-episode metrics of the benchmark (REFERENCE.md, "Metrics").
#ifndef BIS_HOST_METRICS_EPISODE_METRICS_H_
#define BIS_HOST_METRICS_EPISODE_METRICS_H_

#include <limits>

#include "bis/result.pb.h"

namespace bis::host {

struct MetricOptions {
  /// A frame is in collision when d < safe_distance.
  double safe_distance = 1.0;
  /// The safety score accumulates only where d < score_distance (d_s).
  double score_distance = 2.0;
  /// A collision counts when more than this many frames passed since the
  /// last frame in collision, so one long contact counts once.
  int collision_gap = 5;
  /// false: BIS's score (approaching frames only); true: the paper's formula.
  bool paper_safety = false;
};

/// Accumulates one episode's metrics frame by frame.
class EpisodeMetrics {
 public:
  explicit EpisodeMetrics(const MetricOptions& options) : options_(options) {}

  /// Scores frame `frame` from its distance d and its rate d_dot.
  void score_frame(int frame, double distance, double distance_rate);
  /// Records one control decision: whether the controller intervened, the
  /// size of its correction |u - u0| and whether its problem was infeasible.
  void add_control(bool intervened, double correction, bool infeasible);
  void robot_goal_reached() { ++robot_goals_; }
  void human_goal_reached() { ++human_goals_; }

  /// Writes the metrics; efficiency counts the human's goals only when
  /// `count_human_goals` (interactive mode).
  void fill(bis::v1::Metrics* out, bool count_human_goals) const;

  int collisions() const { return collisions_; }
  double safety() const { return safety_; }

 private:
  MetricOptions options_;
  int collisions_ = 0;
  int collision_frames_ = 0;
  int last_collision_frame_ = std::numeric_limits<int>::min() / 2;
  double safety_ = 0;
  double nearest_ = std::numeric_limits<double>::infinity();
  int control_frames_ = 0;
  int intervened_frames_ = 0;
  int infeasible_frames_ = 0;
  double correction_sum_ = 0;
  int robot_goals_ = 0;
  int human_goals_ = 0;
};

}  // namespace bis::host

#endif  // BIS_HOST_METRICS_EPISODE_METRICS_H_
