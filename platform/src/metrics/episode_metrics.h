// The per-episode metrics of the benchmark (docs/original-semantics.md,
// "Metrics"), per pair (the robot and a human or an obstacle) and in total.
#ifndef BIS_HOST_METRICS_EPISODE_METRICS_H_
#define BIS_HOST_METRICS_EPISODE_METRICS_H_

#include <limits>
#include <vector>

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

/// The metrics of one pair (the robot and one entity) over an episode, with
/// the same rules and thresholds as the totals but applied to this pair
/// alone: the 5-frame rule looks only at this pair's frames in collision, so
/// each entity is its own contact.
struct PairScore {
  /// Collisions counted by the 5-frame rule on this pair.
  int collisions = 0;
  /// Frames in which this pair was in collision (d < safe_distance).
  int collision_frames = 0;
  /// The last frame in which this pair was in collision; far in the past
  /// while there was none, so the first contact always counts.
  int last_collision_frame = std::numeric_limits<int>::min() / 2;
  /// This pair's share of the safety score (<= 0 under BIS's rule).
  double safety = 0;
  /// Minimum d of this pair; infinity while the pair was never scored.
  double nearest = std::numeric_limits<double>::infinity();
  /// The frame of each counted collision, in order: who was hit, and when.
  /// hit_frames.size() == collisions.
  std::vector<int> hit_frames;
};

/// Accumulates one episode's metrics frame by frame.
///
/// A frame with several pairs is scored as score_pair() for each pair k,
/// then end_frame(). A world with one pair may use score_frame(), which is
/// exactly that for pair 0 and gives the single-pair numbers bit for bit.
///
/// Totals (what fill() writes into Metrics):
///   - collisions: the sum over pairs (integers, so exact);
///   - collision_frames: the frames in which any pair was in collision (a
///     frame with two pairs in collision counts once);
///   - safety: pair 0's sum, then each further pair's added in pair order;
///   - nearest_distance: the minimum over pairs.
class EpisodeMetrics {
 public:
  explicit EpisodeMetrics(const MetricOptions& options) : options_(options) {}

  /// Scores pair k (>= 0) in frame `frame` from its distance d and its rate
  /// d_dot. Pairs are created on first use; call at most once per pair and
  /// frame, with non-decreasing frames, and close the frame with end_frame().
  void score_pair(int frame, int k, double distance, double distance_rate);
  /// Closes the frame whose pairs score_pair() scored: it counts in the total
  /// collision_frames when any of them was in collision.
  void end_frame();
  /// Scores frame `frame` of a one-pair world: score_pair(frame, 0, ...)
  /// followed by end_frame().
  void score_frame(int frame, double distance, double distance_rate);

  /// Records one control decision: whether the controller intervened, the
  /// size of its correction |u - u0| and whether its problem was infeasible.
  void add_control(bool intervened, double correction, bool infeasible);
  void robot_goal_reached() { ++robot_goals_; }
  void human_goal_reached() { ++human_goals_; }

  /// Writes the metrics (the totals); efficiency counts the human's goals
  /// only when `count_human_goals` (interactive mode).
  void fill(bis::v1::Metrics* out, bool count_human_goals) const;

  /// Writes pair k's metrics (collisions, collision frames, safety, nearest
  /// distance, hit frames) into its entity record, 0 <= k < pair_count().
  void fill_pair(int k, bis::v1::EntityResult* out) const;

  /// Number of pairs seen so far (1 + the largest k scored).
  int pair_count() const { return static_cast<int>(pairs_.size()); }
  /// The metrics of pair k, 0 <= k < pair_count().
  const PairScore& pair(int k) const { return pairs_.at(k); }

  /// Total collisions (sum over pairs).
  int collisions() const;
  /// Frames in which any pair was in collision.
  int collision_frames() const { return collision_frames_; }
  /// Total safety score (pair 0's, then the others added in pair order).
  double safety() const;
  /// Minimum d over all pairs; infinity when nothing was scored.
  double nearest_distance() const;

 private:
  MetricOptions options_;
  std::vector<PairScore> pairs_;
  int collision_frames_ = 0;
  /// Whether a pair scored since the last end_frame() was in collision.
  bool frame_in_collision_ = false;
  int control_frames_ = 0;
  int intervened_frames_ = 0;
  int infeasible_frames_ = 0;
  double correction_sum_ = 0;
  int robot_goals_ = 0;
  int human_goals_ = 0;
};

}  // namespace bis::host

#endif  // BIS_HOST_METRICS_EPISODE_METRICS_H_
