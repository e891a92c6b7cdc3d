// Hand-computed values of every bundled robot model, through its C ABI
// table: initial states and default geometry, limits, reference controllers,
// state projections and point-Jacobian spot values.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <functional>
#include <numbers>
#include <ostream>
#include <string>
#include <vector>

#include "robots/model_cases.hpp"
#include "robots/robot_instance.hpp"

namespace bis::test {
namespace {

constexpr double kPi = std::numbers::pi;

Eigen::VectorXd vec(std::initializer_list<double> values) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(values.size()));
  Eigen::Index i = 0;
  for (double value : values) v[i++] = value;
  return v;
}

::testing::AssertionResult near(const Eigen::MatrixXd& actual,
                                const Eigen::MatrixXd& expected,
                                double tolerance) {
  if (actual.rows() == expected.rows() && actual.cols() == expected.cols() &&
      (actual - expected).cwiseAbs().maxCoeff() <= tolerance) {
    return ::testing::AssertionSuccess();
  }
  return ::testing::AssertionFailure()
         << "\n  actual:   " << actual.transpose()
         << "\n  expected: " << expected.transpose();
}

template <class Case>
std::string label_of(const ::testing::TestParamInfo<Case>& info) {
  return info.param.label;
}

// ------------------------------------------------ initial state, geometry

struct GeometryCase {
  std::string label;
  std::string model;
  ParamList params;
  Eigen::VectorXd initial_state;
  int workspace_dim;
  int shape;
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> poses;
};
void PrintTo(const GeometryCase& c, std::ostream* os) { *os << c.label; }

class InitialGeometry : public ::testing::TestWithParam<GeometryCase> {};

TEST_P(InitialGeometry, MatchesReference) {
  const GeometryCase& c = GetParam();
  RobotInstance robot(plugin_named(c.model), c.params);
  const Eigen::VectorXd x0 = robot.initial_state();
  EXPECT_TRUE(near(x0, c.initial_state, 1e-15));
  EXPECT_EQ(static_cast<int>(robot.description().workspace_dim),
            c.workspace_dim);
  const std::vector<bis_body> bodies = robot.bodies();
  ASSERT_EQ(bodies.size(), c.poses.size());
  for (const bis_body& body : bodies) {
    EXPECT_EQ(body.shape, c.shape);
    EXPECT_EQ(body.radius, 0.0);
  }
  const std::vector<bis_segment> poses = robot.body_poses(x0);
  for (size_t k = 0; k < poses.size(); ++k) {
    EXPECT_TRUE(near(point_of(poses[k].a), c.poses[k].first, 1e-12))
        << "body " << k;
    EXPECT_TRUE(near(point_of(poses[k].b), c.poses[k].second, 1e-12))
        << "body " << k;
  }
  EXPECT_TRUE(near(robot.end_effector(x0).first, c.poses.back().second, 1e-12));
  EXPECT_TRUE(near(robot.end_effector(x0).second, Eigen::Vector3d::Zero(), 0));
}

const Eigen::Vector3d kBall2dStart(-5, -5, 0);

