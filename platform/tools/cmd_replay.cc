// bis replay: one episode as an animated, offline HTML page.
#include <gflags/gflags.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstdlib>

#include "command.h"
#include "io/proto_io.h"
#include "loader/plugin_registry.h"
#include "report/config_labels.h"
#include "report/replay_page.h"
#include "report/report_data.h"
#include "results/result_format.h"

DECLARE_string(plugins);
DECLARE_string(out);
DECLARE_bool(force);
DECLARE_string(scenarios);
DEFINE_string(episode, "0",
              "The episode: its index in the result's episode list, or a "
              "scenario name (then --configuration picks among them)");
DEFINE_string(configuration, "",
              "With a scenario name in --episode: the configuration's index "
              "or id (default: the first with that scenario)");

namespace bis::tools {
namespace {

bool is_index(const std::string& s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](unsigned char c) {
    return std::isdigit(c) != 0;
  });
}

// The index `text` (all digits) if below `count`, else -1; an index too
// long for any integer type is out of range too (std::stoul would throw a
// bare "stoul").
long long index_below(const std::string& text, int count) {
  errno = 0;
  const unsigned long long k = std::strtoull(text.c_str(), nullptr, 10);
  if (errno == ERANGE || k >= static_cast<unsigned long long>(count)) return -1;
  return static_cast<long long>(k);
}

int find_configuration(const bis::v1::ResultFile& result,
                       const std::string& key) {
  if (is_index(key)) {
    const long long c = index_below(key, result.configurations_size());
    if (c < 0)
      throw host::AnalysisError(
          "--configuration: index " + key + " out of range (the result has " +
          std::to_string(result.configurations_size()) + ")");
    return static_cast<int>(c);
  }
  for (int c = 0; c < result.configurations_size(); ++c)
    if (result.configurations(c).id() == key) return c;
  throw host::AnalysisError("--configuration: no configuration '" + key + "'");
}

const bis::v1::Episode& select_episode(const bis::v1::ResultFile& result) {
  if (is_index(FLAGS_episode)) {
    const long long k = index_below(FLAGS_episode, result.episodes_size());
    if (k < 0)
      throw host::AnalysisError("--episode: index " + FLAGS_episode +
                                " out of range (the result has " +
                                std::to_string(result.episodes_size()) +
                                " episodes)");
    return result.episodes(static_cast<int>(k));
  }
  const int wanted = FLAGS_configuration.empty()
                         ? -1
                         : find_configuration(result, FLAGS_configuration);
  for (const auto& e : result.episodes())
    if (e.scenario() == FLAGS_episode &&
        (wanted < 0 || static_cast<int>(e.configuration()) == wanted))
      return e;
  throw host::AnalysisError("--episode: no episode of scenario '" +
                            FLAGS_episode + "'" +
                            (wanted < 0 ? "" : " with that configuration"));
}

}  // namespace

int run_replay(const std::vector<std::string>& args) {
  if (args.size() != 1 || FLAGS_out.empty()) {
    std::fprintf(stderr,
                 "bis replay: expected RESULT and --out=FILE.html "
                 "(--episode picks the episode)\n");
    return kExitUsage;
  }
  try {
    bis::v1::ResultFile result;
    host::read_result(args[0], &result);
    const bis::v1::Episode& stored = select_episode(result);
    const int c = static_cast<int>(stored.configuration());
    if (c >= result.configurations_size())
      throw host::AnalysisError("episodes: configuration index " +
                                std::to_string(c) + " out of range");
    const auto registry = host::load_plugins(FLAGS_plugins);
    const auto& configuration = result.configurations(c);
    const host::ConfigSpec spec = host::config_spec(configuration, registry);
    // The scenario gives the frame period; without a trace it is needed to
    // run the episode again.
    double dt = 0.05;
    // The goal tolerance drawn: the scenario's (scaled by its length_scale).
    host::EpisodeOptions lengths;
    bis::v1::Episode traced;
    const bis::v1::Episode* episode = &stored;
    try {
      // Only the scenario file it was run on (by content hash) will do.
      const host::LoadedScenario scenario = host::locate_scenario(
          result, stored.scenario(), FLAGS_scenarios, bundled_scenarios_dir());
      dt = scenario.scenario.frame_period();
      lengths = host::scaled_for(scenario.scenario, lengths);
      if (!stored.has_trace()) {
        traced = host::resimulate(result, c, scenario, registry);
        episode = &traced;
        std::fprintf(stderr, "re-simulated %s on %s with its trace\n",
                     configuration.id().c_str(), stored.scenario().c_str());
      }
    } catch (const host::FileError& e) {
      // A stored trace needs no re-simulation, only the frame period.
      if (!stored.has_trace()) throw;
      std::fprintf(stderr,
                   "note: %s; drawing the stored trace with %g s frames and "
                   "the unscaled world's lengths\n",
                   e.what(), dt);
    }
    // The heading names the parameters that tell this configuration from
    // the others of its method; the full id is under it.
    const std::string label = host::short_labels(result)[c];
    auto data = host::replay_data(
        spec, *episode, dt,
        configuration.robot() + "/" + label + " on " + stored.scenario(),
        lengths);
    data.configuration = configuration.id();
    host::write_text_file(FLAGS_out, host::replay_html(data), FLAGS_force);
    std::printf("replay: %s (%d frames)\n", FLAGS_out.c_str(), data.frames);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bis replay: %s\n", e.what());
    return kExitUsage;
  }
  return kExitOk;
}

}  // namespace bis::tools
