#include "report/plot.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "report/svg.h"

namespace bis::host {
namespace {

using svg::num;

constexpr double kLeft = 60, kTop = 30, kBottom = 46, kRight = 14;
constexpr double kLegendWidth = 150;

double tick_step(double lo, double hi, int max_ticks) {
  const double raw = (hi - lo) / std::max(1, max_ticks);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  for (const double m : {1.0, 2.0, 5.0, 10.0})
    if (m * mag >= raw) return m * mag;
  return 10 * mag;
}

}  // namespace

// Widened to whole tick steps so the frame sits on ticks.
std::pair<double, double> auto_range(const Plot& plot, bool x_axis) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const auto& s : plot.series) {
    const double half = (x_axis ? s.cell_w : s.cell_h) / 2;
    for (const auto& [x, y] : s.data) {
      const double v = x_axis ? x : y;
      if (!std::isfinite(v)) continue;
      lo = std::min(lo, v - half);
      hi = std::max(hi, v + half);
    }
    // An error bar cut off by the frame would understate the uncertainty.
    if (!x_axis)
      for (const auto& e : s.y_errors)
        if (e && std::isfinite(e->first) && std::isfinite(e->second)) {
          lo = std::min(lo, e->first);
          hi = std::max(hi, e->second);
        }
  }
  if (!std::isfinite(lo)) return {0, 1};
  if (hi - lo < 1e-9) {
    const double pad = std::max(1.0, std::abs(lo) * 0.1);
    return {lo - pad, hi + pad};
  }
  // Padding never crosses zero: scores <= 0 and counts >= 0 keep their sign.
  const double pad = (hi - lo) * 0.04;
  lo = lo >= 0 ? std::max(0.0, lo - pad) : lo - pad;
  hi = hi <= 0 ? std::min(0.0, hi + pad) : hi + pad;
  const double step = tick_step(lo, hi, 6);
  return {std::floor(lo / step) * step, std::ceil(hi / step) * step};
}

namespace {

std::string tick_label(double v, double step) {
  const int decimals =
      step >= 1 ? 0 : static_cast<int>(std::ceil(-std::log10(step) - 1e-9));
  return num(v, std::max(0, decimals));
}

// The x axis of a frame at (left, top) of pw x ph: line, grid, ticks, labels
// and the axis label near the bottom of a figure `height` tall; `sx` maps a
// value to pixels. Its data range [lo, hi] is recorded for the tests.
template <class ToPixels>
std::string x_axis(const std::vector<double>& ticks, double step, double lo,
                   double hi, double left, double top, double pw, double ph,
                   double height, const ToPixels& sx,
                   const std::string& label) {
  std::string out = "<g class=\"axis x\" data-ticks=\"" +
                    std::to_string(ticks.size()) + "\" data-min=\"" +
                    num(lo, 6) + "\" data-max=\"" + num(hi, 6) +
                    "\" font-size=\"11\">";
  out += svg::line(left, top + ph, left + pw, top + ph, "stroke=\"#333\"");
  for (const double v : ticks) {
    out += svg::line(sx(v), top, sx(v), top + ph,
                     "class=\"grid\" stroke=\"#eee\"");
    out += svg::line(sx(v), top + ph, sx(v), top + ph + 4, "stroke=\"#333\"");
    out += svg::text(sx(v), top + ph + 16, tick_label(v, step),
                     "class=\"tick\" text-anchor=\"middle\"");
  }
  out += svg::text(left + pw / 2, height - 8, label,
                   "class=\"axis-label\" text-anchor=\"middle\" "
                   "font-size=\"12\"");
  return out + "</g>";
}

std::string swatch(const LegendItem& item, double x, double y) {
  const std::string fill = "fill=\"" + svg::escape(item.color) +
                           "\" fill-opacity=\"" + num(item.opacity) + "\"";
  switch (item.kind) {
    case SeriesKind::kPoints:
      return svg::circle(x + 9, y, item.outline ? 4.5 : 3.5,
                         fill + (item.outline ? " stroke=\"#222\"" : ""));
    case SeriesKind::kMarkers:
      return svg::diamond(x + 9, y, 5, fill + " stroke=\"#000\"");
    case SeriesKind::kCells:
      return svg::rect(x + 3, y - 5, 12, 10, fill + " stroke=\"#999\"");
    case SeriesKind::kLine:
      break;
  }
  return svg::line(
      x, y, x + 18, y,
      "stroke=\"" + svg::escape(item.color) +
          "\" stroke-width=\"2.5\" stroke-opacity=\"" + num(item.opacity) +
          "\"" +
          (item.dash.empty() ? "" : " stroke-dasharray=\"" + item.dash + "\""));
}

}  // namespace

