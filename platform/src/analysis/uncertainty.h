// How much of the leaderboard is noise: bootstrap intervals of every
// configuration's means, of each method's hybrid score, the probability that
// one method beats another, and a hybrid score corrected for selecting the
// best configuration of a grid on the same data it is scored on.
//
// The unit of resampling is the scenario (the reliable-evaluation practice
// of stratifying by task): a scenario's replications are averaged into one
// cell first, then scenarios are drawn with replacement. Every resample is
// shared by all configurations of a robot model (a paired bootstrap), so
// the comparison between two methods in one resample is on the same
// scenarios; that is what makes the probability of improvement meaningful.
#ifndef BIS_HOST_ANALYSIS_UNCERTAINTY_H_
#define BIS_HOST_ANALYSIS_UNCERTAINTY_H_

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "bis/result.pb.h"

namespace bis::host {

/// Per-scenario data of one robot model: every configuration x every
/// scenario, each cell the mean over that scenario's replications (OK
/// episodes only).
struct ModelSamples {
  /// The robot model (Configuration.robot); informational only.
  std::string robot;
  /// Method names (controller labels, see method_label), in the order their
  /// first configuration appears.
  std::vector<std::string> methods;
  /// Per configuration: index into `methods`.
  std::vector<int> method_of;
  /// Per configuration: every episode it should have exists and is OK.
  /// Only complete configurations may qualify for a hybrid score (as in
  /// qualifies()): a mean over part of the scenarios is not comparable.
  std::vector<bool> complete;
  /// Per configuration: index into ResultFile.configurations, passed
  /// through unchanged (-1 or anything else for hand-made data).
  std::vector<int> configuration;
  /// [configuration][scenario]: the mean efficiency (goals reached),
  /// collision count and safety score over the scenario's replications.
  /// Every row has the same number of scenarios.
  std::vector<std::vector<double>> efficiency, collisions, safety;
};

/// A percentile interval [lo, hi].
struct Interval {
  double lo = 0;
  double hi = 0;
};

struct UncertaintyOptions {
  /// Bootstrap resamples of the scenarios (>= 1).
  int resamples = 2000;
  /// Random half/half splits of the scenarios for the selection-corrected
  /// score (>= 0; each gives two cases, one per direction).
  int splits = 200;
  /// Coverage of every interval, in (0, 1): the interval runs from the
  /// (1 - level) / 2 to the (1 + level) / 2 percentile.
  double level = 0.95;
  /// Seeds the resamples and the splits; the same seed and samples give
  /// the same result on every platform.
  uint64_t seed = 1;
};

/// One configuration's means over all scenarios and their intervals.
struct ConfigurationUncertainty {
  int method = -1;         // index into ModelSamples::methods
  int configuration = -1;  // ModelSamples::configuration, passed through
  bool complete = false;   // ModelSamples::complete
  /// Means over the scenarios (the point estimates).
  double efficiency = 0, collisions = 0, safety = 0;
  /// Percentile bootstrap intervals of those means.
  Interval efficiency_interval, collisions_interval, safety_interval;
};

/// One method's hybrid score and how far it can be trusted.
struct MethodUncertainty {
  std::string method;  // ModelSamples::methods entry
  /// The hybrid score (HybridRule::kBis) on all scenarios; empty when no
  /// configuration qualifies. This is the leaderboard's number.
  std::optional<double> score;
  /// Index into ModelSamples' configurations of the configuration behind
  /// `score`; -1 when it is empty.
  int score_configuration = -1;
  /// Percentile interval of the hybrid score over the resamples in which it
  /// is non-null; empty when it is null in all of them.
  std::optional<Interval> score_interval;
  /// Fraction of resamples in which the hybrid score is null.
  double p_null = 0;
  /// Fraction of resamples in which this method's hybrid score is the
  /// largest of the model's methods (null is below every value; k methods
  /// tied for the largest get 1/k each; a resample where all are null gives
  /// no one a share). Summed over methods: 1 - ModelUncertainty::p_no_method.
  double p_best = 0;

  /// The selection-corrected score: over every (split, direction) case,
  /// the configuration is chosen by the hybrid rule on one half of the
  /// scenarios and scored on the other. A max over a grid, scored on the
  /// data it was chosen on, is biased upward (the winner's curse); this is
  /// not. Mean held-out efficiency over the cases where a configuration
  /// qualified on the choosing half; empty when it never did.
  std::optional<double> held_out_efficiency;
  /// Percentile interval of the held-out efficiency over those cases. It
  /// shows the spread over splits, not a confidence interval.
  std::optional<Interval> held_out_interval;
  /// Fraction of cases in which no configuration qualified on the choosing
  /// half (1 when there are no cases).
  double held_out_p_null = 1;
  /// Mean held-out collisions per episode of the chosen configurations:
  /// whether the choice stays below the threshold on unseen scenarios.
  std::optional<double> held_out_collisions;
};

/// The uncertainty analysis of one robot model.
struct ModelUncertainty {
  std::string robot;  // ModelSamples::robot
  int scenarios = 0;  // scenarios per configuration (S); 0 with none
  int resamples = 0;  // bootstrap resamples used
  /// (split, direction) cases of the selection-corrected score: 2 x splits,
  /// or 0 when there are fewer than 2 scenarios to split.
  int held_out_cases = 0;
  /// In ModelSamples' configuration order.
  std::vector<ConfigurationUncertainty> configurations;
  /// In ModelSamples::methods order.
  std::vector<MethodUncertainty> methods;
  /// [a][b]: the probability of improvement of method a over method b,
  /// P(score_a > score_b) + 0.5 P(score_a == score_b) over the resamples,
  /// null below every value and two nulls equal. [a][b] + [b][a] = 1 and
  /// the diagonal is 0.5.
  std::vector<std::vector<double>> p_improvement;
  /// Fraction of resamples in which every method's hybrid score is null.
  double p_no_method = 0;

