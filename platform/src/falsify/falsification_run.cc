#include "falsify/falsification_run.h"

#include "io/proto_io.h"
#include "scenario/scenario_set.h"
#include "sim/disturbances.h"

namespace bis::host {
namespace {

// The attacker's policy and parameters of an attacker-space counterexample
// as flags (empty for a path search).
std::string attacker_flags(const bis::v1::Search& s) {
  if (s.human_params_size() == 0) return "";
  std::string flags = " --human_policy=attacker";
  for (const auto& p : s.human_params())
    flags += " --human_param " + p.name() + "=" + format_value(p.value());
  return flags;
}

}  // namespace

bis::v1::FalsificationResult run_falsification(
    const RunPlan& plan, const FalsificationRequest& request,
    const std::function<void(size_t, size_t)>& progress) {
  const FalsifySettings& settings = request.settings;
  bis::v1::FalsificationResult result;
  result.set_schema_version(kFalsificationFormatVersion);
  *result.mutable_options() = settings_record(settings, plan.options_message);
  if (request.seeds > 1) result.mutable_options()->set_seeds(request.seeds);
  const size_t scenarios = plan.scenarios.size();
  const size_t total = plan.configs.size() * scenarios * request.seeds;
  result.set_total_searches(static_cast<uint32_t>(total));
  if (request.sharded) result.set_shard(shard_name(request.shard));
  const std::vector<size_t> mine = shard_indices(total, request.shard);
  const size_t per_search =
      settings.budget / settings.population * settings.population;
  size_t done_before = 0;
  const ScenarioRules rules{};
  ExecuteOptions exec;
  exec.jobs = request.jobs;
  for (const size_t k : mine) {
    const size_t r = k % request.seeds;
    const size_t c = k / request.seeds / scenarios;
    const auto& base = plan.scenarios[(k / request.seeds) % scenarios];
    FalsifySettings seeded = settings;
    seeded.seed = settings.seed + r;
    auto write = [&](const bis::v1::Scenario& s) {
      const std::string name =
          "counterexamples/c" + std::to_string(c) +
          (request.seeds > 1 ? "_s" + std::to_string(r) : std::string()) + "_" +
          s.name() + ".binpb";
      // What bis run will be asked to accept, checked before it is kept.
      validate_scenario(s, request.out / name, rules);
      write_proto(request.out / name, s, request.overwrite);
      return name;
    };
    auto* search = result.add_searches();
    *search = falsify_one(
        plan, c, base, seeded, exec, write, [&](size_t evaluations) {
          progress(done_before + evaluations, mine.size() * per_search);
        });
    search->set_search_index(static_cast<uint32_t>(k));
    search->set_seed(seeded.seed);
    // Under per-configuration noise the seed follows the configuration's
    // id, which a label changes and bis run cannot give.
    const bool same_seed = plan.options_message.noise_streams() !=
                               bis::v1::Options::PER_CONFIGURATION ||
                           search->configuration().controller_label() ==
                               search->configuration().controller();
    if (search->counterexamples_size() > 0 && same_seed)
      search->set_reproduce(reproduce_command(search->configuration(),
                                              plan.options_message,
                                              search->counterexamples(0)) +
                            attacker_flags(*search));
    done_before += per_search;
  }
  return result;
}

// A bis run command line that runs `config` under `options` on `scenario`.
std::string reproduce_command(const bis::v1::Configuration& config,
                              const bis::v1::Options& options,
                              const std::string& scenario) {
  auto value = [](const bis::v1::ParamValue& p) {
    return p.choice().empty() ? format_value(p.value()) : p.choice();
  };
  std::string cmd = "bis run --robot=" + config.robot() +
                    " --controller=" + config.controller();
  for (const auto& p : config.robot_params())
    cmd += " --robot_param " + p.name() + "=" + value(p);
  for (const auto& p : config.controller_params())
    cmd += " --param " + p.name() + "=" + value(p);
  if (config.has_disturbances()) {
    const Disturbances d =
        disturbances_from(config.disturbances(), "configuration");
    for (const std::string& name : disturbance_names())
      if (disturbance_value(d, name) != 0)
        cmd += " --disturbance " + name + "=" +
               format_value(disturbance_value(d, name));
  }
  if (options.estimation() == bis::v1::Options::GROUND_TRUTH)
    cmd += " --estimation=ground_truth";
  if (options.safety_score() == bis::v1::Options::PAPER)
    cmd += " --safety_score=paper";
  if (options.frame_timing() == bis::v1::Options::BIS_LOOKAHEAD)
    cmd += " --frame_timing=bis_lookahead";
  if (options.human_mode() == bis::v1::Options::INTERACTIVE)
    cmd += " --human=interactive";
  if (options.human_mode() == bis::v1::Options::ADVERSARIAL)
    cmd += " --human=adversarial";
  if (options.has_human_policy()) {
    cmd += " --human_policy=" + options.human_policy().plugin();
    for (const auto& axis : options.human_policy().grid())
      cmd += " --human_param " + axis.name() + "=" +
             (axis.choices_size() > 0 ? axis.choices(0)
                                      : format_value(axis.values(0)));
  }
  return cmd + " --scenario=" + scenario;
}

}  // namespace bis::host
