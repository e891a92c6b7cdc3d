// The episode replay: one offline HTML file with the traced episode as
// JSON and a small hand-written player (play, pause, speed, scrubber) that
// draws the robot's bodies, the human, the goals, the d_min circle and the
// closest-point segment from above, coloured by phi.
#ifndef BIS_HOST_REPORT_REPLAY_PAGE_H_
#define BIS_HOST_REPORT_REPLAY_PAGE_H_

#include <string>
#include <vector>

#include "bis/result.pb.h"
#include "run/run_plan.h"

namespace bis::host {

/// Everything the player draws, per frame, in world coordinates (x, y).
struct ReplayData {
  std::string title;
  double frame_period = 0.05;
  double d_min = 0;  // the controller's d_min, 0 when it has none
  int frames = 0;
  std::vector<double> body_radius;  // per body
  /// Per frame, per body: ax, ay, bx, by.
  std::vector<double> bodies;
  std::vector<double> human;           // x, y per frame
  std::vector<double> robot_goal;      // x, y per frame
  std::vector<double> robot_point;     // c_r: x, y per frame
  std::vector<double> obstacle_point;  // c_o: x, y per frame
  std::vector<double> end_effector;    // x, y per frame
  std::vector<double> phi, distance, distance_rate;
  std::vector<bool> intervened;
};

/// The replay data of a traced episode: the robot plugin of `config` gives
/// the body poses of each frame's state. Throws AnalysisError when the
/// episode has no trace.
ReplayData replay_data(const ConfigSpec& config,
                       const bis::v1::Episode& episode, double frame_period,
                       const std::string& title);

/// The page. It writes the shown frame into #frame and into the body's
/// data-frame attribute (so a test can watch it advance), and starts
/// playing by itself when the URL ends in #autoplay.
std::string replay_html(const ReplayData& data);

}  // namespace bis::host

#endif  // BIS_HOST_REPORT_REPLAY_PAGE_H_
