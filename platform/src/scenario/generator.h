// Generating scenarios: goal sequences, obstacles and the passive humans'
// recordings.
#ifndef BIS_HOST_SCENARIO_GENERATOR_H_
#define BIS_HOST_SCENARIO_GENERATOR_H_

#include <cstdint>
#include <string>
#include <vector>

#include "bis/scenario.pb.h"
#include "loader/plugin_registry.h"

namespace bis::host {

/// The original benchmark's scenario distribution (docs/original-semantics.md,
/// "Scenario generation"), extended to several humans and static obstacles.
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
  /// HUMAN agents (>= 0) and static obstacles (>= 0); together 1 to
  /// kMaxGeneratedEntities. One human and no obstacle is the original
  /// distribution, bit for bit.
  uint32_t humans = 1;
  uint32_t obstacles = 0;
  /// With obstacles, every goal (the robot's and the humans') lies at least
  /// this far from every obstacle's surface, so that a safe controller can
  /// reach it: the controllers keep d >= d_min = 2 m from every obstacle
  /// (the bundled grids' d_min) and a goal counts as reached within 0.3 m
  /// (EpisodeOptions::goal_distance), so a goal needs at least 2.3 m; 0.2 m
  /// more is the margin. Controllers run with a larger d_min (3 m in some
  /// grids) still cannot reach the goals nearest the obstacles.
  double goal_clearance = 2.5;
  /// Plugins that produce the humans' motion.
  std::string human_model = "ball3d";
  std::string human_policy = "heuristic_human";
  /// The safety controller each human runs against the other humans and the
  /// obstacles when there is more than one human or any obstacle (with
  /// d_min 1 and k 1, as the interactive human's). Tests set "none" to see
  /// the crowd without it.
  std::string human_controller = "ssa";
};

/// Humans and obstacles together at most: the QP's constraint capacity
/// (kMaxQpConstraints), one pair per entity.
inline constexpr uint32_t kMaxGeneratedEntities = 32;

/// Throws std::invalid_argument with one line naming the flag (--humans,
/// --obstacles) unless 1 <= humans + obstacles <= kMaxGeneratedEntities.
void check_generator_options(const GeneratorOptions& options);

/// Scenario `index` of the set. Its seed is mix64(seed ^ mix64(0x5ce7a210 +
/// index)); one random stream of that seed makes every draw, in this order:
///
/// 1. The robot's goals, then human 0's, then human 1's, ... (each goal x,
///    y, z as in GeneratorOptions, velocity 0). The agents are "robot" and
///    "human" for a single human, "human_0" .. "human_{N-1}" for N > 1.
///    Human k starts at rest at (5, 5, 0) turned by 2 pi k / N about z
///    (human 0 at (5, 5, 0)).
/// 2. The obstacles "obstacle_0" .. "obstacle_{M-1}", static, in order.
///    Obstacle j is
///    - j even: a vertical capsule pillar of radius 0.3 whose axis spans
///      z_min..z_max (centre z (z_min + z_max) / 2, half axis
///      (0, 0, (z_max - z_min) / 2));
///    - j odd: a box of half extents 0.4 x 0.25 x z_max / 2 (centre z
///      z_max / 2: it stands on the floor), turned by a yaw about z.
///    Each attempt draws the centre's x, then y, both uniform in
///    [-(xy_range + 1.5), xy_range + 1.5] (wider than the goals' square, so
///    that obstacles may stand beside it), then for a box the yaw, uniform
///    in [0, pi). The attempt is rejected, and drawn again whole, when the
///    centre lies within 3 m, measured horizontally, of (-4, -4) (the arms'
///    bases: the links near the base cannot keep d_min = 2 from an obstacle
///    nearer than that), or within 1.5 m of the origin, of (-5, -5) (the
///    ball robots' start, the
///    ball2d and ball3d initial_p defaults), of a human's start or of an
///    earlier obstacle's centre; or else when less than 40% of the goals'
///    square [-xy_range, xy_range]^2 stays free. The free share is counted on
///    a fixed 21 x 21 grid of points spanning the square (corners and edges
///    included): a point is free when its horizontal distance to every
///    obstacle placed so far, the candidate included, is at least
///    goal_clearance (the point is taken at the obstacle centre's height).
///    With no obstacle nothing here is drawn.
/// 3. Goals closer than goal_clearance to an obstacle's surface (the
///    point-to-capsule or point-to-box distance, 0 inside), in agent order
///    and goal order: each is drawn again (x, y, z) until it is at least
///    goal_clearance from every obstacle (step 2 leaves at least about 40%
///    of the square for them). For the default ranges that distance is
///    horizontal (a goal's z lies within every obstacle's z extent), so it
///    holds for planar robots too, which read z as 0.
/// 4. The frames. Each human is a ball agent of `human_model` driven by
///    `human_policy` (3 normal draws per frame for its noise), advancing its
///    goal at 0.3 m and 0.5 m/s; its recorded row t is its state at frame t
///    and the command it applied (clipped to the model's limits), after
///    which control noise is drawn. With one human and no obstacle the
///    policy's command is applied as it is. Otherwise the humans move
///    jointly, frame by frame: every human's policy (normals in human
///    order), then for each human one `human_controller` call whose pairs
///    are the other humans (points at their true positions and velocities)
///    and the obstacles, nearest first (ties: humans in order, then
///    obstacles in order), then every human's command applied in order.
///    The recorded acceleration is that safe, clipped command.
///
/// Throws std::invalid_argument for invalid options (check_generator_options)
/// or when 10000 draws in a row cannot place an obstacle or a goal.
bis::v1::Scenario generate_scenario(const PluginRegistry& registry,
                                    const GeneratorOptions& options,
                                    uint32_t index);

}  // namespace bis::host

#endif  // BIS_HOST_SCENARIO_GENERATOR_H_
