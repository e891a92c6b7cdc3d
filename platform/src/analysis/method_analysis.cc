#include "analysis/method_analysis.h"

#include <algorithm>

namespace bis::host {

std::vector<RobotAnalysis> analyze_results(const bis::v1::ResultFile& result) {
  std::vector<RobotAnalysis> robots;
  for (auto& m : group_by_method(result)) {
    auto it = std::find_if(robots.begin(), robots.end(),
                           [&](const auto& r) { return r.robot == m.robot; });
    if (it == robots.end()) {
      robots.push_back({m.robot, 0, 0, {}});
      it = robots.end() - 1;
    }
    MethodAnalysis a;
    a.robot = m.robot;
    a.controller_label = m.controller_label;
    a.points = std::move(m.points);
    a.frontier = upper_right_frontier(a.points);
    a.hybrid = hybrid_score(a.points, HybridRule::kBis);
    a.strict = hybrid_score(a.points, HybridRule::kStrict);
    it->methods.push_back(std::move(a));
  }
  for (auto& r : robots) {
    bool any = false;
    double lo = 0;
    for (const auto& m : r.methods) {
      if (m.frontier.empty()) continue;
      lo = any ? std::max(lo, m.frontier.front().safety)
               : m.frontier.front().safety;
      any = true;
    }
    r.safety_lo = any && lo < 0 ? lo : 0;
    r.safety_hi = 0;
    for (auto& m : r.methods)
      if (!m.points.empty())
        m.frontier_area = frontier_area(m.frontier, r.safety_lo, r.safety_hi);
  }
  return robots;
}

}  // namespace bis::host