INSTANTIATE_TEST_SUITE_P(
    robots, InitialGeometry,
    ::testing::Values(
        GeometryCase{"ball2d",
                     "ball2d",
                     {},
                     vec({-5, -5, 0, 0}),
                     2,
                     BIS_SHAPE_SPHERE,
                     {{kBall2dStart, kBall2dStart}}},
        GeometryCase{"ball3d",
                     "ball3d",
                     {},
                     vec({-5, -5, 0, 0, 0, 0}),
                     3,
                     BIS_SHAPE_SPHERE,
                     {{kBall2dStart, kBall2dStart}}},
        GeometryCase{"unicycle",
                     "unicycle",
                     {},
                     vec({-5, -5, 0, 0}),
                     2,
                     BIS_SHAPE_SPHERE,
                     {{kBall2dStart, kBall2dStart}}},
        // Links of 4.5 from (-4, -4) along +x: elbow (0.5, -4), tip (5, -4).
        GeometryCase{"scara",
                     "scara",
                     {},
                     vec({0, 0, 0, 0}),
                     2,
                     BIS_SHAPE_CAPSULE,
                     {{{-4, -4, 0}, {0.5, -4, 0}}, {{0.5, -4, 0}, {5, -4, 0}}}},
        // Elbow up: link 1 along +y to (-4, 0.5), link 2 along +x.
        GeometryCase{
            "scara_elbow_up",
            "scara",
            {{"initial_theta1", kPi / 2}, {"initial_theta2", -kPi / 2}},
            vec({kPi / 2, -kPi / 2, 0, 0}),
            2,
            BIS_SHAPE_CAPSULE,
            {{{-4, -4, 0}, {-4, 0.5, 0}}, {{-4, 0.5, 0}, {0.5, 0.5, 0}}}},
        // Link 1 straight up, link 2 horizontal along +x, link 3 down.
        GeometryCase{"arm4dof",
                     "arm4dof",
                     {},
                     vec({0, kPi / 2, -kPi / 2, -kPi / 2, 0, 0, 0, 0}),
                     3,
                     BIS_SHAPE_CAPSULE,
                     {{{-4, -4, 0}, {-4, -4, 4.5}},
                      {{-4, -4, 4.5}, {0.5, -4, 4.5}},
                      {{0.5, -4, 4.5}, {0.5, -4, 2.5}}}},
        // Yawed by pi/2: link 2 now points along +y.
        GeometryCase{"arm4dof_yawed",
                     "arm4dof",
                     {{"initial_yaw", kPi / 2}},
                     vec({kPi / 2, kPi / 2, -kPi / 2, -kPi / 2, 0, 0, 0, 0}),
                     3,
                     BIS_SHAPE_CAPSULE,
                     {{{-4, -4, 0}, {-4, -4, 4.5}},
                      {{-4, -4, 4.5}, {-4, 0.5, 4.5}},
                      {{-4, 0.5, 4.5}, {-4, 0.5, 2.5}}}}),
    label_of<GeometryCase>);

// ------------------------------------------------------------------ limits

struct LimitsCase {
  std::string label;
  std::string model;
  Limits expected;
};
void PrintTo(const LimitsCase& c, std::ostream* os) { *os << c.label; }

class BoxLimits : public ::testing::TestWithParam<LimitsCase> {};

TEST_P(BoxLimits, MatchReference) {
  const LimitsCase& c = GetParam();
  RobotInstance robot(plugin_named(c.model), {});
  const Limits l = robot.limits();
  EXPECT_EQ(l.x_min, c.expected.x_min);
  EXPECT_EQ(l.x_max, c.expected.x_max);
  EXPECT_EQ(l.u_min, c.expected.u_min);
  EXPECT_EQ(l.u_max, c.expected.u_max);
}

constexpr double kInf = std::numeric_limits<double>::infinity();

INSTANTIATE_TEST_SUITE_P(
    robots, BoxLimits,
    ::testing::Values(
        LimitsCase{"ball2d",
                   "ball2d",
                   {vec({-kInf, -kInf, -2, -2}), vec({kInf, kInf, 2, 2}),
                    vec({-4, -4}), vec({4, 4})}},
        LimitsCase{"ball3d",
                   "ball3d",
                   {vec({-kInf, -kInf, -kInf, -2, -2, -2}),
                    vec({kInf, kInf, kInf, 2, 2, 2}), vec({-4, -4, -4}),
                    vec({4, 4, 4})}},
        // theta is wrapped by project_state, not boxed.
        LimitsCase{"unicycle",
                   "unicycle",
                   {vec({-kInf, -kInf, -2, -kInf}), vec({kInf, kInf, 2, kInf}),
                    vec({-4, -kPi}), vec({4, kPi})}},
        LimitsCase{"scara",
                   "scara",
                   {vec({-kInf, -kInf, -kPi / 4, -kPi / 4}),
                    vec({kInf, kInf, kPi / 4, kPi / 4}),
                    vec({-2 * kPi, -2 * kPi}), vec({2 * kPi, 2 * kPi})}},
        LimitsCase{"arm4dof",
                   "arm4dof",
                   {vec({-kPi / 4, 0, -3 * kPi / 4, -3 * kPi / 4, -kPi / 4,
                         -kPi / 4, -kPi / 4, -kPi / 4}),
                    vec({3 * kPi / 4, 3 * kPi / 4, 0, 0, kPi / 4, kPi / 4,
                         kPi / 4, kPi / 4}),
                    vec({-kPi, -kPi, -kPi, -kPi}), vec({kPi, kPi, kPi, kPi})}}),
    label_of<LimitsCase>);

