// Result files as CSV and JSON tables: columns, quoting, exact numbers, and
// `bis export` writing to stdout or atomically to --out.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "export/result_table.h"
#include "export/table_format.h"
#include "host/result_fixture.hpp"
#include "io/json.h"
#include "io/proto_io.h"
#include "results/result_format.h"
#include "support/command.hpp"
#include "support/text.hpp"

namespace bis::host {
namespace {

namespace fs = std::filesystem;

const char* const kEpisodeHeader =
    "configuration,robot,controller,controller_label,robot_param:radius,"
    "param:d_min,param:eta,param:form,scenario,replication,seed,status,"
    "reason,"
    "efficiency,collisions,safety,nearest_distance,intervention_fraction,"
    "mean_correction,infeasible_frames,robot_goals,human_goals,"
    "collision_frames";

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream in(text);
  std::string line;
  while (std::getline(in, line)) out.push_back(line);
  return out;
}

TEST(ExportCsv, HeaderAndRows) {
  const auto lines = lines_of(to_csv(episode_table(bis::test::small_result())));
  ASSERT_EQ(lines.size(), 7u);
  EXPECT_EQ(lines[0], kEpisodeHeader);
  // The id holds a comma, so it is quoted; absent parameters are empty.
  EXPECT_EQ(
      lines[1],
      "\"ball3d/ssa{d_min=2,eta=1}\",ball3d,ssa,ssa,,2,1,,s000,0,1000,OK,,"
      "10,0,-0.1,1.25,0,0,0,0,0,0");
  // Shortest round-trip form of -0.1 * 3.
  EXPECT_EQ(
      lines[3],
      "\"ball3d/ssa{d_min=2,eta=1}\",ball3d,ssa,ssa,,2,1,,s002,0,1002,OK,,"
      "12,1,-0.30000000000000004,1.25,0,0,0,0,0,0");
  // Inner quotes doubled; a choice parameter is its name.
  EXPECT_EQ(lines[4],
            "ball3d/bfm{form=zeroing_barrier},ball3d,bfm,\"bfm \"\"zb\"\"\","
            "0.5,,,zeroing_barrier,s000,0,1010,OK,,11,0,-0.1,2.25,0,0,0,0,0,0");
}

TEST(ExportCsv, AggregateTable) {
  const auto lines =
      lines_of(to_csv(aggregate_table(bis::test::small_result())));
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[0].substr(0, lines[0].find(",efficiency")),
            "configuration,robot,controller,controller_label,"
            "robot_param:radius,param:d_min,param:eta,param:form,episodes,"
            "failed");
  EXPECT_EQ(lines[1].rfind("\"ball3d/ssa{d_min=2,eta=1}\",ball3d,ssa,ssa,,2,"
                           "1,,3,0,11,",
                           0),
            0u)
      << lines[1];
}

TEST(ExportCsv, QuotingAndNonFiniteNumbers) {
  Table t;
  t.columns = {"a", "b,c"};
  t.rows = {
      {std::string("x\ny"), std::numeric_limits<double>::infinity()},
      {std::string(" pad"), Cell{}},
      {std::string("plain"), static_cast<uint64_t>(18446744073709551615u)}};
  EXPECT_EQ(to_csv(t),
            "a,\"b,c\"\n\"x\ny\",inf\n\" pad\",\nplain,18446744073709551615\n");
}

TEST(ExportJson, ParsesAsAnArrayOfObjects) {
  const auto result = bis::test::small_result();
  const std::string text = to_json(episode_table(result));
  const Json rows = Json::parse(text);  // throws on invalid JSON
  ASSERT_TRUE(rows.is_array());
  ASSERT_EQ(rows.size(), 6u);
  const Json& first = rows[0];
  ASSERT_EQ(first.size(), 23u);
  EXPECT_EQ(first.begin().key(), "configuration");
  EXPECT_EQ(first.begin().value(), "ball3d/ssa{d_min=2,eta=1}");
  EXPECT_EQ(rows[0].at("param:eta").get<double>(), 1);
  EXPECT_TRUE(rows[0].at("robot_param:radius").is_null());
  EXPECT_EQ(rows[3].at("controller_label"), "bfm \"zb\"");
  EXPECT_EQ(rows[3].at("seed").get<uint64_t>(), 1010u);
  // Numbers come back bit for bit.
  for (int i = 0; i < 6; ++i)
    EXPECT_EQ(rows[i].at("safety").get<double>(),
              result.episodes(i).metrics().safety());
  // One row per line.
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 8);
  EXPECT_EQ(to_json(Table{{"a"}, {}}), "[]\n");
}

TEST(ExportJson, NonFiniteNumbersAndEscapes) {
  Table t;
  t.columns = {"x", "s"};
  t.rows = {
      {std::numeric_limits<double>::quiet_NaN(), std::string("a\tb\x01")}};
  EXPECT_EQ(to_json(t), "[\n{\"x\":\"nan\",\"s\":\"a\\tb\\u0001\"}\n]\n");
  // Integral values print without a fraction, others in their shortest
  // round-trip form; -0 keeps its sign.
  t.columns = {"a", "b", "c", "d"};
  t.rows = {{3.0, 0.1, -0.0, 1e300}};
  EXPECT_EQ(to_json(t), "[\n{\"a\":3,\"b\":0.1,\"c\":-0.0,\"d\":1e+300}\n]\n");
}

