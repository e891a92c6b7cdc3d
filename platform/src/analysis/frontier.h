// The trade-off curve of a method: the upper-right part of the convex hull
// of its (safety, efficiency) points, and the area under it.
#ifndef BIS_HOST_ANALYSIS_FRONTIER_H_
#define BIS_HOST_ANALYSIS_FRONTIER_H_

#include <vector>

#include "analysis/method_points.h"

namespace bis::host {

/// The upper-right convex-hull frontier of `points` (safety on the x axis,
/// efficiency on the y axis; larger is better on both).
///
/// Definition: let T be the point of largest efficiency (ties: the one of
/// largest safety) and R the point of largest safety (ties: the one of
/// largest efficiency). The frontier is the chain of convex-hull vertices
/// from T clockwise to R, i.e. the part of the upper hull right of T.
/// Properties of the returned vector:
///  - ordered by safety, strictly increasing; efficiency strictly
///    decreases along it, so every vertex is Pareto-optimal;
///  - only corners: a point lying on a straight frontier edge (collinear
///    with its neighbours) is not a vertex, and neither is a point equal to
///    or dominated by another;
///  - of several points at exactly the same (safety, efficiency), the one
///    listed first in `points` stands for them (its configuration index is
///    kept);
///  - one point when a single point dominates all others (T == R), and
///    empty only when `points` is empty.
/// Non-finite coordinates are not supported (points must be finite).
std::vector<TradeoffPoint> upper_right_frontier(
    const std::vector<TradeoffPoint>& points);

/// The frontier's efficiency at safety `s`, as a function on the whole
/// line: linear between consecutive vertices; the first vertex's efficiency
/// for s below the first vertex's safety (a safer configuration reaches it,
/// so it is attainable at any weaker safety level); 0 for s above the last
/// vertex's safety (no configuration is that safe). 0 for an empty
/// frontier. At a vertex's own safety it is that vertex's efficiency.
double frontier_efficiency_at(const std::vector<TradeoffPoint>& frontier,
                              double s);

/// The integral of frontier_efficiency_at over safety in [lo, hi]
/// (piecewise-linear, computed exactly by the trapezoid rule on each
/// piece). 0 when hi <= lo or the frontier is empty. `frontier` must be as
/// returned by upper_right_frontier.
double frontier_area(const std::vector<TradeoffPoint>& frontier, double lo,
                     double hi);

}  // namespace bis::host

#endif  // BIS_HOST_ANALYSIS_FRONTIER_H_