std::vector<double> nice_ticks(double lo, double hi, int max_ticks) {
  std::vector<double> ticks;
  if (!(hi > lo)) return ticks;
  const double step = tick_step(lo, hi, max_ticks);
  for (double v = std::ceil(lo / step - 1e-9) * step; v <= hi + step * 1e-9;
       v += step)
    ticks.push_back(std::abs(v) < step * 1e-9 ? 0.0 : v);
  return ticks;
}

std::string render_plot(const Plot& plot) {
  const bool has_legend = !plot.legend.empty();
  const double right = kRight + (has_legend ? kLegendWidth : 0);
  const double pw = plot.width - kLeft - right;
  const double ph = plot.height - kTop - kBottom;
  // Plain variables, not structured bindings: the lambdas below capture
  // them, which clang 14 (the fuzzing build's compiler) does not allow for
  // bindings.
  const auto x_range = plot.x_range ? *plot.x_range : auto_range(plot, true);
  const auto y_range = plot.y_range ? *plot.y_range : auto_range(plot, false);
  double x0 = x_range.first, x1 = x_range.second;
  double y0 = y_range.first, y1 = y_range.second;
  if (plot.equal_aspect) {
    // Widen the axis with the larger scale so both have the smaller one.
    const double sx = pw / (x1 - x0), sy = ph / (y1 - y0);
    if (sx < sy) {
      const double extra = ph / sx - (y1 - y0);
      y0 -= extra / 2;
      y1 += extra / 2;
    } else {
      const double extra = pw / sy - (x1 - x0);
      x0 -= extra / 2;
      x1 += extra / 2;
    }
  }
  const auto sx = [&](double x) { return kLeft + (x - x0) / (x1 - x0) * pw; };
  const auto sy = [&](double y) { return kTop + (y1 - y) / (y1 - y0) * ph; };

  std::string out = "<svg class=\"plot\" xmlns=\"http://www.w3.org/2000/svg\"";
  if (!plot.id.empty()) out += " id=\"" + svg::escape(plot.id) + "\"";
  out += " width=\"" + num(plot.width) + "\" height=\"" + num(plot.height) +
         "\" viewBox=\"0 0 " + num(plot.width) + " " + num(plot.height) +
         "\" data-title=\"" + svg::escape(plot.title) + "\">";
  out += svg::text(kLeft + pw / 2, 18, plot.title,
                   "class=\"title\" text-anchor=\"middle\" font-size=\"14\" "
                   "font-weight=\"bold\"");
  out += svg::rect(kLeft, kTop, pw, ph,
                   "class=\"frame\" fill=\"#fff\" stroke=\"#999\"");

  // Axes: grid lines, ticks, tick labels and the axis label.
  const auto xt = nice_ticks(x0, x1, 7), yt = nice_ticks(y0, y1, 6);
  const double xstep = xt.size() > 1 ? xt[1] - xt[0] : 1;
  const double ystep = yt.size() > 1 ? yt[1] - yt[0] : 1;
  out += x_axis(xt, xstep, x0, x1, kLeft, kTop, pw, ph, plot.height, sx,
                plot.x_label);
  out += "<g class=\"axis y\" data-ticks=\"" + std::to_string(yt.size()) +
         "\" data-min=\"" + num(y0, 6) + "\" data-max=\"" + num(y1, 6) +
         "\" font-size=\"11\">";
  out += svg::line(kLeft, kTop, kLeft, kTop + ph, "stroke=\"#333\"");
  for (const double v : yt) {
    out += svg::line(kLeft, sy(v), kLeft + pw, sy(v),
                     "class=\"grid\" stroke=\"#eee\"");
    out += svg::line(kLeft - 4, sy(v), kLeft, sy(v), "stroke=\"#333\"");
    out += svg::text(kLeft - 6, sy(v) + 4, tick_label(v, ystep),
                     "class=\"tick\" text-anchor=\"end\"");
  }
  out +=
      "<text class=\"axis-label\" text-anchor=\"middle\" font-size=\"12\" "
      "transform=\"translate(14," +
      num(kTop + ph / 2) + ") rotate(-90)\">" + svg::escape(plot.y_label) +
      "</text></g>";

  for (const auto& span : plot.x_spans) {
    const double a = sx(std::max(span.lo, x0)), b = sx(std::min(span.hi, x1));
    if (!(b > a)) continue;
    out += "<rect class=\"span " + svg::escape(span.role) + "\" data-lo=\"" +
           num(span.lo, 6) + "\" data-hi=\"" + num(span.hi, 6) + "\" x=\"" +
           num(a) + "\" y=\"" + num(kTop) + "\" width=\"" + num(b - a) +
           "\" height=\"" + num(ph) + "\" fill=\"" + svg::escape(span.color) +
           "\" fill-opacity=\"" + num(span.opacity) + "\"/>";
    if (!span.label.empty())
      out += svg::text(a - 3, kTop + 12, span.label,
                       "class=\"span-label\" text-anchor=\"end\" "
                       "font-size=\"10\" fill=\"#666\"");
  }

  for (const auto& s : plot.series) {
    const std::string color = svg::escape(s.color);
    out += "<g class=\"series " + svg::escape(s.role) + "\" data-name=\"" +
           svg::escape(s.name) + "\" data-count=\"" +
           std::to_string(s.data.size()) + "\">";
    const auto tip = [&](size_t i) {
      return i < s.tooltips.size()
                 ? "<title>" + svg::escape(s.tooltips[i]) + "</title>"
                 : std::string();
    };
    switch (s.kind) {
      case SeriesKind::kLine: {
        svg::Points pts;
        for (const auto& [x, y] : s.data) pts.emplace_back(sx(x), sy(y));
        out += svg::polyline(
            pts,
            "stroke=\"" + color + "\" stroke-width=\"" + num(s.width) +
                "\" stroke-opacity=\"" + num(s.opacity) +
                "\" stroke-linejoin=\"round\"" +
                (s.dash.empty() ? "" : " stroke-dasharray=\"" + s.dash + "\""));
        break;
      }
      case SeriesKind::kPoints:
        for (size_t i = 0; i < s.data.size(); ++i) {
          const std::string attrs =
              "fill=\"" + color + "\" fill-opacity=\"" + num(s.opacity) + "\"" +
              (s.outline ? " stroke=\"#222\" stroke-width=\"1\"" : "");
          if (i < s.tooltips.size()) {
            out += "<circle cx=\"" + num(sx(s.data[i].first)) + "\" cy=\"" +
                   num(sy(s.data[i].second)) + "\" r=\"" + num(s.width) +
                   "\" " + attrs + ">" + tip(i) + "</circle>";
          } else {
            out += svg::circle(sx(s.data[i].first), sy(s.data[i].second),
                               s.width, attrs);
          }
        }
        break;
      case SeriesKind::kMarkers:
        for (size_t i = 0; i < s.data.size(); ++i) {
          const double x = sx(s.data[i].first);
          out += "<g>";
          if (i < s.y_errors.size() && s.y_errors[i]) {
            // The bar is one element with its ends in y1/y2 (a test maps
            // data-lo/data-hi to pixels and compares); the caps are extra.
            const auto [lo, hi] = *s.y_errors[i];
            const std::string stroke =
                "stroke=\"" + color + "\" stroke-width=\"2\"";
            out += "<line class=\"errorbar\" data-lo=\"" + num(lo, 6) +
                   "\" data-hi=\"" + num(hi, 6) + "\" x1=\"" + num(x) +
                   "\" y1=\"" + num(sy(lo)) + "\" x2=\"" + num(x) + "\" y2=\"" +
                   num(sy(hi)) + "\" " + stroke + "/>";
            for (const double v : {lo, hi})
              out += svg::line(x - 4, sy(v), x + 4, sy(v),
                               "class=\"errorbar-cap\" " + stroke);
          }
          out += svg::diamond(x, sy(s.data[i].second), s.width,
                              "fill=\"" + color +
                                  "\" stroke=\"#000\" stroke-width=\"1.2\"") +
                 tip(i) + "</g>";
        }
        break;
      case SeriesKind::kCells: {
        const double w = s.cell_w / (x1 - x0) * pw;
        const double h = s.cell_h / (y1 - y0) * ph;
        for (size_t i = 0; i < s.data.size(); ++i) {
          const std::string fill =
              i < s.cell_colors.size() ? s.cell_colors[i] : s.color;
          out += svg::rect(sx(s.data[i].first) - w / 2,
                           sy(s.data[i].second) - h / 2, w + 0.3, h + 0.3,
                           "fill=\"" + svg::escape(fill) + "\"");
        }
        break;
      }
    }
    out += "</g>";
  }

  if (has_legend) {
    out += "<g class=\"legend\" data-count=\"" +
           std::to_string(plot.legend.size()) + "\" font-size=\"11\">";
    const double lx = kLeft + pw + 12;
    double ly = kTop + 8;
    for (const auto& item : plot.legend) {
      out += swatch(item, lx, ly);
      out += svg::text(lx + 24, ly + 4, item.label, "");
      ly += 17;
    }
    out += "</g>";
  }
  out += "</svg>";
  return out;
}

