// Configuration-by-configuration agreement of a result with a reference
// table of per-configuration means (the original benchmark's results behind
// the paper's Table I, tests/fixtures/original/table1_configurations.csv).
#ifndef BIS_HOST_ANALYSIS_REFERENCE_COMPARISON_H_
#define BIS_HOST_ANALYSIS_REFERENCE_COMPARISON_H_

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "bis/result.pb.h"

namespace bis::host {

/// One row of a reference table: a configuration named by robot,
/// controller and numeric parameters, with its mean metrics.
struct ReferenceRow {
  std::string robot;
  std::string controller;
  std::map<std::string, double> params;  // only the row's non-empty cells
  double efficiency = 0;
  double collisions = 0;
  double safety = 0;
};

/// Reads a CSV with the columns robot, controller, one column per
/// parameter (empty: the method has no such parameter), efficiency,
/// collisions, safety. Throws FileError naming the file, the line and the
/// column of anything malformed.
std::vector<ReferenceRow> read_reference_csv(const std::filesystem::path& path);

/// Agreement of one method (robot model, controller) with the reference.
struct MethodAgreement {
  std::string robot;
  std::string controller;
  int matched = 0;             // configurations found in both
  int only_reference = 0;      // reference rows with no configuration of ours
  double efficiency_mad = 0;   // mean |ours - reference| of mean efficiency
  double collisions_mad = 0;   // the same for mean collisions per episode
  double efficiency_bias = 0;  // mean (ours - reference) of efficiency
  double collisions_bias = 0;  // mean (ours - reference) of collisions
  /// Spearman rank correlation of efficiency over the matched
  /// configurations (average ranks for ties); 0 with fewer than 2.
  double efficiency_spearman = 0;
  /// collisions_bias over the quarter of matched configurations that
  /// collide most in the reference (at least one): whether our counts run
  /// below the reference's where collisions are frequent.
  double collisions_bias_aggressive = 0;
  /// The mean |difference| that noise alone would give, from our own
  /// replications: a configuration's one-run mean varies across its
  /// replications with variance s^2, the reference is one run and ours the
  /// mean of R, so d ~ N(0, s^2 (1 + 1/R)) and E|d| = sqrt(2 / pi) sd(d);
  /// averaged over the matched configurations. 0 with fewer than two
  /// replications. Differences well above it are systematic.
  double efficiency_noise = 0;
  double collisions_noise = 0;
};

/// Matches the configurations of `result` (by robot, controller name and
/// the values of the parameters a reference row names; parameters the row
/// leaves empty are ignored) with `reference`, per (robot, controller) in
/// the reference's order of first appearance. A configuration's figures
/// are its aggregate (means over OK episodes).
std::vector<MethodAgreement> compare_with_reference(
    const bis::v1::ResultFile& result,
    const std::vector<ReferenceRow>& reference);

/// Spearman's rank correlation of two equally long samples (average ranks
/// for ties); 0 when either has no spread or fewer than 2 values.
double spearman(const std::vector<double>& x, const std::vector<double>& y);

}  // namespace bis::host

#endif  // BIS_HOST_ANALYSIS_REFERENCE_COMPARISON_H_
