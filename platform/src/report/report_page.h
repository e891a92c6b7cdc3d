// The report page: one self-contained HTML file (inline CSS and SVG, no
// script, nothing fetched) with the paper's figures for a result file.
#ifndef BIS_HOST_REPORT_REPORT_PAGE_H_
#define BIS_HOST_REPORT_REPORT_PAGE_H_

#include <string>

#include "bis/result.pb.h"
#include "report/report_data.h"

namespace bis::host {

/// The page: per robot model the trade-off plot (each method's
/// configurations faint, its frontier bold, its hybrid-score configuration
/// marked with the score's bootstrap interval as a vertical bar), a zoomed
/// panel over the safer half of the configurations and every hybrid-score
/// configuration, and the chart of each method's P(best) and P(null); the
/// hybrid-score tables with intervals and P(best); when the result declares
/// baselines, each method against its baseline at equal safety
/// (equal_safety_html); the distance and
/// relative-speed profiles of the traced episodes over the episode's
/// length, the top views of the first two side by side and the phase
/// graphs, then the notes. Draws only: every statistic comes from `data`.
std::string report_html(const bis::v1::ResultFile& result,
                        const ReportData& data);

}  // namespace bis::host

#endif  // BIS_HOST_REPORT_REPORT_PAGE_H_
