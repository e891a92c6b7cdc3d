// Parameter declarations shared by the optimization-based controllers, so
// that ssa, bfm, sss and unified name and document them identically.
#ifndef BIS_CONTROLLERS_COMMON_PROJECTION_PARAMS_HPP_
#define BIS_CONTROLLERS_COMMON_PROJECTION_PARAMS_HPP_

#include "bis/plugin.hpp"
#include "controllers/common/energy_projection.hpp"

namespace bis::controllers {

/// `bounded`: false = project onto the half-spaces only (the host clips to
/// the limits afterwards, as BIS); true = the exact QP with the box limits.
inline constexpr bis_param_decl kBoundedParam = bool_param(
    "bounded", false,
    "Solve the exact QP with the box u_min <= u <= u_max (else host clips).");

/// `fallback`: what an infeasible problem returns (reported as infeasible).
inline constexpr bis_param_decl kFallbackParam = choice_param(
    "fallback", 0, 2, kFallbackChoices,
    "If infeasible: clipped_projection (relax box, then other pairs) or "
    "reference (u0).");

/// `metric`: the Q of the objective (u - u0)^T Q (u - u0).
inline constexpr bis_param_decl kMetricParam = choice_param(
    "metric", 0, 3, kMetricChoices,
    "Objective (u - u0)^T Q (u - u0): Q = I, diag(metric_w0..metric_w7), "
    "or the model's metric (I if none).");

/// `metric_w0`..`metric_w7`: the diagonal metric's weights.
inline constexpr bis_param_decl kMetricWeightParams[kMaxMetricWeights] = {
    real_param("metric_w0", 1.0, 1e-6, 1e6,
               "Weight of control channel 0 in the diagonal metric."),
    real_param("metric_w1", 1.0, 1e-6, 1e6,
               "Weight of control channel 1 in the diagonal metric."),
    real_param("metric_w2", 1.0, 1e-6, 1e6,
               "Weight of control channel 2 in the diagonal metric."),
    real_param("metric_w3", 1.0, 1e-6, 1e6,
               "Weight of control channel 3 in the diagonal metric."),
    real_param("metric_w4", 1.0, 1e-6, 1e6,
               "Weight of control channel 4 in the diagonal metric."),
    real_param("metric_w5", 1.0, 1e-6, 1e6,
               "Weight of control channel 5 in the diagonal metric."),
    real_param("metric_w6", 1.0, 1e-6, 1e6,
               "Weight of control channel 6 in the diagonal metric."),
    real_param("metric_w7", 1.0, 1e-6, 1e6,
               "Weight of control channel 7 in the diagonal metric."),
};

/// `metric_eps`: the model metric's regularisation, relative to its scale.
inline constexpr bis_param_decl kMetricEpsParam =
    real_param("metric_eps", 1e-3, 1e-9, 1e3,
               "Model metric: Q = W + metric_eps max(diag W) I.");

/// The metric's declarations, to splice into a kParams initializer (a
/// constexpr array cannot be spliced into another without a macro).
#define BIS_METRIC_PARAMS                         \
  ::bis::controllers::kMetricParam,               \
      ::bis::controllers::kMetricWeightParams[0], \
      ::bis::controllers::kMetricWeightParams[1], \
      ::bis::controllers::kMetricWeightParams[2], \
      ::bis::controllers::kMetricWeightParams[3], \
      ::bis::controllers::kMetricWeightParams[4], \
      ::bis::controllers::kMetricWeightParams[5], \
      ::bis::controllers::kMetricWeightParams[6], \
      ::bis::controllers::kMetricWeightParams[7], \
      ::bis::controllers::kMetricEpsParam

/// Reads `bounded` and `fallback` into settings.
inline void read_projection_params(const Params& params,
                                   ProjectionSettings& settings) {
  settings.bounded = params.flag("bounded");
  settings.fallback = static_cast<Fallback>(params.choice("fallback"));
}

/// Reads `metric`, its weights and `metric_eps` into settings.
inline void read_metric_params(const Params& params,
                               ProjectionSettings& settings) {
  settings.metric = static_cast<Metric>(params.choice("metric"));
  for (int j = 0; j < kMaxMetricWeights; ++j)
    settings.weights[j] = params.real(kMetricWeightParams[j].name);
  settings.metric_eps = params.real("metric_eps");
}

}  // namespace bis::controllers

#endif  // BIS_CONTROLLERS_COMMON_PROJECTION_PARAMS_HPP_
