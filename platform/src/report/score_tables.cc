#include "report/score_tables.h"

#include "analysis/paper_table.h"
#include "analysis/score_table.h"
#include "report/config_labels.h"
#include "report/report_text.h"
#include "report/svg.h"

namespace bis::host {
namespace {

using svg::escape;
using svg::num;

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
                             const std::vector<std::string>& labels,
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
          tooltip = label_of(labels, result, s.configuration) + "\n" +
                    result.configurations(s.configuration).id();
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

}  // namespace

std::string hybrid_scores_html(const bis::v1::ResultFile& result,
                               const ReportData& data) {
  const std::string level = num(100 * data.uncertainty_options.level, 1) + "%";
  std::string out =
      "<h2>Hybrid scores</h2><p class=\"meta\">Largest mean efficiency "
      "with fewer than 0.05 collisions per episode, its " +
      level +
      " bootstrap interval (as in the figures) and P(best) under it (best "
      "point estimate bold, second underlined; hover for the configuration, "
      "P(null) and the held-out score: the configuration chosen on half of "
      "the scenarios and scored on the other half).</p>";
  out += score_table_html(result, data.labels, data.robots, &data.uncertainty,
                          HybridRule::kBis, "scores-bis");
  out +=
      "<p class=\"meta\">Strict variant: no collision at all (no interval: "
      "the bootstrap is of the rule above).</p>";
  out += score_table_html(result, data.labels, data.robots, nullptr,
                          HybridRule::kStrict, "scores-strict");
  return out;
}

}  // namespace bis::host
