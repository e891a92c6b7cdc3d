// bis import-original: converts the original benchmark's recorded scenarios
// (BIS v1.0, data_K.json) into a scenario set of this project, with the
// original's licence and a README that says how to regenerate it.
#include <gflags/gflags.h>

#include <cstdio>
#include <filesystem>
#include <sstream>

#include "command.h"
#include "io/proto_io.h"
#include "loader/content_hash.h"
#include "scenario/original_import.h"
#include "scenario/scenario_set.h"

DECLARE_string(out);
DECLARE_bool(force);

namespace bis::tools {
namespace {

std::string read_file(const std::filesystem::path& path) {
  return host::read_file_bounded(path, host::kMaxInputBytes);
}

// The README of the converted set. It holds no date and no input folder, so
// that converting the same files again gives the same bytes; the inputs are
// identified by their content hashes instead.
std::string readme(const std::vector<std::filesystem::path>& files,
                   const std::vector<bis::v1::Scenario>& scenarios,
                   const std::string& out) {
  std::ostringstream r;
  r << "# The original benchmark's scenarios (BIS v1.0)\n\n"
       "The recorded scenarios of the original Python benchmark of the "
       "paper, BIS v1.0\n"
       "(github.com/intelligent-control-lab/BIS, MIT licence, copyright 2019 "
       "Intelligent\n"
       "Control Lab; the licence text is in LICENSE here and must stay with "
       "these files).\n"
       "The original ships 30 of them, data_0.json to data_29.json: the set "
       "that its\n"
       "evaluation loop and the paper's Table I used, with a passive human "
       "replaying its\n"
       "recorded motion. This folder holds "
    << scenarios.size()
    << " of them, converted by `bis import-original`\n"
       "with every number unchanged. Run them like any scenario set, e.g.\n"
       "`bis run --scenario="
    << out
    << " --robot=ball3d --controller=sss`.\n\n"
       "## What each file holds\n\n"
       "`scenario_KKK.binpb` (a bis.v1.Scenario) is the original's "
       "`data_K.json`:\n\n"
       "- `frame_period`, `frame_count`: the file's `dt` and `frames`;\n"
       "- agent `robot`: the file's `robot_goals` (position, velocity);\n"
       "- agent `human`: its `human_goals`, and `recorded` = `human_moves`, "
       "one row per\n"
       "  frame (position, velocity; as in the original, row t is the "
       "human's state after\n"
       "  its move in frame t). The acceleration is 0: the original did not "
       "record the\n"
       "  human's command (its replayed human keeps u = 0). The human starts "
       "at (5, 5, 0)\n"
       "  at rest, the original's fixed start;\n"
       "- `noise`: measurement and control sigma 0.02, the original's;\n"
       "- `seed`: mix64(0xB1500000 + K) (SplitMix64's finaliser): the "
       "original files carry\n"
       "  no seed, so the rule only has to be fixed;\n"
       "- `source`: the original file, its licence and copyright.\n\n"
       "The robot starts in each robot model's own initial state, as in the "
       "original.\n\n"
       "## Regenerating\n\n"
       "```sh\n"
       "bis import-original DIR --out="
    << out
    << " --force\n"
       "```\n\n"
       "DIR is a folder with the original's `data_K.json` files (its "
       "recorded scenarios,\n"
       "converted from its pickles to JSON with the numbers unchanged) and "
       "its LICENSE,\n"
       "in DIR or in DIR's parent. The command converts every `data_K.json` "
       "of DIR, in\n"
       "K order, refuses to replace files without `--force`, and writes "
       "nothing when an\n"
       "input is malformed. The inputs of these files:\n\n"
       "| input | content hash |\n"
       "|---|---|\n";
  for (const auto& f : files)
    r << "| " << f.filename().string() << " | " << host::content_hash(f)
      << " |\n";
  return r.str();
}

}  // namespace

int run_import_original(const std::vector<std::string>& args) {
  if (args.size() != 1) {
    std::fprintf(stderr,
                 "bis import-original: expected one folder of data_K.json "
                 "files (bis import-original DIR --out=OUTDIR), got %zu "
                 "arguments\n",
                 args.size());
    return kExitUsage;
  }
  if (FLAGS_out.empty()) {
    std::fprintf(stderr,
                 "bis import-original: --out: expected an output folder\n");
    return kExitUsage;
  }
  try {
    const std::filesystem::path dir = args[0], out = FLAGS_out;
    // Everything is read, converted and checked before anything is written,
    // so a bad input or a refusal leaves the output folder as it was.
    const auto files = host::original_scenario_files(dir);
    const auto license_path = host::find_original_license(dir);
    const std::string license = read_file(license_path);
    if (license.empty())
      throw host::FileError(license_path.string() +
                            ": expected the original's licence text, got an "
                            "empty file");
    std::vector<bis::v1::Scenario> scenarios;
    scenarios.reserve(files.size());
    for (const auto& f : files) {
      scenarios.push_back(host::import_original_scenario(f));
      // The converter checks its input; this checks its output against what
      // the simulator will demand of the file.
      host::validate_scenario(scenarios.back(), f, host::ScenarioRules{});
    }
    std::error_code ec;
    if (std::filesystem::exists(out, ec) &&
        !std::filesystem::is_directory(out, ec))
      throw host::FileError(out.string() + ": expected a folder, got a file");
    std::vector<std::pair<std::filesystem::path, std::string>> outputs;
    for (const auto& s : scenarios)
      outputs.emplace_back(out / (s.name() + ".binpb"),
                           host::serialize_deterministic(s));
    outputs.emplace_back(out / "LICENSE", license);
    outputs.emplace_back(out / "README.md",
                         readme(files, scenarios, FLAGS_out));
    if (!FLAGS_force) {
      for (const auto& [path, bytes] : outputs) {
        if (std::filesystem::exists(path, ec))
          throw host::FileError(path.string() +
                                ": already exists (pass --force to replace "
                                "it)");
      }
    }
    for (const auto& [path, bytes] : outputs)
      host::write_text_file(path, bytes, FLAGS_force);
    std::printf(
        "converted %zu original scenarios of %u frames to %s (with LICENSE "
        "and README.md)\n",
        scenarios.size(), scenarios.front().frame_count(), out.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bis import-original: %s\n", e.what());
    return kExitUsage;
  }
  return kExitOk;
}

}  // namespace bis::tools
