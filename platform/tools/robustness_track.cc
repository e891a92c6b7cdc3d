#include "robustness_track.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <map>
#include <set>

#include "certify/certify.h"
#include "command.h"
#include "experiment/experiment_plan.h"
#include "falsify/falsification_run.h"
#include "io/proto_io.h"
#include "io/safe_file.h"
#include "leaderboard_files.h"
#include "loader/plugin_registry.h"
#include "report/replay_page.h"
#include "report/report_data.h"
#include "results/fingerprint.h"
#include "results/provenance.h"
#include "scenario/scenario_set.h"
#include "sim/episode_request.h"
#include "summary.h"

namespace bis::tools {
namespace fs = std::filesystem;

namespace {

// The track's plan: the experiment on its first `scenarios`.
host::RunPlan track_plan(const std::string& experiment,
                         const host::PluginRegistry& registry,
                         uint32_t scenarios) {
  host::RunPlan plan = host::load_experiment(experiment, registry);
  if (plan.scenarios.size() > scenarios) plan.scenarios.resize(scenarios);
  return plan;
}

host::FalsificationRequest track_request(const fs::path& folder, int jobs,
                                         const RobustnessSize& size) {
  host::FalsificationRequest r;
  r.settings.budget = size.budget;
  r.settings.seed = 1;
  r.seeds = size.seeds;
  r.out = folder;
  r.overwrite = true;
  r.jobs = jobs;
  return r;
}

// Sweeps every ladder of the track (each a derived experiment beside the
// results, swept or reused like a track) and reads its degradation.
std::vector<host::DegradationRow> run_ladders(const std::string& experiment,
                                              const fs::path& folder,
                                              const std::string& plugins,
                                              int jobs, bool force,
                                              int resamples) {
  bis::v1::Experiment base;
  host::read_proto(experiment, &base);
  if (base.name().empty()) base.set_name(fs::path(experiment).stem());
  if (base.disturbances_size() > 0 || base.options().has_disturbances())
    throw host::FileError(experiment +
                          ": disturbances: expected none in the robustness "
                          "track's experiment (its ladders add them)");
  const fs::path scenarios(base.scenarios());
  base.set_scenarios(
      scenarios.is_absolute()
          ? scenarios.string()
          : fs::absolute(fs::path(experiment).parent_path() / scenarios)
                .lexically_normal()
                .string());
  std::vector<host::DegradationRow> rows;
  for (const Ladder& ladder : robustness_ladders()) {
    bis::v1::Experiment e = base;
    e.set_name(base.name() + "_" + ladder.disturbance);
    e.clear_title();
    auto* axis = e.add_disturbances();
    axis->set_name(ladder.disturbance);
    axis->add_values(0);
    for (double v : ladder.values) axis->add_values(v);
    const fs::path path =
        folder / ("ladder_" + std::string(ladder.disturbance) + ".experiment");
    write_derived_experiment(e,
                             "the " + std::string(ladder.disturbance) +
                                 " ladder of the track " + base.name() + ".",
                             path, force);
    const fs::path result_path =
        folder / ("ladder_" + std::string(ladder.disturbance) + ".binpb");
    const bis::v1::ResultFile result =
        sweep_experiment(path.string(), plugins, jobs, result_path.string());
    store_result(result, result_path, force);
    for (auto& row : host::degradation_rows(result, ladder.disturbance,
                                            resamples, /*seed=*/1))
      rows.push_back(std::move(row));
  }
  return rows;
}

// Certifies every configuration of the track (bis certify's defaults)
// against its first scenario, into folder/certificates.binpb: a few seconds,
// deterministic, so it is simply redone with the track.
bis::v1::CertificateSet certify_track(const std::string& experiment,
                                      const host::PluginRegistry& registry,
                                      const fs::path& folder) {
  const auto t0 = std::chrono::steady_clock::now();
  const host::RunPlan plan = track_plan(experiment, registry, 1);
  const fs::path out = folder / "certificates";
  fs::create_directories(out / "counterexamples");
  bis::v1::CertificateSet set;
  set.set_schema_version(1);
  set.set_experiment(experiment);
  for (size_t c = 0; c < plan.configs.size(); ++c) {
    host::RunPlan one = plan;
    one.configs = {plan.configs[c]};
    *set.add_certificates() = host::certify(
        one, host::CertifySettings{}, out, true, "c" + std::to_string(c) + "_");
  }
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0)
          .count();
  host::fill_provenance(
      set.mutable_provenance(),
      host::plugins_used(registry, host::result_skeleton(plan), plan.human), 1,
      command_line(), wall);
  const host::InputManifest inputs = host::input_manifest(experiment, plan);
  set.mutable_provenance()->set_input_fingerprint(host::fingerprint_of(inputs));
  host::store_manifest(inputs, set.mutable_provenance());
  host::write_proto(folder / "certificates.binpb", set, true);
  return set;
}

// Per model and method, the search whose collision came closest to the
// recording (the least margin), in first-appearance order.
std::vector<const bis::v1::Search*> closest_counterexamples(
    const bis::v1::FalsificationResult& f) {
  std::map<std::pair<std::string, std::string>, size_t> index;
  std::vector<const bis::v1::Search*> out;
  for (const auto& s : f.searches()) {
    if (!s.found() || s.counterexamples_size() == 0) continue;
    const auto key = std::make_pair(s.configuration().robot(),
                                    s.configuration().controller_label());
    const auto [it, fresh] = index.emplace(key, out.size());
    if (fresh)
      out.push_back(&s);
    else if (s.robustness_margin() < out[it->second]->robustness_margin())
      out[it->second] = &s;
  }
  return out;
}

// The replay page of a search's counterexample: its configuration run on
// it again with the trace on. The episode must collide, as the search
// recorded: otherwise the counterexample would not be one.
std::string counterexample_replay(const bis::v1::Search& s,
                                  const bis::v1::Options& options,
                                  const fs::path& scenario_file,
                                  const host::PluginRegistry& registry) {
  bis::v1::ResultFile one;
  *one.mutable_options() = options;
  *one.add_configurations() = s.configuration();
  one.set_experiment("run");
  host::RunPlan probe;
  host::set_options(&probe, options);
  const auto loaded = host::load_scenarios(
      scenario_file, {.default_interactive = probe.options.interactive,
                      .lookahead = probe.options.bis_lookahead});
  const bis::v1::Episode e = host::resimulate(one, 0, loaded.at(0), registry);
  if (e.metrics().collision_frames() != s.best_metrics().collision_frames())
    throw std::logic_error(scenario_file.string() +
                           ": the counterexample's episode has " +
                           std::to_string(e.metrics().collision_frames()) +
                           " collision frames, its search recorded " +
                           std::to_string(s.best_metrics().collision_frames()));
  const host::ConfigSpec spec = host::config_spec(s.configuration(), registry);
  host::ReplayData data = host::replay_data(
      spec, e, loaded[0].scenario.frame_period(),
      s.configuration().robot() + "/" + s.configuration().controller_label() +
          " on " + loaded[0].scenario.name(),
      host::scaled_for(loaded[0].scenario, host::EpisodeOptions{}));
  data.configuration = s.configuration().id();
  return host::replay_html(data);
}

// The links of the closest counterexamples, writing their replays into
// `folder`/replays (rewritten each time: they follow from the result).
std::vector<host::CounterexampleLink> counterexample_links(
    const bis::v1::FalsificationResult& f, const fs::path& folder,
    const host::PluginRegistry& registry) {
  std::vector<host::CounterexampleLink> links;
  const auto best = closest_counterexamples(f);
  if (!best.empty()) fs::create_directories(folder / "replays");
  for (const bis::v1::Search* s : best) {
    host::CounterexampleLink link;
    link.robot = s->configuration().robot();
    link.method = s->configuration().controller_label();
    link.margin = s->robustness_margin();
    link.scenario_href = s->counterexamples(0);
    link.reproduce = s->reproduce();
    const fs::path scenario = folder / s->counterexamples(0);
    link.replay_href = "replays/" + scenario.stem().string() + ".html";
    host::write_text_file(
        folder / link.replay_href,
        counterexample_replay(*s, f.options().options(), scenario, registry),
        true);
    links.push_back(std::move(link));
  }
  return links;
}

}  // namespace

