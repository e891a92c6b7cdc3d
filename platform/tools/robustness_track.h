// bis leaderboard's robustness track (`--tracks=robustness`): every method
// at its Table I configuration (scenarios/robustness.experiment) searched
// with a fixed budget for a radical human (bis falsify), and the worst-case
// column the headline leaderboard shows when that result is cached.
#ifndef BIS_TOOLS_ROBUSTNESS_TRACK_H_
#define BIS_TOOLS_ROBUSTNESS_TRACK_H_

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "analysis/degradation.h"
#include "analysis/worst_case.h"
#include "bis/falsification.pb.h"
#include "bis/result.pb.h"
#include "report/robustness_page.h"

namespace bis::tools {

/// The track's falsification: per configuration the first `scenarios`
/// scenarios, `seeds` searches each (seeds 1, 2, ...) of `budget` episodes
/// (CMA-ES, batches of 16). The defaults are the track's; smaller ones give
/// a quicker, coarser look (and a result of other inputs: the cache and the
/// worst-case column keep them apart).
struct RobustnessSize {
  uint32_t scenarios = 10;
  uint32_t seeds = 3;
  uint32_t budget = 160;
};

/// The track's disturbance ladders: each disturbance alone at these values
/// (and 0, off), every other one off. Chosen to run from barely noticeable
/// to clearly beyond what a tuned controller is meant to absorb, in the
/// units of bis.v1.Disturbances (frames at the original's 0.05 s, metres,
/// seconds, factors).
struct Ladder {
  const char* disturbance;
  std::vector<double> values;
};
const std::vector<Ladder>& robustness_ladders();

struct RobustnessTrack {
  std::filesystem::path folder;  // results/NAME: the results, counterexamples
  bis::v1::FalsificationResult falsification;
  std::vector<host::WorstCaseRow> rows;
  std::vector<host::DegradationRow> degradation;  // ladder by ladder
  /// Per model and method, the counterexample closest to its recording;
  /// links relative to `folder` (each replay written there, in replays/).
  std::vector<host::CounterexampleLink> counterexamples;
  bool reused = false;  // the falsification was cached
  /// bis certify of every configuration at its defaults against the
  /// track's first scenario (certificates.binpb, its counterexamples in
  /// certificates/), and its rows.
  bis::v1::CertificateSet certificates;
  std::vector<host::CertificateRow> certificate_rows;
};

/// Runs the track of `experiment` into `results`/NAME (NAME: the
/// experiment's name): its falsification (falsification.binpb and the
/// counterexamples), reused when its inputs (input fingerprint) and search
/// options are the same; and a sweep per ladder (ladder_D.experiment,
/// derived from `experiment` with the disturbance axis D, and its result
/// ladder_D.binpb, cached as the tracks' are). A result there that bis
/// leaderboard did not write is replaced only with `force`. `resamples`:
/// the scenario bootstrap's, for the degradation intervals.
RobustnessTrack run_robustness_track(const std::string& experiment,
                                     const std::filesystem::path& results,
                                     const std::string& plugins, int jobs,
                                     bool force, int resamples,
                                     const RobustnessSize& size);

/// The cached falsification in `results`/robustness, when there is one,
/// it is current (its input fingerprint is the one the track of
/// `experiment` on as many scenarios would have now: this binary, these
/// plugins and files) and it ran in `track`'s world (the same options, its
/// scenarios among the track's): the rows of a leaderboard's worst-case
/// column. Empty otherwise.
std::vector<host::WorstCaseRow> cached_worst_case(
    const std::filesystem::path& results, const std::string& experiment,
    const std::string& plugins, const bis::v1::ResultFile& track);

/// The cached certificates in `results`/robustness, when their input
/// fingerprint is the one certifying the track of `experiment` would have
/// now: the rows of a leaderboard's feasibility column. Empty otherwise.
std::vector<host::CertificateRow> cached_certificates(
    const std::filesystem::path& results, const std::string& experiment,
    const std::string& plugins);

/// The track as Markdown (heading, what was run, the worst-case table,
/// the counterexamples, the degradation tables), as the HTML report (to be
/// written beside `folder`) and as terminal text.
std::string robustness_markdown(const RobustnessTrack& track);
std::string robustness_report(const RobustnessTrack& track);
std::string robustness_text(const RobustnessTrack& track);

}  // namespace bis::tools

#endif  // BIS_TOOLS_ROBUSTNESS_TRACK_H_
