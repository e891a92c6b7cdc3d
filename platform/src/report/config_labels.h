// Short labels for a result's configurations. A configuration's id names
// every parameter (a URDF arm's placement and pose make it 170 characters
// and more); a figure needs only what tells the configurations of one
// method apart.
#ifndef BIS_HOST_REPORT_CONFIG_LABELS_H_
#define BIS_HOST_REPORT_CONFIG_LABELS_H_

#include <string>
#include <vector>

#include "bis/result.pb.h"

namespace bis::host {

/// For each configuration of `result` (same order): its method's label
/// (the controller label) and, in braces, the robot and controller
/// parameters whose value differs among the configurations of the same
/// robot model and method, i.e. the axes of its grid, as the id writes
/// them: "ssa{eta=8}" for "ur5e{base_x=-0.4,...}/ssa{d_min=0.2,eta=8,k=0.2}"
/// when eta is all that varies, "none" for a method of one configuration.
/// Disturbances (Configuration.disturbances) that vary the same way follow
/// the parameters: "ssa{measurement_delay_frames=2}".
std::vector<std::string> short_labels(const bis::v1::ResultFile& result);

/// labels[c], or configuration c's id when `labels` does not cover it.
inline std::string label_of(const std::vector<std::string>& labels,
                            const bis::v1::ResultFile& result, int c) {
  return c >= 0 && static_cast<size_t>(c) < labels.size()
             ? labels[c]
             : result.configurations(c).id();
}

}  // namespace bis::host

#endif  // BIS_HOST_REPORT_CONFIG_LABELS_H_
