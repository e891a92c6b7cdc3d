#include "analysis/track_report.h"

#include <google/protobuf/util/json_util.h>

#include <algorithm>
#include <cstdio>

#include "analysis/equal_safety_report.h"
#include "analysis/paper_table.h"

namespace bis::host {
namespace {

std::string fixed(double v, int digits = 2) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.*f", digits, v);
  return buf;
}

std::string pad(const std::string& s, size_t width, bool right = false) {
  if (s.size() >= width) return s;
  const std::string fill(width - s.size(), ' ');
  return right ? fill + s : s + fill;
}

std::string score_text(const TrackEntry& e) {
  return e.method->hybrid.value ? fixed(*e.method->hybrid.value) : "null";
}

std::string interval_text(const TrackEntry& e) {
  if (e.uncertainty == nullptr || !e.uncertainty->score_interval) return "-";
  const Interval& iv = *e.uncertainty->score_interval;
  return "[" + fixed(iv.lo) + ", " + fixed(iv.hi) + "]";
}

std::string paper_text(const TrackEntry& e) {
  std::string out = e.paper_null ? "null" : e.paper ? fixed(*e.paper) : "-";
  if (e.paper_outside && *e.paper_outside) out += " !";
  return out;
}

std::string held_out_text(const TrackEntry& e) {
  if (e.uncertainty == nullptr || !e.uncertainty->held_out_efficiency)
    return "null";
  return fixed(*e.uncertainty->held_out_efficiency);
}

double p_best(const TrackEntry& e) {
  return e.uncertainty ? e.uncertainty->p_best : 0.0;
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

std::string header_line(const TrackAnalysis& t) {
  const auto& r = *t.result;
  return std::to_string(r.scenarios_size()) + " scenarios x " +
         std::to_string(std::max(1u, r.replications())) + " replications, " +
         std::to_string(r.configurations_size()) + " configurations";
}

// The efficiency-safety correlation's numbers: "r = -0.62 [-0.75, -0.45],
// P(r < 0) = 1.00" (a dash for what is undefined).
std::string correlation_numbers(const ModelUncertainty& u) {
  std::string out = "r = " + (u.efficiency_safety_correlation
                                  ? fixed(*u.efficiency_safety_correlation)
                                  : std::string("-"));
  if (u.correlation_interval)
    out += " [" + fixed(u.correlation_interval->lo) + ", " +
           fixed(u.correlation_interval->hi) +
           "], P(r < 0) = " + fixed(u.p_negative_correlation);
  return out;
}

// What the verdict means for the trade-off, in a few words.
const char* correlation_reading(CorrelationVerdict v) {
  switch (v) {
    case CorrelationVerdict::kTradeOff:
      return "the more efficient configurations are the less safe";
    case CorrelationVerdict::kInconclusive:
      return "the interval contains 0, no trade-off detectable";
    case CorrelationVerdict::kPositive:
      return "efficiency and safety rise together";
    case CorrelationVerdict::kUndefined:
      break;
  }
  return "fewer than 3 complete configurations or constant means";
}

// The per-model line of the text: numbers, verdict, reading.
std::string correlation_line(const ModelUncertainty& u) {
  const CorrelationVerdict v = correlation_verdict(u);
  if (v == CorrelationVerdict::kUndefined)
    return std::string("efficiency-safety correlation undefined (") +
           correlation_reading(v) + ")";
  return "efficiency-safety correlation " + correlation_numbers(u) + ": " +
         correlation_verdict_text(v) + "; " + correlation_reading(v);
}

int complete_configurations(const ModelUncertainty& u) {
  int n = 0;
  for (const auto& c : u.configurations) n += c.complete;
  return n;
}

// The method index (into ModelUncertainty::methods) of an entry.
int uncertainty_index(const TrackModel& m, const TrackEntry& e) {
  if (e.uncertainty == nullptr) return -1;
  return static_cast<int>(e.uncertainty - m.uncertainty->methods.data());
}

// The worst-case cell of a method: P(found) with its interval, "-" when the
// falsification has no row for it.
std::string worst_case_text(const TrackAnalysis& t, const std::string& robot,
                            const std::string& method) {
  for (const auto& r : t.worst_case)
    if (r.robot == robot && r.method == method)
      return fixed(r.p_found.value) + " [" + fixed(r.p_found.low) + ", " +
             fixed(r.p_found.high) + "]";
  return "-";
}

// The feasibility cell of a method: its certificate, "-" without one.
std::string certificate_text(const TrackAnalysis& t, const std::string& robot,
                             const std::string& method) {
  for (const auto& r : t.certificates)
    if (r.robot == robot && r.method == method) return certificate_cell(r);
  return "-";
}

}  // namespace

std::vector<size_t> entry_order(const TrackModel& model) {
  std::vector<size_t> order;
  for (const auto& name : paper_hybrid_scores().methods)
    for (size_t j = 0; j < model.entries.size(); ++j)
      if (model.entries[j].method->controller_label == name) order.push_back(j);
  for (size_t j = 0; j < model.entries.size(); ++j)
    if (std::find(order.begin(), order.end(), j) == order.end())
      order.push_back(j);
  return order;
}

std::string track_text(const TrackAnalysis& t) {
  std::string out = t.title + ": " + t.name + " (" + header_line(t) + ")\n";
  for (const auto& m : t.models) {
    size_t w = 10;
    for (const auto& e : m.entries)
      w = std::max(w, e.method->controller_label.size() + 4);
    out += "\n" + pad(m.robot->robot, w) + pad("score", 7, true) + "  " +
           pad("95% interval", 15) + pad("P(null)", 8, true) +
           pad("P(best)", 9, true) + pad("held-out", 10, true) + "  " +
           (t.worst_case.empty() ? std::string("paper")
                                 : pad("paper", 7) + "  worst case") +
           (t.certificates.empty() ? std::string() : "      feasibility") +
           "\n";
    for (size_t j : entry_order(m)) {
      const TrackEntry& e = m.entries[j];
      out += pad("  " + e.method->controller_label, w) +
             pad(score_text(e), 7, true) + "  " + pad(interval_text(e), 15) +
             pad(e.uncertainty ? fixed(e.uncertainty->p_null) : "-", 8, true) +
             pad(fixed(p_best(e)), 9, true) + pad(held_out_text(e), 10, true) +
             "  " +
             (t.worst_case.empty()
                  ? paper_text(e)
                  : pad(paper_text(e), 7) + "  " +
                        worst_case_text(t, m.robot->robot,
                                        e.method->controller_label)) +
             (t.certificates.empty()
                  ? std::string()
                  : "  " + certificate_text(t, m.robot->robot,
                                            e.method->controller_label)) +
             "\n";
    }
    out += "  " + correlation_line(*m.uncertainty) + "\n";
    out += equal_safety_text(m);
  }
  return out;
}

std::string tracks_markdown(const std::vector<TrackAnalysis>& tracks) {
  std::string out = "# Leaderboard\n\n";
  out +=
      "Hybrid score: the largest mean efficiency (goals reached per "
      "episode) over a method's parameter grid among the configurations "
      "with fewer than 0.05 collisions per episode; null when none "
      "qualifies. Every score comes with its 95% bootstrap interval "
      "(scenarios resampled with replacement, each with its replications, "
      "the same resample for every configuration of a model; percentiles "
      "over the resamples in which the score is not null). P(best): the "
      "fraction of resamples in which the method's score is the model's "
      "highest (ties split). Held-out: the configuration chosen by the same "
      "rule on half of the scenarios and scored on the other half, averaged "
      "over random splits, so a maximum over a grid is not read as a "
      "performance. The paper's Table I value stands beside ours; **!** "
      "marks a paper value outside our interval (or a null where we never "
      "are null, or the reverse).\n";
  for (const auto& t : tracks) {
    out += "\n## " + t.title + " (`" + t.name + "`)\n\n" + header_line(t) +
           "; " + std::to_string(t.options.resamples) +
           " bootstrap resamples, " + std::to_string(t.options.splits) +
           " splits.\n\n";
    const bool worst = !t.worst_case.empty();
    const bool feasible = !t.certificates.empty();
    if (worst)
      out +=
          "Worst case: P(a collision is found) by the cached robustness "
          "track's falsification of the method's Table I configuration, "
          "with its 95% Wilson interval (its section below).\n\n";
    if (feasible)
      out +=
          "Feasibility: bis certify of the same configuration against the "
          "plausibility envelope's human (docs/certificates.md): the share "
          "of sampled states where its constraint is enforced and no "
          "control in the box meets it, with its 95% Wilson interval; n/a "
          "for a method that solves no constraint.\n\n";
    out += std::string(
               "| model | method | score | 95% interval | P(null) | P(best) | "
               "held-out | paper |") +
           (worst ? " worst case |" : "") + (feasible ? " feasibility |" : "") +
           "\n|---|---|---:|---|---:|---:|---:|---:|" + (worst ? "---|" : "") +
           (feasible ? "---|" : "") + "\n";
    for (const auto& m : t.models) {
      double best = -1;
      for (const auto& e : m.entries) best = std::max(best, p_best(e));
      for (size_t j : entry_order(m)) {
        const TrackEntry& e = m.entries[j];
        std::string pb = fixed(p_best(e));
        if (best > 0 && p_best(e) == best) pb = "**" + pb + "**";
        std::string paper = paper_text(e);
        if (paper.size() > 2 && paper.substr(paper.size() - 2) == " !")
          paper = paper.substr(0, paper.size() - 2) + " **!**";
        out += "| " + m.robot->robot + " | " + e.method->controller_label +
               " | " + score_text(e) + " | " + interval_text(e) + " | " +
               (e.uncertainty ? fixed(e.uncertainty->p_null) : "-") + " | " +
               pb + " | " + held_out_text(e) + " | " + paper + " |" +
               (worst ? " " +
                            worst_case_text(t, m.robot->robot,
                                            e.method->controller_label) +
                            " |"
                      : "") +
               (feasible ? " " +
                               certificate_text(t, m.robot->robot,
                                                e.method->controller_label) +
                               " |"
                         : "") +
               "\n";
      }
    }
    out += "\n### Configurations behind the scores\n\n";
    out +=
        "| model | method | configuration | mean collisions | held-out "
        "collisions |\n|---|---|---|---:|---:|\n";
    for (const auto& m : t.models) {
      for (size_t j : entry_order(m)) {
        const TrackEntry& e = m.entries[j];
        std::string conf = "-", coll = "-", held = "-";
        if (e.method->hybrid.configuration >= 0) {
          conf = params_text(
              t.result->configurations(e.method->hybrid.configuration));
          for (const auto& p : e.method->points)
            if (p.configuration == e.method->hybrid.configuration)
              coll = fixed(p.collisions, 3);
        }
        if (e.uncertainty && e.uncertainty->held_out_collisions)
          held = fixed(*e.uncertainty->held_out_collisions, 3);
        out += "| " + m.robot->robot + " | " + e.method->controller_label +
               " | " + conf + " | " + coll + " | " + held + " |\n";
      }
    }
    out +=
        "\n### Probability of improvement\n\nP(row's score > column's) "
        "+ half the probability of a tie, over the bootstrap resamples.\n";
    for (const auto& m : t.models) {
      const auto order = entry_order(m);
      out += "\n" + m.robot->robot + ":\n\n| |";
      for (size_t j : order)
        out += " " + m.entries[j].method->controller_label + " |";
      out += "\n|---|";
      for (size_t k = 0; k < order.size(); ++k) out += "---:|";
      out += "\n";
      for (size_t a : order) {
        out += "| " + m.entries[a].method->controller_label + " |";
        const int ia = uncertainty_index(m, m.entries[a]);
        for (size_t b : order) {
          const int ib = uncertainty_index(m, m.entries[b]);
          out += " " +
                 (ia < 0 || ib < 0 || a == b
                      ? std::string("-")
                      : fixed(m.uncertainty->p_improvement[ia][ib])) +
                 " |";
        }
        out += "\n";
      }
    }
    out +=
        "\n### Efficiency and safety\n\nPearson r between the mean "
        "efficiency and the mean safety score (<= 0, nearer 0 is safer) of "
        "a model's complete configurations, its 95% interval over the same "
        "bootstrap resamples, and P(r < 0). A negative r is the trade-off: "
        "the more efficient configurations are the less safe (the paper "
        "finds it with the passive human, and not with the interactive "
        "one).\n\n| model | configurations | r | 95% interval | P(r < 0) | "
        "verdict |\n|---|---:|---:|---|---:|---|\n";
    for (const auto& m : t.models) {
      const ModelUncertainty& u = *m.uncertainty;
      std::string r = "-", iv = "-", p = "-";
      if (u.efficiency_safety_correlation)
        r = fixed(*u.efficiency_safety_correlation);
      if (u.correlation_interval) {
        iv = "[" + fixed(u.correlation_interval->lo) + ", " +
             fixed(u.correlation_interval->hi) + "]";
        p = fixed(u.p_negative_correlation);
      }
      out += "| " + m.robot->robot + " | " +
             std::to_string(complete_configurations(u)) + " | " + r + " | " +
             iv + " | " + p + " | " +
             correlation_verdict_text(correlation_verdict(u)) + " |\n";
    }
    out += equal_safety_markdown(t);
  }
  return out;
}

namespace {

void set_interval(const Interval& from, bis::v1::Interval* to) {
  to->set_lo(from.lo);
  to->set_hi(from.hi);
}

}  // namespace

bis::v1::Track track_message(const TrackAnalysis& t) {
  bis::v1::Track out;
  out.set_name(t.name);
  out.set_title(t.title);
  out.set_scenarios(static_cast<uint32_t>(t.result->scenarios_size()));
  out.set_replications(std::max(1u, t.result->replications()));
  out.set_configurations(
      static_cast<uint32_t>(t.result->configurations_size()));
  out.set_resamples(static_cast<uint32_t>(t.options.resamples));
  out.set_splits(static_cast<uint32_t>(t.options.splits));
  out.set_level(t.options.level);
  for (const auto& m : t.models) {
    auto* board = out.add_models();
    board->set_robot(m.robot->robot);
    board->set_p_no_method(m.uncertainty->p_no_method);
    const ModelUncertainty& mu = *m.uncertainty;
    if (mu.efficiency_safety_correlation)
      board->set_efficiency_safety_correlation(
          *mu.efficiency_safety_correlation);
    if (mu.correlation_interval)
      set_interval(*mu.correlation_interval,
                   board->mutable_correlation_interval());
    board->set_correlation_resamples(
        static_cast<uint32_t>(mu.correlation_resamples));
    board->set_p_negative_correlation(mu.p_negative_correlation);
    board->set_correlation_verdict(
        correlation_verdict_text(correlation_verdict(mu)));
    if (m.equal_safety)
      set_equal_safety(*m.equal_safety, board->mutable_equal_safety());
    const auto order = entry_order(m);
    for (size_t j : order) {
      const TrackEntry& e = m.entries[j];
      auto* s = board->add_methods();
      s->set_method(e.method->controller_label);
      if (e.method->hybrid.value) {
        s->set_score(*e.method->hybrid.value);
        s->set_configuration(
            t.result->configurations(e.method->hybrid.configuration).id());
      }
      if (e.paper) s->set_paper(*e.paper);
      s->set_paper_null(e.paper_null);
      if (e.paper_outside) s->set_paper_outside(*e.paper_outside);
      const MethodUncertainty* u = e.uncertainty;
      if (u == nullptr) continue;
      if (u->score_interval)
        set_interval(*u->score_interval, s->mutable_score_interval());
      s->set_p_null(u->p_null);
      s->set_p_best(u->p_best);
      if (u->held_out_efficiency) s->set_held_out(*u->held_out_efficiency);
      if (u->held_out_interval)
        set_interval(*u->held_out_interval, s->mutable_held_out_interval());
      s->set_held_out_p_null(u->held_out_p_null);
      if (u->held_out_collisions)
        s->set_held_out_collisions(*u->held_out_collisions);
      const int ia = uncertainty_index(m, e);
      for (size_t k : order) {
        const int ib = uncertainty_index(m, m.entries[k]);
        s->add_p_improvement(ib < 0 ? 0.0
                                    : m.uncertainty->p_improvement[ia][ib]);
      }
    }
    for (const auto& c : m.uncertainty->configurations) {
      auto* stats = board->add_configurations();
      stats->set_configuration(t.result->configurations(c.configuration).id());
      stats->set_method(m.uncertainty->methods[c.method].method);
      stats->set_efficiency(c.efficiency);
      set_interval(c.efficiency_interval, stats->mutable_efficiency_interval());
      stats->set_collisions(c.collisions);
      set_interval(c.collisions_interval, stats->mutable_collisions_interval());
      stats->set_safety(c.safety);
      set_interval(c.safety_interval, stats->mutable_safety_interval());
    }
  }
  return out;
}

std::string leaderboard_json(const std::vector<TrackAnalysis>& tracks) {
  bis::v1::Leaderboard board;
  for (const auto& t : tracks) *board.add_tracks() = track_message(t);
  google::protobuf::util::JsonPrintOptions options;
  options.add_whitespace = true;
  options.always_print_primitive_fields = true;
  options.preserve_proto_field_names = true;
  std::string out;
  const auto status =
      google::protobuf::util::MessageToJsonString(board, &out, options);
  if (!status.ok())
    throw std::runtime_error("leaderboard: " + status.ToString());
  return out;
}

}  // namespace bis::host
