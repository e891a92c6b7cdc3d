#include "analysis/equal_safety.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "analysis/hybrid_score.h"
#include "analysis/method_points.h"
#include "analysis/resampling.h"

namespace bis::host {
namespace {

// A null score in the per-resample tables, as in analyze_uncertainty: below
// every real score, and equal to another null.
constexpr double kNull = -std::numeric_limits<double>::infinity();

void check(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("analyze_equal_safety: " + what);
}

// Validates like analyze_uncertainty and returns the scenario count (1
// notional scenario without configurations: everything is null then).
int validate(const ModelSamples& samples,
             const std::vector<BaselinePair>& pairs,
             const UncertaintyOptions& options,
             const std::vector<double>& thresholds) {
  check(options.resamples >= 1, "resamples must be >= 1");
  check(options.level > 0 && options.level < 1, "level must be in (0, 1)");
  for (double t : thresholds)
    check(std::isfinite(t) && t > 0, "thresholds must be finite and > 0");
  const size_t n = samples.method_of.size();
  check(samples.complete.size() == n && samples.efficiency.size() == n &&
            samples.collisions.size() == n,
        "per-configuration vectors differ in length");
  const int methods = static_cast<int>(samples.methods.size());
  const size_t scenarios = n == 0 ? 1 : samples.efficiency[0].size();
  check(scenarios >= 1, "no scenarios");
  for (size_t c = 0; c < n; ++c) {
    check(samples.method_of[c] >= 0 && samples.method_of[c] < methods,
          "method_of[" + std::to_string(c) + "] is out of range");
    for (const auto* table : {&samples.efficiency, &samples.collisions}) {
      check((*table)[c].size() == scenarios,
            "configuration " + std::to_string(c) +
                " has rows of different lengths");
      for (double x : (*table)[c])
        check(std::isfinite(x),
              "configuration " + std::to_string(c) + " has a non-finite cell");
    }
  }
  for (const auto& p : pairs)
    check(p.method >= 0 && p.method < methods && p.baseline >= 0 &&
              p.baseline < methods,
          "a pair's method index is out of range");
  return static_cast<int>(scenarios);
}

// A side's score over the resamples: its interval over the non-null ones
// and its null fraction. `values` is reordered.
ThresholdScore side(std::optional<double> score, std::vector<double> values,
                    double level) {
  ThresholdScore out;
  out.score = score;
  const size_t all = values.size();
  values.erase(std::remove(values.begin(), values.end(), kNull), values.end());
  out.p_null =
      static_cast<double>(all - values.size()) / static_cast<double>(all);
  if (!values.empty()) out.interval = percentile_interval(values, level);
  return out;
}

EqualSafetyVerdict verdict_of(const ThresholdComparison& tc) {
  const bool m = tc.method.score.has_value(), b = tc.baseline.score.has_value();
  if (m && !b) return EqualSafetyVerdict::kOnlyMethod;
  if (!m && b) return EqualSafetyVerdict::kOnlyBaseline;
  const std::optional<Interval>& iv = tc.delta_interval;
  if (!m || !iv) return EqualSafetyVerdict::kUndefined;
  if (iv->lo > 0) return EqualSafetyVerdict::kImproves;
  if (iv->hi < 0) return EqualSafetyVerdict::kWorse;
  return EqualSafetyVerdict::kWithinNoise;
}

}  // namespace

const std::vector<double>& equal_safety_thresholds() {
  static const std::vector<double> thresholds = {kBisCollisionThreshold, 0.1,
                                                 0.2, 0.5};
  return thresholds;
}

const char* equal_safety_verdict_text(EqualSafetyVerdict verdict) {
  switch (verdict) {
    case EqualSafetyVerdict::kImproves:
      return "improves";
    case EqualSafetyVerdict::kWithinNoise:
      return "within noise";
    case EqualSafetyVerdict::kWorse:
      return "worse";
    case EqualSafetyVerdict::kOnlyMethod:
      return "only the method qualifies";
    case EqualSafetyVerdict::kOnlyBaseline:
      return "only the baseline qualifies";
    case EqualSafetyVerdict::kUndefined:
      break;
  }
  return "undefined";
}

bool declares_baselines(const bis::v1::ResultFile& result) {
  for (const auto& c : result.configurations())
    if (!c.baseline().empty()) return true;
  return false;
}

std::vector<BaselinePair> baseline_pairs(const bis::v1::ResultFile& result,
                                         const ModelSamples& samples) {
  auto index = [&](const std::string& name) {
    const auto it =
        std::find(samples.methods.begin(), samples.methods.end(), name);
    return it == samples.methods.end()
               ? -1
               : static_cast<int>(it - samples.methods.begin());
  };
  std::vector<BaselinePair> pairs;
  for (const auto& c : result.configurations()) {
    if (c.robot() != samples.robot || c.baseline().empty()) continue;
    const BaselinePair p{index(method_label(c)), index(c.baseline())};
    if (p.method < 0 || p.baseline < 0 || p.method == p.baseline) continue;
    const bool seen = std::any_of(pairs.begin(), pairs.end(), [&](auto& q) {
      return q.method == p.method && q.baseline == p.baseline;
    });
    if (!seen) pairs.push_back(p);
  }
  return pairs;
}

ModelEqualSafety analyze_equal_safety(const ModelSamples& samples,
                                      const std::vector<BaselinePair>& pairs,
                                      const UncertaintyOptions& options,
                                      const std::vector<double>& thresholds) {
  const int S = validate(samples, pairs, options, thresholds);
  const int R = options.resamples;
  const int T = static_cast<int>(thresholds.size());
  ModelEqualSafety out;
  out.robot = samples.robot;
  out.resamples = R;
  out.thresholds = thresholds;
  if (pairs.empty()) return out;

  // Only the methods of some pair are scored, on only their configurations:
  // a configuration's mean does not depend on which others are in the table,
  // so the means are those analyze_uncertainty computes, bit for bit.
  std::vector<int> slot(samples.methods.size(), -1);  // method -> scored k
  int K = 0;
  for (const auto& p : pairs)
    for (int m : {p.method, p.baseline})
      if (slot[m] < 0) slot[m] = K++;
  std::vector<std::vector<double>> eff_rows, coll_rows;
  std::vector<std::vector<TradeoffPoint>> points(K);
  for (size_t c = 0; c < samples.method_of.size(); ++c) {
    const int k = slot[samples.method_of[c]];
    if (k < 0) continue;
    TradeoffPoint p;
    p.configuration = static_cast<int>(eff_rows.size());  // column index
    p.episodes = 1;
    p.failed = samples.complete[c] ? 0 : 1;  // only complete ones qualify
    points[k].push_back(p);
    eff_rows.push_back(samples.efficiency[c]);
    coll_rows.push_back(samples.collisions[c]);
  }
  const int C = static_cast<int>(eff_rows.size());
  const std::vector<double> eff = scenario_major(eff_rows, S);
  const std::vector<double> coll = scenario_major(coll_rows, S);
  std::vector<double> mean_eff(C), mean_coll(C);

  // score[(k * T + t)] of every scored method at every threshold under one
  // weight vector. Safety only breaks ties between equal efficiencies, so
  // it does not change a score and is left at 0.
  auto scores = [&](const double* w, double* score) {
    weighted_column_means(w, S, C, S, eff.data(), mean_eff.data());
    weighted_column_means(w, S, C, S, coll.data(), mean_coll.data());
    for (int k = 0; k < K; ++k) {
      for (auto& p : points[k]) {
        p.efficiency = mean_eff[p.configuration];
        p.collisions = mean_coll[p.configuration];
      }
      for (int t = 0; t < T; ++t)
        score[k * T + t] =
            hybrid_score_below(points[k], thresholds[t]).value.value_or(kNull);
    }
  };

  // Point estimates: all weights 1, the same code as the resamples.
  const std::vector<double> ones(S, 1.0);
  std::vector<double> point(static_cast<size_t>(K) * T);
  scores(ones.data(), point.data());
  // Every resample: analyze_uncertainty's, drawn again from the same seed.
  const std::vector<double> weights = bootstrap_weights(S, R, options.seed);
  std::vector<double> boot(static_cast<size_t>(R) * K * T);
  for (int r = 0; r < R; ++r)
    scores(weights.data() + static_cast<size_t>(r) * S,
           boot.data() + static_cast<size_t>(r) * K * T);

  auto value = [](double v) {
    return v == kNull ? std::nullopt : std::optional<double>(v);
  };
  std::vector<double> a(R), b(R), delta;
  delta.reserve(R);
  for (const auto& p : pairs) {
    PairComparison pc;
    pc.method = samples.methods[p.method];
    pc.baseline = samples.methods[p.baseline];
    pc.indices = p;
    const int km = slot[p.method], kb = slot[p.baseline];
    for (int t = 0; t < T; ++t) {
      ThresholdComparison tc;
      tc.threshold = thresholds[t];
      delta.clear();
      double wins = 0;
      for (int r = 0; r < R; ++r) {
        const double* s = boot.data() + static_cast<size_t>(r) * K * T;
        a[r] = s[km * T + t];
        b[r] = s[kb * T + t];
        // The same sum as analyze_uncertainty's probability of improvement.
        wins += a[r] > b[r] ? 1.0 : a[r] == b[r] ? 0.5 : 0.0;
        if (a[r] != kNull && b[r] != kNull) delta.push_back(a[r] - b[r]);
      }
      tc.p_improvement = wins / R;
      tc.delta_resamples = static_cast<int>(delta.size());
      if (!delta.empty())
        tc.delta_interval = percentile_interval(delta, options.level);
      tc.method = side(value(point[km * T + t]), a, options.level);
      tc.baseline = side(value(point[kb * T + t]), b, options.level);
      if (tc.method.score && tc.baseline.score) {
        tc.delta = *tc.method.score - *tc.baseline.score;
        if (*tc.baseline.score != 0)
          tc.relative = *tc.delta / *tc.baseline.score;
      }
      tc.verdict = verdict_of(tc);
      pc.thresholds.push_back(tc);
    }
    out.pairs.push_back(std::move(pc));
  }
  return out;
}

ModelEqualSafety model_equal_safety(const bis::v1::ResultFile& result,
                                    const std::string& robot,
                                    const ModelSamples* samples,
                                    const UncertaintyOptions& options) {
  if (samples == nullptr) {
    ModelEqualSafety out;
    out.robot = robot;
    out.thresholds = equal_safety_thresholds();
    return out;
  }
  return analyze_equal_safety(*samples, baseline_pairs(result, *samples),
                              options);
}

}  // namespace bis::host
