// The report page: one self-contained HTML file (inline CSS and SVG, no
// script, nothing fetched) with the paper's figures for a result file.
#ifndef BIS_HOST_REPORT_REPORT_PAGE_H_
#define BIS_HOST_REPORT_REPORT_PAGE_H_

#include <string>

#include "bis/result.pb.h"
#include "report/report_data.h"

namespace bis::host {

/// A method's colour in every figure (the paper's: SSS green, SMA blue),
/// stable across pages; methods without one of their own get one from a
/// palette by a hash of the label.
std::string method_color(const std::string& label);

/// The page: the trade-off plot of every robot model (each method's
/// configurations faint, its frontier bold, its hybrid-score configuration
/// marked), the hybrid-score tables, the distance and relative-speed
/// profiles of the traced episodes, the top views of the first two side by
/// side and the phase graphs, then the notes.
std::string report_html(const bis::v1::ResultFile& result,
                        const ReportData& data);

}  // namespace bis::host

#endif  // BIS_HOST_REPORT_REPORT_PAGE_H_
