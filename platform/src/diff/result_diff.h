// Comparing two result files: what `bis diff` reports and CI relies on.
#ifndef BIS_HOST_DIFF_RESULT_DIFF_H_
#define BIS_HOST_DIFF_RESULT_DIFF_H_

#include <stdexcept>
#include <string>
#include <vector>

#include "bis/result.pb.h"

namespace bis::host {

/// A comparison that cannot be made: bad options (an unknown metric name,
/// a negative tolerance) or a file whose parts do not fit together (an
/// index out of range, a repeated configuration id or episode). what() is
/// one line naming the option, or the file (DiffOptions::name_a/name_b)
/// and field.
class DiffError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// How to compare.
struct DiffOptions {
  /// Two numbers a (first file) and b (second file) differ when
  /// |a - b| > atol + rtol * |b|. The defaults, 0 and 0, mean exact. Both
  /// must be >= 0 and finite.
  double rtol = 0;
  double atol = 0;
  /// Metrics field names (e.g. "efficiency", "safety") to compare; empty
  /// compares all. When given, only these metrics (of episodes and of
  /// aggregates) plus presence, status and reason are compared: the other
  /// fields listed under Difference::Kind::kField are skipped.
  std::vector<std::string> metrics;
  /// How the files are named in messages (e.g. their paths).
  std::string name_a = "A";
  std::string name_b = "B";
};

/// One difference between the files.
struct Difference {
  enum class Kind {
    kOnlyInA,          // a configuration or episode only the first has
    kOnlyInB,          // ... only the second has
    kStatus,           // an episode's status
    kReason,           // an episode's failure reason
    kEpisodeMetric,    // an episode's Metrics field beyond tolerance
    kAggregateMetric,  // an aggregate's mean Metrics field beyond tolerance
    // Anything else deterministic: schema_version, experiment, options,
    // the scenario list, a configuration's definition (robot, controller,
    // label, parameters), an episode's seed or trace, an aggregate's
    // episode and failure counts or its absence from one file.
    kField,
  };
  Kind kind;
  /// The configuration id; empty for file-level fields.
  std::string configuration;
  /// The episode's scenario; empty for configuration-level differences and
  /// aggregates.
  std::string scenario;
  /// The field: the Metrics field name for metrics, "status", "reason",
  /// "seed", "trace.<field>", "aggregate.episodes", "experiment", ...;
  /// empty for kOnlyInA/kOnlyInB.
  std::string field;
  /// The numbers, for metrics (0 otherwise).
  double a = 0;
  double b = 0;
  /// One printable line, e.g.
  /// "episode ball3d/ssa{eta=1} scenario s003: efficiency 12 -> 13 (delta 1)"
  /// or "configuration ball3d/ssa{eta=1}: only in b.binpb". Numbers in
  /// shortest round-trip form; delta is b - a.
  std::string text;
};

/// The outcome of a comparison.
struct DiffReport {
  /// In a fixed order: file-level fields; then per configuration of the
  /// first file, in its order: its definition, its episodes in the first
  /// file's order, episodes only the second has, its aggregate; then the
  /// configurations only the second file has. A configuration only one
  /// file has is one difference (its episodes are not listed).
  std::vector<Difference> differences;
  bool same() const { return differences.empty(); }
};

/// The names of the Metrics fields, in declaration order.
std::vector<std::string> metric_field_names();

/// Throws DiffError when a name is not a Metrics field, e.g.
/// "--metrics: unknown metric 'efficency' (did you mean 'efficiency'?)".
void check_metric_names(const std::vector<std::string>& names);

/// True when a and b agree under the tolerances: equal (including equal
/// infinities; an infinity is within no tolerance of anything else), both
/// NaN, or |a - b| <= atol + rtol * |b|.
bool within_tolerance(double a, double b, double rtol, double atol);

/// Compares `a` with `b`. Provenance and each episode's timing are never
/// compared. Configurations are matched by id, episodes by (configuration
/// id, scenario), aggregates by their configuration's id. Throws DiffError
/// for bad options or an inconsistent file.
DiffReport diff_results(const bis::v1::ResultFile& a,
                        const bis::v1::ResultFile& b,
                        const DiffOptions& options);

}  // namespace bis::host

#endif  // BIS_HOST_DIFF_RESULT_DIFF_H_
