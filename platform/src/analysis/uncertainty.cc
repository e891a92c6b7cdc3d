#include "analysis/uncertainty.h"

#include <algorithm>
#include <boost/random/mersenne_twister.hpp>
#include <boost/random/uniform_int_distribution.hpp>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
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

// What every phase of analyze_uncertainty reads: the sizes (S scenarios,
// C configurations, M methods, R resamples), the tables, and the methods'
// points, which each phase refills for its weight vectors.
struct Model {
  const ModelSamples& samples;
  const UncertaintyOptions& options;
  int S = 0, C = 0, M = 0, R = 0;
  Tables data;
  std::vector<std::vector<TradeoffPoint>> points;
  // The configurations the efficiency-safety correlation runs over: the
  // complete ones.
  std::vector<int> complete;
};

Model prepare(const ModelSamples& samples, const UncertaintyOptions& options) {
  Model m{samples, options};
  m.S = validate(samples, options);
  m.C = static_cast<int>(samples.method_of.size());
  m.M = static_cast<int>(samples.methods.size());
  m.R = options.resamples;
  m.data = tables(samples, m.S);
  m.points = method_points(samples);
  for (int c = 0; c < m.C; ++c)
    if (samples.complete[c]) m.complete.push_back(c);
  return m;
}

// Method m's hybrid score under `means`.
HybridScore method_score(Model& model, int m, const Means& means) {
  fill(model.points[m], means.efficiency.data(), means.collisions.data(),
       means.safety.data());
  return hybrid_score(model.points[m], HybridRule::kBis);
}

// Phase 1, the point estimates: every configuration's means, every
// method's hybrid score and the correlation on all scenarios, all weights
// 1, through the same code as the resamples.
void estimate_points(Model& model, ModelUncertainty* out) {
  const ModelSamples& samples = model.samples;
  Means means(model.C);
  const std::vector<double> ones(model.S, 1.0);
  weighted_means(ones.data(), model.S, model.data, means);
  out->configurations.resize(model.C);
  for (int c = 0; c < model.C; ++c) {
    auto& cu = out->configurations[c];
    cu.method = samples.method_of[c];
    cu.configuration = samples.configuration[c];
    cu.complete = samples.complete[c];
    cu.efficiency = means.efficiency[c];
    cu.collisions = means.collisions[c];
    cu.safety = means.safety[c];
  }
  out->methods.resize(model.M);
  for (int m = 0; m < model.M; ++m) {
    out->methods[m].method = samples.methods[m];
    const HybridScore hs = method_score(model, m, means);
    out->methods[m].score = hs.value;
    out->methods[m].score_configuration = hs.configuration;
  }
  out->efficiency_safety_correlation =
      pearson(means.efficiency.data(), means.safety.data(), model.complete);
}

// The resamples as multiplicities, drawn once for the whole model (S
// scenario indices per resample, in resample order; bootstrap_weights,
// which the equal-safety comparison draws too, to be paired with these)
// and kept both resample-major, [r * S + s], and scenario-major,
// [s * R + r].
struct Resamples {
  std::vector<double> by_resample, by_scenario;
};

// Phase 2: the draws.
Resamples draw_resamples(const Model& model) {
  const int S = model.S, R = model.R;
  Resamples w;
  w.by_resample = bootstrap_weights(S, R, model.options.seed);
  w.by_scenario.resize(w.by_resample.size());
  for (int r = 0; r < R; ++r)
    for (int s = 0; s < S; ++s)
      w.by_scenario[static_cast<size_t>(s) * R + r] =
          w.by_resample[static_cast<size_t>(r) * S + s];
  return w;
}

// Phase 3, the resampled statistics: returns every method's hybrid score in
// every resample, [r * M + m] (kNull for a null score), and sets the
// correlation's interval and P(negative) from the same means. Only the
// scores are kept: a C x R table of means would be megabytes written once
// and read once.
std::vector<double> resample(Model& model, const Resamples& w,
                             ModelUncertainty* out) {
  const int S = model.S, M = model.M, R = model.R;
  Means means(model.C);  // reused for every resample
  std::vector<double> boot_score(static_cast<size_t>(R) * M);
  std::vector<double> boot_correlation;
  boot_correlation.reserve(model.complete.size() >= 3 ? R : 0);
  int negative_correlation = 0;
  for (int r = 0; r < R; ++r) {
    weighted_means(w.by_resample.data() + static_cast<size_t>(r) * S, S,
                   model.data, means);
    for (int m = 0; m < M; ++m)
      boot_score[static_cast<size_t>(r) * M + m] =
          method_score(model, m, means).value.value_or(kNull);
    if (const auto rho = pearson(means.efficiency.data(), means.safety.data(),
                                 model.complete)) {
      boot_correlation.push_back(*rho);
      negative_correlation += *rho < 0;
    }
  }
  out->correlation_resamples = static_cast<int>(boot_correlation.size());
  if (!boot_correlation.empty()) {
    out->p_negative_correlation = static_cast<double>(negative_correlation) /
                                  static_cast<double>(boot_correlation.size());
    out->correlation_interval =
        percentile_interval(boot_correlation, model.options.level);
  }
  return boot_score;
}

