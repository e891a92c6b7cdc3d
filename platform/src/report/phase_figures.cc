#include "report/phase_figures.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "report/config_labels.h"
#include "report/plot.h"
#include "report/svg.h"

namespace bis::host {
namespace {

using svg::escape;

std::string blend(double v) {
  // White at 0, red for a push away, blue for a pull closer.
  const double a = std::clamp(std::abs(v), 0.0, 1.0);
  const int base[3] = {255, 255, 255};
  const int red[3] = {192, 40, 30}, blue[3] = {40, 90, 200};
  const int* to = v >= 0 ? red : blue;
  char buf[8];
  int c[3];
  for (int i = 0; i < 3; ++i)
    c[i] = static_cast<int>(std::lround(base[i] + (to[i] - base[i]) * a));
  std::snprintf(buf, sizeof(buf), "#%02x%02x%02x", c[0], c[1], c[2]);
  return buf;
}

std::string phase_plot(const bis::v1::ResultFile& result,
                       const std::vector<std::string>& labels,
                       const PhaseField& field) {
  Plot plot;
  plot.id = "phase-" + field.method;
  plot.title = field.method;
  plot.x_label = "d (m)";
  plot.y_label = "d_dot (m/s)";
  plot.width = 440;
  plot.height = 300;
  Series cells{
      .name = field.method,
      .role = "field",
      .kind = SeriesKind::kCells,
      .cell_w = field.d.size() > 1 ? field.d[1] - field.d[0] : 1,
      .cell_h = field.d_dot.size() > 1 ? field.d_dot[1] - field.d_dot[0] : 1};
  for (size_t j = 0; j < field.d_dot.size(); ++j)
    for (size_t i = 0; i < field.d.size(); ++i) {
      const double c = field.correction[j * field.d.size() + i];
      cells.data.emplace_back(field.d[i], field.d_dot[j]);
      cells.cell_colors.push_back(blend(c / field.u_max));
    }
  plot.x_range = std::pair{0.0, field.d.back() + cells.cell_w / 2};
  plot.y_range = std::pair{field.d_dot.front() - cells.cell_h / 2,
                           field.d_dot.back() + cells.cell_h / 2};
  plot.series.push_back(std::move(cells));
  plot.legend = {{"push away (u_max)", blend(1), SeriesKind::kCells},
                 {"half", blend(0.5), SeriesKind::kCells},
                 {"no correction", "#fff", SeriesKind::kCells},
                 {"pull closer", blend(-1), SeriesKind::kCells}};
  // The short label under the graph, the whole id on hover.
  return "<figure>" + render_plot(plot) + "<figcaption title=\"" +
         escape(result.configurations(field.configuration).id()) + "\">" +
         escape(label_of(labels, result, field.configuration)) +
         "</figcaption></figure>";
}

}  // namespace

std::string phase_html(const bis::v1::ResultFile& result,
                       const ReportData& data) {
  if (data.phases.empty()) return "";
  std::string out;
  out += "<h2>Phase graphs of the safe control (" +
         escape(data.phases.front().robot) +
         ")</h2><p class=\"meta\">The safety correction (u - u0) along the "
         "direction from the human to the robot, for the robot at "
         "distance d from a static human moving at d_dot along that line, "
         "with u0 = 0; each method at its hybrid-score "
         "configuration.</p><div class=\"figures\" id=\"phase\">";
  for (const auto& field : data.phases)
    out += phase_plot(result, data.labels, field);
  out += "</div>\n";
  return out;
}

}  // namespace bis::host
