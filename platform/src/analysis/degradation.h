// What a disturbance costs each method: from a sweep of one disturbance's
// ladder (its values, 0 = off, as a disturbance axis), the collisions per
// episode at every value with a bootstrap interval over scenarios, and the
// increase over the undisturbed episodes paired scenario by scenario.
#ifndef BIS_HOST_ANALYSIS_DEGRADATION_H_
#define BIS_HOST_ANALYSIS_DEGRADATION_H_

#include <cstdint>
#include <string>
#include <vector>

#include "analysis/uncertainty.h"
#include "bis/result.pb.h"

namespace bis::host {

/// One value of the disturbance for one method.
struct DegradationLevel {
  double value = 0;       ///< the disturbance's value (0: off)
  double collisions = 0;  ///< mean collisions per episode
  Interval collisions_ci;
  /// collisions minus those at value 0, paired (the same scenarios, the
  /// same bootstrap resamples): with common random numbers the episodes
  /// differ only by the disturbance, so this is far tighter than the
  /// difference of the two intervals.
  double increase = 0;
  Interval increase_ci;
  double efficiency = 0;  ///< mean goals per episode
};

/// One robot model and method (controller label) under one disturbance.
struct DegradationRow {
  std::string robot;
  std::string method;
  std::string disturbance;
  int scenarios = 0;  ///< scenarios where every value's episodes are OK
  int failed = 0;     ///< episodes not OK (their scenarios left out)
  std::vector<DegradationLevel> levels;  ///< ascending value, 0 first
};

/// The rows of `result`, a sweep whose configurations differ (per robot
/// and method) only in the disturbance `name`; the undisturbed
/// configuration (value 0) must be among them. Resamples and seed as the
/// scenario bootstrap's (bootstrap_weights). Throws std::invalid_argument
/// when a method has no undisturbed configuration.
std::vector<DegradationRow> degradation_rows(const bis::v1::ResultFile& result,
                                             const std::string& name,
                                             int resamples, uint64_t seed);

/// Where a value of the disturbance `name` sits on its axis: a factor's
/// (a name ending in _scale or _factor) 0 means 1, off, and is shown as 1;
/// every other value as it is.
double shown_value(const std::string& name, double value);

/// One Markdown table per disturbance of `rows` (in their order): a row per
/// model and method, a column per value with the collisions per episode
/// and its 95% interval, and the paired increase at the largest value.
std::string degradation_markdown(const std::vector<DegradationRow>& rows);

}  // namespace bis::host

#endif  // BIS_HOST_ANALYSIS_DEGRADATION_H_
