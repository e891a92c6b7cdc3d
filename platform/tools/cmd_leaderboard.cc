// bis leaderboard: the paper's hybrid-score table from a real sweep.
#include <gflags/gflags.h>

#include <cstdio>
#include <filesystem>

#include "analysis/leaderboard_report.h"
#include "analysis/method_analysis.h"
#include "command.h"
#include "io/proto_io.h"

DECLARE_string(plugins);
DECLARE_bool(force);
DECLARE_int32(jobs);
DECLARE_string(experiment);
DEFINE_string(results, "results/paper.binpb",
              "Result file of the sweep: reused when its inputs match, else "
              "written");
DEFINE_string(markdown, "results/leaderboard.md",
              "Where to write the leaderboard in Markdown");
DEFINE_string(report, "results/report.html",
              "Where to write the HTML report with the figures (empty: none)");

namespace bis::tools {

int run_leaderboard(const std::vector<std::string>& args) {
  if (!args.empty()) {
    std::fprintf(stderr, "bis leaderboard: unexpected argument '%s'\n",
                 args[0].c_str());
    return kExitUsage;
  }
  const std::string experiment =
      FLAGS_experiment.empty() ? bundled_scenarios_dir() + "/paper.experiment"
                               : FLAGS_experiment;
  try {
    const int jobs = jobs_or_cores(FLAGS_jobs);
    const auto result =
        sweep_experiment(experiment, FLAGS_plugins, jobs, FLAGS_results);
    const auto robots = host::analyze_results(result);
    const std::string markdown = host::leaderboard_markdown(result, robots);
    // The sweep's own result file is replaced when its inputs changed; a
    // file from elsewhere is not, unless --force.
    bool replace = FLAGS_force;
    if (std::filesystem::exists(FLAGS_results)) {
      bis::v1::ResultFile old;
      try {
        host::read_proto(FLAGS_results, &old);
        replace = replace || old.provenance().command().find(" leaderboard") !=
                                 std::string::npos;
      } catch (const std::exception&) {
      }
      if (old.provenance().input_fingerprint() !=
          result.provenance().input_fingerprint()) {
        if (!replace)
          throw host::FileError(FLAGS_results +
                                ": exists and was not written by bis "
                                "leaderboard (pass --force to replace it)");
        host::write_proto(FLAGS_results, result, true);
      }
    } else {
      host::write_proto(FLAGS_results, result, false);
    }
    host::write_text_file(FLAGS_markdown, markdown, true);
    if (!FLAGS_report.empty())
      write_experiment_report(result, experiment, FLAGS_plugins, FLAGS_report);
    std::printf(
        "Hybrid scores (max mean efficiency with < 0.05 collisions per "
        "episode) of %s: %d scenarios, %d configurations\n\n%s",
        result.experiment().c_str(), result.scenarios_size(),
        result.configurations_size(),
        host::score_table_text(
            host::hybrid_score_table(robots, host::HybridRule::kBis))
            .c_str());
    std::printf("\nStrict variant (no collision at all):\n%s",
                host::score_table_text(
                    host::hybrid_score_table(robots, host::HybridRule::kStrict))
                    .c_str());
    std::printf("\nresult: %s\nleaderboard: %s\n", FLAGS_results.c_str(),
                FLAGS_markdown.c_str());
    if (!FLAGS_report.empty())
      std::printf("report: %s\n", FLAGS_report.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bis leaderboard: %s\n", e.what());
    return kExitUsage;
  }
  return kExitOk;
}

}  // namespace bis::tools
