// The humans and obstacles an episode's robot shares its world with: one
// general mechanism (an entity with a true state, a view the robot's side
// is told, and optionally a decision of its own) so that the world loop is a
// loop over entities, whatever their number and kind.
#ifndef BIS_HOST_SIM_WORLD_ENTITY_H_
#define BIS_HOST_SIM_WORLD_ENTITY_H_

#include <memory>
#include <string>
#include <vector>

#include "bis/result.pb.h"
#include "bis/scenario.pb.h"
#include "geometry/closest_points.h"
#include "sim/agent.h"
#include "sim/episode_request.h"
#include "sim/random_stream.h"

namespace bis::host {

/// An entity's centre at one frame.
struct EntityState {
  Vec3 position = Vec3::Zero();
  Vec3 velocity = Vec3::Zero();
};

/// What the robot's controller is told about an entity in one frame: its
/// centre's position, velocity and acceleration (the pair's
/// obstacle_point_acceleration).
struct EntityView {
  Vec3 position = Vec3::Zero();
  Vec3 velocity = Vec3::Zero();
  Vec3 acceleration = Vec3::Zero();
};

class WorldEntity;
using Entities = std::vector<std::unique_ptr<WorldEntity>>;

/// The robot as it truly is in a frame, for the entities that decide (the
/// ABI 1.2 part of an agent's input); the pointers are the world's, valid
/// during decide.
struct RobotTruth {
  const VecN* state = nullptr;
  const std::vector<bis_body>* bodies = nullptr;
  const std::vector<bis_segment>* poses = nullptr;  ///< at *state
  double length_scale = 1.0;
  int frame = 0;
};

/// A human or an obstacle. Per frame the world calls, in this order:
/// begin_frame (the true state; no random draws), observe (what the robot
/// is told; measurement draws), decide (interactive humans: policy and
/// their own safe control), apply (interactive humans: the step of their
/// dynamics, with control noise).
class WorldEntity {
 public:
  virtual ~WorldEntity() = default;
  /// Sets the true state of frame t; returns whether the entity reached a
  /// goal of its own that counts in the efficiency (interactive humans;
  /// not adversarial ones, whose goals only their own record counts).
  virtual bool begin_frame(int t) = 0;
  /// What the robot's side observes of the entity in frame t.
  virtual EntityView observe(int t) = 0;
  /// Lets an interactive human see the others: called once all entities
  /// exist; `self` is this entity's index.
  virtual void connect(const Entities& /*all*/, int /*self*/) {}
  /// Decides this frame's command from the true world: every entity's
  /// state, the robot's true pair with each (`robot_pairs[k]`, entity k) and
  /// the robot itself.
  virtual void decide(const Entities& /*all*/,
                      const std::vector<PairRecord>& /*robot_pairs*/,
                      const RobotTruth& /*robot*/) {}
  /// Applies the decided command for one frame.
  virtual void apply() {}

  const EntityState& truth() const { return truth_; }
  const ObstacleShape& shape() const { return shape_; }
  bis::v1::EntityResult::Kind kind() const { return kind_; }
  const std::string& id() const { return id_; }
  /// Radius of a sphere about the centre that holds the shape (0 for a
  /// point).
  double bounding_radius() const;
  /// The shape as the scenario gives it (for results and the replay).
  const bis::v1::Shape& shape_proto() const { return shape_proto_; }
  /// Goals this entity reached (interactive humans).
  int goals() const { return goals_; }
  /// Takes ownership of the random stream the entity draws from, when it
  /// has one of its own.
  void keep_stream(std::unique_ptr<RandomStream> stream) {
    stream_ = std::move(stream);
  }

 protected:
  WorldEntity(std::string id, bis::v1::EntityResult::Kind kind,
              const bis::v1::Shape& shape, bool planar);

  EntityState truth_;
  int goals_ = 0;

 private:
  std::string id_;
  bis::v1::EntityResult::Kind kind_;
  bis::v1::Shape shape_proto_;
  ObstacleShape shape_;
  std::unique_ptr<RandomStream> stream_;
};

/// What entities are made from: the episode's request and the world's
/// constants.
struct EntitySetup {
  const EpisodeRequest* request = nullptr;
  /// The episode's options, scaled for its scenario (scaled_for): what the
  /// entities read in place of request->options.
  const EpisodeOptions* options = nullptr;
  bool planar = false;
  double dt = 0;
  double sigma_m = 0, sigma_u = 0;
  /// The episode's stream. The first human draws from it at exactly the
  /// places the one-human world always did; every further human draws from
  /// a stream of its own (entity_seed), so the robot's and the first human's
  /// noise do not depend on how many others there are.
  RandomStream* episode_rng = nullptr;
};

/// The seed of entity k's own stream (k >= 1), tagged so that it is not
/// the formula of a replication's seed, mix64(seed ^ mix64(r)).
uint64_t entity_seed(uint64_t episode_seed, int k);

/// Whether a HUMAN agent is interactive: its behaviour, or the experiment's
/// human_mode when it leaves it unspecified.
bool is_interactive(const bis::v1::Agent& agent, const EpisodeOptions& options);

/// Whether an interactive HUMAN is adversarial (its policy's command applied
/// within the plausibility envelope, no avoidance controller): its behaviour
/// ADVERSARIAL, or human_mode ADVERSARIAL when it leaves it unspecified.
bool is_adversarial(const bis::v1::Agent& agent, const EpisodeOptions& options);

/// The scenario's HUMAN agents in order, then its obstacles in order, each
/// connected to the others. Throws std::invalid_argument for what the world
/// cannot run (a replayed human whose recording is too short, an
/// interactive human without its plugins or under BIS_LOOKAHEAD).
Entities make_entities(const EntitySetup& setup);

/// The proto shape as the geometry's shape, z read as 0 when planar (a
/// box keeps its z half extent).
ObstacleShape obstacle_shape(const bis::v1::Shape& shape, bool planar);

/// Indices 0..n-1 sorted by pairs[k].pair.distance, nearest first; ties keep
/// the lower index first.
void order_by_distance(const PairRecord* pairs, int n, std::vector<int>* order);

}  // namespace bis::host

#endif  // BIS_HOST_SIM_WORLD_ENTITY_H_
