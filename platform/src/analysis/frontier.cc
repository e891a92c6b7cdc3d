#include "analysis/frontier.h"

#include <algorithm>

namespace bis::host {
namespace {

// > 0 when o -> a -> b turns left (counter-clockwise).
double cross(const TradeoffPoint& o, const TradeoffPoint& a,
             const TradeoffPoint& b) {
  return (a.safety - o.safety) * (b.efficiency - o.efficiency) -
         (a.efficiency - o.efficiency) * (b.safety - o.safety);
}

}  // namespace

std::vector<TradeoffPoint> upper_right_frontier(
    const std::vector<TradeoffPoint>& points) {
  std::vector<TradeoffPoint> sorted = points;
  // A stable sort keeps the first listed of equal points in front, and the
  // duplicate removal below keeps that one.
  std::stable_sort(sorted.begin(), sorted.end(),
                   [](const TradeoffPoint& a, const TradeoffPoint& b) {
                     if (a.safety != b.safety) return a.safety < b.safety;
                     return a.efficiency < b.efficiency;
                   });
  sorted.erase(std::unique(sorted.begin(), sorted.end(),
                           [](const TradeoffPoint& a, const TradeoffPoint& b) {
                             return a.safety == b.safety &&
                                    a.efficiency == b.efficiency;
                           }),
               sorted.end());
  // Andrew's monotone chain, upper hull only. Popping on cross >= 0 drops
  // collinear points and, at equal safety, all but the highest point, so
  // the hull ends at R.
  std::vector<TradeoffPoint> hull;
  for (const auto& p : sorted) {
    while (hull.size() >= 2 &&
           cross(hull[hull.size() - 2], hull.back(), p) >= 0)
      hull.pop_back();
    hull.push_back(p);
  }
  if (hull.empty()) return hull;
  // T: the last vertex of maximum efficiency (the upper hull rises, then
  // falls; a flat top keeps its right end).
  size_t top = 0;
  for (size_t i = 1; i < hull.size(); ++i)
    if (hull[i].efficiency >= hull[top].efficiency) top = i;
  return {hull.begin() + static_cast<std::ptrdiff_t>(top), hull.end()};
}

double frontier_efficiency_at(const std::vector<TradeoffPoint>& frontier,
                              double s) {
  if (frontier.empty()) return 0;
  if (s <= frontier.front().safety) return frontier.front().efficiency;
  if (s > frontier.back().safety) return 0;
  for (size_t i = 1; i < frontier.size(); ++i) {
    const auto& a = frontier[i - 1];
    const auto& b = frontier[i];
    if (s <= b.safety) {
      const double t = (s - a.safety) / (b.safety - a.safety);
      return a.efficiency + t * (b.efficiency - a.efficiency);
    }
  }
  return frontier.back().efficiency;
}

double frontier_area(const std::vector<TradeoffPoint>& frontier, double lo,
                     double hi) {
  if (frontier.empty() || !(hi > lo)) return 0;
  // Between consecutive breakpoints (lo, the vertices inside (lo, hi), hi)
  // the function is linear, so the trapezoid rule is exact. The last vertex
  // is a breakpoint whenever it lies inside, so no piece straddles the drop
  // to 0 after it; pieces right of it contribute nothing.
  std::vector<double> xs = {lo};
  for (const auto& p : frontier)
    if (p.safety > lo && p.safety < hi) xs.push_back(p.safety);
  xs.push_back(hi);
  const double last = frontier.back().safety;
  double area = 0;
  for (size_t i = 1; i < xs.size() && xs[i - 1] < last; ++i) {
    const double a = xs[i - 1], b = xs[i];
    area += 0.5 *
            (frontier_efficiency_at(frontier, a) +
             frontier_efficiency_at(frontier, b)) *
            (b - a);
  }
  return area;
}

}  // namespace bis::host
