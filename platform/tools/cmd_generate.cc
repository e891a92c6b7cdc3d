// bis generate: a scenario set with the original benchmark's distribution,
// optionally with several humans and static obstacles, optionally scaled.
#include <gflags/gflags.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "command.h"
#include "io/proto_io.h"
#include "loader/plugin_registry.h"
#include "scenario/generator.h"
#include "scenario/scale.h"
#include "scenario/scenario_set.h"
#include "summary.h"

DECLARE_string(plugins);
DEFINE_uint32(count, 40, "Number of scenarios (1 to 100000)");
DEFINE_double(seconds, 30,
              "Length of each scenario in seconds (> 0, at most 360000 "
              "frames at --fps)");
DEFINE_double(fps, 20, "Frames per second (0.1 to 10000)");
DECLARE_uint64(seed);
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
              "arm's reach; 0.001 to 1000); 1 writes the unscaled set");
DECLARE_string(out);
DECLARE_string(format);

namespace bis::tools {
namespace {

namespace fs = std::filesystem;

constexpr uint32_t kMaxCount = 100000;

// The flags' ranges: those of the scenario fields they become
// (validate_scenario), so that a set passes `bis run`'s checks. One line
// naming the flag, or "" when they are fine.
std::string check_flags() {
  if (FLAGS_count < 1 || FLAGS_count > kMaxCount)
    return "--count: expected 1 to " + std::to_string(kMaxCount) + ", got " +
           std::to_string(FLAGS_count);
  const double min_fps = 1 / host::kMaxFramePeriod;
  const double max_fps = 1 / host::kMinFramePeriod;
  if (!(FLAGS_fps >= min_fps && FLAGS_fps <= max_fps))
    return "--fps: expected a number in [" + host::format_value(min_fps) +
           ", " + host::format_value(max_fps) + "], got " +
           host::format_value(FLAGS_fps);
  // As generate_scenario counts the frames.
  const double frames = std::round(FLAGS_seconds * FLAGS_fps);
  if (!(FLAGS_seconds > 0) || !(frames >= 1) ||
      !(frames <= host::kMaxFrameCount))
    return "--seconds: expected a number > 0 giving 1 to " +
           std::to_string(host::kMaxFrameCount) +
           " frames at --fps=" + host::format_value(FLAGS_fps) + " (at most " +
           host::format_value(host::kMaxFrameCount / FLAGS_fps) + " s), got " +
           host::format_value(FLAGS_seconds);
  if (FLAGS_humans < 0 || FLAGS_obstacles < 0)
    return std::string("--") + (FLAGS_humans < 0 ? "humans" : "obstacles") +
           ": expected a number >= 0, got " +
           std::to_string(FLAGS_humans < 0 ? FLAGS_humans : FLAGS_obstacles);
  if (!(FLAGS_scale >= host::kMinLengthScale &&
        FLAGS_scale <= host::kMaxLengthScale))
    return "--scale: expected a number in [" +
           host::format_value(host::kMinLengthScale) + ", " +
           host::format_value(host::kMaxLengthScale) + "], got " +
           host::format_value(FLAGS_scale);
  return "";
}

// Writes the files (name, message) into `folder`, all or none: they are
// written into a fresh folder beside it, which then becomes `folder` by one
// rename (when `folder` is absent or empty) or whose files are hard-linked
// into it (link(2) refuses to replace a file that appeared meanwhile) and
// unlinked again should one fail. Existing files are never replaced: the
// caller refuses those first.
void write_set(
    const fs::path& folder,
    const std::vector<std::pair<std::string, bis::v1::Scenario>>& files) {
  std::error_code ec;
  const fs::path parent =
      folder.has_parent_path() ? folder.parent_path() : fs::path(".");
  fs::create_directories(parent, ec);
  const fs::path staging = parent / ("." + folder.filename().string() +
                                     ".generate." + std::to_string(::getpid()));
  fs::remove_all(staging, ec);
  if (!fs::create_directory(staging, ec))
    throw host::FileError(staging.string() +
                          ": cannot create: " + ec.message());
  try {
    for (const auto& [name, s] : files)
      host::write_proto(staging / name, s, false);
    if (!fs::exists(folder) || fs::is_empty(folder)) {
      fs::rename(staging, folder);  // an empty folder is replaced whole
      return;
    }
    std::vector<fs::path> linked;
    for (const auto& [name, s] : files) {
      if (::link((staging / name).c_str(), (folder / name).c_str()) != 0) {
        const std::string why = std::strerror(errno);
        for (const auto& l : linked) ::unlink(l.c_str());
        throw host::FileError((folder / name).string() +
                              ": cannot write: " + why);
      }
      linked.push_back(folder / name);
    }
    fs::remove_all(staging, ec);
  } catch (const fs::filesystem_error& e) {
    fs::remove_all(staging, ec);
    throw host::FileError(folder.string() +
                          ": cannot write: " + e.code().message());
  } catch (...) {
    fs::remove_all(staging, ec);
    throw;
  }
}

}  // namespace

int run_generate(const std::vector<std::string>& args) {
  // "set/" names the folder "set".
  fs::path out(FLAGS_out);
  while (out.has_parent_path() && out.filename().empty())
    out = out.parent_path();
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
  if (const std::string bad = check_flags(); !bad.empty()) {
    std::fprintf(stderr, "bis generate: %s\n", bad.c_str());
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
    std::error_code ec;
    if (fs::exists(out, ec) && !fs::is_directory(out, ec))
      throw host::FileError(out.string() +
                            ": --out: expected a folder, got a file");
    const auto registry = host::load_plugins(FLAGS_plugins);
    Progress progress("generate");
    std::vector<std::pair<std::string, bis::v1::Scenario>> files;
    for (uint32_t i = 0; i < o.count; ++i) {
      bis::v1::Scenario s = host::generate_scenario(registry, o, i);
      if (FLAGS_scale != 1) {
        s.set_source("bis generate");
        host::scale_scenario(&s, FLAGS_scale);
      }
      // `bis run`'s checks, so that a set this writes is one it runs.
      const std::string name = s.name() + ext;
      host::validate_scenario(s, out / name, host::ScenarioRules{});
      files.emplace_back(name, std::move(s));
      progress.update(i + 1, o.count);
    }
    progress.finish();
    // Check every target first, so a refusal writes nothing.
    for (const auto& [name, s] : files) {
      const auto path = out / name;
      if (fs::exists(path, ec))
        throw host::FileError(path.string() +
                              ": already exists (remove the folder first)");
    }
    write_set(out, files);
    std::printf("wrote %u scenarios of %u frames to %s\n", o.count,
                files.front().second.frame_count(), out.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bis generate: %s\n", e.what());
    return kExitUsage;
  }
  return kExitOk;
}

}  // namespace bis::tools