TEST(ExportTable, BadConfigurationIndexNamesTheField) {
  auto r = bis::test::small_result();
  r.mutable_episodes(5)->set_configuration(2);
  try {
    episode_table(r);
    FAIL() << "expected ExportError";
  } catch (const ExportError& e) {
    EXPECT_EQ(std::string(e.what()),
              "episodes[5].configuration: 2 is out of range (2 "
              "configurations)");
  }
}

using bis::testing::run_bis;

std::string slurp(const fs::path& path) {
  return bis::testing::read_file(path.string());
}

TEST(ExportCli, StdoutOutAndForce) {
  const fs::path dir = fs::temp_directory_path() /
                       ("bis_export_cli_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const auto result = bis::test::small_result();
  const fs::path in = dir / "r.binpb";
  write_result(in, result, true);

  auto out = run_bis("export " + in.string());
  EXPECT_EQ(out.exit_code, 0) << out.output;
  EXPECT_EQ(out.output, to_csv(episode_table(result)));

  const fs::path json = dir / "r.json";
  out = run_bis("export " + in.string() +
                " --format=json --table=aggregates --out=" + json.string());
  EXPECT_EQ(out.exit_code, 0) << out.output;
  EXPECT_EQ(out.output, "");
  EXPECT_EQ(slurp(json), to_json(aggregate_table(result)));

  out = run_bis("export " + in.string() + " --out=" + json.string());
  EXPECT_EQ(out.exit_code, 2);
  EXPECT_EQ(out.output, "bis export: " + json.string() +
                            ": already exists (pass --force to replace it)\n");
  EXPECT_EQ(slurp(json), to_json(aggregate_table(result))) << "untouched";
  out = run_bis("export " + in.string() + " --force --out=" + json.string());
  EXPECT_EQ(out.exit_code, 0) << out.output;
  EXPECT_EQ(slurp(json), to_csv(episode_table(result)));

  out = run_bis("export " + in.string() + " --format=xml");
  EXPECT_EQ(out.exit_code, 2);
  EXPECT_EQ(out.output,
            "bis export: --format: expected csv or json, got 'xml'\n");
  out = run_bis("export " + (dir / "missing.binpb").string());
  EXPECT_EQ(out.exit_code, 2);
  EXPECT_NE(out.output.find("missing.binpb: no such file"), std::string::npos);
  fs::remove_all(dir);
}

// The uncertainty tables carry what analyze_uncertainty computes, cell for
// cell, and their means are the aggregates' means.
TEST(ExportUncertainty, IntervalAndMethodTablesCarryTheBootstrap) {
  const auto result = bis::test::small_result();
  const Table intervals = interval_table(result);
  ASSERT_EQ(intervals.rows.size(), 2u);
  const auto column = [](const Table& t, const std::string& name) {
    const auto it = std::find(t.columns.begin(), t.columns.end(), name);
    EXPECT_NE(it, t.columns.end()) << name;
    return static_cast<size_t>(it - t.columns.begin());
  };
  for (size_t i = 0; i < 2; ++i) {
    const auto& row = intervals.rows[i];
    const double mean = std::get<double>(row[column(intervals, "efficiency")]);
    EXPECT_DOUBLE_EQ(mean, result.aggregates(i).mean().efficiency());
    EXPECT_LE(std::get<double>(row[column(intervals, "efficiency_lo")]), mean);
    EXPECT_GE(std::get<double>(row[column(intervals, "efficiency_hi")]), mean);
  }
  const Table methods = method_table(result);
  ASSERT_EQ(methods.rows.size(), 2u);  // ssa and bfm "zb" on ball3d
  const auto samples = model_samples(result);
  ASSERT_EQ(samples.size(), 1u);
  const ModelUncertainty u = analyze_uncertainty(samples[0]);
  for (size_t m = 0; m < 2; ++m) {
    const auto& row = methods.rows[m];
    EXPECT_EQ(std::get<std::string>(row[column(methods, "method")]),
              u.methods[m].method);
    EXPECT_EQ(std::get<double>(row[column(methods, "p_best")]),
              u.methods[m].p_best);
    EXPECT_EQ(std::get<double>(row[column(methods, "p_null")]),
              u.methods[m].p_null);
    for (size_t b = 0; b < 2; ++b)
      EXPECT_EQ(
          std::get<double>(
              row[column(methods, "p_improvement:" + u.methods[b].method)]),
          u.p_improvement[m][b]);
  }
  // ssa collides in one of three scenarios: never below 0.05 per episode in
  // any resample that draws it, so its score is null with P(null) > 0.
  EXPECT_TRUE(std::holds_alternative<std::monostate>(
      methods.rows[0][column(methods, "score")]));
}

}  // namespace
}  // namespace bis::host
