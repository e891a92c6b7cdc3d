#include "report/report_page.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>

#include "analysis/paper_table.h"
#include "analysis/score_table.h"
#include "loader/params.h"
#include "report/equal_safety_html.h"
#include "report/plot.h"
#include "report/svg.h"
#include "sim/random_stream.h"

namespace bis::host {
namespace {

using svg::escape;
using svg::num;

constexpr const char* kHumanColor = "#e67e22";
constexpr const char* kObstacleColor = "#7f8c8d";

const char* kStyle = R"(<style>
body{font-family:system-ui,-apple-system,"Segoe UI",Helvetica,Arial,sans-serif;
margin:24px;color:#222;max-width:1500px}
h1{font-size:22px}h2{font-size:18px;margin-top:32px;border-bottom:1px solid #ddd}
.figures{display:flex;flex-wrap:wrap;gap:12px}
figure{margin:0}figcaption{font-size:12px;color:#555;max-width:560px}
figure.model{margin:0 0 18px}figure.model figcaption{max-width:1300px}
.panels{display:flex;flex-wrap:wrap;gap:12px;align-items:flex-start}
table{border-collapse:collapse;margin:8px 0 16px}
th,td{border:1px solid #ccc;padding:3px 10px;text-align:right}
th{background:#f4f4f4}td.best .v{font-weight:bold}
td.second .v{text-decoration:underline}td .ci{color:#555;font-size:12px}
td .pbest{display:block;color:#777;font-size:11px}
.meta{color:#555;font-size:13px}.notes li{color:#a04000}
</style>)";

std::pair<double, double> union_range(std::pair<double, double> a,
                                      std::pair<double, double> b) {
  return {std::min(a.first, b.first), std::max(a.second, b.second)};
}

// A statistic as the tables print it: two decimals, always.
std::string stat(double v) { return svg::fixed(v, 2); }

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

std::string interval_text(const Interval& iv) {
  return "[" + stat(iv.lo) + ", " + stat(iv.hi) + "]";
}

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
Plot tradeoff_plot(const bis::v1::ResultFile& result,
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
    Series points{.name = m.controller_label,
                  .role = "points",
                  .kind = SeriesKind::kPoints,
                  .color = color,
                  .opacity = 0.28,
                  .width = 2.6};
    for (const auto& p : m.points) {
      if (p.safety < lo) continue;
      points.data.emplace_back(p.safety, p.efficiency);
      points.tooltips.push_back(result.configurations(p.configuration).id() +
                                ": safety " + num(p.safety, 3) +
                                ", efficiency " + num(p.efficiency, 3) +
                                ", collisions " + num(p.collisions, 3));
    }
    Series frontier{.name = m.controller_label,
                    .role = "frontier",
                    .kind = SeriesKind::kLine,
                    .color = color,
                    .width = 2.6};
    for (const auto& p : m.frontier)
      frontier.data.emplace_back(p.safety, p.efficiency);
    if (zoom) frontier.data = clip_left(frontier.data, lo);
    if (!points.data.empty()) plot.series.push_back(std::move(points));
    if (!frontier.data.empty()) plot.series.push_back(std::move(frontier));
    if (!zoom)
      plot.legend.push_back({m.controller_label, color, SeriesKind::kLine, 1});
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
                      result.configurations(p.configuration).id() + ")";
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
                         const RobotAnalysis& robot,
                         const ModelUncertainty& stats) {
  Plot full = tradeoff_plot(result, robot, stats, nullptr);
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
    Plot zoomed = tradeoff_plot(result, robot, stats, &*zoom);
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

std::string score_cell(const std::optional<double>& v, Rank rank,
                       const std::string& tooltip,
                       const MethodUncertainty* stats) {
  const char* cls = rank == Rank::kBest     ? " class=\"best\""
                    : rank == Rank::kSecond ? " class=\"second\""
                                            : "";
  std::string out = std::string("<td") + cls;
  std::string body =
      "<span class=\"v\">" + (v ? stat(*v) : std::string("null")) + "</span>";
  std::string tip = tooltip;
  if (stats != nullptr) {
    out += " data-p-best=\"" + num(stats->p_best, 6) + "\" data-p-null=\"" +
           num(stats->p_null, 6) + "\"";
    if (v && stats->score_interval) {
      out += " data-lo=\"" + num(stats->score_interval->lo, 6) +
             "\" data-hi=\"" + num(stats->score_interval->hi, 6) + "\"";
      body += " <span class=\"ci\">" + interval_text(*stats->score_interval) +
              "</span>";
    }
    body += "<span class=\"pbest\">P(best) " + stat(stats->p_best) + "</span>";
    if (!tip.empty()) tip += "\n";
    tip += "P(null) " + stat(stats->p_null);
    if (stats->held_out_efficiency)
      tip += "; held-out score " + stat(*stats->held_out_efficiency) +
             " (chosen on half of the scenarios, scored on the other)";
  }
  return out + " title=\"" + escape(tip) + "\">" + body + "</td>";
}

// Methods as rows and models as columns, like the paper's Table I; with
// `stats` (the kBis rule only: that is what the bootstrap resamples), each
// score has its interval and P(best).
std::string score_table_html(const bis::v1::ResultFile& result,
                             const std::vector<RobotAnalysis>& robots,
                             const std::vector<ModelUncertainty>* stats,
                             HybridRule rule, const std::string& id) {
  const ScoreTable table = hybrid_score_table(robots, rule);
  const auto ranks = rank_table(table);
  std::string out = "<table class=\"scores\" id=\"" + id + "\"><tr><th></th>";
  for (const auto& model : table.models)
    out += "<th>" + escape(model) + "</th>";
  out += "</tr>";
  for (const size_t c : method_display_order(table)) {
    const std::string& method = table.methods[c];
    out += "<tr><th>" + escape(method) + "</th>";
    for (size_t r = 0; r < table.models.size(); ++r) {
      std::string tooltip;
      for (const auto& m : robots[r].methods) {
        const HybridScore& s = rule == HybridRule::kBis ? m.hybrid : m.strict;
        if (m.controller_label == method && s.value)
          tooltip = result.configurations(s.configuration).id();
      }
      const MethodUncertainty* u =
          stats != nullptr && r < stats->size() && (*stats)[r].resamples > 0
              ? find_method((*stats)[r], method)
              : nullptr;
      out += score_cell(table.scores[r][c], ranks[r][c], tooltip, u);
    }
    out += "</tr>";
  }
  return out + "</table>";
}

// One column of a trace over time, for every traced episode.
// One trace column of every traced episode over time.
using TraceColumn =
    const google::protobuf::RepeatedField<double>& (*)(const bis::v1::Trace&);

std::string profile_plot(const ReportData& data, const std::string& id,
                         const std::string& title, const std::string& y_label,
                         TraceColumn column_of) {
  Plot plot;
  plot.id = id;
  plot.title = title;
  plot.x_label = "time (s)";
  plot.y_label = y_label;
  plot.width = 600;
  plot.height = 320;
  double end = 0;
  for (const auto& t : data.episodes) {
    const auto& trace = t.episode.trace();
    const auto& column = column_of(trace);
    Series s{.name = t.method,
             .role = "profile",
             .kind = SeriesKind::kLine,
             .color = method_color(t.method),
             .width = 1.6};
    for (int f = 0; f < column.size(); ++f)
      s.data.emplace_back(f * data.frame_period, column[f]);
    // The episode lasts its frames times the period; an axis rounded up to
    // the next tick would draw time that was never simulated.
    const int frames = trace.frame_count() > 0
                           ? static_cast<int>(trace.frame_count())
                           : column.size();
    end = std::max(end, frames * data.frame_period);
    plot.series.push_back(std::move(s));
    plot.legend.push_back({t.method, method_color(t.method)});
  }
  if (end > 0) plot.x_range = std::pair{0.0, end};
  return render_plot(plot);
}

// The robot's end-effector path and the human's, seen from above; in a
// world with several humans or obstacles every human's path and every
// obstacle's centre (and path, when it moves). A column shorter than the
// frames (no human: no human_state) is left out rather than read past.
Plot top_view(const TracedEpisode& t, const std::string& robot) {
  const auto& trace = t.episode.trace();
  const uint32_t frames = trace.frame_count();
  const auto covers = [&](int size, uint32_t width) {
    return static_cast<uint64_t>(size) >= uint64_t{width} * frames;
  };
  Plot plot;
  plot.id = "paths-" + t.method;
  plot.title = t.method + " on " + robot;
  plot.x_label = "x (m)";
  plot.y_label = "y (m)";
  plot.width = 520;
  plot.height = 440;
  plot.equal_aspect = true;
  std::vector<Series> others;  // humans, then obstacles
  bool any_human = false, any_obstacle = false;
  const uint32_t ne = trace.entity_count();
  if (ne > 0 && covers(trace.entity_state_size(), 6 * ne)) {
    Series centres{.name = "obstacles",
                   .role = "obstacles",
                   .kind = SeriesKind::kPoints,
                   .color = kObstacleColor,
                   .width = 4};
    for (uint32_t k = 0; k < ne; ++k) {
      const bis::v1::EntityResult* entity =
          k < static_cast<uint32_t>(t.episode.entities_size())
              ? &t.episode.entities(static_cast<int>(k))
              : nullptr;
      const bool human =
          entity &&
          (entity->kind() == bis::v1::EntityResult::REPLAYED_HUMAN ||
           entity->kind() == bis::v1::EntityResult::INTERACTIVE_HUMAN);
      Series path{.name = entity ? entity->id() : "entity " + std::to_string(k),
                  .role = human ? "path human" : "path obstacle",
                  .kind = SeriesKind::kLine,
                  .color = human ? kHumanColor : kObstacleColor,
                  .width = human ? 1.6 : 1.2};
      bool moves = false;
      for (uint32_t f = 0; f < frames; ++f) {
        const int at = static_cast<int>(6 * (f * ne + k));
        path.data.emplace_back(trace.entity_state(at),
                               trace.entity_state(at + 1));
        moves = moves || path.data.back() != path.data.front();
      }
      if (!human && !path.data.empty())
        centres.data.push_back(path.data.front());
      any_human = any_human || human;
      any_obstacle = any_obstacle || !human;
      if (human || moves) others.push_back(std::move(path));
    }
    if (!centres.data.empty()) others.push_back(std::move(centres));
  } else if (covers(trace.human_state_size(), 6)) {
    Series human{.name = "human",
                 .role = "path human",
                 .kind = SeriesKind::kLine,
                 .color = kHumanColor,
                 .width = 1.6};
    for (uint32_t f = 0; f < frames; ++f)
      human.data.emplace_back(trace.human_state(6 * f),
                              trace.human_state(6 * f + 1));
    others.push_back(std::move(human));
    any_human = true;
  }
  Series path{.name = t.method,
              .role = "path robot",
              .kind = SeriesKind::kLine,
              .color = method_color(t.method),
              .width = 2};
  if (covers(trace.end_effector_size(), 3))
    for (uint32_t f = 0; f < frames; ++f)
      path.data.emplace_back(trace.end_effector(3 * f),
                             trace.end_effector(3 * f + 1));
  // Each goal once, in the order the robot had it.
  Series goals{.name = "goals",
               .role = "goals",
               .kind = SeriesKind::kPoints,
               .color = "#222",
               .opacity = 0.8,
               .width = 4};
  if (covers(trace.robot_goal_size(), 3))
    for (uint32_t f = 0; f < frames; ++f) {
      const std::pair<double, double> g{trace.robot_goal(3 * f),
                                        trace.robot_goal(3 * f + 1)};
      if (std::find(goals.data.begin(), goals.data.end(), g) ==
          goals.data.end())
        goals.data.push_back(g);
    }
  plot.series = std::move(others);
  plot.series.push_back(std::move(path));
  plot.series.push_back(std::move(goals));
  plot.legend = {{"robot (end effector)", method_color(t.method)}};
  if (any_human)
    plot.legend.push_back({ne > 0 ? "humans" : "human", kHumanColor});
  if (any_obstacle)
    plot.legend.push_back({"obstacles", kObstacleColor, SeriesKind::kPoints});
  plot.legend.push_back({"robot goals", "#222", SeriesKind::kPoints, 0.8});
  return plot;
}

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
  return "<figure>" + render_plot(plot) + "<figcaption>" +
         escape(result.configurations(field.configuration).id()) +
         "</figcaption></figure>";
}

}  // namespace

std::string method_color(const std::string& label) {
  static const std::map<std::string, std::string> fixed = {
      {"sss", "#27ae60"}, {"sma", "#2e6fd8"}, {"ssa", "#8e44ad"},
      {"bfm", "#c0392b"}, {"pfm", "#d4a017"}, {"unified", "#16a5a5"},
      {"none", "#7f8c8d"}};
  static const char* palette[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728",
                                  "#9467bd", "#8c564b", "#e377c2", "#17becf"};
  const auto it = fixed.find(label);
  if (it != fixed.end()) return it->second;
  return palette[hash64(label) % (sizeof(palette) / sizeof(palette[0]))];
}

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

  const int resamples = data.uncertainty_options.resamples;
  const std::string level = num(100 * data.uncertainty_options.level, 1) + "%";
  out +=
      "<h2>Trade-off between safety and efficiency</h2>"
      "<p class=\"meta\">In the first panel each faint dot is one "
      "configuration (mean "
      "over its episodes), the bold line the method's upper-right frontier, "
      "the diamond its hybrid-score configuration. The vertical bar through "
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
        result, data.robots[i],
        i < data.uncertainty.size() ? data.uncertainty[i] : ModelUncertainty{});
  out += "</div>\n";
  out += correlation_html(result, data);

  out +=
      "<h2>Hybrid scores</h2><p class=\"meta\">Largest mean efficiency "
      "with fewer than 0.05 collisions per episode, its " +
      level +
      " bootstrap interval (as in the figures) and P(best) under it (best "
      "point estimate bold, second underlined; hover for the configuration, "
      "P(null) and the held-out score: the configuration chosen on half of "
      "the scenarios and scored on the other half).</p>";
  out += score_table_html(result, data.robots, &data.uncertainty,
                          HybridRule::kBis, "scores-bis");
  out +=
      "<p class=\"meta\">Strict variant: no collision at all (no interval: "
      "the bootstrap is of the rule above).</p>";
  out += score_table_html(result, data.robots, nullptr, HybridRule::kStrict,
                          "scores-strict");
  out += equal_safety_html(data);

  if (!data.episodes.empty()) {
    out += "<h2>Trajectory profile: " + escape(data.scenario) + " on " +
           escape(data.robot) +
           "</h2><p class=\"meta\">Each method at its "
           "hybrid-score configuration, the same scenario and human "
           "motion.</p><div class=\"figures\" id=\"profiles\">";
    out += profile_plot(
        data, "profile-distance", "distance to the human", "d (m)",
        [](const bis::v1::Trace& t) -> const auto& { return t.distance(); });
    out += profile_plot(
        data, "profile-rate", "relative speed", "d_dot (m/s)",
        [](const bis::v1::Trace& t) -> const auto& {
          return t.distance_rate();
        });
    out +=
        "</div><p class=\"meta\">The unified framework over the same "
        "episode (Theorem 1): alpha, the control's component along "
        "L_g phi of the critical pair (u^s = alpha L_g phi^T), and beta, "
        "the size of its efficiency deviation orthogonal to L_g phi "
        "(|u^e - u0^e|). The paper's five methods have beta = 0; a "
        "metric other than the identity (the nullspace controller, "
        "metric=diagonal) makes beta the compensation it buys.</p>"
        "<div class=\"figures\" id=\"framework\">";
    out += profile_plot(
        data, "profile-alpha", "safety response alpha", "alpha",
        [](const bis::v1::Trace& t) -> const auto& { return t.alpha(); });
    out += profile_plot(
        data, "profile-beta", "efficiency deviation beta", "beta (units of u)",
        [](const bis::v1::Trace& t) -> const auto& { return t.beta(); });
    out += "</div><div class=\"figures\" id=\"paths\">";
    std::vector<Plot> views;
    for (size_t i = 0; i < data.episodes.size() && i < 2; ++i)
      views.push_back(top_view(data.episodes[i], data.robot));
    // Same extent on both sides, so the paths compare at a glance.
    std::optional<std::pair<double, double>> xr, yr;
    for (const auto& v : views)
      for (const auto& s : v.series)
        for (const auto& [x, y] : s.data) {
          xr = xr ? union_range(*xr, {x, x}) : std::pair{x, x};
          yr = yr ? union_range(*yr, {y, y}) : std::pair{y, y};
        }
    for (auto& v : views) {
      if (xr && yr) {
        const double px = std::max(0.5, (xr->second - xr->first) * 0.05);
        const double py = std::max(0.5, (yr->second - yr->first) * 0.05);
        v.x_range = std::pair{xr->first - px, xr->second + px};
        v.y_range = std::pair{yr->first - py, yr->second + py};
      }
      out += render_plot(v);
    }
    out += "</div>\n";
  }

  if (!data.phases.empty()) {
    out += "<h2>Phase graphs of the safe control (" +
           escape(data.phases.front().robot) +
           ")</h2><p class=\"meta\">The safety correction (u - u0) along the "
           "direction from the human to the robot, for the robot at "
           "distance d from a static human moving at d_dot along that line, "
           "with u0 = 0; each method at its hybrid-score "
           "configuration.</p><div class=\"figures\" id=\"phase\">";
    for (const auto& field : data.phases) out += phase_plot(result, field);
    out += "</div>\n";
  }

  if (!data.notes.empty()) {
    out += "<h2>Notes</h2><ul class=\"notes\">";
    for (const auto& n : data.notes) out += "<li>" + escape(n) + "</li>";
    out += "</ul>\n";
  }
  out += "</body></html>\n";
  return out;
}

}  // namespace bis::host
