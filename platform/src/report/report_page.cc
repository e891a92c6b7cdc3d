#include "report/report_page.h"

#include "report/equal_safety_html.h"
#include "report/phase_figures.h"
#include "report/score_tables.h"
#include "report/svg.h"
#include "report/tradeoff_figures.h"
#include "report/trajectory_figures.h"

namespace bis::host {
namespace {

using svg::escape;
using svg::num;

// The figures fill the page's width: each group wraps its figures onto as
// many rows as it needs, figures side by side where their least widths fit
// (flex-basis), each grown to share its row and its drawing scaled with it
// (the SVGs have a viewBox; height follows from the width). The least and
// largest widths keep a figure's 11-14 px text between about 9 and 17 px.
const char* kStyle = R"(<style>
body{font-family:system-ui,-apple-system,"Segoe UI",Helvetica,Arial,sans-serif;
margin:24px;color:#222}
h1{font-size:22px}h2{font-size:18px;margin-top:32px;border-bottom:1px solid #ddd}
svg.plot,svg.chart{display:block;width:100%;height:auto}
.figures{display:flex;flex-wrap:wrap;gap:16px;align-items:flex-start}
.figures>svg,.figures>figure{flex:1 1 460px;min-width:0;max-width:900px}
#phase>figure{flex-basis:340px;max-width:640px}
figure{margin:0}figcaption{font-size:12px;color:#555;overflow-wrap:anywhere}
figure.model{margin:0 0 18px}
.panels{display:flex;flex-wrap:wrap;gap:12px;align-items:flex-start}
.panels>svg.plot{flex:1.4 1 440px;min-width:0;max-width:840px}
.panels>svg.plot+svg.plot{flex:1 1 320px;max-width:600px}
.panels>svg.chart{flex:.8 1 260px;min-width:0;max-width:420px}
.tables{overflow-x:auto}
table{border-collapse:collapse;margin:8px 0 16px}
th,td{border:1px solid #ccc;padding:3px 10px;text-align:right}
th{background:#f4f4f4}td.best .v{font-weight:bold}
td.second .v{text-decoration:underline}td .ci{color:#555;font-size:12px}
td .pbest{display:block;color:#777;font-size:11px}
.meta{color:#555;font-size:13px;max-width:1400px}.notes li{color:#a04000}
</style>)";

}  // namespace

std::string report_html(const bis::v1::ResultFile& result,
                        const ReportData& data) {
  const std::string name =
      result.experiment().empty() ? "result" : result.experiment();
  std::string out =
      "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
      "<title>bis report: " +
      escape(name) + "</title>" + kStyle + "</head><body>\n";
  out += "<h1>bis report: " + escape(name) + "</h1>";
  out += "<p class=\"meta\">" + std::to_string(result.configurations_size()) +
         " configurations on " + std::to_string(result.scenarios_size()) +
         " scenarios; commit " + escape(result.provenance().git_commit()) +
         ", " + escape(result.provenance().started_at()) + "</p>\n";

  out += tradeoff_html(result, data);

  out += hybrid_scores_html(result, data);
  out += equal_safety_html(data);

  out += trajectory_html(data);
  out += phase_html(result, data);

  if (!data.notes.empty()) {
    out += "<h2>Notes</h2><ul class=\"notes\">";
    for (const auto& n : data.notes) out += "<li>" + escape(n) + "</li>";
    out += "</ul>\n";
  }
  out += "</body></html>\n";
  return out;
}

}  // namespace bis::host
