// The report's hybrid-score tables: methods as rows and models as columns,
// like the paper's Table I, under the benchmark's rule (with the bootstrap
// interval and P(best) of each score) and the strict rule.
#ifndef BIS_HOST_REPORT_SCORE_TABLES_H_
#define BIS_HOST_REPORT_SCORE_TABLES_H_

#include <string>

#include "bis/result.pb.h"
#include "report/report_data.h"

namespace bis::host {

/// The section: its heading and explanation, then both tables
/// (#scores-bis, #scores-strict).
std::string hybrid_scores_html(const bis::v1::ResultFile& result,
                               const ReportData& data);

}  // namespace bis::host

#endif  // BIS_HOST_REPORT_SCORE_TABLES_H_
