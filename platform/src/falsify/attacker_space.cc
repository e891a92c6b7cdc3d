#include "falsify/attacker_space.h"

#include <algorithm>
#include <cmath>

#include "scenario/scenario_set.h"

namespace bis::host {

std::vector<std::pair<std::string, std::string>> attacker_params(
    const std::vector<double>& x) {
  auto unit = [&](int i) {
    const double v = i < static_cast<int>(x.size()) ? x[i] : 0.0;
    return (std::clamp(v, -1.0, 1.0) + 1.0) / 2.0;
  };
  const double gain = 0.5 * std::pow(40.0, unit(0));
  const double lead = 3.0 * unit(1);
  const double aggressiveness = unit(2);
  return {{"gain", format_value(gain)},
          {"lead_time", format_value(lead)},
          {"aggressiveness", format_value(aggressiveness)}};
}

bis::v1::Scenario adversarial_scenario(const bis::v1::Scenario& base, int human,
                                       const std::string& name) {
  bis::v1::Scenario s = base;
  s.set_name(name);
  s.mutable_agents(human)->set_behaviour(bis::v1::Agent::ADVERSARIAL);
  return s;
}

double traced_deviation(const std::vector<double>& human_state,
                        const bis::v1::Scenario& scenario, int human) {
  const auto& rec = scenario.agents(human).recorded();
  double worst = 0;
  const size_t frames = human_state.size() / 6;
  for (size_t t = 0; t < frames && t < static_cast<size_t>(rec.size()); ++t) {
    const auto& p = rec[static_cast<int>(t)].position();
    const double dx = human_state[6 * t] - p.x();
    const double dy = human_state[6 * t + 1] - p.y();
    const double dz = human_state[6 * t + 2] - p.z();
    worst = std::max(worst, std::sqrt(dx * dx + dy * dy + dz * dz));
  }
  return worst;
}

}  // namespace bis::host
