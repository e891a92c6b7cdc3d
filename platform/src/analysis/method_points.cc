#include "analysis/method_points.h"

#include <map>
#include <utility>

namespace bis::host {

std::string method_label(const bis::v1::Configuration& configuration) {
  return configuration.controller_label().empty()
             ? configuration.controller()
             : configuration.controller_label();
}

std::vector<MethodPoints> group_by_method(const bis::v1::ResultFile& result) {
  const int n = result.configurations_size();
  std::vector<const bis::v1::Aggregate*> aggregate_of(n, nullptr);
  for (int i = 0; i < result.aggregates_size(); ++i) {
    const auto& agg = result.aggregates(i);
    const std::string field =
        "aggregates[" + std::to_string(i) + "].configuration";
    if (agg.configuration() >= static_cast<uint32_t>(n))
      throw AnalysisError(field + ": " + std::to_string(agg.configuration()) +
                          " is out of range (" + std::to_string(n) +
                          " configurations)");
    if (aggregate_of[agg.configuration()] != nullptr)
      throw AnalysisError(field + ": configuration " +
                          std::to_string(agg.configuration()) +
                          " already has an aggregate");
    aggregate_of[agg.configuration()] = &agg;
  }

  std::vector<MethodPoints> methods;
  std::map<std::pair<std::string, std::string>, size_t> index;
  for (int c = 0; c < n; ++c) {
    const auto& config = result.configurations(c);
    const auto key = std::make_pair(config.robot(), method_label(config));
    auto [it, inserted] = index.emplace(key, methods.size());
    if (inserted) methods.push_back({key.first, key.second, {}});
    const auto* agg = aggregate_of[c];
    if (agg == nullptr || agg->episodes() == 0) continue;
    TradeoffPoint p;
    p.safety = agg->mean().safety();
    p.efficiency = agg->mean().efficiency();
    p.collisions = agg->mean().collisions();
    p.configuration = c;
    p.episodes = static_cast<int>(agg->episodes());
    p.failed = static_cast<int>(agg->failed());
    methods[it->second].points.push_back(p);
  }
  return methods;
}

}  // namespace bis::host
