#include "analysis/hybrid_score.h"

namespace bis::host {

bool qualifies(const TradeoffPoint& point, HybridRule rule) {
  if (point.episodes <= 0 || point.failed != 0) return false;
  switch (rule) {
    case HybridRule::kBis:
      return point.collisions < kBisCollisionThreshold;
    case HybridRule::kStrict:
      return point.collisions == 0;
  }
  return false;
}

namespace {

// The best of the points that pass `admit`: one selection and tie-break
// for every rule.
template <typename Admit>
HybridScore best_of(const std::vector<TradeoffPoint>& points, Admit admit) {
  const TradeoffPoint* best = nullptr;
  for (const auto& p : points) {
    if (!admit(p)) continue;
    // Strict comparisons keep the first listed on a complete tie.
    const bool better =
        best == nullptr || p.efficiency > best->efficiency ||
        (p.efficiency == best->efficiency &&
         (p.safety > best->safety ||
          (p.safety == best->safety && p.collisions < best->collisions)));
    if (better) best = &p;
  }
  HybridScore score;
  if (best != nullptr) {
    score.value = best->efficiency;
    score.configuration = best->configuration;
  }
  return score;
}

}  // namespace

HybridScore hybrid_score(const std::vector<TradeoffPoint>& points,
                         HybridRule rule) {
  return best_of(points,
                 [rule](const TradeoffPoint& p) { return qualifies(p, rule); });
}

HybridScore hybrid_score_below(const std::vector<TradeoffPoint>& points,
                               double threshold) {
  return best_of(points, [threshold](const TradeoffPoint& p) {
    return p.episodes > 0 && p.failed == 0 && p.collisions < threshold;
  });
}

}  // namespace bis::host