const std::vector<Ladder>& robustness_ladders() {
  static const std::vector<Ladder> ladders = {
      {"measurement_noise_scale", {2, 4, 8}},
      {"measurement_delay_frames", {1, 2, 4}},
      {"dropout_probability", {0.2, 0.5, 0.8}},
      {"measurement_bias", {0.1, 0.3, 1}},
      {"control_delay_frames", {1, 2, 4}},
      {"actuator_lag", {0.05, 0.1, 0.2}},
      {"control_noise_sigma", {0.1, 0.3, 1}},
      // Above 1 the controller believes its actuators stronger than they
      // are, the direction that costs safety.
      {"model_mismatch_g_scale", {1.5, 2, 3}},
      {"human_speed_factor", {1.25, 1.5, 2}},
  };
  return ladders;
}

RobustnessTrack run_robustness_track(const std::string& experiment,
                                     const fs::path& results,
                                     const std::string& plugins, int jobs,
                                     bool force, int resamples,
                                     const RobustnessSize& size) {
  if (size.scenarios < 1 || size.scenarios > 1000)
    throw std::invalid_argument(
        "--robustness_scenarios: expected 1 to 1000, got " +
        std::to_string(size.scenarios));
  if (size.seeds < 1 || size.seeds > 1000)
    throw std::invalid_argument("--robustness_seeds: expected 1 to 1000, got " +
                                std::to_string(size.seeds));
  auto registry = host::load_plugins(plugins);
  host::RunPlan plan = track_plan(experiment, registry, size.scenarios);
  RobustnessTrack track;
  track.folder = results / plan.experiment;
  const fs::path result_path = track.folder / "falsification.binpb";
  const host::InputManifest inputs = host::input_manifest(experiment, plan);
  const std::string fingerprint = host::fingerprint_of(inputs);
  host::FalsificationRequest request = track_request(track.folder, jobs, size);
  try {
    host::check_settings(request.settings);
  } catch (const std::invalid_argument& e) {
    // Its --budget is this command's --robustness_budget.
    std::string what = e.what();
    if (what.rfind("--budget", 0) == 0) what = "--robustness_" + what.substr(2);
    throw std::invalid_argument(what);
  }
  bis::v1::FalsificationOptions wanted =
      host::settings_record(request.settings, plan.options_message);
  wanted.set_seeds(request.seeds);

  std::error_code ec;
  if (fs::exists(fs::symlink_status(result_path, ec))) {
    bis::v1::FalsificationResult old;
    bool ours = force;
    try {
      // A link is never taken for a result the leaderboard wrote.
      if (!host::is_plain_file(result_path))
        throw host::FileError("not a file");
      host::read_proto(result_path, &old);
      ours = ours || old.provenance().command().find(" leaderboard") !=
                         std::string::npos;
    } catch (const std::exception&) {
    }
    if (old.provenance().input_fingerprint() == fingerprint &&
        host::serialize_deterministic(old.options()) ==
            host::serialize_deterministic(wanted)) {
      track.falsification = std::move(old);
      track.rows = host::worst_case_rows(track.falsification);
      track.reused = true;
      std::fprintf(stderr, "reusing %s (same inputs)\n", result_path.c_str());
      track.counterexamples =
          counterexample_links(track.falsification, track.folder, registry);
      track.degradation = run_ladders(experiment, track.folder, plugins, jobs,
                                      force, resamples);
      track.certificates = certify_track(experiment, registry, track.folder);
      track.certificate_rows = host::certificate_rows(track.certificates);
      return track;
    }
    if (!ours)
      throw host::FileError(result_path.string() +
                            ": exists and was not written by bis leaderboard "
                            "(pass --force to replace it)");
  }
  fs::create_directories(track.folder / "counterexamples");
  const auto t0 = std::chrono::steady_clock::now();
  Progress progress("falsify " + plan.experiment);
  track.falsification = host::run_falsification(
      plan, request, [&](size_t d, size_t n) { progress.update(d, n); });
  progress.finish();
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0)
          .count();
  host::fill_provenance(
      track.falsification.mutable_provenance(),
      host::plugins_used(registry, host::result_skeleton(plan), plan.human),
      jobs, command_line(), wall);
  track.falsification.mutable_provenance()->set_input_fingerprint(fingerprint);
  host::store_manifest(inputs, track.falsification.mutable_provenance());
  host::write_proto(result_path, track.falsification, true);
  track.rows = host::worst_case_rows(track.falsification);
  track.counterexamples =
      counterexample_links(track.falsification, track.folder, registry);
  track.degradation =
      run_ladders(experiment, track.folder, plugins, jobs, force, resamples);
  track.certificates = certify_track(experiment, registry, track.folder);
  track.certificate_rows = host::certificate_rows(track.certificates);
  return track;
}

