#include "results/result_format.h"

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
  read_proto(path, result);
  upgrade_result(result, path.string());
}

}  // namespace bis::host
