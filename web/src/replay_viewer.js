// The replay page's 3-D view: a module run after the player (classic
// scripts run first), drawing the frames the player draws. three.js and
// OrbitControls come from the page's import map (data: URLs, so nothing is
// fetched); dynamic imports let a failure fall back to the top view instead
// of stopping the module. It renders on demand (after each frame, a camera
// move, a resize) rather than in an animation loop, so a headless browser's
// virtual time and its screenshots see the frame the player shows. World z
// is up.
const R = window.bisReplay;
async function start3d() {
  let THREE, OrbitControls;
  try {
    THREE = await import('three');
    ({OrbitControls} = await import('three/addons/controls/OrbitControls.js'));
  } catch (e) {
    R.unavailable('three.js did not load: ' + e.message);
    return;
  }
  // Multisampling on a software renderer (SwiftShader, llvmpipe) costs
  // more than the rest of a frame: without it there.
  const software = (() => {
    try {
      const gl = document.createElement('canvas').getContext('webgl2') ||
          document.createElement('canvas').getContext('webgl');
      if (!gl) return false;
      const info = gl.getExtension('WEBGL_debug_renderer_info');
      const name = String(gl.getParameter(
          info ? info.UNMASKED_RENDERER_WEBGL : gl.RENDERER));
      const lose = gl.getExtension('WEBGL_lose_context');
      if (lose) lose.loseContext();
      return /swiftshader|llvmpipe|software/i.test(name);
    } catch (e) {
      return false;
    }
  })();
  let renderer;
  try {
    renderer = new THREE.WebGLRenderer({antialias: !software,
                                        preserveDrawingBuffer: true});
  } catch (e) {
    R.unavailable('no WebGL');
    return;
  }
  const D = R.data;
  // phi's colour scale: the episode's largest |phi|, so that a world of any
  // size (scenarios/arms: phi of order 1e-2) spans the ramp.
  const phiScale = D.phi.reduce((m, p) => Math.max(m, Math.abs(p)), 0) || 1;
  const nb = D.radius.length;
  const E = D.entities || null;
  const host = document.getElementById('view3d');
  host.appendChild(renderer.domElement);
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  THREE.Object3D.DEFAULT_UP.set(0, 0, 1);
  const V = (x, y, z) => new THREE.Vector3(x, y, z);
  const at = (xyz, f) => V(xyz[3 * f], xyz[3 * f + 1], xyz[3 * f + 2]);

  // The extent of everything drawn, over all frames: the camera, the
  // grid and the least drawn radius (2% of the scene) follow from it.
  const bounds = new THREE.Box3();
  const grow = (p, r) => {
    bounds.expandByPoint(V(p.x - r, p.y - r, p.z - r));
    bounds.expandByPoint(V(p.x + r, p.y + r, p.z + r));
  };
  const reach = (e) => e.shape === 'box' ? Math.hypot(...e.half) :
      Math.hypot(...e.axis) + e.r;
  for (let f = 0; f < D.frames; f++) {
    if (E) {
      for (const e of E) grow(at(e.xyz, f), reach(e) + Math.max(D.dmin, 0));
    } else {
      grow(at(D.human, f), Math.max(D.dmin, 0));
    }
    grow(at(D.goal, f), 0);
    for (let b = 0; b < nb; b++) {
      const k = 6 * (f * nb + b);
      grow(V(D.bodies[k], D.bodies[k + 1], D.bodies[k + 2]), D.radius[b]);
      grow(V(D.bodies[k + 3], D.bodies[k + 4], D.bodies[k + 5]), D.radius[b]);
    }
  }
  const size = bounds.getSize(V(0, 0, 0));
  const S = Math.max(size.x, size.y, size.z, 1);
  const least = 0.02 * S;
  const marker = 1.5 * least;  // a human of radius 0, the goal

  const scene = new THREE.Scene();
  scene.background = new THREE.Color('#f4f6f8');
  scene.add(new THREE.HemisphereLight(0xffffff, 0x8090a0, 2.2));
  const sun = new THREE.DirectionalLight(0xffffff, 1.6);
  sun.position.set(0.4, -0.6, 1);
  scene.add(sun);

  // The ground (z = 0, or below everything), cells of a round size.
  const ground = Math.min(0, bounds.min.z);
  const step = Math.pow(10, Math.floor(Math.log10(S / 4)));
  const half = Math.ceil(0.8 * S / step) * step;
  const centre = bounds.getCenter(V(0, 0, 0));
  const grid = new THREE.GridHelper(2 * half, Math.min(400, Math.round(2 * half / step)),
                                    0xb5bec8, 0xd2d8de);
  grid.rotation.x = Math.PI / 2;
  grid.position.set(Math.round(centre.x / step) * step,
                    Math.round(centre.y / step) * step, ground);
  scene.add(grid);
  const stepText = document.getElementById('grid-step');
  const metres = (v) => String(+v.toPrecision(3));
  if (stepText) stepText.textContent = metres(step);
  // The grid's scale: its spacing in a corner of the view, and the x of
  // every few lines written across the middle of the scene.
  const scale = document.createElement('div');
  scale.id = 'grid-scale';
  scale.textContent = 'grid: ' + metres(step) + ' m cells';
  host.appendChild(scale);
  const labelSprite = (text, height) => {
    const canvas = document.createElement('canvas');
    canvas.width = 256;
    canvas.height = 64;
    const ctx = canvas.getContext('2d');
    ctx.font = 'bold 44px sans-serif';
    ctx.fillStyle = '#34495e';
    ctx.textAlign = 'center';
    ctx.textBaseline = 'middle';
    ctx.fillText(text, 128, 32);
    const sprite = new THREE.Sprite(new THREE.SpriteMaterial(
        {map: new THREE.CanvasTexture(canvas), transparent: true,
         depthWrite: false}));
    sprite.scale.set(4 * height, height, 1);
    return sprite;
  };
  // Along the grid line through the scene's centre (which the camera
  // looks at), over the middle of its x extent: at most 7 labels.
  const first = Math.ceil((centre.x - 0.35 * S) / step);
  const last = Math.floor((centre.x + 0.35 * S) / step);
  const every = Math.max(1, Math.ceil((last - first) / 6));
  const row = Math.round(centre.y / step) * step;
  let labelled = 0;
  for (let i = first; i <= last; i += every) {
    const sprite = labelSprite(metres(i * step) + ' m', 0.05 * S);
    sprite.position.set(i * step, row, ground + 0.012 * S);
    scene.add(sprite);
    labelled++;
  }
  document.body.dataset.gridStep = metres(step);
  document.body.dataset.gridLabels = String(labelled);

  const sphereGeometry = new THREE.SphereGeometry(1, 32, 16);
  const tubeGeometry = new THREE.CylinderGeometry(1, 1, 1, 32, 1, true);
  const material = (color, opacity) => new THREE.MeshLambertMaterial(
      opacity === undefined ? {color: color} :
      {color: color, transparent: true, opacity: opacity, depthWrite: false});
  // A capsule: an open cylinder between two spheres, placed per frame.
  const capsule = (mat) => {
    const g = new THREE.Group();
    g.userData = {tube: new THREE.Mesh(tubeGeometry, mat),
                  a: new THREE.Mesh(sphereGeometry, mat),
                  b: new THREE.Mesh(sphereGeometry, mat)};
    g.add(g.userData.tube, g.userData.a, g.userData.b);
    scene.add(g);
    return g;
  };
  const upY = V(0, 1, 0), along = V(0, 0, 0);
  const placeCapsule = (g, a, b, r) => {
    const u = g.userData;
    u.a.position.copy(a); u.a.scale.setScalar(r);
    u.b.position.copy(b); u.b.scale.setScalar(r);
    along.subVectors(b, a);
    const length = along.length();
    u.tube.visible = length > 1e-9;
    if (!u.tube.visible) return;
    u.tube.position.addVectors(a, b).multiplyScalar(0.5);
    u.tube.quaternion.setFromUnitVectors(upY, along.divideScalar(length));
    u.tube.scale.set(r, length, r);
  };
  const ball = (mat, r) => {
    const m = new THREE.Mesh(sphereGeometry, mat);
    m.scale.setScalar(r);
    scene.add(m);
    return m;
  };
  // A line through the last 200 frames of a column of points.
  const trailOf = (xyz, color) => {
    const g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.BufferAttribute(
        Float32Array.from(xyz.slice(0, 3 * D.frames)), 3));
    const line = new THREE.Line(g, new THREE.LineBasicMaterial(
        {color: color, transparent: true, opacity: 0.5}));
    scene.add(line);
    return line;
  };
  const showTrail = (line, f) => {
    const from = Math.max(0, f - 200);
    line.geometry.setDrawRange(from, f - from + 1);
  };

  // The robot: bodies no thinner than `least`; the critical body coloured
  // by phi, the others grey-blue.
  const neutral = new THREE.Color('#8a9bb3');
  const drawn = D.radius.map((r) => Math.max(r, least));
  const links = D.radius.map(() => capsule(material(neutral)));
  const robotTrail = trailOf(D.ee, 0x555555);
  const goalMarker = new THREE.Mesh(new THREE.OctahedronGeometry(marker),
                                    material('#1e8449'));
  scene.add(goalMarker);
  const segment = capsule(material('#111111'));
  const phiColor = (phi, c) => {
    const t = Math.max(-1, Math.min(1, phi / phiScale));
    return c.setHSL((60 - 60 * t) / 360, 0.75, 0.42);
  };

  // The one-human world: the human and d_min around it; with entities,
  // each drawn as its shape and d_min around the critical one (its shape
  // grown by d_min; a box grown on every side).
  const dmin = Math.max(D.dmin, 0);
  let human = null, humanShell = null, humanTrail = null;
  const things = [];
  const entityColor = (e) => e.human ? '#e67e22' :
      (e.kind === 'scripted_obstacle' ? '#5d7a99' : '#7f8c8d');
  const hold = Math.max(1, Math.round(1 / D.dt));
  const hitAt = (e, f) => e.hits.some((h) => f >= h && f < h + hold);
  const shapeOf = (e, by, mat) => {
    if (e.shape === 'box') {
      const m = new THREE.Mesh(new THREE.BoxGeometry(
          2 * (e.half[0] + by), 2 * (e.half[1] + by), 2 * (e.half[2] + by)),
          mat);
      m.rotation.z = e.angle;
      scene.add(m);
      return {node: m, place: (p) => m.position.copy(p)};
    }
    if (e.shape === 'capsule') {
      const g = capsule(mat), h = V(...e.axis);
      const r = Math.max(e.r, least) + by;
      return {node: g, place: (p) => placeCapsule(g, p.clone().sub(h),
                                                  p.clone().add(h), r)};
    }
    const m = ball(mat, (e.shape === 'sphere' ? e.r : marker) + by);
    return {node: m, place: (p) => m.position.copy(p)};
  };
  if (E) {
    for (const e of E) {
      const mat = material(entityColor(e), e.human ? undefined : 0.7);
      things.push({e: e, mat: mat, body: shapeOf(e, 0, mat),
                   shell: dmin > 0 ? shapeOf(e, dmin,
                                             material('#c0392b', 0.16)) : null,
                   trail: trailOf(e.xyz, entityColor(e))});
    }
  } else {
    human = ball(material('#e67e22'), marker);
    humanShell = dmin > 0 ? ball(material('#e67e22', 0.16), dmin) : null;
    humanTrail = trailOf(D.human, 0xe67e22);
  }

  // The camera: looking at the scene's centre from the front (-y), right
  // (+x) and above, far enough for the whole scene to fit.
  const camera = new THREE.PerspectiveCamera(40, 1.5, 0.01 * S, 100 * S);
  const controls = new OrbitControls(camera, renderer.domElement);
  let aimed = false;
  const aim = () => {
    const vertical = THREE.MathUtils.degToRad(camera.fov);
    const horizontal = 2 * Math.atan(Math.tan(vertical / 2) * camera.aspect);
    const radius = 0.5 * size.length();
    const distance = radius / Math.sin(Math.min(vertical, horizontal) / 2);
    camera.position.copy(centre).add(
        V(0.45, -1, 0.6).normalize().multiplyScalar(0.6 * distance));
    controls.target.copy(centre);
    controls.update();
  };

  // The robot's bounding box on the screen, in CSS pixels of the page:
  // each body's ends projected, grown by their projected radius.
  const ends = [];
  const armBox = () => {
    const rect = renderer.domElement.getBoundingClientRect();
    if (!rect.width || !rect.height) return;
    const tanHalf = Math.tan(THREE.MathUtils.degToRad(camera.fov) / 2);
    let x0 = Infinity, y0 = Infinity, x1 = -Infinity, y1 = -Infinity;
    const q = V(0, 0, 0);
    ends.forEach(([p, r]) => {
      const depth = -q.copy(p).applyMatrix4(camera.matrixWorldInverse).z;
      if (depth <= 0) return;
      q.copy(p).project(camera);
      const sx = (q.x + 1) / 2 * rect.width, sy = (1 - q.y) / 2 * rect.height;
      const rp = r * rect.height / (2 * depth * tanHalf);
      x0 = Math.min(x0, sx - rp); x1 = Math.max(x1, sx + rp);
      y0 = Math.min(y0, sy - rp); y1 = Math.max(y1, sy + rp);
    });
    if (!(x1 > x0)) return;
    const clip = (v, hi) => Math.max(0, Math.min(hi, v));
    const left = rect.left + window.scrollX, top = rect.top + window.scrollY;
    document.body.dataset.armBox = [
      left + clip(x0, rect.width), top + clip(y0, rect.height),
      left + clip(x1, rect.width), top + clip(y1, rect.height)
    ].map((v) => Math.round(v)).join(',');
    document.body.dataset.viewBox = [left, top, left + rect.width,
                                     top + rect.height]
                                        .map((v) => Math.round(v)).join(',');
  };

  let shown = false;
  const render = () => {
    if (!shown) return;
    renderer.render(scene, camera);
    armBox();
  };
  const resize = () => {
    const w = host.clientWidth, h = host.clientHeight;
    if (!w || !h) return;
    renderer.setSize(w, h);
    camera.aspect = w / h;
    camera.updateProjectionMatrix();
    if (!aimed) { aim(); aimed = true; }
    render();
  };
  controls.addEventListener('change', render);
  window.addEventListener('resize', resize);

  const draw = (f) => {
    const color = phiColor(D.phi[f], new THREE.Color());
    ends.length = 0;
    for (let b = 0; b < nb; b++) {
      const k = 6 * (f * nb + b);
      const a = V(D.bodies[k], D.bodies[k + 1], D.bodies[k + 2]);
      const z = V(D.bodies[k + 3], D.bodies[k + 4], D.bodies[k + 5]);
      placeCapsule(links[b], a, z, drawn[b]);
      links[b].userData.a.material.color.copy(
          b === D.cbody[f] ? color : neutral);
      ends.push([a, drawn[b]], [z, drawn[b]]);
    }
    placeCapsule(segment, at(D.cr, f), at(D.co, f), 0.2 * least);
    goalMarker.position.copy(at(D.goal, f));
    showTrail(robotTrail, f);
    if (E) {
      const c = D.critical[f];
      things.forEach((t, k) => {
        const p = at(t.e.xyz, f);
        t.body.place(p);
        t.mat.color.set(hitAt(t.e, f) ? '#e74c3c' : entityColor(t.e));
        if (t.shell) {
          t.shell.node.visible = k === c;
          t.shell.place(p);
        }
        showTrail(t.trail, f);
      });
    } else {
      const p = at(D.human, f);
      human.position.copy(p);
      if (humanShell) humanShell.position.copy(p);
      showTrail(humanTrail, f);
    }
    render();
  };
  const gl = renderer.getContext();
  const info = gl.getExtension('WEBGL_debug_renderer_info');
  document.body.dataset.webgl = (renderer.capabilities.isWebGL2 ? 'webgl2: ' :
      'webgl: ') + gl.getParameter(info ? info.UNMASKED_RENDERER_WEBGL :
                                          gl.RENDERER);
  R.on({
    draw: draw,
    view: (v) => {
      shown = v === '3d';
      if (shown) resize();
    }
  });
}
if (R) start3d().catch((e) => R.unavailable('the 3-D view failed: ' + e.message));
