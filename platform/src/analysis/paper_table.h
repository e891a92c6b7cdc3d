// The paper's Table I (its hybrid scores), which leaderboards and reports
// show beside ours, and the paper's order of the methods.
#ifndef BIS_HOST_ANALYSIS_PAPER_TABLE_H_
#define BIS_HOST_ANALYSIS_PAPER_TABLE_H_

#include <string>
#include <vector>

#include "analysis/score_table.h"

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

}  // namespace bis::host

#endif  // BIS_HOST_ANALYSIS_PAPER_TABLE_H_
