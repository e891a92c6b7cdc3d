// The attacker policy through its C ABI table: its commands lie in the
// plausibility envelope for any input, its pursuit of a standing point is
// the bang-bang closed form, its aggressiveness 0 is a goal-seeker that
// ignores the robot, and hand-computed commands of its law.
#include "agents/attacker/attacker.hpp"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "bis/plugin.hpp"
#include "robots/robot_instance.hpp"

namespace bis::test {
namespace {

using Eigen::Vector3d;

// One frame's world as the attacker's input sees it.
struct World {
  int dim = 3;
  double dt = 0.05;
  double length_scale = 1;
  Vector3d position = Vector3d::Zero(), velocity = Vector3d::Zero();
  Vector3d goal = Vector3d::Zero(), goal_velocity = Vector3d::Zero();
  bool robot = true;  // whether the host tells the robot (ABI 1.2)
  Vector3d robot_point = Vector3d::Zero();
  Vector3d robot_velocity = Vector3d::Zero();
};

class AttackerPolicy {
 public:
  explicit AttackerPolicy(const ParamList& params = {})
      : table_(*reinterpret_cast<const bis_agent_plugin*>(
            agent_plugin<agents::Attacker>())) {
    const CreateResult created = create_through_abi(table_.info, params);
    EXPECT_EQ(created.status, BIS_STATUS_OK) << created.message;
    instance_ = created.instance;
  }
  ~AttackerPolicy() { table_.info.destroy(instance_); }
  AttackerPolicy(const AttackerPolicy&) = delete;
  AttackerPolicy& operator=(const AttackerPolicy&) = delete;

  Vector3d act(const World& w) {
    Vector3d normals(0.3, -1.2, 0.7);  // unused by the law
    bis_obstacle_pair pair{};
    for (int i = 0; i < 3; ++i) {
      pair.robot_point[i] = w.robot_point[i];
      pair.robot_point_velocity[i] = w.robot_velocity[i];
    }
    pair.distance = (w.robot_point - w.position).norm();
    double state[6] = {0, 0, 0, 0, 0, 0};
    bis_agent_input in{};
    in.struct_size = sizeof(bis_agent_input);
    in.dim = static_cast<uint32_t>(w.dim);
    in.dt = w.dt;
    in.position = w.position.data();
    in.velocity = w.velocity.data();
    in.goal_position = w.goal.data();
    in.goal_velocity = w.goal_velocity.data();
    in.standard_normals = normals.data();
    in.length_scale = w.length_scale;
    if (w.robot) {
      in.robot_state_dim = 6;
      in.robot_state = state;
      in.robot_pair = &pair;
    }
    Vector3d a = Vector3d::Zero();
    std::array<char, 256> text{};
    bis_message message{text.data(), text.size()};
    EXPECT_EQ(table_.act(instance_, &in, a.data(), &message), BIS_STATUS_OK)
        << text.data();
    return a;
  }