// Phase 4, the configuration intervals: each configuration's R resampled
// means again, now vectorised over the resamples (the same sums in the same
// scenario order, so the same means the scores were computed from).
void configuration_intervals(const Model& model, const Resamples& w,
                             ModelUncertainty* out) {
  const int S = model.S, C = model.C, R = model.R;
  std::vector<double> scratch(R);
  for (int c = 0; c < C; ++c) {
    auto& cu = out->configurations[c];
    const std::pair<const std::vector<double>*, Interval*> metrics[] = {
        {&model.data.efficiency, &cu.efficiency_interval},
        {&model.data.collisions, &cu.collisions_interval},
        {&model.data.safety, &cu.safety_interval}};
    for (const auto& [table, target] : metrics) {
      std::fill(scratch.begin(), scratch.end(), 0.0);
      for (int s = 0; s < S; ++s) {
        const double x = (*table)[static_cast<size_t>(s) * C + c];
        const double* ws = w.by_scenario.data() + static_cast<size_t>(s) * R;
        for (int r = 0; r < R; ++r) scratch[r] += ws[r] * x;
      }
      for (int r = 0; r < R; ++r) scratch[r] /= S;
      *target = percentile_interval(scratch, model.options.level);
    }
  }
}

// Phase 5, the methods' probabilities from the resampled scores: the
// score's interval over the non-null resamples, P(null), P(best) and the
// pairwise probabilities of improvement. P(best) from integer counts of the
// resamples in which a method is among k tied best, summed as count / k
// once at the end: no error accumulates over thousands of resamples (0.5 +
// 0.25 gives 0.75, not 0.7500000001).
void method_probabilities(const Model& model,
                          const std::vector<double>& boot_score,
                          ModelUncertainty* out) {
  const int M = model.M, R = model.R;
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
  out->p_no_method = static_cast<double>(no_method) / R;
  out->p_improvement.assign(M, std::vector<double>(M, 0.0));
  std::vector<double> scores;
  for (int m = 0; m < M; ++m) {
    auto& mu = out->methods[m];
    scores.clear();
    for (int r = 0; r < R; ++r) {
      const double v = boot_score[static_cast<size_t>(r) * M + m];
      if (v != kNull) scores.push_back(v);
    }
    mu.p_null = static_cast<double>(R - static_cast<int>(scores.size())) / R;
    if (!scores.empty())
      mu.score_interval = percentile_interval(scores, model.options.level);
    double share = 0;
    for (int k = 1; k <= M; ++k)
      share += static_cast<double>(tied_best[m][k]) / k;
    mu.p_best = share / R;
    for (int b = 0; b < M; ++b) out->p_improvement[m][b] = wins[m][b] / R;
  }
}

// Phase 6, the selection-corrected score. Each split is a random
// permutation of the scenarios; its first floor(S/2) form half A, the rest
// half B; each direction chooses on one half and scores on the other.
void held_out_scores(Model& model, ModelUncertainty* out) {
  const int S = model.S, C = model.C, M = model.M;
  const UncertaintyOptions& options = model.options;
  if (S < 2 || options.splits <= 0) return;
  const int half = S / 2;
  const int cases = 2 * options.splits;
  out->held_out_cases = cases;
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
    weighted_means(in_a.data(), half, model.data, on[0]);
    weighted_means(in_b.data(), S - half, model.data, on[1]);
    for (int choose = 0; choose < 2; ++choose) {
      const Means& scored_on = on[1 - choose];
      for (int m = 0; m < M; ++m) {
        const HybridScore hs = method_score(model, m, on[choose]);
        if (!hs.value) continue;
        held_eff[m].push_back(scored_on.efficiency[hs.configuration]);
        held_coll[m] += scored_on.collisions[hs.configuration];
      }
    }
  }
  for (int m = 0; m < M; ++m) {
    auto& mu = out->methods[m];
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
  Model model = prepare(samples, options);
  ModelUncertainty out;
  out.robot = samples.robot;
  out.scenarios = model.C == 0 ? 0 : model.S;
  out.resamples = model.R;
  estimate_points(model, &out);
  const Resamples resamples = draw_resamples(model);
  const std::vector<double> scores = resample(model, resamples, &out);
  configuration_intervals(model, resamples, &out);
  method_probabilities(model, scores, &out);
  held_out_scores(model, &out);
  return out;
}

}  // namespace bis::host
