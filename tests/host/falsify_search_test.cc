// bis falsify's search, checked against independent truths: decoded human
// motions lie in the plausibility envelope (speeds and accelerations
// recomputed from the rows), the batched CMA-ES is pagmo's CMA-ES run
// point by point, and on a robot without control authority the search finds
// the closest approach a bang-bang human reaches, in closed form.
#include <gtest/gtest.h>

#include <cmath>
#include <pagmo/algorithm.hpp>
#include <pagmo/algorithms/cmaes.hpp>
#include <pagmo/population.hpp>
#include <pagmo/problem.hpp>
#include <random>

#include "analysis/worst_case.h"
#include "falsify/cmaes_batches.h"
#include "falsify/human_motion.h"
#include "falsify/search.h"
#include "io/proto_io.h"
#include "loader/params.h"
#include "loader/plugin_registry.h"
#include "run/run_plan.h"
#include "scenario/scenario_set.h"

namespace bis::host {
namespace {

using bis::v1::Scenario;

Scenario smoke(int i) {
  Scenario s;
  read_proto(std::string(BIS_SOURCE_DIR) + "/scenarios/smoke/scenario_00" +
                 std::to_string(i) + ".txtpb",
             &s);
  return s;
}

Eigen::Vector3d vec(const bis::v1::Vec3& v) { return {v.x(), v.y(), v.z()}; }

// The envelope, recomputed from rows alone: |v_i| <= V, the frame's
// acceleration (v_{t+1} - v_t) / dt within A and equal to the row's, and
// positions that follow from it exactly.
void expect_in_envelope(const std::vector<bis::v1::PointState>& rows, double dt,
                        const HumanEnvelope& e, int axes) {
  for (size_t t = 0; t < rows.size(); ++t) {
    const Eigen::Vector3d v = vec(rows[t].velocity());
    for (int i = 0; i < axes; ++i)
      ASSERT_LE(std::abs(v[i]), e.max_speed * (1 + 1e-12)) << "frame " << t;
    if (t + 1 == rows.size()) break;
    const Eigen::Vector3d a = (vec(rows[t + 1].velocity()) - v) / dt;
    const Eigen::Vector3d p1 = vec(rows[t].position()) + v * dt +
                               0.5 * vec(rows[t].acceleration()) * dt * dt;
    for (int i = 0; i < axes; ++i) {
      ASSERT_LE(std::abs(a[i]), e.max_acceleration * (1 + 1e-9))
          << "frame " << t;
      ASSERT_NEAR(a[i],
                  rows[t].acceleration().x() * (i == 0) +
                      rows[t].acceleration().y() * (i == 1) +
                      rows[t].acceleration().z() * (i == 2),
                  1e-9);
      ASSERT_NEAR(p1[i], vec(rows[t + 1].position())[i], 1e-9);
    }
  }
}

TEST(HumanMotion, EveryDecodedMotionLiesInTheEnvelope) {
  const Scenario s = smoke(1);
  const int human = first_human(s);
  for (int axes : {2, 3}) {
    const HumanMotionSpace space(s, human, axes, 8, 2.0);
    std::mt19937_64 rng(7);
    // Beyond the box too: decode clamps.
    std::uniform_real_distribution<double> u(-3.0, 3.0);
    for (int k = 0; k < 50; ++k) {
      std::vector<double> x(space.dimension());
      for (auto& v : x) v = u(rng);
      const DecodedMotion m = space.decode(x);
      ASSERT_EQ(m.rows.size(), s.frame_count());
      expect_in_envelope(m.rows, s.frame_period(), space.envelope(), axes);
    }
  }
}

TEST(HumanMotion, TheEnvelopeScalesWithTheWorld) {
  Scenario s = smoke(0);
  s.set_length_scale(0.1);
  const HumanEnvelope e = envelope_for(s);
  EXPECT_DOUBLE_EQ(e.max_speed, 0.2);
  EXPECT_DOUBLE_EQ(e.max_acceleration, 0.4);
}

TEST(HumanMotion, ZeroTracksTheRecording) {
  // A recording made by the envelope's own integration (a slow, curving
  // walk) is tracked at x = 0 to within a centimetre.
  Scenario s = smoke(0);
  auto* h = s.mutable_agents(first_human(s));
  const double dt = s.frame_period();
  Eigen::Vector3d p(1, 2, 0), v(0.5, -0.3, 0);
  for (int t = 0; t < h->recorded_size(); ++t) {
    const Eigen::Vector3d a(0.3 * std::sin(0.05 * t), 0.3 * std::cos(0.03 * t),
                            0);
    auto* r = h->mutable_recorded(t);
    r->mutable_position()->set_x(p.x());
    r->mutable_position()->set_y(p.y());
    r->mutable_position()->set_z(0);
    r->mutable_velocity()->set_x(v.x());
    r->mutable_velocity()->set_y(v.y());
    r->mutable_velocity()->set_z(0);
    p += v * dt + 0.5 * a * dt * dt;
    v += a * dt;
  }
  const HumanMotionSpace space(s, first_human(s), 2, 6, 2.0);
  const DecodedMotion m = space.decode(std::vector<double>(12, 0.0));
  EXPECT_LT(m.max_deviation, 0.01);
  // And a non-zero offset moves the human away from it.
  EXPECT_GT(space.decode(std::vector<double>(12, 0.2)).max_deviation, 0.5);
}

// The sphere function, and pagmo's CMA-ES on it point by point.
double sphere(const std::vector<double>& x) {
  double f = 0;
  for (size_t i = 0; i < x.size(); ++i)
    f += (x[i] - 0.3) * (x[i] - 0.3) * (i + 1);
  return f;
}
struct Sphere {
  unsigned dim = 6;
  pagmo::vector_double fitness(const pagmo::vector_double& x) const {
    return {sphere(x)};
  }
  std::pair<pagmo::vector_double, pagmo::vector_double> get_bounds() const {
    return {pagmo::vector_double(dim, -1.0), pagmo::vector_double(dim, 1.0)};
  }
};

TEST(CmaesBatches, IsPagmosCmaesRunPointByPoint) {
  const unsigned dim = 6, lambda = 10;
  const uint64_t seed = 12345;
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<std::vector<double>> initial(lambda, std::vector<double>(dim));
  std::vector<double> f;
  for (auto& x : initial) {
    for (auto& v : x) v = u(rng);
    f.push_back(sphere(x));
  }
  CmaesBatches batches(dim, initial, f, 0.25, seed);
  const auto s = static_cast<unsigned>(seed ^ (seed >> 32));
  pagmo::algorithm algo(
      pagmo::cmaes(1, -1, -1, -1, -1, 0.25, 0.0, 0.0, true, false, s));
  pagmo::population pop(pagmo::problem(Sphere{dim}), 0u, s);
  for (size_t i = 0; i < initial.size(); ++i) pop.push_back(initial[i], {f[i]});
  double best = 1e9;
  for (int g = 0; g < 40; ++g) {
    const auto xs = batches.ask();
    ASSERT_EQ(xs.size(), lambda);
    std::vector<double> fx;
    for (const auto& x : xs) fx.push_back(sphere(x));
    batches.tell(fx);
    pop = algo.evolve(pop);
    // The same points, bit for bit: pagmo stores each generation's points
    // in the population in the order it drew them.
    for (unsigned i = 0; i < lambda; ++i) ASSERT_EQ(pop.get_x()[i], xs[i]);
    for (double v : fx) best = std::min(best, v);
  }
  // And it optimises: the sphere's minimum is 0.
  EXPECT_LT(best, 1e-3);
}

class FalsifyWorld : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    registry_ = new PluginRegistry;
    registry_->load_directory(std::string(BIS_BUILD_DIR) + "/lib/bis/plugins");
  }
  static void TearDownTestSuite() {
    delete registry_;
    registry_ = nullptr;
  }
  static RunPlan plan_for(
      const std::string& robot, const std::string& ctrl,
      std::vector<std::pair<std::string, std::string>> robot_params) {
    RunPlan plan;
    set_options(&plan, bis::v1::Options());
    ConfigSpec c;
    c.robot = &registry_->get(robot, BIS_KIND_ROBOT);
    c.controller = &registry_->get(ctrl, BIS_KIND_CONTROLLER);
    c.robot_params = resolve_params(*c.robot, robot_params, "test");
    c.controller_params = resolve_params(*c.controller, {}, "test");
    plan.configs.push_back(c);
    return plan;
  }
  static PluginRegistry* registry_;
};
PluginRegistry* FalsifyWorld::registry_ = nullptr;

