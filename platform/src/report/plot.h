// A small x-y plot rendered as inline SVG: axes with ticks and labels,
// series drawn as points, lines, diamond markers or coloured cells, and a
// legend. The markup is regular so tests (and browsers) can find every part:
// <svg class="plot"> holds <g class="axis x">, <g class="axis y">, one
// <g class="series ROLE" data-name=.. data-count=..> per series and
// <g class="legend">.
#ifndef BIS_HOST_REPORT_PLOT_H_
#define BIS_HOST_REPORT_PLOT_H_

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace bis::host {

enum class SeriesKind {
  kPoints,   // one dot per datum
  kLine,     // a polyline through the data in order
  kMarkers,  // one diamond per datum (highlighted configurations)
  kCells,    // one filled rectangle per datum (a colour field)
};

/// One series in data coordinates.
struct Series {
  std::string name;  // shown in data-name; the legend is separate
  std::string role;  // CSS class after "series", e.g. "frontier"
  SeriesKind kind = SeriesKind::kLine;
  std::string color = "#333";
  double opacity = 1;
  double width = 1.5;  // line width, or the dot/marker radius
  std::vector<std::pair<double, double>> data;
  /// kCells only: each datum is a cell centre, cell_w x cell_h its size in
  /// data units and cell_colors[i] its fill.
  double cell_w = 0, cell_h = 0;
  std::vector<std::string> cell_colors;
  /// Text of each datum's <title> (tooltip), optional, same length as data.
  std::vector<std::string> tooltips;
};

/// A legend entry: a swatch in the style of `kind` and a label.
struct LegendItem {
  std::string label;
  std::string color;
  SeriesKind kind = SeriesKind::kLine;
  double opacity = 1;
};

struct Plot {
  std::string id;  // element id, unique in the page
  std::string title;
  std::string x_label, y_label;
  std::vector<Series> series;
  std::vector<LegendItem> legend;
  /// Axis ranges; from the data (padded, rounded to ticks) when empty.
  std::optional<std::pair<double, double>> x_range, y_range;
  /// One data unit is as long on both axes (maps, top views).
  bool equal_aspect = false;
  double width = 480, height = 340;  // pixels, legend included
};

/// "Nice" tick positions (steps of 1, 2 or 5 x 10^k) covering [lo, hi],
/// at most about `max_ticks` of them; lo < hi required.
std::vector<double> nice_ticks(double lo, double hi, int max_ticks);

/// The plot as one <svg class="plot"> element.
std::string render_plot(const Plot& plot);

}  // namespace bis::host

#endif  // BIS_HOST_REPORT_PLOT_H_
