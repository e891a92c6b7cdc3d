// The report's phase graphs: each method's safety correction over the
// (d, d_dot) plane of a ball model (report_data's PhaseField), as a field
// of coloured cells.
#ifndef BIS_HOST_REPORT_PHASE_FIGURES_H_
#define BIS_HOST_REPORT_PHASE_FIGURES_H_

#include <string>

#include "bis/result.pb.h"
#include "report/report_data.h"

namespace bis::host {

/// The section; empty when there are no phase fields.
std::string phase_html(const bis::v1::ResultFile& result,
                       const ReportData& data);

}  // namespace bis::host

#endif  // BIS_HOST_REPORT_PHASE_FIGURES_H_
