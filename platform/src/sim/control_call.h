// The buffers of one controller call and the ABI input that points into
// them, shared by the robot's controller and interactive humans' safety
// controllers.
#ifndef BIS_HOST_SIM_CONTROL_CALL_H_
#define BIS_HOST_SIM_CONTROL_CALL_H_

#include <cstdint>

#include "bis/plugin.hpp"
#include "sim/agent.h"

namespace bis::host {

/// Everything a controller call needs, kept alive for the call.
struct ControlCall {
  VecN u0, f, u, lg;
  MatN g;
  MatN metric;  // the model's control metric, when it declares one
  /// The scenario's length_scale (1 when unset), told to the controller.
  double length_scale = 1.0;
  bis_control_input input{};
  bis_control_output output{};
};

/// Fills call->input for `agent` at `x_view` with u0 (already in call->u0),
/// f, g and (when the model declares one, else NULL) the control metric at
/// `x_view`, and the `count` pairs at `pairs` (which must outlive the call),
/// and resets call->output to write into call->u and call->lg.
void prepare_call(SimAgent& agent, const VecN& x_view, double dt,
                  const bis_obstacle_pair* pairs, uint32_t count,
                  ControlCall* call);

}  // namespace bis::host

#endif  // BIS_HOST_SIM_CONTROL_CALL_H_
