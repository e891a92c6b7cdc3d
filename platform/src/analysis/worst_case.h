// What a falsification says per robot model and method: how often a search
// found a collision, with its interval, how far the human had to deviate
// from its recording (the robustness margin), and the closest approach.
#ifndef BIS_HOST_ANALYSIS_WORST_CASE_H_
#define BIS_HOST_ANALYSIS_WORST_CASE_H_

#include <string>
#include <vector>

#include "bis/certificate.pb.h"
#include "bis/falsification.pb.h"

namespace bis::host {

/// The Wilson score interval of a proportion k / n at 95%: unlike the
/// normal approximation it stays within [0, 1] and is not empty at k = 0
/// or k = n, which a search's few dozen trials hit.
struct Proportion {
  double value = 0, low = 0, high = 0;
};
Proportion wilson_interval(int k, int n);

/// One robot model and method (its controller label) of a falsification.
struct WorstCaseRow {
  std::string robot;
  std::string method;
  std::string configuration;  // the id; "several" when the rows mix ids
  int searches = 0;
  int found = 0;
  Proportion p_found;  // P(a search finds a collision within its budget)
  /// Over the searches that found one: the median robustness margin (m)
  /// and a 95% bootstrap percentile interval of that median (searches
  /// resampled, a fixed seed); NaN when none found.
  double margin_median, margin_low, margin_high;
  /// The closest approach any search reached (m).
  double nearest = 0;
  /// Mean episodes to the first collision, over the searches that found
  /// one.
  double mean_evaluations_to_collision = 0;
};

/// Rows in first-appearance order of (robot, method).
std::vector<WorstCaseRow> worst_case_rows(
    const bis::v1::FalsificationResult& result);

/// A Markdown table of the rows, with the budget and what the margin means.
std::string worst_case_markdown(const bis::v1::FalsificationResult& result,
                                const std::vector<WorstCaseRow>& rows);

/// One configuration's certificate (bis certify), as a leaderboard shows
/// it beside the method.
struct CertificateRow {
  std::string robot;
  std::string method;  // its controller label
  bis::v1::CertificateResult::Verdict verdict{};
  /// The share of sampled enforced states that are infeasible, with its
  /// 95% Wilson interval.
  Proportion infeasible;
};

/// Rows in the set's order.
std::vector<CertificateRow> certificate_rows(
    const bis::v1::CertificateSet& set);

/// A row's cell: "infeasible 0.59 [0.59, 0.60]", "not falsified", "n/a" (a
/// method with no constraint) or "never enforced".
std::string certificate_cell(const CertificateRow& row);

}  // namespace bis::host

#endif  // BIS_HOST_ANALYSIS_WORST_CASE_H_
