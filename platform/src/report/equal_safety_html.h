// The report's "Efficiency at equal safety" section: each method against
// the baseline its experiment names, at every collision threshold, with the
// same numbers as the leaderboard's section (equal_safety_report.h).
#ifndef BIS_HOST_REPORT_EQUAL_SAFETY_HTML_H_
#define BIS_HOST_REPORT_EQUAL_SAFETY_HTML_H_

#include <string>

#include "report/report_data.h"

namespace bis::host {

/// The section (a heading, what the numbers are, and one table, id
/// "equal-safety", with a row per model, pair and threshold: both scores
/// with their intervals, the difference with its interval, P(both), the
/// relative change, P(improvement) and the verdict); empty when
/// data.equal_safety is (the result declares no baseline).
std::string equal_safety_html(const ReportData& data);

}  // namespace bis::host

#endif  // BIS_HOST_REPORT_EQUAL_SAFETY_HTML_H_