std::vector<host::CertificateRow> cached_certificates(
    const fs::path& results, const std::string& experiment,
    const std::string& plugins) {
  const fs::path path = results / "robustness" / "certificates.binpb";
  if (!host::is_plain_file(path)) return {};
  bis::v1::CertificateSet set;
  try {
    host::read_proto(path, &set);
  } catch (const std::exception&) {
    return {};
  }
  auto registry = host::load_plugins(plugins);
  const std::string now =
      host::input_fingerprint(experiment, track_plan(experiment, registry, 1));
  if (set.provenance().input_fingerprint() != now) return {};
  return host::certificate_rows(set);
}

std::vector<host::WorstCaseRow> cached_worst_case(
    const fs::path& results, const std::string& experiment,
    const std::string& plugins, const bis::v1::ResultFile& track) {
  const fs::path path = results / "robustness" / "falsification.binpb";
  if (!host::is_plain_file(path)) return {};
  bis::v1::FalsificationResult f;
  try {
    host::read_proto(path, &f);
  } catch (const std::exception&) {
    return {};
  }
  // Made by this binary with these plugins and files, else stale: the
  // fingerprint the track on as many scenarios would have now.
  std::set<std::string> searched;
  for (const auto& s : f.searches()) searched.insert(s.base_scenario());
  if (searched.empty()) return {};
  auto registry = host::load_plugins(plugins);
  const std::string now = host::input_fingerprint(
      experiment,
      track_plan(experiment, registry, static_cast<uint32_t>(searched.size())));
  if (f.provenance().input_fingerprint() != now) return {};
  // Its world must be the track's: the same options, scenarios among the
  // track's (by name; the input fingerprints already bind the files).
  bis::v1::Options a = f.options().options(), b = track.options();
  a.clear_trace();
  b.clear_trace();
  if (host::serialize_deterministic(a) != host::serialize_deterministic(b))
    return {};
  const std::set<std::string> names(track.scenarios().begin(),
                                    track.scenarios().end());
  for (const auto& s : f.searches())
    if (names.count(s.base_scenario()) == 0) return {};
  return host::worst_case_rows(f);
}

