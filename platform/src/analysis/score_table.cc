#include "analysis/score_table.h"

#include <algorithm>

namespace bis::host {

ScoreTable hybrid_score_table(const std::vector<RobotAnalysis>& robots,
                              HybridRule rule) {
  ScoreTable table;
  for (const auto& r : robots)
    for (const auto& m : r.methods)
      if (std::find(table.methods.begin(), table.methods.end(),
                    m.controller_label) == table.methods.end())
        table.methods.push_back(m.controller_label);
  for (const auto& r : robots) {
    table.models.push_back(r.robot);
    std::vector<std::optional<double>> row(table.methods.size());
    for (const auto& m : r.methods) {
      const auto col = std::find(table.methods.begin(), table.methods.end(),
                                 m.controller_label) -
                       table.methods.begin();
      row[static_cast<size_t>(col)] =
          (rule == HybridRule::kBis ? m.hybrid : m.strict).value;
    }
    table.scores.push_back(std::move(row));
  }
  return table;
}

std::vector<Rank> rank_row(const std::vector<std::optional<double>>& row) {
  std::optional<double> best, second;
  for (const auto& v : row) {
    if (!v) continue;
    if (!best || *v > *best) {
      if (best) second = best;
      best = v;
    } else if (*v < *best && (!second || *v > *second)) {
      second = v;
    }
  }
  std::vector<Rank> ranks(row.size(), Rank::kNone);
  for (size_t i = 0; i < row.size(); ++i) {
    if (!row[i]) continue;
    if (*row[i] == *best) {
      ranks[i] = Rank::kBest;
    } else if (second && *row[i] == *second) {
      ranks[i] = Rank::kSecond;
    }
  }
  return ranks;
}

std::vector<std::vector<Rank>> rank_table(const ScoreTable& table) {
  std::vector<std::vector<Rank>> out;
  for (const auto& row : table.scores) out.push_back(rank_row(row));
  return out;
}

}  // namespace bis::host
