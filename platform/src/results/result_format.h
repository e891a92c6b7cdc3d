// The result format's version (ResultFile.schema_version): what this build
// writes, what it reads, and how an older file is brought to the current
// format when it is read (the version numbers themselves:
// io/result_format_version.h). docs/versioning.md states the policy.
#ifndef BIS_HOST_RESULTS_RESULT_FORMAT_H_
#define BIS_HOST_RESULTS_RESULT_FORMAT_H_

#include <cstdint>
#include <filesystem>
#include <string>

#include "bis/result.pb.h"
#include "io/result_format_version.h"

namespace bis::host {

/// Brings a result of an older format to the current one in memory, so that
/// every reader sees one format: a format-1 file without replications gets
/// `replications: 1` and, where its options leave the noise streams
/// unspecified, PER_CONFIGURATION (how format-1 files were seeded). Files
/// that say 1 but carry replications were written by builds that had them
/// already and only get their version raised. Throws FileError (naming
/// `name` and the field) for a version outside the readable range.
void upgrade_result(bis::v1::ResultFile* result, const std::string& name);

/// Reads a result file (binary or text, by extension) and upgrades it. A
/// file of format 3 or later must end with its end marker (ResultFile.end)
/// counting what it holds, else it was cut short and is refused naming the
/// file; the marker is cleared. A file larger than kMaxResultBytes is
/// refused unread.
void read_result(const std::filesystem::path& path,
                 bis::v1::ResultFile* result);

/// Writes `result` to `path` (write_proto: atomic; refuses an existing
/// file unless `overwrite`) followed by its end marker.
void write_result(const std::filesystem::path& path,
                  const bis::v1::ResultFile& result, bool overwrite);

}  // namespace bis::host

#endif  // BIS_HOST_RESULTS_RESULT_FORMAT_H_
