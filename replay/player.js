// gaitlab's replay player: plays back one run, or two side by side on one timeline, from the
// data `gaitlab run` / `gaitlab replay` inline into replay.html (a <script id="gaitlab-data">
// of JSON with base64 typed arrays). Bundled with three.js into one script by esbuild, so the
// page needs no server and no network.
//
// Link poses come from the recorded base pose and joint angles through the robot's own
// kinematic tree (the scene graph: mount, then per joint its origin, its fixed rotation and
// its turn about the axis, as gaitlab's forward kinematics composes them); the page
// interpolates between records. window.gaitlab exposes what the browser test checks.
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';

const data = JSON.parse(document.getElementById('gaitlab-data').textContent);

function decode(text) {
  const binary = atob(text);
  const out = new Uint8Array(binary.length);
  for (let i = 0; i < binary.length; ++i) out[i] = binary.charCodeAt(i);
  return out;
}
const floats = (text) => new Float32Array(decode(text).buffer);

const FORCE_SCALE = 0.02; // m of arrow per N
const COLORS = { normal: 0x2f6fdf, friction: 0x1a9e4a, slipping: 0xe02020 };
const EVENT_COLORS = { slip: '#e02020', unreachable: '#e08a00', fell: '#000000', divergence: '#8000c0' };

// ---- page layout ----------------------------------------------------------------------
const style = document.createElement('style');
style.textContent = `
  body { margin: 0; font: 13px system-ui, sans-serif; background: #f4f4f2; overflow: hidden; }
  #view { position: absolute; left: 0; top: 0; right: 0; bottom: 118px; }
  #bar { position: absolute; left: 0; right: 0; bottom: 0; height: 118px; background: #fff;
         border-top: 1px solid #ccc; padding: 4px 10px; box-sizing: border-box; }
  #bar .row { display: flex; gap: 10px; align-items: center; }
  #scrub { flex: 1; }
  #timeline { width: 100%; height: 64px; display: block; cursor: pointer; }
  .panel { position: absolute; top: 8px; background: rgba(255,255,255,.88); padding: 6px 9px;
           border-radius: 4px; line-height: 1.45; pointer-events: none; white-space: pre; }
  #error { position: absolute; top: 40%; width: 100%; text-align: center; color: #a00; }`;
document.head.appendChild(style);
document.body.insertAdjacentHTML('beforeend', `
  <div id="view"></div>
  <div id="bar">
    <div class="row">
      <button id="play">Play</button>
      <label>speed <select id="speed">
        <option>0.1</option><option>0.25</option><option>0.5</option><option selected>1</option>
        <option>2</option><option>5</option><option>10</option></select></label>
      <label><input type="checkbox" id="follow" checked> follow</label>
      <label>foot <select id="foot"></select></label>
      <span id="clock"></span>
      <input id="scrub" type="range" min="0" max="10000" value="0">
    </div>
    <canvas id="timeline"></canvas>
  </div>`);
const view = document.getElementById('view');

// ---- one run's scene --------------------------------------------------------------------
function matrix3(m) { // row-major 3x3 from gaitlab to a THREE.Matrix4
  return new THREE.Matrix4().set(m[0], m[1], m[2], 0, m[3], m[4], m[5], 0, m[6], m[7], m[8], 0,
                                 0, 0, 0, 1);
}

