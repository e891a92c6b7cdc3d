// model_samples: a result file's episodes as the per-scenario cells that
// analyze_uncertainty resamples.
#include <algorithm>
#include <map>
#include <string>
#include <tuple>
#include <vector>

#include "analysis/method_points.h"
#include "analysis/uncertainty.h"

namespace bis::host {

std::vector<ModelSamples> model_samples(const bis::v1::ResultFile& result) {
  const int C = result.configurations_size();
  const int S = result.scenarios_size();
  const uint32_t R = result.replications() == 0 ? 1 : result.replications();

  std::map<std::string, int> scenario_index;
  for (int s = 0; s < S; ++s)
    if (!scenario_index.emplace(result.scenarios(s), s).second)
      throw AnalysisError("scenarios[" + std::to_string(s) + "]: \"" +
                          result.scenarios(s) + "\" repeats an earlier name");

  // Sums over OK replications per (configuration, scenario), [c * S + s].
  const size_t cells = static_cast<size_t>(C) * S;
  std::vector<double> sum_eff(cells, 0.0), sum_coll(cells, 0.0),
      sum_safe(cells, 0.0);
  std::vector<uint32_t> ok(cells, 0), seen(cells, 0);
  std::vector<bool> any_failed(C, false);
  // (configuration, scenario, replication) of every episode, to find
  // repeats without a table of all C x S x R slots.
  std::vector<std::tuple<uint32_t, int, uint32_t, int>> keys;
  keys.reserve(result.episodes_size());
  for (int i = 0; i < result.episodes_size(); ++i) {
    const auto& e = result.episodes(i);
    const std::string field = "episodes[" + std::to_string(i) + "]";
    if (e.configuration() >= static_cast<uint32_t>(C))
      throw AnalysisError(
          field + ".configuration: " + std::to_string(e.configuration()) +
          " is out of range (" + std::to_string(C) + " configurations)");
    const auto it = scenario_index.find(e.scenario());
    if (it == scenario_index.end())
      throw AnalysisError(field + ".scenario: \"" + e.scenario() +
                          "\" is not in scenarios");
    if (e.replication() >= R)
      throw AnalysisError(
          field + ".replication: " + std::to_string(e.replication()) +
          " is out of range (" + std::to_string(R) + " replications)");
    keys.emplace_back(e.configuration(), it->second, e.replication(), i);
    const size_t cell = static_cast<size_t>(e.configuration()) * S + it->second;
    ++seen[cell];
    if (e.status() != bis::v1::Episode::OK) {
      any_failed[e.configuration()] = true;
      continue;
    }
    ++ok[cell];
    sum_eff[cell] += e.metrics().efficiency();
    sum_coll[cell] += e.metrics().collisions();
    sum_safe[cell] += e.metrics().safety();
  }
  std::sort(keys.begin(), keys.end());
  for (size_t i = 1; i < keys.size(); ++i) {
    const auto& [c, s, r, index] = keys[i];
    const auto& [pc, ps, pr, pindex] = keys[i - 1];
    if (c == pc && s == ps && r == pr)
      throw AnalysisError("episodes[" + std::to_string(index) +
                          "]: configuration " + std::to_string(c) +
                          ", scenario \"" + result.scenarios(s) +
                          "\", replication " + std::to_string(r) +
                          " repeats episodes[" + std::to_string(pindex) + "]");
  }

  std::vector<ModelSamples> models;
  std::map<std::string, size_t> model_index;
  std::vector<std::map<std::string, int>> method_index;
  for (int c = 0; c < C; ++c) {
    const auto& config = result.configurations(c);
    auto [mit, new_model] = model_index.emplace(config.robot(), models.size());
    if (new_model) {
      models.emplace_back();
      models.back().robot = config.robot();
      method_index.emplace_back();
    }
    ModelSamples& model = models[mit->second];
    const std::string label = method_label(config);
    auto [it, new_method] = method_index[mit->second].emplace(
        label, static_cast<int>(model.methods.size()));
    if (new_method) model.methods.push_back(label);

    const size_t first = static_cast<size_t>(c) * S;
    bool has_data = false, all_present = true;
    for (int s = 0; s < S; ++s) {
      has_data = has_data || ok[first + s] > 0;
      all_present = all_present && seen[first + s] == R;
    }
    if (!has_data) continue;
    model.method_of.push_back(it->second);
    model.complete.push_back(all_present && !any_failed[c]);
    model.configuration.push_back(c);
    auto& eff = model.efficiency.emplace_back(S, 0.0);
    auto& coll = model.collisions.emplace_back(S, 0.0);
    auto& safe = model.safety.emplace_back(S, 0.0);
    for (int s = 0; s < S; ++s) {
      const uint32_t n = ok[first + s];
      if (n == 0) continue;  // no OK replication: the cell stays 0
      eff[s] = sum_eff[first + s] / n;
      coll[s] = sum_coll[first + s] / n;
      safe[s] = sum_safe[first + s] / n;
    }
  }
  return models;
}

}  // namespace bis::host
