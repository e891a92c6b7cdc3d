// bis export: a result file as a CSV or JSON table, for spreadsheets,
// pandas and plotting scripts.
#include <gflags/gflags.h>

#include <cstdio>

#include "command.h"
#include "export/result_table.h"
#include "export/table_format.h"
#include "io/proto_io.h"
#include "results/result_format.h"

DECLARE_string(format);
DECLARE_string(out);
DECLARE_bool(force);
DEFINE_string(table, "episodes",
              "Rows: episodes (one per episode), aggregates (one per "
              "configuration: means), intervals (one per configuration: means "
              "over scenarios with 95% bootstrap intervals) or methods (one "
              "per model and method: hybrid score with its interval, P(null), "
              "P(best), held-out score, probability of improvement)");

namespace bis::tools {

int run_export(const std::vector<std::string>& args) {
  if (args.size() != 1) {
    std::fprintf(stderr,
                 "bis export: expected one result file (bis export RESULT), "
                 "got %zu arguments\n",
                 args.size());
    return kExitUsage;
  }
  const std::string format = FLAGS_format.empty() ? "csv" : FLAGS_format;
  if (format != "csv" && format != "json") {
    std::fprintf(stderr,
                 "bis export: --format: expected csv or json, got '%s'\n",
                 format.c_str());
    return kExitUsage;
  }
  if (FLAGS_table != "episodes" && FLAGS_table != "aggregates" &&
      FLAGS_table != "intervals" && FLAGS_table != "methods") {
    std::fprintf(stderr,
                 "bis export: --table: expected episodes, aggregates, "
                 "intervals or methods, got '%s'\n",
                 FLAGS_table.c_str());
    return kExitUsage;
  }
  try {
    bis::v1::ResultFile result;
    host::read_result(args[0], &result);
    host::Table table;
    try {
      if (FLAGS_table == "episodes") {
        table = host::episode_table(result);
      } else if (FLAGS_table == "aggregates") {
        table = host::aggregate_table(result);
      } else if (FLAGS_table == "intervals") {
        table = host::interval_table(result);
      } else {
        table = host::method_table(result);
      }
    } catch (const host::ExportError& e) {
      throw host::FileError(args[0] + ": " + e.what());
    }
    const std::string text =
        format == "csv" ? host::to_csv(table) : host::to_json(table);
    if (FLAGS_out.empty()) {
      std::fwrite(text.data(), 1, text.size(), stdout);
    } else {
      host::write_text_file(FLAGS_out, text, FLAGS_force);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bis export: %s\n", e.what());
    return kExitUsage;
  }
  return kExitOk;
}

}  // namespace bis::tools
