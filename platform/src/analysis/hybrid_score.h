// The hybrid score of a method: its best efficiency among the
// configurations that (almost) never collide.
#ifndef BIS_HOST_ANALYSIS_HYBRID_SCORE_H_
#define BIS_HOST_ANALYSIS_HYBRID_SCORE_H_

#include <optional>
#include <vector>

#include "analysis/method_points.h"

namespace bis::host {

/// BIS's threshold: a configuration qualifies when its mean collision count
/// per episode is strictly below this (with 30 episodes, 1 collision passes
/// at 1/30, 2 fail at 2/30).
inline constexpr double kBisCollisionThreshold = 0.05;

/// Which configurations qualify for the hybrid score.
enum class HybridRule {
  /// Mean collisions per episode < kBisCollisionThreshold (BIS's rule).
  kBis,
  /// Zero collisions in every episode, i.e. mean collisions == 0 (the
  /// counts are non-negative, so the mean is 0 exactly when all are).
  kStrict,
};

/// A method's hybrid score under one rule.
struct HybridScore {
  /// The score: the largest mean efficiency over qualifying
  /// configurations; empty ("null") when none qualifies.
  std::optional<double> value;
  /// Index into ResultFile.configurations of the configuration behind the
  /// score; -1 when value is empty.
  int configuration = -1;
};

/// True when `point` qualifies under `rule`. Besides the collision rule, a
/// configuration qualifies only if all its episodes are OK (failed == 0)
/// and it has at least one: means over a subset of the scenarios are not
/// comparable with full ones.
bool qualifies(const TradeoffPoint& point, HybridRule rule);

/// The hybrid score of a method's points (as from group_by_method). Among
/// qualifying configurations of equal best efficiency the one chosen is the
/// safest (largest safety), then the one with fewer mean collisions, then
/// the one listed first.
HybridScore hybrid_score(const std::vector<TradeoffPoint>& points,
                         HybridRule rule);

/// The BIS rule with another collision threshold: the hybrid score over the
/// points with mean collisions per episode strictly below `threshold` (and,
/// as qualifies() requires, all episodes OK), with hybrid_score()'s
/// tie-break. With kBisCollisionThreshold it is hybrid_score(points,
/// HybridRule::kBis), to the bit. The equal-safety comparison scores
/// methods at several such thresholds.
HybridScore hybrid_score_below(const std::vector<TradeoffPoint>& points,
                               double threshold);

}  // namespace bis::host

#endif  // BIS_HOST_ANALYSIS_HYBRID_SCORE_H_
