// Disturbances as experiment dimensions: the configurations an
// experiment's disturbance axes make, their ids, labels and merges, and the
// bis run and bis sweep command lines, with worker processes and shards.
#include <gtest/gtest.h>

#include <fstream>
#include <set>
#include <string>
#include <vector>

#include "experiment/experiment_plan.h"
#include "io/proto_io.h"
#include "loader/plugin_registry.h"
#include "report/config_labels.h"
#include "report/report_data.h"
#include "results/provenance.h"
#include "results/result_merge.h"
#include "run/run_plan.h"
#include "sim/disturbances.h"
#include "support/command.hpp"

namespace bis::host {
namespace {

TEST(DisturbancePlan, AxesMultiplyConfigurationsAndShareCommonNoise) {
  PluginRegistry registry;
  registry.load_directory(std::string(BIS_BUILD_DIR) + "/lib/bis/plugins");
  bis::v1::Experiment e;
  e.set_name("disturbed");
  e.set_scenarios(std::string(BIS_SOURCE_DIR) + "/scenarios/smoke");
  e.add_robots()->set_plugin("ball3d");
  e.add_controllers()->set_plugin("ssa");
  e.add_controllers()->set_plugin("pfm");
  e.mutable_options()->mutable_disturbances()->set_actuator_lag(0.1);
  auto* axis = e.add_disturbances();
  axis->set_name("measurement_delay_frames");
  axis->add_values(0);
  axis->add_values(2);
  const RunPlan plan = plan_experiment(e, "x.experiment", registry);
  ASSERT_EQ(plan.configs.size(), 4u);
  EXPECT_EQ(configuration_id(plan.configs[0]),
            "ball3d/ssa/disturb{actuator_lag=0.1}");
  EXPECT_EQ(configuration_id(plan.configs[1]),
            "ball3d/ssa/disturb{measurement_delay_frames=2,actuator_lag=0.1}");
  EXPECT_EQ(configuration_id(plan.configs[3]),
            "ball3d/pfm/disturb{measurement_delay_frames=2,actuator_lag=0.1}");
  // Common random numbers: every configuration's episode k has one seed, and
  // each runs with its own disturbances.
  const size_t per = episodes_per_configuration(plan);
  for (size_t c = 1; c < 4; ++c)
    EXPECT_EQ(episode_request(plan, c * per).seed,
              episode_request(plan, 0).seed);
  EXPECT_EQ(episode_request(plan, per).options.disturbances,
            plan.configs[1].disturbances);
  // A bad axis names the file and the field.
  axis->set_name("measurement_delay_frame");
  try {
    plan_experiment(e, "x.experiment", registry);
    FAIL() << "an unknown disturbance was accepted";
  } catch (const std::exception& err) {
    EXPECT_EQ(std::string(err.what()),
              "x.experiment: disturbances[0].name: unknown disturbance "
              "'measurement_delay_frame'; did you mean "
              "'measurement_delay_frames'?");
  }
}

// A swept disturbance is part of a configuration's identity: its label in
// reports, and what bis merge accepts (distinct ids) or refuses (the same).
TEST(DisturbancePlan, DisturbancesKeyLabelsAndMerges) {
  PluginRegistry registry;
  registry.load_directory(std::string(BIS_BUILD_DIR) + "/lib/bis/plugins");
  RunPlan plan;
  ConfigSpec c;
  c.robot = &registry.get("ball3d", BIS_KIND_ROBOT);
  c.controller = &registry.get("ssa", BIS_KIND_CONTROLLER);
  plan.configs.push_back(c);
  c.disturbances.measurement_delay_frames = 2;
  plan.configs.push_back(c);
  const auto both = result_skeleton(plan);
  EXPECT_EQ(short_labels(both), (std::vector<std::string>{
                                    "ssa", "ssa{measurement_delay_frames=2}"}));
  RunPlan first, second;
  first.configs = {plan.configs[0]};
  second.configs = {plan.configs[1]};
  auto merged = result_skeleton(first);
  append_configurations(&merged, result_skeleton(second), "second");
  ASSERT_EQ(merged.configurations_size(), 2);
  EXPECT_EQ(merged.configurations(1).disturbances().measurement_delay_frames(),
            2u);
  EXPECT_THROW(append_configurations(&merged, result_skeleton(second), "again"),
               std::exception);
}

// An experiment file with disturbance axes, swept whole and in shards:
// the merged shards are the whole sweep, and its configurations carry their
// disturbances.
TEST(DisturbanceCli, SweptAxesShardAndMergeLikeAnyGrid) {
  const std::string dir = bis::testing::scratch_dir("disturbance_sweep");
  const std::string experiment = dir + "/disturbed.experiment";
  std::ofstream(experiment)
      << "name: \"disturbed\"\nscenarios: \"" << BIS_SOURCE_DIR
      << "/scenarios/smoke\"\nrobots { plugin: \"ball3d\" }\n"
      << "controllers { plugin: \"ssa\" }\n"
      << "options { disturbances { measurement_noise_scale: 2 } }\n"
      << "disturbances { name: \"control_delay_frames\" values: [0, 3] }\n"
      << "disturbances { name: \"dropout_probability\" values: [0, 0.3] }\n";
  const auto whole =
      bis::testing::run_bis("sweep --quiet --experiment=" + experiment +
                            " --out=" + dir + "/whole.binpb");
  ASSERT_EQ(whole.exit_code, 0) << whole.output;
  for (int i = 0; i < 2; ++i) {
    const auto r = bis::testing::run_bis(
        "sweep --quiet --experiment=" + experiment +
        " --shard=" + std::to_string(i) + "/2 --out=" + dir + "/part" +
        std::to_string(i) + ".binpb");
    ASSERT_EQ(r.exit_code, 0) << r.output;
  }
  const auto m =
      bis::testing::run_bis("merge " + dir + "/part1.binpb " + dir +
                            "/part0.binpb --out=" + dir + "/merged.binpb");
  ASSERT_EQ(m.exit_code, 0) << m.output;
  bis::v1::ResultFile a, b;
  read_proto(dir + "/whole.binpb", &a);
  read_proto(dir + "/merged.binpb", &b);
  EXPECT_EQ(serialize_deterministic(deterministic_content(a)),
            serialize_deterministic(deterministic_content(b)));
  ASSERT_EQ(a.configurations_size(), 4);
  EXPECT_EQ(a.configurations(3).id(),
            "ball3d/ssa/disturb{measurement_noise_scale=2,"
            "dropout_probability=0.3,control_delay_frames=3}");
  EXPECT_EQ(a.configurations(0).disturbances().measurement_noise_scale(), 2);
  // Each point ran with its own disturbances: no two agree.
  std::set<std::string> metrics;
  for (int c = 0; c < 4; ++c)
    metrics.insert(serialize_deterministic(a.aggregates(c).mean()));
  EXPECT_EQ(metrics.size(), 4u);
}

TEST(DisturbanceCli, RunRecordsItsDisturbancesAndRefusesBadOnes) {
  const std::string dir = bis::testing::scratch_dir("disturbance_cli");
  const auto ok = bis::testing::run_bis(
      "run --robot=ball3d --controller=ssa --force "
      "--disturbance=dropout_probability=0.2 "
      "--disturbance=control_delay_frames=1 --out=" +
      dir + "/run.binpb");
  ASSERT_EQ(ok.exit_code, 0) << ok.output;
  bis::v1::ResultFile r;
  read_proto(dir + "/run.binpb", &r);
  ASSERT_EQ(r.configurations_size(), 1);
  EXPECT_EQ(r.configurations(0).id(),
            "ball3d/ssa/disturb{dropout_probability=0.2,"
            "control_delay_frames=1}");
  EXPECT_EQ(r.configurations(0).disturbances().control_delay_frames(), 1u);
  // Worker processes run the same disturbed episodes (they rebuild the
  // configuration from Configuration.disturbances), and those differ from
  // undisturbed ones.
  for (const std::string& run : {"isolated", "plain"}) {
    const auto r = bis::testing::run_bis(
        "run --robot=ball3d --controller=ssa --force --out=" + dir + "/" + run +
        ".binpb" +
        (run == "isolated" ? " --isolate --disturbance=dropout_probability=0.2 "
                             "--disturbance=control_delay_frames=1"
                           : ""));
    ASSERT_EQ(r.exit_code, 0) << r.output;
  }
  bis::v1::ResultFile isolated, plain;
  read_proto(dir + "/isolated.binpb", &isolated);
  read_proto(dir + "/plain.binpb", &plain);
  ASSERT_EQ(isolated.episodes_size(), r.episodes_size());
  for (int i = 0; i < r.episodes_size(); ++i) {
    EXPECT_EQ(serialize_deterministic(isolated.episodes(i).metrics()),
              serialize_deterministic(r.episodes(i).metrics()));
    EXPECT_NE(serialize_deterministic(plain.episodes(i).metrics()),
              serialize_deterministic(r.episodes(i).metrics()));
  }
  // Reports and replays re-simulate a disturbed configuration with its
  // disturbances: the episode is the stored one.
  PluginRegistry registry;
  registry.load_directory(std::string(BIS_BUILD_DIR) + "/lib/bis/plugins");
  const std::string name = r.episodes(0).scenario();
  const LoadedScenario scenario = locate_scenario(
      r, name, std::string(BIS_SOURCE_DIR) + "/scenarios/smoke", "");
  const bis::v1::Episode again = resimulate(r, 0, scenario, registry);
  EXPECT_EQ(serialize_deterministic(again.metrics()),
            serialize_deterministic(find_episode(r, 0, name)->metrics()));
  const auto bad = bis::testing::run_bis(
      "run --robot=ball3d --controller=ssa --disturbance=dropout=0.2 --out=" +
      dir + "/bad.binpb");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.output.find("--disturbance: unknown disturbance 'dropout'"),
            std::string::npos)
      << bad.output;
}

}  // namespace
}  // namespace bis::host
