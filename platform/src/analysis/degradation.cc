#include "analysis/degradation.h"

#include <algorithm>
#include <cstdio>
#include <map>
#include <stdexcept>

#include "analysis/resampling.h"
#include "sim/disturbances.h"

namespace bis::host {
namespace {

std::string fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

// One configuration's episodes, per scenario: the sums and counts of its
// OK episodes (replications averaged), and whether any was not OK.
struct Cells {
  double value = 0;
  std::vector<double> collisions, efficiency;
  std::vector<int> ok, bad;
};

bool ends_with(const std::string& text, const std::string& suffix) {
  return text.size() >= suffix.size() &&
         text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace

double shown_value(const std::string& name, double value) {
  const bool factor = ends_with(name, "_scale") || ends_with(name, "_factor");
  return factor && value == 0 ? 1.0 : value;
}

std::vector<DegradationRow> degradation_rows(const bis::v1::ResultFile& result,
                                             const std::string& name,
                                             int resamples, uint64_t seed) {
  const auto& names = disturbance_names();
  const auto at = std::find(names.begin(), names.end(), name);
  if (at == names.end())
    throw std::invalid_argument("degradation: no disturbance '" + name + "'");
  const size_t field = static_cast<size_t>(at - names.begin());
  const int S = result.scenarios_size();
  std::map<std::string, int> scenario_index;
  for (int s = 0; s < S; ++s) scenario_index[result.scenarios(s)] = s;

  // Rows in first-appearance order of (robot, method); in each, one Cells
  // per configuration.
  std::vector<DegradationRow> rows;
  std::vector<std::vector<Cells>> cells;
  std::map<std::pair<std::string, std::string>, size_t> row_of;
  std::vector<std::pair<size_t, size_t>> where(result.configurations_size());
  for (int c = 0; c < result.configurations_size(); ++c) {
    const auto& cfg = result.configurations(c);
    const auto key = std::make_pair(cfg.robot(), cfg.controller_label());
    auto it = row_of.find(key);
    if (it == row_of.end()) {
      it = row_of.emplace(key, rows.size()).first;
      rows.push_back({cfg.robot(), cfg.controller_label(), name});
      cells.emplace_back();
    }
    Cells cell;
    cell.value = disturbance_values(cfg.disturbances())[field];
    cell.collisions.assign(S, 0);
    cell.efficiency.assign(S, 0);
    cell.ok.assign(S, 0);
    cell.bad.assign(S, 0);
    where[c] = {it->second, cells[it->second].size()};
    cells[it->second].push_back(std::move(cell));
  }
  for (const auto& e : result.episodes()) {
    if (e.configuration() >= where.size()) continue;
    const auto s = scenario_index.find(e.scenario());
    if (s == scenario_index.end()) continue;
    Cells& cell =
        cells[where[e.configuration()].first][where[e.configuration()].second];
    if (e.status() != bis::v1::Episode::OK) {
      ++cell.bad[s->second];
      continue;
    }
    cell.collisions[s->second] += e.metrics().collisions();
    cell.efficiency[s->second] += e.metrics().efficiency();
    ++cell.ok[s->second];
  }

  const std::vector<double> w = bootstrap_weights(S, resamples, seed);
  for (size_t r = 0; r < rows.size(); ++r) {
    auto& list = cells[r];
    std::stable_sort(
        list.begin(), list.end(),
        [](const Cells& a, const Cells& b) { return a.value < b.value; });
    if (list.empty() || list.front().value != 0)
      throw std::invalid_argument(
          "degradation: " + rows[r].robot + "/" + rows[r].method +
          " has no configuration without " + name + " to compare with");
    // Only the scenarios where every value ran: a failed episode must not
    // be read as a collision-free one, nor pair with another scenario.
    std::vector<char> use(S, 1);
    for (const auto& c : list)
      for (int s = 0; s < S; ++s) {
        rows[r].failed += c.bad[s];
        if (c.bad[s] > 0 || c.ok[s] == 0) use[s] = 0;
      }
    const int used = static_cast<int>(std::count(use.begin(), use.end(), 1));
    rows[r].scenarios = used;
    // Per scenario means (replications averaged), zero where unused; the
    // resample's mean then divides by the drawn weight of used scenarios.
    auto means = [&](const Cells& c, const std::vector<double>& sum) {
      std::vector<double> m(S, 0);
      for (int s = 0; s < S; ++s)
        if (use[s]) m[s] = sum[s] / c.ok[s];
      return m;
    };
    const std::vector<double> base = means(list[0], list[0].collisions);
    for (const auto& c : list) {
      DegradationLevel level;
      level.value = c.value;
      const std::vector<double> coll = means(c, c.collisions);
      const std::vector<double> eff = means(c, c.efficiency);
      for (int s = 0; s < S; ++s) {
        level.collisions += coll[s];
        level.increase += coll[s] - base[s];
        level.efficiency += eff[s];
      }
      if (used > 0) {
        level.collisions /= used;
        level.increase /= used;
        level.efficiency /= used;
        std::vector<double> a, d;
        for (int k = 0; k < resamples; ++k) {
          double sa = 0, sd = 0, n = 0;
          for (int s = 0; s < S; ++s) {
            const double ws = w[static_cast<size_t>(k) * S + s] * use[s];
            sa += ws * coll[s];
            sd += ws * (coll[s] - base[s]);
            n += ws;
          }
          // A resample that drew no used scenario says nothing.
          if (n == 0) continue;
          a.push_back(sa / n);
          d.push_back(sd / n);
        }
        if (!a.empty()) {
          level.collisions_ci = percentile_interval(a, 0.95);
          level.increase_ci = percentile_interval(d, 0.95);
        }
      }
      rows[r].levels.push_back(level);
    }
  }
  return rows;
}

std::string degradation_markdown(const std::vector<DegradationRow>& rows) {
  std::string out;
  for (size_t i = 0; i < rows.size();) {
    const std::string& name = rows[i].disturbance;
    size_t end = i;
    while (end < rows.size() && rows[end].disturbance == name) ++end;
    out += "\n#### `" + name + "`\n\n| model | method |";
    std::string rule = "|---|---|";
    for (const auto& l : rows[i].levels) {
      const double v = shown_value(name, l.value);
      out += " " + fixed(v, v == static_cast<int>(v) ? 0 : 2) +
             (l.value == 0 ? " (off)" : "") + " |";
      rule += "---|";
    }
    out += " increase at the largest | goals per episode |\n" + rule +
           "---|---|\n";
    for (size_t r = i; r < end; ++r) {
      const auto& row = rows[r];
      out += "| " + row.robot + " | " + row.method + " |";
      for (const auto& l : row.levels)
        out += " " + fixed(l.collisions, 2) + " [" +
               fixed(l.collisions_ci.lo, 2) + ", " +
               fixed(l.collisions_ci.hi, 2) + "] |";
      const auto& last = row.levels.back();
      out += " " + fixed(last.increase, 2) + " [" +
             fixed(last.increase_ci.lo, 2) + ", " +
             fixed(last.increase_ci.hi, 2) + "] | " +
             fixed(row.levels.front().efficiency, 2) + " to " +
             fixed(last.efficiency, 2) + " |";
      if (row.failed > 0)
        out += " (" + std::to_string(row.failed) + " episodes failed)";
      out += "\n";
    }
    i = end;
  }
  return out;
}

}  // namespace bis::host