function terrainMesh(t) {
  const heights = floats(t.heights), measured = t.measured ? decode(t.measured) : null;
  const geometry = new THREE.BufferGeometry();
  const positions = new Float32Array(t.nx * t.ny * 3), colors = new Float32Array(t.nx * t.ny * 3);
  let lo = Infinity, hi = -Infinity;
  for (const h of heights) { lo = Math.min(lo, h); hi = Math.max(hi, h); }
  const span = Math.max(hi - lo, 1e-6);
  for (let iy = 0; iy < t.ny; ++iy) {
    for (let ix = 0; ix < t.nx; ++ix) {
      const k = iy * t.nx + ix, h = heights[k];
      positions.set([t.origin[0] + ix * t.resolution, t.origin[1] + iy * t.resolution, h], 3 * k);
      const u = (h - lo) / span;
      // Measured cells grey-green by height; cells a terrain source filled in, sand.
      const c = measured && !measured[k] ? [0.86, 0.72, 0.45] : [0.45 + 0.3 * u, 0.55 + 0.3 * u, 0.45 + 0.2 * u];
      colors.set(c, 3 * k);
    }
  }
  const index = [];
  for (let iy = 0; iy + 1 < t.ny; ++iy) {
    for (let ix = 0; ix + 1 < t.nx; ++ix) {
      const a = iy * t.nx + ix, b = a + 1, c = a + t.nx, d = c + 1;
      index.push(a, b, d, a, d, c);
    }
  }
  geometry.setAttribute('position', new THREE.BufferAttribute(positions, 3));
  geometry.setAttribute('color', new THREE.BufferAttribute(colors, 3));
  geometry.setIndex(index);
  geometry.computeVertexNormals();
  return new THREE.Mesh(geometry, new THREE.MeshLambertMaterial({ vertexColors: true }));
}

// A cylinder from the origin to `to`, in the frame it is added to.
function rod(to, radius, material) {
  const length = to.length();
  const mesh = new THREE.Mesh(new THREE.CylinderGeometry(radius, radius, Math.max(length, 1e-4), 12), material);
  mesh.position.copy(to).multiplyScalar(0.5);
  if (length > 0) mesh.quaternion.setFromUnitVectors(new THREE.Vector3(0, 1, 0), to.clone().normalize());
  return mesh;
}

// A URDF <visual>: box, sphere, cylinder (along its z) or mesh (the page's list, scaled).
function visualMesh(v, meshes, material) {
  let geometry;
  if (v.kind === 'box') geometry = new THREE.BoxGeometry(v.size[0], v.size[1], v.size[2]);
  else if (v.kind === 'sphere') geometry = new THREE.SphereGeometry(v.size[0], 20, 12);
  else if (v.kind === 'cylinder') geometry = new THREE.CylinderGeometry(v.size[0], v.size[0], v.size[1], 20).rotateX(Math.PI / 2);
  else {
    const m = meshes[v.mesh];
    geometry = new THREE.BufferGeometry();
    geometry.setAttribute('position', new THREE.BufferAttribute(floats(m.positions), 3));
    geometry.setIndex(new THREE.BufferAttribute(new Uint32Array(decode(m.indices).buffer), 1));
    geometry.scale(v.size[0], v.size[1], v.size[2]);
    geometry.computeVertexNormals();
  }
  const mesh = new THREE.Mesh(geometry, material);
  mesh.position.fromArray(v.position);
  mesh.quaternion.setFromRotationMatrix(matrix3(v.rotation));
  mesh.userData.visualMesh = v.kind === 'mesh'; // counted by the browser test in the scene
  return mesh;
}

class RunView {
  constructor(run) {
    this.run = run;
    this.n = run.frames;
    this.time = floats(run.time);
    this.base = floats(run.base);
    this.q = floats(run.q);
    this.feet = floats(run.feet);
    this.normal = floats(run.normal);
    this.friction = floats(run.friction);
    this.contact = decode(run.contact);
    this.slipping = decode(run.slipping);
    this.swing = decode(run.swing);
    this.cog = floats(run.cog);
    this.readout = floats(run.readout);
    this.legs = run.robot.legs;
    this.jointCount = this.legs.reduce((s, l) => s + l.joints.length, 0);
    this.scene = new THREE.Scene();
    this.scene.background = new THREE.Color(0xdde6ee);
    this.scene.add(new THREE.HemisphereLight(0xffffff, 0x667755, 2.2));
    const sun = new THREE.DirectionalLight(0xffffff, 1.6);
    sun.position.set(2, -3, 5);
    this.scene.add(sun);
    this.scene.add(terrainMesh(run.terrain));
    this.buildRobot();
    this.buildMarks();
  }

