// The (safety, efficiency) point of every configuration of a result file,
// grouped by method: one robot model with one controller label.
#ifndef BIS_HOST_ANALYSIS_METHOD_POINTS_H_
#define BIS_HOST_ANALYSIS_METHOD_POINTS_H_

#include <stdexcept>
#include <string>
#include <vector>

#include "bis/result.pb.h"

namespace bis::host {

/// A result file whose parts do not fit together (an aggregate or episode
/// naming a configuration that does not exist, two aggregates for one
/// configuration); what() is one line naming the field.
class AnalysisError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// One configuration as a point of the trade-off plot. All figures are the
/// configuration's Aggregate (means over its OK episodes).
struct TradeoffPoint {
  double safety = 0;       // mean safety score, <= 0; closer to 0 is safer
  double efficiency = 0;   // mean efficiency (goals reached)
  double collisions = 0;   // mean collision count per OK episode
  int configuration = -1;  // index into ResultFile.configurations
  int episodes = 0;        // OK episodes behind the means (> 0)
  int failed = 0;          // episodes that were not OK
};

/// The configurations of one method: a robot model and a controller label
/// (Configuration.controller_label, or Configuration.controller when the
/// label is empty).
struct MethodPoints {
  std::string robot;
  std::string controller_label;
  /// Every configuration of the method that has an aggregate with at least
  /// one OK episode, in ResultFile.configurations order. Configurations
  /// with no aggregate or no OK episode have no mean and are left out.
  std::vector<TradeoffPoint> points;
};

/// The label a configuration is grouped and displayed by.
std::string method_label(const bis::v1::Configuration& configuration);

/// Groups the configurations of `result` by (robot, label). Methods appear
/// in the order their first configuration appears; a method all of whose
/// configurations were left out (see MethodPoints::points) is still listed,
/// with no points. Throws AnalysisError for an aggregate whose configuration
/// index is out of range or that repeats another's.
std::vector<MethodPoints> group_by_method(const bis::v1::ResultFile& result);

}  // namespace bis::host

#endif  // BIS_HOST_ANALYSIS_METHOD_POINTS_H_
