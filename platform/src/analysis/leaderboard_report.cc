#include "analysis/leaderboard_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace bis::host {
namespace {

std::string fixed2(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.2f", v);
  return buf;
}

std::string cell(const std::optional<double>& v) {
  return v ? fixed2(*v) : "null";
}

// The table's ranks per model column (rank_table ranks rows = models).
Rank rank_of(const std::vector<std::vector<Rank>>& ranks, size_t model,
             size_t method) {
  return ranks[model][method];
}

std::string pad(const std::string& s, size_t width) {
  return s.size() >= width ? s : s + std::string(width - s.size(), ' ');
}

const MethodAnalysis* find_method(const std::vector<RobotAnalysis>& robots,
                                  const std::string& robot,
                                  const std::string& method) {
  for (const auto& r : robots) {
    if (r.robot != robot) continue;
    for (const auto& m : r.methods)
      if (m.controller_label == method) return &m;
  }
  return nullptr;
}

}  // namespace

const PaperTable& paper_hybrid_scores() {
  const double null = std::numeric_limits<double>::quiet_NaN();
  static const PaperTable table{{"ball3d", "unicycle", "scara", "arm4dof"},
                                {"sss", "bfm", "ssa", "sma", "pfm"},
                                {{7.23, 3.13, 0.96, 5.23},
                                 {6.07, 2.73, 0.37, 2.53},
                                 {5.17, 2.37, null, 4.53},
                                 {5.37, 3.23, 0.39, 5.83},
                                 {2.50, null, 0.03, 4.10}}};
  return table;
}

std::vector<size_t> method_display_order(const ScoreTable& table) {
  std::vector<size_t> order;
  for (const auto& name : paper_hybrid_scores().methods) {
    for (size_t j = 0; j < table.methods.size(); ++j)
      if (table.methods[j] == name) order.push_back(j);
  }
  for (size_t j = 0; j < table.methods.size(); ++j) {
    if (std::find(order.begin(), order.end(), j) == order.end())
      order.push_back(j);
  }
  return order;
}

std::string score_table_text(const ScoreTable& table) {
  const auto ranks = rank_table(table);
  size_t w0 = 8;
  for (const auto& m : table.methods) w0 = std::max(w0, m.size() + 2);
  size_t w = 10;
  for (const auto& m : table.models) w = std::max(w, m.size() + 2);
  std::string out = pad("method", w0);
  for (const auto& m : table.models) out += pad(m, w);
  out += "\n";
  for (size_t j : method_display_order(table)) {
    out += pad(table.methods[j], w0);
    for (size_t i = 0; i < table.models.size(); ++i) {
      std::string c = cell(table.scores[i][j]);
      const Rank r = rank_of(ranks, i, j);
      c += r == Rank::kBest ? "*" : r == Rank::kSecond ? "+" : "";
      out += pad(c, w);
    }
    out += "\n";
  }
  out += "(* best, + second best of each model)\n";
  return out;
}

namespace {

std::string markdown_table(const ScoreTable& table) {
  const auto ranks = rank_table(table);
  std::string out = "| method |";
  for (const auto& m : table.models) out += " " + m + " |";
  out += "\n|---|";
  for (size_t i = 0; i < table.models.size(); ++i) out += "---:|";
  out += "\n";
  for (size_t j : method_display_order(table)) {
    out += "| " + table.methods[j] + " |";
    for (size_t i = 0; i < table.models.size(); ++i) {
      std::string c = cell(table.scores[i][j]);
      const Rank r = rank_of(ranks, i, j);
      if (r == Rank::kBest) c = "**" + c + "**";
      if (r == Rank::kSecond) c = "<u>" + c + "</u>";
      out += " " + c + " |";
    }
    out += "\n";
  }
  return out;
}

std::string paper_markdown() {
  const PaperTable& p = paper_hybrid_scores();
  ScoreTable t;
  t.models = p.models;
  t.methods = p.methods;
  t.scores.assign(p.models.size(),
                  std::vector<std::optional<double>>(p.methods.size()));
  for (size_t j = 0; j < p.methods.size(); ++j)
    for (size_t i = 0; i < p.models.size(); ++i)
      if (!std::isnan(p.scores[j][i])) t.scores[i][j] = p.scores[j][i];
  return markdown_table(t);
}

std::string params_text(const bis::v1::Configuration& c) {
  std::string out;
  for (const auto& p : c.controller_params()) {
    if (!out.empty()) out += ", ";
    char buf[64];
    std::snprintf(buf, sizeof(buf), "%.6g", p.value());
    out += p.name() + "=" + (p.choice().empty() ? buf : p.choice());
  }
  return out.empty() ? "defaults" : out;
}

}  // namespace

std::string leaderboard_markdown(const bis::v1::ResultFile& result,
                                 const std::vector<RobotAnalysis>& robots) {
  const ScoreTable bis_table = hybrid_score_table(robots, HybridRule::kBis);
  const ScoreTable strict = hybrid_score_table(robots, HybridRule::kStrict);
  std::string out = "# Leaderboard: " + result.experiment() + "\n\n";
  out +=
      "Hybrid score: the largest mean efficiency (goals reached per "
      "episode) over a method's parameter grid among the configurations "
      "with fewer than 0.05 collisions per episode; null when none "
      "qualifies. " +
      std::to_string(result.scenarios_size()) + " scenarios, " +
      std::to_string(result.configurations_size()) +
      " configurations. Best of each model in bold, second underlined.\n\n";
  out += markdown_table(bis_table);
  out += "\nStrict variant (no collision in any episode):\n\n";
  out += markdown_table(strict);
  out += "\nThe paper's Table I, for comparison:\n\n" + paper_markdown();
  out += "\n## Configurations behind the scores\n\n";
  out +=
      "| model | method | hybrid | configuration | mean collisions | "
      "frontier area |\n|---|---|---:|---|---:|---:|\n";
  for (const auto& r : robots) {
    for (const auto& m : r.methods) {
      std::string conf = "-", coll = "-";
      if (m.hybrid.configuration >= 0) {
        const auto& c = result.configurations(m.hybrid.configuration);
        conf = params_text(c);
        for (const auto& p : m.points)
          if (p.configuration == m.hybrid.configuration)
            coll = fixed2(p.collisions);
      }
      out += "| " + r.robot + " | " + m.controller_label + " | " +
             cell(m.hybrid.value) + " | " + conf + " | " + coll + " | " +
             (m.frontier_area ? fixed2(*m.frontier_area) : "-") + " |\n";
    }
  }
  out +=
      "\nFrontier area: the area under the method's trade-off curve "
      "(upper-right convex hull of its (safety, efficiency) points) over "
      "the safety range its model's methods share; larger is better.\n";
  return out;
}

}  // namespace bis::host
