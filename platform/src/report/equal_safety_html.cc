#include "report/equal_safety_html.h"

#include "analysis/equal_safety_report.h"
#include "report/svg.h"

namespace bis::host {
namespace {

using svg::escape;

// A side's score with its interval under it, as the score tables show one.
std::string side_cell(const ThresholdScore& s) {
  std::string out = "<td><span class=\"v\">" + side_score_text(s) + "</span>";
  if (s.interval)
    out += " <span class=\"ci\">[" + svg::fixed(s.interval->lo) + ", " +
           svg::fixed(s.interval->hi) + "]</span>";
  return out + "</td>";
}

}  // namespace

std::string equal_safety_html(const ReportData& data) {
  if (data.equal_safety.empty()) return "";
  const std::string level = svg::num(100 * data.uncertainty_options.level, 1);
  std::string out =
      "<h2>Efficiency at equal safety</h2><p class=\"meta\">Each method "
      "against the baseline its experiment names for it. At a collision "
      "threshold tau, a side's score is its largest mean efficiency among "
      "its configurations with fewer than tau collisions per episode (the "
      "hybrid score at tau = 0.05), with its " +
      level +
      "% bootstrap interval; delta = method - baseline with its interval over "
      "the same resamples, among those in which both sides are defined "
      "(their fraction: P(both)); "
      "P(improvement) = P(delta &gt; 0) + half P(delta = 0), a null side "
      "below every score. Verdict, where both scores are defined: improves "
      "(interval above 0), worse (below), within noise (contains 0); else "
      "only the method (or the baseline) qualifies, or undefined (neither "
      "does).</p>"
      "<table class=\"scores\" id=\"equal-safety\"><tr><th>model</th>"
      "<th>method vs baseline</th><th>collisions &lt;</th><th>method</th>"
      "<th>baseline</th><th>delta</th><th>P(both)</th><th>relative</th>"
      "<th>P(improvement)</th><th>verdict</th></tr>";
  int rows = 0;
  for (const ModelEqualSafety& m : data.equal_safety) {
    for (const PairComparison& p : m.pairs) {
      for (const ThresholdComparison& c : p.thresholds) {
        ++rows;
        out += "<tr data-robot=\"" + escape(m.robot) + "\" data-method=\"" +
               escape(p.method) + "\" data-baseline=\"" + escape(p.baseline) +
               "\" data-threshold=\"" + threshold_text(c.threshold) +
               "\"><th>" + escape(m.robot) + "</th><th>" + escape(p.method) +
               " vs " + escape(p.baseline) + "</th><td>" +
               threshold_text(c.threshold) + "</td>" + side_cell(c.method) +
               side_cell(c.baseline) + "<td><span class=\"v\">" +
               delta_text(c) + "</span>";
        if (c.delta_interval)
          out += " <span class=\"ci\">" + delta_interval_text(c) + "</span>";
        out +=
            "</td><td>" +
            svg::fixed(static_cast<double>(c.delta_resamples) / m.resamples) +
            "</td><td>" + relative_text(c) + "</td><td>" +
            svg::fixed(c.p_improvement) + "</td><td class=\"verdict\">" +
            equal_safety_verdict_text(c.verdict) + "</td></tr>";
      }
    }
  }
  if (rows == 0)
    out +=
        "<tr><td colspan=\"10\">No method ran on a model with its "
        "baseline.</td></tr>";
  return out + "</table>\n";
}

}  // namespace bis::host