  buildRobot() {
    const bodyMaterial = new THREE.MeshLambertMaterial({ color: 0x3a4a5c });
    const linkMaterial = new THREE.MeshLambertMaterial({ color: 0xd08a2a });
    const footMaterial = new THREE.MeshLambertMaterial({ color: 0x222222 });
    this.body = new THREE.Group();
    this.scene.add(this.body);
    // The body as the robot file shows it (its visuals), else its collision shapes.
    const visuals = this.run.robot.body_visuals;
    for (const v of visuals) this.body.add(visualMesh(v, this.run.meshes, bodyMaterial));
    const shapes = visuals.length ? [] : this.run.robot.body;
    for (const s of shapes) {
      const geometry = s.kind === 'box' ? new THREE.BoxGeometry(s.size[0], s.size[1], s.size[2])
        : s.kind === 'sphere' ? new THREE.SphereGeometry(s.size[0], 20, 12)
          : new THREE.CylinderGeometry(s.size[0], s.size[0], s.size[1], 20).rotateX(Math.PI / 2);
      const mesh = new THREE.Mesh(geometry, bodyMaterial);
      mesh.position.fromArray(s.position);
      mesh.quaternion.setFromRotationMatrix(matrix3(s.rotation));
      this.body.add(mesh);
    }
    if (shapes.length === 0 && visuals.length === 0) { // no shapes: a plate spanning the leg mounts
      const box = new THREE.Box3();
      for (const leg of this.legs) box.expandByPoint(new THREE.Vector3().fromArray(leg.mount));
      const size = box.getSize(new THREE.Vector3());
      const plate = new THREE.Mesh(new THREE.BoxGeometry(size.x + 0.02, size.y + 0.02, 0.03), bodyMaterial);
      plate.position.copy(box.getCenter(new THREE.Vector3()));
      this.body.add(plate);
    }
    this.turns = []; // per joint, in the robot's joint order: [object, axis]
    this.footMarks = [];
    for (const leg of this.legs) {
      let frame = new THREE.Group();
      frame.position.fromArray(leg.mount);
      frame.quaternion.setFromRotationMatrix(matrix3(leg.mount_rotation));
      this.body.add(frame);
      const radius = Math.max(0.25 * leg.foot_radius, 0.004);
      leg.joints.forEach((joint, j) => {
        const fixed = new THREE.Group();
        fixed.position.fromArray(joint.origin);
        fixed.quaternion.setFromRotationMatrix(matrix3(joint.origin_rotation));
        frame.add(fixed);
        const turn = new THREE.Group();
        fixed.add(turn);
        this.turns.push([turn, new THREE.Vector3().fromArray(joint.axis)]);
        // The link as the robot file shows it, else a rod to the next joint (or the foot).
        for (const v of joint.visuals) turn.add(visualMesh(v, this.run.meshes, linkMaterial));
        const next = j + 1 < leg.joints.length ? leg.joints[j + 1].origin : leg.foot;
        if (!joint.visuals.length) turn.add(rod(new THREE.Vector3().fromArray(next), radius, linkMaterial));
        frame = turn;
      });
      const foot = new THREE.Mesh(new THREE.SphereGeometry(Math.max(leg.foot_radius, 0.004), 16, 10), footMaterial);
      foot.position.fromArray(leg.foot);
      frame.add(foot);
      this.footMarks.push(foot);
    }
  }

