// cautious_ssa: the safe set algorithm with a safety margin that grows with
// the robot's approach speed -- a complete third-party controller in one
// file, using the SDK's energy functions and exact projection.
#include <algorithm>
#include <bis/energy.hpp>
#include <bis/plugin.hpp>
#include <bis/qp.hpp>

namespace {

class CautiousSsa {
 public:
  static constexpr const char* kName = "cautious_ssa";
  static constexpr const char* kVersion = "1.0.0";
  static constexpr const char* kSummary =
      "SSA whose required decrease of phi grows with the approach speed.";
  static constexpr auto kParams = bis::params(
      bis::real_param("d_min", 2.0, 0.1, 10.0, "Minimum distance (m)."),
      bis::real_param("k", 2.0, 0.0, 10.0, "Safety-index gain on d_dot (s)."),
      bis::real_param("eta", 2.0, 0.0, 100.0,
                      "Required decrease rate of phi when phi >= 0."),
      bis::real_param("speed_gain", 1.0, 0.0, 100.0,
                      "Extra decrease per m/s of approach speed."));

  explicit CautiousSsa(const bis::Params& p)
      : d_min_(p.real("d_min")),
        k_(p.real("k")),
        eta_(p.real("eta")),
        speed_gain_(p.real("speed_gain")) {}

  void compute_control(const bis::ControlInput& in, bis::ControlOutput& out) {
    // Pair 0 is the nearest human or obstacle: this simple method needs no
    // other.
    const bis::EnergyTerms phi = bis::safety_index(in, 0, d_min_, k_);
    const double approach = std::max(0.0, -phi.distance_rate);
    const double slack = -(eta_ + speed_gain_ * approach);
    bis::report_energy(out, 0, phi, slack);
    if (phi.value < 0) return;  // safe: keep u0
    // phi_dot = L_f + L_g u <= slack  <=>  L_g u <= slack - L_f.
    bis::apply_solution(out,
                        bis::project_halfspace(in.u0, phi.lg, slack - phi.lf));
  }

 private:
  double d_min_, k_, eta_, speed_gain_;
};

}  // namespace

BIS_PLUGIN_LIBRARY(bis::controller_plugin<CautiousSsa>())
