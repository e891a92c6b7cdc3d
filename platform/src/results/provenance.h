// Where a result came from: platform build, plugins, host, time.
#ifndef BIS_HOST_RESULTS_PROVENANCE_H_
#define BIS_HOST_RESULTS_PROVENANCE_H_

#include <string>
#include <vector>

#include "bis/result.pb.h"
#include "loader/plugin_registry.h"
#include "sim/episode.h"

namespace bis::host {

/// The platform's version string, e.g. "1.0.0".
std::string platform_version();

/// What `bis --version` prints: the package version (with the commit,
/// build type and compiler), the plugin ABI it speaks and the result format
/// it writes and reads, one per line (docs/versioning.md).
std::string version_report();

/// Fills the provenance block: build facts, the given plugins (name,
/// version, kind, library path and content hash), host, start time, jobs
/// and the command line.
void fill_provenance(bis::v1::Provenance* out,
                     const std::vector<const Plugin*>& plugins, int jobs,
                     const std::string& command, double wall_seconds);

/// The distinct plugins a result used, in first-use order: its
/// configurations' robots and controllers, then the plugins interactive
/// humans were made of (`human`, the plan's; empty when none ran).
std::vector<const Plugin*> plugins_used(const PluginRegistry& registry,
                                        const bis::v1::ResultFile& result,
                                        const HumanAgent& human);

/// The provenance and timing blocks removed: what `bis diff` compares and
/// what determinism guarantees are about.
bis::v1::ResultFile deterministic_content(const bis::v1::ResultFile& result);

}  // namespace bis::host

#endif  // BIS_HOST_RESULTS_PROVENANCE_H_
