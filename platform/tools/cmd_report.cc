// bis report: the paper's figures for a result file, as one offline HTML
// page.
#include <gflags/gflags.h>

#include <cstdio>
#include <filesystem>

#include "bis/experiment.pb.h"
#include "command.h"
#include "io/proto_io.h"
#include "loader/plugin_registry.h"
#include "report/report_data.h"
#include "report/report_page.h"
#include "results/result_format.h"

DECLARE_string(plugins);
DECLARE_string(out);
DECLARE_bool(force);
DECLARE_string(scenarios);
DEFINE_string(trace_robot, "",
              "Robot model of the trajectory figures (default: the first "
              "ball model)");
DEFINE_string(trace_methods, "",
              "Comma-separated methods of the trajectory figures; the first "
              "two are drawn side by side (default: sma,sss)");
DEFINE_string(trace_scenario, "",
              "Scenario of the trajectory figures (default: the first)");

namespace bis::tools {
namespace {

std::vector<std::string> split_list(const std::string& text) {
  std::vector<std::string> out;
  size_t start = 0;
  while (start <= text.size() && !text.empty()) {
    const size_t comma = text.find(',', start);
    const std::string item = text.substr(
        start, comma == std::string::npos ? std::string::npos : comma - start);
    if (!item.empty()) out.push_back(item);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

// Builds and writes the page; returns the number of notes it carries.
size_t write_report(const bis::v1::ResultFile& result,
                    const host::ReportSelection& selection,
                    const std::string& plugins,
                    const std::filesystem::path& path, bool overwrite) {
  const auto registry = host::load_plugins(plugins);
  const host::ReportData data =
      host::collect_report_data(result, selection, registry);
  host::write_text_file(path, host::report_html(result, data), overwrite);
  for (const auto& note : data.notes)
    std::fprintf(stderr, "note: %s\n", note.c_str());
  return data.notes.size();
}

}  // namespace

std::string write_experiment_report(
    const bis::v1::ResultFile& result, const std::string& experiment,
    const std::string& plugins, const std::string& path,
    const host::UncertaintyOptions& statistics) {
  host::ReportSelection selection;
  selection.best_effort = true;
  selection.uncertainty = statistics;
  // The experiment names its scenario folder relative to itself.
  bis::v1::Experiment spec;
  host::read_proto(experiment, &spec);
  selection.scenarios =
      std::filesystem::path(experiment).parent_path() / spec.scenarios();
  write_report(result, selection, plugins, path, true);
  return path;
}

int run_report(const std::vector<std::string>& args) {
  if (args.size() != 1 || FLAGS_out.empty()) {
    std::fprintf(stderr, "bis report: expected RESULT and --out=DIR\n");
    return kExitUsage;
  }
  try {
    bis::v1::ResultFile result;
    host::read_result(args[0], &result);
    host::ReportSelection selection;
    selection.robot = FLAGS_trace_robot;
    selection.methods = split_list(FLAGS_trace_methods);
    selection.scenario = FLAGS_trace_scenario;
    selection.scenarios = FLAGS_scenarios;
    selection.bundled = bundled_scenarios_dir();
    // A file from before results recorded their scenarios' hashes cannot
    // name the files it ran on: the figures that need none are drawn, and
    // the page says why the trajectories are missing.
    if (result.provenance().inputs_size() == 0 && FLAGS_scenarios.empty())
      selection.best_effort = true;
    std::filesystem::create_directories(FLAGS_out);
    const std::filesystem::path path =
        std::filesystem::path(FLAGS_out) / "report.html";
    write_report(result, selection, FLAGS_plugins, path, FLAGS_force);
    std::printf("report: %s\n", path.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bis report: %s\n", e.what());
    return kExitUsage;
  }
  return kExitOk;
}

}  // namespace bis::tools
