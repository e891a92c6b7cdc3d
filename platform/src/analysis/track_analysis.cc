#include "analysis/track_analysis.h"

#include <cmath>

#include "analysis/paper_table.h"

namespace bis::host {
namespace {

// The paper's value of (model, method): nullopt when the paper has no such
// cell; NaN for its "null".
std::optional<double> paper_value(const std::string& model,
                                  const std::string& method) {
  const PaperTable& p = paper_hybrid_scores();
  for (size_t j = 0; j < p.methods.size(); ++j)
    for (size_t i = 0; i < p.models.size(); ++i)
      if (p.methods[j] == method && p.models[i] == model) return p.scores[j][i];
  return std::nullopt;
}

}  // namespace

TrackAnalysis analyze_track(const bis::v1::ResultFile& result,
                            std::string title, bool paper_table,
                            const UncertaintyOptions& options) {
  TrackAnalysis t;
  t.name = result.experiment();
  t.title = std::move(title);
  t.result = &result;
  t.options = options;
  t.robots = analyze_results(result);
  const std::vector<ModelSamples> samples = model_samples(result);
  const bool baselines = declares_baselines(result);
  for (const auto& r : t.robots) {
    const ModelSamples* found = nullptr;
    for (const auto& s : samples)
      if (s.robot == r.robot) found = &s;
    t.uncertainty.push_back(found ? analyze_uncertainty(*found, options)
                                  : ModelUncertainty{});
    if (baselines)
      t.equal_safety.push_back(
          model_equal_safety(result, r.robot, found, options));
  }
  for (size_t i = 0; i < t.robots.size(); ++i) {
    TrackModel model;
    model.robot = &t.robots[i];
    model.uncertainty = &t.uncertainty[i];
    if (baselines) model.equal_safety = &t.equal_safety[i];
    for (const auto& m : t.robots[i].methods) {
      TrackEntry e;
      e.method = &m;
      for (const auto& u : t.uncertainty[i].methods)
        if (u.method == m.controller_label) e.uncertainty = &u;
      const auto paper =
          paper_table ? paper_value(t.robots[i].robot, m.controller_label)
                      : std::nullopt;
      if (paper && std::isnan(*paper)) {
        e.paper_null = true;
        if (e.uncertainty) e.paper_outside = e.uncertainty->p_null == 0;
      } else if (paper) {
        e.paper = *paper;
        if (e.uncertainty) {
          const auto& iv = e.uncertainty->score_interval;
          e.paper_outside = !iv || *paper < iv->lo || *paper > iv->hi;
        }
      }
      model.entries.push_back(e);
    }
    t.models.push_back(std::move(model));
  }
  return t;
}

}  // namespace bis::host
