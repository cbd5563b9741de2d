// sparsebody live viewer: draws the newest tick of the server's /stream WebSocket (the 22-joint
// estimate, the source motion's "truth" when the stream has one, the three device poses) with
// three.js, and shows the server's status, rates, latency and a Calibrate button beside it.
//
// The page state for tests is window.sparsebodyViewer (created in index.html before this
// module loads, so that a module that fails to load is still reported). Its drawn* fields are
// read back from the three.js scene objects after each rendered frame, not copied from the
// message, so that a drawing bug shows in them.
//
// World: right-handed, Y up, metres (the same as three.js); the subject first faces +Z.
//
// This module is the page's entry point (index.html loads it): the page state, the stream's
// connection and messages, the panel, the camera and the render loop. Beside it, imported:
// scene_objects.js (the floor, the skeletons, the devices), latency_plot.js, stream_checks.js
// (what a message must hold to be drawn) and number_format.js.

import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { COLORS, floorGrid, SkeletonView, DeviceView } from './scene_objects.js';
import { LatencyPlot } from './latency_plot.js';
import { isFiniteArray, numberArrayShape, checkHello } from './stream_checks.js';
import { formatNumber } from './number_format.js';

const S = window.sparsebodyViewer || (window.sparsebodyViewer = { errors: [] });
Object.assign(S, {
  connected: false, hello: null, ticks: 0, fps: 0, lastTick: null,
  drawnIndex: null, drawnTick: null, drawnJoints: null, drawnTruth: null, drawnDevices: null,
  rendered: 0, status: null, calibration: null, calibrationCount: 0,
  errors: Array.isArray(S.errors) ? S.errors : [],
});

const $ = (id) => document.getElementById(id);

let needsRender = true;     // the next animation frame renders
let drawnLayoutTick = null; // the tick the scene objects were last set from

// ---------------------------------------------------------------------------------------------
// Errors

const MAX_ERRORS = 50;
const reported = new Set();

// A fault of the page or of the stream; kept in S.errors (once per kind of message, numbers
// aside, so that a server repeating a fault every tick does not fill memory) and logged.
function reportError(message) {
  const key = message.replace(/[0-9]+/g, '#');
  if (reported.has(key)) return;
  reported.add(key);
  if (S.errors.length < MAX_ERRORS) S.errors.push(message);
  console.warn('sparsebody viewer:', message);
}

function protocolError(message) {
  reportError(`protocol: ${message}`);
}

function showViewMessage(text, kind = 'error') {
  const el = $('view-message');
  el.textContent = text;
  el.dataset.kind = kind;
  el.style.color = kind === 'error' ? '' : 'var(--muted)';
  el.hidden = !text;
}

// ---------------------------------------------------------------------------------------------
// Scene

const DEFAULT_TARGET_HEIGHT = 1.0; // metres
// The camera relative to its target: in front (+Z, the way the subject first faces), to the
// subject's left (+X) and a little above, about 3 m away.
const CAMERA_OFFSET = new THREE.Vector3(1.55, 0.65, 2.65);

const view = $('view');
const scene = new THREE.Scene();
scene.background = new THREE.Color(COLORS.background);

const camera = new THREE.PerspectiveCamera(50, 1, 0.02, 200);
camera.position.set(0, DEFAULT_TARGET_HEIGHT, 0).add(CAMERA_OFFSET);

let renderer = null;
let controls = null;
try {
  renderer = new THREE.WebGLRenderer({ antialias: true });
  renderer.setPixelRatio(Math.min(window.devicePixelRatio || 1, 2));
  view.prepend(renderer.domElement);
  renderer.domElement.addEventListener('webglcontextlost', (e) => {
    e.preventDefault();
    reportError('WebGL: the context was lost');
    showViewMessage('WebGL context lost');
  });
} catch (e) {
  renderer = null;
  reportError(`WebGL: could not create a WebGL context (${e && e.message ? e.message : e})`);
  showViewMessage('WebGL is not available in this browser: the 3D view cannot be drawn.\n' +
                  'The panel still shows the stream.');
}

