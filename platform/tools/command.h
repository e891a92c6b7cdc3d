// The `bis` command's subcommands and what they share.
#ifndef BIS_TOOLS_COMMAND_H_
#define BIS_TOOLS_COMMAND_H_

#include <string>
#include <vector>

#include "analysis/uncertainty.h"
#include "bis/result.pb.h"

namespace bis::tools {

/// A subcommand: `bis <name> [flags]`. Its flags are defined in `source`
/// (a file of this folder), which is how --help finds them.
struct Command {
  const char* name;
  const char* summary;
  const char* usage;
  const char* source;
  const char* shared_flags;  // comma-separated flags of common_flags.cc
  int (*run)(const std::vector<std::string>& args);
};

/// All subcommands, in the order `bis --help` lists them.
const std::vector<Command>& commands();

int run_plugins(const std::vector<std::string>& args);
int run_run(const std::vector<std::string>& args);
int run_generate(const std::vector<std::string>& args);
int run_import_original(const std::vector<std::string>& args);
int run_diff(const std::vector<std::string>& args);
int run_export(const std::vector<std::string>& args);
int run_sweep(const std::vector<std::string>& args);
int run_merge(const std::vector<std::string>& args);
int run_falsify(const std::vector<std::string>& args);
int run_certify(const std::vector<std::string>& args);
int run_kernel(const std::vector<std::string>& args);
int run_leaderboard(const std::vector<std::string>& args);
int run_report(const std::vector<std::string>& args);
int run_replay(const std::vector<std::string>& args);

/// Writes the HTML report of `result`, a sweep of `experiment` (whose
/// scenarios the traced figures are re-simulated on), to `path`, replacing
/// it; figures that cannot be made become notes in the page; `statistics`
/// are the bootstrap's options (the leaderboard's). Returns path.
std::string write_experiment_report(const bis::v1::ResultFile& result,
                                    const std::string& experiment,
                                    const std::string& plugins,
                                    const std::string& path,
                                    const host::UncertaintyOptions& statistics);
int run_frontier(const std::vector<std::string>& args);

/// Exit codes: 0 success, 1 a run that completed with a negative finding
/// (e.g. differences), 2 bad input or usage.
inline constexpr int kExitOk = 0;
inline constexpr int kExitUsage = 2;

/// `jobs`, or one per core when 0.
int jobs_or_cores(int jobs);

/// Plans and runs an experiment on `jobs` threads with a progress bar, and
/// fills the provenance (with the input fingerprint). When `reusable` names
/// a result file with the same input fingerprint, returns it instead.
bis::v1::ResultFile sweep_experiment(const std::string& experiment,
                                     const std::string& plugins, int jobs,
                                     const std::string& reusable);

/// The command line as typed, for provenance.
std::string command_line();

/// The folder of the bundled scenario sets and experiments.
std::string bundled_scenarios_dir();

/// Values of a repeatable flag (e.g. --param a=1 --param b=2 or
/// --param=a=1,b=2), extracted from the arguments before gflags sees them.
std::vector<std::string> take_repeated_flag(std::vector<std::string>* args,
                                            const std::string& name);

}  // namespace bis::tools

#endif  // BIS_TOOLS_COMMAND_H_
