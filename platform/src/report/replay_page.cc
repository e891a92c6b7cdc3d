#include "report/replay_page.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <utility>

#include "analysis/method_points.h"
#include "loader/instances.h"
#include "report/svg.h"

namespace bis::host {
namespace {

void append_xy(std::vector<double>* out,
               const google::protobuf::RepeatedField<double>& column, int f,
               int width) {
  out->push_back(column.Get(f * width));
  out->push_back(column.Get(f * width + 1));
}

std::string json_array(const std::vector<double>& v, int decimals) {
  std::string s = "[";
  for (size_t i = 0; i < v.size(); ++i) {
    if (i) s += ',';
    s += svg::num(v[i], decimals);
  }
  return s + "]";
}

// A JSON string literal; "</" is split so the text cannot end the script.
std::string json_string(const std::string& text) {
  std::string s = "\"";
  for (const char c : text) {
    if (c == '"' || c == '\\') {
      s += '\\';
      s += c;
    } else if (c == '/' && !s.empty() && s.back() == '<') {
      s += "\\/";
    } else if (static_cast<unsigned char>(c) < 0x20) {
      s += ' ';
    } else {
      s += c;
    }
  }
  return s + "\"";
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

// The entity's footprint in the top view (see ReplayEntity).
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
      r.size = "capsule, radius " + svg::num(c.radius(), 3) + ", half axis " +
               vec_text(c.half_axis());
      break;
    }
    case bis::v1::Shape::kBox:
      r.shape = "box";
      r.half_length = shape.box().half_extents().x();
      r.half_width = shape.box().half_extents().y();
      r.angle = shape.box().yaw();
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

// The player. Playback uses timers rather than animation frames so that a
// headless browser's virtual time drives it like real time. With
// D.entities (several humans or obstacles) it draws each entity's footprint
// instead of the one human of D.human.
const char* kPlayer = R"JS(
(function () {
  const D = JSON.parse(document.getElementById('replay-data').textContent);
  const NS = 'http://www.w3.org/2000/svg';
  const view = document.getElementById('view');
  const nb = D.radius.length;
  const E = D.entities || null;
  // The extent of everything drawn, padded, fixes the view box once.
  let x0 = Infinity, x1 = -Infinity, y0 = Infinity, y1 = -Infinity;
  const grow = (x, y, r) => {
    x0 = Math.min(x0, x - r); x1 = Math.max(x1, x + r);
    y0 = Math.min(y0, y - r); y1 = Math.max(y1, y + r);
  };
  for (let f = 0; f < D.frames; f++) {
    if (E) {
      for (const e of E)
        grow(e.xy[2 * f], e.xy[2 * f + 1], Math.hypot(e.l, e.w) + D.dmin);
    } else {
      grow(D.human[2 * f], D.human[2 * f + 1], D.dmin);
    }
    grow(D.goal[2 * f], D.goal[2 * f + 1], 0.3);
    for (let b = 0; b < nb; b++) {
      const k = 4 * (f * nb + b);
      grow(D.bodies[k], D.bodies[k + 1], D.radius[b]);
      grow(D.bodies[k + 2], D.bodies[k + 3], D.radius[b]);
    }
  }
  const pad = 0.06 * Math.max(x1 - x0, y1 - y0, 1);
  // SVG's y axis points down: world y is negated.
  view.setAttribute('viewBox', [x0 - pad, -(y1 + pad), x1 - x0 + 2 * pad,
                                y1 - y0 + 2 * pad].join(' '));
  const unit = Math.max(x1 - x0, y1 - y0, 1) / 400;
  const el = (tag, attrs, parent) => {
    const e = document.createElementNS(NS, tag);
    for (const k in attrs) e.setAttribute(k, attrs[k]);
    (parent || view).appendChild(e);
    return e;
  };
  const entityColor = (e) => e.human ? '#e67e22' :
      (e.kind === 'scripted_obstacle' ? '#5d7a99' : '#7f8c8d');
  // An entity's footprint (half length l, half width w, corner rx) grown by
  // `by` on every side, as a rect about the origin that its transform
  // places; a point (size 0) is a circle of radius `point`.
  const footprint = (e, by, point) => {
    const p = e.l > 0 || e.w > 0 ? e : {l: point, w: point, rx: point};
    return {x: -(p.l + by), y: -(p.w + by), width: 2 * (p.l + by),
            height: 2 * (p.w + by), rx: p.rx + by};
  };
  const place = (node, e, f) => node.setAttribute('transform',
      'translate(' + e.xy[2 * f] + ',' + (-e.xy[2 * f + 1]) + ') rotate(' +
      (-e.angle * 180 / Math.PI) + ')');
  const moves = (e) => {
    for (let f = 1; f < D.frames; f++)
      if (e.xy[2 * f] !== e.xy[0] || e.xy[2 * f + 1] !== e.xy[1]) return true;
    return false;
  };
  const humanTrail = E ? null : el('polyline', {id: 'human-trail',
      fill: 'none', stroke: '#e67e22', 'stroke-opacity': 0.35,
      'stroke-width': 2 * unit});
  const entityTrails = E ? E.map((e, k) => moves(e) ? el('polyline', {
      class: 'entity-trail', 'data-entity': k, fill: 'none',
      stroke: entityColor(e), 'stroke-opacity': 0.35,
      'stroke-width': 2 * unit}) : null) : [];
  const robotTrail = el('polyline', {id: 'robot-trail', fill: 'none',
      stroke: '#555', 'stroke-opacity': 0.35, 'stroke-width': 2 * unit});
  const goal = el('circle', {id: 'goal', r: 0.3, fill: '#27ae60',
      'fill-opacity': 0.25, stroke: '#27ae60', 'stroke-width': unit});
  const dash = (6 * unit) + ' ' + (4 * unit);
  const dmin = E ? el('rect', {id: 'dmin', fill: 'none', stroke: '#c0392b',
      'stroke-dasharray': dash, 'stroke-width': 1.5 * unit,
      visibility: 'hidden'}) :
      el('circle', {id: 'dmin', r: Math.max(D.dmin, 0), fill: 'none',
      stroke: '#e67e22', 'stroke-dasharray': dash,
      'stroke-width': 1.5 * unit});
  const human = E ? null : el('circle', {id: 'human', r: 6 * unit,
      fill: '#e67e22'});
  const entities = E ? E.map((e, k) => {
    const g = el('g', {class: 'entity ' + (e.human ? 'human' : 'obstacle'),
        'data-entity': k, 'data-id': e.id});
    const shape = el('rect', Object.assign(footprint(e, 0, 6 * unit), {
        class: 'entity-shape', fill: entityColor(e),
        'fill-opacity': e.human ? 0.9 : 0.55, stroke: entityColor(e),
        'stroke-width': unit}), g);
    const hit = el('rect', Object.assign(footprint(e, 5 * unit, 6 * unit), {
        class: 'entity-hit', fill: 'none', stroke: '#e74c3c',
        'stroke-width': 2.5 * unit, visibility: 'hidden'}), g);
    return {e: e, g: g, shape: shape, hit: hit};
  }) : [];
  const bodies = [];
  for (let b = 0; b < nb; b++) {
    const w = Math.max(2 * D.radius[b], 5 * unit);
    bodies.push({
      link: el('line', {class: 'body', 'stroke-linecap': 'round',
                        'stroke-width': w}),
      joint: el('circle', {class: 'joint', r: Math.max(D.radius[b], 4 * unit),
                           'fill-opacity': 0.85})
    });
  }
  const segment = el('line', {id: 'closest', stroke: '#111',
      'stroke-width': 1.2 * unit, 'stroke-dasharray': (3 * unit) + ' ' + (2 * unit)});
  // Labels last, above everything.
  const labels = E ? E.map((e, k) => {
    const t = el('text', {class: 'entity-label', 'data-entity': k,
        'font-size': 11 * unit, fill: '#333'});
    t.textContent = e.id;
    return t;
  }) : [];
  // A counted collision is flagged for a second from its frame.
  const hold = Math.max(1, Math.round(1 / D.dt));
  const hitAt = (e, f) => e.hits.some((h) => f >= h && f < h + hold);
  const scrub = document.getElementById('scrub');
  scrub.max = D.frames - 1;
  const counter = document.getElementById('frame');
  const readout = document.getElementById('readout');
  // phi < 0 (safe) green through yellow at 0 to red for phi > 0.
  const phiColor = (phi) => {
    const t = Math.max(-1, Math.min(1, phi / 2));
    return 'hsl(' + (60 - 60 * t) + ',75%,42%)';
  };
  const trail = (xy, f) => {
    const pts = [];
    for (let i = Math.max(0, f - 200); i <= f; i++)
      pts.push(xy[2 * i] + ',' + (-xy[2 * i + 1]));
    return pts.join(' ');
  };
  const name = (k) => k >= 0 && E && k < E.length ? E[k].id : '?';
  let frame = 0;
  function drawEntities(f) {
    const c = D.critical[f];
    entities.forEach((x, k) => {
      place(x.g, x.e, f);
      const critical = k === c;
      x.shape.setAttribute('stroke', critical ? '#111' : entityColor(x.e));
      x.shape.setAttribute('stroke-width', (critical ? 3.5 : 1) * unit);
      x.g.setAttribute('data-critical', critical ? 'true' : 'false');
      const hit = hitAt(x.e, f);
      x.hit.setAttribute('visibility', hit ? 'visible' : 'hidden');
      x.g.setAttribute('data-hit', hit ? 'true' : 'false');
      const r = Math.hypot(x.e.l, x.e.w) || 6 * unit;
      labels[k].setAttribute('x', x.e.xy[2 * f] + 0.75 * r + 2 * unit);
      labels[k].setAttribute('y', -x.e.xy[2 * f + 1] - 0.75 * r - 2 * unit);
      if (entityTrails[k])
        entityTrails[k].setAttribute('points', trail(x.e.xy, f));
    });
    if (c >= 0 && c < E.length) {
      // Where d = d_min: the footprint grown by d_min (a circle of radius
      // d_min about a point, as in the one-human world).
      const box = footprint(E[c], Math.max(D.dmin, 0), 0);
      for (const k of ['x', 'y', 'width', 'height', 'rx'])
        dmin.setAttribute(k, box[k]);
      place(dmin, E[c], f);
      dmin.setAttribute('visibility', 'visible');
    } else {
      dmin.setAttribute('visibility', 'hidden');
    }
    document.body.dataset.critical = String(c);
  }
  function draw(f) {
    frame = f;
    if (E) {
      drawEntities(f);
    } else {
      const hx = D.human[2 * f], hy = -D.human[2 * f + 1];
      human.setAttribute('cx', hx); human.setAttribute('cy', hy);
      dmin.setAttribute('cx', hx); dmin.setAttribute('cy', hy);
    }
    goal.setAttribute('cx', D.goal[2 * f]);
    goal.setAttribute('cy', -D.goal[2 * f + 1]);
    const color = phiColor(D.phi[f]);
    for (let b = 0; b < nb; b++) {
      const k = 4 * (f * nb + b);
      const l = bodies[b].link, j = bodies[b].joint;
      l.setAttribute('x1', D.bodies[k]); l.setAttribute('y1', -D.bodies[k + 1]);
      l.setAttribute('x2', D.bodies[k + 2]);
      l.setAttribute('y2', -D.bodies[k + 3]);
      l.setAttribute('stroke', color);
      j.setAttribute('cx', D.bodies[k]); j.setAttribute('cy', -D.bodies[k + 1]);
      j.setAttribute('fill', color);
    }
    segment.setAttribute('x1', D.cr[2 * f]);
    segment.setAttribute('y1', -D.cr[2 * f + 1]);
    segment.setAttribute('x2', D.co[2 * f]);
    segment.setAttribute('y2', -D.co[2 * f + 1]);
    if (humanTrail) humanTrail.setAttribute('points', trail(D.human, f));
    robotTrail.setAttribute('points', trail(D.ee, f));
    scrub.value = f;
    counter.textContent = String(f);
    document.body.dataset.frame = String(f);
    if (E) {
      const hits = E.filter((e) => e.hits.indexOf(f) >= 0).map((e) => e.id);
      readout.textContent = 't = ' + (f * D.dt).toFixed(2) + ' s   d = ' +
          D.d[f].toFixed(2) + ' m (nearest: ' + name(D.nearest[f]) +
          ')   d_dot = ' + D.rate[f].toFixed(2) + ' m/s   phi = ' +
          D.phi[f].toFixed(2) + '   critical: ' + name(D.critical[f]) +
          (D.intervened[f] ? '   (corrected)' : '') +
          (hits.length ? '   hit: ' + hits.join(', ') : '');
    } else {
      readout.textContent = 't = ' + (f * D.dt).toFixed(2) + ' s   d = ' +
          D.d[f].toFixed(2) + ' m   d_dot = ' + D.rate[f].toFixed(2) +
          ' m/s   phi = ' + D.phi[f].toFixed(2) +
          (D.intervened[f] ? '   (corrected)' : '');
    }
    readout.style.color = color;
  }
  let timer = null;
  const playButton = document.getElementById('play');
  const speed = document.getElementById('speed');
  function stop() {
    if (timer !== null) clearInterval(timer);
    timer = null;
    playButton.textContent = 'play';
    document.body.dataset.playing = 'false';
  }
  function play() {
    stop();
    if (frame >= D.frames - 1) draw(0);
    timer = setInterval(() => {
      if (frame >= D.frames - 1) { stop(); return; }
      draw(frame + 1);
    }, 1000 * D.dt / Number(speed.value));
    playButton.textContent = 'pause';
    document.body.dataset.playing = 'true';
  }
  playButton.addEventListener('click', () => (timer === null ? play() : stop()));
  speed.addEventListener('change', () => { if (timer !== null) play(); });
  scrub.addEventListener('input', () => { stop(); draw(Number(scrub.value)); });
  draw(0);
  if (location.hash === '#autoplay') play();
})();
)JS";

// What the page shows, under the view; with entities, a table of them.
std::string legend(const ReplayData& d) {
  if (d.entities.empty())
    return "<p class=\"legend\">Top "
           "view (x, y). Robot bodies coloured by phi (green: phi &lt; 0, "
           "yellow: 0, red: phi &gt; 0); orange dot: the human, dashed circle: "
           "d_min around it; dashed black line: the closest points; green "
           "disc: the robot's goal.</p>\n";
  std::string out =
      "<p class=\"legend\">Top view (x, y). Robot bodies coloured by phi "
      "(green: phi &lt; 0, yellow: 0, red: phi &gt; 0); orange: the humans "
      "(a dot for a human of radius 0), grey: static obstacles, blue-grey: "
      "scripted obstacles, each labelled with its id; thick black outline: "
      "the controller's critical entity of the frame, dashed red outline: "
      "d_min around it; red ring: a counted collision with that entity (for "
      "a second from its frame); dashed black line: the closest points of "
      "the nearest entity; green disc: the robot's goal.</p>\n"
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
                       const std::string& title) {
  if (!episode.has_trace() || episode.trace().frame_count() == 0)
    throw AnalysisError("episode of scenario '" + episode.scenario() +
                        "': no trace");
  const auto& trace = episode.trace();
  ReplayData data;
  data.title = title;
  data.frame_period = frame_period;
  data.frames = static_cast<int>(trace.frame_count());
  bool given = false;
  for (const auto& p : config.controller_params.entries())
    if (p.name == "d_min") {
      data.d_min = p.value;
      given = true;
    }
  if (!given) {
    // Not given: the controller's declared default.
    const auto& info = *config.controller->info;
    for (uint32_t i = 0; i < info.param_count; ++i)
      if (std::string(info.params[i].name) == "d_min")
        data.d_min = info.params[i].default_value;
  }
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
        append_xy(&e.xy, trace.entity_state(), f * ne + k, 6);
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
      data.bodies.insert(data.bodies.end(), {p.a[0], p.a[1], p.b[0], p.b[1]});
    if (ne == 0) append_xy(&data.human, trace.human_state(), f, 6);
    append_xy(&data.robot_goal, trace.robot_goal(), f, 3);
    append_xy(&data.robot_point, trace.robot_point(), f, 3);
    append_xy(&data.obstacle_point, trace.obstacle_point(), f, 3);
    append_xy(&data.end_effector, trace.end_effector(), f, 3);
    data.phi.push_back(trace.phi(f));
    data.distance.push_back(trace.distance(f));
    data.distance_rate.push_back(trace.distance_rate(f));
    data.intervened.push_back(trace.intervened(f));
  }
  return data;
}