if (renderer) {
  controls = new OrbitControls(camera, renderer.domElement);
  controls.target.set(0, DEFAULT_TARGET_HEIGHT, 0);
  controls.enableDamping = true;
  controls.dampingFactor = 0.12;
  controls.minDistance = 0.3;
  controls.maxDistance = 30;
  controls.maxPolarAngle = Math.PI * 0.495; // not below the floor
  controls.addEventListener('change', () => { needsRender = true; });
  controls.update();
}

scene.add(new THREE.HemisphereLight(0xe6eeff, 0x262a31, 2.0));
const sun = new THREE.DirectionalLight(0xffffff, 1.6);
sun.position.set(3, 6, 4);
scene.add(sun);

scene.add(floorGrid(20, 20)); // the floor: 20 m x 20 m, 1 m cells

let estimate = null;
let truth = null;
let deviceViews = [];
let layoutKey = '';

function buildScene(hello) {
  const key = JSON.stringify([hello.joints, hello.parents, hello.devices]);
  if (key === layoutKey) return;
  layoutKey = key;
  if (estimate) estimate.dispose();
  if (truth) truth.dispose();
  deviceViews.forEach((d) => d.dispose());
  estimate = new SkeletonView(hello.joints, hello.parents, {
    boneColor: COLORS.bone, jointColor: COLORS.joint, boneRadius: 0.014, jointRadius: 0.022,
  });
  truth = new SkeletonView(hello.joints, hello.parents, {
    boneColor: COLORS.truth, jointColor: COLORS.truth, opacity: 0.38, boneRadius: 0.02,
    jointRadius: 0.026, renderOrder: 5,
  });
  estimate.group.visible = false;
  truth.group.visible = false;
  scene.add(estimate.group);
  scene.add(truth.group);
  deviceViews = hello.devices.map((name) => new DeviceView(name));
  deviceViews.forEach((d) => scene.add(d.group));
  drawnLayoutTick = null;
  needsRender = true;
}

// ---------------------------------------------------------------------------------------------
// Camera placement

let centred = false;
let followFrom = null; // the pelvis (x, z) the camera followed last

function lookAtBodyFromFront(x, z) {
  if (!controls) return;
  controls.target.set(x, DEFAULT_TARGET_HEIGHT, z);
  camera.position.copy(controls.target).add(CAMERA_OFFSET);
  controls.update();
  needsRender = true;
}

// The pelvis (joint 0) on the floor, (x, z), or null when the tick has none.
function pelvisOf(tick) {
  const j = tick && tick.joints;
  if (!Array.isArray(j) || j.length < 3) return null;
  const p = j.slice(0, 3);
  return isFiniteArray(p, 3) ? [p[0], p[2]] : null;
}

function placeCamera(tick) {
  const pelvis = pelvisOf(tick);
  if (!pelvis || !controls) return;
  if (!centred) {
    centred = true;
    lookAtBodyFromFront(pelvis[0], pelvis[1]);
  } else if ($('follow').checked && followFrom) {
    const dx = pelvis[0] - followFrom[0];
    const dz = pelvis[1] - followFrom[1];
    if (dx !== 0 || dz !== 0) {
      controls.target.x += dx; controls.target.z += dz;
      camera.position.x += dx; camera.position.z += dz;
    }
  }
  followFrom = pelvis;
}

$('recentre').addEventListener('click', () => {
  const pelvis = pelvisOf(S.drawnTick);
  if (pelvis) lookAtBodyFromFront(pelvis[0], pelvis[1]);
  else lookAtBodyFromFront(0, 0);
});

// ---------------------------------------------------------------------------------------------
// Messages

let connectedAt = 0;
const arrivals = []; // performance.now() of each tick over the last 2 s

function onHello(h) {
  const problems = checkHello(h);
  if (problems.length) {
    protocolError(`bad hello: ${problems.join('; ')}`);
    return;
  }
  S.hello = h;
  buildScene(h);
  latencyPlot.clear();
  const bits = [h.title, h.mode, h.rate_hz ? `${h.rate_hz} Hz` : null, h.version ? `v${h.version}` : null];
  $('title').textContent = bits.filter(Boolean).join(' · ') || '(untitled stream)';
  document.title = h.title ? `sparsebody · ${h.title}` : 'sparsebody viewer';
  $('legend-truth').hidden = !h.has_truth;
  buildDeviceList(h.devices);
  updateCalibrate();
}