std::string render_bar_chart(const BarChart& chart) {
  constexpr double kLabelWidth = 78, kNumberWidth = 40, kRowHeight = 30;
  const bool has_key = !chart.value_name.empty();
  const double top = has_key ? 48 : 30;
  const double pw = chart.width - kLabelWidth - kNumberWidth;
  const double ph = kRowHeight * static_cast<double>(chart.rows.size());
  const double height = top + ph + 40;
  const double x_max = chart.x_max > 0 ? chart.x_max : 1;
  const auto sx = [&](double v) {
    return kLabelWidth + std::clamp(v, 0.0, x_max) / x_max * pw;
  };

  std::string out = "<svg class=\"chart\" xmlns=\"http://www.w3.org/2000/svg\"";
  if (!chart.id.empty()) out += " id=\"" + svg::escape(chart.id) + "\"";
  out += " width=\"" + num(chart.width) + "\" height=\"" + num(height) +
         "\" viewBox=\"0 0 " + num(chart.width) + " " + num(height) +
         "\" data-title=\"" + svg::escape(chart.title) + "\"";
  if (!chart.attributes.empty()) out += " " + chart.attributes;
  out += ">";
  out += svg::text(kLabelWidth + pw / 2, 18, chart.title,
                   "class=\"title\" text-anchor=\"middle\" font-size=\"14\" "
                   "font-weight=\"bold\"");
  if (has_key) {
    double kx = kLabelWidth;
    out += svg::rect(kx, 27, 12, 9, "fill=\"#555\"");
    out += svg::text(kx + 16, 35, chart.value_name, "font-size=\"11\"");
    kx += 24 + 7.0 * static_cast<double>(chart.value_name.size());
    if (!chart.secondary_name.empty()) {
      out += svg::rect(kx, 29, 12, 5,
                       "fill=\"" + svg::escape(chart.secondary_color) + "\"");
      out += svg::text(kx + 16, 35, chart.secondary_name, "font-size=\"11\"");
    }
  }
  out += svg::rect(kLabelWidth, top, pw, ph,
                   "class=\"frame\" fill=\"#fff\" stroke=\"#999\"");
  const auto ticks = nice_ticks(0, x_max, 4);
  const double step = ticks.size() > 1 ? ticks[1] - ticks[0] : 1;
  out += x_axis(ticks, step, 0, x_max, kLabelWidth, top, pw, ph, height, sx,
                chart.x_label);

  for (size_t i = 0; i < chart.rows.size(); ++i) {
    const BarRow& row = chart.rows[i];
    const double y = top + kRowHeight * static_cast<double>(i);
    out += "<g class=\"bar " + svg::escape(row.role) + "\" data-label=\"" +
           svg::escape(row.label) + "\" data-value=\"" + num(row.value, 6) +
           "\"";
    if (row.secondary)
      out += " data-secondary=\"" + num(*row.secondary, 6) + "\"";
    out += " font-size=\"11\">";
    if (!row.tooltip.empty())
      out += "<title>" + svg::escape(row.tooltip) + "</title>";
    out += svg::text(kLabelWidth - 6, y + 15, row.label,
                     "class=\"label\" text-anchor=\"end\"");
    // Bars start at the axis; a zero bar still gets a hairline so the row
    // reads as "measured: 0" rather than "missing".
    const double bar_top = y + 5, bar_h = row.secondary ? 12 : 16;
    const double w = std::max(0.8, sx(row.value) - kLabelWidth);
    out += svg::rect(kLabelWidth, bar_top, w, bar_h,
                     "class=\"value\" fill=\"" + svg::escape(row.color) + "\"");
    out += svg::text(kLabelWidth + w + 4, bar_top + 10,
                     svg::fixed(row.value, chart.decimals),
                     "class=\"value\" font-weight=\"bold\"");
    if (row.secondary) {
      const double sw = std::max(0.8, sx(*row.secondary) - kLabelWidth);
      out += svg::rect(kLabelWidth, bar_top + bar_h + 2, sw, 5,
                       "class=\"secondary\" fill=\"" +
                           svg::escape(chart.secondary_color) + "\"");
      out += svg::text(kLabelWidth + sw + 4, bar_top + bar_h + 8,
                       svg::fixed(*row.secondary, chart.decimals),
                       "class=\"secondary\" font-size=\"9\" fill=\"#666\"");
    }
    out += "</g>";
  }
  out += "</svg>";
  return out;
}

}  // namespace bis::host
