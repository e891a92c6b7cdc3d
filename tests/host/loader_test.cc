// The loader: bundled plugins load; each broken fixture library is refused
// with its own one-line error naming the file and the reason.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cstddef>
#include <string>

#include "loader/instances.h"
#include "loader/params.h"
#include "loader/plugin_registry.h"
#include "sim/agent.h"
#include "sim/control_call.h"

namespace bis::host {
namespace {

std::string fixture(const std::string& name) {
  return std::string(BIS_FIXTURE_DIR) + "/fixture_" + name + ".so";
}

std::string bundled() {
  return std::string(BIS_BUILD_DIR) + "/lib/bis/plugins";
}

// The message of the LoadError that loading `file` into `registry` throws.
std::string load_error(PluginRegistry& registry, const std::string& file) {
  try {
    registry.load_library(file);
  } catch (const LoadError& e) {
    return e.what();
  }
  return "";
}

TEST(Loader, BundledPluginsLoadWithEveryKind) {
  PluginRegistry r;
  r.load_directory(bundled());
  for (const char* name : {"ball2d", "ball3d", "unicycle", "scara", "arm4dof"})
    EXPECT_EQ(r.get(name, BIS_KIND_ROBOT).kind(), BIS_KIND_ROBOT) << name;
  for (const char* name :
       {"none", "pfm", "sma", "ssa", "bfm", "sss", "unified"})
    EXPECT_EQ(r.get(name, BIS_KIND_CONTROLLER).kind(), BIS_KIND_CONTROLLER)
        << name;
  EXPECT_EQ(r.get("heuristic_human", BIS_KIND_AGENT).kind(), BIS_KIND_AGENT);
  EXPECT_EQ(r.find("ssa")->content_hash.rfind("sha1:", 0), 0u);
  EXPECT_EQ(r.find("ssa")->content_hash.size(), 5u + 40u);
}

TEST(Loader, WrongAbiMajorNamesBothVersions) {
  PluginRegistry r;
  const std::string msg = load_error(r, fixture("wrong_abi"));
  EXPECT_EQ(msg, fixture("wrong_abi") +
                     ": built for plugin ABI 2.3, this host speaks ABI " +
                     std::to_string(BIS_ABI_MAJOR) + "." +
                     std::to_string(BIS_ABI_MINOR));
}

TEST(Loader, MissingEntrySymbol) {
  PluginRegistry r;
  EXPECT_EQ(load_error(r, fixture("missing_entry")),
            fixture("missing_entry") +
                ": missing entry symbol 'bis_plugin_library' (not a bis "
                "plugin library?)");
}

TEST(Loader, ShortTableIsRefused) {
  PluginRegistry r;
  const std::string msg = load_error(r, fixture("short_table"));
  EXPECT_EQ(msg.find(fixture("short_table") +
                     ": plugin 'fixture_short' table too small ("),
            0u)
      << msg;
  EXPECT_NE(msg.find("for a controller)"), std::string::npos) << msg;
  EXPECT_TRUE(r.plugins().empty());
}

TEST(Loader, DuplicateNameNamesTheFirstLibrary) {
  PluginRegistry r;
  r.load_directory(bundled());
  const std::string msg = load_error(r, fixture("duplicate_name"));
  EXPECT_EQ(msg.find(fixture("duplicate_name") +
                     ": plugin 'ssa' duplicates the name of a plugin already "
                     "loaded from "),
            0u)
      << msg;
  EXPECT_NE(msg.find("bis_controller_ssa.so"), std::string::npos) << msg;
}

TEST(Loader, NoSuchFile) {
  PluginRegistry r;
  EXPECT_EQ(load_error(r, "/nonexistent/x.so"),
            "/nonexistent/x.so: no such plugin file");
}

TEST(Loader, NotALibrary) {
  PluginRegistry r;
  const std::string msg =
      load_error(r, std::string(BIS_SOURCE_DIR) + "/CMakeLists.txt");
  EXPECT_NE(msg.find("CMakeLists.txt: cannot load library"), std::string::npos)
      << msg;
}

TEST(Loader, CreateFailureCarriesThePluginsMessage) {
  PluginRegistry r;
  r.load_library(fixture("create_fails"));
  const Plugin& p = r.get("fixture_create_fails", BIS_KIND_CONTROLLER);
  try {
    Controller c(p, ParamSet());
    FAIL() << "create should fail";
  } catch (const PluginCallError& e) {
    EXPECT_STREQ(e.what(),
                 "controller 'fixture_create_fails' create failed "
                 "(invalid_argument): license file not found");
  }
}

TEST(Loader, UnknownPluginSuggestsNearestName) {
  PluginRegistry r;
  r.load_directory(bundled());
  try {
    r.get("sssa", BIS_KIND_CONTROLLER);
    FAIL();
  } catch (const LoadError& e) {
    EXPECT_STREQ(e.what(),
                 "unknown controller plugin 'sssa'; did you mean 'ssa'?");
  }
  try {
    r.get("ball3d", BIS_KIND_CONTROLLER);
    FAIL();
  } catch (const LoadError& e) {
    EXPECT_STREQ(e.what(),
                 "unknown controller plugin 'ball3d' ('ball3d' is a robot)");
  }
}

TEST(Loader, LibraryStaysLoadedWhileAnInstanceLives) {
  std::unique_ptr<Controller> instance;
  {
    PluginRegistry r;
    r.load_library(fixture("valid"));
    instance = std::make_unique<Controller>(
        r.get("fixture_valid", BIS_KIND_CONTROLLER), ParamSet());
  }  // the registry is gone; the instance still holds the library
  double x[2] = {0, 0}, u0[1] = {1.5}, f[2] = {0, 0}, g[2] = {0, 1};
  double lo[1] = {-1}, hi[1] = {1}, u[1] = {0}, lg[1] = {0};
  double jac[12] = {0};
  bis_obstacle_pair pair{};
  pair.distance = 1;
  pair.jacobian = jac;
  bis_control_input in{sizeof(in), 2,  1,  0.05, x,     u0,      f,
                       g,          lo, hi, 1,    &pair, nullptr, 1.0};
  bis_control_output out{};
  out.struct_size = sizeof(out);
  out.u = u;
  out.lg_phi = lg;
  instance->compute_control(in, out);
  EXPECT_EQ(u[0], 1.5);
}

// The message of the PluginCallError that fn throws ("" if none).
template <class Fn>
std::string call_error(Fn fn) {
  try {
    fn();
  } catch (const PluginCallError& e) {
    return e.what();
  }
  return "";
}

// A robot table of ABI 1.0 size loads and declares no control metric, even
// though the slot beyond its struct_size holds a (failing) function; the
// controller's input then carries none.
TEST(Loader, Abi10RobotTableLoadsWithoutAControlMetric) {
  PluginRegistry r;
  r.load_library(fixture("robot_abi10"));
  const Plugin& p = r.get("fixture_robot_abi10", BIS_KIND_ROBOT);
  ASSERT_EQ(p.info->struct_size, offsetof(bis_robot_plugin, control_metric));
  ASSERT_NE(p.table<bis_robot_plugin>().control_metric, nullptr);
  RobotModel model(p, ParamSet());
  EXPECT_FALSE(model.has_control_metric());
  double x[4] = {0, 0, 0, 0}, q[4] = {0, 0, 0, 0};
  EXPECT_EQ(call_error([&] { model.control_metric(x, q); }),
            "robot 'fixture_robot_abi10' declares no control_metric");

  SimAgent agent(p, ParamSet(), 0.05);
  EXPECT_FALSE(agent.has_control_metric());
  ControlCall call;
  call.u0 = VecN::Zero(2);
  bis_obstacle_pair pair{};
  call.input.metric = q;  // stale: prepare_call must clear it
  prepare_call(agent, agent.state(), 0.05, &pair, 1, &call);
  EXPECT_EQ(call.input.struct_size, sizeof(bis_control_input));
  EXPECT_EQ(call.input.metric, nullptr);
}

// A 1.1 model's failing or non-finite metric fails the call like the others.
TEST(Loader, ControlMetricFailuresAreReported) {
  PluginRegistry r;
  r.load_library(fixture("robot_abi10"));
  RobotModel model(r.get("fixture_robot_bad_metric", BIS_KIND_ROBOT),
                   ParamSet());
  ASSERT_TRUE(model.has_control_metric());
  double x[4] = {-1, 0, 0, 0}, q[4] = {0, 0, 0, 0};
  EXPECT_EQ(call_error([&] { model.control_metric(x, q); }),
            "robot 'fixture_robot_bad_metric' control_metric failed "
            "(numerical_failure): metric refused at x[0] < 0");
  x[0] = 1;
  EXPECT_EQ(call_error([&] { model.control_metric(x, q); }),
            "robot 'fixture_robot_bad_metric' control_metric returned a "
            "non-finite metric[1]");
}

// Of the bundled models only arm4dof declares a metric; prepare_call hands
// the controller the metric at the state it is given (the view), not the
// true state, and NULL for a model without one.
TEST(Loader, PrepareCallPassesTheMetricAtTheView) {
  PluginRegistry r;
  r.load_directory(bundled());
  for (const char* name : {"ball2d", "ball3d", "unicycle", "scara"}) {
    RobotModel model(r.get(name, BIS_KIND_ROBOT), ParamSet());
    EXPECT_FALSE(model.has_control_metric()) << name;
  }
  bis_obstacle_pair pair{};
  {
    SimAgent ball(r.get("ball2d", BIS_KIND_ROBOT), ParamSet(), 0.05);
    ControlCall call;
    call.u0 = VecN::Zero(ball.control_dim());
    prepare_call(ball, ball.state(), 0.05, &pair, 1, &call);
    EXPECT_EQ(call.input.metric, nullptr);
  }
  SimAgent arm(r.get("arm4dof", BIS_KIND_ROBOT), ParamSet(), 0.05);
  ASSERT_TRUE(arm.has_control_metric());
  ASSERT_EQ(arm.control_dim(), 4);
  VecN view = arm.state();
  view[0] += 0.4;  // yaw
  view[2] -= 0.3;  // theta2
  view[6] = 0.2;   // theta2 rate
  ControlCall call;
  call.u0 = VecN::Zero(4);
  prepare_call(arm, view, 0.05, &pair, 1, &call);
  ASSERT_NE(call.input.metric, nullptr);
  EXPECT_EQ(call.input.x, view.data());
  using Mat4 = Eigen::Matrix4d;
  const Mat4 passed = Eigen::Map<const Mat4>(call.input.metric);
  Mat4 at_view, at_truth;
  arm.model().control_metric(view.data(), at_view.data());
  arm.model().control_metric(arm.state().data(), at_truth.data());
  EXPECT_EQ(passed, at_view);
  EXPECT_GT((at_view - at_truth).norm(), 1e-3);
}

}  // namespace
}  // namespace bis::host