function onTick(t) {
  if (!S.hello) {
    protocolError('tick before hello');
    return;
  }
  const now = performance.now();
  S.ticks += 1;
  S.lastTick = t;
  arrivals.push(now);
  updateFps(now);
  if (typeof t.latency_ms === 'number' && Number.isFinite(t.latency_ms)) {
    latencyPlot.add(now, t.latency_ms);
  }
}

function onStatus(m) {
  S.status = m;
  let text = typeof m.text === 'string' ? m.text : '';
  if (!text && m.status != null) text = JSON.stringify(m.status, null, 2);
  $('status').textContent = text || '(empty status)';
  const v = m.viewer || {};
  $('browsers').textContent = v.browsers ?? '–';
  $('dropped').textContent = v.dropped != null ? `${v.dropped}${v.sent != null ? ` of ${v.sent} sent` : ''}` : '–';
  $('dropped').style.color = v.dropped > 0 ? 'var(--warn)' : '';
  const c = m.status && typeof m.status === 'object' ? m.status.calibration : null;
  $('calib-state').textContent = c ? calibrationState(c) : '';
}

// The daemon's calibration, as its status tells it: the phase the user is in, or the result.
function calibrationState(c) {
  const left = Number.isFinite(c.phase_left_s) ? ` (${c.phase_left_s.toFixed(1)} s left)` : '';
  if (c.phase === 'standing') return `now: stand upright and still${left}`;
  if (c.phase === 'tpose') return `now: hold a T-pose, arms out${left}`;
  if (c.phase === 'failed') return `last calibration failed${c.message ? `: ${c.message}` : ''}`;
  const height = Number.isFinite(c.headset_height_m) && c.headset_height_m > 0
    ? `, headset at ${c.headset_height_m.toFixed(2)} m` : '';
  return c.calibrated ? `calibrated (${c.skeleton_from || 'measured'}${height})`
                      : `not calibrated: ${c.skeleton_from || 'the standard skeleton'}`;
}

let calibrationPending = null; // timer while a request awaits its reply

function onCalibration(m) {
  S.calibration = m;
  S.calibrationCount += 1;
  if (calibrationPending) clearTimeout(calibrationPending);
  calibrationPending = null;
  const reply = $('calib-reply');
  reply.className = `reply ${m.ok ? 'ok' : 'fail'}`;
  reply.textContent = `${m.ok ? 'started' : 'refused'}${m.message ? `: ${m.message}` : ''}`;
  updateCalibrate();
}

function onMessage(ev) {
  if (typeof ev.data !== 'string') {
    protocolError('a binary frame (the stream is JSON text frames)');
    return;
  }
  let m;
  try {
    m = JSON.parse(ev.data);
  } catch (e) {
    protocolError(`a frame that is not JSON: ${ev.data.slice(0, 80)}`);
    return;
  }
  if (!m || typeof m !== 'object') {
    protocolError('a message that is not an object');
    return;
  }
  switch (m.type) {
    case 'hello': onHello(m); break;
    case 'tick': onTick(m); break;
    case 'status': onStatus(m); break;
    case 'calibration': onCalibration(m); break;
    default: break; // newer servers may send more; ignore
  }
}

// ---------------------------------------------------------------------------------------------
// Connection

let socket = null;

function setConnection(state) {
  const el = $('conn');
  el.textContent = state;
  el.className = `badge ${state === 'connected' ? 'on' : 'off'}`;
  const msg = $('view-message');
  if (!msg.hidden && msg.dataset.kind === 'error') return; // a WebGL failure stays shown
  if (state === 'disconnected') showViewMessage('disconnected: reconnecting every second…', 'info');
  else if (msg.dataset.kind === 'info') showViewMessage('');
}

