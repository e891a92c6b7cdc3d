// The heuristic human policy through its C ABI table, one case per regime.
#include "agents/heuristic_human/heuristic_human.hpp"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <array>
#include <ostream>
#include <string>

#include "bis/plugin.hpp"
#include "robots/robot_instance.hpp"

namespace bis::test {
namespace {

struct HumanCase {
  std::string label;
  int dim;
  Eigen::Vector3d position, velocity, goal_position, goal_velocity, normals;
  Eigen::Vector3d expected;
};
void PrintTo(const HumanCase& c, std::ostream* os) { *os << c.label; }

class HeuristicHuman : public ::testing::TestWithParam<HumanCase> {
 protected:
  HeuristicHuman()
      : table_(*reinterpret_cast<const bis_agent_plugin*>(
            agent_plugin<agents::HeuristicHuman>())) {
    const CreateResult created = create_through_abi(table_.info, {});
    EXPECT_EQ(created.status, BIS_STATUS_OK) << created.message;
    instance_ = created.instance;
  }
  ~HeuristicHuman() override { table_.info.destroy(instance_); }

  Eigen::Vector3d act(const HumanCase& c) {
    bis_agent_input in{sizeof(bis_agent_input),
                       static_cast<uint32_t>(c.dim),
                       0.05,
                       c.position.data(),
                       c.velocity.data(),
                       c.goal_position.data(),
                       c.goal_velocity.data(),
                       c.normals.data()};
    Eigen::Vector3d a = Eigen::Vector3d::Zero();
    std::array<char, 256> text{};
    bis_message message{text.data(), text.size()};
    EXPECT_EQ(table_.act(instance_, &in, a.data(), &message), BIS_STATUS_OK)
        << text.data();
    return a;
  }

  const bis_agent_plugin& table_;
  void* instance_ = nullptr;
};

TEST_P(HeuristicHuman, MatchesHandComputedAcceleration) {
  const HumanCase& c = GetParam();
  EXPECT_LE((act(c) - c.expected).cwiseAbs().maxCoeff(), 1e-14)
      << act(c).transpose();
}

const Eigen::Vector3d kZero = Eigen::Vector3d::Zero();

INSTANTIATE_TEST_SUITE_P(
    robots, HeuristicHuman,
    ::testing::Values(
        // |dp| = |(3, -6, 2)| = 7 > 2: 4 dp / 6, no noise.
        HumanCase{"far",
                  3,
                  kZero,
                  {1, 1, 1},
                  {3, -6, 2},
                  kZero,
                  {1, 1, 1},
                  {2, -4, 4.0 / 3}},
        // |dp| = 1.5: direction (1, 0, 0); velocity error (0, -1, 0) - (1,
        // 0.5, 0) = (-1, -1.5, 0) -> (-2/3, -1, 0); 4 (0.7 d + 0.3 e) + 0.05 n.
        HumanCase{"middle",
                  3,
                  kZero,
                  {1, 0.5, 0},
                  {1.5, 0, 0},
                  {0, -1, 0},
                  {1, -2, 0.5},
                  {4 * (0.7 - 0.3 * 2.0 / 3) + 0.05, 4 * (-0.3) - 0.1, 0.025}},
        // |dp| = 0.5: direction (0, 1); velocity error (-0.4, 0.2) -> (-1,
        // 0.5); 4 (0.6 d + 0.4 e) + 0.05 n, in 2D.
        HumanCase{"near",
                  2,
                  kZero,
                  {0.4, -0.2, 0},
                  {0, 0.5, 0},
                  kZero,
                  {-1, 2, 0},
                  {4 * (-0.4) - 0.05, 4 * (0.6 + 0.2) + 0.1, 0}},
        // At the goal with matching velocity both terms vanish: noise only.
        HumanCase{"at_goal",
                  3,
                  {1, 2, 3},
                  {0.5, 0, 0},
                  {1, 2, 3},
                  {0.5, 0, 0},
                  {1, -1, 2},
                  {0.05, -0.05, 0.1}},
        // Components are clipped to the acceleration bound 4.
        HumanCase{"clipped",
                  2,
                  kZero,
                  {-2, 0, 0},
                  {1.5, 0, 0},
                  kZero,
                  {20, 0, 0},
                  {4, 0, 0}}),
    [](const auto& info) { return info.param.label; });

}  // namespace
}  // namespace bis::test
