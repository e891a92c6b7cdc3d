// Disturbances and faults of one episode (Options.disturbances, an
// experiment's disturbance axes, `bis run --disturbance`): what the world
// does to the robot's sensing, its actuation and its model, and how fast
// its humans move. Every field's default (0) is off, and an episode with
// every field off runs exactly as one without this file.
#ifndef BIS_HOST_SIM_DISTURBANCES_H_
#define BIS_HOST_SIM_DISTURBANCES_H_

#include <cstdint>
#include <deque>
#include <string>
#include <vector>

#include "bis/experiment.pb.h"
#include "loader/params.h"
#include "sim/agent.h"
#include "sim/random_stream.h"

namespace bis::host {

/// The disturbances of one episode; the meaning of every field is that of
/// its namesake in bis.v1.Disturbances (proto/bis/experiment.proto).
struct Disturbances {
  double measurement_noise_scale = 0;
  int measurement_delay_frames = 0;
  double dropout_probability = 0;
  double measurement_bias = 0;
  int control_delay_frames = 0;
  double actuator_lag = 0;
  double control_noise_sigma = 0;
  double model_mismatch_g_scale = 0;
  double human_speed_factor = 0;

  /// Whether any field is set.
  bool any() const;
  /// Whether the controller's view of the world is disturbed (delay,
  /// dropout or bias).
  bool view() const {
    return measurement_delay_frames > 0 || dropout_probability > 0 ||
           measurement_bias != 0;
  }
  /// Whether the command reaching the actuators is disturbed.
  bool actuation() const {
    return control_delay_frames > 0 || actuator_lag > 0 ||
           control_noise_sigma > 0;
  }
  /// The factor of the measurement noise's sigma (1 when unset).
  double noise_scale() const {
    return measurement_noise_scale == 0 ? 1.0 : measurement_noise_scale;
  }
  /// The factor of g in the controller's model (1 when unset).
  double g_scale() const {
    return model_mismatch_g_scale == 0 ? 1.0 : model_mismatch_g_scale;
  }
  /// The factor of the humans' speed (1 when unset).
  double speed_factor() const {
    return human_speed_factor == 0 ? 1.0 : human_speed_factor;
  }
  bool operator==(const Disturbances&) const = default;
};

/// The disturbances' names, in the order of their proto fields (the order
/// of a configuration id's disturbance part).
const std::vector<std::string>& disturbance_names();

/// Sets the disturbance `name` to `value`; throws std::invalid_argument
/// naming `where`, the disturbance and what was expected for an unknown
/// name (with the nearest known one) or a value out of its range.
void set_disturbance(Disturbances* d, const std::string& name, double value,
                     const std::string& where);

/// The value of the disturbance `name` (a name of disturbance_names()).
double disturbance_value(const Disturbances& d, const std::string& name);

/// The message's fields in the order of disturbance_names(), unchecked.
std::vector<double> disturbance_values(const bis::v1::Disturbances& message);
/// From the message, every field checked as by set_disturbance.
Disturbances disturbances_from(const bis::v1::Disturbances& message,
                               const std::string& where);
/// The message of `d` (fields left at 0 when off).
bis::v1::Disturbances to_proto(const Disturbances& d);

/// "measurement_delay_frames=2,dropout_probability=0.1": the set fields in
/// the order of disturbance_names() (empty when none is set).
std::string to_string(const Disturbances& d);

/// The seed of a disturbance's own stream: tagged like entity_seed, so that
/// no disturbance draws from the episode's stream (whose draws are those of
/// an undisturbed episode) nor from another disturbance's.
uint64_t disturbance_seed(uint64_t episode_seed, uint64_t tag);
/// The tags of the disturbances that draw random numbers.
inline constexpr uint64_t kDropoutStream = 1;
inline constexpr uint64_t kControlNoiseStream = 2;

/// `params` of `plugin` with the parameter `name` (given, else its declared
/// default) times `factor`: an interactive human's bounds under
/// human_speed_factor. Throws std::invalid_argument naming `who` when the
/// plugin declares no such parameter.
ParamSet with_scaled_param(const Plugin& plugin, const ParamSet& params,
                           const std::string& name, double factor,
                           const std::string& who);

/// What the controller is told in one frame: the robot's state it sees,
/// the state u0 is computed from and every entity's target.
struct ViewFrame {
  VecN x_view, x_ref;
  std::vector<PairTarget> targets;
};

/// The robot's sensing faults: bias, then delay, then dropout. Each frame
/// the world hands it what the robot's side observed; it returns what the
/// controller is told.
class SensingFaults {
 public:
  /// `humans[k]`: whether entity k is a human (the bias moves only those:
  /// the map of obstacles is known).
  SensingFaults(const Disturbances& d, uint64_t episode_seed,
                std::vector<bool> humans);
  /// Frame t's observation in, the controller's view out (valid until the
  /// next call). The dropout stream draws one number every frame, whatever
  /// the probability, so episodes that differ in it drop nested sets of
  /// frames.
  const ViewFrame& filter(int t, const VecN& x_view, const VecN& x_ref,
                          const std::vector<PairTarget>& targets);

 private:
  double bias_, dropout_;
  size_t delay_;
  std::vector<bool> humans_;
  RandomStream dropout_rng_;
  std::deque<ViewFrame> history_;  // the last delay_ + 1 observations
  ViewFrame delivered_;
};

/// The robot's actuation faults: control delay, then the actuators'
/// first-order lag, then extra control noise.
class ActuationFaults {
 public:
  ActuationFaults(const Disturbances& d, uint64_t episode_seed, double dt,
                  int control_dim);
  /// The command the actuators apply in this frame, given the command of
  /// this frame (valid until the next call).
  const VecN& actuate(const VecN& command);

 private:
  size_t delay_;
  double alpha_;  // the lag's step response after one frame
  double sigma_;
  RandomStream noise_rng_;
  std::deque<VecN> queue_;  // commands not yet applied
  VecN actuated_;           // the lag's state
  VecN noise_out_;
};

}  // namespace bis::host

#endif  // BIS_HOST_SIM_DISTURBANCES_H_
