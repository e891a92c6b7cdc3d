// bis diff: compares two result files, ignoring provenance and timing, so CI
// can check a run against a golden result.
#include <gflags/gflags.h>

#include <cstdio>
#include <sstream>

#include "command.h"
#include "diff/result_diff.h"
#include "io/proto_io.h"
#include "results/result_format.h"

DEFINE_double(rtol, 0,
              "Relative tolerance; numbers differ when |a-b| > atol + "
              "rtol*|b|");
DEFINE_double(atol, 0, "Absolute tolerance (0 with rtol 0: exact)");
DEFINE_string(metrics, "",
              "Comma-separated Metrics fields to compare (default: all, "
              "plus seeds, traces and definitions)");

namespace bis::tools {
namespace {

// Exit code of a comparison that found differences.
constexpr int kExitDiffers = 1;

std::vector<std::string> split_commas(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}

}  // namespace

int run_diff(const std::vector<std::string>& args) {
  if (args.size() != 2) {
    std::fprintf(stderr,
                 "bis diff: expected two result files (bis diff A B), got %zu "
                 "argument%s\n",
                 args.size(), args.size() == 1 ? "" : "s");
    return kExitUsage;
  }
  try {
    host::DiffOptions options;
    options.rtol = FLAGS_rtol;
    options.atol = FLAGS_atol;
    options.metrics = split_commas(FLAGS_metrics);
    options.name_a = args[0];
    options.name_b = args[1];
    // Options first, so a misspelt metric is reported before files are read.
    host::check_metric_names(options.metrics);
    bis::v1::ResultFile a, b;
    host::read_result(args[0], &a);
    host::read_result(args[1], &b);
    const auto report = host::diff_results(a, b, options);
    for (const auto& d : report.differences)
      std::printf("%s\n", d.text.c_str());
    if (report.same()) {
      std::printf("same: %s and %s agree\n", args[0].c_str(), args[1].c_str());
      return kExitOk;
    }
    std::printf("%zu difference%s\n", report.differences.size(),
                report.differences.size() == 1 ? "" : "s");
    return kExitDiffers;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bis diff: %s\n", e.what());
    return kExitUsage;
  }
}

}  // namespace bis::tools
