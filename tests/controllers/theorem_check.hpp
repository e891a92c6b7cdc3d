// Runs each method through its ABI table with random parameters and checks
// Theorem 1: the output decomposes with beta = 0 and alpha equal to the
// method's closed form.
#ifndef BIS_TESTS_CONTROLLERS_THEOREM_CHECK_HPP_
#define BIS_TESTS_CONTROLLERS_THEOREM_CHECK_HPP_

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "bis/unified.hpp"
#include "controllers/bfm/bfm.hpp"
#include "controllers/none/none.hpp"
#include "controllers/pfm/pfm.hpp"
#include "controllers/random_inputs.hpp"
#include "controllers/sma/sma.hpp"
#include "controllers/ssa/ssa.hpp"
#include "controllers/sss/sss.hpp"
#include "support/control_input_storage.hpp"

namespace bis::testing {

/// Counts of the branches a batch of checks exercised, so a test can insist
/// that both sides of every indicator occurred.
struct BranchCounts {
  int ib[2] = {0, 0};
  int ia_ib[2] = {0, 0};
};

inline void expect_alpha(double alpha, double expected, const Decomposition& d,
                         const std::string& what) {
  const double scale =
      std::max({1.0, std::abs(expected), std::abs(d.mu), std::abs(d.gamma)});
  EXPECT_LE(std::abs(alpha - expected), 1e-9 * scale)
      << what << ": alpha " << alpha << " expected " << expected;
}

/// Checks all six controllers on one single-pair input.
inline void check_theorem1(Rng& rng, ControlInputStorage& s,
                           BranchCounts& counts, const std::string& where) {
  const Eigen::VectorXd u0 = s.u0;
  auto run = [&](const bis_controller_plugin* plugin, const ParamList& params,
                 const char* name) {
    const ControlResult r = run_controller(plugin, params, s);
    EXPECT_EQ(r.status, BIS_STATUS_OK) << name << " " << r.message;
    const Decomposition d =
        decompose(r.u, u0, r.lg_phi, r.phi, r.lf_phi, r.slack);
    EXPECT_LE(d.beta, 1e-9 * (1 + u0.norm())) << where << " " << name;
    return std::pair{r, d};
  };
  const double d_min = rng.uniform(0.5, 4.0), k = rng.uniform(0.2, 3.0);
  const double c = rng.uniform(0.5, 20), eta = rng.uniform(0.5, 20);
  const double gamma = rng.uniform(0.1, 10), t = rng.uniform(0.1, 3);
  {
    auto [r, d] = run(controller_table<controllers::None>(),
                      {{"d_min", d_min}, {"k", k}}, "none");
    expect_alpha(d.alpha, d.mu, d, where + " none");
    EXPECT_EQ(r.intervened, 0);
  }
  {
    auto [r, d] = run(controller_table<controllers::Pfm>(),
                      {{"d_min", d_min}, {"k", k}, {"c1", c}}, "pfm");
    expect_alpha(d.alpha, pfm_alpha(d, c), d, where + " pfm");
    ++counts.ib[d.indicator_b];
  }
  {
    auto [r, d] = run(controller_table<controllers::Sma>(),
                      {{"d_min", d_min}, {"k", k}, {"c2", c}}, "sma");
    expect_alpha(d.alpha, sma_alpha(d, c), d, where + " sma");
  }
  {
    auto [r, d] = run(controller_table<controllers::Ssa>(),
                      {{"d_min", d_min}, {"k", k}, {"eta", eta}}, "ssa");
    EXPECT_DOUBLE_EQ(r.slack, -eta);
    expect_alpha(d.alpha, ssa_alpha(d), d, where + " ssa");
    ++counts.ia_ib[d.indicator_a && d.indicator_b];
  }
  for (int energy = 0; energy < 2; ++energy) {
    auto [r, d] = run(controller_table<controllers::Bfm>(),
                      {{"energy", double(energy)},
                       {"d_min", d_min},
                       {"t", t},
                       {"k", k},
                       {"gamma", gamma}},
                      "bfm");
    EXPECT_NEAR(r.slack, -gamma * r.phi, 1e-12 * (1 + std::abs(r.slack)));
    expect_alpha(d.alpha, bfm_alpha(d), d, where + " bfm");
  }
  for (int energy = 0; energy < 2; ++energy) {
    // BIS's doubled reference projects 2 u0, not u0, so Theorem 1 does not
    // describe it: even with the constraint slack u = 2 u0, which keeps the
    // safety component 2 mu (not mu) and moves the efficiency component by
    // |u0^e| (beta != 0). Its own closed form, checked here instead:
    // alpha = 2 mu where 2 mu <= gamma, else gamma; beta = |u0^e|. The
    // diagnostics are those of the enforced constraint, so decompose() with
    // the reported phi, L_f, L_g and slack must reproduce exactly that.
    const ControlResult r = run_controller(controller_table<controllers::Bfm>(),
                                           {{"energy", double(energy)},
                                            {"d_min", d_min},
                                            {"t", t},
                                            {"k", k},
                                            {"gamma", gamma},
                                            {"bis_double_reference", 1}},
                                           s);
    EXPECT_EQ(r.status, BIS_STATUS_OK) << r.message;
    EXPECT_NEAR(r.slack, -gamma * r.phi, 1e-12 * (1 + std::abs(r.slack)));
    const Decomposition d =
        decompose(r.u, u0, r.lg_phi, r.phi, r.lf_phi, r.slack);
    const bool doubled_violates = 2 * d.mu > d.gamma;
    expect_alpha(d.alpha, doubled_violates ? d.gamma : 2 * d.mu, d,
                 where + " bfm bis_double_reference");
    const Eigen::VectorXd u0_e =
        u0 - (r.lg_phi.dot(u0) / r.lg_phi.squaredNorm()) * r.lg_phi;
    EXPECT_NEAR(d.beta, u0_e.norm(), 1e-9 * (1 + u0.norm()))
        << where << " bfm bis_double_reference";
    EXPECT_EQ(r.intervened, (r.u.array() != u0.array()).any() ? 1 : 0);
  }
  for (int gate = 0; gate < 2; ++gate) {
    auto [r, d] = run(
        controller_table<controllers::Sss>(),
        {{"d_min", d_min}, {"k", k}, {"gamma", gamma}, {"gate", double(gate)}},
        "sss");
    // gate none (1) is BFM's rule on phi: alpha = (1 - I_A) mu + I_A gamma.
    expect_alpha(d.alpha, gate == 0 ? sss_alpha(d) : bfm_alpha(d), d,
                 where + " sss");
  }
}

}  // namespace bis::testing

#endif  // BIS_TESTS_CONTROLLERS_THEOREM_CHECK_HPP_
