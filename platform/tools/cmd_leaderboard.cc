// bis leaderboard: the paper's hybrid-score table from real sweeps, track by
// track (the reproduction of Table I, then the platform's own track), every
// score with its uncertainty, and any third party's method joined in.
#include <gflags/gflags.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <optional>

#include "analysis/track_report.h"
#include "command.h"
#include "io/proto_io.h"
#include "io/safe_file.h"
#include "leaderboard_files.h"
#include "results/result_format.h"
#include "results/result_merge.h"
#include "robustness_track.h"

DECLARE_string(plugins);
DECLARE_bool(force);
DECLARE_int32(jobs);
DECLARE_string(experiment);
DEFINE_string(results, "results",
              "Folder of the tracks' result files (NAME.binpb per experiment, "
              "reused when their inputs match, else written), of the "
              "leaderboard (leaderboard.md) and the reports; or, with one "
              "experiment, its result file (the rest goes beside it)");
DEFINE_string(markdown, "",
              "Where to write the leaderboard in Markdown, with its JSON "
              "beside it (default: leaderboard.md in the results folder, or "
              "leaderboard_NAME+NAME.md for experiments other than the "
              "headline tracks, so those never overwrite it)");
DEFINE_string(report, "",
              "Where to write the HTML report of the first track (default: "
              "report.html beside leaderboard.md, named like it; further "
              "tracks get report_NAME.html); 'none' for no report");
DEFINE_string(contender, "",
              "An experiment whose controllers (with their grids, and the "
              "robot models it names) join every track: swept on the track's "
              "scenarios with its options and replications, and ranked with "
              "the same statistics");
DEFINE_string(contender_results, "",
              "Result files (comma-separated) of further configurations of a "
              "track's experiment; each joins the track whose scenarios, "
              "replications and options it shares");
DEFINE_string(tracks, "table1,paper",
              "Bundled tracks when no --experiment is given: comma-separated "
              "names of scenarios/NAME.experiment (table1, paper, crowd, "
              "interactive, efficiency, arms, paper_bis, robustness), or "
              "'all' for table1, paper, crowd, interactive, efficiency, arms "
              "and robustness. Each track's result is cached in --results "
              "like the headline ones. robustness: the worst case "
              "(falsification) and disturbance ladders of every method at "
              "its Table I configuration, in --results/robustness; once it "
              "is cached, the Table I track shows a worst-case column");
DEFINE_uint32(robustness_scenarios, 10,
              "The robustness track's falsification: scenarios searched per "
              "configuration (1 to 1000)");
DEFINE_uint32(robustness_seeds, 3,
              "The robustness track's falsification: searches per scenario "
              "(1 to 1000)");
DEFINE_uint32(robustness_budget, 160,
              "The robustness track's falsification: episodes per search");
DEFINE_int32(resamples, 2000,
             "Bootstrap resamples of the scenarios (1 to 1000000)");
DEFINE_int32(splits, 200,
             "Random half/half splits for the held-out (selection-corrected) "
             "score (0 to 100000)");