// ---------------------------------------------------- reference controllers

struct ReferenceCase {
  std::string label;
  std::string model;
  Eigen::VectorXd x;
  Eigen::Vector3d goal_position;
  Eigen::Vector3d goal_velocity;
  Eigen::VectorXd expected;
  double tolerance;
};
void PrintTo(const ReferenceCase& c, std::ostream* os) { *os << c.label; }

class ReferenceControl : public ::testing::TestWithParam<ReferenceCase> {};

TEST_P(ReferenceControl, MatchesHandComputedValue) {
  const ReferenceCase& c = GetParam();
  RobotInstance robot(plugin_named(c.model), {});
  EXPECT_TRUE(
      near(robot.reference_control(c.x, c.goal_position, c.goal_velocity),
           c.expected, c.tolerance));
}

const Eigen::Vector3d kZero = Eigen::Vector3d::Zero();
// arm4dof at its initial pose with joint rates (0.1, 0.2, -0.1, 0): the end
// effector is at (0.5, -4, 2.5) and the columns of its Jacobian are
// (0, 4.5, 0), (-2.5, 0, 4.5), (2, 0, 4.5) and (2, 0, 0).
const Eigen::VectorXd kArmMoving =
    vec({0, kPi / 2, -kPi / 2, -kPi / 2, 0.1, 0.2, -0.1, 0});

