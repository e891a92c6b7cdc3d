// The episode replay: one offline HTML file with the traced episode as
// JSON and a small hand-written player (play, pause, speed, scrubber) that
// shows it in 3-D by default (three.js, embedded: report/web_assets.h) and
// from above on request (#top, or the view button; also when WebGL is not
// available): the robot's bodies, the human, the goals, the d_min sphere or
// circle and the closest-point segment, coloured by phi. In a world with
// several humans or obstacles it draws every one of them with its shape and
// id, outlines the controller's critical one of each frame and puts the
// d_min outline around it.
#ifndef BIS_HOST_REPORT_REPLAY_PAGE_H_
#define BIS_HOST_REPORT_REPLAY_PAGE_H_

#include <array>
#include <string>
#include <vector>

#include "bis/result.pb.h"
#include "run/run_plan.h"
#include "sim/episode.h"

namespace bis::host {

/// A human or obstacle of a world with several of them. The top view draws
/// it as a rectangle with rounded corners about the entity's centre, turned
/// by `angle`. A sphere (a human of radius r) is a circle (r, r, corner r); a
/// capsule's projection is a stadium (|half_axis_xy| + r, r, corner r: a
/// vertical pillar is a circle of its radius); a box is its x-y rectangle
/// (half extents x, y, corner 0, turned by its yaw). A point (a human of
/// radius 0) has size 0 and is drawn as the human marker. The 3-D view draws
/// the shape itself from `radius`, `half_axis` and `half_extents`.
struct ReplayEntity {
  std::string id;
  bis::v1::EntityResult::Kind kind = bis::v1::EntityResult::KIND_UNSPECIFIED;
  std::string shape;  // "point", "sphere", "capsule" or "box"
  std::string size;   // the shape's dimensions, as the legend prints them
  bool human = false;
  double half_length = 0;                // along the turned x axis (m)
  double half_width = 0;                 // across it (m)
  double corner = 0;                     // radius of the rounded corners (m)
  double angle = 0;                      // rad, counterclockwise about z
  double radius = 0;                     // sphere, capsule (m)
  std::array<double, 3> half_axis{};     // capsule: centre to one end (m)
  std::array<double, 3> half_extents{};  // box (m), turned by `angle`
  std::vector<double> xyz;               // the centre: x, y, z per frame
  std::vector<uint32_t> hit_frames;      // EntityResult.hit_frames
  double collisions = 0, critical_frames = 0;
};

/// Everything the player draws, per frame, in world coordinates (x, y, z;
/// z = 0 for planar models).
struct ReplayData {
  std::string title;          // short: the page's heading
  std::string configuration;  // the full configuration id; optional
  double frame_period = 0.05;
  double d_min = 0;  // the controller's d_min, 0 when it has none
  /// The goal tolerance in the episode's world (m): the top view's goal
  /// disc. EpisodeOptions::goal_distance as scaled_for gives it.
  double goal_radius = 0.3;
  int frames = 0;
  std::vector<double> body_radius;  // per body
  /// Per frame, per body: ax, ay, az, bx, by, bz.
  std::vector<double> bodies;
  std::vector<double> human;           // x, y, z per frame (one-human world)
  std::vector<double> robot_goal;      // x, y, z per frame
  std::vector<double> robot_point;     // c_r: x, y, z per frame
  std::vector<double> obstacle_point;  // c_o: x, y, z per frame
  std::vector<double> end_effector;    // x, y, z per frame
  std::vector<double> phi, distance, distance_rate;
  std::vector<bool> intervened;
  /// Per frame, the body that holds c_r (the body whose surface is nearest
  /// to it): the body phi belongs to.
  std::vector<int> critical_body;
  /// Worlds with several humans or obstacles (Episode.entities non-empty;
  /// `human` is then empty): every entity in entity order, and per frame the
  /// index of the controller's critical entity and of the nearest one (-1
  /// when the trace does not say).
  std::vector<ReplayEntity> entities;
  std::vector<int> critical_entity, nearest_entity;
};

/// The replay data of a traced episode: the robot plugin of `config` gives
/// the body poses of each frame's state; `lengths` are the episode's
/// options as scaled_for gives them for its scenario (the goal tolerance
/// drawn). Throws AnalysisError when the episode has no trace or a trace
/// whose columns do not match its frames (or, with entities, its entity
/// count).
ReplayData replay_data(const ConfigSpec& config,
                       const bis::v1::Episode& episode, double frame_period,
                       const std::string& title,
                       const EpisodeOptions& lengths = EpisodeOptions{});

/// The page: the title (wrapping; the full configuration id on hover and
/// under it), the controls, the views and beside them the legend. It writes
/// the shown frame into #frame and into the body's
/// data-frame attribute (so a test can watch it advance), and starts
/// playing by itself when the URL's fragment holds `autoplay` (#autoplay,
/// #top&autoplay). The shown view is the body's data-view ("3d" or "top");
/// the 3-D view writes the robot's screen-space bounding box, in CSS pixels,
/// into data-arm-box ("x0,y0,x1,y1").
std::string replay_html(const ReplayData& data);

}  // namespace bis::host

#endif  // BIS_HOST_REPORT_REPLAY_PAGE_H_
