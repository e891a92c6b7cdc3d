// The hybrid-score table of a leaderboard: robot models x methods, with the
// best and second best entry of each model marked.
#ifndef BIS_HOST_ANALYSIS_SCORE_TABLE_H_
#define BIS_HOST_ANALYSIS_SCORE_TABLE_H_

#include <optional>
#include <string>
#include <vector>

#include "analysis/hybrid_score.h"
#include "analysis/method_analysis.h"

namespace bis::host {

/// How an entry of a row ranks among the row's non-null entries.
enum class Rank {
  kNone,    // null, or below the second best value
  kBest,    // equal to the row's largest value
  kSecond,  // equal to the row's largest value below the best
};

/// Scores by model (rows) and method (columns).
struct ScoreTable {
  /// Row names: robot models, in the order of the analysis.
  std::vector<std::string> models;
  /// Column names: controller labels, each listed once, in the order they
  /// first appear across the models.
  std::vector<std::string> methods;
  /// scores[row][column]; empty ("null") when the method has no qualifying
  /// configuration on that model or was not run on it.
  std::vector<std::vector<std::optional<double>>> scores;
};

/// The table of hybrid scores under `rule` (kBis: MethodAnalysis::hybrid,
/// kStrict: ::strict).
ScoreTable hybrid_score_table(const std::vector<RobotAnalysis>& robots,
                              HybridRule rule);

/// Ranks one row, entry by entry (same length as `row`), with dense ranks:
/// every entry equal to the row's largest value is kBest; every entry equal
/// to the largest value strictly below it is kSecond; the rest, and nulls,
/// are kNone. A row with no values has no best; a row whose values are all
/// equal has no second. Values are compared exactly.
std::vector<Rank> rank_row(const std::vector<std::optional<double>>& row);

/// rank_row for every row of the table, indexed as ScoreTable::scores.
std::vector<std::vector<Rank>> rank_table(const ScoreTable& table);

}  // namespace bis::host

#endif  // BIS_HOST_ANALYSIS_SCORE_TABLE_H_