  /// Whether efficiency and safety trade off across the model's
  /// configurations. The paper finds that with a passive human the more
  /// efficient configurations are the less safe, and that with an
  /// interactive human (who reacts to the robot; efficiency counts robot and
  /// human goals) efficiency "is no longer negatively correlated" with
  /// safety; these fields test that with the bootstrap's uncertainty.
  ///
  /// The Pearson correlation, over the complete configurations (only those
  /// have means over every scenario), between mean efficiency and mean
  /// safety score. The safety score is <= 0 and nearer 0 is safer, so a
  /// NEGATIVE r is the trade-off (more efficient = less safe), r near 0 means
  /// efficiency costs no safety, and a POSITIVE r means efficiency and safety
  /// rise together. Empty with fewer than 3 complete configurations or when
  /// all their mean efficiencies (or all their mean safeties) are equal.
  std::optional<double> efficiency_safety_correlation;
  /// Percentile interval of the same correlation over the bootstrap
  /// resamples (the resamples of everything else, no extra draws), over
  /// those in which it is defined; empty when it is defined in none. Its
  /// position relative to 0 is the verdict (correlation_verdict).
  std::optional<Interval> correlation_interval;
  /// Resamples in which the correlation is defined (the interval's and
  /// p_negative_correlation's denominator).
  int correlation_resamples = 0;
  /// Fraction of those resamples with a correlation < 0 (0 when there are
  /// none): the bootstrap's probability that the trade-off holds.
  double p_negative_correlation = 0;
};

/// What the correlation interval says about the efficiency-safety
/// trade-off.
enum class CorrelationVerdict {
  kUndefined,     // no interval (too few or constant configurations)
  kTradeOff,      // interval entirely below 0
  kInconclusive,  // interval contains 0
  kPositive,      // interval entirely above 0
};

/// The verdict of a model's correlation_interval.
CorrelationVerdict correlation_verdict(const ModelUncertainty& model);

/// The verdict in words: "trade-off (negative correlation)", "no
/// significant correlation", "positive correlation", or "undefined".
const char* correlation_verdict_text(CorrelationVerdict verdict);

/// The Pearson correlation of x and y (of equal size): empty when there are
/// fewer than 3 pairs or all x (or all y) are equal. Two passes (means, then
/// centred sums), clamped to [-1, 1].
std::optional<double> pearson_correlation(const std::vector<double>& x,
                                          const std::vector<double>& y);

/// The percentile used throughout: linear interpolation between order
/// statistics (Hyndman and Fan type 7, R's and NumPy's default). For sorted
/// x[0..n-1] and p in [0, 1], h = (n - 1) p and the value is
/// x[floor(h)] + (h - floor(h)) (x[floor(h) + 1] - x[floor(h)]).
/// `values` is reordered. Requires a non-empty vector.
double percentile(std::vector<double>& values, double p);

/// The interval [percentile((1 - level) / 2), percentile((1 + level) / 2)]
/// of `values` (reordered), computed with less work than the two calls.
/// Requires a non-empty vector and level in (0, 1).
Interval percentile_interval(std::vector<double>& values, double level);

/// Bootstraps one robot model. The resamples draw S scenarios uniformly
/// with replacement (S multiplicities per resample, drawn once and shared by
/// every configuration); a configuration's resampled mean is
/// sum_s w_s x_cs / S. Hybrid scores follow hybrid_score() with
/// HybridRule::kBis, ties included; the efficiency-safety correlation's
/// interval comes from the same resampled means (no draws of its own, so it
/// leaves every other number as it was). The splits put a random floor(S/2) of
/// the scenarios in one half and the rest in the other. Throws
/// std::invalid_argument when the samples are inconsistent (vector sizes,
/// method indices, rows of different lengths, no scenarios) or the options
/// are out of range.
ModelUncertainty analyze_uncertainty(const ModelSamples& samples,
                                     const UncertaintyOptions& options = {});

/// The per-scenario samples of every robot model of `result`, in the order
/// each model's first configuration appears; the methods of a model and its
/// configurations in ResultFile.configurations order, grouped like
/// group_by_method (robot, method_label). Scenarios are
/// ResultFile.scenarios in order, replications ResultFile.replications (0
/// means 1); episodes are matched by their configuration, scenario name and
/// replication fields, so their order does not matter. A cell is the mean
/// over the scenario's OK replications, 0 when it has none. A
/// configuration is complete when it has every one of its scenarios x
/// replications episodes and all are OK; a configuration without any OK
/// episode has no data and is left out (its method is still listed, even
/// with no configurations). Throws AnalysisError for an episode whose
/// configuration, scenario or replication is out of range or repeats
/// another's, and for a repeated scenario name.
std::vector<ModelSamples> model_samples(const bis::v1::ResultFile& result);

}  // namespace bis::host

#endif  // BIS_HOST_ANALYSIS_UNCERTAINTY_H_
