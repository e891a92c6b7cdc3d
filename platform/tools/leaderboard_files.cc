#include "leaderboard_files.h"

#include <google/protobuf/text_format.h>
#include <google/protobuf/util/json_util.h>

#include "analysis/track_report.h"
#include "bis/leaderboard.pb.h"
#include "io/proto_io.h"
#include "io/safe_file.h"
#include "results/result_format.h"

namespace bis::tools {
namespace fs = std::filesystem;
namespace {

// The files bis leaderboard writes besides results, each recognised by how
// it begins (or, for the JSON, by what it is), so that a rerun refreshes
// them and nothing else is replaced without --force. Recognising the
// beginning it has always written (rather than a new marker) keeps the
// published results/leaderboard.md and .json refreshable as they are.
constexpr char kReportOpening[] =
    "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
    "<title>bis report: ";

bool starts_with(const std::string& text, const std::string& prefix) {
  return text.compare(0, prefix.size(), prefix) == 0;
}

bool written_by_leaderboard(const fs::path& path, Output kind) {
  switch (kind) {
    case Output::kMarkdown: {
      // tracks_markdown of no track: the heading and the explanation that
      // every leaderboard begins with.
      const std::string opening = host::tracks_markdown({});
      return starts_with(host::read_head(path, opening.size()), opening);
    }
    case Output::kJson: {
      bis::v1::Leaderboard board;
      return google::protobuf::util::JsonStringToMessage(
                 host::read_head(path, host::kMaxInputBytes), &board)
                 .ok() &&
             board.tracks_size() > 0;
    }
    case Output::kReport:
      return starts_with(host::read_head(path, sizeof kReportOpening),
                         kReportOpening);
    case Output::kExperiment:
      return starts_with(host::read_head(path, sizeof kExperimentOpening),
                         kExperimentOpening);
  }
  return false;
}

}  // namespace

void check_replaceable(const fs::path& path, Output kind, bool force) {
  std::error_code ec;
  if (force || !fs::exists(fs::symlink_status(path, ec))) return;
  if (host::is_plain_file(path) && written_by_leaderboard(path, kind)) return;
  throw host::FileError(path.string() +
                        ": exists and was not written by bis leaderboard "
                        "(pass --force to replace it)");
}

void store_result(const bis::v1::ResultFile& result, const fs::path& path,
                  bool force) {
  std::error_code ec;
  if (!fs::exists(fs::symlink_status(path, ec))) {
    host::write_result(path, result, false);
    return;
  }
  bis::v1::ResultFile old;
  bool ours = force;
  try {
    // A link is never taken for a result the leaderboard wrote.
    if (!host::is_plain_file(path)) throw host::FileError("not a file");
    host::read_result(path, &old);
    ours = ours ||
           old.provenance().command().find(" leaderboard") != std::string::npos;
  } catch (const std::exception&) {
  }
  if (old.provenance().input_fingerprint() ==
      result.provenance().input_fingerprint())
    return;
  if (!ours)
    throw host::FileError(path.string() +
                          ": exists and was not written by bis leaderboard "
                          "(pass --force to replace it)");
  host::write_result(path, result, true);
}

void write_derived_experiment(const bis::v1::Experiment& e,
                              const std::string& why, const fs::path& path,
                              bool force) {
  std::string body;
  google::protobuf::TextFormat::PrintToString(e, &body);
  const std::string text = kExperimentOpening + why + "\n" + body;
  check_replaceable(path, Output::kExperiment, force);
  if (host::read_head(path, text.size() + 1) != text)
    host::write_text_file(path, text, true);
}

}  // namespace bis::tools