  buildMarks() {
    const run = this.run;
    for (const w of run.waypoints) {
      const mark = new THREE.Mesh(new THREE.ConeGeometry(0.03, 0.12, 16).rotateX(Math.PI / 2),
        new THREE.MeshLambertMaterial({ color: 0x7a2ad0 }));
      mark.position.set(w[0], w[1], w[2] + 0.06);
      this.scene.add(mark);
    }
    const track = new THREE.BufferGeometry();
    track.setAttribute('position', new THREE.BufferAttribute(this.cog, 3));
    this.scene.add(new THREE.Line(track, new THREE.LineBasicMaterial({ color: 0x7a2ad0 })));
    this.cogMark = new THREE.Mesh(new THREE.SphereGeometry(0.012, 12, 8), new THREE.MeshBasicMaterial({ color: 0x7a2ad0 }));
    this.scene.add(this.cogMark);
    const support = new THREE.BufferGeometry();
    support.setAttribute('position', new THREE.BufferAttribute(new Float32Array(3 * (this.legs.length + 1)), 3));
    this.support = new THREE.LineLoop(support, new THREE.LineBasicMaterial({ color: 0x0a6e6e }));
    this.scene.add(this.support);
    this.arrows = this.legs.map(() => ({
      normal: new THREE.ArrowHelper(new THREE.Vector3(0, 0, 1), new THREE.Vector3(), 0.1, COLORS.normal),
      friction: new THREE.ArrowHelper(new THREE.Vector3(1, 0, 0), new THREE.Vector3(), 0.1, COLORS.friction),
    }));
    for (const a of this.arrows) { this.scene.add(a.normal); this.scene.add(a.friction); }
  }

  duration() { return this.time[this.n - 1] - this.time[0]; }

  // The record at or before t, and the fraction of the way to the next. Times are held as
  // float32: t is compared as one, so that seeking to a record's time shows that record (0.17
  // is 0.1700000018 in float32, after the double 0.17).
  locate(time_s) {
    const time = this.time;
    const t = Math.fround(time_s);
    if (t <= time[0]) return [0, 0];
    if (t >= time[this.n - 1]) return [this.n - 1, 0];
    let lo = 0, hi = this.n - 1;
    while (hi - lo > 1) { const mid = (lo + hi) >> 1; if (time[mid] <= t) lo = mid; else hi = mid; }
    return [lo, (t - time[lo]) / (time[hi] - time[lo])];
  }

  show(t) {
    const [k, a] = this.locate(t);
    const k1 = Math.min(k + 1, this.n - 1);
    const lerp = (arr, stride, i) => arr[k * stride + i] * (1 - a) + arr[k1 * stride + i] * a;
    const b = this.base;
    this.body.position.set(lerp(b, 7, 0), lerp(b, 7, 1), lerp(b, 7, 2));
    const q0 = new THREE.Quaternion(b[7 * k + 3], b[7 * k + 4], b[7 * k + 5], b[7 * k + 6]);
    const q1 = new THREE.Quaternion(b[7 * k1 + 3], b[7 * k1 + 4], b[7 * k1 + 5], b[7 * k1 + 6]);
    this.body.quaternion.copy(q0.slerp(q1, a));
    this.turns.forEach(([turn, axis], j) => turn.quaternion.setFromAxisAngle(axis, lerp(this.q, this.jointCount, j)));
    this.scene.updateMatrixWorld(true);
    this.cogMark.position.set(lerp(this.cog, 3, 0), lerp(this.cog, 3, 1), lerp(this.cog, 3, 2));
    // Support polygon: the convex hull of the feet in contact (or planned stance, kinematic).
    const down = [];
    this.legs.forEach((leg, l) => {
      const f = k * this.legs.length + l;
      const inContact = this.run.sensed ? this.contact[f] : !this.swing[f];
      const p = this.footMarks[l].getWorldPosition(new THREE.Vector3());
      if (inContact) down.push(p);
      const arrows = this.arrows[l];
      const normal = new THREE.Vector3(lerp(this.normal, 3 * this.legs.length, 3 * l), lerp(this.normal, 3 * this.legs.length, 3 * l + 1), lerp(this.normal, 3 * this.legs.length, 3 * l + 2));
      const friction = new THREE.Vector3(lerp(this.friction, 3 * this.legs.length, 3 * l), lerp(this.friction, 3 * this.legs.length, 3 * l + 1), lerp(this.friction, 3 * this.legs.length, 3 * l + 2));
      const base = p.clone().add(new THREE.Vector3(0, 0, -leg.foot_radius));
      for (const [arrow, force] of [[arrows.normal, normal], [arrows.friction, friction]]) {
        const size = force.length();
        arrow.visible = size > 0.05;
        if (!arrow.visible) continue;
        arrow.position.copy(base);
        arrow.setDirection(force.clone().normalize());
        arrow.setLength(Math.max(size * FORCE_SCALE, 0.02), 0.015, 0.01);
      }
      arrows.friction.setColor(this.slipping[f] ? COLORS.slipping : COLORS.friction);
    });
    const hull = convexHull(down);
    const positions = this.support.geometry.attributes.position;
    for (let i = 0; i <= this.legs.length; ++i) {
      const p = hull.length ? hull[Math.min(i, hull.length - 1)] : this.body.position;
      positions.setXYZ(i, p.x, p.y, p.z - (hull.length ? this.legs[0].foot_radius : 0));
    }
    positions.needsUpdate = true;
    this.support.geometry.setDrawRange(0, hull.length);
    return k;
  }
}

