#!/usr/bin/env node
// End-to-end check of the live 3D viewer in headless Chromium (puppeteer-core, WebGL through
// SwiftShader): the page connects to the server's /stream, receives ticks, renders them and
// draws exactly what arrived.
//
//   node tests/viewer/browser_check.mjs --url http://127.0.0.1:PORT/ --chromium /usr/bin/chromium \
//     --screenshot OUT.png [--seconds 6] [--truth] [--calibrate] [--json OUT.json] [--timeout 60]
//
// Exit 0: pass; 1: a check failed (one line per failure on stderr); 77: Chromium or
// puppeteer-core is missing (skip). One JSON line of figures goes to stdout (and --json).
// puppeteer-core comes from viewer/web/node_modules (npm install in viewer/web).

import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';

const EXIT_PASS = 0;
const EXIT_FAIL = 1;
const EXIT_SKIP = 77;

// ---------------------------------------------------------------------------------------------
// Arguments

function usage(message) {
  process.stderr.write(`browser_check: ${message}\n` +
    'usage: browser_check.mjs --url URL --chromium PATH --screenshot OUT.png [--seconds N] ' +
    '[--truth] [--calibrate] [--json OUT.json] [--timeout S]\n');
  process.exit(2);
}

function parseArgs(argv) {
  const o = { url: null, chromium: '/usr/bin/chromium', screenshot: null, seconds: 6, truth: false,
    calibrate: false, json: null, timeout: 60 };
  const valued = new Set(['url', 'chromium', 'screenshot', 'seconds', 'json', 'timeout']);
  for (let i = 0; i < argv.length; ++i) {
    const a = argv[i];
    if (!a.startsWith('--')) usage(`unexpected argument ${a}`);
    let name = a.slice(2);
    let value = null;
    const eq = name.indexOf('=');
    if (eq >= 0) { value = name.slice(eq + 1); name = name.slice(0, eq); }
    if (valued.has(name)) {
      if (value === null) {
        if (i + 1 >= argv.length) usage(`--${name} needs a value`);
        value = argv[++i];
      }
      o[name] = value;
    } else if (name === 'truth' || name === 'calibrate') {
      o[name] = true;
    } else if (name === 'help') {
      usage('help');
    } else {
      usage(`unknown option --${name}`);
    }
  }
  if (!o.url) usage('--url is required');
  if (!o.screenshot) usage('--screenshot is required');
  o.seconds = Number(o.seconds);
  o.timeout = Number(o.timeout);
  if (!(o.seconds > 0)) usage('--seconds must be a positive number');
  if (!(o.timeout > 0)) usage('--timeout must be a positive number');
  return o;
}

const opts = parseArgs(process.argv.slice(2));

// ---------------------------------------------------------------------------------------------
// Prerequisites (exit 77 when missing)

try {
  fs.accessSync(opts.chromium, fs.constants.X_OK);
} catch {
  process.stderr.write(`browser_check: skipped: no Chromium executable at ${opts.chromium}\n`);
  process.exit(EXIT_SKIP);
}

const puppeteerUrl = new URL('../../viewer/web/node_modules/puppeteer-core/lib/esm/puppeteer/puppeteer-core.js',
  import.meta.url);
let puppeteer;
try {
  puppeteer = (await import(puppeteerUrl.href)).default;
} catch (e) {
  process.stderr.write(`browser_check: skipped: puppeteer-core is not installed (run npm install in ` +
    `viewer/web): ${e && e.message ? e.message.split('\n')[0] : e}\n`);
  process.exit(EXIT_SKIP);
}

// ---------------------------------------------------------------------------------------------
// Checks

const failures = [];
const fail = (reason) => failures.push(reason);
const figures = {
  ok: false, url: opts.url, seconds: opts.seconds, ticks: null, ticks_delta: null, fps: null,
  page_fps: null, rendered: null, rendered_delta: null, max_joint_move_m: null,
  head_to_headset_m: null, left_wrist_to_controller_m: null, right_wrist_to_controller_m: null,
  mean_drawn_vs_received_m: null, max_drawn_vs_received_m: null, mean_truth_drawn_vs_received_m: null,
  dropped: null, browsers: null, calibration: null, errors: [], screenshot: null, failures,
};

