// The URDF path checked against independent truths: arm4dof written as URDF
// (tests/fixtures/urdf/arm4dof_urdf.urdf) gives the built-in arm4dof's
// kinematics, closest points, Jacobians, reference control and metric; the
// bundled arms agree with KDL's own forward kinematics and Jacobian solvers
// on the same files; unusable files are refused naming the element; and the
// links keep their file order.
#include <gtest/gtest.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <kdl/tree.hpp>
#include <kdl_parser/kdl_parser.hpp>
#include <random>
#include <regex>
#include <string>

#include "robots/model_cases.hpp"
#include "robots/robot_instance.hpp"
#include "robots/urdf/urdf_chain.hpp"
#include "robots/urdf/urdf_structure.hpp"

namespace bis::test {
namespace {

constexpr int kStates = 1000;
constexpr double kTolerance = 1e-9;

double max_abs(const Eigen::MatrixXd& m) {
  return m.size() == 0 ? 0.0 : m.cwiseAbs().maxCoeff();
}

// The closest point of segment [a, b] to p.
Eigen::Vector3d closest_on(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                           const Eigen::Vector3d& p) {
  const Eigen::Vector3d ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return a + t * ab;
}

const ParamList kArm4dofUrdf = {{"base_x", -4.0},
                                {"base_y", -4.0},
                                {"initial_theta1", 1.5707963267948966},
                                {"initial_theta2", -1.5707963267948966},
                                {"initial_theta3", -1.5707963267948966},
                                {"min_base_offset", 0.1},
                                {"max_end_effector_speed", 2.0},
                                {"yaw_max_acceleration", M_PI},
                                {"theta1_max_acceleration", M_PI},
                                {"theta2_max_acceleration", M_PI},
                                {"theta3_max_acceleration", M_PI},
                                {"reference_switch_distance", 2.0},
                                {"reference_far_gain", 0.2},
                                {"reference_far_kv", 1.0},
                                {"reference_near_gain", 0.1},
                                {"reference_near_kv", 2.0}};

TEST(UrdfArm4dof, MatchesTheBuiltInModelAtRandomStates) {
  RobotInstance urdf(plugin_named("arm4dof_urdf"), kArm4dofUrdf);
  RobotInstance built_in(plugin_named("arm4dof"), {{"radius", 0.05}});
  ASSERT_EQ(urdf.nx(), built_in.nx());
  ASSERT_EQ(urdf.bodies().size(), built_in.bodies().size());
  for (size_t k = 0; k < urdf.bodies().size(); ++k) {
    EXPECT_EQ(urdf.bodies()[k].shape, built_in.bodies()[k].shape);
    EXPECT_EQ(urdf.bodies()[k].radius, built_in.bodies()[k].radius);
  }
  const Limits lu = urdf.limits(), lb = built_in.limits();
  EXPECT_LE(max_abs(lu.x_min - lb.x_min), 1e-15);
  EXPECT_LE(max_abs(lu.x_max - lb.x_max), 1e-15);
  EXPECT_LE(max_abs(lu.u_max - lb.u_max), 1e-15);
  EXPECT_EQ(urdf.initial_state(), built_in.initial_state());

  std::mt19937_64 rng(16);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  double worst = 0.0;
  for (int n = 0; n < kStates; ++n) {
    Eigen::VectorXd x(8);
    for (int i = 0; i < 8; ++i)
      x[i] = lb.x_min[i] + unit(rng) * (lb.x_max[i] - lb.x_min[i]);
    const Eigen::Vector3d human(-8 + 16 * unit(rng), -8 + 16 * unit(rng),
                                8 * unit(rng));
    const auto pu = urdf.body_poses(x), pb = built_in.body_poses(x);
    for (size_t k = 0; k < pu.size(); ++k) {
      const Eigen::Vector3d au = point_of(pu[k].a), bu = point_of(pu[k].b);
      const Eigen::Vector3d ab = point_of(pb[k].a), bb = point_of(pb[k].b);
      worst = std::max({worst, (au - ab).norm(), (bu - bb).norm()});
      // The closest point to the human and h' there.
      const Eigen::Vector3d cu = closest_on(au, bu, human);
      const Eigen::Vector3d cb = closest_on(ab, bb, human);
      worst = std::max(worst, (cu - cb).norm());
      const PointJacobian ju = urdf.point_jacobian(x, static_cast<int>(k), cu);
      const PointJacobian jb =
          built_in.point_jacobian(x, static_cast<int>(k), cb);
      worst = std::max({worst, (ju.velocity - jb.velocity).norm(),
                        max_abs(ju.jacobian - jb.jacobian)});
    }
    const auto eu = urdf.end_effector(x), eb = built_in.end_effector(x);
    worst = std::max(
        {worst, (eu.first - eb.first).norm(), (eu.second - eb.second).norm()});
    if (eb.first.z() >= 1e-3) {  // arm4dof's ground lift is its own rule
      const Eigen::Vector3d goal(-2 + 4 * unit(rng), -2 + 4 * unit(rng),
                                 2.5 + 2.5 * unit(rng));
      worst = std::max(worst,
                       max_abs(urdf.reference_control(x, goal, {0, 0, 0}) -
                               built_in.reference_control(x, goal, {0, 0, 0})));
    }
    ASSERT_LE(worst, kTolerance) << "x = " << x.transpose();
  }
  RecordProperty("worst_difference", std::to_string(worst));
}

// KDL's solvers on the same file: the tip's position and the linear rows
// of its Jacobian, against the model's end effector and its velocity for
// unit joint rates.
void expect_matches_kdl(const std::string& robot, const std::string& file,
                        const std::string& root, const std::string& tip) {
  RobotInstance model(plugin_named(robot), {});
  const auto urdf = urdf::parseURDFFile(file);
  ASSERT_TRUE(urdf);
  KDL::Tree tree;
  ASSERT_TRUE(kdl_parser::treeFromUrdfModel(*urdf, tree));
  KDL::Chain chain;
  ASSERT_TRUE(tree.getChain(root, tip, chain));
  const int n = static_cast<int>(chain.getNrOfJoints());
  ASSERT_EQ(model.nu(), n);
  KDL::ChainFkSolverPos_recursive fk(chain);
  KDL::ChainJntToJacSolver jac(chain);
  const Limits l = model.limits();
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int s = 0; s < kStates; ++s) {
    Eigen::VectorXd x = Eigen::VectorXd::Zero(2 * n);
    KDL::JntArray q(n);
    for (int i = 0; i < n; ++i)
      q(i) = x[i] = l.x_min[i] + unit(rng) * (l.x_max[i] - l.x_min[i]);
    KDL::Frame frame;
    ASSERT_GE(fk.JntToCart(q, frame), 0);
    KDL::Jacobian j(n);
    ASSERT_GE(jac.JntToJac(q, j), 0);
    const Eigen::Vector3d kdl_tip(frame.p.x(), frame.p.y(), frame.p.z());
    ASSERT_LE((model.end_effector(x).first - kdl_tip).norm(), kTolerance);
    for (int i = 0; i < n; ++i) {
      Eigen::VectorXd rate = x;
      rate[n + i] = 1.0;
      const Eigen::Vector3d column(j(0, i), j(1, i), j(2, i));
      ASSERT_LE((model.end_effector(rate).second - column).norm(), kTolerance)
          << robot << " joint " << i;
    }
  }
}

TEST(UrdfArms, Ur5eAgreesWithKdl) {
  expect_matches_kdl("ur5e", std::string(BIS_SOURCE_DIR) + "/robots/ur5e.urdf",
                     "base_link", "tool0");
}

TEST(UrdfArms, PandaAgreesWithKdl) {
  expect_matches_kdl("panda",
                     std::string(BIS_SOURCE_DIR) + "/robots/panda.urdf",
                     "panda_link0", "panda_link8");
}

// The vendors' published kinematics, written here independently of the
// files: UR5e in standard DH (T_i = Rz(q_i) Tz(d_i) Tx(a_i) Rx(alpha_i);
// tool0 is frame 6), Panda in Craig's modified DH (T_i = Rx(alpha_{i-1})
// Tx(a_{i-1}) Rz(q_i) Tz(d_i); panda_link8 is the flange, d = 0.107).
Eigen::Matrix4d rot_x(double a) {
  Eigen::Matrix4d t = Eigen::Matrix4d::Identity();
  t(1, 1) = t(2, 2) = std::cos(a);
  t(2, 1) = std::sin(a);
  t(1, 2) = -std::sin(a);
  return t;
}
Eigen::Matrix4d rot_z(double a) {
  Eigen::Matrix4d t = Eigen::Matrix4d::Identity();
  t(0, 0) = t(1, 1) = std::cos(a);
  t(1, 0) = std::sin(a);
  t(0, 1) = -std::sin(a);
  return t;
}
Eigen::Matrix4d shift(double x, double z) {
  Eigen::Matrix4d t = Eigen::Matrix4d::Identity();
  t(0, 3) = x;
  t(2, 3) = z;
  return t;
}

Eigen::Vector3d ur5e_dh(const Eigen::VectorXd& q) {
  const double d[] = {0.1625, 0, 0, 0.1333, 0.0997, 0.0996};
  const double a[] = {0, -0.425, -0.3922, 0, 0, 0};
  const double alpha[] = {M_PI / 2, 0, 0, M_PI / 2, -M_PI / 2, 0};
  Eigen::Matrix4d t = Eigen::Matrix4d::Identity();
  for (int i = 0; i < 6; ++i)
    t = t * rot_z(q[i]) * shift(a[i], d[i]) * rot_x(alpha[i]);
  return t.block<3, 1>(0, 3);
}

Eigen::Vector3d panda_dh(const Eigen::VectorXd& q) {
  const double a[] = {0, 0, 0, 0.0825, -0.0825, 0, 0.088, 0};
  const double d[] = {0.333, 0, 0.316, 0, 0.384, 0, 0, 0.107};
  const double alpha[] = {0,         -M_PI / 2, M_PI / 2, M_PI / 2,
                          -M_PI / 2, M_PI / 2,  M_PI / 2, 0};
  Eigen::Matrix4d t = Eigen::Matrix4d::Identity();
  for (int i = 0; i < 8; ++i)
    t = t * rot_x(alpha[i]) * shift(a[i], 0) * rot_z(i < 7 ? q[i] : 0.0) *
        shift(0, d[i]);
  return t.block<3, 1>(0, 3);
}

template <class Fn>
void expect_matches_dh(const std::string& robot, Fn dh) {
  RobotInstance model(plugin_named(robot), {});
  const Limits l = model.limits();
  const int n = model.nu();
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int s = 0; s < kStates; ++s) {
    Eigen::VectorXd x = Eigen::VectorXd::Zero(2 * n);
    for (int i = 0; i < n; ++i)
      x[i] = l.x_min[i] + unit(rng) * (l.x_max[i] - l.x_min[i]);
    ASSERT_LE((model.end_effector(x).first - dh(x)).norm(), kTolerance)
        << robot << " q = " << x.head(n).transpose();
  }
}

