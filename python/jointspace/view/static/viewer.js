// jointspace viewer: draws the arm from the link frames the server computes (the maths stays in
// the Rust core; this file only draws and forwards). World frame is z-up, metres.
import * as THREE from "three";
import { OrbitControls } from "./vendor/OrbitControls.min.js";
import { TransformControls } from "./vendor/TransformControls.min.js";

const $ = (id) => document.getElementById(id);

async function api(path, body) {
  const init = body === undefined ? {} : {
    method: "POST", headers: { "Content-Type": "application/json" }, body: JSON.stringify(body),
  };
  const response = await fetch(path, init);
  const data = await response.json();
  if (!response.ok) throw new Error(data.error || `${path}: HTTP ${response.status}`);
  return data;
}

// A 4x4 row-major nested array -> THREE.Matrix4 (Matrix4.set takes row-major arguments).
function toMatrix4(T) {
  const m = new THREE.Matrix4();
  m.set(...T[0], ...T[1], ...T[2], ...T[3]);
  return m;
}
function fromMatrix4(m) {
  const e = m.elements; // column-major
  return [0, 1, 2, 3].map((r) => [0, 1, 2, 3].map((c) => e[c * 4 + r]));
}
const origin = (T) => new THREE.Vector3(T[0][3], T[1][3], T[2][3]);
const zAxis = (T) => new THREE.Vector3(T[0][2], T[1][2], T[2][2]);

const state = {
  robot: null, q: [], T: null, frames: [], manipulability: null,
  ik: null, solutionIndex: 0, dragging: false, requestId: 0,
};

// ---- scene -------------------------------------------------------------------------------
const container = $("scene");
const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
renderer.setPixelRatio(window.devicePixelRatio);
container.appendChild(renderer.domElement);
const scene = new THREE.Scene();
scene.background = new THREE.Color(0x20242b);
const camera = new THREE.PerspectiveCamera(45, 1, 0.01, 100);
camera.up.set(0, 0, 1);
scene.add(new THREE.HemisphereLight(0xffffff, 0x404050, 1.6));
const sun = new THREE.DirectionalLight(0xffffff, 2.0);
sun.position.set(3, -2, 5);
scene.add(sun);
const orbit = new OrbitControls(camera, renderer.domElement);
orbit.enableDamping = false;

const arm = new THREE.Group();
scene.add(arm);
const framesGroup = new THREE.Group();
framesGroup.visible = false;
scene.add(framesGroup);

const linkMaterial = new THREE.MeshStandardMaterial({ color: 0xd9a441, metalness: 0.2, roughness: 0.5 });
const jointMaterial = new THREE.MeshStandardMaterial({ color: 0x4f7cc4, metalness: 0.2, roughness: 0.45 });
const prismaticMaterial = new THREE.MeshStandardMaterial({ color: 0x59a86b, metalness: 0.2, roughness: 0.45 });
const toolMaterial = new THREE.MeshStandardMaterial({ color: 0xcc4444, metalness: 0.1, roughness: 0.5 });
const unitCylinder = new THREE.CylinderGeometry(1, 1, 1, 32); // along +y, height 1
const Y = new THREE.Vector3(0, 1, 0);
let links = [], discs = [], axes = [], toolMarker = null, scale = 1;

// Orients a unit cylinder (along y) from point a to point b with radius r.
function placeCylinder(mesh, a, b, r) {
  const d = new THREE.Vector3().subVectors(b, a);
  const length = d.length();
  mesh.visible = length > 1e-9;
  if (!mesh.visible) return;
  mesh.position.copy(a).addScaledVector(d, 0.5);
  mesh.quaternion.setFromUnitVectors(Y, d.divideScalar(length));
  mesh.scale.set(r, length, r);
}

// A frame as three solid rods drawn over the arm: x red, y green, z blue.
const axisMaterials = [0xff3030, 0x30e030, 0x3070ff].map(
  (color) => new THREE.MeshBasicMaterial({ color, depthTest: false, transparent: true, opacity: 0.95 }),
);
function triad(length, radius) {
  const group = new THREE.Group();
  const directions = [new THREE.Vector3(1, 0, 0), new THREE.Vector3(0, 1, 0), new THREE.Vector3(0, 0, 1)];
  directions.forEach((d, k) => {
    const rod = new THREE.Mesh(unitCylinder, axisMaterials[k]);
    placeCylinder(rod, new THREE.Vector3(), d.clone().multiplyScalar(length), radius);
    rod.renderOrder = 10;
    group.add(rod);
  });
  return group;
}