namespace bis::tools {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> split_commas(const std::string& text) {
  std::vector<std::string> out;
  size_t start = 0;
  while (start <= text.size()) {
    const size_t end = std::min(text.find(',', start), text.size());
    if (end > start) out.push_back(text.substr(start, end - start));
    start = end + 1;
  }
  return out;
}

// Where a track's files go.
struct Outputs {
  fs::path folder;
  std::optional<fs::path> single_result;  // --results named a file
  fs::path result_of(const std::string& name) const {
    return single_result ? *single_result : folder / (name + ".binpb");
  }
};

Outputs outputs(size_t tracks) {
  Outputs o;
  const fs::path given(FLAGS_results);
  if (host::is_binary_path(given) || given.extension() == ".txtpb") {
    if (tracks != 1)
      throw host::FileError(
          "--results: expected a folder when there are " +
          std::to_string(tracks) +
          " experiments (a result file takes one --experiment)");
    o.single_result = given;
    o.folder =
        given.parent_path().empty() ? fs::path(".") : given.parent_path();
  } else {
    o.folder = given;
  }
  std::error_code ec;
  fs::create_directories(o.folder, ec);
  return o;
}

// The contender's controllers on a track: the track's experiment with the
// contender's controllers (and robot models, where it names any), written
// beside the results so that the run is reproducible and its result cached.
// Empty when the contender names none of the track's models.
std::optional<fs::path> contender_experiment(const fs::path& track_file,
                                             const bis::v1::Experiment& track,
                                             const bis::v1::Experiment& c,
                                             const std::string& c_name,
                                             const Outputs& out) {
  bis::v1::Experiment e = track;
  e.set_name(track.name() + "+" + c_name);
  e.clear_title();
  e.clear_controllers();
  for (const auto& grid : c.controllers()) *e.add_controllers() = grid;
  if (c.robots_size() > 0) {
    e.clear_robots();
    for (const auto& r : c.robots())
      for (const auto& t : track.robots())
        if (t.plugin() == r.plugin() && t.label() == r.label())
          *e.add_robots() = t;
    if (e.robots_size() == 0) return std::nullopt;
  }
  const fs::path scenarios(track.scenarios());
  e.set_scenarios(scenarios.is_absolute()
                      ? scenarios.string()
                      : fs::absolute(track_file.parent_path() / scenarios)
                            .lexically_normal()
                            .string());
  const fs::path path = out.folder / (e.name() + ".experiment");
  write_derived_experiment(e, c_name + " on the track " + track.name() + ".",
                           path, FLAGS_force);
  return path;
}

struct Track {
  fs::path experiment;
  bis::v1::Experiment spec;
  bis::v1::ResultFile result;
};

// Sweeps (or reuses) every track's experiment and stores its result.
std::vector<Track> sweep_tracks(const std::vector<std::string>& experiments,
                                const Outputs& out, int jobs) {
  std::vector<Track> tracks;
  for (const auto& path : experiments) {
    Track t;
    t.experiment = path;
    host::read_proto(path, &t.spec);
    if (t.spec.name().empty()) t.spec.set_name(fs::path(path).stem());
    const fs::path result = out.result_of(t.spec.name());
    t.result = sweep_experiment(path, FLAGS_plugins, jobs, result.string());
    store_result(t.result, result, FLAGS_force);
    tracks.push_back(std::move(t));
  }
  return tracks;
}

// Sweeps the contender's controllers on every track it has a model of and
// appends them to the track's result (the stored track results stay the
// experiments' own).
void join_contender(const std::string& file, const Outputs& out, int jobs,
                    std::vector<Track>* tracks) {
  bis::v1::Experiment c;
  host::read_proto(file, &c);
  const std::string name =
      c.name().empty() ? fs::path(file).stem().string() : c.name();
  if (c.controllers_size() == 0)
    throw host::FileError(file + ": controllers: expected at least one");
  int joined = 0;
  for (auto& t : *tracks) {
    const auto path = contender_experiment(t.experiment, t.spec, c, name, out);
    if (!path) continue;
    ++joined;
    const fs::path result = out.folder / (path->stem().string() + ".binpb");
    const auto extra =
        sweep_experiment(path->string(), FLAGS_plugins, jobs, result.string());
    store_result(extra, result, FLAGS_force);
    host::append_configurations(&t.result, extra, result.string());
  }
  if (joined == 0)
    throw host::FileError(file +
                          ": robots: expected at least one robot model of a "
                          "track (plugin and label as in the track's "
                          "experiment)");
}

// Appends a result file of further configurations to the track whose
// scenarios, replications and options it shares.
void join_result(const std::string& file, std::vector<Track>* tracks) {
  bis::v1::ResultFile extra;
  host::read_result(file, &extra);
  // Why it fits none: for each track, the first of its scenarios,
  // replications and options that differ.
  std::string why;
  for (auto& t : *tracks) {
    const std::string what = host::incompatibility(t.result, extra);
    if (what.empty()) {
      host::append_configurations(&t.result, extra, file);
      return;
    }
    why += (why.empty() ? "" : ", ") + t.spec.name() + ": " +
           (what == "shard" ? std::string("one of them is a shard")
                            : "its " + what + " differ");
  }
  throw host::FileError(file + ": fits no track (" + why +
                        "); a result joins the track whose scenarios, "
                        "replications and options it shares");
}

// Where the reports go, one per track: `first` for the first, the others
// beside it as <stem>_<track>.html.
std::vector<fs::path> report_paths(const std::vector<std::string>& names,
                                   const fs::path& first) {
  std::vector<fs::path> paths;
  for (size_t i = 0; i < names.size(); ++i)
    paths.push_back(i == 0 ? first
                           : first.parent_path() /
                                 (first.stem().string() + "_" + names[i] +
                                  first.extension().string()));
  return paths;
}

// Writes the reports to `paths` (report_paths; none for --report=none);
// returns them.
std::vector<std::string> write_reports(const std::vector<Track>& tracks,
                                       const std::vector<fs::path>& paths,
                                       const host::UncertaintyOptions& stats) {
  std::vector<std::string> reports;
  for (size_t i = 0; i < paths.size() && i < tracks.size(); ++i)
    reports.push_back(
        write_experiment_report(tracks[i].result, tracks[i].experiment.string(),
                                FLAGS_plugins, paths[i].string(), stats));
  return reports;
}

// The names the tracks' experiments give themselves (their file's stem if
// none), which name their files.
std::vector<std::string> track_names(const std::vector<std::string>& files) {
  std::vector<std::string> names;
  for (const auto& f : files) {
    bis::v1::Experiment e;
    host::read_proto(f, &e);
    names.push_back(e.name().empty() ? fs::path(f).stem().string() : e.name());
  }
  return names;
}

}  // namespace

