// bis falsify: for one configuration (bis run's flags) or every
// configuration of an experiment, search each base scenario's first human
// for a plausible motion that makes the robot collide (docs/worst-case.md);
// write the result and every counterexample as a scenario file.
#include <gflags/gflags.h>
#include <stdlib.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <optional>

#include "analysis/method_analysis.h"
#include "analysis/worst_case.h"
#include "bis/falsification.pb.h"
#include "command.h"
#include "execution.h"
#include "experiment/experiment_plan.h"
#include "falsify/falsification_join.h"
#include "falsify/falsification_run.h"
#include "falsify/search.h"
#include "io/proto_io.h"
#include "io/safe_file.h"
#include "loader/plugin_registry.h"
#include "report/report_data.h"
#include "results/fingerprint.h"
#include "results/provenance.h"
#include "results/result_format.h"
#include "run/mpi_sweep.h"
#include "run/shard.h"
#include "scenario/scenario_set.h"
#include "single_configuration.h"
#include "summary.h"

DECLARE_string(plugins);
DECLARE_string(out);
DECLARE_bool(force);
DECLARE_int32(jobs);
DECLARE_string(experiment);
DECLARE_string(scenario);
DEFINE_string(optimizer, "cmaes",
              "Search: cmaes (pagmo's CMA-ES) or random (uniform sampling of "
              "the same space, the baseline)");
DEFINE_uint32(budget, 400,
              "Episodes per search (rounded down to whole batches of "
              "--population)");
DEFINE_double(budget_seconds, 0,
              "Wall-clock limit per search, 0 for none (a search it ends is "
              "not reproducible)");
DECLARE_uint64(seed);
DEFINE_uint32(population, 16, "Episodes per batch (CMA-ES's lambda), 5+");
DEFINE_uint32(control_points, 8,
              "Control points per axis of the human's acceleration offset");
DEFINE_double(max_deviation, 0,
              "Keep the human within this distance (m, times length_scale) "
              "of its recording; 0: no bound");
DEFINE_string(objective, "distance",
              "distance (least distance, then most collision frames) or "
              "deviation (a collision with the least deviation from the "
              "recording)");
DEFINE_double(workspace_margin, 2.0,
              "Margin (m, times length_scale) around the scenario's "
              "positions and goals that bounds the human");
DEFINE_uint32(seeds, 1,
              "Searches per configuration and scenario, with seeds --seed, "
              "--seed + 1, ... (1 to 1000)");
DEFINE_uint32(scenario_limit, 0,
              "Search only the first N scenarios of the set (0: all)");
DECLARE_string(shard);
DEFINE_string(space, "path",
              "Search space: path (the human's path as an offset from its "
              "recording) or attacker (the closed-loop attacker's gain, lead "
              "time and aggressiveness; needs causal frame timing)");
DEFINE_string(track, "",
              "A track's result file (e.g. results/table1.binpb): search the "
              "configuration behind each method's hybrid score, on the "
              "scenarios it ran (found by content, in --scenario or the "
              "bundled sets) with its options");
DEFINE_string(join, "",
              "Comma-separated folders of the shards of one run (--shard): "
              "join them into --out");

