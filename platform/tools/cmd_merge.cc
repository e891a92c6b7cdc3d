// bis merge: joins the partial results of `bis sweep --shard i/N` into the
// complete result file one process would have written.
#include <gflags/gflags.h>

#include <cstdio>

#include "command.h"
#include "io/proto_io.h"
#include "results/result_format.h"
#include "run/shard.h"
#include "summary.h"

DECLARE_string(out);
DECLARE_bool(force);

namespace bis::tools {

int run_merge(const std::vector<std::string>& args) {
  if (args.empty() || FLAGS_out.empty()) {
    std::fprintf(stderr,
                 "bis merge: expected the shard files and --out=FILE (bis "
                 "merge part0.binpb part1.binpb ... --out=result.binpb)\n");
    return kExitUsage;
  }
  try {
    std::error_code ec;
    if (!FLAGS_force && std::filesystem::exists(FLAGS_out, ec))
      throw host::FileError(FLAGS_out +
                            ": already exists (pass --force to replace it)");
    std::vector<host::NamedShard> shards;
    shards.reserve(args.size());
    for (const auto& path : args) {
      shards.emplace_back(path, bis::v1::ResultFile());
      host::read_result(path, &shards.back().second);
    }
    bis::v1::ResultFile merged = host::merge_shards(shards);
    merged.mutable_provenance()->set_command(command_line());
    host::write_result(FLAGS_out, merged, FLAGS_force);
    std::printf(
        "%d episodes of %d configurations from %zu shards; result "
        "written to %s\n",
        merged.episodes_size(), merged.configurations_size(), shards.size(),
        FLAGS_out.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bis merge: %s\n", e.what());
    return kExitUsage;
  }
  return kExitOk;
}

}  // namespace bis::tools
