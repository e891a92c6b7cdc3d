// The leaderboard's tracks as terminal text and as Markdown: every hybrid
// score with its bootstrap interval, the paper's value beside it, each
// method's probability of being best, its selection-corrected score, the
// probability of improvement between methods, and per model whether
// efficiency and safety trade off (their correlation over the
// configurations, with its interval); for a track that declares baselines,
// each method against its baseline at equal safety (equal_safety_report.h).
#ifndef BIS_HOST_ANALYSIS_TRACK_REPORT_H_
#define BIS_HOST_ANALYSIS_TRACK_REPORT_H_

#include <string>
#include <vector>

#include "analysis/track_analysis.h"
#include "bis/leaderboard.pb.h"

namespace bis::host {

/// The indices of a model's entries in display order: the paper's methods
/// in its order (sss, bfm, ssa, sma, pfm), then any other in track order.
std::vector<size_t> entry_order(const TrackModel& model);

/// One track as aligned text: per model a block with, per method, the
/// hybrid score, its interval, P(null), P(best), the held-out score and the
/// paper's value ("!" where the paper's value is outside what we measured),
/// then the model's efficiency-safety correlation line: "efficiency-safety
/// correlation r = R [LO, HI], P(r < 0) = P: VERDICT; READING", then, when
/// the track declares baselines, a line per (method, baseline) pair
/// (equal_safety_text).
std::string track_text(const TrackAnalysis& track);

/// Every track as one Markdown page: per track the score table with
/// intervals and the paper's values, P(best), held-out scores, the
/// configurations behind the scores, per model the probability of
/// improvement of every method over every other, a table of each
/// model's efficiency-safety correlation with its verdict and, only for a
/// track that declares baselines, its "Efficiency at equal safety" section
/// (equal_safety_markdown).
std::string tracks_markdown(const std::vector<TrackAnalysis>& tracks);

/// The track as a message (every number of the text and more: each
/// configuration's intervals), for leaderboard.json.
bis::v1::Track track_message(const TrackAnalysis& track);

/// Every track as JSON (a bis.v1.Leaderboard, fields as in
/// proto/bis/leaderboard.proto).
std::string leaderboard_json(const std::vector<TrackAnalysis>& tracks);

}  // namespace bis::host

#endif  // BIS_HOST_ANALYSIS_TRACK_REPORT_H_