std::string replay_html(const ReplayData& d) {
  std::string json = "{\"title\":" + json_string(d.title) +
                     ",\"dt\":" + svg::num(d.frame_period, 6) +
                     ",\"frames\":" + std::to_string(d.frames) +
                     ",\"dmin\":" + svg::num(d.d_min, 4) +
                     ",\"radius\":" + json_array(d.body_radius, 4) +
                     ",\"bodies\":" + json_array(d.bodies, 3) +
                     ",\"human\":" + json_array(d.human, 3) +
                     ",\"goal\":" + json_array(d.robot_goal, 3) +
                     ",\"cr\":" + json_array(d.robot_point, 3) +
                     ",\"co\":" + json_array(d.obstacle_point, 3) +
                     ",\"ee\":" + json_array(d.end_effector, 3) +
                     ",\"phi\":" + json_array(d.phi, 3) +
                     ",\"d\":" + json_array(d.distance, 3) +
                     ",\"rate\":" + json_array(d.distance_rate, 3) +
                     ",\"intervened\":[";
  for (size_t i = 0; i < d.intervened.size(); ++i)
    json += std::string(i ? "," : "") + (d.intervened[i] ? "1" : "0");
  json += "]";
  if (!d.entities.empty()) {
    json += ",\"entities\":[";
    for (size_t k = 0; k < d.entities.size(); ++k) {
      const ReplayEntity& e = d.entities[k];
      json += std::string(k ? "," : "") + "{\"id\":" + json_string(e.id) +
              ",\"kind\":" + json_string(kind_name(e.kind)) +
              ",\"shape\":" + json_string(e.shape) +
              ",\"human\":" + (e.human ? "true" : "false") +
              ",\"l\":" + svg::num(e.half_length, 4) +
              ",\"w\":" + svg::num(e.half_width, 4) +
              ",\"rx\":" + svg::num(e.corner, 4) +
              ",\"angle\":" + svg::num(e.angle, 6) + ",\"hits\":[";
      for (size_t i = 0; i < e.hit_frames.size(); ++i) {
        if (i) json += ',';
        json += std::to_string(e.hit_frames[i]);
      }
      json += "],\"xy\":" + json_array(e.xy, 3) + "}";
    }
    json += "]";
    for (const auto& [key, column] :
         {std::pair{"critical", &d.critical_entity},
          std::pair{"nearest", &d.nearest_entity}}) {
      json += ",\"" + std::string(key) + "\":[";
      for (size_t i = 0; i < column->size(); ++i) {
        if (i) json += ',';
        json += std::to_string((*column)[i]);
      }
      json += "]";
    }
  }
  json += "}";
  std::string out =
      "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
      "<title>bis replay: " +
      svg::escape(d.title) +
      "</title><style>body{font-family:system-ui,Helvetica,Arial,sans-serif;"
      "margin:16px;color:#222}#view{width:min(96vw,900px);height:min(70vh,"
      "700px);border:1px solid #ccc;background:#fff}#controls{margin:8px 0;"
      "display:flex;gap:10px;align-items:center}#scrub{width:420px}"
      "#readout{font-family:monospace;font-size:14px}.legend{font-size:12px;"
      "color:#555}" +
      std::string(d.entities.empty()
                      ? ""
                      : "#entities{border-collapse:collapse}#entities td,"
                        "#entities th{border:1px solid #ddd;padding:2px 8px;"
                        "text-align:left}") +
      "</style></head><body data-frame=\"0\" "
      "data-playing=\"false\">\n<h1 style=\"font-size:18px\">" +
      svg::escape(d.title) +
      "</h1>\n<div id=\"controls\"><button id=\"play\">play</button>"
      "<label>speed <select id=\"speed\"><option value=\"0.25\">0.25x"
      "</option><option value=\"0.5\">0.5x</option><option value=\"1\" "
      "selected>1x</option><option value=\"2\">2x</option><option "
      "value=\"4\">4x</option></select></label><input id=\"scrub\" "
      "type=\"range\" min=\"0\" max=\"0\" value=\"0\">"
      "<span>frame <span id=\"frame\">0</span> / " +
      std::to_string(d.frames - 1) +
      "</span></div>\n<div id=\"readout\"></div>\n"
      "<svg id=\"view\" class=\"replay\" "
      "xmlns=\"http://www.w3.org/2000/svg\" "
      "preserveAspectRatio=\"xMidYMid meet\"></svg>\n" +
      legend(d) +
      "<script type=\"application/json\" "
      "id=\"replay-data\">" +
      json + "</script>\n<script>" + kPlayer + "</script>\n</body></html>\n";
  return out;
}

}  // namespace bis::host
