// A result file as flat tables: one row per episode or per configuration.
#ifndef BIS_HOST_EXPORT_RESULT_TABLE_H_
#define BIS_HOST_EXPORT_RESULT_TABLE_H_

#include <stdexcept>

#include "analysis/uncertainty.h"
#include "bis/result.pb.h"
#include "export/table.h"

namespace bis::host {

/// An episode or aggregate naming a configuration that does not exist;
/// what() is one line naming the field, e.g.
/// "episodes[4].configuration: 7 is out of range (3 configurations)".
class ExportError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// One row per episode, in file order. Columns, in this order:
///   configuration (the id), robot, controller, controller_label;
///   robot_param:<name> for every robot parameter and param:<name> for
///   every controller parameter any configuration has, each group in order
///   of first appearance over the configurations (a configuration without
///   that parameter has an absent cell; a CHOICE parameter's cell is the
///   chosen name, others the number);
///   scenario, seed, status (e.g. "OK", "FAILED"), reason;
///   then every Metrics field by its name, in declaration order
///   (efficiency, collisions, safety, ...).
/// Provenance, timing and traces are not exported.
Table episode_table(const bis::v1::ResultFile& result);

/// One row per aggregate, in file order: the configuration columns and the
/// parameter columns as in episode_table, then episodes (OK episodes
/// behind the means), failed, then every Metrics field by its name, holding
/// the mean.
Table aggregate_table(const bis::v1::ResultFile& result);

/// One row per configuration with data (analysis/uncertainty.h), by robot
/// model: the configuration and parameter columns as in episode_table, then
/// complete (1 when every episode is OK), and for efficiency, collisions
/// and safety the mean over scenarios with its bootstrap interval
/// (<metric>, <metric>_lo, <metric>_hi).
Table interval_table(const bis::v1::ResultFile& result,
                     const UncertaintyOptions& options = {});

/// One row per (robot model, method): robot, method, the hybrid score
/// (score: absent when null; configuration behind it), score_lo, score_hi,
/// p_null, p_best, held_out, held_out_lo, held_out_hi, held_out_p_null,
/// held_out_collisions, then p_improvement:<method> for every method name
/// of the file (absent where that method did not run on the model).
Table method_table(const bis::v1::ResultFile& result,
                   const UncertaintyOptions& options = {});

}  // namespace bis::host

#endif  // BIS_HOST_EXPORT_RESULT_TABLE_H_
