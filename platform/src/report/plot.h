// A small x-y plot rendered as inline SVG: axes with ticks and labels,
// series drawn as points, lines, diamond markers (with optional vertical
// error bars) or coloured cells, shaded x spans, and a legend; and a
// horizontal bar chart of probabilities. The markup is regular so tests
// (and browsers) can find every part: <svg class="plot"> holds
// <g class="axis x" data-min=.. data-max=..>, <g class="axis y" ..>, one
// <rect class="span ROLE" data-lo=.. data-hi=..> per span, one
// <g class="series ROLE" data-name=.. data-count=..> per series (error bars
// as <line class="errorbar" data-lo=.. data-hi=..> in it) and
// <g class="legend">; <svg class="chart"> holds <g class="axis x" ..> and one
// <g class="bar ROLE" data-label=.. data-value=..> per row.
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
  /// kPoints only: a thin dark outline round each dot, so that a dot that
  /// stands for a whole method (one configuration) shows on any colour.
  bool outline = false;
  /// kLine only: an SVG stroke-dasharray ("6 4"); empty for a solid line.
  std::string dash;
  std::vector<std::pair<double, double>> data;
  /// kCells only: each datum is a cell centre, cell_w x cell_h its size in
  /// data units and cell_colors[i] its fill.
  double cell_w = 0, cell_h = 0;
  std::vector<std::string> cell_colors;
  /// Text of each datum's <title> (tooltip), optional, same length as data.
  std::vector<std::string> tooltips;
  /// kMarkers only: a vertical error bar [lo, hi] (y data units) through
  /// each datum that has one; optional, at most as long as data. Drawn in
  /// the series colour under the marker, and part of the automatic y range.
  std::vector<std::optional<std::pair<double, double>>> y_errors;
};

/// A shaded band over the x range [lo, hi] and the plot's full height,
/// drawn under every series (e.g. the region a zoomed panel shows).
struct Span {
  double lo = 0, hi = 0;
  std::string role;  // CSS class after "span"
  std::string color = "#000";
  double opacity = 0.06;
  /// Written just left of the band at its top, right-aligned; optional.
  std::string label;
};

/// A legend entry: a swatch in the style of `kind` and a label.
struct LegendItem {
  std::string label;
  std::string color;
  SeriesKind kind = SeriesKind::kLine;
  double opacity = 1;
  bool outline = false;  // kPoints: outlined, as Series::outline
  std::string dash;      // kLine: as Series::dash
};

struct Plot {
  std::string id;  // element id, unique in the page
  std::string title;
  std::string x_label, y_label;
  std::vector<Series> series;
  std::vector<LegendItem> legend;
  std::vector<Span> x_spans;
  /// Axis ranges; from the data (padded, rounded to ticks) when empty.
  std::optional<std::pair<double, double>> x_range, y_range;
  /// One data unit is as long on both axes (maps, top views).
  bool equal_aspect = false;
  double width = 480, height = 340;  // pixels, legend included
};

/// "Nice" tick positions (steps of 1, 2 or 5 x 10^k) covering [lo, hi],
/// at most about `max_ticks` of them; lo < hi required.
std::vector<double> nice_ticks(double lo, double hi, int max_ticks);

/// The range render_plot gives an axis without an explicit range: the data
/// of every series (cell extents and error bars included), padded by 4%
/// without crossing 0 and widened to whole tick steps. {0, 1} without data.
std::pair<double, double> auto_range(const Plot& plot, bool x_axis);

/// The plot as one <svg class="plot"> element. Each axis group carries the
/// data range its frame spans (data-min, data-max), so the pixel position of
/// a value can be checked from the frame rect: x = frame.x + (v - min) /
/// (max - min) * frame.width, y = frame.y + (max - v) / (max - min) *
/// frame.height.
std::string render_plot(const Plot& plot);

/// One row of a bar chart: a bar of length `value` and, optionally, a
/// thinner and lighter bar of length `secondary` under it, both with their
/// numbers printed at their ends.
struct BarRow {
  std::string label;  // at the left of the row
  std::string role;   // CSS class after "bar"
  std::string color = "#333";
  double value = 0;
  std::optional<double> secondary;
  std::string tooltip;  // the row's <title>, optional
};

/// A horizontal bar chart over a fixed x range [0, x_max] (probabilities),
/// one row per entry in the given order.
struct BarChart {
  std::string id;  // element id, unique in the page
  std::string title;
  std::string x_label;
  /// What the bars and the secondary bars are, for the key under the title
  /// (no key when value_name is empty).
  std::string value_name, secondary_name;
  std::string secondary_color = "#999";
  std::vector<BarRow> rows;
  double x_max = 1;
  /// Decimals of the printed numbers; data-value carries 6.
  int decimals = 2;
  /// Extra attributes of the <svg> element (e.g. `data-rest="0.1"`).
  std::string attributes;
  double width = 330;  // pixels; the height follows from the rows
};

/// The chart as one <svg class="chart"> element; each row is a
/// <g class="bar ROLE" data-label=.. data-value=.. [data-secondary=..]>.
std::string render_bar_chart(const BarChart& chart);

}  // namespace bis::host

#endif  // BIS_HOST_REPORT_PLOT_H_
