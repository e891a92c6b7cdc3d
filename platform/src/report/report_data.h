// What the report and the replay need beyond a result file: the bootstrap
// uncertainty of every hybrid score, episodes re-simulated with their traces
// (result files of sweeps carry none) and each method's safety correction
// over the (d, d_dot) plane of a ball model.
#ifndef BIS_HOST_REPORT_REPORT_DATA_H_
#define BIS_HOST_REPORT_REPORT_DATA_H_

#include <filesystem>
#include <string>
#include <vector>

#include "analysis/equal_safety.h"
#include "analysis/method_analysis.h"
#include "analysis/uncertainty.h"
#include "bis/result.pb.h"
#include "loader/plugin_registry.h"
#include "run/run_plan.h"
#include "scenario/scenario_set.h"

namespace bis::host {

/// The configuration of a result file as a runnable spec: plugins looked up
/// in `registry`, parameters re-checked. Throws AnalysisError when the
/// rebuilt id differs from the stored one (the seed derives from the id,
/// so the episode would not be the one that was swept), LoadError or
/// ParamError when a plugin or parameter is unknown.
ConfigSpec config_spec(const bis::v1::Configuration& configuration,
                       const PluginRegistry& registry);

/// The scenario `name` of `result` as it was run: the file whose content
/// hash the result's provenance records for it, searched in `given` (a file
/// or folder) when it is not empty, else in every bundled set (each folder
/// of `bundled`), and validated under the result's options. Throws
/// FileError naming the scenario, its hash and where it looked when no file
/// has that content (saying which same-named file differs), and for a
/// result that records no hash (written before bis kept them) when `given`
/// is empty: such a scenario is looked up by name in `given` only.
LoadedScenario locate_scenario(const bis::v1::ResultFile& result,
                               const std::string& name,
                               const std::filesystem::path& given,
                               const std::filesystem::path& bundled);

/// Runs configuration `configuration` of `result` on `scenario` again with
/// the result's options and tracing on. Seeds derive from the scenario and
/// the configuration id only, so with the same binary, plugins and scenario
/// file the episode equals the stored one plus its trace.
bis::v1::Episode resimulate(const bis::v1::ResultFile& result,
                            int configuration, const LoadedScenario& scenario,
                            const PluginRegistry& registry);

/// The stored episode of (configuration, scenario), or nullptr.
const bis::v1::Episode* find_episode(const bis::v1::ResultFile& result,
                                     int configuration,
                                     const std::string& scenario);

/// The configuration that stands for a method in the figures: its
/// hybrid-score configuration, else its safest frontier vertex, else its
/// first point; -1 when it has no points.
int representative_configuration(const MethodAnalysis& method);

/// Which episode and methods the report traces.
struct ReportSelection {
  /// Robot model of the profiles and paths; empty: the first ball model
  /// of the result, else its first robot.
  std::string robot;
  /// Methods (controller labels) of the profiles; the first two are drawn
  /// side by side. Empty: sma and sss when both ran (the paper's
  /// comparison), else the robot's first two methods.
  std::vector<std::string> methods;
  /// Scenario name; empty: the result's first scenario.
  std::string scenario;
  /// Where to find it (file or folder); empty: the bundled sets under
  /// `bundled`, by the content hash the result records (locate_scenario).
  std::filesystem::path scenarios;
  std::filesystem::path bundled;
  /// When true, a failure to re-simulate becomes a note in the report
  /// instead of an exception (bis leaderboard must not fail for it).
  bool best_effort = false;
  /// The bootstrap behind the intervals and probabilities of the figures.
  /// The defaults are the leaderboard's (2000 resamples of the scenarios,
  /// 200 splits, seed 1), so a report and the leaderboard of the same
  /// result print the same numbers; a figure would do with 1000 resamples,
  /// but the whole analysis of the paper experiment takes well under a
  /// second either way.
  UncertaintyOptions uncertainty;
};

/// The controller's d_min in `config` in a world of `length_scale`: the
/// given value, else the declared default times length_scale (a default
/// length follows the scale, bis::LengthParam; 0 or 1: the default itself);
/// 0 when the controller declares none.
double controller_d_min(const ConfigSpec& config, double length_scale = 1.0);

/// A re-simulated episode of one method.
struct TracedEpisode {
  std::string method;
  int configuration = -1;
  double d_min = 0;  // controller_d_min of the configuration (0: none)
  bis::v1::Episode episode;
  /// Its metrics equal the stored episode's (false: inputs changed since).
  bool matches_result = false;
};

/// The safety correction of one method over a (d, d_dot) grid.
struct PhaseField {
  std::string method;
  std::string robot;
  int configuration = -1;        // index into ResultFile.configurations
  std::vector<double> d, d_dot;  // cell centres, m and m/s
  /// (u - u0) . e for u0 = 0, e the unit vector from the human to the
  /// robot (> 0 pushes the robot away), m/s^2; [j * d.size() + i] for
  /// d_dot[j], d[i].
  std::vector<double> correction;
  double u_max = 1;  // largest control bound, for the colour scale
};

struct ReportData {
  std::vector<RobotAnalysis> robots;
  /// short_labels of the result's configurations (report/config_labels.h):
  /// what the figures print; the full id is in their tooltips.
  std::vector<std::string> labels;
  /// analyze_uncertainty of each robot model, aligned with `robots` (an
  /// empty ModelUncertainty, resamples 0, for a model without samples).
  std::vector<ModelUncertainty> uncertainty;
  UncertaintyOptions uncertainty_options;  // what `uncertainty` used
  /// The methods against their baselines at equal safety, on the same
  /// resamples, aligned with `robots`; empty when the result declares no
  /// baseline (declares_baselines).
  std::vector<ModelEqualSafety> equal_safety;
  std::string robot;           // of the traced episodes
  std::string scenario;        // of the traced episodes
  double frame_period = 0.05;  // s, of that scenario
  /// The metrics' collision distance in that scenario (m): 1 m times its
  /// length_scale (sim/episode.h, scaled_for).
  double collision_distance = 1.0;
  std::vector<TracedEpisode> episodes;
  std::vector<PhaseField> phases;
  /// Why a figure is missing or may differ, one sentence each.
  std::vector<std::string> notes;
};

/// The entry of `method` (a controller label) in `model`, or nullptr.
const MethodUncertainty* find_method(const ModelUncertainty& model,
                                     const std::string& method);

/// Analyses `result` (trade-off points, frontiers, hybrid scores and their
/// uncertainty with selection.uncertainty, and the declared baselines at
/// equal safety on the same resamples), re-simulates the selected
/// episodes and evaluates the phase fields (each method of the result's
/// first ball model, at its representative configuration). Throws
/// AnalysisError for episodes model_samples refuses (always) and for a bad
/// selection, FileError, LoadError or ParamError (unless
/// selection.best_effort).
ReportData collect_report_data(const bis::v1::ResultFile& result,
                               const ReportSelection& selection,
                               const PluginRegistry& registry);

/// The phase field of `config` (a ball model: state (p, v), control the
/// acceleration) on `d_count` x `rate_count` cells of d in (0, d_max],
/// d_dot in [-rate_max, rate_max]. Each cell calls a fresh controller
/// instance once, with the robot on the x axis at distance d moving at
/// d_dot, the human static at the origin, and u0 = 0.
PhaseField phase_field(const ConfigSpec& config, double dt, double d_max,
                       double rate_max, int d_count, int rate_count);

}  // namespace bis::host

#endif  // BIS_HOST_REPORT_REPORT_DATA_H_