const TOLERANCE_M = 1e-4;
const dist = (a, b) => Math.hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);
const round = (x, digits = 6) => (typeof x === 'number' && Number.isFinite(x) ? Number(x.toFixed(digits)) : x);
const triples = (flat) => (Array.isArray(flat) ? Array.from({ length: flat.length / 3 }, (_, i) => flat.slice(3 * i, 3 * i + 3)) : null);

// Compares drawn [[x,y,z]...] with the received flat array; returns {mean, max} or a string.
function compareDrawn(drawn, flat, what) {
  const received = triples(flat);
  if (!Array.isArray(drawn)) return `${what}: nothing drawn`;
  if (!received) return `${what}: the drawn tick has none`;
  if (drawn.length !== received.length) return `${what}: ${drawn.length} drawn, ${received.length} received`;
  let sum = 0;
  let max = 0;
  let worst = -1;
  for (let i = 0; i < drawn.length; ++i) {
    const d = Array.isArray(drawn[i]) ? dist(drawn[i], received[i]) : Infinity;
    sum += d;
    if (!(d <= max)) { max = d; worst = i; }
  }
  return { mean: sum / drawn.length, max, worst };
}

// The page state, as a plain copy, with the time it was taken.
async function record(page) {
  return page.evaluate(() => {
    const s = window.sparsebodyViewer;
    if (!s) return null;
    const c = JSON.parse(JSON.stringify(s));
    c.now = performance.now();
    c.calibrateButton = (() => {
      const b = document.getElementById('calibrate');
      return b ? { disabled: b.disabled, title: b.title } : null;
    })();
    return c;
  });
}

function jointIndex(hello, name, fallback) {
  const i = hello && Array.isArray(hello.joints) ? hello.joints.indexOf(name) : -1;
  return i >= 0 ? i : fallback;
}

function deviceIndex(hello, name, fallback) {
  const i = hello && Array.isArray(hello.devices) ? hello.devices.indexOf(name) : -1;
  return i >= 0 ? i : fallback;
}