 private:
  const bis_agent_plugin& table_;
  void* instance_ = nullptr;
};

ParamList params(double gain, double lead_time, double aggressiveness) {
  return {{"gain", gain},
          {"lead_time", lead_time},
          {"aggressiveness", aggressiveness}};
}

TEST(Attacker, CommandsLieInTheEnvelopeForRandomInputs) {
  std::mt19937_64 rng(20261219);
  std::uniform_real_distribution<double> u(-1, 1);
  auto vec = [&](double scale) {
    return Vector3d(scale * u(rng), scale * u(rng), scale * u(rng));
  };
  for (int trial = 0; trial < 200; ++trial) {
    AttackerPolicy policy(params(std::exp(4 * u(rng) + 1),  // ~0.05 .. 150
                                 2.5 + 2.5 * u(rng), 0.5 + 0.5 * u(rng)));
    for (int k = 0; k < 50; ++k) {
      World w;
      w.dim = u(rng) < 0 ? 2 : 3;
      w.dt = 0.105 + 0.095 * u(rng);
      w.length_scale = std::exp(1.5 * u(rng));  // ~0.22 .. 4.5
      const double big_v = 2 * w.length_scale, big_a = 4 * w.length_scale;
      w.position = vec(20);
      // A third of the velocities start beyond the speed bound.
      w.velocity = vec(k % 3 == 0 ? 3 * big_v : big_v);
      w.goal = vec(20);
      w.goal_velocity = vec(5);
      w.robot = u(rng) > -0.8;
      w.robot_point = vec(20);
      w.robot_velocity = vec(10);
      const Vector3d a = policy.act(w);
      for (int i = 0; i < 3; ++i) {
        SCOPED_TRACE("trial " + std::to_string(trial) + "." +
                     std::to_string(k) + " axis " + std::to_string(i));
        ASSERT_TRUE(std::isfinite(a[i]));
        if (i >= w.dim) {
          EXPECT_EQ(a[i], 0.0);
          continue;
        }
        EXPECT_LE(std::abs(a[i]), big_a * (1 + 1e-12));
        const double next = w.velocity[i] + a[i] * w.dt;
        if (std::abs(w.velocity[i]) <= big_v) {
          EXPECT_LE(std::abs(next), big_v * (1 + 1e-12));
        } else {
          // Outside already: it brakes toward the bound, never away.
          EXPECT_LT(std::abs(next), std::abs(w.velocity[i]));
          EXPECT_TRUE(std::abs(next) <= big_v * (1 + 1e-12) ||
                      std::abs(a[i]) >= big_a * (1 - 1e-12));
        }
      }
    }
  }
}

// Pursuit of a point standing D away along x, from rest, with gain 1/dt:
// A until V, then V, i.e. x(t) = A t^2 / 2 for t <= V / A and V^2 / (2 A)
// + V (t - V / A) after. The test integrates the ball exactly (p += v dt +
// a dt^2 / 2) and compares every frame before arrival with that formula,
// then the frame of arrival with the closed form's t* rounded up to a
// frame.
TEST(Attacker, PursuitOfAStandingPointIsTheBangBangClosedForm) {
  for (const double s : {1.0, 0.1}) {
    SCOPED_TRACE("length_scale " + std::to_string(s));
    const double dt = 0.05, big_a = 4 * s, big_v = 2 * s;
    const double d = 7.33 * s;  // not a frame's distance: t* is unambiguous
    AttackerPolicy policy(params(1 / dt, 0.5, 1));
    World w;
    w.dt = dt;
    w.length_scale = s;
    w.goal = Vector3d(-10 * s, 3 * s, 0);  // elsewhere: pursuit only
    w.robot_point = Vector3d(d, 0, 0);
    auto closed_form = [&](double t) {
      const double t_v = big_v / big_a;
      return t <= t_v ? big_a * t * t / 2
                      : big_v * big_v / (2 * big_a) + big_v * (t - t_v);
    };
    const double t_star =
        (d - big_v * big_v / (2 * big_a)) / big_v + big_v / big_a;
    ASSERT_GT(t_star, big_v / big_a);  // arrives cruising
    const int arrival = static_cast<int>(std::ceil(t_star / dt));
    int n = 0;
    while (w.position.x() < d) {
      ASSERT_LT(n, 1000);
      EXPECT_NEAR(w.position.x(), closed_form(n * dt), 1e-9 * s)
          << "frame " << n;
      EXPECT_EQ(w.position.y(), 0.0);
      EXPECT_EQ(w.position.z(), 0.0);
      const Vector3d a = policy.act(w);
      w.position += w.velocity * dt + a * dt * dt / 2;
      w.velocity += a * dt;
      ++n;
    }
    EXPECT_EQ(n, arrival) << "t* = " << t_star << " s";
    EXPECT_NEAR(w.velocity.x(), big_v, 1e-12);
  }
}

// With aggressiveness 0 the robot does not matter, with or without an
// ABI 1.2 host, and the command is the goal law's: far from the goal full
// speed toward it, near it the braking speed sqrt(A |e|).
TEST(Attacker, AggressivenessZeroIsAGoalSeeker) {
  AttackerPolicy seeker(params(2, 0.5, 0));
  World w;
  w.goal = Vector3d(0.25, 0, 0);
  w.velocity = Vector3d(0, 0.5, 0);
  // v_g = sqrt(4 * 0.25) (1, 0, 0) = (1, 0, 0); a = 2 (v_g - v).
  const Vector3d expected(2, -1, 0);
  for (int k = 0; k < 3; ++k) {
    w.robot = k != 2;
    w.robot_point = Vector3d(k, -3.0 * k, 1);
    w.robot_velocity = Vector3d(0, k, 0);
    EXPECT_LE((seeker.act(w) - expected).cwiseAbs().maxCoeff(), 1e-15)
        << "robot case " << k;
  }
  // Far: V dir(e) with the goal's velocity added, (2, 1, 0) + (0, 0.5, 0);
  // a = 2 ((2, 1.5, 0) - (0, 0.5, 0)) = (4, 2, 0).
  w.goal = Vector3d(10, 5, 0);
  w.goal_velocity = Vector3d(0, 0.5, 0);
  EXPECT_LE((seeker.act(w) - Vector3d(4, 2, 0)).cwiseAbs().maxCoeff(), 1e-15);
  // An older host tells no robot: a goal-seeker whatever the
  // aggressiveness.
  AttackerPolicy pursuer(params(2, 0.5, 1));
  w.robot = false;
  EXPECT_LE((pursuer.act(w) - Vector3d(4, 2, 0)).cwiseAbs().maxCoeff(), 1e-15);
}

// The lead: the point is aimed at where it will be lead_time ahead, and the
// blend mixes the desired velocities.
TEST(Attacker, LeadTimeAndBlendAsTheLawSays) {
  World w;
  w.robot_point = Vector3d(5, 0, 0);
  w.robot_velocity = Vector3d(0, 4, 0);
  w.goal = Vector3d(-10, 0, 0);
  // q = (5, 4, 0): v_p = 2 (1, 0.8, 0); gain 1 from rest.
  AttackerPolicy pursuer(params(1, 1, 1));
  EXPECT_LE((pursuer.act(w) - Vector3d(2, 1.6, 0)).cwiseAbs().maxCoeff(),
            1e-15);
  // lead_time 0: q = (5, 0, 0).
  AttackerPolicy no_lead(params(1, 0, 1));
  EXPECT_LE((no_lead.act(w) - Vector3d(2, 0, 0)).cwiseAbs().maxCoeff(), 1e-15);
  // Half: 0.5 (2, 1.6, 0) + 0.5 (-2, 0, 0) (the goal 10 m behind).
  AttackerPolicy half(params(1, 1, 0.5));
  EXPECT_LE((half.act(w) - Vector3d(0, 0.8, 0)).cwiseAbs().maxCoeff(), 1e-15);
  // Planar: z of the point is ignored.
  w.dim = 2;
  w.robot_point = Vector3d(5, 0, 9);
  EXPECT_LE((no_lead.act(w) - Vector3d(2, 0, 0)).cwiseAbs().maxCoeff(), 1e-15);
}

}  // namespace
}  // namespace bis::test
