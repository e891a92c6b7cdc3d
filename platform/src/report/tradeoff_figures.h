// The report's trade-off section: per robot model the plot of efficiency
// against safety (each method's configurations, its frontier, its
// hybrid-score configuration with the score's bootstrap interval), a zoomed
// panel over the safer half of the configurations and the chart of each
// method's P(best) and P(null); then the efficiency-safety correlation.
#ifndef BIS_HOST_REPORT_TRADEOFF_FIGURES_H_
#define BIS_HOST_REPORT_TRADEOFF_FIGURES_H_

#include <string>

#include "bis/result.pb.h"
#include "report/report_data.h"

namespace bis::host {

/// The section (its heading, the explanation, one figure per model).
std::string tradeoff_html(const bis::v1::ResultFile& result,
                          const ReportData& data);

/// The section on whether efficiency and safety trade off, model by model:
/// Pearson r with its bootstrap interval and the verdict read from it.
std::string correlation_html(const bis::v1::ResultFile& result,
                             const ReportData& data);

}  // namespace bis::host

#endif  // BIS_HOST_REPORT_TRADEOFF_FIGURES_H_