// Gift wrapping in the xy plane (at most a few feet).
function convexHull(points) {
  if (points.length < 3) return points.slice();
  const hull = [];
  let start = points.reduce((a, p) => (p.x < a.x || (p.x === a.x && p.y < a.y) ? p : a), points[0]);
  let current = start;
  do {
    hull.push(current);
    let candidate = points[0] === current ? points[1] : points[0];
    for (const p of points) {
      const cross = (candidate.x - current.x) * (p.y - current.y) - (candidate.y - current.y) * (p.x - current.x);
      if (p !== current && cross < 0) candidate = p;
    }
    current = candidate;
  } while (current !== start && hull.length <= points.length);
  return hull;
}

// ---- the page ---------------------------------------------------------------------------
let renderer;
try {
  renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
} catch (e) {
  document.body.insertAdjacentHTML('beforeend', `<div id="error">This page needs WebGL: ${e.message}</div>`);
  throw e;
}
renderer.setPixelRatio(window.devicePixelRatio || 1);
renderer.setScissorTest(true);
view.appendChild(renderer.domElement);
const runs = data.runs.map((r) => new RunView(r));
const duration = Math.max(...runs.map((r) => r.duration()));
const start = Math.min(...runs.map((r) => r.time[0]));

const camera = new THREE.PerspectiveCamera(45, 1, 0.01, 200);
camera.up.set(0, 0, 1);
const first = runs[0];
first.show(start);
const target0 = first.body.position.clone();
camera.position.copy(target0).add(new THREE.Vector3(-0.9, -1.3, 0.9));
const controls = new OrbitControls(camera, renderer.domElement);
controls.target.copy(target0);
controls.update();

const panels = runs.map((r, i) => {
  const p = document.createElement('div');
  p.className = 'panel';
  view.appendChild(p);
  return p;
});
const footSelect = document.getElementById('foot');
first.legs.forEach((leg, l) => footSelect.insertAdjacentHTML('beforeend', `<option value="${l}">${leg.name}</option>`));
const decimated = runs.some((r) => r.run.terrain.decimation > 1);

let t = start, playing = false, speed = 1, follow = true;
const cameras = runs.map(() => camera.clone());

function layout() {
  const w = view.clientWidth, h = view.clientHeight;
  renderer.setSize(w, h);
  panels.forEach((p, i) => { p.style.left = `${8 + (i * w) / runs.length}px`; });
  drawTimeline();
}

