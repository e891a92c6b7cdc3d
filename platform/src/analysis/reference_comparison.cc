#include "analysis/reference_comparison.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>

#include "io/proto_io.h"

namespace bis::host {
namespace {

// Splits one CSV line; the reference tables hold no quoted fields, and a
// quote is refused rather than misread.
std::vector<std::string> split_csv(std::string line, const std::string& where) {
  if (!line.empty() && line.back() == '\r') line.pop_back();  // CRLF files
  if (line.find('"') != std::string::npos)
    throw FileError(where + ": expected unquoted fields");
  std::vector<std::string> out;
  std::stringstream in(line);
  std::string cell;
  while (std::getline(in, cell, ',')) out.push_back(cell);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

double parse_number(const std::string& text, const std::string& where) {
  size_t used = 0;
  double v = 0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size() || !std::isfinite(v))
    throw FileError(where + ": expected a finite number, got '" + text + "'");
  return v;
}

std::vector<double> ranks(const std::vector<double>& x) {
  std::vector<size_t> order(x.size());
  std::iota(order.begin(), order.end(), size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return x[a] < x[b]; });
  std::vector<double> r(x.size());
  for (size_t i = 0; i < order.size();) {
    size_t j = i;
    while (j + 1 < order.size() && x[order[j + 1]] == x[order[i]]) ++j;
    const double average = 0.5 * static_cast<double>(i + j) + 1.0;
    for (size_t k = i; k <= j; ++k) r[order[k]] = average;
    i = j + 1;
  }
  return r;
}

double pearson(const std::vector<double>& x, const std::vector<double>& y) {
  const double n = static_cast<double>(x.size());
  const double mx = std::accumulate(x.begin(), x.end(), 0.0) / n;
  const double my = std::accumulate(y.begin(), y.end(), 0.0) / n;
  double sxy = 0, sxx = 0, syy = 0;
  for (size_t i = 0; i < x.size(); ++i) {
    sxy += (x[i] - mx) * (y[i] - my);
    sxx += (x[i] - mx) * (x[i] - mx);
    syy += (y[i] - my) * (y[i] - my);
  }
  if (sxx <= 0 || syy <= 0) return 0;
  return sxy / std::sqrt(sxx * syy);
}

}  // namespace

double spearman(const std::vector<double>& x, const std::vector<double>& y) {
  if (x.size() != y.size() || x.size() < 2) return 0;
  return pearson(ranks(x), ranks(y));
}