int run_leaderboard(const std::vector<std::string>& args) {
  if (!args.empty()) {
    std::fprintf(stderr, "bis leaderboard: unexpected argument '%s'\n",
                 args[0].c_str());
    return kExitUsage;
  }
  std::vector<std::string> experiments = split_commas(FLAGS_experiment);
  if (!experiments.empty() &&
      !gflags::GetCommandLineFlagInfoOrDie("tracks").is_default) {
    std::fprintf(stderr,
                 "bis leaderboard: --tracks and --experiment: expected one "
                 "of them (--tracks names bundled experiments)\n");
    return kExitUsage;
  }
  // The headline leaderboard (leaderboard.md) is the reproduction and the
  // platform track alone; any other choice of tracks writes files of its own
  // names, so the headline files are never overwritten by it.
  bool headline = false;
  // The robustness track is not a hybrid-score track: it runs apart.
  bool robustness = false;
  const std::string robustness_file =
      bundled_scenarios_dir() + "/robustness.experiment";
  if (experiments.empty()) {
    const std::vector<std::string> names =
        FLAGS_tracks == "all"
            ? std::vector<std::string>{"table1",      "paper",      "crowd",
                                       "interactive", "efficiency", "arms",
                                       "robustness"}
            : split_commas(FLAGS_tracks);
    if (names.empty()) {
      std::fprintf(stderr,
                   "bis leaderboard: --tracks: expected 'all' or track names "
                   "(table1, paper, crowd, interactive, efficiency, arms, "
                   "paper_bis, robustness)\n");
      return kExitUsage;
    }
    for (size_t i = 0; i < names.size(); ++i) {
      const std::string& n = names[i];
      if (std::find(names.begin(), names.begin() + i, n) != names.begin() + i) {
        std::fprintf(stderr, "bis leaderboard: --tracks: '%s' is named twice\n",
                     n.c_str());
        return kExitUsage;
      }
      const std::string file =
          bundled_scenarios_dir() + "/" + n + ".experiment";
      if (!fs::is_regular_file(file)) {
        std::fprintf(stderr,
                     "bis leaderboard: --tracks: no bundled track '%s' (%s "
                     "does not exist); expected table1, paper, crowd, "
                     "interactive, efficiency, arms, paper_bis or "
                     "robustness\n",
                     n.c_str(), file.c_str());
        return kExitUsage;
      }
      if (n == "robustness")
        robustness = true;
      else
        experiments.push_back(file);
    }
    headline = names == std::vector<std::string>{"table1", "paper"};
  }
  try {
    if (FLAGS_resamples < 1)
      throw std::invalid_argument("--resamples: expected at least 1");
    if (FLAGS_splits < 0)
      throw std::invalid_argument("--splits: expected 0 or more");
    const int jobs = jobs_or_cores(FLAGS_jobs);
    const Outputs out = outputs(std::max<size_t>(1, experiments.size()));
    // Other experiments than the headline ones write files of their own
    // names into a shared results folder, so the headline leaderboard and
    // report are never overwritten by a custom one.
    const std::vector<std::string> names = track_names(experiments);
    std::string suffix;
    if (!headline && !out.single_result) {
      for (const auto& n : names) suffix += (suffix.empty() ? "_" : "+") + n;
      if (robustness) suffix += suffix.empty() ? "_robustness" : "+robustness";
    }
    const fs::path markdown =
        FLAGS_markdown.empty() ? out.folder / ("leaderboard" + suffix + ".md")
                               : fs::path(FLAGS_markdown);
    const fs::path json =
        markdown.parent_path() / (markdown.stem().string() + ".json");
    std::vector<fs::path> report_files;
    if (FLAGS_report != "none")
      report_files = report_paths(
          names, FLAGS_report.empty()
                     ? markdown.parent_path() / ("report" + suffix + ".html")
                     : fs::path(FLAGS_report));
    // Checked before anything runs, so a refusal costs no sweep.
    check_replaceable(markdown, Output::kMarkdown, FLAGS_force);
    // A leaderboard of no hybrid track (the robustness track alone) has no
    // JSON: that holds tracks.
    if (!experiments.empty())
      check_replaceable(json, Output::kJson, FLAGS_force);
    for (const auto& r : report_files)
      check_replaceable(r, Output::kReport, FLAGS_force);
    // The robustness track's page: the first report when it is the only
    // track, else beside the first as <stem>_robustness.html.
    std::optional<fs::path> robust_report;
    if (robustness && FLAGS_report != "none") {
      const fs::path first =
          FLAGS_report.empty()
              ? markdown.parent_path() / ("report" + suffix + ".html")
              : fs::path(FLAGS_report);
      robust_report =
          experiments.empty()
              ? first
              : first.parent_path() / (first.stem().string() + "_robustness" +
                                       first.extension().string());
      check_replaceable(*robust_report, Output::kReport, FLAGS_force);
    }
    // First, so that the worst-case column below reads its fresh result.
    std::optional<RobustnessTrack> robust;
    if (robustness)
      robust = run_robustness_track(
          robustness_file, out.folder, FLAGS_plugins, jobs, FLAGS_force,
          FLAGS_resamples,
          {FLAGS_robustness_scenarios, FLAGS_robustness_seeds,
           FLAGS_robustness_budget});
    std::vector<Track> tracks = sweep_tracks(experiments, out, jobs);
    if (!FLAGS_contender.empty())
      join_contender(FLAGS_contender, out, jobs, &tracks);
    for (const auto& file : split_commas(FLAGS_contender_results))
      join_result(file, &tracks);

    host::UncertaintyOptions stats;
    stats.resamples = FLAGS_resamples;
    stats.splits = FLAGS_splits;
    // The worst-case column: only from a cached robustness result that is
    // current (this binary, plugins and files) and of the track's world.
    const bool robust_cache = fs::is_regular_file(robustness_file);
    std::vector<host::TrackAnalysis> analyses;
    for (const auto& t : tracks) {
      analyses.push_back(host::analyze_track(
          t.result, t.spec.title().empty() ? t.spec.name() : t.spec.title(),
          t.spec.paper_table(), stats));
      if (robust_cache) {
        analyses.back().worst_case = cached_worst_case(
            out.folder, robustness_file, FLAGS_plugins, t.result);
        // Beside the worst case only: the same configurations.
        if (!analyses.back().worst_case.empty())
          analyses.back().certificates =
              cached_certificates(out.folder, robustness_file, FLAGS_plugins);
      }
    }
    host::write_text_file(markdown,
                          host::tracks_markdown(analyses) +
                              (robust ? robustness_markdown(*robust) : ""),
                          true);
    if (!experiments.empty())
      host::write_text_file(json, host::leaderboard_json(analyses), true);
    std::vector<std::string> reports =
        write_reports(tracks, report_files, stats);
    if (robust_report) {
      host::write_text_file(*robust_report, robustness_report(*robust), true);
      reports.push_back(robust_report->string());
    }
    std::printf(
        "Hybrid score: the largest mean efficiency over a method's grid among "
        "configurations with < 0.05 collisions per episode; 95%% bootstrap "
        "interval over scenarios (%d resamples); P(best): probability of the "
        "model's highest score; held-out: chosen on half the scenarios, "
        "scored on the other half; ! the paper's value lies outside our "
        "interval.\n",
        stats.resamples);
    for (const auto& a : analyses)
      std::printf("\n%s", host::track_text(a).c_str());
    if (robust) std::printf("\n%s", robustness_text(*robust).c_str());
    std::printf("\n");
    for (const auto& t : tracks)
      std::printf("result: %s\n",
                  out.result_of(t.spec.name()).string().c_str());
    if (robust)
      std::printf("result: %s\n",
                  (robust->folder / "falsification.binpb").string().c_str());
    if (experiments.empty())
      std::printf("leaderboard: %s\n", markdown.string().c_str());
    else
      std::printf("leaderboard: %s, %s\n", markdown.string().c_str(),
                  json.string().c_str());
    for (const auto& r : reports) std::printf("report: %s\n", r.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bis leaderboard: %s\n", e.what());
    return kExitUsage;
  }
  return kExitOk;
}

}  // namespace bis::tools
