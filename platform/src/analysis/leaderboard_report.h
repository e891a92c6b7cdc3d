// The leaderboard: hybrid-score tables and the configurations behind them,
// as terminal text and as Markdown.
#ifndef BIS_HOST_ANALYSIS_LEADERBOARD_REPORT_H_
#define BIS_HOST_ANALYSIS_LEADERBOARD_REPORT_H_

#include <string>
#include <vector>

#include "analysis/method_analysis.h"
#include "analysis/score_table.h"
#include "bis/result.pb.h"

namespace bis::host {

/// The hybrid scores of the paper's Table I (Ball, Unicycle, SCARA,
/// RobotArm x SSS, BFM, SSA, SMA, PFM; NaN for its "null"), shown beside
/// ours for comparison.
struct PaperTable {
  std::vector<std::string> models;          // our plugin names for its columns
  std::vector<std::string> methods;         // our controller names for its rows
  std::vector<std::vector<double>> scores;  // [method][model]
};
const PaperTable& paper_hybrid_scores();

/// Rows (methods) in the paper's order (sss, bfm, ssa, sma, pfm), then any
/// other method in the table's order.
std::vector<size_t> method_display_order(const ScoreTable& table);

/// The hybrid-score table as aligned text, methods as rows and models as
/// columns like the paper; best in a row of a model's column is marked "*",
/// second "+". `rule` picks the BIS or the strict variant.
std::string score_table_text(const ScoreTable& table);

/// The whole leaderboard as Markdown: both hybrid-score tables (best in
/// bold, second underlined, as the paper), the paper's table beside ours,
/// the configuration behind every score, and each method's frontier area
/// over its model's common safety range.
std::string leaderboard_markdown(const bis::v1::ResultFile& result,
                                 const std::vector<RobotAnalysis>& robots);

}  // namespace bis::host

#endif  // BIS_HOST_ANALYSIS_LEADERBOARD_REPORT_H_
