// Faulty plugins: every fault class inside one sweep. A controller that
// returns NaN or Inf, a made-up status or throws fails only its own episodes
// (FAILED with the reason); one that segfaults, aborts or never returns is
// contained by the worker processes (CRASHED with the signal, TIMEOUT). The
// sweep completes and every other episode equals a run without the faulty
// plugins.
#include <gtest/gtest.h>

#include <fstream>
#include <map>

#include "bis/result.pb.h"
#include "io/proto_io.h"
#include "support/command.hpp"

namespace bis::host {
namespace {

using bis::testing::run_bis;
using bis::testing::scratch_dir;

const std::string kSmoke = std::string(BIS_SOURCE_DIR) + "/scenarios/smoke";

std::string fixture(const std::string& name) {
  return std::string(BIS_FIXTURE_DIR) + "/fixture_" + name + ".so";
}

const std::vector<std::string> kFaults = {
    "fault_nan",      "fault_inf",   "fault_status", "fault_throw",
    "fault_segfault", "fault_abort", "fault_loop"};

// An experiment over the smoke scenarios: ball2d with none, ssa and the
// given extra controllers.
std::string write_experiment(const std::string& path,
                             const std::vector<std::string>& extra) {
  std::ofstream out(path);
  out << "name: \"faults\"\nscenarios: \"" << kSmoke << "\"\n"
      << "robots { plugin: \"ball2d\" }\n"
      << "controllers { plugin: \"none\" }\n"
      << "controllers { plugin: \"ssa\" grid { name: \"eta\" values: [2] } "
         "}\n";
  for (const auto& c : extra)
    out << "controllers { plugin: \"" << c << "\" }\n";
  return path;
}

std::string plugin_list(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ",") + fixture(n);
  return out;
}

// Episodes by "configuration id|scenario", timing cleared.
std::map<std::string, bis::v1::Episode> episodes_by_key(
    const bis::v1::ResultFile& r) {
  std::map<std::string, bis::v1::Episode> out;
  for (auto e : r.episodes()) {
    e.clear_timing();
    out[r.configurations(e.configuration()).id() + "|" + e.scenario()] = e;
  }
  return out;
}

const std::map<std::string, std::pair<bis::v1::Episode::Status, std::string>>
    kExpected = {
        {"fault_nan",
         {bis::v1::Episode::FAILED,
          "controller 'fault_nan' compute_control returned a non-finite u[0]"}},
        {"fault_inf",
         {bis::v1::Episode::FAILED,
          "controller 'fault_inf' compute_control returned a non-finite u[1]"}},
        {"fault_status",
         {bis::v1::Episode::FAILED,
          "controller 'fault_status' compute_control failed (unknown status "
          "42): made-up status"}},
        {"fault_throw",
         {bis::v1::Episode::FAILED,
          "controller 'fault_throw' compute_control failed (internal): "
          "fixture: deliberate exception"}},
        {"fault_segfault",
         {bis::v1::Episode::CRASHED, "killed by signal 11 (SIGSEGV)"}},
        {"fault_abort",
         {bis::v1::Episode::CRASHED, "killed by signal 6 (SIGABRT)"}},
        {"fault_loop",
         {bis::v1::Episode::TIMEOUT,
          "exceeded the time limit of 1 s per episode (worker killed)"}},
};

void expect_faults_contained(const bis::v1::ResultFile& faulty,
                             const bis::v1::ResultFile& clean,
                             const std::vector<std::string>& faults) {
  ASSERT_EQ(faulty.configurations_size(), 2 + static_cast<int>(faults.size()));
  ASSERT_EQ(faulty.episodes_size(), faulty.configurations_size() * 4);
  for (const auto& e : faulty.episodes()) {
    const auto& cfg = faulty.configurations(e.configuration());
    const auto it = kExpected.find(cfg.controller());
    if (it == kExpected.end()) {
      EXPECT_EQ(e.status(), bis::v1::Episode::OK) << cfg.id() << e.reason();
      continue;
    }
    EXPECT_EQ(bis::v1::Episode::Status_Name(e.status()),
              bis::v1::Episode::Status_Name(it->second.first))
        << cfg.id() << " " << e.scenario();
    EXPECT_EQ(e.reason(), it->second.second) << cfg.id();
    EXPECT_FALSE(e.has_metrics()) << cfg.id();
    EXPECT_EQ(faulty.aggregates(e.configuration()).failed(), 4u) << cfg.id();
  }
  // Every other episode and aggregate equals the run without faulty plugins.
  const auto a = episodes_by_key(faulty), b = episodes_by_key(clean);
  ASSERT_EQ(b.size(), 8u);
  for (const auto& [key, episode] : b) {
    ASSERT_TRUE(a.count(key)) << key;
    EXPECT_EQ(serialize_deterministic(a.at(key)),
              serialize_deterministic(episode))
        << key;
  }
  for (int c = 0; c < 2; ++c) {
    EXPECT_EQ(faulty.configurations(c).id(), clean.configurations(c).id());
    EXPECT_EQ(serialize_deterministic(faulty.aggregates(c)),
              serialize_deterministic(clean.aggregates(c)));
  }
}

bis::v1::ResultFile clean_run(const std::string& dir) {
  const std::string exp = write_experiment(dir + "/clean.experiment", {});
  const auto r = run_bis("sweep --quiet --experiment=" + exp + " --out=" + dir +
                         "/clean.binpb");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  bis::v1::ResultFile clean;
  read_proto(dir + "/clean.binpb", &clean);
  return clean;
}

TEST(Faults, EveryFaultClassInOneIsolatedSweep) {
  const std::string dir = scratch_dir("faults_isolated");
  const std::string exp = write_experiment(dir + "/faults.experiment", kFaults);
  // --plugins implies --isolate.
  const auto r = run_bis(
      "sweep --quiet --jobs=2 --episode_timeout=1s "
      "--experiment=" +
      exp + " --plugins=" + plugin_list(kFaults) + " --out=" + dir +
      "/faults.binpb");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("bis sweep: 16 FAILED, 8 CRASHED, 4 TIMEOUT "
                          "episodes (reasons in the result)"),
            std::string::npos)
      << r.output;
  bis::v1::ResultFile faulty;
  read_proto(dir + "/faults.binpb", &faulty);
  expect_faults_contained(faulty, clean_run(dir), kFaults);
}