TEST(UrdfArms, Ur5eIsItsPublishedDhModel) {
  expect_matches_dh("ur5e", ur5e_dh);
}

TEST(UrdfArms, PandaIsItsPublishedModifiedDhModel) {
  expect_matches_dh("panda", panda_dh);
}

// A locked joint is the same arm with that joint held: the bodies, the end
// effector and the other joints' Jacobian columns equal the full model's at
// the locked joint's initial position and zero rate.
TEST(UrdfArms, ALockedJointIsTheFullArmHeldThere) {
  const ParamList full_params = {{"initial_panda_joint4", -2.0}};
  ParamList locked_params = full_params;
  locked_params.push_back({"locked_joints", 1 << 3});
  RobotInstance full(plugin_named("panda"), full_params);
  RobotInstance locked(plugin_named("panda"), locked_params);
  ASSERT_EQ(locked.nu(), 6);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const Limits l = locked.limits();
  for (int s = 0; s < 200; ++s) {
    Eigen::VectorXd xl(12), xf(14);
    for (int i = 0; i < 12; ++i)
      xl[i] = l.x_min[i] + unit(rng) * (l.x_max[i] - l.x_min[i]);
    xf << xl.head(3), -2.0, xl.segment(3, 3), xl.segment(6, 3), 0.0, xl.tail(3);
    const auto pl = locked.body_poses(xl), pf = full.body_poses(xf);
    for (size_t k = 0; k < pl.size(); ++k)
      ASSERT_LE((point_of(pl[k].b) - point_of(pf[k].b)).norm(), 1e-12);
    ASSERT_LE(
        (locked.end_effector(xl).second - full.end_effector(xf).second).norm(),
        1e-12);
  }
}