function connect() {
  if (!location.host) {
    showViewMessage('Open this page from the sparsebody viewer server (http://host:port/), not as a file.');
    setConnection('disconnected');
    return;
  }
  const url = `${location.protocol === 'https:' ? 'wss:' : 'ws:'}//${location.host}/stream`;
  let ws;
  try {
    ws = new WebSocket(url);
  } catch (e) {
    reportError(`WebSocket ${url}: ${e.message}`);
    setTimeout(connect, 1000);
    return;
  }
  socket = ws;
  ws.onopen = () => {
    if (socket !== ws) return;
    S.connected = true;
    connectedAt = performance.now();
    arrivals.length = 0;
    setConnection('connected');
    updateCalibrate();
  };
  ws.onmessage = (ev) => {
    if (socket === ws) onMessage(ev);
  };
  ws.onclose = () => {
    if (socket !== ws) return;
    socket = null;
    S.connected = false;
    S.hello = null; // the next connection starts with its own hello
    arrivals.length = 0;
    updateFps(performance.now());
    setConnection('disconnected');
    if (calibrationPending) {
      clearTimeout(calibrationPending);
      calibrationPending = null;
      const reply = $('calib-reply');
      reply.className = 'reply fail';
      reply.textContent = 'no reply: the connection closed';
    }
    updateCalibrate();
    setTimeout(connect, 1000);
  };
  ws.onerror = () => {}; // a close follows
}

// ---------------------------------------------------------------------------------------------
// Calibration button

const calibrateButton = $('calibrate');

function updateCalibrate() {
  const h = S.hello;
  let reason = '';
  let note = '';
  if (!S.connected) {
    reason = 'Not connected to the server';
  } else if (!h) {
    reason = 'Waiting for the server';
  } else if (!h.can_calibrate) {
    reason = h.mode === 'file'
      ? 'This stream replays a file: there are no live devices to calibrate from'
      : 'The server cannot calibrate this stream';
    note = reason;
  } else if (calibrationPending) {
    reason = 'Waiting for the reply to the last request';
  }
  calibrateButton.disabled = Boolean(reason);
  calibrateButton.title = reason ||
    'Measure the height (and, from a T-pose, the arm span) from the ticks so far and apply it';
  $('calib-note').textContent = note;
}

calibrateButton.addEventListener('click', () => {
  if (!socket || socket.readyState !== WebSocket.OPEN || calibrateButton.disabled) return;
  socket.send(JSON.stringify({ type: 'calibrate' }));
  const reply = $('calib-reply');
  reply.className = 'reply pending';
  reply.textContent = 'asking the daemon…';
  calibrationPending = setTimeout(() => {
    calibrationPending = null;
    reply.className = 'reply fail';
    reply.textContent = 'no reply within 10 s';
    updateCalibrate();
  }, 10000);
  updateCalibrate();
});

// ---------------------------------------------------------------------------------------------
// Panel

function updateFps(now) {
  while (arrivals.length && arrivals[0] < now - 2000) arrivals.shift();
  const span = Math.min(2000, now - connectedAt);
  S.fps = S.connected && span >= 200 ? (arrivals.length * 1000) / span : 0;
}

let deviceItems = [];

function buildDeviceList(names) {
  const ul = $('devices');
  ul.textContent = '';
  deviceItems = names.map((name) => {
    const li = document.createElement('li');
    const label = document.createElement('span');
    label.textContent = name.replace(/_/g, ' ');
    const state = document.createElement('span');
    state.className = 'state';
    state.textContent = '–';
    li.append(label, state);
    ul.append(li);
    return state;
  });
}

function updatePanel(now) {
  updateFps(now);
  $('fps').textContent = S.connected ? formatNumber(S.fps, 1) : '–';
  while (renderTimes.length && renderTimes[0] < now - 2000) renderTimes.shift();
  $('draw-fps').textContent = renderer ? formatNumber(renderTimes.length / 2, 1) : 'no WebGL';
  const t = S.lastTick;
  if (t) {
    const valid = t.valid === false ? '  INVALID' : '';
    $('tick').textContent = `#${t.index} · ${formatNumber(t.t, 2)} s${valid}`;
    $('tick').style.color = t.valid === false ? 'var(--warn)' : '';
    $('compute').textContent = t.compute_ms != null ? `${formatNumber(t.compute_ms, 2)} ms` : '–';
    const devices = Array.isArray(t.devices) ? t.devices : [];
    deviceItems.forEach((el, i) => {
      const state = devices[i] && typeof devices[i].state === 'string' ? devices[i].state : '–';
      if (el.textContent !== state) {
        el.textContent = state;
        el.className = `state ${state}`;
      }
    });
  }
}

