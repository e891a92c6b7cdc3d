#include "sim/episode_request.h"

#include <cmath>
#include <stdexcept>

namespace bis::host {
namespace {

// BIS_LOOKAHEAD is defined by the recording it looks ahead in.
constexpr const char* kLookaheadInteractive =
    "options.frame_timing: BIS_LOOKAHEAD needs the passive human (a recording "
    "to look one frame ahead in); human_mode INTERACTIVE or ADVERSARIAL has "
    "none";

}  // namespace

void check_options(const EpisodeOptions& options) {
  if (options.interactive && options.bis_lookahead)
    throw std::invalid_argument(kLookaheadInteractive);
}

EpisodeOptions scaled_for(const bis::v1::Scenario& scenario,
                          EpisodeOptions options) {
  const double f = scenario.length_scale();
  if (!std::isfinite(f) || f < 0)
    throw std::invalid_argument(
        "length_scale: expected a finite number >= 0 (0: unset, 1)");
  if (f == 0 || f == 1) return options;
  options.goal_distance *= f;
  options.goal_speed *= f;
  options.safe_distance *= f;
  options.score_distance *= f;
  options.disturbances.measurement_bias *= f;
  return options;
}

EpisodeOptions episode_options(const bis::v1::Options& options) {
  EpisodeOptions out;
  out.ground_truth = options.estimation() == bis::v1::Options::GROUND_TRUTH;
  out.paper_safety = options.safety_score() == bis::v1::Options::PAPER;
  out.adversarial = options.human_mode() == bis::v1::Options::ADVERSARIAL;
  out.interactive =
      options.human_mode() == bis::v1::Options::INTERACTIVE || out.adversarial;
  out.bis_lookahead = options.frame_timing() == bis::v1::Options::BIS_LOOKAHEAD;
  out.trace = options.trace();
  out.disturbances =
      disturbances_from(options.disturbances(), "options.disturbances");
  check_options(out);
  return out;
}

}  // namespace bis::host
