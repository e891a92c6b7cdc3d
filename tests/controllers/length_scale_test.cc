// Scaled worlds: a method's length-dimensioned parameter left at its
// default follows the input's length_scale s by its dimension (d_min s, the
// safety index's k s, eta s^2, ...), exactly as if the user had given
// default * s^power; a given value is never scaled; at s = 1 (and 0,
// unset) the defaults are used as they are.
#include <gtest/gtest.h>

#include <string>

#include "controllers/bfm/bfm.hpp"
#include "controllers/none/none.hpp"
#include "controllers/nullspace/nullspace.hpp"
#include "controllers/pfm/pfm.hpp"
#include "controllers/random_inputs.hpp"
#include "controllers/sma/sma.hpp"
#include "controllers/ssa/ssa.hpp"
#include "controllers/sss/sss.hpp"
#include "controllers/unified/unified.hpp"
#include "support/control_input_storage.hpp"

namespace bis::testing {
namespace {

constexpr double kS = 0.1;

void expect_same(const ControlResult& a, const ControlResult& b,
                 const std::string& what) {
  ASSERT_EQ(a.status, BIS_STATUS_OK) << a.message;
  ASSERT_EQ(b.status, BIS_STATUS_OK) << b.message;
  EXPECT_EQ(a.u, b.u) << what;
  EXPECT_EQ(a.phi, b.phi) << what;
  EXPECT_EQ(a.slack, b.slack) << what;
  EXPECT_EQ(a.intervened, b.intervened) << what;
}

// The default of `name` in T's declarations.
template <class T>
double default_of(const char* name) {
  for (const bis_param_decl& d : T::kParams)
    if (std::string(d.name) == name) return d.default_value;
  ADD_FAILURE() << name;
  return 0;
}

// `scaled` (name, power) at defaults at length_scale kS equals the given
// values default * kS^power at length_scale 1; `extra` is given to both.
template <class T>
void check(const std::string& what,
           const std::vector<std::pair<const char*, int>>& scaled,
           const ParamList& extra = {}) {
  Rng rng(7);
  int moved = 0;
  for (int trial = 0; trial < 200; ++trial) {
    ControlInputStorage s(6, 3);
    randomise_dynamics(rng, s);
    // Pairs at the small world's distances, where the scaled d_min acts.
    for (int i = 0; i < 2; ++i) add_random_pair(rng, s, 0.03, 0.4);
    ParamList explicit_values = extra;
    for (const auto& [name, power] : scaled) {
      double f = 1;
      for (int p = 0; p < power; ++p) f *= kS;
      explicit_values.push_back({name, default_of<T>(name) * f});
    }
    s.length_scale = kS;
    const ControlResult at_default =
        run_controller(controller_table<T>(), extra, s);
    // Given values are not scaled, whatever the input's length_scale.
    const ControlResult given_small =
        run_controller(controller_table<T>(), explicit_values, s);
    s.length_scale = 1.0;
    const ControlResult given =
        run_controller(controller_table<T>(), explicit_values, s);
    expect_same(at_default, given, what + " default at 0.1");
    expect_same(given_small, given, what + " given at 0.1");
    // Unset (0) and 1 use the defaults unchanged.
    const ControlResult one = run_controller(controller_table<T>(), extra, s);
    s.length_scale = 0.0;
    const ControlResult unset = run_controller(controller_table<T>(), extra, s);
    expect_same(unset, one, what + " unset");
    if (at_default.u != one.u || at_default.phi != one.phi) ++moved;
  }
  EXPECT_GT(moved, 20) << what << ": the scale changes the output";
}

TEST(controllers_length_scale, DefaultsFollowTheScaleGivenValuesDoNot) {
  check<controllers::Ssa>("ssa", {{"d_min", 1}, {"k", 1}, {"eta", 2}});
  check<controllers::Sss>("sss", {{"d_min", 1}, {"k", 1}});
  check<controllers::Bfm>("bfm barrier", {{"d_min", 1}});
  check<controllers::Bfm>("bfm phi", {{"d_min", 1}, {"k", 1}}, {{"energy", 1}});
  check<controllers::Unified>("unified phi", {{"d_min", 1}, {"k", 1}},
                              {{"slack", 1}});
  check<controllers::Unified>(
      "unified phi eta", {{"d_min", 1}, {"k", 1}, {"eta", 2}}, {{"slack", 0}});
  check<controllers::Unified>("unified h eta", {{"d_min", 1}, {"eta", 1}},
                              {{"energy", 1}, {"slack", 0}});
  check<controllers::Nullspace>("nullspace",
                                {{"d_min", 1}, {"k", 1}, {"eta", 2}});
  check<controllers::Pfm>("pfm", {{"d_min", 1}, {"k", 1}});
  check<controllers::Sma>("sma", {{"d_min", 1}, {"k", 1}});
}

// bis_margin's constants are phi rates: they follow s^2 with eta.
TEST(controllers_length_scale, SsaMarginFollowsTheScale) {
  Rng rng(9);
  for (int trial = 0; trial < 50; ++trial) {
    ControlInputStorage s(4, 2);
    randomise_dynamics(rng, s);
    add_random_pair(rng, s, 0.03, 0.4);
    s.length_scale = kS;
    const ControlResult scaled = run_controller(
        controller_table<controllers::Ssa>(), {{"bis_margin", 1}}, s);
    s.length_scale = 1.0;
    const double eta = 10.0 * kS * kS, half = 0.5 * kS * kS;
    const ControlResult u =
        run_controller(controller_table<controllers::Unified>(),
                       {{"d_min", 2.0 * kS},
                        {"k", 2.0 * kS},
                        {"slack", 0},
                        {"eta", eta + half},
                        {"margin_rate", eta + half}},
                       s);
    ASSERT_EQ(scaled.status, BIS_STATUS_OK) << scaled.message;
    EXPECT_NEAR((scaled.u - u.u).norm(), 0, 1e-12 * (1 + u.u.norm()));
  }
}

// The reported safety index of the baseline follows the scale too.
TEST(controllers_length_scale, NoneReportsTheScaledIndex) {
  check<controllers::None>("none", {{"d_min", 1}, {"k", 1}});
}

}  // namespace
}  // namespace bis::testing
