#include "results/result_format.h"

#include <google/protobuf/text_format.h>

#include <string>

#include "io/proto_io.h"

namespace bis::host {

void upgrade_result(bis::v1::ResultFile* result, const std::string& name) {
  const uint32_t v = result->schema_version();
  if (v > kResultFormatVersion)
    throw FileError(name + ": schema_version: " + std::to_string(v) +
                    " is a newer result format than this bis reads (" +
                    std::to_string(kOldestResultFormatVersion) + " to " +
                    std::to_string(kResultFormatVersion) +
                    "); read it with a newer bis");
  if (v < kOldestResultFormatVersion)
    throw FileError(name + ": schema_version: expected " +
                    std::to_string(kOldestResultFormatVersion) + " to " +
                    std::to_string(kResultFormatVersion) + ", got " +
                    std::to_string(v) +
                    (v == 0 ? " (missing: not a result file?)" : ""));
  if (v == 1 && result->replications() == 0) {
    result->set_replications(1);
    auto* options = result->mutable_options();
    if (options->noise_streams() == bis::v1::Options::NOISE_STREAMS_UNSPECIFIED)
      options->set_noise_streams(bis::v1::Options::PER_CONFIGURATION);
  }
  result->set_schema_version(kResultFormatVersion);
}

void read_result(const std::filesystem::path& path,
                 bis::v1::ResultFile* result) {
  read_proto(path, result, kMaxResultBytes);
  const std::string name = path.string();
  const uint32_t v = result->schema_version();
  // Protobuf reads a file cut between two fields as a smaller whole; the
  // end marker, written last, tells the two apart. Older formats have none.
  if (v >= kFirstResultFormatWithEnd && v <= kResultFormatVersion) {
    if (!result->has_end())
      throw FileError(name + ": truncated: no end marker after " +
                      std::to_string(result->episodes_size()) +
                      " episodes (the file was cut short)");
    const auto& end = result->end();
    if (end.episodes() != static_cast<uint64_t>(result->episodes_size()) ||
        end.configurations() !=
            static_cast<uint64_t>(result->configurations_size()))
      throw FileError(
          name + ": end: expected " + std::to_string(result->episodes_size()) +
          " episodes and " + std::to_string(result->configurations_size()) +
          " configurations (what the file holds), got " +
          std::to_string(end.episodes()) + " and " +
          std::to_string(end.configurations()) + " (truncated or corrupt)");
  }
  result->clear_end();
  upgrade_result(result, name);
}

void write_result(const std::filesystem::path& path,
                  const bis::v1::ResultFile& result, bool overwrite) {
  // The marker is serialised on its own and appended: a protobuf message
  // followed by another is their merge, and as the highest-numbered field
  // it is where serialising the result with it set would put it, so the
  // (possibly large) result is not copied.
  bis::v1::ResultFile tail;
  tail.mutable_end()->set_episodes(result.episodes_size());
  tail.mutable_end()->set_configurations(result.configurations_size());
  std::string data;
  if (is_binary_path(path)) {
    data = serialize_deterministic(result) + serialize_deterministic(tail);
  } else {
    google::protobuf::TextFormat::Printer printer;
    std::string end;
    printer.PrintToString(result, &data);
    printer.PrintToString(tail, &end);
    data += end;
  }
  write_text_file(path, data, overwrite);
}

}  // namespace bis::host
