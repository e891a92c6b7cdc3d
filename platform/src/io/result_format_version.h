// The result format's version numbers (ResultFile.schema_version), on their
// own so that the code that writes results (run/) and the code that reads
// and upgrades them (results/result_format.h) share them without the writer
// depending on the reader. docs/versioning.md states the policy.
#ifndef BIS_HOST_IO_RESULT_FORMAT_VERSION_H_
#define BIS_HOST_IO_RESULT_FORMAT_VERSION_H_

#include <cstdint>

namespace bis::host {

/// The format this build writes. 3: the file ends with its end marker
/// (ResultFile.end), so a truncated file is refused. 2: replications
/// (episodes ordered by configuration, scenario, replication) and common
/// noise streams by default.
inline constexpr uint32_t kResultFormatVersion = 3;
/// The first format whose files carry ResultFile.end.
inline constexpr uint32_t kFirstResultFormatWithEnd = 3;
/// The oldest format this build reads. 1: one episode per (configuration,
/// scenario), each configuration with its own noise stream.
inline constexpr uint32_t kOldestResultFormatVersion = 1;

}  // namespace bis::host

#endif  // BIS_HOST_IO_RESULT_FORMAT_VERSION_H_