function buildArm(robot, frames) {
  // Size from the drawn arm: the sum of the distances between consecutive frame origins.
  let reach = 0;
  for (let i = 1; i < frames.length; i++) reach += origin(frames[i]).distanceTo(origin(frames[i - 1]));
  scale = Math.max(reach, 0.2);
  const n = robot.n;
  links = [];
  for (let i = 0; i < 2 * n + 1; i++) { // two pieces per link (see drawArm), and n -> tool
    const mesh = new THREE.Mesh(unitCylinder, linkMaterial);
    links.push(mesh);
    arm.add(mesh);
  }
  discs = [];
  for (let j = 0; j < n; j++) {
    const mesh = new THREE.Mesh(unitCylinder, robot.joint_kinds[j] === "prismatic" ? prismaticMaterial : jointMaterial);
    discs.push(mesh);
    arm.add(mesh);
  }
  toolMarker = new THREE.Mesh(new THREE.SphereGeometry(1, 24, 16), toolMaterial);
  arm.add(toolMarker);
  axes = [];
  for (let i = 0; i <= frames.length; i++) { // frames 0..n and the tool
    const a = triad(0.14 * scale, 0.006 * scale);
    a.matrixAutoUpdate = false;
    axes.push(a);
    framesGroup.add(a);
  }
  const grid = new THREE.GridHelper(Math.ceil(2.4 * scale * 10) / 10, 24, 0x555a63, 0x3a3f47);
  grid.rotation.x = Math.PI / 2; // the XY plane (z up)
  scene.add(grid);
  // Look at the middle of the frame origins and the tool, from the front right, a little above.
  const box = new THREE.Box3();
  frames.forEach((F) => box.expandByPoint(origin(F)));
  box.expandByPoint(origin(robot.T));
  const centre = box.getCenter(new THREE.Vector3());
  orbit.target.copy(centre);
  camera.position.copy(centre).add(new THREE.Vector3(1.05, -1.25, 0.7).multiplyScalar(scale));
  orbit.update();
  gizmo.size = 0.8;
  targetMarker.scale.setScalar(0.04 * scale);
}

function drawArm(frames, T) {
  const n = state.robot.n;
  const r = 0.025 * scale;
  // Link i joins frame origins i and i+1 in two straight pieces meeting on a joint axis: in
  // standard DH first d along z_i then a along x_{i+1}; in modified DH (and URDF) first a along
  // x_i then d along z_{i+1}. (Drawing only: the elbow point is the projection on that axis.)
  const standard = state.robot.joint_frames[0] === 0;
  for (let i = 0; i < n; i++) {
    const a = origin(frames[i]), b = origin(frames[i + 1]);
    const d = new THREE.Vector3().subVectors(b, a);
    const elbow = standard
      ? a.clone().addScaledVector(zAxis(frames[i]), d.dot(zAxis(frames[i])))
      : b.clone().addScaledVector(zAxis(frames[i + 1]), -d.dot(zAxis(frames[i + 1])));
    placeCylinder(links[2 * i], a, elbow, r);
    placeCylinder(links[2 * i + 1], elbow, b, r);
  }
  placeCylinder(links[2 * n], origin(frames[n]), origin(T), 0.6 * r);
  for (let j = 0; j < n; j++) {
    const F = frames[state.robot.joint_frames[j]];
    const p = origin(F), z = zAxis(F);
    const h = (state.robot.joint_kinds[j] === "prismatic" ? 1.2 : 1.0) * 2.6 * r;
    placeCylinder(discs[j], p.clone().addScaledVector(z, -h / 2), p.clone().addScaledVector(z, h / 2), 1.7 * r);
  }
  toolMarker.position.copy(origin(T));
  toolMarker.scale.setScalar(1.1 * r);
  [...frames, T].forEach((F, i) => { axes[i].matrix.copy(toMatrix4(F)); });
}

// ---- panel -------------------------------------------------------------------------------
const revolute = (j) => state.robot.joint_kinds[j] !== "prismatic";
const toDisplay = (j, v) => (revolute(j) ? (v * 180) / Math.PI : v * 1000); // deg or mm
const fromDisplay = (j, v) => (revolute(j) ? (v * Math.PI) / 180 : v / 1000);
let sliders = [], outputs = [];

function buildPendant(robot) {
  const box = $("joints");
  sliders = []; outputs = [];
  robot.joint_names.forEach((name, j) => {
    const row = document.createElement("div");
    row.className = "joint";
    const label = document.createElement("label");
    label.textContent = `${j + 1} ${name}`;
    label.title = `joint ${j + 1} '${name}' (${robot.joint_kinds[j]})`;
    const input = document.createElement("input");
    input.type = "range";
    input.id = `joint-${j + 1}`;
    const [lo, hi] = robot.qlim[j];
    const fallback = revolute(j) ? Math.PI : 1.0;
    input.min = toDisplay(j, lo ?? -fallback);
    input.max = toDisplay(j, hi ?? fallback);
    input.step = revolute(j) ? 0.01 : 0.1;
    const out = document.createElement("output");
    input.addEventListener("input", () => {
      const q = state.q.slice();
      q[j] = fromDisplay(j, Number(input.value));
      setJoints(q);
    });
    row.append(label, input, out);
    box.append(row);
    sliders.push(input); outputs.push(out);
  });
}

