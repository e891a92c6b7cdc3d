// Everything the leaderboard and report show about a result file, per
// robot model and method: points, trade-off curve, hybrid scores, areas.
#ifndef BIS_HOST_ANALYSIS_METHOD_ANALYSIS_H_
#define BIS_HOST_ANALYSIS_METHOD_ANALYSIS_H_

#include <optional>
#include <string>
#include <vector>

#include "analysis/frontier.h"
#include "analysis/hybrid_score.h"
#include "analysis/method_points.h"
#include "bis/result.pb.h"

namespace bis::host {

/// One method (robot model, controller label) of a result file.
struct MethodAnalysis {
  std::string robot;
  std::string controller_label;
  /// As MethodPoints::points: one per configuration with an OK episode.
  std::vector<TradeoffPoint> points;
  /// upper_right_frontier(points).
  std::vector<TradeoffPoint> frontier;
  /// hybrid_score(points, HybridRule::kBis) and (..., kStrict).
  HybridScore hybrid;
  HybridScore strict;
  /// frontier_area(frontier, RobotAnalysis::safety_lo, safety_hi): the
  /// area under this method's trade-off curve over its robot's common
  /// safety range. Empty when the method has no points. Inside the common
  /// range a method's curve is never extended to the left (the range
  /// starts at or right of every method's first vertex); right of its
  /// safest vertex it counts as efficiency 0, so a method that cannot
  /// reach the safer part of the range is penalised for it.
  std::optional<double> frontier_area;
};

/// The methods of one robot model and the safety range their areas share.
struct RobotAnalysis {
  std::string robot;
  /// The common safety range [safety_lo, safety_hi]: safety_lo is the
  /// largest, over the methods that have points, of the safety of the
  /// method's first frontier vertex (its least safe Pareto point, the one
  /// of highest efficiency), so every such method's curve covers the range
  /// from the left; safety_hi is 0, the best possible safety score. When
  /// safety_lo >= 0 (every method has a point of perfect safety) or no
  /// method has points, both are 0 and every area is 0 (or empty).
  double safety_lo = 0;
  double safety_hi = 0;
  /// In the order the methods' first configurations appear in the file.
  std::vector<MethodAnalysis> methods;
};

/// Analyses `result`: robots in the order their first configuration
/// appears, methods as group_by_method gives them. Throws AnalysisError as
/// group_by_method does.
std::vector<RobotAnalysis> analyze_results(const bis::v1::ResultFile& result);

}  // namespace bis::host

#endif  // BIS_HOST_ANALYSIS_METHOD_ANALYSIS_H_