TEST_F(FalsifyWorld, FindsTheClosedFormApproachToARobotThatCannotMove) {
  // ball3d at (-5, -5, 0) with 1e-6 m/s^2 of authority, exact sensing and
  // control: it stays put (it moves at most 1e-6 * 10^2 / 2 m). The human
  // stands 25 m away on the x axis. The closest approach a human within
  // the envelope reaches over the scored frames is bang-bang: 4 m/s^2 until
  // 2 m/s (0.5 s, 0.5 m), then 2 m/s.
  Scenario s = smoke(0);
  s.mutable_noise()->set_measurement_sigma(0);
  s.mutable_noise()->set_control_sigma(0);
  auto* h = s.mutable_agents(first_human(s));
  for (auto& r : *h->mutable_recorded()) {
    r.mutable_position()->set_x(20);
    r.mutable_position()->set_y(-5);
    r.mutable_position()->set_z(0);
    r.clear_velocity();
    r.clear_acceleration();
  }
  RunPlan plan = plan_for("ball3d", "none", {{"max_acceleration", "1e-6"}});
  const LoadedScenario base{"known_answer", s};
  FalsifySettings settings;
  settings.budget = 1200;
  settings.population = 16;
  settings.control_points = 4;
  settings.workspace_margin = 30;
  ExecuteOptions exec;
  exec.jobs = 2;
  const bis::v1::Search found = falsify_one(
      plan, 0, base, settings, exec,
      [](const Scenario&) { return std::string(); }, [](size_t) {});
  // The approach at the episode's last scored frame: frame t is scored on
  // the pair of frame t-1, so the human moves for (frames - 2) frames.
  const double dt = s.frame_period();
  const double tau = (s.frame_count() - 2) * dt;
  const double reach = 2.0 * (tau - 2.0 / (2 * 4.0));
  const double closed_form = 25.0 - reach;
  // First: the bang-bang candidate itself scores the closed form.
  const HumanMotionSpace space(s, first_human(s), 3, 4, 30);
  std::vector<double> bang(12, 0.0);
  for (int k = 0; k < 4; ++k) bang[k] = -1.0;  // towards the robot (-x)
  RunPlan one = plan;
  one.scenarios = {{"bang", candidate_scenario(s, first_human(s),
                                               space.decode(bang).rows, "b")}};
  const bis::v1::Episode e = run_episode(episode_request(one, 0));
  ASSERT_EQ(e.status(), bis::v1::Episode::OK) << e.reason();
  EXPECT_NEAR(e.metrics().nearest_distance(), closed_form, 1e-4);
  // Then the search gets there, and no candidate gets closer.
  EXPECT_FALSE(found.found());
  EXPECT_GE(found.best_metrics().nearest_distance(), closed_form - 1e-4);
  EXPECT_LE(found.best_metrics().nearest_distance(), closed_form + 0.05);
}