function showPendant() {
  state.q.forEach((v, j) => {
    sliders[j].value = toDisplay(j, v);
    const [lo, hi] = state.robot.qlim[j];
    outputs[j].className = (lo !== null && v < lo) || (hi !== null && v > hi) ? "error" : "";
    outputs[j].title = outputs[j].className ? "outside the joint limits" : "";
    outputs[j].textContent = revolute(j) ? `${toDisplay(j, v).toFixed(2)}°` : `${toDisplay(j, v).toFixed(1)} mm`;
  });
  const rows = state.T.map((row) => `<tr>${row.map((v) => `<td>${(Math.abs(v) < 5e-13 ? 0 : v).toFixed(4)}</td>`).join("")}</tr>`);
  $("tool-pose").innerHTML = rows.join("");
  $("manipulability").textContent = state.manipulability.toPrecision(5);
}

function applyGeometry(g) {
  state.q = g.q; state.T = g.T; state.frames = g.frames; state.manipulability = g.manipulability;
  drawArm(g.frames, g.T);
  showPendant();
  if (!state.dragging && !state.targetPinned) placeTarget(g.T);
}

// ---- IK target ---------------------------------------------------------------------------
const targetMarker = new THREE.Mesh(new THREE.BoxGeometry(1, 1, 1), new THREE.MeshStandardMaterial({ color: 0xff66cc, transparent: true, opacity: 0.6 }));
targetMarker.add(new THREE.AxesHelper(2.5));
scene.add(targetMarker);
const gizmo = new TransformControls(camera, renderer.domElement);
gizmo.attach(targetMarker);
scene.add(gizmo.getHelper());
gizmo.addEventListener("dragging-changed", (e) => {
  orbit.enabled = !e.value;
  state.dragging = e.value;
  if (!e.value) solveFor(targetPose());
});
gizmo.addEventListener("objectChange", () => { if (state.dragging) throttledSolve(); });

function placeTarget(T) {
  const m = toMatrix4(T);
  m.decompose(targetMarker.position, targetMarker.quaternion, new THREE.Vector3());
}
function targetPose() {
  targetMarker.updateMatrixWorld(true);
  const m = new THREE.Matrix4().compose(targetMarker.position, targetMarker.quaternion, new THREE.Vector3(1, 1, 1));
  return fromMatrix4(m);
}

let solveTimer = null;
function throttledSolve() {
  if (solveTimer) return;
  solveTimer = setTimeout(() => { solveTimer = null; solveFor(targetPose()); }, 60);
}

async function solveFor(T) {
  const id = ++state.requestId;
  let result;
  try {
    result = await api("/api/ik", { T, q0: state.q });
  } catch (error) {
    result = { method: "", reason: String(error.message), message: `error: ${error.message}`, solutions: [] };
  }
  if (id !== state.requestId) return state.ik; // a newer request is on its way
  state.ik = result;
  state.solutionIndex = 0;
  $("ik-method").textContent = result.method;
  showSolution();
  return result;
}

function showSolution() {
  const k = state.ik.solutions.length;
  $("sol-prev").disabled = $("sol-next").disabled = k < 2;
  const message = $("ik-message");
  if (k === 0) {
    $("sol-index").textContent = "no solution";
    message.textContent = state.ik.message;
    message.className = "error";
    return;
  }
  $("sol-index").textContent = `solution ${state.solutionIndex + 1} of ${k}`;
  message.textContent = state.ik.reason;
  message.className = "muted small";
  state.targetPinned = true;
  applyGeometry(state.ik.solutions[state.solutionIndex]);
  state.targetPinned = false;
}

function stepSolution(step) {
  const k = state.ik?.solutions.length ?? 0;
  if (k === 0) return;
  state.solutionIndex = (state.solutionIndex + step + k) % k;
  showSolution();
}
$("sol-prev").addEventListener("click", () => stepSolution(-1));
$("sol-next").addEventListener("click", () => stepSolution(1));

function setMode(mode) {
  gizmo.setMode(mode);
  $("mode-translate").classList.toggle("on", mode === "translate");
  $("mode-rotate").classList.toggle("on", mode === "rotate");
}
$("mode-translate").addEventListener("click", () => setMode("translate"));
$("mode-rotate").addEventListener("click", () => setMode("rotate"));
window.addEventListener("keydown", (e) => {
  if (e.key === "r") setMode("rotate");
  if (e.key === "t" || e.key === "g") setMode("translate");
});
$("frames-toggle").addEventListener("change", (e) => { framesGroup.visible = e.target.checked; });

