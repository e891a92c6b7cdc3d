// Joining the configurations of two results of one experiment's scenarios:
// how a third party's method joins a leaderboard track.
#ifndef BIS_HOST_RESULTS_RESULT_MERGE_H_
#define BIS_HOST_RESULTS_RESULT_MERGE_H_

#include <string>

#include "bis/result.pb.h"

namespace bis::host {

/// Appends the configurations of `extra` (with their episodes) to `base`
/// and recomputes the aggregates. Both must be complete results over the
/// same scenarios, replications and options (the trace flag aside), so that
/// every episode of `extra` is comparable, scenario by scenario and noise
/// stream by noise stream, with those of `base`. A configuration id of
/// `extra` that `base` has already is refused (give the controller its own
/// label). Throws FileError naming `extra_name` and the field.
void append_configurations(bis::v1::ResultFile* base,
                           const bis::v1::ResultFile& extra,
                           const std::string& extra_name);

/// Whether `extra` could be appended to `base`: "" if so, else the first
/// field that differs ("scenarios", "replications", "options", "shard").
std::string incompatibility(const bis::v1::ResultFile& base,
                            const bis::v1::ResultFile& extra);

}  // namespace bis::host

#endif  // BIS_HOST_RESULTS_RESULT_MERGE_H_
