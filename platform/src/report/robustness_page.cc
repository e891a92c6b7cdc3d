#include "report/robustness_page.h"

#include <set>

#include "report/method_colors.h"
#include "report/plot.h"
#include "report/svg.h"

namespace bis::host {
namespace {

using svg::escape;

const char* kStyle = R"(<style>
body{font-family:system-ui,-apple-system,"Segoe UI",Helvetica,Arial,sans-serif;
margin:24px;color:#222}
h1{font-size:22px}h2{font-size:18px;margin-top:32px;border-bottom:1px solid #ddd}
h3{font-size:15px;margin:18px 0 6px}
svg.plot{display:block;width:100%;height:auto}
.figures{display:flex;flex-wrap:wrap;gap:16px;align-items:flex-start}
.figures>svg{flex:0 1 340px;min-width:0}
.tables{overflow-x:auto}
table{border-collapse:collapse;margin:8px 0 16px}
th,td{border:1px solid #ccc;padding:3px 10px;text-align:left}
th{background:#f4f4f4}td.n{text-align:right}
code{font-size:12px;overflow-wrap:anywhere}
.meta{color:#555;font-size:13px;max-width:1400px}
</style>)";

// The models in first-appearance order of the rows.
std::vector<std::string> models(const RobustnessPage& page) {
  std::vector<std::string> out;
  std::set<std::string> seen;
  auto add = [&](const std::string& m) {
    if (seen.insert(m).second) out.push_back(m);
  };
  for (const auto& r : page.worst) add(r.robot);
  for (const auto& r : page.degradation) add(r.robot);
  return out;
}

// P(found) per method of `robot`: one marker per method at x = its index,
// with the Wilson interval as its error bar.
std::string worst_case_plot(const RobustnessPage& page,
                            const std::string& robot) {
  Plot plot;
  plot.id = "worst-" + robot;
  plot.title = robot + ": P(a collision is found)";
  plot.x_label = "method (in the legend's order)";
  plot.y_label = "P(found), 95% Wilson interval";
  plot.y_range = std::make_pair(0.0, 1.0);
  int x = 0;
  for (const auto& r : page.worst) {
    if (r.robot != robot) continue;
    Series s;
    s.name = r.method;
    s.role = "worst";
    s.kind = SeriesKind::kMarkers;
    s.color = method_color(r.method);
    s.width = 5;
    s.data = {{static_cast<double>(++x), r.p_found.value}};
    s.y_errors = {std::make_pair(r.p_found.low, r.p_found.high)};
    s.tooltips = {r.method + ": " + std::to_string(r.found) + " of " +
                  std::to_string(r.searches) + " searches found one"};
    plot.series.push_back(s);
    plot.legend.push_back({r.method, s.color, SeriesKind::kMarkers});
  }
  if (x == 0) return "";
  plot.x_range = std::make_pair(0.0, x + 1.0);
  return render_plot(plot);
}

// Collisions per episode against the disturbance's value, one line with
// error-barred markers per method of `robot`.
std::string degradation_plot(const RobustnessPage& page,
                             const std::string& robot,
                             const std::string& disturbance) {
  Plot plot;
  plot.id = "degradation-" + robot + "-" + disturbance;
  plot.title = robot + ": " + disturbance;
  plot.x_label = disturbance + " (first point: off)";
  plot.y_label = "collisions per episode, 95% interval";
  for (const auto& r : page.degradation) {
    if (r.robot != robot || r.disturbance != disturbance) continue;
    Series line, marks;
    line.name = marks.name = r.method;
    line.role = "degradation";
    marks.role = "degradation-points";
    line.color = marks.color = method_color(r.method);
    marks.kind = SeriesKind::kMarkers;
    marks.width = 4;
    for (const auto& l : r.levels) {
      const double x = shown_value(disturbance, l.value);
      line.data.push_back({x, l.collisions});
      marks.data.push_back({x, l.collisions});
      marks.y_errors.push_back(
          std::make_pair(l.collisions_ci.lo, l.collisions_ci.hi));
      marks.tooltips.push_back(r.method + " at " + svg::num(x) + ": " +
                               svg::fixed(l.collisions) + " [" +
                               svg::fixed(l.collisions_ci.lo) + ", " +
                               svg::fixed(l.collisions_ci.hi) + "]");
    }
    plot.series.push_back(line);
    plot.series.push_back(marks);
    plot.legend.push_back({r.method, line.color, SeriesKind::kLine});
  }
  if (plot.series.empty()) return "";
  return render_plot(plot);
}

std::string counterexample_table(const RobustnessPage& page) {
  if (page.counterexamples.empty()) return "";
  std::string out =
      "<h2>Counterexamples</h2><p class=\"meta\">Per model and method, the "
      "collision found closest to a recorded human (the least margin). "
      "Each is an ordinary scenario file; the command reproduces it bit for "
      "bit when run in <code>" +
      escape(page.folder) +
      "</code>.</p><div class=\"tables\"><table><tr><th>model</th>"
      "<th>method</th><th>margin (m)</th><th>scenario</th><th>replay</th>"
      "<th>reproduce</th></tr>";
  for (const auto& c : page.counterexamples) {
    out += "<tr><td>" + escape(c.robot) + "</td><td>" + escape(c.method) +
           "</td><td class=\"n\">" + svg::fixed(c.margin) +
           "</td><td><a href=\"" + escape(c.scenario_href) + "\">" +
           escape(c.scenario_href) + "</a></td><td>" +
           (c.replay_href.empty()
                ? std::string("-")
                : "<a href=\"" + escape(c.replay_href) + "\">replay</a>") +
           "</td><td><code>" + escape(c.reproduce) + "</code></td></tr>";
  }
  return out + "</table></div>\n";
}

}  // namespace

std::string robustness_html(const RobustnessPage& page) {
  std::string out =
      "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
      "<title>bis report: " +
      escape(page.title) + "</title>" + kStyle + "</head><body>\n";
  out += "<h1>bis report: " + escape(page.title) + "</h1>";
  out += "<p class=\"meta\">" + escape(page.budget) +
         " P(found) is a lower bound on how often a radical human inside the "
         "plausibility envelope defeats the method: a search that finds "
         "nothing proves nothing. Degradation: each disturbance alone, on "
         "every scenario, with 95% bootstrap intervals over scenarios.</p>\n";
  std::vector<std::string> disturbances;
  std::set<std::string> seen;
  for (const auto& r : page.degradation)
    if (seen.insert(r.disturbance).second)
      disturbances.push_back(r.disturbance);
  for (const auto& robot : models(page)) {
    out += "<h2 id=\"" + escape(robot) + "\">" + escape(robot) +
           "</h2><div class=\"figures\">" + worst_case_plot(page, robot);
    for (const auto& d : disturbances) out += degradation_plot(page, robot, d);
    out += "</div>\n";
  }
  out += counterexample_table(page);
  out += "</body></html>\n";
  return out;
}

}  // namespace bis::host