// The acceptance's "better than chance": SSA at its defaults on ball3d
// (about 0.03 collisions per episode on the recorded humans), CMA-ES and
// uniform random sampling of the same space at the same budget, paired by
// seed. CMA-ES must get closer (a smaller least distance) on average, the
// 95% interval of the paired difference below zero, and collide at least as
// often.
TEST_F(FalsifyWorld, CmaesBeatsRandomSamplingOfTheSameSpace) {
  RunPlan plan = plan_for("ball3d", "ssa", {});
  const LoadedScenario base{"smoke_002", smoke(2)};
  ExecuteOptions exec;
  exec.jobs = 2;
  const int seeds = 8;
  std::vector<double> diff;
  int found_cmaes = 0, found_random = 0;
  for (int k = 0; k < seeds; ++k) {
    FalsifySettings settings;
    settings.seed = 100 + k;
    settings.budget = 480;
    double best[2];
    for (int o = 0; o < 2; ++o) {
      settings.optimizer = o == 0 ? "cmaes" : "random";
      const auto r = falsify_one(
          plan, 0, base, settings, exec,
          [](const Scenario&) { return std::string(); }, [](size_t) {});
      // The closest approach: the objective itself is dominated by the
      // depth of a contact once there is one.
      best[o] = r.best_metrics().nearest_distance();
      (o == 0 ? found_cmaes : found_random) += r.found();
    }
    diff.push_back(best[0] - best[1]);
  }
  double mean = 0, var = 0;
  for (double d : diff) mean += d / seeds;
  for (double d : diff) var += (d - mean) * (d - mean) / (seeds - 1);
  // Student's t, 7 degrees of freedom, 97.5%.
  const double upper = mean + 2.365 * std::sqrt(var / seeds);
  EXPECT_LT(upper, 0.0) << "mean paired difference " << mean;
  std::printf(
      "cmaes - random least distance: %.3f (95%% CI upper %.3f); "
      "collisions found: cmaes %d, random %d of %d\n",
      mean, upper, found_cmaes, found_random, seeds);
  EXPECT_GE(found_cmaes, found_random);
}

}  // namespace
}  // namespace bis::host

