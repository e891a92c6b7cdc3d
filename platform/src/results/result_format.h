// The result format's version (ResultFile.schema_version): what this build
// writes, what it reads, and how an older file is brought to the current
// format when it is read (the version numbers themselves:
// io/result_format_version.h). docs/versioning.md states the policy.
#ifndef BIS_HOST_RESULTS_RESULT_FORMAT_H_
#define BIS_HOST_RESULTS_RESULT_FORMAT_H_

#include <cstdint>
#include <filesystem>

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

/// Reads a result file (binary or text, by extension) and upgrades it.
void read_result(const std::filesystem::path& path,
                 bis::v1::ResultFile* result);

}  // namespace bis::host

#endif  // BIS_HOST_RESULTS_RESULT_FORMAT_H_
