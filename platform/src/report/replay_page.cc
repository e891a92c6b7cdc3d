#include "report/replay_page.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <utility>

#include "analysis/method_points.h"
#include "io/json.h"
#include "loader/instances.h"
#include "report/report_data.h"
#include "report/svg.h"
#include "report/web_assets.h"

namespace bis::host {
namespace {

void append_xyz(std::vector<double>* out,
                const google::protobuf::RepeatedField<double>& column, int f,
                int width) {
  for (int i = 0; i < 3; ++i) out->push_back(column.Get(f * width + i));
}

// The distance from p to the segment [a, b].
double segment_distance(const double* p, const double* a, const double* b) {
  double ab[3], ap[3], ab2 = 0, t = 0;
  for (int i = 0; i < 3; ++i) {
    ab[i] = b[i] - a[i];
    ap[i] = p[i] - a[i];
    ab2 += ab[i] * ab[i];
    t += ab[i] * ap[i];
  }
  t = ab2 > 0 ? std::clamp(t / ab2, 0.0, 1.0) : 0.0;
  double d2 = 0;
  for (int i = 0; i < 3; ++i) d2 += (ap[i] - t * ab[i]) * (ap[i] - t * ab[i]);
  return std::sqrt(d2);
}

// The body whose surface is nearest to c_r: the one it lies on.
int body_of(const double* c_r, const std::vector<bis_segment>& poses,
            const std::vector<double>& radius) {
  int best = 0;
  double best_gap = INFINITY;
  for (size_t b = 0; b < poses.size(); ++b) {
    const double gap =
        std::abs(segment_distance(c_r, poses[b].a, poses[b].b) - radius[b]);
    if (gap < best_gap) {
      best_gap = gap;
      best = static_cast<int>(b);
    }
  }
  return best;
}

// A number rounded as the page prints numbers (svg::num), as JSON.
Json rounded(double v, int decimals) {
  return json_decimal(svg::num(v, decimals));
}

Json json_array(const std::vector<double>& v, int decimals) {
  Json out = Json::array();
  for (const double x : v) out.push_back(rounded(x, decimals));
  return out;
}

// Throws unless `column` holds `width` values for each of `frames` frames.
template <typename Column>
void need(const Column& column, int width, int frames, const char* name) {
  if (column.size() < static_cast<int64_t>(width) * frames)
    throw AnalysisError("trace: " + std::string(name) + " has " +
                        std::to_string(column.size()) + " values, expected " +
                        std::to_string(width) + " per frame (" +
                        std::to_string(frames) + " frames)");
}

// "replayed_human" for REPLAYED_HUMAN.
std::string kind_name(bis::v1::EntityResult::Kind kind) {
  std::string s = bis::v1::EntityResult::Kind_Name(kind);
  for (char& c : s) c = static_cast<char>(std::tolower(c));
  return s;
}

std::string vec_text(const bis::v1::Vec3& v) {
  std::string s = "(";
  s += svg::num(v.x(), 3);
  s += ", " + svg::num(v.y(), 3);
  s += ", " + svg::num(v.z(), 3);
  return s + ")";
}

// The entity's shape and its footprint in the top view (see ReplayEntity).
ReplayEntity entity_of(const bis::v1::EntityResult& e) {
  ReplayEntity r;
  r.id = e.id();
  r.kind = e.kind();
  r.human = e.kind() == bis::v1::EntityResult::REPLAYED_HUMAN ||
            e.kind() == bis::v1::EntityResult::INTERACTIVE_HUMAN;
  r.hit_frames.assign(e.hit_frames().begin(), e.hit_frames().end());
  r.collisions = e.collisions();
  r.critical_frames = e.critical_frames();
  const auto& shape = e.shape();
  r.shape = "point";
  r.size = "point";
  switch (shape.kind_case()) {
    case bis::v1::Shape::kSphere:
      if (shape.sphere().radius() > 0) {
        r.shape = "sphere";
        r.half_length = r.half_width = r.corner = shape.sphere().radius();
        r.radius = shape.sphere().radius();
        r.size = "sphere, radius " + svg::num(shape.sphere().radius(), 3);
      }
      break;
    case bis::v1::Shape::kCapsule: {
      // The segment's projection, swept by the radius: a stadium.
      const auto& c = shape.capsule();
      const double ax = c.half_axis().x(), ay = c.half_axis().y();
      const double length = std::hypot(ax, ay);
      r.shape = "capsule";
      r.half_length = length + c.radius();
      r.half_width = r.corner = c.radius();
      r.angle = length > 0 ? std::atan2(ay, ax) : 0;
      r.radius = c.radius();
      r.half_axis = {ax, ay, c.half_axis().z()};
      r.size = "capsule, radius " + svg::num(c.radius(), 3) + ", half axis " +
               vec_text(c.half_axis());
      break;
    }
    case bis::v1::Shape::kBox:
      r.shape = "box";
      r.half_length = shape.box().half_extents().x();
      r.half_width = shape.box().half_extents().y();
      r.angle = shape.box().yaw();
      r.half_extents = {shape.box().half_extents().x(),
                        shape.box().half_extents().y(),
                        shape.box().half_extents().z()};
      r.size = "box, half extents " + vec_text(shape.box().half_extents()) +
               ", yaw " + svg::num(shape.box().yaw(), 3);
      break;
    default:
      break;
  }
  return r;
}

// Per frame, an entity index from `column` (-1 when it is empty).
std::vector<int> entity_column(
    const google::protobuf::RepeatedField<uint32_t>& column, int frames,
    int entities, const char* name) {
  std::vector<int> out(frames, -1);
  if (column.empty()) return out;
  need(column, 1, frames, name);
  for (int f = 0; f < frames; ++f) {
    if (column.Get(f) >= static_cast<uint32_t>(entities))
      throw AnalysisError(
          "trace: " + std::string(name) + "[" + std::to_string(f) +
          "] = " + std::to_string(column.Get(f)) + " but there are " +
          std::to_string(entities) + " entities");
    out[f] = static_cast<int>(column.Get(f));
  }
  return out;
}

// What the 3-D view shows (the class shows it with that view only).
std::string legend_3d(const ReplayData& d) {
  std::string out =
      "<p class=\"legend legend-3d\">3-D view, z up (drag: orbit, wheel: "
      "zoom, right drag: pan). The body that holds the closest point c_r is "
      "coloured by the frame's phi (green: phi &lt; 0, safe; yellow: 0; red: "
      "phi &gt; 0), the other bodies grey-blue (the trace has phi of the "
      "critical pair only); bodies are drawn no thinner than 2% of the scene "
      "(those of radius 0, as in the original benchmark, at that radius). ";
  if (d.entities.empty())
    out +=
        "Orange sphere: the human (a point, drawn 3% of the scene wide), "
        "translucent sphere: d_min around it; ";
  else
    out +=
        "Orange: the humans (a human of radius 0 drawn 3% of the scene "
        "wide), grey: static obstacles, blue-grey: scripted obstacles, each "
        "drawn as its shape (ids in the table below and in the top view); "
        "translucent red: d_min around the controller's critical entity of "
        "the frame (its shape grown by d_min; a box grown by d_min on every "
        "side); red: an entity hit in a counted collision (for a second from "
        "its frame); ";
  return out +
         "black segment: the closest points c_r-c_o; green marker: the "
         "robot's goal; lines: the last 200 "
         "frames' paths of the end effector and of what moves; grid: the "
         "ground "
         "in cells of <span id=\"grid-step\">1</span> m, its lines "
         "labelled with their x (m) across the middle.</p>\n";
}

// What the top view shows, under the view; with entities, a table of them.
std::string legend(const ReplayData& d) {
  if (d.entities.empty())
    return "<p class=\"legend legend-top\">Top "
           "view (x, y). Robot bodies coloured by phi (green: phi &lt; 0, "
           "yellow: 0, red: phi &gt; 0); orange dot: the human, dashed circle: "
           "d_min around it; dashed black line: the closest points; green "
           "disc: the robot's goal, as wide as the goal tolerance.</p>\n";
  std::string out =
      "<p class=\"legend legend-top\">Top view (x, y). Robot bodies coloured "
      "by phi (green: phi &lt; 0, yellow: 0, red: phi &gt; 0); orange: the "
      "humans (a dot for a human of radius 0), grey: static obstacles, "
      "blue-grey: scripted obstacles, each labelled with its id; thick black "
      "outline: the controller's critical entity of the frame, dashed red "
      "outline: d_min around it; red ring: a counted collision with that "
      "entity (for a second from its frame); dashed black line: the closest "
      "points of the nearest entity; green disc: the robot's goal, as wide "
      "as the goal tolerance.</p>\n";
  return out;
}

// With entities, the table of them (under the views: it needs the width).
std::string entity_table(const ReplayData& d) {
  if (d.entities.empty()) return "";
  std::string out =
      "<table id=\"entities\" class=\"legend\"><tr><th>#</th><th>id</th>"
      "<th>kind</th><th>shape (m, rad)</th><th>collisions</th><th>hit at "
      "frames</th><th>critical frames</th></tr>";
  for (size_t k = 0; k < d.entities.size(); ++k) {
    const ReplayEntity& e = d.entities[k];
    std::string kind = kind_name(e.kind);
    std::replace(kind.begin(), kind.end(), '_', ' ');
    std::string hits;
    for (const uint32_t h : e.hit_frames) {
      if (!hits.empty()) hits += ", ";
      hits += std::to_string(h);
    }
    out += "<tr data-entity=\"" + std::to_string(k) + "\"><td>" +
           std::to_string(k) + "</td><td>" + svg::escape(e.id) + "</td><td>" +
           svg::escape(kind) + "</td><td>" + svg::escape(e.size) + "</td><td>" +
           svg::num(e.collisions, 0) + "</td><td>" + hits + "</td><td>" +
           svg::num(e.critical_frames, 0) + "</td></tr>";
  }
  return out + "</table>\n";
}

}  // namespace

ReplayData replay_data(const ConfigSpec& config,
                       const bis::v1::Episode& episode, double frame_period,
                       const std::string& title,
                       const EpisodeOptions& lengths) {
  if (!episode.has_trace() || episode.trace().frame_count() == 0)
    throw AnalysisError("episode of scenario '" + episode.scenario() +
                        "': no trace");
  const auto& trace = episode.trace();
  ReplayData data;
  data.title = title;
  data.goal_radius = lengths.goal_distance;
  data.frame_period = frame_period;
  data.frames = static_cast<int>(trace.frame_count());
  // The scenario's length_scale as scaled_for applied it (the collision
  // distance is 1 m unscaled, so the ratio is the scale exactly).
  data.d_min = controller_d_min(
      config, lengths.safe_distance / EpisodeOptions{}.safe_distance);
  RobotModel model(*config.robot, config.robot_params);
  const int nb = static_cast<int>(model.description().body_count);
  const int nx = model.state_dim();
  if (static_cast<int>(trace.state_dim()) != nx)
    throw AnalysisError(
        "trace: state_dim " + std::to_string(trace.state_dim()) + " but " +
        std::string(config.robot->name()) + " has " + std::to_string(nx));
  std::vector<bis_body> bodies(nb);
  model.bodies(bodies.data());
  for (const auto& b : bodies) data.body_radius.push_back(b.radius);
  const int frames = data.frames;
  need(trace.robot_state(), nx, frames, "robot_state");
  need(trace.robot_goal(), 3, frames, "robot_goal");
  need(trace.robot_point(), 3, frames, "robot_point");
  need(trace.obstacle_point(), 3, frames, "obstacle_point");
  need(trace.end_effector(), 3, frames, "end_effector");
  need(trace.phi(), 1, frames, "phi");
  need(trace.distance(), 1, frames, "distance");
  need(trace.distance_rate(), 1, frames, "distance_rate");
  need(trace.intervened(), 1, frames, "intervened");
  // Several humans or obstacles: each entity's centre from entity_state;
  // the one-human world: the human's from human_state.
  const int ne = episode.entities_size();
  if (ne > 0) {
    if (static_cast<int>(trace.entity_count()) != ne)
      throw AnalysisError(
          "trace: entity_count " + std::to_string(trace.entity_count()) +
          " but the episode has " + std::to_string(ne) + " entities");
    need(trace.entity_state(), 6 * ne, frames, "entity_state");
    for (int k = 0; k < ne; ++k) {
      ReplayEntity e = entity_of(episode.entities(k));
      for (int f = 0; f < frames; ++f)
        append_xyz(&e.xyz, trace.entity_state(), f * ne + k, 6);
      data.entities.push_back(std::move(e));
    }
    data.critical_entity =
        entity_column(trace.critical_entity(), frames, ne, "critical_entity");
    data.nearest_entity =
        entity_column(trace.nearest_entity(), frames, ne, "nearest_entity");
  } else {
    need(trace.human_state(), 6, frames, "human_state");
  }
  std::vector<bis_segment> poses(nb);
  for (int f = 0; f < data.frames; ++f) {
    model.body_poses(trace.robot_state().data() + f * nx, poses.data());
    for (const auto& p : poses)
      data.bodies.insert(data.bodies.end(),
                         {p.a[0], p.a[1], p.a[2], p.b[0], p.b[1], p.b[2]});
    if (ne == 0) append_xyz(&data.human, trace.human_state(), f, 6);
    append_xyz(&data.robot_goal, trace.robot_goal(), f, 3);
    append_xyz(&data.robot_point, trace.robot_point(), f, 3);
    append_xyz(&data.obstacle_point, trace.obstacle_point(), f, 3);
    append_xyz(&data.end_effector, trace.end_effector(), f, 3);
    data.critical_body.push_back(
        body_of(trace.robot_point().data() + 3 * f, poses, data.body_radius));
    data.phi.push_back(trace.phi(f));
    data.distance.push_back(trace.distance(f));
    data.distance_rate.push_back(trace.distance_rate(f));
    data.intervened.push_back(trace.intervened(f));
  }
  return data;
}

namespace {

// The import map: three.js and OrbitControls as data: URLs (nothing is
// fetched; the page is one file).
std::string import_map() {
  return "<script type=\"importmap\">{\"imports\":{\"three\":\"" +
         javascript_data_url(three_module_js()) +
         "\",\"three/addons/controls/OrbitControls.js\":\"" +
         javascript_data_url(orbit_controls_js()) + "\"}}</script>\n";
}

// The page's data: what replay_player_js.cc and replay_viewer_js.cc read
// (JSON.parse of the #replay-data element).
std::string replay_json(const ReplayData& d) {
  Json intervened = Json::array();
  for (const bool i : d.intervened) intervened.push_back(i ? 1 : 0);
  Json json = {{"title", d.title},
               {"dt", rounded(d.frame_period, 6)},
               {"frames", d.frames},
               {"dmin", rounded(d.d_min, 4)},
               {"goal_r", rounded(d.goal_radius, 6)},
               {"radius", json_array(d.body_radius, 4)},
               {"bodies", json_array(d.bodies, 3)},
               {"human", json_array(d.human, 3)},
               {"goal", json_array(d.robot_goal, 3)},
               {"cr", json_array(d.robot_point, 3)},
               {"co", json_array(d.obstacle_point, 3)},
               {"ee", json_array(d.end_effector, 3)},
               {"phi", json_array(d.phi, 3)},
               {"d", json_array(d.distance, 3)},
               {"rate", json_array(d.distance_rate, 3)},
               {"intervened", std::move(intervened)},
               {"cbody", d.critical_body}};
  if (!d.entities.empty()) {
    Json entities = Json::array();
    for (const ReplayEntity& e : d.entities) {
      const auto triple = [](const std::array<double, 3>& v) {
        return json_array({v[0], v[1], v[2]}, 4);
      };
      entities.push_back({{"id", e.id},
                          {"kind", kind_name(e.kind)},
                          {"shape", e.shape},
                          {"human", e.human},
                          {"l", rounded(e.half_length, 4)},
                          {"w", rounded(e.half_width, 4)},
                          {"rx", rounded(e.corner, 4)},
                          {"angle", rounded(e.angle, 6)},
                          {"r", rounded(e.radius, 4)},
                          {"axis", triple(e.half_axis)},
                          {"half", triple(e.half_extents)},
                          {"hits", e.hit_frames},
                          {"xyz", json_array(e.xyz, 3)}});
    }
    json["entities"] = std::move(entities);
    json["critical"] = d.critical_entity;
    json["nearest"] = d.nearest_entity;
  }
  return json_for_script(json);
}

}  // namespace

// The 3-D view's height follows its width, not the window's height: a
// headless Chromium lays the page out at different heights for --dump-dom
// and --screenshot, and a test compares the two.
std::string replay_html(const ReplayData& d) {
  const std::string three = three_version();
  std::string out =
      "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
      "<meta name=\"three-version\" content=\"" +
      three + "\">\n<!-- The 3-D view uses three.js " + three +
      " and its OrbitControls (MIT licence, Copyright 2010-2023 Three.js "
      "Authors), embedded below as data: URLs. -->\n"
      "<title>bis replay: " +
      svg::escape(d.title) +
      "</title><style>body{font-family:system-ui,Helvetica,Arial,sans-serif;"
      "margin:16px;color:#222}h1{font-size:18px;margin:0 0 4px;"
      "overflow-wrap:anywhere}#configuration{font-size:12px;color:#555;"
      "margin:0 0 6px;overflow-wrap:anywhere}"
      // The views and, beside them where the width allows, the legend: at
      // 1200 x 800 both are on the screen without scrolling.
      "#stage{display:flex;flex-wrap:wrap;gap:12px;align-items:flex-start}"
      "#views{flex:1 1 560px;min-width:0;max-width:1200px}"
      "#legends{flex:0 1 300px;min-width:220px}#legends p{margin:0 0 8px}"
      "#view{display:block;width:100%;aspect-ratio:4/3;max-height:80vh;"
      "border:1px solid #ccc;background:#fff}#view3d{position:relative;"
      "width:100%;aspect-ratio:16/9;border:1px solid #ccc;"
      "background:#f4f6f8}#view3d canvas{display:block}"
      "#grid-scale{position:absolute;left:8px;bottom:6px;font-size:12px;"
      "color:#34495e;background:rgba(244,246,248,.8);padding:1px 4px}"
      "body[data-view=\"3d\"] #view,body[data-view=\"3d\"] .legend-top,"
      "body[data-view=\"top\"] #view3d,body[data-view=\"top\"] .legend-3d"
      "{display:none}#view-note{color:#a04000;font-size:13px}"
      "#controls{margin:8px 0;display:flex;flex-wrap:wrap;gap:10px;"
      "align-items:center}#scrub{width:min(420px,90vw)}"
      "#readout{font-family:monospace;font-size:14px;overflow-wrap:anywhere}"
      ".legend{font-size:12px;color:#555}" +
      std::string(d.entities.empty()
                      ? ""
                      : "#entities{border-collapse:collapse;margin-top:8px}"
                        "#entities td,#entities th{border:1px solid #ddd;"
                        "padding:2px 8px;text-align:left}") +
      "</style></head><body data-frame=\"0\" data-playing=\"false\" "
      "data-view=\"3d\">\n<h1 id=\"title\" title=\"" +
      svg::escape(d.configuration.empty() ? d.title : d.configuration) + "\">" +
      svg::escape(d.title) + "</h1>\n" +
      (d.configuration.empty() ? std::string()
                               : "<p id=\"configuration\">configuration " +
                                     svg::escape(d.configuration) + "</p>\n") +
      "<div id=\"controls\"><button id=\"play\">play</button>"
      "<label>speed <select id=\"speed\"><option value=\"0.25\">0.25x"
      "</option><option value=\"0.5\">0.5x</option><option value=\"1\" "
      "selected>1x</option><option value=\"2\">2x</option><option "
      "value=\"4\">4x</option></select></label><input id=\"scrub\" "
      "type=\"range\" min=\"0\" max=\"0\" value=\"0\">"
      "<span>frame <span id=\"frame\">0</span> / " +
      std::to_string(d.frames - 1) +
      "</span><button id=\"view-toggle\">top view</button></div>\n"
      "<div id=\"view-note\" hidden></div>\n<div id=\"readout\"></div>\n"
      "<div id=\"stage\"><div id=\"views\"><div id=\"view3d\"></div>\n"
      "<svg id=\"view\" class=\"replay\" "
      "preserveAspectRatio=\"xMidYMid meet\"></svg></div>\n"
      "<div id=\"legends\">" +
      legend_3d(d) + legend(d) + "</div></div>\n" + entity_table(d) +
      "<script type=\"application/json\" "
      "id=\"replay-data\">" +
      replay_json(d) + "</script>\n<script>" + std::string(replay_player_js()) +
      "</script>\n" + import_map() + "<script type=\"module\">" +
      std::string(replay_viewer_js()) + "</script>\n</body></html>\n";
  return out;
}

}  // namespace bis::host
