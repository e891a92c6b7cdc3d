// Generating scenarios: goal sequences and the passive human's recording.
#ifndef BIS_HOST_SCENARIO_GENERATOR_H_
#define BIS_HOST_SCENARIO_GENERATOR_H_

#include <cstdint>
#include <vector>

#include "bis/scenario.pb.h"
#include "loader/plugin_registry.h"

namespace bis::host {

/// The original benchmark's scenario distribution (REFERENCE.md).
struct GeneratorOptions {
  uint32_t count = 40;
  double seconds = 30;
  double fps = 20;
  uint64_t seed = 1;
  uint32_t goals_per_agent = 100;
  double measurement_sigma = 0.02;
  double control_sigma = 0.02;
  /// Goals: x, y uniform in [-xy_range, xy_range], z in [z_min, z_max].
  double xy_range = 2.5;
  double z_min = 2.5;
  double z_max = 5.0;
  /// Plugins that produce the human's motion.
  std::string human_model = "ball3d";
  std::string human_policy = "heuristic_human";
};

/// Scenario `index` of the set: its own seed (from the set's seed and the
/// index), goals for robot and human, and the human's motion recorded by
/// simulating the human policy on its ball model with control noise.
bis::v1::Scenario generate_scenario(const PluginRegistry& registry,
                                    const GeneratorOptions& options,
                                    uint32_t index);

}  // namespace bis::host

#endif  // BIS_HOST_SCENARIO_GENERATOR_H_
