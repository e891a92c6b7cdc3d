#include "report/trajectory_figures.h"

#include <algorithm>
#include <map>
#include <optional>

#include "report/method_colors.h"
#include "report/plot.h"
#include "report/svg.h"

namespace bis::host {
namespace {

using svg::escape;
using svg::num;

constexpr const char* kHumanColor = "#e67e22";
constexpr const char* kObstacleColor = "#7f8c8d";

std::pair<double, double> union_range(std::pair<double, double> a,
                                      std::pair<double, double> b) {
  return {std::min(a.first, b.first), std::max(a.second, b.second)};
}

// One trace column of every traced episode over time.
using TraceColumn =
    const google::protobuf::RepeatedField<double>& (*)(const bis::v1::Trace&);

// A horizontal line at y = v over [0, end], drawn under the profiles.
Series level(const std::string& name, const std::string& role, double v,
             double end, const std::string& color, const std::string& dash) {
  Series s{.name = name,
           .role = role,
           .kind = SeriesKind::kLine,
           .color = color,
           .width = 1.4,
           .dash = dash};
  s.data = {{0.0, v}, {end, v}};
  return s;
}

// With `distances`, the lines a distance is read against: each method's
// d_min (one line per value, naming the methods that share it) and the
// scenario's collision distance.
std::string profile_plot(const ReportData& data, const std::string& id,
                         const std::string& title, const std::string& y_label,
                         TraceColumn column_of, bool distances = false) {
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
  if (distances && end > 0) {
    std::map<double, std::string> d_min;  // value -> the methods' names
    for (const auto& t : data.episodes)
      if (t.d_min > 0)
        d_min[t.d_min] += (d_min[t.d_min].empty() ? "" : ", ") + t.method;
    std::vector<Series> lines;
    for (const auto& [v, methods] : d_min) {
      const std::string name = "d_min " + num(v, 3) + " m (" + methods + ")";
      lines.push_back(level(name, "dmin", v, end, "#34495e", "7 4"));
      plot.legend.push_back({.label = name,
                             .color = "#34495e",
                             .kind = SeriesKind::kLine,
                             .opacity = 1,
                             .dash = "7 4"});
    }
    const std::string name =
        "collision " + num(data.collision_distance, 3) + " m";
    lines.push_back(level(name, "collision", data.collision_distance, end,
                          "#c0392b", "2 3"));
    plot.legend.push_back({.label = name,
                           .color = "#c0392b",
                           .kind = SeriesKind::kLine,
                           .opacity = 1,
                           .dash = "2 3"});
    plot.series.insert(plot.series.begin(), lines.begin(), lines.end());
  }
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

}  // namespace

std::string trajectory_html(const ReportData& data) {
  if (data.episodes.empty()) return "";
  std::string out;
  out += "<h2>Trajectory profile: " + escape(data.scenario) + " on " +
         escape(data.robot) +
         "</h2><p class=\"meta\">Each method at its "
         "hybrid-score configuration, the same scenario and human "
         "motion; under the distances, dashed, each method's d_min and, "
         "dotted red, the distance below which a frame is in collision "
         "(1 m times the scenario's length_scale).</p><div class=\"figures\" "
         "id=\"profiles\">";
  out += profile_plot(
      data, "profile-distance", "distance to the human", "d (m)",
      [](const bis::v1::Trace& t) -> const auto& { return t.distance(); },
      true);
  out += profile_plot(
      data, "profile-rate", "relative speed", "d_dot (m/s)",
      [](const bis::v1::Trace& t) -> const auto& { return t.distance_rate(); });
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
  return out;
}

}  // namespace bis::host