// ---- joints ------------------------------------------------------------------------------
let fkChain = Promise.resolve();
let fkLatest = 0;
function setJoints(q) {
  const id = ++fkLatest;
  const qq = Array.from(q, Number);
  state.q = qq;
  fkChain = fkChain.then(async () => {
    if (id !== fkLatest) return; // superseded while a slider was moving
    const g = await api("/api/fk", { q: qq });
    if (id === fkLatest) applyGeometry(g);
  });
  return fkChain.then(() => state.T);
}
$("zero").addEventListener("click", () => setJoints(state.q.map(() => 0)));
$("home").addEventListener("click", () => setJoints(state.robot.q));

// ---- trajectory playback (every sample's geometry comes from one batched core call) --------
const playback = { data: null, index: 0, playing: false, startWall: 0, startT: 0 };
function showSample(i) {
  const d = playback.data;
  playback.index = Math.max(0, Math.min(d.t.length - 1, i));
  const k = playback.index;
  applyGeometry({ q: d.q[k], T: d.T[k], frames: d.frames[k], manipulability: d.manipulability[k] });
  $("play-slider").value = k;
  $("play-time").textContent = `t = ${d.t[k].toFixed(3)} s (${k + 1}/${d.t.length})`;
  return state.T;
}
function setPlaying(on) {
  const d = playback.data;
  if (on && playback.index >= d.t.length - 1) playback.index = 0;
  playback.playing = on;
  playback.startWall = performance.now() / 1000;
  playback.startT = d.t[playback.index];
  $("play").textContent = on ? "❚❚ pause" : "▶ play";
}
function stepPlayback() {
  if (!playback.playing) return;
  const d = playback.data;
  const t = playback.startT + performance.now() / 1000 - playback.startWall;
  let k = playback.index;
  while (k < d.t.length - 1 && d.t[k + 1] <= t) k++;
  if (k !== playback.index) showSample(k);
  if (k >= d.t.length - 1) setPlaying(false);
}
async function loadPlayback() {
  playback.data = await api("/api/trajectory");
  $("playback").hidden = false;
  $("play-slider").max = playback.data.t.length - 1;
  $("play-slider").addEventListener("input", (e) => { setPlaying(false); showSample(Number(e.target.value)); });
  $("play").addEventListener("click", () => setPlaying(!playback.playing));
}

// ---- render loop -------------------------------------------------------------------------
function resize() {
  const w = container.clientWidth, h = container.clientHeight;
  renderer.setSize(w, h);
  camera.aspect = w / Math.max(h, 1);
  camera.updateProjectionMatrix();
}
window.addEventListener("resize", resize);
renderer.setAnimationLoop(() => { stepPlayback(); renderer.render(scene, camera); });

async function main() {
  const robot = await api("/api/robot");
  state.robot = robot;
  document.title = `jointspace view: ${robot.name}`;
  $("robot-name").textContent = robot.name;
  const kinds = robot.joint_kinds.map((k) => (k === "prismatic" ? "P" : "R")).join("");
  $("robot-info").textContent = `${robot.n} joints (${kinds}) · IK: ${robot.ik_family ?? "numeric"}`;
  resize();
  buildArm(robot, robot.frames);
  buildPendant(robot);
  applyGeometry(robot);
  if (robot.trajectory_samples > 0) await loadPlayback();
  window.jointspace.ready = true;
}

// The small API the browser tests (and the curious) use.
window.jointspace = {
  ready: false,
  setJoints,                                  // q (rad / m) -> Promise of the tool pose
  getToolPose: () => state.T,                 // 4x4 nested array, as the core computed it
  getJoints: () => state.q,
  settled: () => fkChain.then(() => state.T), // the tool pose once every pending /api/fk is in
  getManipulability: () => state.manipulability,
  setTarget: (T) => { placeTarget(T); return solveFor(T); }, // -> Promise of the IK result
  solutions: () => (state.ik ? state.ik.solutions.map((s) => s.q) : []),
  ikResult: () => state.ik,
  selectSolution: (i) => { state.solutionIndex = i; showSolution(); return state.T; },
  getTarget: () => targetPose(),              // the gizmo's pose (4x4 nested array)
  // Page pixel coordinates of a world point (for tests that drag the gizmo with the mouse).
  screenOf: (p) => {
    const v = new THREE.Vector3(...p).project(camera);
    const r = renderer.domElement.getBoundingClientRect();
    return [r.left + ((v.x + 1) / 2) * r.width, r.top + ((1 - v.y) / 2) * r.height];
  },
  showSample: (i) => showSample(i),           // draw trajectory sample i; -> its tool pose
  play: (on = true) => setPlaying(on),
  playbackIndex: () => playback.index,
  showFrames: (on) => { framesGroup.visible = on; $("frames-toggle").checked = on; },
};
main().catch((error) => { console.error(error); $("robot-info").textContent = `error: ${error.message}`; });
