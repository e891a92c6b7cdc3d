#include "report/replay_page.h"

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

// The player. Playback uses timers rather than animation frames so that a
// headless browser's virtual time drives it like real time.
const char* kPlayer = R"JS(
(function () {
  const D = JSON.parse(document.getElementById('replay-data').textContent);
  const NS = 'http://www.w3.org/2000/svg';
  const view = document.getElementById('view');
  const nb = D.radius.length;
  // The extent of everything drawn, padded, fixes the view box once.
  let x0 = Infinity, x1 = -Infinity, y0 = Infinity, y1 = -Infinity;
  const grow = (x, y, r) => {
    x0 = Math.min(x0, x - r); x1 = Math.max(x1, x + r);
    y0 = Math.min(y0, y - r); y1 = Math.max(y1, y + r);
  };
  for (let f = 0; f < D.frames; f++) {
    grow(D.human[2 * f], D.human[2 * f + 1], D.dmin);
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
  const humanTrail = el('polyline', {id: 'human-trail', fill: 'none',
      stroke: '#e67e22', 'stroke-opacity': 0.35, 'stroke-width': 2 * unit});
  const robotTrail = el('polyline', {id: 'robot-trail', fill: 'none',
      stroke: '#555', 'stroke-opacity': 0.35, 'stroke-width': 2 * unit});
  const goal = el('circle', {id: 'goal', r: 0.3, fill: '#27ae60',
      'fill-opacity': 0.25, stroke: '#27ae60', 'stroke-width': unit});
  const dmin = el('circle', {id: 'dmin', r: Math.max(D.dmin, 0), fill: 'none',
      stroke: '#e67e22', 'stroke-dasharray': (6 * unit) + ' ' + (4 * unit),
      'stroke-width': 1.5 * unit});
  const human = el('circle', {id: 'human', r: 6 * unit, fill: '#e67e22'});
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
  let frame = 0;
  function draw(f) {
    frame = f;
    const hx = D.human[2 * f], hy = -D.human[2 * f + 1];
    human.setAttribute('cx', hx); human.setAttribute('cy', hy);
    dmin.setAttribute('cx', hx); dmin.setAttribute('cy', hy);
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
    humanTrail.setAttribute('points', trail(D.human, f));
    robotTrail.setAttribute('points', trail(D.ee, f));
    scrub.value = f;
    counter.textContent = String(f);
    document.body.dataset.frame = String(f);
    readout.textContent = 't = ' + (f * D.dt).toFixed(2) + ' s   d = ' +
        D.d[f].toFixed(2) + ' m   d_dot = ' + D.rate[f].toFixed(2) +
        ' m/s   phi = ' + D.phi[f].toFixed(2) +
        (D.intervened[f] ? '   (corrected)' : '');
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
  std::vector<bis_segment> poses(nb);
  for (int f = 0; f < data.frames; ++f) {
    model.body_poses(trace.robot_state().data() + f * nx, poses.data());
    for (const auto& p : poses)
      data.bodies.insert(data.bodies.end(), {p.a[0], p.a[1], p.b[0], p.b[1]});
    append_xy(&data.human, trace.human_state(), f, 6);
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
  json += "]}";
  std::string out =
      "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
      "<title>bis replay: " +
      svg::escape(d.title) +
      "</title><style>body{font-family:system-ui,Helvetica,Arial,sans-serif;"
      "margin:16px;color:#222}#view{width:min(96vw,900px);height:min(70vh,"
      "700px);border:1px solid #ccc;background:#fff}#controls{margin:8px 0;"
      "display:flex;gap:10px;align-items:center}#scrub{width:420px}"
      "#readout{font-family:monospace;font-size:14px}.legend{font-size:12px;"
      "color:#555}</style></head><body data-frame=\"0\" "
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
      "preserveAspectRatio=\"xMidYMid meet\"></svg>\n<p class=\"legend\">Top "
      "view (x, y). Robot bodies coloured by phi (green: phi &lt; 0, yellow: "
      "0, red: phi &gt; 0); orange dot: the human, dashed circle: d_min "
      "around it; dashed black line: the closest points; green disc: the "
      "robot's goal.</p>\n<script type=\"application/json\" "
      "id=\"replay-data\">" +
      json + "</script>\n<script>" + kPlayer + "</script>\n</body></html>\n";
  return out;
}

}  // namespace bis::host
