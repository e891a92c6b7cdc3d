// bis generate: a scenario set with the original benchmark's distribution,
// optionally with several humans and static obstacles, optionally scaled.
#include <gflags/gflags.h>

#include <cstdio>
#include <filesystem>

#include "command.h"
#include "io/proto_io.h"
#include "loader/plugin_registry.h"
#include "scenario/generator.h"
#include "scenario/scale.h"
#include "summary.h"

DECLARE_string(plugins);
DEFINE_uint32(count, 40, "Number of scenarios (1 to 100000)");
DEFINE_double(seconds, 30, "Length of each scenario in seconds");
DEFINE_double(fps, 20, "Frames per second");
DEFINE_uint64(seed, 1, "Seed of the set (each scenario derives its own)");
DEFINE_int32(humans, 1,
             "Number of HUMAN agents, each with a recorded motion (with more "
             "than one, or with obstacles, they avoid each other and the "
             "obstacles); 1 to 32 together with --obstacles");
DEFINE_int32(obstacles, 0,
             "Number of static obstacles: capsule pillars and boxes, "
             "alternately, placed at random clear of the robots' bases and "
             "starts and the humans' starts; every goal stays 2.5 m from "
             "them");
DEFINE_double(scale, 1,
              "Factor (> 0) on every length of each generated scenario, about "
              "the world origin: goals, the humans' recorded motion and "
              "radii, obstacles and the measurement noise (times and frames "
              "unchanged; 0.1 makes the paper's world the size of a real "
              "arm's reach); 1 writes the unscaled set");
DECLARE_string(out);
DECLARE_string(format);

namespace bis::tools {

int run_generate(const std::vector<std::string>& args) {
  const std::string out = FLAGS_out;
  if (FLAGS_format.empty()) FLAGS_format = "binary";
  if (!args.empty()) {
    std::fprintf(stderr, "bis generate: unexpected argument '%s'\n",
                 args[0].c_str());
    return kExitUsage;
  }
  if (out.empty()) {
    std::fprintf(stderr, "bis generate: --out: expected an output folder\n");
    return kExitUsage;
  }
  if (FLAGS_count == 0 || !(FLAGS_seconds > 0) || !(FLAGS_fps > 0)) {
    std::fprintf(stderr,
                 "bis generate: --count, --seconds and --fps must be > 0\n");
    return kExitUsage;
  }
  // Bounds that keep a typo from filling the disk or the memory (a set is
  // generated whole before it is written).
  if (FLAGS_count > 100000) {
    std::fprintf(stderr,
                 "bis generate: --count: expected 1 to 100000, got %u\n",
                 FLAGS_count);
    return kExitUsage;
  }
  if (!(FLAGS_seconds * FLAGS_fps <= 100000)) {
    std::fprintf(stderr,
                 "bis generate: --seconds, --fps: expected at most 100000 "
                 "frames per scenario (seconds x fps), got %g\n",
                 FLAGS_seconds * FLAGS_fps);
    return kExitUsage;
  }
  if (FLAGS_humans < 0 || FLAGS_obstacles < 0) {
    std::fprintf(stderr, "bis generate: --%s: expected a number >= 0, got %d\n",
                 FLAGS_humans < 0 ? "humans" : "obstacles",
                 FLAGS_humans < 0 ? FLAGS_humans : FLAGS_obstacles);
    return kExitUsage;
  }
  try {
    host::check_scale_factor(FLAGS_scale);
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "bis generate: %s\n", e.what());
    return kExitUsage;
  }
  host::GeneratorOptions o;
  o.count = FLAGS_count;
  o.seconds = FLAGS_seconds;
  o.fps = FLAGS_fps;
  o.seed = FLAGS_seed;
  o.humans = static_cast<uint32_t>(FLAGS_humans);
  o.obstacles = static_cast<uint32_t>(FLAGS_obstacles);
  try {
    host::check_generator_options(o);
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "bis generate: %s\n", e.what());
    return kExitUsage;
  }
  const char* ext;
  if (FLAGS_format == "binary") {
    ext = ".binpb";
  } else if (FLAGS_format == "text") {
    ext = ".txtpb";
  } else {
    std::fprintf(stderr, "bis generate: --format: expected binary or text\n");
    return kExitUsage;
  }
  try {
    const auto registry = host::load_plugins(FLAGS_plugins);
    Progress progress("generate");
    std::vector<bis::v1::Scenario> scenarios;
    for (uint32_t i = 0; i < o.count; ++i) {
      scenarios.push_back(host::generate_scenario(registry, o, i));
      if (FLAGS_scale != 1) {
        scenarios.back().set_source("bis generate");
        host::scale_scenario(&scenarios.back(), FLAGS_scale);
      }
      progress.update(i + 1, o.count);
    }
    progress.finish();
    // Check every target first, so a refusal writes nothing.
    for (const auto& s : scenarios) {
      const auto path = std::filesystem::path(out) / (s.name() + ext);
      if (std::filesystem::exists(path))
        throw host::FileError(path.string() +
                              ": already exists (remove the folder first)");
    }
    for (const auto& s : scenarios)
      host::write_proto(std::filesystem::path(out) / (s.name() + ext), s,
                        false);
    std::printf("wrote %u scenarios of %u frames to %s\n", o.count,
                scenarios.front().frame_count(), out.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bis generate: %s\n", e.what());
    return kExitUsage;
  }
  return kExitOk;
}

}  // namespace bis::tools
