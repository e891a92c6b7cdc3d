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

HybridScore hybrid_score(const std::vector<TradeoffPoint>& points,
                         HybridRule rule) {
  const TradeoffPoint* best = nullptr;
  for (const auto& p : points) {
    if (!qualifies(p, rule)) continue;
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

}  // namespace bis::host
