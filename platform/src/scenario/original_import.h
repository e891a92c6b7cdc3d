// Converting the original Python benchmark's (BIS v1.0) recorded scenarios,
// data_K.json, into bis.v1.Scenario messages.
//
// An original file is one JSON object with `dt` (seconds per frame),
// `frames` (frames per episode), `robot_goals` and `human_goals` (rows
// [x, y, z, vx, vy, vz], visited in order) and `human_moves` (one row
// [x, y, z, vx, vy, vz] per frame: the passive human's recorded state). The
// conversion keeps every number as it is; what the files do not hold (noise,
// the human's start, a seed) comes from the original's fixed settings (docs/
// original-semantics.md, "The benchmark's world", "Noise and estimation").
#ifndef BIS_HOST_SCENARIO_ORIGINAL_IMPORT_H_
#define BIS_HOST_SCENARIO_ORIGINAL_IMPORT_H_

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "bis/scenario.pb.h"

namespace bis::host {

/// The original's measurement and control noise (both Gaussian sigmas).
inline constexpr double kOriginalMeasurementSigma = 0.02;
inline constexpr double kOriginalControlSigma = 0.02;

/// Largest K accepted in data_K.json, so that names stay scenario_KKK-like
/// and K fits every arithmetic below.
inline constexpr uint32_t kMaxOriginalIndex = 999999;

/// K of a file named data_K.json (K in decimal without leading zeros, as the
/// original names them, at most kMaxOriginalIndex); nullopt for any other
/// name. Leading zeros are refused so that two files cannot map to one K.
std::optional<uint32_t> original_scenario_index(
    const std::filesystem::path& file);

/// The seed of converted scenario K: mix64(0xB1500000 + K), mix64 being the
/// SplitMix64 finaliser of sim/random_stream.h. The original files carry no
/// seed (their noise came from an unseeded generator), so any fixed rule
/// serves; this one depends on K only, so a scenario keeps its seed whatever
/// set it is converted with.
uint64_t original_scenario_seed(uint32_t index);

/// The `source` text of converted scenario K: the original repository, the
/// file, its licence and copyright, and the converting command.
std::string original_scenario_source(uint32_t index);

/// Converts the text of one original file into scenario K:
/// - name "scenario_KKK" (K zero-padded to 3 digits), frame_period = dt,
///   frame_count = frames, seed = original_scenario_seed(K), noise
///   0.02 / 0.02, source = original_scenario_source(K);
/// - agent "robot" (ROBOT) with robot_goals, agent "human" (HUMAN) with
///   human_goals, initial state (5, 5, 0) at rest, and recorded = human_moves
///   (position and velocity of each row; acceleration is left unset, i.e.
///   zero, because the original did not record the human's command: its
///   replayed human keeps u = 0).
/// Validation is strict: the value must be a JSON object with exactly those
/// five fields; dt a finite number > 0; frames a whole number 1 to
/// kMaxFrameCount; goals non-empty lists of rows; every row 6 finite numbers;
/// human_moves exactly `frames` rows. Every failure throws FileError whose
/// what() is one line "<name>: <field>: expected ..., got ...".
bis::v1::Scenario convert_original_scenario(const std::string& json,
                                            uint32_t index,
                                            const std::string& name);

/// Reads and converts one original file; K comes from its name (data_K.json)
/// and errors name the file as given.
bis::v1::Scenario import_original_scenario(const std::filesystem::path& file);

/// The original files of folder `dir` (every data_K.json), in K order.
/// Throws FileError when `dir` is not a folder, holds none, or holds a
/// data_*.json whose K is not a canonical number (e.g. data_03.json).
std::vector<std::filesystem::path> original_scenario_files(
    const std::filesystem::path& dir);

/// The original's LICENSE that must travel with files converted from `dir`:
/// dir/LICENSE when it exists, else dir/../LICENSE (the layout of the
/// original's data: LICENSE at the top, the files in scenarios/). Throws
/// FileError when neither exists.
std::filesystem::path find_original_license(const std::filesystem::path& dir);

}  // namespace bis::host

#endif  // BIS_HOST_SCENARIO_ORIGINAL_IMPORT_H_
