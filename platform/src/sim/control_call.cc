#include "sim/control_call.h"

namespace bis::host {

void prepare_call(SimAgent& agent, const VecN& x_view, double dt,
                  const bis_obstacle_pair* pairs, uint32_t count,
                  ControlCall* call) {
  agent.dynamics(x_view, &call->f, &call->g);
  const int nu = agent.control_dim();
  call->u.resize(nu);
  call->lg.resize(nu);
  bis_control_input& in = call->input;
  in.struct_size = sizeof(bis_control_input);
  in.state_dim = static_cast<uint32_t>(agent.state_dim());
  in.control_dim = static_cast<uint32_t>(nu);
  in.dt = dt;
  in.x = x_view.data();
  in.u0 = call->u0.data();
  in.f = call->f.data();
  in.g = call->g.data();
  in.u_min = agent.u_min().data();
  in.u_max = agent.u_max().data();
  in.pair_count = count;
  in.pairs = pairs;
  in.length_scale = call->length_scale;
  // At the same x as f and g: the controller weighs u - u0 where it
  // linearises.
  if (agent.has_control_metric()) {
    agent.control_metric(x_view, &call->metric);
    in.metric = call->metric.data();
  } else {
    in.metric = nullptr;
  }
  bis_control_output& out = call->output;
  out = bis_control_output{};
  out.struct_size = sizeof(bis_control_output);
  out.u = call->u.data();
  out.lg_phi = call->lg.data();
}

}  // namespace bis::host
