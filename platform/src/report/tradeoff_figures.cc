#include "report/tradeoff_figures.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "analysis/paper_table.h"
#include "analysis/score_table.h"
#include "report/config_labels.h"
#include "report/method_colors.h"
#include "report/plot.h"
#include "report/report_text.h"
#include "report/svg.h"

namespace bis::host {
namespace {

using svg::escape;
using svg::num;

// The methods of a model in the paper's order (sss, bfm, ssa, sma, pfm),
// then the others in the model's order: the tables' row order.
std::vector<const MethodUncertainty*> display_order(
    const ModelUncertainty& model) {
  ScoreTable names;
  for (const auto& m : model.methods) names.methods.push_back(m.method);
  std::vector<const MethodUncertainty*> out;
  for (const size_t i : method_display_order(names))
    out.push_back(&model.methods[i]);
  return out;
}

// The region the zoomed trade-off panel magnifies: safety in [lo, 0].
struct Zoom {
  double lo = 0;
  double median = 0;      // median safety of the model's configurations
  double least_safe = 0;  // of its hybrid-score configurations (if any)
  std::string least_safe_method;
};

// Most configurations of a sweep sit near safety 0, while a few unsafe ones
// stretch the axis to -100 and beyond; the frontiers and every hybrid-score
// configuration then share a few pixels at the right. The zoom keeps a
// linear axis (slopes and areas stay comparable) over the safer half of the
// configurations, widened to every hybrid-score configuration so that no
// diamond falls outside, with 5% room at the left. Not drawn when it would
// magnify less than twice (the first panel is then readable as it is).
std::optional<Zoom> tradeoff_zoom(const RobotAnalysis& robot, double full_lo) {
  std::vector<double> safety;
  for (const auto& m : robot.methods)
    for (const auto& p : m.points) safety.push_back(p.safety);
  if (safety.empty() || !(full_lo < 0)) return std::nullopt;
  std::sort(safety.begin(), safety.end());
  Zoom z;
  const size_t n = safety.size();
  z.median = n % 2 ? safety[n / 2] : (safety[n / 2 - 1] + safety[n / 2]) / 2;
  z.least_safe = 0;
  double lo = z.median;
  for (const auto& m : robot.methods) {
    if (!m.hybrid.value) continue;
    for (const auto& p : m.points)
      if (p.configuration == m.hybrid.configuration &&
          p.safety <= z.least_safe) {
        z.least_safe = p.safety;
        z.least_safe_method = m.controller_label;
      }
  }
  lo = std::min(lo, z.least_safe);
  // A zoom onto exactly 0 has no width: at most 50 times magnified.
  lo = std::min(1.05 * lo, full_lo / 50);
  // Two significant digits, rounded away from 0, for a readable range.
  const double unit = std::pow(10.0, std::floor(std::log10(-lo)) - 1);
  z.lo = -std::ceil(-lo / unit - 1e-9) * unit;
  if (z.lo < full_lo / 2) return std::nullopt;
  return z;
}

// A polyline in data coordinates cut to x >= lo (the frontier is ordered
// by safety, so one cut suffices); the cut point lies on the drawn segment.
std::vector<std::pair<double, double>> clip_left(
    const std::vector<std::pair<double, double>>& line, double lo) {
  std::vector<std::pair<double, double>> out;
  for (size_t i = 0; i < line.size(); ++i) {
    const auto& [x, y] = line[i];
    if (x >= lo) {
      if (out.empty() && i > 0 && line[i - 1].first < lo) {
        const auto& [px, py] = line[i - 1];
        out.emplace_back(lo, py + (y - py) * (lo - px) / (x - px));
      }
      out.emplace_back(x, y);
    }
  }
  return out;
}

// The trade-off plot of one robot model, as the paper draws it, with each
// hybrid score's interval; restricted to safety >= zoom->lo when given.
// A method of one configuration has no frontier to draw: its point is drawn
// as a marker, opaque and outlined, and its legend shows that marker.
Plot tradeoff_plot(const bis::v1::ResultFile& result,
                   const std::vector<std::string>& labels,
                   const RobotAnalysis& robot, const ModelUncertainty& stats,
                   const Zoom* zoom) {
  const double lo = zoom ? zoom->lo : -std::numeric_limits<double>::infinity();
  Plot plot;
  plot.id = (zoom ? "tradeoff-zoom-" : "tradeoff-") + robot.robot;
  plot.title = zoom ? robot.robot + ": safety " + num(zoom->lo, 3) + " to 0"
                    : robot.robot;
  plot.x_label = "safety score (closer to 0 is safer)";
  plot.y_label = "efficiency (goals per episode)";
  plot.width = zoom ? 400 : 560;
  plot.height = 380;
  for (const auto& m : robot.methods) {
    if (m.points.empty()) continue;
    const std::string color = method_color(m.controller_label);
    const bool single = m.points.size() == 1;
    Series points{.name = m.controller_label,
                  .role = single ? "single" : "points",
                  .kind = SeriesKind::kPoints,
                  .color = color,
                  .opacity = single ? 0.95 : 0.28,
                  .width = single ? 5 : 2.6,
                  .outline = single};
    for (const auto& p : m.points) {
      if (p.safety < lo) continue;
      points.data.emplace_back(p.safety, p.efficiency);
      points.tooltips.push_back(label_of(labels, result, p.configuration) +
                                ": safety " + num(p.safety, 3) +
                                ", efficiency " + num(p.efficiency, 3) +
                                ", collisions " + num(p.collisions, 3) + "\n" +
                                result.configurations(p.configuration).id());
    }
    Series frontier{.name = m.controller_label,
                    .role = "frontier",
                    .kind = SeriesKind::kLine,
                    .color = color,
                    .width = 2.6};
    if (!single)
      for (const auto& p : m.frontier)
        frontier.data.emplace_back(p.safety, p.efficiency);
    if (zoom) frontier.data = clip_left(frontier.data, lo);
    if (!points.data.empty()) plot.series.push_back(std::move(points));
    if (!frontier.data.empty()) plot.series.push_back(std::move(frontier));
    if (!zoom)
      plot.legend.push_back(
          {.label = m.controller_label,
           .color = color,
           .kind = single ? SeriesKind::kPoints : SeriesKind::kLine,
           .opacity = single ? 0.95 : 1,
           .outline = single});
  }
  // The hybrid-score markers go on top of every curve.
  for (const auto& m : robot.methods) {
    if (!m.hybrid.value) continue;
    const auto& p = *std::find_if(
        m.points.begin(), m.points.end(), [&](const TradeoffPoint& t) {
          return t.configuration == m.hybrid.configuration;
        });
    std::string tip = "hybrid score of " + m.controller_label + ": " +
                      num(*m.hybrid.value, 3) + " (" +
                      label_of(labels, result, p.configuration) + ")";
    std::optional<std::pair<double, double>> bar;
    if (const MethodUncertainty* u = find_method(stats, m.controller_label)) {
      if (u->score_interval) {
        bar = std::pair{u->score_interval->lo, u->score_interval->hi};
        tip += "; 95% interval " + interval_text(*u->score_interval);
      }
      tip += "; P(null) " + stat(u->p_null) + ", P(best) " + stat(u->p_best);
    }
    plot.series.push_back({.name = m.controller_label,
                           .role = "hybrid",
                           .kind = SeriesKind::kMarkers,
                           .color = method_color(m.controller_label),
                           .width = 6,
                           .data = {{p.safety, p.efficiency}},
                           .tooltips = {tip},
                           .y_errors = {bar}});
    plot.series.back().tooltips.back() +=
        "\n" + result.configurations(p.configuration).id();
  }
  if (!zoom) {
    plot.legend.push_back({"configuration", "#555", SeriesKind::kPoints, 0.4});
    plot.legend.push_back({"frontier", "#555", SeriesKind::kLine, 1});
    plot.legend.push_back(
        {"hybrid score, 95% CI", "#fff", SeriesKind::kMarkers, 1});
  }
  return plot;
}

// The probability that each method's hybrid score is the model's highest.
std::string best_chart(const std::string& robot,
                       const ModelUncertainty& stats) {
  BarChart chart;
  chart.id = "pbest-" + robot;
  chart.title = robot + ": which method scores best";
  chart.x_label =
      "fraction of " + std::to_string(stats.resamples) + " resamples";
  chart.value_name = "P(best)";
  chart.secondary_name = "P(null)";
  chart.secondary_color = "#bbb";
  chart.attributes = "data-p-no-method=\"" + num(stats.p_no_method, 6) + "\"";
  for (const MethodUncertainty* m : display_order(stats)) {
    chart.rows.push_back({.label = m->method,
                          .role = "method",
                          .color = method_color(m->method),
                          .value = m->p_best,
                          .secondary = m->p_null,
                          .tooltip = m->method + ": P(best) " +
                                     svg::fixed(m->p_best, 4) + ", P(null) " +
                                     svg::fixed(m->p_null, 4)});
  }
  chart.rows.push_back({.label = "no method",
                        .role = "rest",
                        .color = "#999",
                        .value = stats.p_no_method,
                        .secondary = std::nullopt,
                        .tooltip = "every method's score null: " +
                                   svg::fixed(stats.p_no_method, 4)});
  return render_bar_chart(chart);
}

// One model's figure: the trade-off plot, its zoom, the P(best) chart.
std::string model_figure(const bis::v1::ResultFile& result,
                         const std::vector<std::string>& labels,
                         const RobotAnalysis& robot,
                         const ModelUncertainty& stats) {
  Plot full = tradeoff_plot(result, labels, robot, stats, nullptr);
  // Both panels share the efficiency axis, so a diamond sits at the same
  // height in each and the zoom stretches the safety axis only.
  full.y_range = auto_range(full, false);
  const std::optional<Zoom> zoom =
      tradeoff_zoom(robot, auto_range(full, true).first);
  std::string caption;
  std::string panels;
  if (zoom) {
    full.x_spans.push_back(
        {.lo = zoom->lo, .hi = 0, .role = "zoom", .label = "zoom \u2192"});
    Plot zoomed = tradeoff_plot(result, labels, robot, stats, &*zoom);
    zoomed.x_range = std::pair{zoom->lo, 0.0};
    zoomed.y_range = full.y_range;
    panels = render_plot(full) + render_plot(zoomed);
    caption = "Zoom (the shaded band of the first panel): safety from " +
              num(zoom->lo, 3) + " to 0; the median configuration is at " +
              num(zoom->median, 3);
    if (!zoom->least_safe_method.empty())
      caption += ", the least safe hybrid-score configuration (" +
                 zoom->least_safe_method + ") at " + num(zoom->least_safe, 3);
    caption += ".";
  } else {
    panels = render_plot(full);
    caption =
        "No zoom: the safer half of the configurations and every "
        "hybrid-score configuration already span half the safety axis.";
  }
  if (stats.resamples > 0) {
    panels += best_chart(robot.robot, stats);
    caption += " Bootstrap over " + std::to_string(stats.scenarios) +
               " scenarios, " + std::to_string(stats.resamples) +
               " resamples; P(no method qualifies) " + stat(stats.p_no_method) +
               ".";
  }
  return "<figure class=\"model\" id=\"model-" + escape(robot.robot) +
         "\"><div class=\"panels\">" + panels + "</div><figcaption>" +
         escape(caption) + "</figcaption></figure>";
}

}  // namespace

// Whether efficiency and safety trade off, model by model, with the
// bootstrap interval of the correlation; with the interactive human, the
// paper's observation (efficiency "no longer negatively correlated" with
// safety) is checked against it.
std::string correlation_html(const bis::v1::ResultFile& result,
                             const ReportData& data) {
  const bool interactive =
      result.options().human_mode() == bis::v1::Options::INTERACTIVE;
  std::string out =
      "<h2>Efficiency and safety</h2><p class=\"meta\">Pearson r between "
      "the configurations' mean efficiency and mean safety score (nearer 0 "
      "is safer), with its bootstrap interval over the same resamples as "
      "the figures: a negative r means the more efficient configurations "
      "are the less safe. The paper finds that trade-off with the passive "
      "human and, with the interactive human (efficiency counting the "
      "goals of both), not any more.</p><ul class=\"notes\" "
      "id=\"correlation\">";
  for (const ModelUncertainty& m : data.uncertainty) {
    const CorrelationVerdict v = correlation_verdict(m);
    out += "<li data-robot=\"" + escape(m.robot) + "\"><b>" + escape(m.robot) +
           "</b>: ";
    if (v == CorrelationVerdict::kUndefined) {
      out += "undefined (fewer than 3 complete configurations)</li>";
      continue;
    }
    out += "r = " + stat(*m.efficiency_safety_correlation) + " [" +
           stat(m.correlation_interval->lo) + ", " +
           stat(m.correlation_interval->hi) +
           "], P(r &lt; 0) = " + stat(m.p_negative_correlation) + ": " +
           correlation_verdict_text(v);
    if (interactive)
      out += v == CorrelationVerdict::kTradeOff
                 ? "; the paper's interactive observation does not hold here"
                 : "; the paper's interactive observation holds (no "
                   "negative correlation)";
    out += "</li>";
  }
  return out + "</ul>\n";
}

std::string tradeoff_html(const bis::v1::ResultFile& result,
                          const ReportData& data) {
  const int resamples = data.uncertainty_options.resamples;
  const std::string level = num(100 * data.uncertainty_options.level, 1) + "%";
  std::string out =
      "<h2>Trade-off between safety and efficiency</h2>"
      "<p class=\"meta\">In the first panel each faint dot is one "
      "configuration (mean "
      "over its episodes), the bold line the method's upper-right frontier, "
      "the diamond its hybrid-score configuration; a method of one "
      "configuration is an outlined dot (its legend shows the dot). Hover "
      "a dot for its configuration. The vertical bar through "
      "a diamond is the " +
      level +
      " bootstrap interval of the hybrid score: the scenarios resampled "
      "with replacement " +
      std::to_string(resamples) +
      " times (each with its replications, the same resample for every "
      "configuration of the model), from the " +
      num(50 * (1 - data.uncertainty_options.level), 2) + "th to the " +
      num(50 * (1 + data.uncertainty_options.level), 2) +
      "th percentile over the resamples in which the score is not null; the "
      "configuration that wins may differ "
      "between resamples. The second panel magnifies the shaded band of the "
      "first on a linear axis with the same efficiency scale: safety from "
      "0 down to the lower of the configurations' median safety and the "
      "least safe hybrid-score configuration, plus 5%, rounded to two "
      "significant digits (no zoom when that spans more than half the "
      "axis). The bar chart: P(best), the fraction of resamples in which "
      "the method's hybrid score is the model's highest (ties split), and "
      "under it, thin and grey, P(null), the fraction in which it is null; "
      "with 'no method' (every score null) the P(best) bars "
      "sum to 1.</p><div id=\"tradeoff\">";
  for (size_t i = 0; i < data.robots.size(); ++i)
    out += model_figure(
        result, data.labels, data.robots[i],
        i < data.uncertainty.size() ? data.uncertainty[i] : ModelUncertainty{});
  out += "</div>\n";
  out += correlation_html(result, data);
  return out;
}

}  // namespace bis::host
