// The equal-safety comparison as the leaderboard prints it: a Markdown
// section per track, a line per pair in the terminal text, the numbers in
// leaderboard.json, and the cell texts the HTML report shares. Every
// function gives nothing for a track (or model) that declares no baseline,
// so such a track's outputs are what they were without this comparison.
#ifndef BIS_HOST_ANALYSIS_EQUAL_SAFETY_REPORT_H_
#define BIS_HOST_ANALYSIS_EQUAL_SAFETY_REPORT_H_

#include <optional>
#include <string>

#include "analysis/equal_safety.h"
#include "analysis/track_analysis.h"
#include "bis/leaderboard.pb.h"

namespace bis::host {

/// A threshold as the tables print it: "0.05", "0.1", "0.5".
std::string threshold_text(double threshold);

/// A side's score, two decimals, or "null".
std::string side_score_text(const ThresholdScore& side);

/// The difference with its sign, "+0.50" or "-0.12", or "null".
std::string delta_text(const ThresholdComparison& c);

/// The difference's interval, "[-0.20, 0.45]", or "-" without one.
std::string delta_interval_text(const ThresholdComparison& c);

/// The relative change in percent with its sign, "+12.5%", or "-".
std::string relative_text(const ThresholdComparison& c);

/// The track's "### Efficiency at equal safety" section (it starts with a
/// blank line): what the numbers are, then per model a table with one row
/// per (method, baseline) pair and threshold: both scores, the difference,
/// its interval, P(both) (the fraction of resamples in which both sides are
/// defined, the interval's support), the relative change, P(improvement)
/// and the verdict.
/// Empty when the track declares no baseline.
std::string equal_safety_markdown(const TrackAnalysis& track);

/// The model's pairs for the terminal, one line each ("  M vs B at equal
/// safety: < 0.05 +0.50 [0.40, 0.60] improves; < 0.1 ..."), each ending in
/// a newline; empty when the track declares no baseline.
std::string equal_safety_text(const TrackModel& model);

/// Fills `out` with every number of `model` (leaderboard.proto's
/// EqualSafety).
void set_equal_safety(const ModelEqualSafety& model, bis::v1::EqualSafety* out);

}  // namespace bis::host

#endif  // BIS_HOST_ANALYSIS_EQUAL_SAFETY_REPORT_H_
