// Compiled by tests/sdk/check_compile_fail.cmake once per PROBE value: 0 is
// the SDK's way to report diagnostics and must compile; every other value
// tries to reach the host's raw output or input struct through the SDK's
// public types and must not compile.
#include <bis/plugin.hpp>

struct Probe {
  static constexpr const char* kName = "probe";
  static constexpr const char* kVersion = "0.0.0";
  static constexpr const char* kSummary = "Compile-time probe.";
  explicit Probe(const bis::Params&) {}
  void compute_control(const bis::ControlInput& in, bis::ControlOutput& out) {
#if PROBE == 0
    out.set_phi(in.pair(0).distance());
    out.set_solver_status(bis::SolverStatus::kOptimal);
#elif PROBE == 1
    out.raw->phi = 1.0;  // the 1.1 SDK's public member
#elif PROBE == 2
    out.out_->phi = 1.0;  // the private pointer
#elif PROBE == 3
    const bis_control_input* raw = in.raw;  // the 1.1 input's member
    (void)raw;
#elif PROBE == 4
    const bis_obstacle_pair* p = in.pair(0).raw;  // the 1.1 pair's member
    (void)p;
#elif PROBE == 5
    out.reset(in);  // the wrapper's own reset
#endif
  }
};

BIS_PLUGIN_LIBRARY(bis::controller_plugin<Probe>())
