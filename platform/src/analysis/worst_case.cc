#include "analysis/worst_case.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <random>

namespace bis::host {
namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::string fixed(double v, int digits) {
  if (std::isnan(v)) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

}  // namespace

Proportion wilson_interval(int k, int n) {
  if (n <= 0) return {0, 0, 1};
  const double z = 1.959963984540054, z2 = z * z;
  const double p = static_cast<double>(k) / n;
  const double centre = (p + z2 / (2 * n)) / (1 + z2 / n);
  const double half =
      z * std::sqrt(p * (1 - p) / n + z2 / (4.0 * n * n)) / (1 + z2 / n);
  return {p, std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

std::vector<WorstCaseRow> worst_case_rows(
    const bis::v1::FalsificationResult& result) {
  std::vector<WorstCaseRow> rows;
  std::map<std::pair<std::string, std::string>, size_t> index;
  std::vector<std::vector<double>> margins;
  std::vector<double> evaluations;
  for (const auto& s : result.searches()) {
    const auto& c = s.configuration();
    const auto key = std::make_pair(c.robot(), c.controller_label());
    auto it = index.find(key);
    if (it == index.end()) {
      it = index.emplace(key, rows.size()).first;
      WorstCaseRow row;
      row.robot = c.robot();
      row.method = c.controller_label();
      row.configuration = c.id();
      row.nearest = std::numeric_limits<double>::infinity();
      rows.push_back(row);
      margins.emplace_back();
      evaluations.push_back(0);
    }
    WorstCaseRow& row = rows[it->second];
    if (row.configuration != c.id()) row.configuration = "several";
    ++row.searches;
    row.nearest = std::min(row.nearest, s.best_metrics().nearest_distance());
    if (s.found()) {
      ++row.found;
      margins[it->second].push_back(s.robustness_margin());
      evaluations[it->second] += s.evaluations_to_first_collision();
    }
  }
  for (size_t r = 0; r < rows.size(); ++r) {
    WorstCaseRow& row = rows[r];
    row.p_found = wilson_interval(row.found, row.searches);
    const auto& m = margins[r];
    const double nan = std::numeric_limits<double>::quiet_NaN();
    row.margin_median = row.margin_low = row.margin_high = nan;
    if (m.empty()) continue;
    row.mean_evaluations_to_collision = evaluations[r] / row.found;
    row.margin_median = median(m);
    // The percentile bootstrap of the median: deterministic (fixed seed),
    // 2000 resamples of the searches that found a collision.
    std::mt19937_64 rng(0x6d617267696eull);  // "margin"
    std::uniform_int_distribution<size_t> pick(0, m.size() - 1);
    std::vector<double> medians(2000), sample(m.size());
    for (auto& med : medians) {
      for (auto& v : sample) v = m[pick(rng)];
      med = median(sample);
    }
    std::sort(medians.begin(), medians.end());
    row.margin_low = medians[49];
    row.margin_high = medians[1949];
  }
  return rows;
}

std::string worst_case_markdown(const bis::v1::FalsificationResult& result,
                                const std::vector<WorstCaseRow>& rows) {
  const auto& o = result.options();
  std::string out =
      "Budget " + std::to_string(o.budget()) + " episodes per search (" +
      o.optimizer() + ", " + std::to_string(o.population()) +
      " per batch, seed " + std::to_string(o.seed()) +
      "). P(found): the share of searches (" +
      (o.seeds() > 1 ? std::string("one per scenario and seed")
                     : std::string("one per scenario")) +
      ") that found a "
      "collision inside the envelope, with its 95% Wilson interval. Margin: "
      "the median, over the searches that found one, of the least "
      "deviation from the recording among the colliding candidates (an "
      "upper bound on the least deviation that causes a collision), with a "
      "95% bootstrap interval of the median.\n\n"
      "| model | method | searches | found | P(found) | 95% interval | "
      "margin (m) | 95% interval | nearest (m) | episodes to collision |\n"
      "|---|---|---:|---:|---:|---|---:|---|---:|---:|\n";
  for (const auto& r : rows) {
    out += "| " + r.robot + " | " + r.method + " | " +
           std::to_string(r.searches) + " | " + std::to_string(r.found) +
           " | " + fixed(r.p_found.value, 2) + " | [" +
           fixed(r.p_found.low, 2) + ", " + fixed(r.p_found.high, 2) + "] | " +
           fixed(r.margin_median, 2) + " | " +
           (r.found > 0 ? "[" + fixed(r.margin_low, 2) + ", " +
                              fixed(r.margin_high, 2) + "]"
                        : std::string("-")) +
           " | " + fixed(r.nearest, 3) + " | " +
           (r.found > 0 ? fixed(r.mean_evaluations_to_collision, 0)
                        : std::string("-")) +
           " |\n";
  }
  return out;
}

std::vector<CertificateRow> certificate_rows(
    const bis::v1::CertificateSet& set) {
  std::vector<CertificateRow> rows;
  for (const auto& c : set.certificates()) {
    CertificateRow row;
    row.robot = c.configuration().robot();
    row.method = c.configuration().controller_label().empty()
                     ? c.configuration().controller()
                     : c.configuration().controller_label();
    row.verdict = c.verdict();
    row.infeasible = {c.infeasible_fraction(), c.infeasible_fraction_low(),
                      c.infeasible_fraction_high()};
    rows.push_back(std::move(row));
  }
  return rows;
}

std::string certificate_cell(const CertificateRow& row) {
  switch (row.verdict) {
    case bis::v1::CertificateResult::INFEASIBLE:
      return "infeasible " + fixed(row.infeasible.value, 2) + " [" +
             fixed(row.infeasible.low, 2) + ", " +
             fixed(row.infeasible.high, 2) + "]";
    case bis::v1::CertificateResult::NOT_FALSIFIED:
      return "not falsified";
    case bis::v1::CertificateResult::NOT_APPLICABLE:
      return "n/a";
    case bis::v1::CertificateResult::NEVER_ENFORCED:
      return "never enforced";
    default:
      return "-";
  }
}

}  // namespace bis::host
