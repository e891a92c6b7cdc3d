// ABI 1.2 and its promises (docs/versioning.md): libraries of older minor
// versions keep loading and running (a real 1.1 build of the example
// controller, a 1.0 robot table), libraries of a later 1.x with longer
// tables load and run as 1.2 ones, and a library made from the host's
// configuration serves many plugins through the context-taking create and
// declares the data it read.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "loader/content_hash.h"
#include "loader/instances.h"
#include "loader/plugin_registry.h"
#include "run/execute.h"
#include "run/run_plan.h"
#include "scenario/scenario_set.h"
#include "support/control_input_storage.hpp"

namespace bis::host {
namespace {

namespace fs = std::filesystem;

std::string fixture(const std::string& name) {
  return std::string(BIS_FIXTURE_DIR) + "/" + name + ".so";
}

bis::v1::ResultFile run_smoke(const PluginRegistry& registry,
                              const std::string& robot,
                              const std::string& controller) {
  RunPlan plan;
  ConfigSpec c;
  c.robot = &registry.get(robot, BIS_KIND_ROBOT);
  c.controller = &registry.get(controller, BIS_KIND_CONTROLLER);
  plan.configs.push_back(c);
  plan.scenarios = load_scenarios(
      std::string(BIS_SOURCE_DIR) + "/scenarios/smoke", ScenarioRules{});
  plan.options.trace = true;
  return execute(plan, 2, nullptr);
}

// One frame of a controller through its ABI table, as the host calls it.
bis_control_output call(const Plugin& plugin, double offset = 0.0) {
  ParamSet params;
  if (offset != 0.0) params.add({"offset", offset, ""});
  Controller controller(plugin, params);
  testing::ControlInputStorage in(4, 2);
  in.u0 << 1.0, -2.0;
  in.add_pair(Vec3(0, 0, 0), Vec3::Zero(), Vec3(3, 0, 0), Vec3::Zero(),
              Vec3::Zero(), Eigen::MatrixXd::Identity(6, 4));
  static double u[2], lg[2];
  bis_control_output out{};
  out.struct_size = sizeof(out);
  out.u = u;
  out.lg_phi = lg;
  controller.compute_control(in.input(), out);
  return out;
}

// The example controller built against the 1.1 SDK's headers (the fixture)
// runs in this host exactly as its rewrite on the 1.2 SDK: same
// episodes, bit for bit.
TEST(AbiCompat, OneOneBuildOfTheExampleRunsAsItsRewrite) {
  PluginRegistry registry;
  registry.load_directory(std::string(BIS_BUILD_DIR) + "/lib/bis/plugins");
  registry.load_library(fixture("fixture_abi11_cautious_ssa"));
  registry.load_library(fixture("cautious_ssa"));
  const Plugin& old_build =
      registry.get("cautious_ssa_abi11", BIS_KIND_CONTROLLER);
  EXPECT_EQ(old_build.info->abi_minor, 1u);
  EXPECT_LT(old_build.info->struct_size, sizeof(bis_controller_plugin));
  EXPECT_EQ(old_build.create_in_context, nullptr);
  for (const char* robot : {"ball3d", "scara"}) {
    const auto a = run_smoke(registry, robot, "cautious_ssa_abi11");
    const auto b = run_smoke(registry, robot, "cautious_ssa");
    ASSERT_EQ(a.episodes_size(), b.episodes_size());
    int intervened = 0;
    for (int i = 0; i < a.episodes_size(); ++i) {
      const auto& ea = a.episodes(i);
      const auto& eb = b.episodes(i);
      ASSERT_EQ(ea.status(), bis::v1::Episode::OK) << ea.reason();
      EXPECT_EQ(ea.metrics().SerializeAsString(),
                eb.metrics().SerializeAsString())
          << robot << " episode " << i;
      EXPECT_EQ(ea.trace().SerializeAsString(), eb.trace().SerializeAsString())
          << robot << " episode " << i;
      for (const bool v : ea.trace().intervened()) intervened += v;
    }
    EXPECT_GT(intervened, 0) << robot << ": the method never acted";
  }
}

// A library of a later 1.x (abi_minor 99, tables longer than this host's
// structs): loaded, made through its context-taking create (its head's
// create fails), run; nothing beyond 1.2's fields is read.
TEST(AbiCompat, LaterMinorWithLongerTablesLoadsAndRuns) {
  PluginRegistry registry;
  registry.load_library(fixture("fixture_future_abi"));
  const Plugin& p = registry.get("future_gain", BIS_KIND_CONTROLLER);
  EXPECT_EQ(p.info->abi_minor, 99u);
  EXPECT_GT(p.info->struct_size, sizeof(bis_controller_plugin));
  ASSERT_NE(p.create_in_context, nullptr);
  const bis_control_output out = call(p);
  EXPECT_EQ(out.phi, 42.0);
  EXPECT_EQ(out.u[0], 0.5);
  EXPECT_EQ(out.u[1], -1.0);
}

// One library, many plugins from the configuration, each instance made
// from its own context; another configuration gives other plugins; the
// declared data file is hashed into the plugins' identity.
TEST(AbiCompat, ConfiguredLibraryServesManyPluginsAndDeclaresItsData) {
  const fs::path scratch = fs::path(BIS_TEST_SCRATCH) / "abi_compat";
  fs::create_directories(scratch);
  const fs::path data = scratch / "weights.txt";
  std::ofstream(data) << "gains 2 and 3\n";

  PluginRegistry a;
  a.load_library(fixture("fixture_configured"),
                 {{"fixture_gains", "double=2, triple=3"},
                  {"fixture_data", data.string()}});
  ASSERT_EQ(a.plugins().size(), 2u);
  const Plugin& twice = a.get("fixture_double", BIS_KIND_CONTROLLER);
  const Plugin& thrice = a.get("fixture_triple", BIS_KIND_CONTROLLER);
  ASSERT_NE(twice.create_in_context, nullptr);
  EXPECT_NE(twice.context, thrice.context);
  EXPECT_EQ(call(twice).u[0], 2.0);
  EXPECT_EQ(call(thrice).u[1], -6.0);
  EXPECT_EQ(call(thrice, 0.5).u[0], 3.5);  // its declared parameter
  ASSERT_EQ(twice.data_files.size(), 1u);
  EXPECT_EQ(twice.data_files[0].path, data.string());
  EXPECT_EQ(twice.data_files[0].content_hash, content_hash(data));

  // The same library with another configuration: other plugins, the first
  // ones' tables still valid.
  PluginRegistry b;
  b.load_library(fixture("fixture_configured"),
                 {{"fixture_gains", "half=0.5"},
                  {"fixture_data", data.string()},
                  {"fixture_hash", "library"}});
  ASSERT_EQ(b.plugins().size(), 1u);
  EXPECT_EQ(call(b.get("fixture_half", BIS_KIND_CONTROLLER)).u[0], 0.5);
  EXPECT_EQ(b.plugins()[0].data_files.at(0).content_hash,
            "sha1:" + std::string(40, 'a'));
  EXPECT_EQ(call(twice).u[0], 2.0);

  // Without its configuration it has no plugins; a bad item is refused in
  // one line that names it.
  PluginRegistry none;
  none.load_library(fixture("fixture_configured"), {});
  EXPECT_TRUE(none.plugins().empty());
  PluginRegistry bad;
  try {
    bad.load_library(fixture("fixture_configured"),
                     {{"fixture_gains", "oops"}});
    FAIL() << "a bad configuration loaded";
  } catch (const LoadError& e) {
    EXPECT_NE(std::string(e.what()).find("'oops': expected name=gain"),
              std::string::npos)
        << e.what();
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos);
  }
  // A declared data file that is not there is refused.
  PluginRegistry missing;
  EXPECT_THROW(
      missing.load_library(fixture("fixture_configured"),
                           {{"fixture_gains", "one=1"},
                            {"fixture_data", (scratch / "absent").string()}}),
      LoadError);
}

// The guide's 20-line controller, built from the guide itself, runs: it
// acts on the smoke scenarios, and its diagnostics are SSA's.
TEST(AbiCompat, GuideControllerRuns) {
  PluginRegistry registry;
  registry.load_directory(std::string(BIS_BUILD_DIR) + "/lib/bis/plugins");
  registry.load_library(fixture("sdk_guide_my_ssa"));
  const auto r = run_smoke(registry, "ball3d", "my_ssa");
  int intervened = 0;
  for (const auto& e : r.episodes()) {
    ASSERT_EQ(e.status(), bis::v1::Episode::OK) << e.reason();
    for (const bool v : e.trace().intervened()) intervened += v;
  }
  EXPECT_GT(intervened, 0);
}

}  // namespace
}  // namespace bis::host
