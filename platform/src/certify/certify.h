// `bis certify`'s outer problem: over every state of robot and human in
// the domain where the method enforces its constraint, the largest
// violation of the inner problem (feasibility.h). Uniform sampling of the
// domain, then local refinement of the worst samples (pagmo's compass
// search); a verdict with the probabilistic guarantee the sample count
// gives (docs/certificates.md).
#ifndef BIS_HOST_CERTIFY_CERTIFY_H_
#define BIS_HOST_CERTIFY_CERTIFY_H_

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>

#include "bis/certificate.pb.h"
#include "certify/feasibility.h"
#include "run/run_plan.h"

namespace bis::host {

/// How a certification searches.
struct CertifySettings {
  uint32_t samples = 100000;  ///< states drawn uniformly
  uint64_t seed = 1;
  double delta = 1e-3;  ///< 1 - confidence of NOT_FALSIFIED's epsilon
  /// Human speed and acceleration bounds at length_scale 1 (the
  /// plausibility envelope's by default), times the scenario's scale.
  double human_speed = 2.0;
  double human_acceleration = 4.0;
  /// The human's surface within this distance (m, times the scale) of the
  /// robot's surface...
  double max_distance = 6.0;
  /// ...and not nearer than this (m, times the scale): the benchmark's
  /// collision distance, within which the robot has collided already.
  double min_distance = 1.0;
  /// Half width (m, times the scale) around the model's initial state of
  /// the range of a state component without limits.
  double workspace_half_width = 5.0;
  uint32_t refine_starts = 32;         ///< worst samples refined
  uint32_t refine_evaluations = 2000;  ///< per refinement
  uint32_t counterexamples = 3;        ///< scenarios written at most
};

/// Checks the settings; throws std::invalid_argument naming the flag.
void check_settings(const CertifySettings& settings);

/// Certifies configuration 0 of `plan` against a human of the plan's first
/// scenario (its frame period, length_scale and first human's radius).
/// When `out` is not empty, every counterexample becomes a scenario file
/// under out/counterexamples/, named with `prefix` (validated first;
/// `overwrite` replaces).
bis::v1::CertificateResult certify(const RunPlan& plan,
                                   const CertifySettings& settings,
                                   const std::filesystem::path& out,
                                   bool overwrite,
                                   const std::string& prefix = "");

/// The largest factor f in [0, 1] (bisection to 1/1024) by which the
/// human's bound `which` ("speed", "acceleration" or "both") of `settings`
/// can be scaled with configuration 0 of `plan` still NOT_FALSIFIED (the
/// same samples at every f, so the verdicts nest); -1 when even f = 0 is
/// falsified. Every verdict is a sampling one, as certify's.
double largest_unfalsified_bound(const RunPlan& plan,
                                 const CertifySettings& settings,
                                 const std::string& which);

/// Configuration 0's index against the kernel in `kernel` (read from
/// `file`, its name as recorded): `settings.samples` relative states drawn
/// with `settings.seed` (docs/certificates.md, "How good is each index?").
/// Throws std::invalid_argument unless the kernel was computed for the
/// same robot model and parameters.
bis::v1::KernelComparison compare_with_kernel(
    const RunPlan& plan, const CertifySettings& settings,
    const bis::v1::ViabilityKernelFile& kernel, const std::string& file);

/// The scenario that starts from counterexample `c`: the base scenario's
/// robot (its goals) at c's state, one replayed human at c's position and
/// velocity, having had c's acceleration over the frame before
/// (Agent.previous) and holding it, clipped to the bound, for at most 3 s;
/// no other human or obstacle; no noise.
bis::v1::Scenario counterexample_scenario(
    const bis::v1::Scenario& base, const bis::v1::FeasibilityCounterexample& c,
    const HumanBound& bound, const std::string& name);

/// The verdict's name ("not falsified", "infeasible", ...).
std::string verdict_name(bis::v1::CertificateResult::Verdict verdict);

}  // namespace bis::host

#endif  // BIS_HOST_CERTIFY_CERTIFY_H_