TEST(UrdfArms, ReadTheFilesLimitsAndBodies) {
  RobotInstance ur5e(plugin_named("ur5e"), {});
  const Limits l = ur5e.limits();
  ASSERT_EQ(ur5e.nu(), 6);
  EXPECT_DOUBLE_EQ(l.x_max[2], M_PI);      // elbow
  EXPECT_DOUBLE_EQ(l.x_max[0], 2 * M_PI);  // shoulder pan
  EXPECT_NEAR(l.x_max[6], M_PI, 1e-2);     // 3.14 rad/s
  // One body per link: the base, six moving links (tool0 has none).
  EXPECT_EQ(ur5e.bodies().size(), 7u);
  RobotInstance panda(plugin_named("panda"), {});
  ASSERT_EQ(panda.nu(), 7);
  EXPECT_DOUBLE_EQ(panda.limits().x_min[3], -3.0718);
  // Locking a joint takes it out of the state.
  RobotInstance locked(plugin_named("panda"), {{"locked_joints", 4}});
  EXPECT_EQ(locked.nu(), 6);
}

// What a refused file says: one line naming the file and the element.
void expect_refused(const std::string& file, const std::string& element) {
  try {
    robots::UrdfFile f(urdf_fixture(file));
    ADD_FAILURE() << file << " was read";
  } catch (const robots::UrdfError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    EXPECT_NE(what.find(urdf_fixture(file)), std::string::npos) << what;
    EXPECT_NE(what.find(element), std::string::npos) << what;
  }
}

