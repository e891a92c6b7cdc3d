// The robustness track's page: one self-contained HTML file (inline CSS
// and SVG, no script) with, per robot model, each method's chance that a
// search finds a collision inside the plausibility envelope, the
// degradation curves of every disturbance ladder with their intervals, and
// the counterexamples with links to their scenario files and replays.
#ifndef BIS_HOST_REPORT_ROBUSTNESS_PAGE_H_
#define BIS_HOST_REPORT_ROBUSTNESS_PAGE_H_

#include <string>
#include <vector>

#include "analysis/degradation.h"
#include "analysis/worst_case.h"

namespace bis::host {

/// A counterexample the page lists, with links relative to the page.
struct CounterexampleLink {
  std::string robot, method;
  double margin = 0;          ///< its search's robustness margin (m)
  std::string scenario_href;  ///< the counterexample's scenario file
  std::string replay_href;    ///< its replay page; empty for none
  std::string reproduce;      ///< the bis run command (in `folder`)
};

struct RobustnessPage {
  std::string title;
  std::string folder;  ///< where the reproduce commands run, as shown
  std::string budget;  ///< what the searches were, one sentence
  std::vector<WorstCaseRow> worst;
  std::vector<DegradationRow> degradation;
  std::vector<CounterexampleLink> counterexamples;
};

/// The page. Per model: a plot of P(found) per method with its 95% Wilson
/// interval; per disturbance a plot of collisions per episode against the
/// disturbance's value, one line per method with its bootstrap intervals as
/// error bars; then the table of counterexamples.
std::string robustness_html(const RobustnessPage& page);

}  // namespace bis::host

#endif  // BIS_HOST_REPORT_ROBUSTNESS_PAGE_H_
