#include "run/run_plan.h"

#include <algorithm>
#include <numeric>
#include <stdexcept>

#include "io/result_format_version.h"
#include "loader/nearest_name.h"
#include "sim/random_stream.h"

namespace bis::host {
namespace {

void copy_params(const ParamSet& params,
                 google::protobuf::RepeatedPtrField<bis::v1::ParamValue>* out) {
  for (const auto& e : params.entries()) {
    auto* p = out->Add();
    p->set_name(e.name);
    p->set_value(e.value);
    p->set_choice(e.choice);
  }
}

}  // namespace

std::string configuration_id(const ConfigSpec& c) {
  std::string id(c.robot->name());
  if (c.robot_params.size() > 0) id += "{" + c.robot_params.to_string() + "}";
  id += "/";
  id += c.label.empty() ? std::string(c.controller->name()) : c.label;
  if (c.controller_params.size() > 0)
    id += "{" + c.controller_params.to_string() + "}";
  // Nothing when none is on: undisturbed ids are those of before.
  if (c.disturbances.any()) id += "/disturb{" + to_string(c.disturbances) + "}";
  return id;
}

void compute_aggregates(bis::v1::ResultFile* result) {
  result->clear_aggregates();
  const auto* desc = bis::v1::Metrics::descriptor();
  const auto* refl = bis::v1::Metrics::GetReflection();
  const int n = result->configurations_size();
  std::vector<bis::v1::Aggregate> aggs(n);
  std::vector<std::vector<double>> sums(
      n, std::vector<double>(desc->field_count()));
  for (const auto& ep : result->episodes()) {
    auto& agg = aggs.at(ep.configuration());
    if (ep.status() != bis::v1::Episode::OK) {
      agg.set_failed(agg.failed() + 1);
      continue;
    }
    agg.set_episodes(agg.episodes() + 1);
    for (int f = 0; f < desc->field_count(); ++f)
      sums[ep.configuration()][f] +=
          refl->GetDouble(ep.metrics(), desc->field(f));
  }
  for (int c = 0; c < n; ++c) {
    auto* out = result->add_aggregates();
    *out = aggs[c];
    out->set_configuration(c);
    auto* mean = out->mutable_mean();
    // Summing in episode order keeps the means bit-identical across runs.
    const double count = aggs[c].episodes();
    for (int f = 0; f < desc->field_count(); ++f)
      refl->SetDouble(mean, desc->field(f),
                      count > 0 ? sums[c][f] / count : 0.0);
  }
}

size_t episodes_per_configuration(const RunPlan& plan) {
  return plan.scenarios.size() * static_cast<size_t>(plan.replications);
}

size_t total_episodes(const RunPlan& plan) {
  return plan.configs.size() * episodes_per_configuration(plan);
}

EpisodeKey episode_key(const RunPlan& plan, size_t index) {
  const size_t reps = static_cast<size_t>(plan.replications);
  const size_t per_config = episodes_per_configuration(plan);
  return {index / per_config, (index % per_config) / reps, index % reps};
}

uint64_t episode_seed(const RunPlan& plan, const EpisodeKey& key) {
  const uint64_t scenario_seed =
      plan.scenarios.at(key.scenario).scenario.seed();
  // Replication 0 of per-configuration streams keeps the seeds of results
  // written before replications existed.
  uint64_t seed =
      plan.common_noise
          ? mix64(scenario_seed ^ 0x636f6d6d6f6e2d31ull)  // "common-1"
          : episode_seed(scenario_seed,
                         configuration_id(plan.configs.at(key.configuration)));
  if (key.replication > 0) seed = mix64(seed ^ mix64(key.replication));
  return seed;
}

bis::v1::Episode episode_identity(const RunPlan& plan, size_t index) {
  const EpisodeKey key = episode_key(plan, index);
  bis::v1::Episode e;
  e.set_configuration(static_cast<uint32_t>(key.configuration));
  e.set_scenario(plan.scenarios.at(key.scenario).scenario.name());
  e.set_seed(episode_seed(plan, key));
  e.set_replication(static_cast<uint32_t>(key.replication));
  return e;
}

void set_options(RunPlan* plan, const bis::v1::Options& options) {
  plan->options_message = options;
  plan->options = episode_options(options);
  plan->common_noise =
      options.noise_streams() != bis::v1::Options::PER_CONFIGURATION;
}

bis::v1::ResultFile result_skeleton(const RunPlan& plan) {
  bis::v1::ResultFile result;
  result.set_schema_version(kResultFormatVersion);
  result.set_experiment(plan.experiment);
  result.set_replications(static_cast<uint32_t>(plan.replications));
  *result.mutable_options() = plan.options_message;
  for (const auto& s : plan.scenarios) result.add_scenarios(s.scenario.name());
  for (const auto& c : plan.configs) {
    auto* cfg = result.add_configurations();
    cfg->set_id(configuration_id(c));
    cfg->set_robot(std::string(c.robot->name()));
    copy_params(c.robot_params, cfg->mutable_robot_params());
    cfg->set_controller(std::string(c.controller->name()));
    cfg->set_controller_label(
        c.label.empty() ? std::string(c.controller->name()) : c.label);
    copy_params(c.controller_params, cfg->mutable_controller_params());
    cfg->set_baseline(c.baseline);
    if (c.disturbances.any())
      *cfg->mutable_disturbances() = to_proto(c.disturbances);
  }
  return result;
}

EpisodeRequest episode_request(const RunPlan& plan, size_t index) {
  const EpisodeKey key = episode_key(plan, index);
  const ConfigSpec& cfg = plan.configs.at(key.configuration);
  EpisodeRequest req;
  req.scenario = &plan.scenarios.at(key.scenario).scenario;
  req.robot = cfg.robot;
  req.robot_params = cfg.robot_params;
  req.controller = cfg.controller;
  req.controller_params = cfg.controller_params;
  req.human = plan.human;
  req.options = plan.options;
  req.options.disturbances = cfg.disturbances;
  req.seed = episode_seed(plan, key);
  return req;
}

std::vector<size_t> all_episode_indices(const RunPlan& plan) {
  std::vector<size_t> all(total_episodes(plan));
  std::iota(all.begin(), all.end(), size_t{0});
  return all;
}

HumanAgent default_human(const PluginRegistry& registry) {
  HumanAgent h;
  h.planar_model = &registry.get("ball2d", BIS_KIND_ROBOT);
  h.spatial_model = &registry.get("ball3d", BIS_KIND_ROBOT);
  h.policy = &registry.get("heuristic_human", BIS_KIND_AGENT);
  h.controller = &registry.get("ssa", BIS_KIND_CONTROLLER);
  h.controller_params = resolve_params(
      *h.controller, {{"d_min", "1"}, {"k", "1"}}, "interactive human");
  return h;
}

HumanAgent human_agent(const PluginRegistry& registry,
                       const bis::v1::Options& options,
                       const std::string& where) {
  HumanAgent h = default_human(registry);
  if (!options.has_human_policy()) return h;
  const bis::v1::PluginGrid& g = options.human_policy();
  try {
    h.policy = &registry.get(g.plugin(), BIS_KIND_AGENT);
  } catch (const LoadError& err) {
    throw LoadError(where + ".plugin: " + err.what());
  }
  std::vector<std::pair<std::string, std::string>> given;
  for (int a = 0; a < g.grid_size(); ++a) {
    const auto& axis = g.grid(a);
    const int n = axis.values_size() + axis.choices_size();
    if (n != 1)
      throw ParamError(where + ".grid[" + std::to_string(a) + "] ('" +
                       printable(axis.name()) +
                       "'): expected exactly one value or choice (the "
                       "human's policy is one point), got " +
                       std::to_string(n));
    given.emplace_back(axis.name(), axis.values_size() == 1
                                        ? format_number(axis.values(0))
                                        : axis.choices(0));
  }
  h.policy_params = resolve_params(*h.policy, given, where);
  return h;
}

std::string human_policy_id(const HumanAgent& human) {
  if (human.policy == nullptr) return "";
  std::string id(human.policy->name());
  if (human.policy_params.size() > 0)
    id += "{" + human.policy_params.to_string() + "}";
  return id;
}

bool needs_human_agents(const RunPlan& plan) {
  if (plan.options.interactive) return true;
  for (const auto& s : plan.scenarios) {
    for (const auto& a : s.scenario.agents()) {
      if (a.role() == bis::v1::Agent::HUMAN &&
          (a.behaviour() == bis::v1::Agent::INTERACTIVE ||
           a.behaviour() == bis::v1::Agent::ADVERSARIAL))
        return true;
    }
  }
  return false;
}

}  // namespace bis::host
