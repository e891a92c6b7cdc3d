// Does a new version of a method buy efficiency at equal safety, and by how
// much? Each method an experiment gives a baseline (PluginGrid.baseline, so
// Configuration.baseline) is compared with it at several collision
// thresholds: at each, both sides are scored by the hybrid rule with that
// threshold, and their difference is bootstrapped on the very resamples of
// analyze_uncertainty (bootstrap_weights with the same options), so the
// comparison is paired scenario by scenario and agrees with the
// leaderboard's other numbers.
//
// Why several thresholds: on a hard model no configuration of any version
// may stay under BIS's 0.05 collisions per episode, and a comparison of two
// nulls says nothing; looser thresholds still compare the versions at equal
// (if worse) safety, which a comparison at each side's best efficiency
// would not.
#ifndef BIS_HOST_ANALYSIS_EQUAL_SAFETY_H_
#define BIS_HOST_ANALYSIS_EQUAL_SAFETY_H_

#include <optional>
#include <string>
#include <vector>

#include "analysis/uncertainty.h"
#include "bis/result.pb.h"

namespace bis::host {

/// The collision thresholds tau (mean collisions per episode; a
/// configuration qualifies when strictly below) of the comparison: BIS's
/// 0.05, then 0.1, 0.2 and 0.5.
const std::vector<double>& equal_safety_thresholds();

/// A method and the baseline it is compared with, as indices into
/// ModelSamples::methods.
struct BaselinePair {
  int method = -1;
  int baseline = -1;
};

/// Whether any configuration of `result` names a baseline: a track without
/// one has no equal-safety comparison at all (and its outputs no section).
bool declares_baselines(const bis::v1::ResultFile& result);

/// The pairs `result` declares on `samples`' model: for every configuration
/// of that robot with a Configuration.baseline, (its method_label, the
/// baseline), each pair once, in the order they first appear. A pair whose
/// baseline (or method) is not among samples.methods, i.e. did not run on
/// this model, is left out, as is a method named as its own baseline.
std::vector<BaselinePair> baseline_pairs(const bis::v1::ResultFile& result,
                                         const ModelSamples& samples);

/// One side of a comparison at one threshold.
struct ThresholdScore {
  /// The largest mean efficiency over the method's complete configurations
  /// with mean collisions < tau (hybrid_score_below), on all scenarios;
  /// empty (null) when none qualifies. At tau = 0.05 it is
  /// MethodUncertainty::score.
  std::optional<double> score;
  /// Percentile interval over the resamples where it is non-null; empty
  /// when it is null in all of them.
  std::optional<Interval> interval;
  /// Fraction of resamples where it is null.
  double p_null = 0;
};

/// What the comparison says. The interval decides only where both scores
/// are defined on all scenarios: an interval from the few resamples in
/// which a side that is null on the data happens to qualify is no verdict.
enum class EqualSafetyVerdict {
  kUndefined,     // neither side qualifies on the data
  kImproves,      // both qualify; interval entirely above 0
  kWithinNoise,   // both qualify; interval contains 0
  kWorse,         // both qualify; interval entirely below 0
  kOnlyMethod,    // only the method qualifies (the baseline is null)
  kOnlyBaseline,  // only the baseline qualifies (the method is null)
};

/// "improves", "within noise", "worse", "only the method qualifies", "only
/// the baseline qualifies" or "undefined".
const char* equal_safety_verdict_text(EqualSafetyVerdict verdict);

/// A method against its baseline at one threshold.
struct ThresholdComparison {
  double threshold = 0;  // tau
  ThresholdScore method, baseline;
  /// method.score - baseline.score; empty when either is null.
  std::optional<double> delta;
  /// Percentile interval of the difference over the resamples where both
  /// sides are non-null (delta_resamples of them); empty when there are
  /// none.
  std::optional<Interval> delta_interval;
  int delta_resamples = 0;
  /// P(delta > 0) + 0.5 P(delta == 0) over every resample, with null below
  /// every value and two nulls equal: at tau = 0.05 it is
  /// ModelUncertainty::p_improvement[method][baseline].
  double p_improvement = 0;
  /// delta / baseline.score: the relative change; empty when delta is or
  /// the baseline's score is 0.
  std::optional<double> relative;
  EqualSafetyVerdict verdict = EqualSafetyVerdict::kUndefined;
};

/// One (method, baseline) pair at every threshold.
struct PairComparison {
  std::string method, baseline;  // their ModelSamples::methods names
  BaselinePair indices;
  /// In ModelEqualSafety::thresholds order.
  std::vector<ThresholdComparison> thresholds;
};

/// The equal-safety comparison of one robot model.
struct ModelEqualSafety {
  std::string robot;  // ModelSamples::robot
  int resamples = 0;  // bootstrap resamples used
  std::vector<double> thresholds;
  /// In the order of the pairs given.
  std::vector<PairComparison> pairs;
};

/// Compares every pair at every threshold. The resamples are
/// bootstrap_weights(S, options.resamples, options.seed), exactly
/// analyze_uncertainty's for the same samples and options, and a
/// configuration's resampled means are computed the same way to the bit;
/// options.splits is unused. Throws std::invalid_argument for inconsistent
/// samples (as analyze_uncertainty does), a pair index out of range, options
/// out of range, or a threshold that is not a finite number > 0.
ModelEqualSafety analyze_equal_safety(
    const ModelSamples& samples, const std::vector<BaselinePair>& pairs,
    const UncertaintyOptions& options = {},
    const std::vector<double>& thresholds = equal_safety_thresholds());

/// The comparison of the pairs `result` declares on one model
/// (baseline_pairs); `samples` null (a model without data) gives no pairs.
ModelEqualSafety model_equal_safety(const bis::v1::ResultFile& result,
                                    const std::string& robot,
                                    const ModelSamples* samples,
                                    const UncertaintyOptions& options);

}  // namespace bis::host

#endif  // BIS_HOST_ANALYSIS_EQUAL_SAFETY_H_
