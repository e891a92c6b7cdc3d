// create() through the C ABI refuses bad parameters with a status and a
// message that names the problem, and never lets an exception escape.
#include <gtest/gtest.h>

#include <functional>
#include <ostream>
#include <string>

#include "agents/heuristic_human/heuristic_human.hpp"
#include "robots/model_cases.hpp"
#include "robots/robot_instance.hpp"

namespace bis::test {
namespace {

struct BadParamsCase {
  std::string label;
  const bis_plugin_info* info;
  ParamList params;
  std::string message;  // expected substring
};
void PrintTo(const BadParamsCase& c, std::ostream* os) { *os << c.label; }

class CreateRejects : public ::testing::TestWithParam<BadParamsCase> {};

TEST_P(CreateRejects, WithInvalidArgumentAndClearMessage) {
  const BadParamsCase& c = GetParam();
  const CreateResult result = create_through_abi(*c.info, c.params);
  EXPECT_EQ(result.status, BIS_STATUS_INVALID_ARGUMENT);
  EXPECT_NE(result.message.find(c.message), std::string::npos)
      << result.message;
  if (result.instance != nullptr && result.status == BIS_STATUS_OK) {
    c.info->destroy(result.instance);
  }
}

INSTANTIATE_TEST_SUITE_P(
    robots, CreateRejects,
    ::testing::Values(
        // Unknown names: the wrapper's Params refuses them.
        BadParamsCase{"ball2d_unknown",
                      plugin_named("ball2d"),
                      {{"initial_pz", 1.0}},
                      "unknown parameter 'initial_pz'"},
        BadParamsCase{"scara_unknown",
                      plugin_named("scara"),
                      {{"link3_length", 1.0}},
                      "unknown parameter 'link3_length'"},
        BadParamsCase{"human_unknown",
                      agent_plugin<agents::HeuristicHuman>(),
                      {{"max_speed", 1.0}},
                      "unknown parameter 'max_speed'"},
        // Out of the declared range: the models check it themselves too.
        BadParamsCase{"arm4dof_negative_link",
                      plugin_named("arm4dof"),
                      {{"link2_length", -1.0}},
                      "parameter 'link2_length' = -1 is outside its range"},
        BadParamsCase{"unicycle_speed_range",
                      plugin_named("unicycle"),
                      {{"max_speed", 0.0}},
                      "parameter 'max_speed' = 0 is outside its range"},
        // Inconsistent values.
        BadParamsCase{"arm4dof_limits_crossed",
                      plugin_named("arm4dof"),
                      {{"yaw_min", 1.0}, {"yaw_max", 0.5}},
                      "yaw_min exceeds yaw_max"},
        BadParamsCase{"arm4dof_initial_outside_limits",
                      plugin_named("arm4dof"),
                      {{"initial_theta2", 0.5}},
                      "initial_theta2 is outside its joint limits"},
        BadParamsCase{"ball3d_initial_too_fast",
                      plugin_named("ball3d"),
                      {{"initial_vz", 3.0}},
                      "initial velocity exceeds max_speed"},
        BadParamsCase{"human_bands_crossed",
                      agent_plugin<agents::HeuristicHuman>(),
                      {{"near_distance", 3.0}},
                      "near_distance exceeds far_distance"}),
    [](const auto& info) { return info.param.label; });

struct CreateAcceptsCase {
  std::string label;
  std::function<void()> check;
};
void PrintTo(const CreateAcceptsCase& c, std::ostream* os) { *os << c.label; }

class CreateAccepts : public ::testing::TestWithParam<CreateAcceptsCase> {};

TEST_P(CreateAccepts, Hold) { GetParam().check(); }

INSTANTIATE_TEST_SUITE_P(
    robots, CreateAccepts,
    ::testing::Values(
        CreateAcceptsCase{"DefaultsAndGivenValues",
                          [] {
                            for (const ModelCase& c : all_model_cases()) {
                              const CreateResult result =
                                  create_through_abi(*c.info, c.params);
                              EXPECT_EQ(result.status, BIS_STATUS_OK)
                                  << c.label << ": " << result.message;
                              if (result.status == BIS_STATUS_OK)
                                c.info->destroy(result.instance);
                            }
                          }},
        CreateAcceptsCase{"GivenValuesTakeEffect",
                          [] {
                            RobotInstance robot(plugin_named("scara"),
                                                {{"base_x", 1.0},
                                                 {"base_y", 2.0},
                                                 {"link1_length", 3.0},
                                                 {"link2_length", 2.0},
                                                 {"initial_theta1", 0.0}});
                            EXPECT_EQ(
                                robot.end_effector(robot.initial_state()).first,
                                Eigen::Vector3d(6, 2, 0));
                          }}),
    [](const auto& info) { return info.param.label; });

}  // namespace
}  // namespace bis::test
