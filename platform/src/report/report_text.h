// How the report's figures and tables print a statistic and its interval,
// shared so that a number reads the same in a tooltip and in a table.
#ifndef BIS_HOST_REPORT_REPORT_TEXT_H_
#define BIS_HOST_REPORT_REPORT_TEXT_H_

#include <string>

#include "analysis/uncertainty.h"
#include "report/svg.h"

namespace bis::host {

/// A statistic as the tables print it: two decimals, always.
inline std::string stat(double v) { return svg::fixed(v, 2); }

/// "[lo, hi]", each with two decimals.
inline std::string interval_text(const Interval& iv) {
  return "[" + stat(iv.lo) + ", " + stat(iv.hi) + "]";
}

}  // namespace bis::host

#endif  // BIS_HOST_REPORT_REPORT_TEXT_H_