namespace bis::tools {
namespace {

void print_search(const bis::v1::Search& s) {
  const auto& m = s.best_metrics();
  if (s.found()) {
    std::printf(
        "%s on %s: collision after %u of %u episodes (best: %.0f collision "
        "frames, nearest %.3f m; deviation from the recording <= %.3f m)\n",
        s.configuration().id().c_str(), s.base_scenario().c_str(),
        s.evaluations_to_first_collision(), s.evaluations(),
        m.collision_frames(), m.nearest_distance(), s.robustness_margin());
    if (!s.reproduce().empty())
      std::printf("  reproduce (in %s): %s\n", FLAGS_out.c_str(),
                  s.reproduce().c_str());
  } else {
    std::printf("%s on %s: no collision in %u episodes (nearest %.3f m)\n",
                s.configuration().id().c_str(), s.base_scenario().c_str(),
                s.evaluations(), m.nearest_distance());
  }
}

// The output folder: refuses to replace a result without --force.
std::filesystem::path prepare_out() {
  if (FLAGS_out.empty())
    throw std::invalid_argument("--out: expected the result's folder");
  const std::filesystem::path out = FLAGS_out;
  std::error_code ec;
  if (!FLAGS_force && std::filesystem::exists(std::filesystem::symlink_status(
                          out / "falsification.binpb", ec)))
    throw host::FileError((out / "falsification.binpb").string() +
                          ": already exists (pass --force to replace it)");
  std::filesystem::create_directories(out / "counterexamples");
  return out;
}

std::vector<std::string> split_list(const std::string& text) {
  std::vector<std::string> parts;
  size_t start = 0;
  while (start <= text.size()) {
    const size_t comma = text.find(',', start);
    const size_t end = comma == std::string::npos ? text.size() : comma;
    if (end > start) parts.push_back(text.substr(start, end - start));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return parts;
}

// The plan of a track's hybrid-score configurations: per model and method
// the configuration behind its hybrid score, on the scenario files the
// track ran (by content hash, as bis replay finds them), with its options.
// A method whose score is null has no such configuration and is named.
host::RunPlan hybrid_score_plan(const std::string& file,
                                const host::PluginRegistry& registry) {
  bis::v1::ResultFile result;
  host::read_result(file, &result);
  if (result.has_shard())
    throw host::FileError(file +
                          ": a shard of a sweep (merge its shards first)");
  host::RunPlan plan;
  bis::v1::Options options = result.options();
  options.clear_trace();
  host::set_options(&plan, options);
  plan.experiment = result.experiment();
  for (const auto& robot : host::analyze_results(result))
    for (const auto& m : robot.methods) {
      if (m.hybrid.configuration < 0) {
        std::fprintf(stderr,
                     "%s/%s: no hybrid score (null), so no configuration "
                     "to search\n",
                     m.robot.c_str(), m.controller_label.c_str());
        continue;
      }
      plan.configs.push_back(host::config_spec(
          result.configurations(m.hybrid.configuration), registry));
    }
  if (plan.configs.empty())
    throw host::AnalysisError(file +
                              ": no method has a hybrid score (all null): "
                              "nothing to search");
  for (const auto& name : result.scenarios())
    plan.scenarios.push_back(host::locate_scenario(result, name, FLAGS_scenario,
                                                   bundled_scenarios_dir()));
  if (host::needs_human_agents(plan))
    plan.human = host::human_agent(registry, options, "--track");
  return plan;
}

// bis falsify --join: the shards' results and counterexamples into --out.
int join(const std::vector<std::string>& dirs) {
  std::vector<host::NamedFalsification> shards;
  for (const auto& d : dirs) {
    bis::v1::FalsificationResult r;
    host::read_proto(std::filesystem::path(d) / "falsification.binpb", &r);
    shards.emplace_back(d, std::move(r));
  }
  const bis::v1::FalsificationResult joined = host::join_falsifications(shards);
  const std::filesystem::path out = prepare_out();
  for (const auto& [dir, part] : shards)
    for (const auto& s : part.searches())
      for (const auto& name : s.counterexamples()) {
        const std::filesystem::path from = std::filesystem::path(dir) / name;
        host::write_file_atomic(
            out / name, host::read_file_bounded(from, host::kMaxInputBytes),
            FLAGS_force);
      }
  host::write_proto(out / "falsification.binpb", joined, FLAGS_force);
  std::printf("%d searches of %zu shards joined into %s\n",
              joined.searches_size(), shards.size(),
              (out / "falsification.binpb").c_str());
  return kExitOk;
}

}  // namespace

namespace {

// A falsification as requested, checked: what every rank of an MPI run
// agrees on before any search starts. The plan points into `registry`.
struct Prepared {
  host::RunPlan plan;
  host::FalsificationRequest request;
  int jobs = 1;
};

Prepared prepare(const RepeatedFlags& flags,
                 const host::PluginRegistry& registry) {
  if (FLAGS_out.empty())
    throw std::invalid_argument("--out: expected the result's folder");
  if (!FLAGS_experiment.empty() && !FLAGS_track.empty())
    throw std::invalid_argument(
        "--experiment and --track: expected one of them");
  if ((!FLAGS_experiment.empty() || !FLAGS_track.empty()) &&
      (!flags.params.empty() || !flags.robot_params.empty() ||
       !flags.human_params.empty() || !flags.disturbances.empty()))
    throw std::invalid_argument(
        "--param, --robot_param, --human_param and --disturbance: not with "
        "--experiment or --track (its grids or configurations give them)");
  Prepared p;
  host::FalsifySettings& settings = p.request.settings;
  settings.optimizer = FLAGS_optimizer;
  settings.budget = FLAGS_budget;
  settings.budget_seconds = FLAGS_budget_seconds;
  settings.seed = FLAGS_seed;
  settings.population = FLAGS_population;
  settings.control_points = FLAGS_control_points;
  settings.max_deviation = FLAGS_max_deviation;
  settings.objective = FLAGS_objective;
  settings.workspace_margin = FLAGS_workspace_margin;
  settings.space = FLAGS_space;
  host::check_settings(settings);
  if (FLAGS_seeds < 1 || FLAGS_seeds > 1000)
    throw std::invalid_argument("--seeds: expected 1 to 1000, got " +
                                std::to_string(FLAGS_seeds));
  p.jobs = jobs_or_cores(FLAGS_jobs);
  host::RunPlan& plan = p.plan;
  plan = !FLAGS_track.empty() ? hybrid_score_plan(FLAGS_track, registry)
         : FLAGS_experiment.empty()
             ? single_configuration_plan(registry, flags, false)
             : host::load_experiment(FLAGS_experiment, registry);
  if (plan.options.trace)
    throw std::invalid_argument(
        "--experiment: options.trace is not for falsification (the best "
        "candidate is traced anyway)");
  if (FLAGS_scenario_limit > 0 && plan.scenarios.size() > FLAGS_scenario_limit)
    plan.scenarios.resize(FLAGS_scenario_limit);
  for (const auto& s : plan.scenarios) (void)host::first_human(s.scenario);
  if (settings.space == "attacker") {
    // The candidates' human acts: the world must let it, and its policy is
    // the searched one.
    if (plan.options.bis_lookahead)
      throw std::invalid_argument(
          "--space=attacker: the world's frame_timing is BIS_LOOKAHEAD, "
          "which needs replayed humans (an attacker acts; use causal)");
    if (plan.options_message.has_human_policy())
      throw std::invalid_argument(
          "--space=attacker: the world's options name a human policy "
          "already (the search sets the attacker's)");
    bis::v1::Options with_attacker = plan.options_message;
    with_attacker.mutable_human_policy()->set_plugin("attacker");
    plan.human = host::human_agent(registry, with_attacker, "--space");
  }
  if (!FLAGS_shard.empty())
    p.request.shard = host::parse_shard(FLAGS_shard, "--shard");
  p.request.seeds = FLAGS_seeds;
  p.request.sharded = !FLAGS_shard.empty();
  p.request.overwrite = FLAGS_force;
  p.request.jobs = p.jobs;
  return p;
}

// Runs the searches of `p` (into p.request.out) and returns the result
// with its provenance.
bis::v1::FalsificationResult falsify(const Prepared& p,
                                     const host::PluginRegistry& registry,
                                     std::chrono::steady_clock::time_point t0) {
  Progress progress("falsify");
  bis::v1::FalsificationResult result = host::run_falsification(
      p.plan, p.request, [&](size_t d, size_t n) { progress.update(d, n); });
  progress.finish();
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0)
          .count();
  bis::v1::ResultFile skeleton = host::result_skeleton(p.plan);
  host::fill_provenance(result.mutable_provenance(),
                        host::plugins_used(registry, skeleton, p.plan.human),
                        p.jobs, command_line(), wall);
  // A track's result chose the configurations: its bytes are an input
  // as an experiment's would be.
  const host::InputManifest inputs = host::input_manifest(
      FLAGS_track.empty() ? FLAGS_experiment : FLAGS_track, p.plan);
  result.mutable_provenance()->set_input_fingerprint(
      host::fingerprint_of(inputs));
  host::store_manifest(inputs, result.mutable_provenance());
  return result;
}

void print_result(const bis::v1::FalsificationResult& result,
                  const std::filesystem::path& result_path) {
  size_t found = 0;
  for (const auto& s : result.searches()) {
    print_search(s);
    found += s.found();
  }
  std::printf(
      "\n%s\n",
      host::worst_case_markdown(result, host::worst_case_rows(result)).c_str());
  std::printf(
      "%zu of %d searches found a collision in %.2f s; result written to %s\n",
      found, result.searches_size(), result.provenance().wall_seconds(),
      result_path.c_str());
}

// One rank of `mpirun -np N bis falsify`: rank r makes the searches of
// shard r/N, and rank 0 gathers the shards with their counterexample files
// and joins them into exactly the bytes one process writes (the shards'
// join, tested). Input errors are agreed on by every rank before any
// search, so all exit 2 together; after that an error ends the job.
int run_falsify_mpi(const RepeatedFlags& flags,
                    std::chrono::steady_clock::time_point t0) {
  host::MpiSession mpi;
  const bool root = mpi.rank() == 0;
  const std::string who =
      "bis falsify (rank " + std::to_string(mpi.rank()) + "): ";
  std::string error;
  std::optional<host::PluginRegistry> registry;
  Prepared p;
  std::filesystem::path out, scratch;
  try {
    if (!FLAGS_shard.empty())
      throw std::invalid_argument(
          "--shard: under mpirun the ranks share the searches already");
    registry.emplace(host::load_plugins(FLAGS_plugins));
    p = prepare(flags, *registry);
    // Each rank its machine's share of the cores, as a sweep's ranks.
    if (FLAGS_jobs <= 0)
      p.jobs = p.request.jobs = std::max(
          1, jobs_or_cores(0) / std::max(1, host::launcher_local_size()));
    if (root) {
      out = prepare_out();
    } else {
      // Its counterexamples go to rank 0, not to --out (which may be
      // another machine's).
      char pattern[] = "/tmp/bis-falsify-XXXXXX";
      if (::mkdtemp(pattern) == nullptr)
        throw host::FileError("/tmp: cannot make a scratch folder");
      scratch = out = pattern;
    }
  } catch (const std::exception& e) {
    error = e.what();
  }
  if (!mpi.all(error.empty())) {
    if (!error.empty())
      std::fprintf(stderr, "%s%s\n", who.c_str(), error.c_str());
    if (!scratch.empty()) std::filesystem::remove_all(scratch);
    return kExitUsage;
  }
  try {
    p.request.out = out;
    p.request.shard = {static_cast<uint32_t>(mpi.rank()),
                       static_cast<uint32_t>(mpi.size())};
    p.request.sharded = true;
    bis::v1::FalsificationPart part;
    *part.mutable_result() = falsify(p, *registry, t0);
    if (!root)
      for (const auto& s : part.result().searches())
        for (const auto& name : s.counterexamples()) {
          auto* f = part.add_files();
          f->set_name(name);
          f->set_content(
              host::read_file_bounded(out / name, host::kMaxInputBytes));
        }
    if (!scratch.empty()) std::filesystem::remove_all(scratch);
    const std::vector<std::string> parts = mpi.gather(part.SerializeAsString());
    if (!root) return kExitOk;
    std::vector<host::NamedFalsification> shards;
    for (size_t r = 0; r < parts.size(); ++r) {
      bis::v1::FalsificationPart got;
      if (!got.ParseFromString(parts[r]))
        throw std::runtime_error("rank " + std::to_string(r) +
                                 ": an unreadable part");
      for (const auto& f : got.files())
        host::write_file_atomic(out / f.name(), f.content(), FLAGS_force);
      shards.emplace_back("rank " + std::to_string(r),
                          std::move(*got.mutable_result()));
    }
    bis::v1::FalsificationResult joined = host::join_falsifications(shards);
    const std::filesystem::path result_path = out / "falsification.binpb";
    host::write_proto(result_path, joined, FLAGS_force);
    print_result(joined, result_path);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s%s\n", who.c_str(), e.what());
    if (!scratch.empty()) std::filesystem::remove_all(scratch);
    mpi.abort(kExitUsage);
  }
  return kExitOk;
}

}  // namespace

int run_falsify(const std::vector<std::string>& raw_args) {
  std::vector<std::string> args = raw_args;
  const RepeatedFlags flags = take_repeated_flags(&args);
  if (!args.empty()) {
    std::fprintf(stderr, "bis falsify: unexpected argument '%s'\n",
                 args[0].c_str());
    return kExitUsage;
  }
  const auto t0 = std::chrono::steady_clock::now();
  const int ranks = host::launcher_world_size();
  if (ranks > 1 && FLAGS_join.empty()) {
    if (!host::mpi_supported()) {
      std::fprintf(stderr,
                   "bis falsify: started by an MPI launcher with %d ranks, "
                   "but this bis was built without MPI (configure with "
                   "-DBIS_WITH_MPI=ON); use --shard=i/N and --join for "
                   "separate jobs instead\n",
                   ranks);
      return kExitUsage;
    }
    return run_falsify_mpi(flags, t0);
  }
  try {
    if (!FLAGS_join.empty()) return join(split_list(FLAGS_join));
    auto registry = host::load_plugins(FLAGS_plugins);
    Prepared p = prepare(flags, registry);
    p.request.out = prepare_out();
    const bis::v1::FalsificationResult result = falsify(p, registry, t0);
    const std::filesystem::path result_path =
        p.request.out / "falsification.binpb";
    host::write_proto(result_path, result, FLAGS_force);
    print_result(result, result_path);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bis falsify: %s\n", e.what());
    return kExitUsage;
  }
  return kExitOk;
}

}  // namespace bis::tools