namespace {

std::string counterexample_list(const RobustnessTrack& t) {
  if (t.counterexamples.empty()) return "";
  const std::string dir = t.folder.string();
  std::string out =
      "\n### Counterexamples\n\nPer model and method, the collision found "
      "closest to a recorded human (its margin); each is an ordinary "
      "scenario file, with its replay beside it. Reproduce it in `" +
      dir +
      "` with the command given (it writes run.binpb), then `bis replay "
      "run.binpb --episode=0 --out=replay.html` draws it again.\n\n"
      "| model | method | margin (m) | counterexample | replay | reproduce "
      "(in " +
      dir + ") |\n|---|---|---:|---|---|---|\n";
  const std::string base = t.folder.filename().string() + "/";
  for (const auto& c : t.counterexamples) {
    char margin[32];
    std::snprintf(margin, sizeof margin, "%.2f", c.margin);
    out += "| " + c.robot + " | " + c.method + " | " + margin + " | [" +
           fs::path(c.scenario_href).filename().string() + "](" + base +
           c.scenario_href + ") | " +
           (c.replay_href.empty() ? std::string("-")
                                  : "[replay](" + base + c.replay_href + ")") +
           " | `" + c.reproduce + "` |\n";
  }
  return out;
}

// "600 searches (10 scenarios x 3 seeds per configuration) of 160
// episodes each (cmaes)", from the result itself.
std::string search_summary(const bis::v1::FalsificationResult& f) {
  std::set<std::string> scenarios;
  for (const auto& s : f.searches()) scenarios.insert(s.base_scenario());
  const auto& o = f.options();
  return std::to_string(f.searches_size()) + " searches (" +
         std::to_string(scenarios.size()) + " scenarios x " +
         std::to_string(std::max(1u, o.seeds())) +
         " seeds per configuration) of " + std::to_string(o.budget()) +
         " episodes each (" + o.optimizer() + ")";
}

}  // namespace

