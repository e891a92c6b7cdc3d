// The files bis leaderboard keeps in its results folder (track results,
// the experiments it derives, leaderboards and reports): what it may
// replace, and how it stores a track's result so that a rerun with the
// same inputs keeps it.
#ifndef BIS_TOOLS_LEADERBOARD_FILES_H_
#define BIS_TOOLS_LEADERBOARD_FILES_H_

#include <filesystem>
#include <string>

#include "bis/experiment.pb.h"
#include "bis/result.pb.h"

namespace bis::tools {

/// The kinds of file bis leaderboard writes besides results, each
/// recognised by how it begins (or, for the JSON, by what it is).
enum class Output { kMarkdown, kJson, kReport, kExperiment };

/// The first line of every experiment bis leaderboard derives.
inline constexpr char kExperimentOpening[] = "# Written by bis leaderboard: ";

/// Throws FileError, unless `force`, when `path` holds anything bis
/// leaderboard did not write as `kind`: another file, a link (even to a
/// file it wrote) or a folder.
void check_replaceable(const std::filesystem::path& path, Output kind,
                       bool force);

/// Writes a track's result at `path`: kept when the stored one has the same
/// input fingerprint, replaced when a leaderboard wrote it; a file from
/// elsewhere is replaced only with `force`.
void store_result(const bis::v1::ResultFile& result,
                  const std::filesystem::path& path, bool force);

/// Writes `e` to `path` with kExperimentOpening + `why` as its first line,
/// only when its text changes (its bytes are an input of its result, and an
/// unchanged file keeps a cached result valid).
void write_derived_experiment(const bis::v1::Experiment& e,
                              const std::string& why,
                              const std::filesystem::path& path, bool force);

}  // namespace bis::tools

#endif  // BIS_TOOLS_LEADERBOARD_FILES_H_