TEST(UrdfFiles, UnusableOnesAreRefusedNamingTheElement) {
  expect_refused("not_xml.urdf", "not an XML document");
  expect_refused("joint_without_limits.urdf", "joint1");
  expect_refused("mesh_only_link.urdf", "link 'link1'");
  robots::UrdfFile missing(urdf_fixture("missing_tip.urdf"));
  try {
    missing.chain(missing.info().root_link, "tool0");
    ADD_FAILURE() << "tool0 found";
  } catch (const robots::UrdfError& e) {
    EXPECT_NE(std::string(e.what()).find("no link 'tool0' (the tip link)"),
              std::string::npos)
        << e.what();
  }
}

// Links keep the order the regular expression the scan replaces gave.
TEST(UrdfFiles, LinkOrderIsThatOfTheRegularExpression) {
  const std::regex declared("<link\\s+name\\s*=\\s*[\"']([^\"']+)[\"']");
  for (const std::string& path :
       {std::string(BIS_SOURCE_DIR) + "/robots/ur5e.urdf",
        std::string(BIS_SOURCE_DIR) + "/robots/panda.urdf",
        urdf_fixture("arm4dof_urdf.urdf"), urdf_fixture("mixed_joints.urdf"),
        urdf_fixture("desk_arm.urdf")}) {
    std::ifstream in(path, std::ios::binary);
    const std::string bytes(std::istreambuf_iterator<char>(in), {});
    std::vector<std::pair<size_t, std::string>> expected;
    for (auto it = std::sregex_iterator(bytes.begin(), bytes.end(), declared);
         it != std::sregex_iterator(); ++it)
      expected.emplace_back(static_cast<size_t>(it->position(0)),
                            (*it)[1].str());
    EXPECT_FALSE(expected.empty()) << path;
    EXPECT_EQ(robots::declared_links(bytes), expected) << path;
  }
  const std::string odd =
      "<link name='a\"<linkname=\"x\"/><link\n\tname = \"b\"/><link name=\"\"/>"
      "<link  name=\"c";
  std::vector<std::pair<size_t, std::string>> expected;
  for (auto it = std::sregex_iterator(odd.begin(), odd.end(), declared);
       it != std::sregex_iterator(); ++it)
    expected.emplace_back(static_cast<size_t>(it->position(0)), (*it)[1].str());
  EXPECT_EQ(robots::declared_links(odd), expected);
}

}  // namespace
}  // namespace bis::test