INSTANTIATE_TEST_SUITE_P(
    robots, ReferenceControl,
    ::testing::Values(
        // |dp| = |(-6, 3)| > 2: dp / 6 * 4.
        ReferenceCase{"ball2d_far",
                      "ball2d",
                      vec({0, 0, 1, 0}),
                      {-6, 3, 0},
                      kZero,
                      vec({-4, 2}),
                      1e-15},
        // -(1 (p - g) + 2 (v - g_v)) = (1, 1) - 2 ((0.5, -0.5) - (0.2, 0)).
        ReferenceCase{"ball2d_near",
                      "ball2d",
                      vec({0, 0, 0.5, -0.5}),
                      {1, 1, 0},
                      {0.2, 0, 0},
                      vec({0.4, 2.0}),
                      1e-15},
        ReferenceCase{"ball3d_far",
                      "ball3d",
                      vec({0, 0, 0, 0, 0, 0}),
                      {2, -1, 5},
                      kZero,
                      vec({1.6, -0.8, 4}),
                      1e-15},
        ReferenceCase{"ball3d_near",
                      "ball3d",
                      vec({1, 1, 1, 0, 0, 1}),
                      {1.5, 1, 0.5},
                      kZero,
                      vec({0.5, 0, -2.5}),
                      1e-15},
        // Closing in: a = dp . h - 2 |v| = 3 - 2; omega = 2 atan2(4, 3).
        ReferenceCase{"unicycle_closing",
                      "unicycle",
                      vec({0, 0, 1, 0}),
                      {3, 4, 0},
                      kZero,
                      vec({1, 2 * std::atan2(4.0, 3.0)}),
                      1e-15},
        // Receding (heading -x): a = -3 + 2 |v|; the heading error wraps.
        ReferenceCase{"unicycle_receding",
                      "unicycle",
                      vec({0, 0, 1, kPi}),
                      {3, 4, 0},
                      kZero,
                      vec({-1, 2 * (std::atan2(4.0, 3.0) - kPi)}),
                      1e-14},
        // atan2(-0.1, -1) - 3 = -6.0419 wraps to 0.2413.
        ReferenceCase{"unicycle_wraps",
                      "unicycle",
                      vec({0, 0, 0, 3}),
                      {-1, -0.1, 0},
                      kZero,
                      vec({0.9758804957944587, 0.48252261216190995}),
                      1e-14},
        // dp = (0, 3): k = 0.2, J^T dp = (27, 13.5), minus the joint rates.
        ReferenceCase{"scara_far",
                      "scara",
                      vec({0, 0, 0.1, -0.2}),
                      {5, -1, 0},
                      kZero,
                      vec({5.3, 2.9}),
                      1e-12},
        // dp = (0, 1.5): k = 0.1, J^T dp = (13.5, 6.75).
        ReferenceCase{"scara_near",
                      "scara",
                      vec({0, 0, 0.1, -0.2}),
                      {5, -2.5, 0},
                      kZero,
                      vec({1.25, 0.875}),
                      1e-12},
        // dp = (0, 0, 4): k = 0.2, kv = 1, J^T dp = (0, 18, 18, 0).
        ReferenceCase{"arm4dof_far",
                      "arm4dof",
                      kArmMoving,
                      {0.5, -4, 6.5},
                      kZero,
                      vec({-0.1, 3.4, 3.7, 0}),
                      1e-12},
        // dp = (1, 0, 0): k = 0.1, kv = 2, J^T dp = (0, -2.5, 2, 2).
        ReferenceCase{"arm4dof_near",
                      "arm4dof",
                      kArmMoving,
                      {1.5, -4, 2.5},
                      kZero,
                      vec({-0.2, -0.65, 0.4, 0.2}),
                      1e-12},
        // End effector at z = -2: u[theta1] is replaced by its maximum, pi.
        ReferenceCase{
            "arm4dof_below_ground",
            "arm4dof",
            vec({0.3, kPi / 4, -kPi / 2, -kPi / 4, 0.1, 0.2, -0.1, 0.05}),
            {0, 0, 3},
            kZero,
            vec({3.2592360873230874, kPi, 1.8719281230101503,
                 -0.5942136990407823}),
            1e-7},
        // A yawed, bent pose (values from an independent implementation).
        ReferenceCase{"arm4dof_yawed",
                      "arm4dof",
                      vec({0.5, 1.0, -0.5, -0.7, 0, 0, 0, 0}),
                      {1, 2, 3},
                      kZero,
                      vec({4.78479013144841, -3.054387465169409,
                           -2.6309938226341085, -1.0838916555475346}),
                      1e-7}),
    label_of<ReferenceCase>);

// -------------------------------------------------------- state projection

struct ProjectionCase {
  std::string label;
  std::string model;
  Eigen::VectorXd x;
  Eigen::VectorXd expected;
  double tolerance;
};
void PrintTo(const ProjectionCase& c, std::ostream* os) { *os << c.label; }

class ProjectState : public ::testing::TestWithParam<ProjectionCase> {};

TEST_P(ProjectState, MatchesHandComputedValue) {
  const ProjectionCase& c = GetParam();
  RobotInstance robot(plugin_named(c.model), {});
  EXPECT_TRUE(near(robot.project_state(c.x), c.expected, c.tolerance));
}

// 0.9^16: the first power of 0.9 that brings scara's end-effector speed at
// joint rates (pi/4, pi/4), 13.5 pi/4 = 10.60, to at most 2.
const double kScaraScale = std::pow(0.9, 16);
// 0.9^10 for arm4dof's initial pose at rates (pi/4, pi/4, 0, 0): speed 5.37.
const double kArmScale = std::pow(0.9, 10);