// Checks that the frame drawn in `rec` shows its tick exactly.
function checkDrawn(rec, label) {
  const tick = rec.drawnTick;
  if (!tick) { fail(`${label}: no tick drawn (drawnTick is null)`); return; }
  if (rec.drawnIndex !== tick.index) fail(`${label}: drawnIndex ${rec.drawnIndex} is not drawnTick.index ${tick.index}`);
  const j = compareDrawn(rec.drawnJoints, tick.joints, 'joints');
  if (typeof j === 'string') fail(`${label}: ${j}`);
  else {
    if (label === 'end') { figures.mean_drawn_vs_received_m = round(j.mean, 9); figures.max_drawn_vs_received_m = round(j.max, 9); }
    if (j.max > TOLERANCE_M) fail(`${label}: joint ${j.worst} drawn ${round(j.max)} m from where tick ${tick.index} put it`);
  }
  const devices = Array.isArray(tick.devices) ? tick.devices : [];
  const drawnDevices = Array.isArray(rec.drawnDevices) ? rec.drawnDevices : [];
  const expected = rec.hello && Array.isArray(rec.hello.devices) ? rec.hello.devices.length : 3;
  if (devices.length !== expected) fail(`${label}: tick ${tick.index} has ${devices.length} devices, hello says ${expected}`);
  for (let i = 0; i < devices.length; ++i) {
    const p = devices[i] && devices[i].p;
    const q = devices[i] && devices[i].q;
    const d = drawnDevices[i];
    if (!Array.isArray(p) || p.length !== 3 || !Array.isArray(q) || q.length !== 4) {
      fail(`${label}: device ${i} of tick ${tick.index} has no p[3] and q[4]`);
      continue;
    }
    if (![...p, ...q].every((x) => typeof x === 'number')) { // not finite: sent as null, not drawn
      if (d != null) fail(`${label}: device ${i} drawn although tick ${tick.index} has no finite pose for it`);
      continue;
    }
    if (!Array.isArray(d)) { fail(`${label}: device ${i} not drawn`); continue; }
    const e = dist(d, p);
    if (!(e <= TOLERANCE_M)) fail(`${label}: device ${i} drawn ${round(e)} m from its position in tick ${tick.index}`);
  }
  if (opts.truth) {
    const t = compareDrawn(rec.drawnTruth, tick.truth, 'truth');
    if (typeof t === 'string') fail(`${label}: ${t}`);
    else {
      if (label === 'end') figures.mean_truth_drawn_vs_received_m = round(t.mean, 9);
      if (t.max > TOLERANCE_M) fail(`${label}: truth joint ${t.worst} drawn ${round(t.max)} m from tick ${tick.index}'s`);
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Run

const userDataDir = fs.mkdtempSync(path.join(os.tmpdir(), 'sparsebody-chromium-'));
let browser = null;
let finished = false;

function cleanUp() {
  try { fs.rmSync(userDataDir, { recursive: true, force: true }); } catch { /* best effort */ }
}

function emit(code) {
  figures.ok = code === EXIT_PASS;
  const line = JSON.stringify(figures);
  process.stdout.write(`${line}\n`);
  if (opts.json) {
    try { fs.writeFileSync(opts.json, `${line}\n`); } catch (e) { process.stderr.write(`browser_check: cannot write ${opts.json}: ${e.message}\n`); }
  }
  for (const f of failures) process.stderr.write(`browser_check: FAIL: ${f}\n`);
}

const globalTimeoutS = Math.max(opts.timeout, opts.seconds + 45);
const killer = setTimeout(() => {
  if (finished) return;
  fail(`the whole check took longer than ${globalTimeoutS} s; Chromium killed`);
  try { browser && browser.process() && browser.process().kill('SIGKILL'); } catch { /* already gone */ }
  cleanUp();
  emit(EXIT_FAIL);
  process.exit(EXIT_FAIL);
}, globalTimeoutS * 1000);

// Ends the run early; the failures are already recorded.
class Abort extends Error {}

const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

let page = null;
const pageErrors = [];
try {
  try {
    browser = await puppeteer.launch({
      executablePath: opts.chromium,
      headless: true,
      pipe: true,
      userDataDir,
      protocolTimeout: 30000,
      timeout: 30000,
      args: [
        '--headless=new', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
        '--disable-background-networking', '--disable-component-update', '--disable-sync',
        '--use-angle=swiftshader', '--enable-unsafe-swiftshader',
      ],
    });
  } catch (e) {
    throw new Error(`Chromium did not start (${opts.chromium}): ${e.message.split('\n')[0]}`);
  }

  page = await browser.newPage();
  await page.setViewport({ width: 1280, height: 720 });
  page.on('pageerror', (e) => pageErrors.push(`page error: ${e && e.message ? e.message : e}`));
  page.on('console', (m) => {
    if (m.type() === 'error') {
      const loc = m.location && m.location();
      pageErrors.push(`console error: ${m.text()}${loc && loc.url ? ` (${loc.url})` : ''}`);
    }
  });
  page.on('requestfailed', (r) => pageErrors.push(`request failed: ${r.url()} (${r.failure() ? r.failure().errorText : '?'})`));
  page.on('response', (r) => { if (r.status() >= 400) pageErrors.push(`HTTP ${r.status()} for ${r.url()}`); });

  const t0 = Date.now();
  await page.goto(opts.url, { waitUntil: 'load', timeout: 15000 });

  // Up to 15 s for: connected, hello, a tick, a rendered frame (or a page error).
  const ready = () => {
    const s = window.sparsebodyViewer;
    return Boolean(s && ((s.errors && s.errors.length) ||
      (s.connected && s.hello && s.ticks > 0 && s.rendered > 0 && s.drawnTick)));
  };
  const remaining = Math.max(1000, 15000 - (Date.now() - t0));
  let timedOut = false;
  try {
    await page.waitForFunction(ready, { timeout: remaining, polling: 100 });
  } catch {
    timedOut = true;
  }
  const first = await record(page);
  if (!first) throw new Error('the page has no window.sparsebodyViewer (viewer.js did not run)');
  const pageFailures = () => {
    const all = [...pageErrors, ...(first.errors || []).map((e) => `page: ${e}`)];
    return [...new Set(all)];
  };
  if (first.errors && first.errors.length) {
    for (const e of first.errors) {
      if (/webgl/i.test(e)) fail(`WebGL does not work in this Chromium (SwiftShader): ${e}`);
    }
  }
  if (timedOut || (first.errors && first.errors.length)) {
    const missing = [];
    if (!first.connected) missing.push('not connected to /stream');
    if (!first.hello) missing.push('no hello');
    if (!(first.ticks > 0)) missing.push('no tick');
    if (!(first.rendered > 0)) missing.push('no frame rendered');
    if (!first.drawnTick) missing.push('no tick drawn');
    if (missing.length) fail(`${timedOut ? 'within 15 s' : 'when the page reported errors'}: ${missing.join(', ')}`);
    figures.errors = pageFailures();
    for (const e of figures.errors) fail(e);
    throw new Abort();
  }

  const hello = first.hello;
  if (!Array.isArray(hello.joints) || hello.joints.length !== 22) {
    fail(`hello has ${Array.isArray(hello.joints) ? hello.joints.length : 'no'} joints, not 22`);
  }
  if (opts.truth && !hello.has_truth) fail('--truth: hello.has_truth is not true');
  checkDrawn(first, 'start');

  await sleep(opts.seconds * 1000);
  const last = await record(page);

  // Calibration.
  if (opts.calibrate) {
    const button = last.calibrateButton;
    if (!button) fail('--calibrate: no #calibrate button');
    else if (button.disabled) fail(`--calibrate: the Calibrate button is disabled (${button.title})`);
    else {
      const before = last.calibrationCount || 0;
      await page.click('#calibrate');
      try {
        await page.waitForFunction((n) => (window.sparsebodyViewer.calibrationCount || 0) > n,
          { timeout: 5000, polling: 50 }, before);
        const reply = await page.evaluate(() => window.sparsebodyViewer.calibration);
        figures.calibration = reply;
        if (!reply || reply.ok !== true) fail(`--calibrate: the calibration failed: ${JSON.stringify(reply)}`);
      } catch {
        fail('--calibrate: no calibration reply within 5 s');
      }
    }
  }

  // Rates.
  const dTicks = last.ticks - first.ticks;
  const dt = (last.now - first.now) / 1000;
  figures.ticks = last.ticks;
  figures.ticks_delta = dTicks;
  figures.fps = round(dTicks / dt, 2);
  figures.page_fps = round(last.fps, 2);
  figures.rendered = last.rendered;
  figures.rendered_delta = last.rendered - first.rendered;
  if (last.status && last.status.viewer) {
    figures.dropped = last.status.viewer.dropped ?? null;
    figures.browsers = last.status.viewer.browsers ?? null;
  }
  if (!(dTicks >= 3 * opts.seconds)) fail(`only ${dTicks} ticks in ${opts.seconds} s (want >= ${3 * opts.seconds})`);
  if (!(dTicks / dt >= 5)) fail(`${round(dTicks / dt, 2)} ticks/s (want >= 5)`);
  if (!(last.rendered > first.rendered)) fail(`no frame rendered in ${opts.seconds} s (rendered stays ${last.rendered})`);
  if (!last.connected) fail('the page is disconnected at the end');

  // The skeleton moves.
  if (Array.isArray(first.drawnJoints) && Array.isArray(last.drawnJoints) && first.drawnJoints.length === last.drawnJoints.length) {
    let moved = 0;
    for (let i = 0; i < last.drawnJoints.length; ++i) moved = Math.max(moved, dist(first.drawnJoints[i], last.drawnJoints[i]));
    figures.max_joint_move_m = round(moved);
    if (!(moved > 0.05)) fail(`the skeleton did not move: max joint movement ${round(moved)} m in ${opts.seconds} s (want > 0.05)`);
  } else {
    fail('cannot compare the drawn joints of the two records');
  }

  // The frame shows the tick it drew, and the body meets the devices.
  checkDrawn(last, 'end');
  const tick = last.drawnTick;
  if (tick && Array.isArray(tick.joints) && Array.isArray(tick.devices)) {
    const joints = triples(tick.joints);
    const at = (k) => (joints[k] && tick.devices ? joints[k] : null);
    const finite3 = (v) => (Array.isArray(v) && v.length === 3 && v.every((x) => typeof x === 'number') ? v : null);
    const dev = (k) => (tick.devices[k] ? finite3(tick.devices[k].p) : null);
    const head = at(jointIndex(hello, 'head', 15));
    const headset = dev(deviceIndex(hello, 'headset', 0));
    const lw = at(jointIndex(hello, 'left_wrist', 20));
    const rw = at(jointIndex(hello, 'right_wrist', 21));
    const lc = dev(deviceIndex(hello, 'left_controller', 1));
    const rc = dev(deviceIndex(hello, 'right_controller', 2));
    if (head && headset) {
      figures.head_to_headset_m = round(dist(head, headset), 4);
      if (!(figures.head_to_headset_m <= 0.35)) {
        fail(`the head joint is ${figures.head_to_headset_m} m from the headset in tick ${tick.index} (want <= 0.35)`);
      }
    } else {
      fail(`no head joint or finite headset position in the drawn tick ${tick.index}`);
    }
    if (lw && lc) figures.left_wrist_to_controller_m = round(dist(lw, lc), 4);
    if (rw && rc) figures.right_wrist_to_controller_m = round(dist(rw, rc), 4);
  }

  // The latency plot has figures from the daemon (a file's ticks carry none).
  figures.latency_samples = last.latencySamples ?? null;
  if (hello.mode === 'daemon' && !(last.latencySamples > 0)) {
    fail(`the latency plot shows no samples (latencySamples ${last.latencySamples}) though the daemon sends latency_ms`);
  }

  // The body is on screen, not only in the scene: pixels of the estimate's colour (light
  // blue, shaded) in the 3D view of a screenshot, decoded by the page's own canvas. The
  // legend's swatch has fewer than 100 of them.
  const shot = await page.screenshot({ encoding: 'base64' });
  figures.body_pixels = await page.evaluate(async (b64) => {
    const img = new Image();
    img.src = `data:image/png;base64,${b64}`;
    await img.decode();
    const view = document.getElementById('view').getBoundingClientRect();
    const c = document.createElement('canvas');
    c.width = img.width;
    c.height = img.height;
    const g = c.getContext('2d');
    g.drawImage(img, 0, 0);
    const d = g.getImageData(Math.round(view.left), Math.round(view.top),
      Math.max(1, Math.round(view.width)), Math.max(1, Math.round(view.height))).data;
    let n = 0;
    for (let i = 0; i < d.length; i += 4) {
      if (d[i + 2] > 170 && d[i + 1] > 110 && d[i] < 150 && d[i + 2] - d[i] > 70) ++n;
    }
    return n;
  }, shot);
  if (!(figures.body_pixels >= 400)) {
    fail(`the body is not on screen: ${figures.body_pixels} pixels of its colour in the 3D view (want >= 400)`);
  }

  // Errors over the whole run.
  const end = await record(page);
  for (const e of end.errors || []) {
    if (/webgl/i.test(e)) fail(`WebGL does not work in this Chromium (SwiftShader): ${e}`);
  }
  figures.errors = [...new Set([...pageErrors, ...(end.errors || []).map((e) => `page: ${e}`)])];
  for (const e of figures.errors) fail(e);
} catch (e) {
  if (!(e instanceof Abort)) fail(e && e.message ? e.message.split('\n')[0] : String(e));
  if (!figures.errors.length) figures.errors = [...new Set(pageErrors)];
} finally {
  if (page) {
    try {
      await page.screenshot({ path: opts.screenshot });
      figures.screenshot = path.resolve(opts.screenshot);
    } catch (e) {
      fail(`no screenshot: ${e.message.split('\n')[0]}`);
    }
  }
  if (browser) {
    try {
      await Promise.race([browser.close(), sleep(5000)]);
    } catch { /* killed below */ }
    try { const p = browser.process(); if (p && p.exitCode === null) p.kill('SIGKILL'); } catch { /* gone */ }
  }
  cleanUp();
  finished = true;
  clearTimeout(killer);
}

const code = failures.length ? EXIT_FAIL : EXIT_PASS;
emit(code);
process.exit(code);