function render() {
  const w = view.clientWidth, h = view.clientHeight, width = w / runs.length;
  const offset = camera.position.clone().sub(controls.target);
  const footIndex = Number(footSelect.value || 0);
  runs.forEach((r, i) => {
    const k = r.show(t);
    const cam = cameras[i];
    cam.copy(camera);
    cam.aspect = width / h;
    if (follow) {
      cam.position.copy(r.body.position).add(offset);
      cam.lookAt(r.body.position);
    }
    cam.updateProjectionMatrix();
    cam.updateMatrixWorld();
    renderer.setViewport(i * width, 0, width, h);
    renderer.setScissor(i * width, 0, width, h);
    renderer.render(r.scene, cam);
    const ro = r.readout, f = k * r.legs.length + footIndex;
    const nf = Math.hypot(r.normal[3 * f], r.normal[3 * f + 1], r.normal[3 * f + 2]);
    const ff = Math.hypot(r.friction[3 * f], r.friction[3 * f + 1], r.friction[3 * f + 2]);
    const leg = r.legs[footIndex];
    panels[i].textContent = `${r.run.title}\n` +
      `t ${t.toFixed(2)} s   speed ${ro[3 * k].toFixed(3)} m/s\n` +
      `roll ${(ro[3 * k + 1] * 1000).toFixed(1)} mrad   pitch ${(ro[3 * k + 2] * 1000).toFixed(1)} mrad\n` +
      (leg ? `${leg.name}: normal ${nf.toFixed(2)} N, friction ${ff.toFixed(2)} N${r.slipping[f] ? ', slipping' : ''}\n` : '') +
      r.run.notes.map((n) => `${n}\n`).join('') +
      (r.run.every > 1 ? `one record in ${r.run.every} shown (${r.n} frames)\n` : '') +
      (decimated && i === 0 ? `terrain decimated ${r.run.terrain.decimation}x for display (${r.run.terrain.cells.join(' x ')} cells)\n` : '');
  });
  document.getElementById('clock').textContent = `${(t - start).toFixed(2)} / ${duration.toFixed(2)} s`;
  document.getElementById('scrub').value = String(Math.round(((t - start) / Math.max(duration, 1e-9)) * 10000));
  drawPlayhead();
}

// The timeline: each run's gait diagram (a row per leg, black in swing) and its events.
const timeline = document.getElementById('timeline');
let timelineImage = null;
function drawTimeline() {
  const ratio = window.devicePixelRatio || 1;
  timeline.width = timeline.clientWidth * ratio;
  timeline.height = timeline.clientHeight * ratio;
  const g = timeline.getContext('2d');
  g.clearRect(0, 0, timeline.width, timeline.height);
  const band = timeline.height / runs.length;
  runs.forEach((r, i) => {
    const legs = r.legs.length, row = (band - 6) / legs;
    const x = (time) => ((time - start) / Math.max(duration, 1e-9)) * timeline.width;
    g.fillStyle = '#222';
    for (let l = 0; l < legs; ++l) {
      for (let k = 0; k + 1 < r.n; ++k) {
        if (r.swing[k * legs + l]) g.fillRect(x(r.time[k]), i * band + l * row, Math.max(1, x(r.time[k + 1]) - x(r.time[k])), row * 0.8);
      }
    }
    for (const e of r.run.events) {
      g.fillStyle = EVENT_COLORS[e.type] || '#666';
      const l = r.legs.findIndex((leg) => leg.name === e.subject);
      g.fillRect(x(e.time) - 1, l >= 0 ? i * band + l * row : i * band, 2, l >= 0 ? row : band - 6);
    }
  });
  timelineImage = g.getImageData(0, 0, timeline.width, timeline.height);
}
function drawPlayhead() {
  if (!timelineImage) return;
  const g = timeline.getContext('2d');
  g.putImageData(timelineImage, 0, 0);
  g.fillStyle = '#1060ff';
  g.fillRect(((t - start) / Math.max(duration, 1e-9)) * timeline.width - 1, 0, 2, timeline.height);
}

