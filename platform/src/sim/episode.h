// One episode: a robot with a controller in a scenario's world of humans
// and obstacles.
#ifndef BIS_HOST_SIM_EPISODE_H_
#define BIS_HOST_SIM_EPISODE_H_

#include <cstdint>
#include <memory>
#include <vector>

#include "bis/plugin_abi.h"
#include "bis/result.pb.h"
#include "sim/episode_request.h"

namespace bis::host {

/// One episode frame by frame: run_episode drives it from the first frame to
/// the last; the benchmarks time single frames. Construction and step()
/// throw on invalid input and plugin faults (run_episode turns them into a
/// FAILED episode).
class EpisodeStepper {
 public:
  /// Makes the plugin instances and the agents; `request` and `episode`
  /// must outlive the stepper. Metrics, timing and status go to `episode`
  /// at finish(), traces (when requested) frame by frame.
  EpisodeStepper(const EpisodeRequest& request, bis::v1::Episode* episode);
  ~EpisodeStepper();
  EpisodeStepper(const EpisodeStepper&) = delete;
  EpisodeStepper& operator=(const EpisodeStepper&) = delete;

  /// The next frame to run, and the episode's length.
  int frame() const;
  int frame_count() const;
  bool done() const { return frame() >= frame_count(); }
  /// Runs one frame: the entities' states and views, the robot's
  /// estimation, the closest points, reference and safe control, metrics,
  /// and the step of the dynamics.
  void step();
  /// The first half of step(): the entities' states, the robot's estimation,
  /// the pairs and the reference control, up to the controller's input,
  /// which is returned (valid until apply()). For a caller that chooses the
  /// control itself (the Python episode API); apply() must follow.
  const bis_control_input& prepare();
  /// The second half of step() with `u` (control_dim values) as the control
  /// in place of the controller's: clipping, metrics, trace and dynamics as
  /// in step(). u counts as an intervention where it differs from u0.
  void apply(const double* u);
  /// The metrics of the frames so far, as finish() would write them.
  void metrics_so_far(bis::v1::Metrics* out) const;
  /// Writes metrics and timing and marks the episode OK.
  void finish();

  /// The robot controller's call of the last step(), valid until the next:
  /// its input (the pairs nearest first), its output, and order[i], the
  /// entity (human or obstacle, in scenario order) of pairs[i].
  struct ControlView {
    const bis_control_input* input = nullptr;
    const bis_control_output* output = nullptr;
    const std::vector<int>* order = nullptr;
  };
  ControlView last_control() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

/// Runs one episode. A plugin that fails (bad status, non-finite output,
/// exception) fails only this episode: the result has status FAILED and the
/// reason; this function does not throw for plugin faults.
bis::v1::Episode run_episode(const EpisodeRequest& request);

}  // namespace bis::host

#endif  // BIS_HOST_SIM_EPISODE_H_
