// bis falsify --space=attacker: the closed-loop attacker's parameters as the
// search space. A candidate is the base scenario with its first human made
// ADVERSARIAL (it acts, inside the plausibility envelope by construction)
// and the attacker's gain, lead time and aggressiveness; a counterexample is
// that scenario file, which bis run reproduces with the same policy
// parameters (the record's reproduce command gives them).
#ifndef BIS_HOST_FALSIFY_ATTACKER_SPACE_H_
#define BIS_HOST_FALSIFY_ATTACKER_SPACE_H_

#include <string>
#include <utility>
#include <vector>

#include "bis/scenario.pb.h"

namespace bis::host {

/// The search vector's length: gain, lead_time, aggressiveness.
inline constexpr int kAttackerDimension = 3;

/// x in [-1, 1]^3 (clamped) as the attacker's parameters, name and value
/// text (the text bis run's --human_param reads back to the same double):
/// gain from 0.5 to 20 1/s on a log scale (20 = 1/frame_period at 20 fps,
/// above which the pursuit is bang-bang anyway), lead_time from 0 to 3 s,
/// aggressiveness from 0 to 1. x = 0: gain 3.16, lead 1.5 s, aggressiveness
/// 0.5.
std::vector<std::pair<std::string, std::string>> attacker_params(
    const std::vector<double>& x);

/// `base` with its agent `human` ADVERSARIAL (its recording kept: the
/// attacker starts from its initial state and, at aggressiveness below 1,
/// heads for its goals), named `name`.
bis::v1::Scenario adversarial_scenario(const bis::v1::Scenario& base, int human,
                                       const std::string& name);

/// The largest distance, over the frames, between a human's traced
/// positions (x, y, z, vx, vy, vz per frame, as Trace.human_state) and its
/// recording in `scenario`'s agent `human`.
double traced_deviation(const std::vector<double>& human_state,
                        const bis::v1::Scenario& scenario, int human);

}  // namespace bis::host

#endif  // BIS_HOST_FALSIFY_ATTACKER_SPACE_H_
