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
  static constexpr bis_param_decl kParams[] = {
      bis::real_param("d_min", 2.0, 0.1, 10.0, "Minimum distance (m)."),
      bis::real_param("k", 2.0, 0.0, 10.0, "Safety-index gain on d_dot (s)."),
      bis::real_param("eta", 2.0, 0.0, 100.0,
                      "Required decrease rate of phi when phi >= 0."),
      bis::real_param("speed_gain", 1.0, 0.0, 100.0,
                      "Extra decrease per m/s of approach speed."),
  };

  explicit CautiousSsa(const bis::Params& p)
      : d_min_(p.real("d_min")),
        k_(p.real("k")),
        eta_(p.real("eta")),
        speed_gain_(p.real("speed_gain")) {}

  void compute_control(const bis::ControlInput& in, bis::ControlOutput& out) {
    // Only the nearest pair matters to this simple method.
    int nearest = 0;
    for (int i = 1; i < in.pair_count(); ++i) {
      if (in.pair(i).distance() < in.pair(nearest).distance()) nearest = i;
    }
    const bis::EnergyTerms phi = bis::safety_index(in, nearest, d_min_, k_);
    const double approach = std::max(0.0, -phi.distance_rate);
    const double slack = -(eta_ + speed_gain_ * approach);
    out.raw->phi = phi.value;
    out.raw->lf_phi = phi.lf;
    out.raw->slack = slack;
    out.raw->critical_pair = static_cast<uint32_t>(nearest);
    out.lg_phi = phi.lg;
    if (phi.value < 0) return;  // safe: keep u0
    // phi_dot = L_f + L_g u <= slack  <=>  L_g u <= slack - L_f.
    const bis::QpSolution s =
        bis::project_halfspace(in.u0, phi.lg, slack - phi.lf);
    if (s.status != bis::QpStatus::kOptimal) {
      out.raw->solver_status = BIS_SOLVER_INFEASIBLE;
      return;
    }
    out.u = s.u;
    out.raw->solver_status = BIS_SOLVER_OPTIMAL;
    out.raw->intervened = s.active_count > 0;
    out.raw->active_constraints = static_cast<uint32_t>(s.active_count);
  }

 private:
  double d_min_, k_, eta_, speed_gain_;
};

}  // namespace

BIS_PLUGIN_LIBRARY(bis::controller_plugin<CautiousSsa>())
