// The replay page's player (a classic script; platform/src/report/
// replay_page.cc puts it in the page, the build embeds this file:
// cmake/EmbedWeb.cmake). Playback uses timers rather than animation frames
// so that a headless browser's virtual time drives it like real time. It
// always draws the top view (an SVG, hidden while the 3-D view is shown), so
// both views show the same frame. With D.entities (several humans or
// obstacles) it draws each entity's footprint instead of the one human of
// D.human. Points are x, y, z (z unused here); bodies ax, ay, az, bx, by, bz.
//
// It publishes window.bisReplay: the data (`data`), `on(listener)`
// (listener.draw(frame) after each drawn frame, listener.view(name) when the
// shown view changes) and `unavailable(why)` (the 3-D view cannot run: show
// the top view with a note).
(function () {
  const D = JSON.parse(document.getElementById('replay-data').textContent);
  // phi's colour scale: the episode's largest |phi|, so that a world of any
  // size (scenarios/arms: phi of order 1e-2) spans the ramp.
  const phiScale = D.phi.reduce((m, p) => Math.max(m, Math.abs(p)), 0) || 1;
  const NS = 'http://www.w3.org/2000/svg';
  const view = document.getElementById('view');
  const nb = D.radius.length;
  const E = D.entities || null;
  // The goal disc is the goal tolerance of the episode's world (0.3 m times
  // the scenario's length_scale).
  const goalRadius = D.goal_r > 0 ? D.goal_r : 0.3;
  // The extent of everything drawn, padded, fixes the view box once.
  let x0 = Infinity, x1 = -Infinity, y0 = Infinity, y1 = -Infinity;
  const grow = (x, y, r) => {
    x0 = Math.min(x0, x - r); x1 = Math.max(x1, x + r);
    y0 = Math.min(y0, y - r); y1 = Math.max(y1, y + r);
  };
  for (let f = 0; f < D.frames; f++) {
    if (E) {
      for (const e of E)
        grow(e.xyz[3 * f], e.xyz[3 * f + 1], Math.hypot(e.l, e.w) + D.dmin);
    } else {
      grow(D.human[3 * f], D.human[3 * f + 1], D.dmin);
    }
    grow(D.goal[3 * f], D.goal[3 * f + 1], goalRadius);
    for (let b = 0; b < nb; b++) {
      const k = 6 * (f * nb + b);
      grow(D.bodies[k], D.bodies[k + 1], D.radius[b]);
      grow(D.bodies[k + 3], D.bodies[k + 4], D.radius[b]);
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
      'translate(' + e.xyz[3 * f] + ',' + (-e.xyz[3 * f + 1]) + ') rotate(' +
      (-e.angle * 180 / Math.PI) + ')');
  const moves = (e) => {
    for (let f = 1; f < D.frames; f++)
      if (e.xyz[3 * f] !== e.xyz[0] || e.xyz[3 * f + 1] !== e.xyz[1])
        return true;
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
  const goal = el('circle', {id: 'goal', r: goalRadius, fill: '#27ae60',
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
    const t = Math.max(-1, Math.min(1, phi / phiScale));
    return 'hsl(' + (60 - 60 * t) + ',75%,42%)';
  };
  const trail = (xyz, f) => {
    const pts = [];
    for (let i = Math.max(0, f - 200); i <= f; i++)
      pts.push(xyz[3 * i] + ',' + (-xyz[3 * i + 1]));
    return pts.join(' ');
  };
  const name = (k) => k >= 0 && E && k < E.length ? E[k].id : '?';
  const listeners = [];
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
      labels[k].setAttribute('x', x.e.xyz[3 * f] + 0.75 * r + 2 * unit);
      labels[k].setAttribute('y', -x.e.xyz[3 * f + 1] - 0.75 * r - 2 * unit);
      if (entityTrails[k])
        entityTrails[k].setAttribute('points', trail(x.e.xyz, f));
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
      const hx = D.human[3 * f], hy = -D.human[3 * f + 1];
      human.setAttribute('cx', hx); human.setAttribute('cy', hy);
      dmin.setAttribute('cx', hx); dmin.setAttribute('cy', hy);
    }
    goal.setAttribute('cx', D.goal[3 * f]);
    goal.setAttribute('cy', -D.goal[3 * f + 1]);
    const color = phiColor(D.phi[f]);
    for (let b = 0; b < nb; b++) {
      const k = 6 * (f * nb + b);
      const l = bodies[b].link, j = bodies[b].joint;
      l.setAttribute('x1', D.bodies[k]); l.setAttribute('y1', -D.bodies[k + 1]);
      l.setAttribute('x2', D.bodies[k + 3]);
      l.setAttribute('y2', -D.bodies[k + 4]);
      l.setAttribute('stroke', color);
      j.setAttribute('cx', D.bodies[k]); j.setAttribute('cy', -D.bodies[k + 1]);
      j.setAttribute('fill', color);
    }
    segment.setAttribute('x1', D.cr[3 * f]);
    segment.setAttribute('y1', -D.cr[3 * f + 1]);
    segment.setAttribute('x2', D.co[3 * f]);
    segment.setAttribute('y2', -D.co[3 * f + 1]);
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
          D.phi[f].toPrecision(3) + '   critical: ' + name(D.critical[f]) +
          (D.intervened[f] ? '   (corrected)' : '') +
          (hits.length ? '   hit: ' + hits.join(', ') : '');
    } else {
      readout.textContent = 't = ' + (f * D.dt).toFixed(2) + ' s   d = ' +
          D.d[f].toFixed(2) + ' m   d_dot = ' + D.rate[f].toFixed(2) +
          ' m/s   phi = ' + D.phi[f].toPrecision(3) +
          (D.intervened[f] ? '   (corrected)' : '');
    }
    readout.style.color = color;
    for (const l of listeners) if (l.draw) l.draw(f);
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

  // The view: 3-D unless the fragment says `top` (#top, #top&autoplay) or
  // the 3-D view cannot run (no import maps here; the module reports a
  // failed three.js or WebGL through unavailable()).
  const words = () => location.hash.slice(1).split(/[&,+]/).filter(Boolean);
  const viewButton = document.getElementById('view-toggle');
  const note = document.getElementById('view-note');
  let has3d = typeof HTMLScriptElement.supports === 'function' &&
      HTMLScriptElement.supports('importmap');
  function show(name) {
    const v = name === '3d' && has3d ? '3d' : 'top';
    document.body.dataset.view = v;
    viewButton.textContent = v === '3d' ? 'top view' : '3-D view';
    viewButton.disabled = !has3d;
    for (const l of listeners) if (l.view) l.view(v);
  }
  function unavailable(why) {
    has3d = false;
    note.textContent = 'The 3-D view is not available here (' + why +
        '): showing the top view.';
    note.hidden = false;
    show('top');
  }
  viewButton.addEventListener('click', () => {
    const next = document.body.dataset.view === '3d' ? 'top' : '3d';
    const rest = words().filter((w) => w !== 'top');
    if (next === 'top') rest.unshift('top');
    try {
      history.replaceState(null, '', rest.length ? '#' + rest.join('&') :
                           location.pathname + location.search);
    } catch (e) { /* a view without its fragment */ }
    show(next);
  });
  window.addEventListener('hashchange',
      () => show(words().indexOf('top') >= 0 ? 'top' : '3d'));
  window.bisReplay = {
    data: D,
    frame: () => frame,
    on: (listener) => {
      listeners.push(listener);
      if (listener.view) listener.view(document.body.dataset.view);
      if (listener.draw) listener.draw(frame);
    },
    unavailable: unavailable
  };
  if (!has3d) unavailable('the browser has no import maps');
  show(words().indexOf('top') >= 0 ? 'top' : '3d');
  draw(0);
  if (words().indexOf('autoplay') >= 0) play();
})();