INSTANTIATE_TEST_SUITE_P(
    robots, ProjectState,
    ::testing::Values(
        ProjectionCase{"ball2d_unchanged", "ball2d", vec({1, 2, 1.5, -2}),
                       vec({1, 2, 1.5, -2}), 0},
        ProjectionCase{"unicycle_wraps_above_pi", "unicycle",
                       vec({1, 2, 0.5, 3.5}), vec({1, 2, 0.5, 3.5 - 2 * kPi}),
                       1e-15},
        ProjectionCase{"unicycle_wraps_many_turns", "unicycle",
                       vec({0, 0, 0, 0.25 - 6 * kPi}), vec({0, 0, 0, 0.25}),
                       1e-14},
        // (-pi, pi]: -pi maps to pi, pi stays.
        ProjectionCase{"unicycle_minus_pi", "unicycle", vec({0, 0, 0, -kPi}),
                       vec({0, 0, 0, kPi}), 0},
        ProjectionCase{"unicycle_pi", "unicycle", vec({0, 0, 0, kPi}),
                       vec({0, 0, 0, kPi}), 0},
        ProjectionCase{"scara_slow_unchanged", "scara", vec({0, 0, 0.1, 0}),
                       vec({0, 0, 0.1, 0}), 0},
        ProjectionCase{
            "scara_speed_scaled", "scara", vec({0, 0, kPi / 4, kPi / 4}),
            vec({0, 0, kPi / 4 * kScaraScale, kPi / 4 * kScaraScale}), 1e-15},
        ProjectionCase{
            "arm4dof_speed_scaled", "arm4dof",
            vec({0, kPi / 2, -kPi / 2, -kPi / 2, kPi / 4, kPi / 4, 0, 0}),
            vec({0, kPi / 2, -kPi / 2, -kPi / 2, kPi / 4 * kArmScale,
                 kPi / 4 * kArmScale, 0, 0}),
            1e-15},
        // Joints at heights 3.18, 0 and -2 (link 3 hangs below the ground):
        // theta1 turns the chain up by atan(2 / (9 / sqrt 2)) so that the tip
        // lands on the ground, and its lowering rate -0.3 stops.
        ProjectionCase{
            "arm4dof_lifted_above_ground", "arm4dof",
            vec({0.2, kPi / 4, -kPi / 2, -kPi / 4, 0.1, -0.3, 0.2, 0}),
            vec({0.2, kPi / 4 + std::atan(2 * std::sqrt(2.0) / 9), -kPi / 2,
                 -kPi / 4, 0.1, 0, 0.2, 0}),
            1e-12},
        ProjectionCase{"arm4dof_initial_unchanged", "arm4dof",
                       vec({0, kPi / 2, -kPi / 2, -kPi / 2, 0.1, 0.1, 0, 0}),
                       vec({0, kPi / 2, -kPi / 2, -kPi / 2, 0.1, 0.1, 0, 0}),
                       0}),
    label_of<ProjectionCase>);

// ---------------------------------------------------- point Jacobian values

// Spot values of h' at hand-computed states.
struct PointJacobianValuesCase {
  std::string label;
  std::function<void()> check;
};
void PrintTo(const PointJacobianValuesCase& c, std::ostream* os) {
  *os << c.label;
}

class PointJacobianValues
    : public ::testing::TestWithParam<PointJacobianValuesCase> {};

TEST_P(PointJacobianValues, Hold) { GetParam().check(); }