// ---------------------------------------------------------------------------------------------
// Rendering: each animation frame draws the newest tick received (ticks are never queued).

let lastPanel = 0;
const renderTimes = []; // animation-frame times of the frames rendered over the last 2 s
const latencyPlot = new LatencyPlot($('latency'), $('latency-figures'));

// Sets the scene objects from a tick; false when its body cannot be drawn (the previous
// one stays, in the warning colour when this tick is not valid).
function applyTick(tick) {
  drawnLayoutTick = tick;
  const n = estimate.joints.length;
  const joints = numberArrayShape(tick.joints, 3 * n);
  if (joints !== 'ok') {
    if (joints === 'bad') protocolError(`tick ${tick.index}: joints is not ${3 * n} numbers`);
    if (tick.valid === false && estimate.group.visible) {
      estimate.setValid(false);
      return true; // redraw the colour; drawnTick stays the tick whose joints are drawn
    }
    return false;
  }
  estimate.setJoints(tick.joints);
  estimate.setValid(tick.valid !== false);
  estimate.group.visible = true;
  const truthShape = tick.truth === undefined || tick.truth === null ? 'none' : numberArrayShape(tick.truth, 3 * n);
  if (truthShape === 'bad') protocolError(`tick ${tick.index}: truth is not ${3 * n} numbers`);
  if (truthShape === 'ok') truth.setJoints(tick.truth);
  truth.group.visible = truthShape === 'ok';
  const devices = Array.isArray(tick.devices) ? tick.devices : [];
  if (devices.length !== deviceViews.length) {
    protocolError(`tick ${tick.index}: ${devices.length} devices, the hello named ${deviceViews.length}`);
  }
  deviceViews.forEach((d, i) => {
    const dev = devices[i];
    const shape = dev && typeof dev === 'object' ? [numberArrayShape(dev.p, 3), numberArrayShape(dev.q, 4)] : ['bad'];
    if (shape.includes('bad')) protocolError(`tick ${tick.index}: device ${i} has no p[3] and q[4]`);
    d.set(dev); // hidden unless p and q are all finite
  });
  placeCamera(tick);
  S.drawnTick = tick;
  return true;
}

function resize() {
  if (!renderer) return;
  const w = Math.max(1, view.clientWidth);
  const h = Math.max(1, view.clientHeight);
  const size = renderer.getSize(new THREE.Vector2());
  if (size.x === w && size.y === h) return;
  renderer.setSize(w, h, false);
  camera.aspect = w / h;
  camera.updateProjectionMatrix();
  needsRender = true;
}
// Resized in the next animation frame, not in the observer's callback (no observer loop).
let resizePending = true;
new ResizeObserver(() => { resizePending = true; }).observe(view);

function frame(now) {
  requestAnimationFrame(frame);
  if (resizePending) {
    resizePending = false;
    resize();
  }
  const tick = S.lastTick;
  if (tick && estimate && tick !== drawnLayoutTick) {
    if (applyTick(tick)) needsRender = true;
  }
  if (controls && controls.update()) needsRender = true;
  if (renderer && needsRender) {
    needsRender = false;
    renderer.render(scene, camera);
    S.rendered += 1;
    renderTimes.push(now);
    const drawn = S.drawnTick;
    S.drawnIndex = drawn ? drawn.index : null;
    S.drawnJoints = estimate && estimate.group.visible ? estimate.readBack() : null;
    S.drawnTruth = truth && truth.group.visible ? truth.readBack() : null;
    S.drawnDevices = deviceViews.length ? deviceViews.map((d) => d.readBack()) : null;
  }
  if (now - lastPanel > 200) {
    lastPanel = now;
    updatePanel(now);
  }
  latencyPlot.drawIfDue(now);
  S.latencySamples = latencyPlot.count;
}

updateCalibrate();
latencyPlot.draw(performance.now());
connect();
requestAnimationFrame(frame);
