#include "analysis/uncertainty.h"

#include <algorithm>
#include <boost/random/mersenne_twister.hpp>
#include <boost/random/uniform_int_distribution.hpp>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <stdexcept>
#include <tuple>
#include <utility>

#include "analysis/hybrid_score.h"
#include "analysis/method_points.h"
#include "analysis/resampling.h"
#include "sim/random_stream.h"

namespace bis::host {
namespace {

// A null hybrid score in the per-resample tables. The cells are checked to
// be finite, so every real score is above it, and two nulls compare equal:
// exactly the ordering the probabilities are defined with.
constexpr double kNull = -std::numeric_limits<double>::infinity();

// The splits draw from their own stream, so changing the number of
// resamples leaves the splits as they were (and the other way round).
constexpr uint64_t kSplitStream = 0x5eed5b1175ull;

void check(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("analyze_uncertainty: " + what);
}

// Validates `samples` and returns the scenario count.
int validate(const ModelSamples& samples, const UncertaintyOptions& options) {
  check(options.resamples >= 1, "resamples must be >= 1");
  check(options.splits >= 0, "splits must be >= 0");
  check(options.level > 0 && options.level < 1, "level must be in (0, 1)");
  const size_t n = samples.method_of.size();
  check(samples.complete.size() == n && samples.configuration.size() == n &&
            samples.efficiency.size() == n && samples.collisions.size() == n &&
            samples.safety.size() == n,
        "per-configuration vectors differ in length");
  const int methods = static_cast<int>(samples.methods.size());
  // With no configurations there is nothing to resample; one notional
  // scenario keeps the code paths the same (every method is null).
  size_t scenarios = n == 0 ? 1 : samples.efficiency[0].size();
  for (size_t c = 0; c < n; ++c) {
    check(samples.method_of[c] >= 0 && samples.method_of[c] < methods,
          "method_of[" + std::to_string(c) + "] is out of range");
    for (const auto* table :
         {&samples.efficiency, &samples.collisions, &samples.safety}) {
      const auto& row = (*table)[c];
      check(row.size() == scenarios, "configuration " + std::to_string(c) +
                                         " has " + std::to_string(row.size()) +
                                         " scenarios, not " +
                                         std::to_string(scenarios));
      for (double x : row)
        check(std::isfinite(x),
              "configuration " + std::to_string(c) + " has a non-finite cell");
    }
  }
  check(scenarios >= 1, "no scenarios");
  return static_cast<int>(scenarios);
}

// The three metrics scenario-major, [scenario * C + configuration]: a
// resample's means are then a weighted sum of whole rows, which runs over
// contiguous memory, vectorises, and skips the scenarios a resample did not
// draw (about 37% of them).
struct Tables {
  int configurations = 0;
  int scenarios = 0;
  std::vector<double> efficiency, collisions, safety;
};

Tables tables(const ModelSamples& samples, int scenarios) {
  Tables t;
  t.configurations = static_cast<int>(samples.method_of.size());
  t.scenarios = scenarios;
  t.efficiency = scenario_major(samples.efficiency, scenarios);
  t.collisions = scenario_major(samples.collisions, scenarios);
  t.safety = scenario_major(samples.safety, scenarios);
  return t;
}

// The means of all three metrics under one weight vector (a resample's
// multiplicities or a half's 0/1 indicators).
struct Means {
  std::vector<double> efficiency, collisions, safety;
  explicit Means(int configurations)
      : efficiency(configurations),
        collisions(configurations),
        safety(configurations) {}
};

void weighted_means(const double* w, double divisor, const Tables& t,
                    Means& out) {
  weighted_column_means(w, divisor, t.configurations, t.scenarios,
                        t.efficiency.data(), out.efficiency.data());
  weighted_column_means(w, divisor, t.configurations, t.scenarios,
                        t.collisions.data(), out.collisions.data());
  weighted_column_means(w, divisor, t.configurations, t.scenarios,
                        t.safety.data(), out.safety.data());
}

// The points of each method, built once and refilled for every resample so
// hybrid_score() itself decides (one rule, one tie-break, no allocation).
// TradeoffPoint::configuration holds the index into ModelSamples'
// configurations; `failed` marks an incomplete configuration so that
// qualifies() rejects it.
std::vector<std::vector<TradeoffPoint>> method_points(
    const ModelSamples& samples) {
  std::vector<std::vector<TradeoffPoint>> points(samples.methods.size());
  for (size_t c = 0; c < samples.method_of.size(); ++c) {
    TradeoffPoint p;
    p.configuration = static_cast<int>(c);
    p.episodes = 1;
    p.failed = samples.complete[c] ? 0 : 1;
    points[samples.method_of[c]].push_back(p);
  }
  return points;
}

void fill(std::vector<TradeoffPoint>& points, const double* eff,
          const double* coll, const double* safe) {
  for (auto& p : points) {
    p.efficiency = eff[p.configuration];
    p.collisions = coll[p.configuration];
    p.safety = safe[p.configuration];
  }
}

// The Pearson correlation of x[index[i]] and y[index[i]] over the listed
// entries (see pearson_correlation).
std::optional<double> pearson(const double* x, const double* y,
                              const std::vector<int>& index) {
  const size_t n = index.size();
  if (n < 3) return std::nullopt;
  // Exactly constant data has no correlation; testing equality rather than
  // a zero sum of squares keeps a mean's rounding from passing for spread.
  bool x_varies = false, y_varies = false;
  double sx = 0, sy = 0;
  for (int i : index) {
    x_varies = x_varies || x[i] != x[index[0]];
    y_varies = y_varies || y[i] != y[index[0]];
    sx += x[i];
    sy += y[i];
  }
  if (!x_varies || !y_varies) return std::nullopt;
  const double mx = sx / static_cast<double>(n);
  const double my = sy / static_cast<double>(n);
  double sxy = 0, sxx = 0, syy = 0;
  for (int i : index) {
    const double dx = x[i] - mx, dy = y[i] - my;
    sxy += dx * dy;
    sxx += dx * dx;
    syy += dy * dy;
  }
  if (sxx == 0 || syy == 0) return std::nullopt;
  return std::clamp(sxy / std::sqrt(sxx * syy), -1.0, 1.0);
}

// x0 + frac (x1 - x0), exactly x0 when frac is 0 (type 7's interpolation).
double interpolate(double x0, double x1, double frac) {
  return frac == 0 ? x0 : x0 + frac * (x1 - x0);
}

}  // namespace

std::optional<double> pearson_correlation(const std::vector<double>& x,
                                          const std::vector<double>& y) {
  if (x.size() != y.size())
    throw std::invalid_argument("pearson_correlation: sizes differ");
  std::vector<int> all(x.size());
  std::iota(all.begin(), all.end(), 0);
  return pearson(x.data(), y.data(), all);
}

CorrelationVerdict correlation_verdict(const ModelUncertainty& model) {
  if (!model.correlation_interval) return CorrelationVerdict::kUndefined;
  const Interval& i = *model.correlation_interval;
  if (i.hi < 0) return CorrelationVerdict::kTradeOff;
  if (i.lo > 0) return CorrelationVerdict::kPositive;
  return CorrelationVerdict::kInconclusive;
}

const char* correlation_verdict_text(CorrelationVerdict verdict) {
  switch (verdict) {
    case CorrelationVerdict::kTradeOff:
      return "trade-off (negative correlation)";
    case CorrelationVerdict::kInconclusive:
      return "no significant correlation";
    case CorrelationVerdict::kPositive:
      return "positive correlation";
    case CorrelationVerdict::kUndefined:
      break;
  }
  return "undefined";
}

// It runs for every configuration and metric, so it is worth the care: each
// order statistic is found by nth_element on the part of the vector still
// unordered, and the interpolation neighbour by a scan of the short side
// only (not of the whole rest, as percentile() does).
Interval percentile_interval(std::vector<double>& v, double level) {
  const size_t n = v.size();
  if (n == 0) throw std::invalid_argument("percentile_interval of nothing");
  if (!(level > 0 && level < 1))
    throw std::invalid_argument("percentile_interval: level not in (0, 1)");
  if (n == 1) return {v[0], v[0]};
  // h as percentile() computes it, to the last bit.
  const double h_lo = static_cast<double>(n - 1) * ((1 - level) / 2);
  const double h_hi = static_cast<double>(n - 1) * ((1 + level) / 2);
  const size_t k_lo = static_cast<size_t>(std::floor(h_lo));
  const size_t k_hi = std::min(static_cast<size_t>(std::floor(h_hi)), n - 1);
  // Order statistic k_lo + 1 in place; k_lo is the largest before it.
  const auto first = v.begin();
  std::nth_element(first, first + k_lo + 1, v.end());
  const double lo1 = v[k_lo + 1];
  const double lo0 = *std::max_element(first, first + k_lo + 1);
  Interval out;
  out.lo = interpolate(lo0, lo1, h_lo - static_cast<double>(k_lo));
  // Order statistic k_hi among what lies past k_lo + 1 (all >= lo1), then
  // k_hi + 1 is the least after it. (A narrow interval may have k_hi ==
  // k_lo: then both ends interpolate between the same two statistics.)
  const double frac = h_hi - static_cast<double>(k_hi);
  if (k_hi == k_lo) {
    out.hi = interpolate(lo0, lo1, frac);
    return out;
  }
  if (k_hi > k_lo + 1)
    std::nth_element(first + k_lo + 2, first + k_hi, v.end());
  const double hi0 = v[k_hi];
  const double hi1 = k_hi + 1 < n && frac != 0
                         ? *std::min_element(first + k_hi + 1, v.end())
                         : hi0;
  out.hi = interpolate(hi0, hi1, frac);
  return out;
}

double percentile(std::vector<double>& values, double p) {
  if (values.empty()) throw std::invalid_argument("percentile of nothing");
  p = std::clamp(p, 0.0, 1.0);
  const double h = static_cast<double>(values.size() - 1) * p;
  const size_t lo = static_cast<size_t>(std::floor(h));
  // Selection instead of a sort: two order statistics are all it needs.
  std::nth_element(values.begin(), values.begin() + lo, values.end());
  const double x0 = values[lo];
  const double frac = h - static_cast<double>(lo);
  if (frac == 0 || lo + 1 >= values.size()) return x0;
  // After nth_element everything past lo is >= x0; its least is x[lo + 1].
  const double x1 = *std::min_element(values.begin() + lo + 1, values.end());
  return interpolate(x0, x1, frac);
}

ModelUncertainty analyze_uncertainty(const ModelSamples& samples,
                                     const UncertaintyOptions& options) {
  const int S = validate(samples, options);
  const int C = static_cast<int>(samples.method_of.size());
  const int M = static_cast<int>(samples.methods.size());
  const int R = options.resamples;
  const Tables data = tables(samples, S);
  auto points = method_points(samples);
  Means means(C);  // reused for every weight vector

  ModelUncertainty out;
  out.robot = samples.robot;
  out.scenarios = C == 0 ? 0 : S;
  out.resamples = R;

  // Point estimates: all weights 1, through the same code as the resamples.
  const std::vector<double> ones(S, 1.0);
  weighted_means(ones.data(), S, data, means);
  out.configurations.resize(C);
  for (int c = 0; c < C; ++c) {
    auto& cu = out.configurations[c];
    cu.method = samples.method_of[c];
    cu.configuration = samples.configuration[c];
    cu.complete = samples.complete[c];
    cu.efficiency = means.efficiency[c];
    cu.collisions = means.collisions[c];
    cu.safety = means.safety[c];
  }
  out.methods.resize(M);
  for (int m = 0; m < M; ++m) {
    out.methods[m].method = samples.methods[m];
    fill(points[m], means.efficiency.data(), means.collisions.data(),
         means.safety.data());
    const HybridScore hs = hybrid_score(points[m], HybridRule::kBis);
    out.methods[m].score = hs.value;
    out.methods[m].score_configuration = hs.configuration;
  }
  // The configurations the efficiency-safety correlation runs over.
  std::vector<int> complete;
  for (int c = 0; c < C; ++c)
    if (samples.complete[c]) complete.push_back(c);
  out.efficiency_safety_correlation =
      pearson(means.efficiency.data(), means.safety.data(), complete);

  // The resamples as multiplicities, drawn once for the whole model (S
  // scenario indices per resample, in resample order; bootstrap_weights,
  // which the equal-safety comparison draws too, to be paired with these)
  // and kept both resample-major, [r * S + s], and scenario-major,
  // [s * R + r].
  const std::vector<double> weights = bootstrap_weights(S, R, options.seed);
  std::vector<double> weights_t(weights.size());
  for (int r = 0; r < R; ++r)
    for (int s = 0; s < S; ++s)
      weights_t[static_cast<size_t>(s) * R + r] =
          weights[static_cast<size_t>(r) * S + s];

  // Every method's hybrid score in every resample, [r * M + m]. Only these
  // are kept: a C x R table of means would be megabytes written once and
  // read once. Alongside them, the efficiency-safety correlation of every
  // resample in which it is defined, from the same means.
  std::vector<double> boot_score(static_cast<size_t>(R) * M);
  std::vector<double> boot_correlation;
  boot_correlation.reserve(complete.size() >= 3 ? R : 0);
  int negative_correlation = 0;
  for (int r = 0; r < R; ++r) {
    weighted_means(weights.data() + static_cast<size_t>(r) * S, S, data, means);
    for (int m = 0; m < M; ++m) {
      fill(points[m], means.efficiency.data(), means.collisions.data(),
           means.safety.data());
      const HybridScore hs = hybrid_score(points[m], HybridRule::kBis);
      boot_score[static_cast<size_t>(r) * M + m] = hs.value.value_or(kNull);
    }
    if (const auto rho =
            pearson(means.efficiency.data(), means.safety.data(), complete)) {
      boot_correlation.push_back(*rho);
      negative_correlation += *rho < 0;
    }
  }
  out.correlation_resamples = static_cast<int>(boot_correlation.size());
  if (!boot_correlation.empty()) {
    out.p_negative_correlation = static_cast<double>(negative_correlation) /
                                 static_cast<double>(boot_correlation.size());
    out.correlation_interval =
        percentile_interval(boot_correlation, options.level);
  }

  // Configuration intervals: each configuration's R resampled means again,
  // now vectorised over the resamples (the same sums in the same scenario
  // order, so the same means the scores above were computed from).
  std::vector<double> scratch(R);
  for (int c = 0; c < C; ++c) {
    auto& cu = out.configurations[c];
    const std::pair<const std::vector<double>*, Interval*> metrics[] = {
        {&data.efficiency, &cu.efficiency_interval},
        {&data.collisions, &cu.collisions_interval},
        {&data.safety, &cu.safety_interval}};
    for (const auto& [table, target] : metrics) {
      std::fill(scratch.begin(), scratch.end(), 0.0);
      for (int s = 0; s < S; ++s) {
        const double x = (*table)[static_cast<size_t>(s) * C + c];
        const double* w = weights_t.data() + static_cast<size_t>(s) * R;
        for (int r = 0; r < R; ++r) scratch[r] += w[r] * x;
      }
      for (int r = 0; r < R; ++r) scratch[r] /= S;
      *target = percentile_interval(scratch, options.level);
    }
  }

  // Method scores: interval over the non-null resamples, P(null), P(best),
  // and the pairwise probabilities of improvement.
  // P(best) from integer counts of the resamples in which a method is among
  // k tied best, summed as count / k once at the end: no error accumulates
  // over thousands of resamples (0.5 + 0.25 gives 0.75, not 0.7500000001).
  std::vector<std::vector<int>> tied_best(M, std::vector<int>(M + 1, 0));
  std::vector<std::vector<double>> wins(M, std::vector<double>(M, 0.0));
  int no_method = 0;
  for (int r = 0; r < R; ++r) {
    const double* score = boot_score.data() + static_cast<size_t>(r) * M;
    double best = kNull;
    for (int m = 0; m < M; ++m) best = std::max(best, score[m]);
    if (best == kNull) {
      ++no_method;
    } else {
      int tied = 0;
      for (int m = 0; m < M; ++m) tied += score[m] == best;
      for (int m = 0; m < M; ++m)
        if (score[m] == best) ++tied_best[m][tied];
    }
    for (int a = 0; a < M; ++a)
      for (int b = 0; b < M; ++b)
        wins[a][b] += score[a] > score[b]    ? 1.0
                      : score[a] == score[b] ? 0.5
                                             : 0.0;
  }
  out.p_no_method = static_cast<double>(no_method) / R;
  out.p_improvement.assign(M, std::vector<double>(M, 0.0));
  for (int m = 0; m < M; ++m) {
    auto& mu = out.methods[m];
    scratch.clear();
    for (int r = 0; r < R; ++r) {
      const double v = boot_score[static_cast<size_t>(r) * M + m];
      if (v != kNull) scratch.push_back(v);
    }
    mu.p_null = static_cast<double>(R - static_cast<int>(scratch.size())) / R;
    if (!scratch.empty())
      mu.score_interval = percentile_interval(scratch, options.level);
    double share = 0;
    for (int k = 1; k <= M; ++k)
      share += static_cast<double>(tied_best[m][k]) / k;
    mu.p_best = share / R;
    for (int b = 0; b < M; ++b) out.p_improvement[m][b] = wins[m][b] / R;
  }

  // The selection-corrected score. Each split is a random permutation of
  // the scenarios; its first floor(S/2) form half A, the rest half B.
  if (S >= 2 && options.splits > 0) {
    const int half = S / 2;
    const int cases = 2 * options.splits;
    out.held_out_cases = cases;
    boost::random::mt19937_64 engine(mix64(options.seed ^ kSplitStream));
    std::vector<int> order(S);
    std::vector<double> in_a(S), in_b(S);
    Means on[2] = {Means(C), Means(C)};  // on half A, on half B
    std::vector<std::vector<double>> held_eff(M);
    std::vector<double> held_coll(M, 0.0);
    for (auto& v : held_eff) v.reserve(cases);
    for (int split = 0; split < options.splits; ++split) {
      for (int s = 0; s < S; ++s) order[s] = s;
      // Fisher-Yates with Boost's specified distribution (std::shuffle's
      // algorithm differs between standard libraries).
      for (int i = S - 1; i > 0; --i) {
        boost::random::uniform_int_distribution<int> pick(0, i);
        std::swap(order[i], order[pick(engine)]);
      }
      for (int i = 0; i < S; ++i) {
        in_a[order[i]] = i < half ? 1.0 : 0.0;
        in_b[order[i]] = i < half ? 0.0 : 1.0;
      }
      weighted_means(in_a.data(), half, data, on[0]);
      weighted_means(in_b.data(), S - half, data, on[1]);
      for (int choose = 0; choose < 2; ++choose) {
        const Means& chosen_on = on[choose];
        const Means& scored_on = on[1 - choose];
        for (int m = 0; m < M; ++m) {
          fill(points[m], chosen_on.efficiency.data(),
               chosen_on.collisions.data(), chosen_on.safety.data());
          const HybridScore hs = hybrid_score(points[m], HybridRule::kBis);
          if (!hs.value) continue;
          held_eff[m].push_back(scored_on.efficiency[hs.configuration]);
          held_coll[m] += scored_on.collisions[hs.configuration];
        }
      }
    }
    for (int m = 0; m < M; ++m) {
      auto& mu = out.methods[m];
      auto& v = held_eff[m];
      mu.held_out_p_null =
          static_cast<double>(cases - static_cast<int>(v.size())) / cases;
      if (v.empty()) continue;
      double sum = 0;
      for (double x : v) sum += x;
      mu.held_out_efficiency = sum / static_cast<double>(v.size());
      mu.held_out_collisions = held_coll[m] / static_cast<double>(v.size());
      mu.held_out_interval = percentile_interval(v, options.level);
    }
  }
  return out;
}

std::vector<ModelSamples> model_samples(const bis::v1::ResultFile& result) {
  const int C = result.configurations_size();
  const int S = result.scenarios_size();
  const uint32_t R = result.replications() == 0 ? 1 : result.replications();

  std::map<std::string, int> scenario_index;
  for (int s = 0; s < S; ++s)
    if (!scenario_index.emplace(result.scenarios(s), s).second)
      throw AnalysisError("scenarios[" + std::to_string(s) + "]: \"" +
                          result.scenarios(s) + "\" repeats an earlier name");

  // Sums over OK replications per (configuration, scenario), [c * S + s].
  const size_t cells = static_cast<size_t>(C) * S;
  std::vector<double> sum_eff(cells, 0.0), sum_coll(cells, 0.0),
      sum_safe(cells, 0.0);
  std::vector<uint32_t> ok(cells, 0), seen(cells, 0);
  std::vector<bool> any_failed(C, false);
  // (configuration, scenario, replication) of every episode, to find
  // repeats without a table of all C x S x R slots.
  std::vector<std::tuple<uint32_t, int, uint32_t, int>> keys;
  keys.reserve(result.episodes_size());
  for (int i = 0; i < result.episodes_size(); ++i) {
    const auto& e = result.episodes(i);
    const std::string field = "episodes[" + std::to_string(i) + "]";
    if (e.configuration() >= static_cast<uint32_t>(C))
      throw AnalysisError(
          field + ".configuration: " + std::to_string(e.configuration()) +
          " is out of range (" + std::to_string(C) + " configurations)");
    const auto it = scenario_index.find(e.scenario());
    if (it == scenario_index.end())
      throw AnalysisError(field + ".scenario: \"" + e.scenario() +
                          "\" is not in scenarios");
    if (e.replication() >= R)
      throw AnalysisError(
          field + ".replication: " + std::to_string(e.replication()) +
          " is out of range (" + std::to_string(R) + " replications)");
    keys.emplace_back(e.configuration(), it->second, e.replication(), i);
    const size_t cell = static_cast<size_t>(e.configuration()) * S + it->second;
    ++seen[cell];
    if (e.status() != bis::v1::Episode::OK) {
      any_failed[e.configuration()] = true;
      continue;
    }
    ++ok[cell];
    sum_eff[cell] += e.metrics().efficiency();
    sum_coll[cell] += e.metrics().collisions();
    sum_safe[cell] += e.metrics().safety();
  }
  std::sort(keys.begin(), keys.end());
  for (size_t i = 1; i < keys.size(); ++i) {
    const auto& [c, s, r, index] = keys[i];
    const auto& [pc, ps, pr, pindex] = keys[i - 1];
    if (c == pc && s == ps && r == pr)
      throw AnalysisError("episodes[" + std::to_string(index) +
                          "]: configuration " + std::to_string(c) +
                          ", scenario \"" + result.scenarios(s) +
                          "\", replication " + std::to_string(r) +
                          " repeats episodes[" + std::to_string(pindex) + "]");
  }

  std::vector<ModelSamples> models;
  std::map<std::string, size_t> model_index;
  std::vector<std::map<std::string, int>> method_index;
  for (int c = 0; c < C; ++c) {
    const auto& config = result.configurations(c);
    auto [mit, new_model] = model_index.emplace(config.robot(), models.size());
    if (new_model) {
      models.emplace_back();
      models.back().robot = config.robot();
      method_index.emplace_back();
    }
    ModelSamples& model = models[mit->second];
    const std::string label = method_label(config);
    auto [it, new_method] = method_index[mit->second].emplace(
        label, static_cast<int>(model.methods.size()));
    if (new_method) model.methods.push_back(label);

    const size_t first = static_cast<size_t>(c) * S;
    bool has_data = false, all_present = true;
    for (int s = 0; s < S; ++s) {
      has_data = has_data || ok[first + s] > 0;
      all_present = all_present && seen[first + s] == R;
    }
    if (!has_data) continue;
    model.method_of.push_back(it->second);
    model.complete.push_back(all_present && !any_failed[c]);
    model.configuration.push_back(c);
    auto& eff = model.efficiency.emplace_back(S, 0.0);
    auto& coll = model.collisions.emplace_back(S, 0.0);
    auto& safe = model.safety.emplace_back(S, 0.0);
    for (int s = 0; s < S; ++s) {
      const uint32_t n = ok[first + s];
      if (n == 0) continue;  // no OK replication: the cell stays 0
      eff[s] = sum_eff[first + s] / n;
      coll[s] = sum_coll[first + s] / n;
      safe[s] = sum_safe[first + s] / n;
    }
  }
  return models;
}

}  // namespace bis::host