INSTANTIATE_TEST_SUITE_P(
    robots, PointJacobianValues,
    ::testing::Values(
        PointJacobianValuesCase{
            "UnicycleVelocityRowsFollowSpeedAndHeading",
            [] {
              RobotInstance robot(plugin_named("unicycle"), {});
              // v = 2 heading +y: c_r_dot = (0, 2, 0); d/dv = (0, 1), d/dtheta
              // = (-2, 0).
              const PointJacobian pj =
                  robot.point_jacobian(vec({1, 2, 2, kPi / 2}), 0, {1, 2, 0});
              EXPECT_TRUE(near(pj.velocity, Eigen::Vector3d(0, 2, 0), 1e-15));
              Eigen::MatrixXd expected = Eigen::MatrixXd::Zero(6, 4);
              expected(0, 0) = expected(1, 1) = 1;
              expected(3, 3) = -2;
              expected(4, 2) = 1;
              EXPECT_TRUE(near(pj.jacobian, expected, 1e-15));
            }},
        PointJacobianValuesCase{
            "BallIsIdentityOnPositionAndVelocity",
            [] {
              RobotInstance robot(plugin_named("ball3d"), {});
              const PointJacobian pj = robot.point_jacobian(
                  vec({1, 2, 3, 0.1, 0.2, 0.3}), 0, {1, 2, 3});
              EXPECT_TRUE(near(pj.velocity, Eigen::Vector3d(0.1, 0.2, 0.3), 0));
              Eigen::MatrixXd expected = Eigen::MatrixXd::Zero(6, 6);
              expected.topLeftCorner(3, 3).setIdentity();
              expected.bottomRightCorner(3, 3).setIdentity();
              EXPECT_EQ(pj.jacobian, expected);
            }},
        PointJacobianValuesCase{
            "ScaraPointAtTheBaseMovesLikeOneTenthAlongLink1",
            [] {
              RobotInstance robot(plugin_named("scara"), {});
              // At (0, 0) with theta1_dot = 0.5, the point 0.1 along link 1
              // moves at 0.05 along +y.
              const PointJacobian pj =
                  robot.point_jacobian(vec({0, 0, 0.5, 0}), 0, {-4, -4, 0});
              EXPECT_TRUE(
                  near(pj.velocity, Eigen::Vector3d(0, 0.05, 0), 1e-15));
              EXPECT_NEAR(pj.jacobian(1, 0), 0.1, 1e-15);
            }},
        PointJacobianValuesCase{
            "ScaraMidLink2Point",
            [] {
              RobotInstance robot(plugin_named("scara"), {});
              // Midpoint of link 2 at (0, 0) is (2.75, -4); with rates (1, -1)
              // link 2 translates at 4.5 along +y: v = (0, 4.5, 0).
              const PointJacobian pj =
                  robot.point_jacobian(vec({0, 0, 1, -1}), 1, {2.75, -4, 0});
              EXPECT_TRUE(near(pj.velocity, Eigen::Vector3d(0, 4.5, 0), 1e-12));
              // d p / d theta = (0, 6.75) and (0, 2.25).
              EXPECT_TRUE(near(
                  pj.jacobian.block(0, 0, 3, 2),
                  (Eigen::MatrixXd(3, 2) << 0, 0, 6.75, 2.25, 0, 0).finished(),
                  1e-12));
            }},
        PointJacobianValuesCase{
            "ArmPointAtTheBaseIsKeptOffTheBase",
            [] {
              RobotInstance robot(plugin_named("arm4dof"), {});
              // Link 1 points up; the point 0.1 above the base moves at
              // 0.1 * theta1_dot toward -x and not at all with the yaw.
              const PointJacobian pj = robot.point_jacobian(
                  vec({0, kPi / 2, -kPi / 2, -kPi / 2, 0.5, 0.5, 0, 0}), 0,
                  {-4, -4, -1});
              EXPECT_TRUE(
                  near(pj.velocity, Eigen::Vector3d(-0.05, 0, 0), 1e-15));
            }},
        PointJacobianValuesCase{
            "ArmTipMovesLikeTheEndEffector",
            [] {
              RobotInstance robot(plugin_named("arm4dof"), {});
              const Eigen::VectorXd x =
                  vec({0.3, 1.0, -0.4, -0.9, 0.2, -0.1, 0.3, 0.4});
              const auto [tip, tip_velocity] = robot.end_effector(x);
              EXPECT_TRUE(near(robot.point_jacobian(x, 2, tip).velocity,
                               tip_velocity, 1e-14));
            }}),
    [](const auto& info) { return info.param.label; });

}  // namespace
}  // namespace bis::test
