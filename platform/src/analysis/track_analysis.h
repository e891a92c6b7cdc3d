// One leaderboard track: a result file with its trade-off analysis and the
// uncertainty of every hybrid score, ready to be printed or plotted.
#ifndef BIS_HOST_ANALYSIS_TRACK_ANALYSIS_H_
#define BIS_HOST_ANALYSIS_TRACK_ANALYSIS_H_

#include <optional>
#include <string>
#include <vector>

#include "analysis/equal_safety.h"
#include "analysis/method_analysis.h"
#include "analysis/uncertainty.h"
#include "analysis/worst_case.h"
#include "bis/result.pb.h"

namespace bis::host {

/// The statistics of one method of one model in a track.
struct TrackEntry {
  const MethodAnalysis* method = nullptr;          // points, frontier, scores
  const MethodUncertainty* uncertainty = nullptr;  // null: no samples
  /// The paper's Table I value for this model and method: empty when the
  /// paper has none (a method it did not run) or prints "null" (then
  /// `paper_null` is set).
  std::optional<double> paper;
  bool paper_null = false;
  /// Whether the paper's value (or its null) is outside what we measured:
  /// a value outside our interval, a value where all our resamples are null,
  /// or a null where ours never is. Empty when there is no paper value.
  std::optional<bool> paper_outside;
};

/// One robot model of a track.
struct TrackModel {
  const RobotAnalysis* robot = nullptr;
  const ModelUncertainty* uncertainty = nullptr;
  /// In RobotAnalysis::methods order.
  std::vector<TrackEntry> entries;
  /// The methods against their baselines at equal safety; null when the
  /// track declares no baseline.
  const ModelEqualSafety* equal_safety = nullptr;
};

/// A result analysed for the leaderboard. `models` points into `robots`
/// and `uncertainty`, so a track moves but is not copied.
struct TrackAnalysis {
  TrackAnalysis() = default;
  TrackAnalysis(TrackAnalysis&&) = default;
  TrackAnalysis& operator=(TrackAnalysis&&) = default;
  TrackAnalysis(const TrackAnalysis&) = delete;
  TrackAnalysis& operator=(const TrackAnalysis&) = delete;

  std::string name;   // the experiment's name
  std::string title;  // what the track shows, one line
  const bis::v1::ResultFile* result = nullptr;
  std::vector<RobotAnalysis> robots;
  std::vector<ModelUncertainty> uncertainty;  // same order as robots
  /// Same order as robots when the result declares a baseline
  /// (declares_baselines), else empty.
  std::vector<ModelEqualSafety> equal_safety;
  std::vector<TrackModel> models;
  UncertaintyOptions options;
  /// Per (model, method) the worst case of a cached falsification run in
  /// this track's world (bis leaderboard's robustness track); empty: no
  /// worst-case column.
  std::vector<WorstCaseRow> worst_case;
  /// Per (model, method) the certificate of its configuration from the same
  /// cached robustness result (bis certify); empty: no feasibility column.
  std::vector<CertificateRow> certificates;
};

/// Analyses `result` (which must outlive the track): trade-off points,
/// frontiers and hybrid scores (analyze_results), their bootstrap
/// uncertainty (analyze_uncertainty per model), each declared (method,
/// baseline) pair at equal safety on the same resamples
/// (model_equal_safety, only when the result declares a baseline), and the
/// paper's Table I value of every (model, method) the paper has when
/// `paper_table`.
TrackAnalysis analyze_track(const bis::v1::ResultFile& result,
                            std::string title, bool paper_table,
                            const UncertaintyOptions& options = {});

}  // namespace bis::host

#endif  // BIS_HOST_ANALYSIS_TRACK_ANALYSIS_H_
