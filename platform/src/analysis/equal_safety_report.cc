#include "analysis/equal_safety_report.h"

#include <cstdio>

namespace bis::host {
namespace {

std::string format(const char* spec, double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), spec, v);
  return buf;
}

void set_interval(const Interval& from, bis::v1::Interval* to) {
  to->set_lo(from.lo);
  to->set_hi(from.hi);
}

void set_side(const ThresholdScore& from, bis::v1::ThresholdScore* to) {
  if (from.score) to->set_score(*from.score);
  if (from.interval) set_interval(*from.interval, to->mutable_score_interval());
  to->set_p_null(from.p_null);
}

}  // namespace

std::string threshold_text(double threshold) { return format("%g", threshold); }

std::string side_score_text(const ThresholdScore& side) {
  return side.score ? format("%.2f", *side.score) : "null";
}

std::string delta_text(const ThresholdComparison& c) {
  return c.delta ? format("%+.2f", *c.delta) : "null";
}

std::string delta_interval_text(const ThresholdComparison& c) {
  if (!c.delta_interval) return "-";
  return "[" + format("%.2f", c.delta_interval->lo) + ", " +
         format("%.2f", c.delta_interval->hi) + "]";
}

std::string relative_text(const ThresholdComparison& c) {
  return c.relative ? format("%+.1f%%", 100 * *c.relative) : "-";
}

std::string equal_safety_markdown(const TrackAnalysis& t) {
  if (t.equal_safety.empty()) return "";
  std::string out =
      "\n### Efficiency at equal safety\n\nEach method against the baseline "
      "its experiment names for it. At a collision threshold tau, a side's "
      "score is its largest mean efficiency among its configurations with "
      "fewer than tau collisions per episode (the hybrid score at tau = "
      "0.05; null when none qualifies); delta = method - baseline, its 95% "
      "interval over the same bootstrap resamples as the scores, among those "
      "in which both sides are defined (their fraction: P(both)); relative = "
      "delta / baseline score; "
      "P(improvement) = P(delta > 0) + half P(delta = 0) over every "
      "resample, a null side below every score. Verdict, where both scores "
      "are defined: improves (the interval above 0), worse (below 0), "
      "within noise (it contains 0); else only the method (or the "
      "baseline) qualifies, or undefined (neither does).\n";
  for (const auto& m : t.models) {
    const ModelEqualSafety& es = *m.equal_safety;
    out += "\n" + m.robot->robot + ":\n\n";
    if (es.pairs.empty()) {
      out += "No method ran on this model with its baseline.\n";
      continue;
    }
    out +=
        "| method vs baseline | collisions < | scores | delta | 95% interval "
        "| P(both) | relative | P(improvement) | verdict |\n"
        "|---|---:|---:|---:|---|---:|---:|---:|---|\n";
    for (const auto& p : es.pairs)
      for (const auto& c : p.thresholds)
        out += "| " + p.method + " vs " + p.baseline + " | " +
               threshold_text(c.threshold) + " | " + side_score_text(c.method) +
               " vs " + side_score_text(c.baseline) + " | " + delta_text(c) +
               " | " + delta_interval_text(c) + " | " +
               format("%.2f",
                      static_cast<double>(c.delta_resamples) / es.resamples) +
               " | " + relative_text(c) + " | " +
               format("%.2f", c.p_improvement) + " | " +
               equal_safety_verdict_text(c.verdict) + " |\n";
  }
  return out;
}

std::string equal_safety_text(const TrackModel& m) {
  if (m.equal_safety == nullptr) return "";
  std::string out;
  for (const auto& p : m.equal_safety->pairs) {
    out += "  " + p.method + " vs " + p.baseline + " at equal safety:";
    for (size_t i = 0; i < p.thresholds.size(); ++i) {
      const ThresholdComparison& c = p.thresholds[i];
      out += std::string(i == 0 ? " " : "; ") + "< " +
             threshold_text(c.threshold) + " " + delta_text(c);
      if (c.delta_interval) out += " " + delta_interval_text(c);
      out += std::string(" ") + equal_safety_verdict_text(c.verdict);
    }
    out += "\n";
  }
  return out;
}

void set_equal_safety(const ModelEqualSafety& model,
                      bis::v1::EqualSafety* out) {
  for (double t : model.thresholds) out->add_thresholds(t);
  for (const auto& p : model.pairs) {
    auto* pair = out->add_pairs();
    pair->set_method(p.method);
    pair->set_baseline(p.baseline);
    for (const auto& c : p.thresholds) {
      auto* to = pair->add_thresholds();
      to->set_threshold(c.threshold);
      set_side(c.method, to->mutable_method());
      set_side(c.baseline, to->mutable_baseline());
      if (c.delta) to->set_delta(*c.delta);
      if (c.delta_interval)
        set_interval(*c.delta_interval, to->mutable_delta_interval());
      to->set_delta_resamples(static_cast<uint32_t>(c.delta_resamples));
      to->set_p_improvement(c.p_improvement);
      if (c.relative) to->set_relative(*c.relative);
      to->set_verdict(equal_safety_verdict_text(c.verdict));
    }
  }
}

}  // namespace bis::host