std::string robustness_markdown(const RobustnessTrack& t) {
  const auto& f = t.falsification;
  std::string out =
      "\n## Robustness: each method against a radical human and under "
      "disturbances (`" +
      t.folder.filename().string() + "`)\n\n### Worst case\n\n" +
      search_summary(f) +
      " for a human inside the plausibility envelope (docs/worst-case.md) "
      "who makes the robot collide.\n\n" +
      host::worst_case_markdown(f, t.rows) + counterexample_list(t);
  if (!t.certificate_rows.empty()) {
    out +=
        "\n### Feasibility\n\nbis certify of each configuration "
        "(docs/certificates.md) against the track's first scenario: is there, "
        "wherever its constraint is enforced, a control in the box that "
        "meets it against every human in the envelope? The share of "
        "sampled enforced states where none does, with its 95% Wilson "
        "interval, and the worst violation found.\n\n| model | method | "
        "feasibility | worst violation |\n|---|---|---|---:|\n";
    for (int i = 0; i < t.certificates.certificates_size(); ++i) {
      const auto& c = t.certificates.certificates(i);
      const auto& row = t.certificate_rows[i];
      const bool measured =
          c.verdict() == bis::v1::CertificateResult::INFEASIBLE ||
          c.verdict() == bis::v1::CertificateResult::NOT_FALSIFIED;
      char worst[32];
      std::snprintf(worst, sizeof worst, "%.3g", c.worst_violation());
      out += "| " + row.robot + " | " + row.method + " | " +
             host::certificate_cell(row) + " | " +
             (measured ? std::string(worst) : std::string("-")) + " |\n";
    }
  }
  if (!t.degradation.empty())
    out +=
        "\n### Degradation under disturbances\n\nEach disturbance alone "
        "(docs/worst-case.md, \"Disturbances and faults\"), every method at "
        "the same configuration, on every scenario of the track; collisions "
        "per episode with a 95% bootstrap interval over scenarios, and the "
        "increase at the largest value paired scenario by scenario with the "
        "undisturbed episodes (common random numbers: the same noise).\n" +
        host::degradation_markdown(t.degradation);
  return out;
}

std::string robustness_report(const RobustnessTrack& t) {
  host::RobustnessPage page;
  page.title = t.folder.filename().string();
  page.folder = t.folder.string();
  page.budget = search_summary(t.falsification) + ".";
  page.worst = t.rows;
  page.degradation = t.degradation;
  // The page lives beside the track's folder: links go into it.
  for (auto link : t.counterexamples) {
    link.scenario_href = page.title + "/" + link.scenario_href;
    link.replay_href = page.title + "/" + link.replay_href;
    page.counterexamples.push_back(std::move(link));
  }
  return host::robustness_html(page);
}

std::string robustness_text(const RobustnessTrack& t) {
  std::string out = "Robustness: " + t.folder.filename().string() + " (" +
                    search_summary(t.falsification) + ")\n\n";
  char line[256];
  std::snprintf(line, sizeof line, "%-10s %-8s %6s %8s  %-14s %8s\n", "model",
                "method", "found", "P(found)", "95% interval", "margin");
  out += line;
  for (const auto& r : t.rows) {
    char margin[32] = "-";
    if (r.found > 0)
      std::snprintf(margin, sizeof margin, "%.2f", r.margin_median);
    std::snprintf(line, sizeof line,
                  "%-10s %-8s %3d/%-2d %8.2f  [%.2f, %.2f]   %8s\n",
                  r.robot.c_str(), r.method.c_str(), r.found, r.searches,
                  r.p_found.value, r.p_found.low, r.p_found.high, margin);
    out += line;
  }
  if (!t.degradation.empty()) {
    out +=
        "\nCollisions per episode at the largest value of each "
        "disturbance, the increase over none with its 95% interval "
        "(all values: the Markdown)\n";
    for (const auto& r : t.degradation) {
      const auto& last = r.levels.back();
      std::snprintf(line, sizeof line,
                    "%-10s %-8s %-26s %6g: %6.2f  %+.2f [%.2f, %.2f]\n",
                    r.robot.c_str(), r.method.c_str(), r.disturbance.c_str(),
                    last.value, last.collisions, last.increase,
                    last.increase_ci.lo, last.increase_ci.hi);
      out += line;
    }
  }
  return out;
}

}  // namespace bis::tools
