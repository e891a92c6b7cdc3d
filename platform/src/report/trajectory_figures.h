// The report's trajectory section, over the traced episodes of one scenario:
// the distance and relative-speed profiles, alpha and beta of the unified
// framework, and the paths seen from above of the first two methods.
#ifndef BIS_HOST_REPORT_TRAJECTORY_FIGURES_H_
#define BIS_HOST_REPORT_TRAJECTORY_FIGURES_H_

#include <string>

#include "report/report_data.h"

namespace bis::host {

/// The section; empty when nothing was traced.
std::string trajectory_html(const ReportData& data);

}  // namespace bis::host

#endif  // BIS_HOST_REPORT_TRAJECTORY_FIGURES_H_