TEST(Faults, InProcessFaultsFailOnlyTheirEpisodes) {
  const std::string dir = scratch_dir("faults_in_process");
  const std::vector<std::string> faults = {"fault_nan", "fault_inf",
                                           "fault_status", "fault_throw"};
  const std::string exp = write_experiment(dir + "/faults.experiment", faults);
  const auto r = run_bis(
      "sweep --quiet --jobs=2 --noisolate --experiment=" + exp +
      " --plugins=" + plugin_list(faults) + " --out=" + dir + "/faults.binpb");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  bis::v1::ResultFile faulty;
  read_proto(dir + "/faults.binpb", &faulty);
  expect_faults_contained(faulty, clean_run(dir), faults);
}

TEST(Faults, IsolatedRunEqualsInProcessRun) {
  const std::string dir = scratch_dir("faults_same_content");
  const std::string exp = write_experiment(dir + "/e.experiment", {});
  for (const char* mode : {"isolate", "noisolate"}) {
    const auto r = run_bis("sweep --quiet --jobs=2 --" + std::string(mode) +
                           " --experiment=" + exp + " --out=" + dir + "/" +
                           mode + ".binpb");
    ASSERT_EQ(r.exit_code, 0) << r.output;
  }
  const auto d = run_bis("diff --rtol=0 --atol=0 " + dir + "/isolate.binpb " +
                         dir + "/noisolate.binpb");
  EXPECT_EQ(d.exit_code, 0) << d.output;
}

TEST(Faults, RunIsolatesACrashingController) {
  const std::string dir = scratch_dir("faults_run");
  const auto r = run_bis(
      "run --robot=ball2d --controller=fault_segfault "
      "--scenario=" +
      kSmoke + "/scenario_000.txtpb --plugins=" + fixture("fault_segfault") +
      " --out=" + dir + "/run.binpb");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  bis::v1::ResultFile result;
  read_proto(dir + "/run.binpb", &result);
  ASSERT_EQ(result.episodes_size(), 1);
  EXPECT_EQ(result.episodes(0).status(), bis::v1::Episode::CRASHED);
  EXPECT_EQ(result.episodes(0).reason(), "killed by signal 11 (SIGSEGV)");
}

TEST(Faults, BadTimeoutIsRejected) {
  const std::string dir = scratch_dir("faults_timeout_flag");
  const auto r =
      run_bis("sweep --episode_timeout=soon --experiment=" +
              std::string(BIS_SOURCE_DIR) +
              "/scenarios/smoke.experiment --out=" + dir + "/x.binpb");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.output,
            "bis sweep: --episode_timeout: expected a duration from 1ms to "
            "1000000s such as 60s, 500ms or 2m, got 'soon'\n");
}

}  // namespace
}  // namespace bis::host