namespace bis::host {
namespace {

TEST(WorstCase, WilsonIntervalsMatchTheirClosedForms) {
  // Published values of the 95% Wilson score interval.
  const Proportion none = wilson_interval(0, 10);
  EXPECT_NEAR(none.low, 0.0, 1e-12);
  EXPECT_NEAR(none.high, 0.2775, 5e-5);
  const Proportion half = wilson_interval(5, 10);
  EXPECT_NEAR(half.low, 0.2366, 5e-5);
  EXPECT_NEAR(half.high, 0.7634, 5e-5);
  const Proportion all = wilson_interval(20, 20);
  EXPECT_NEAR(all.low, 0.8389, 5e-5);
  EXPECT_NEAR(all.high, 1.0, 1e-12);
}

TEST(WorstCase, RowsCountSearchesPerModelAndMethod) {
  bis::v1::FalsificationResult r;
  auto add = [&](const std::string& robot, const std::string& method,
                 bool found, double margin, double nearest) {
    auto* s = r.add_searches();
    s->mutable_configuration()->set_robot(robot);
    s->mutable_configuration()->set_controller_label(method);
    s->mutable_configuration()->set_id(robot + "/" + method);
    s->set_found(found);
    s->set_robustness_margin(margin);
    s->set_evaluations_to_first_collision(found ? 10 : 0);
    s->mutable_best_metrics()->set_nearest_distance(nearest);
  };
  add("ball3d", "ssa", true, 3.0, 0.5);
  add("ball3d", "ssa", false, 0, 1.5);
  add("ball3d", "ssa", true, 1.0, 0.7);
  add("ball3d", "pfm", false, 0, 2.0);
  const auto rows = worst_case_rows(r);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].method, "ssa");
  EXPECT_EQ(rows[0].searches, 3);
  EXPECT_EQ(rows[0].found, 2);
  EXPECT_DOUBLE_EQ(rows[0].margin_median, 2.0);
  EXPECT_GE(rows[0].margin_low, 1.0);
  EXPECT_LE(rows[0].margin_high, 3.0);
  EXPECT_DOUBLE_EQ(rows[0].nearest, 0.5);
  EXPECT_DOUBLE_EQ(rows[1].p_found.value, 0.0);
  EXPECT_TRUE(std::isnan(rows[1].margin_median));
  EXPECT_NE(worst_case_markdown(r, rows).find("| ball3d | pfm | 1 | 0 | 0.00"),
            std::string::npos);
}

}  // namespace
}  // namespace bis::host