function seek(time) { t = Math.min(Math.max(time, start), start + duration); render(); }
document.getElementById('play').onclick = () => { playing = !playing; };
document.getElementById('speed').onchange = (e) => { speed = Number(e.target.value); };
document.getElementById('follow').onchange = (e) => { follow = e.target.checked; render(); };
footSelect.onchange = render;
document.getElementById('scrub').oninput = (e) => { playing = false; seek(start + (Number(e.target.value) / 10000) * duration); };
timeline.onclick = (e) => { playing = false; seek(start + (e.offsetX / timeline.clientWidth) * duration); };
controls.addEventListener('change', () => { if (!playing) render(); });
window.addEventListener('resize', () => { layout(); render(); });

let last = performance.now();
function tick(now) {
  const dt = (now - last) / 1000;
  last = now;
  if (playing) {
    t += dt * speed;
    if (t >= start + duration) { t = start + duration; playing = false; }
    render();
  }
  document.getElementById('play').textContent = playing ? 'Pause' : 'Play';
  requestAnimationFrame(tick);
}
layout();
render();
requestAnimationFrame(tick);

// What the browser test reads and drives.
const worldToScreen = (i, p) => {
  const v = p.clone().project(cameras[i]);
  const width = view.clientWidth / runs.length;
  return [(v.x + 1) / 2 * width + i * width, (1 - v.y) / 2 * view.clientHeight];
};
window.gaitlab = {
  frames: runs.map((r) => r.n),
  start,
  duration,
  seek,
  time: () => t,
  play: () => { playing = true; },
  pause: () => { playing = false; },
  setFollow: (on) => { follow = on; document.getElementById('follow').checked = on; render(); },
  // The body as drawn, and a recorded point, in page pixels.
  bodyScreen: (i) => worldToScreen(i, runs[i].body.getWorldPosition(new THREE.Vector3())),
  pointScreen: (i, xyz) => worldToScreen(i, new THREE.Vector3(...xyz)),
  // The foot as this page's kinematics places it, and as gaitlab's did (recorded frame k).
  footWorld: (i, l) => runs[i].footMarks[l].getWorldPosition(new THREE.Vector3()).toArray(),
  recordedFoot: (i, k, l) => Array.from(runs[i].feet.slice(3 * (k * runs[i].legs.length + l), 3 * (k * runs[i].legs.length + l) + 3)),
  recordTime: (i, k) => runs[i].time[k],
  frictionArrow: (i, l) => ({ visible: runs[i].arrows[l].friction.visible, color: runs[i].arrows[l].friction.line.material.color.getHexString() }),
  legs: (i) => runs[i].legs.map((l) => l.name),
  // How many triangles of the robot's visual meshes the scene holds (counted in the scene's
  // geometry, not in the page's data).
  meshTriangles: (i) => {
    let n = 0;
    runs[i].scene.traverse((o) => {
      if (o.isMesh && o.userData.visualMesh) n += (o.geometry.index ? o.geometry.index.count : o.geometry.attributes.position.count) / 3;
    });
    return n;
  },
  // The camera run i is drawn with: its pose (position, and its right, up and viewing axes in
  // the world), vertical field of view (degrees), aspect and the view's pixel rectangle, for
  // the test's own projection.
  camera: (i) => {
    const c = cameras[i], q = c.quaternion;
    const width = view.clientWidth / runs.length;
    return {
      position: c.position.toArray(),
      right: new THREE.Vector3(1, 0, 0).applyQuaternion(q).toArray(),
      up: new THREE.Vector3(0, 1, 0).applyQuaternion(q).toArray(),
      forward: new THREE.Vector3(0, 0, -1).applyQuaternion(q).toArray(),
      fov: c.fov,
      aspect: c.aspect,
      viewport: [i * width, 0, width, view.clientHeight],
    };
  },
  forceScale: FORCE_SCALE,
  footRadius: (i, l) => runs[i].legs[l].foot_radius,
  ready: true,
};