std::vector<ReferenceRow> read_reference_csv(
    const std::filesystem::path& path) {
  std::istringstream in(read_file_bounded(path, kMaxInputBytes));
  const std::string file = path.string();
  std::string line;
  if (!std::getline(in, line)) throw FileError(file + ": expected a header");
  const std::vector<std::string> header = split_csv(line, file + ":1");
  auto column = [&](const std::string& name) {
    const auto it = std::find(header.begin(), header.end(), name);
    if (it == header.end())
      throw FileError(file + ":1: expected a column '" + name + "'");
    return static_cast<size_t>(it - header.begin());
  };
  const size_t robot = column("robot"), controller = column("controller"),
               efficiency = column("efficiency"),
               collisions = column("collisions"), safety = column("safety");
  std::vector<ReferenceRow> rows;
  for (int number = 2; std::getline(in, line); ++number) {
    if (line.empty()) continue;
    const std::string where = file + ":" + std::to_string(number);
    const auto cells = split_csv(line, where);
    if (cells.size() != header.size())
      throw FileError(where + ": expected " + std::to_string(header.size()) +
                      " fields, got " + std::to_string(cells.size()));
    ReferenceRow row;
    row.robot = cells[robot];
    row.controller = cells[controller];
    for (size_t c = 0; c < header.size(); ++c) {
      const std::string at = where + ": " + header[c];
      if (c == robot || c == controller) continue;
      if (c == efficiency) {
        row.efficiency = parse_number(cells[c], at);
      } else if (c == collisions) {
        row.collisions = parse_number(cells[c], at);
      } else if (c == safety) {
        row.safety = parse_number(cells[c], at);
      } else if (!cells[c].empty()) {
        row.params[header[c]] = parse_number(cells[c], at);
      }
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

std::vector<MethodAgreement> compare_with_reference(
    const bis::v1::ResultFile& result,
    const std::vector<ReferenceRow>& reference) {
  std::vector<const bis::v1::Aggregate*> aggregate_of(
      result.configurations_size(), nullptr);
  for (const auto& a : result.aggregates())
    if (a.configuration() < aggregate_of.size())
      aggregate_of[a.configuration()] = &a;
  auto matches = [](const bis::v1::Configuration& c, const ReferenceRow& r) {
    if (c.robot() != r.robot || c.controller() != r.controller) return false;
    for (const auto& param : r.params) {
      const auto it = std::find_if(c.controller_params().begin(),
                                   c.controller_params().end(),
                                   [&](const bis::v1::ParamValue& p) {
                                     return p.name() == param.first;
                                   });
      if (it == c.controller_params().end() || it->value() != param.second)
        return false;
    }
    return true;
  };
  // Per configuration and replication: sums of efficiency and collisions
  // over its OK episodes and their count, for the noise estimate.
  const int reps = static_cast<int>(std::max(1u, result.replications()));
  struct RunSums {
    double efficiency = 0, collisions = 0;
    int episodes = 0;
  };
  std::vector<std::vector<RunSums>> runs(result.configurations_size(),
                                         std::vector<RunSums>(reps));
  for (const auto& e : result.episodes()) {
    if (e.status() != bis::v1::Episode::OK ||
        e.configuration() >= runs.size() ||
        e.replication() >= static_cast<uint32_t>(reps))
      continue;
    RunSums& r = runs[e.configuration()][e.replication()];
    r.efficiency += e.metrics().efficiency();
    r.collisions += e.metrics().collisions();
    ++r.episodes;
  }
  // E|d| for noise alone (see MethodAgreement::efficiency_noise).
  auto noise = [&](int c, bool efficiency) {
    if (reps < 2) return 0.0;
    std::vector<double> means;
    for (const auto& r : runs[c])
      if (r.episodes > 0)
        means.push_back((efficiency ? r.efficiency : r.collisions) /
                        r.episodes);
    if (means.size() < 2) return 0.0;
    const double n = static_cast<double>(means.size());
    const double mean = std::accumulate(means.begin(), means.end(), 0.0) / n;
    double ss = 0;
    for (double m : means) ss += (m - mean) * (m - mean);
    const double one_run_var = ss / (n - 1);
    return std::sqrt(2.0 / M_PI) * std::sqrt(one_run_var * (1.0 + 1.0 / n));
  };
  struct Pairs {
    MethodAgreement agreement;
    std::vector<double> ours_e, ref_e, ours_c, ref_c, noise_e, noise_c;
  };
  std::vector<Pairs> methods;
  for (const auto& row : reference) {
    auto it = std::find_if(methods.begin(), methods.end(), [&](const Pairs& m) {
      return m.agreement.robot == row.robot &&
             m.agreement.controller == row.controller;
    });
    if (it == methods.end()) {
      methods.push_back({});
      it = methods.end() - 1;
      it->agreement.robot = row.robot;
      it->agreement.controller = row.controller;
    }
    const bis::v1::Aggregate* found = nullptr;
    int found_index = -1;
    for (int c = 0; c < result.configurations_size() && !found; ++c)
      if (aggregate_of[c] && aggregate_of[c]->episodes() > 0 &&
          matches(result.configurations(c), row)) {
        found = aggregate_of[c];
        found_index = c;
      }
    if (found == nullptr) {
      ++it->agreement.only_reference;
      continue;
    }
    it->ours_e.push_back(found->mean().efficiency());
    it->ref_e.push_back(row.efficiency);
    it->ours_c.push_back(found->mean().collisions());
    it->ref_c.push_back(row.collisions);
    it->noise_e.push_back(noise(found_index, true));
    it->noise_c.push_back(noise(found_index, false));
  }
  std::vector<MethodAgreement> out;
  for (auto& m : methods) {
    MethodAgreement& a = m.agreement;
    const size_t n = m.ours_e.size();
    a.matched = static_cast<int>(n);
    for (size_t i = 0; i < n; ++i) {
      a.efficiency_mad += std::abs(m.ours_e[i] - m.ref_e[i]) / n;
      a.collisions_mad += std::abs(m.ours_c[i] - m.ref_c[i]) / n;
      a.efficiency_bias += (m.ours_e[i] - m.ref_e[i]) / n;
      a.collisions_bias += (m.ours_c[i] - m.ref_c[i]) / n;
      a.efficiency_noise += m.noise_e[i] / n;
      a.collisions_noise += m.noise_c[i] / n;
    }
    a.efficiency_spearman = spearman(m.ours_e, m.ref_e);
    if (n > 0) {
      std::vector<size_t> order(n);
      std::iota(order.begin(), order.end(), size_t{0});
      std::stable_sort(order.begin(), order.end(), [&](size_t x, size_t y) {
        return m.ref_c[x] > m.ref_c[y];
      });
      const size_t top = std::max<size_t>(1, n / 4);
      for (size_t i = 0; i < top; ++i)
        a.collisions_bias_aggressive +=
            (m.ours_c[order[i]] - m.ref_c[order[i]]) / top;
    }
    out.push_back(a);
  }
  return out;
}

}  // namespace bis::host
