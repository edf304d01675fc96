// End-to-end tests of the lab page in headless Chromium (Debian's chromium, driven by
// playwright-core). Starts its own static server on 127.0.0.1, drives the real page like a
// student would, and checks what a person sees: numbers, plots, messages, screenshots.
//
//   node tests/e2e/run.mjs           (env: COURSE_DATA=dir, CHROMIUM=path, LAB_ROOT=dir,
//                                    E2E_ONLY=regex to run only the matching tests)
//
// The course recordings are read from ../shared/course-data beside the repository (or
// $COURSE_DATA). Without them the suite uses the page's simulated sample and says so.
// Screenshots go to tests/artifacts/ and one to web/screenshot.png. Exit status is non-zero
// on any failure; the last line reads "N passed, M failed".
//
// Live capture: headless Chromium has navigator.serial but its chooser never answers, so
// those tests install a stand-in navigator.serial (installFakeSerial, in their own browser
// context only) whose port replays the MAVLink bytes of a simulated session.

import { chromium } from 'playwright-core';
import { execFileSync } from 'node:child_process';
import { existsSync, mkdirSync, mkdtempSync, readdirSync, readFileSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';
import { serve } from './server.mjs';

const repo = resolve(dirname(fileURLToPath(import.meta.url)), '../..');
const root = resolve(process.env.LAB_ROOT || repo);
const courseDir = resolve(process.env.COURSE_DATA || join(repo, '../shared/course-data'));
const artifacts = join(repo, 'tests/artifacts');
mkdirSync(artifacts, { recursive: true });
for (const f of readdirSync(artifacts)) if (f.startsWith('failure-')) rmSync(join(artifacts, f));
const COURSE_FILES = ['e_acc1_A.bin', 'accdata.mat', 'e3_m_A.bin'];
const haveCourse = COURSE_FILES.every((f) => existsSync(join(courseDir, f)));
const course = (f) => readFileSync(join(courseDir, f));
let lab = null; // the calibration module in Node: the live tests' stand-in port replays its simulated session

const ACC_CAL = { CAL_ACC0_XOFF: '-0.006', CAL_ACC0_YOFF: '-0.265', CAL_ACC0_ZOFF: '-0.136', CAL_ACC0_XSCALE: '0.992', CAL_ACC0_YSCALE: '0.999', CAL_ACC0_ZSCALE: '0.994' };
const MAG_CAL = { CAL_MAG0_XOFF: 0.064, CAL_MAG0_YOFF: 0.014, CAL_MAG0_ZOFF: -0.053, CAL_MAG0_XSCALE: 1, CAL_MAG0_YSCALE: 1, CAL_MAG0_ZSCALE: 1, CAL_MAG0_XODIAG: 0, CAL_MAG0_YODIAG: 0, CAL_MAG0_ZODIAG: 0 };
const FLAGS = ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run', '--disable-background-networking', '--disable-component-update', '--disable-sync'];

function shout(lines) {
  const bar = '!'.repeat(78);
  console.log(`\n${bar}\n${lines.map((l) => `!!! ${l}`).join('\n')}\n${bar}\n`);
}

// ------------------------------------------------------------------ helpers

class Check extends Error {}
function assert(cond, msg) {
  if (!cond) throw new Check(msg);
}
function near(actual, expected, tol, what) {
  assert(Number.isFinite(actual) && Math.abs(actual - expected) <= tol, `${what}: got ${actual}, expected ${expected} ± ${tol}`);
}

const consoleErrors = [];
let currentTest = '';
function watch(page, label) {
  page.on('console', (m) => {
    if (m.type() === 'error') consoleErrors.push(`[${label}, ${currentTest}] ${m.text()}`);
  });
  page.on('pageerror', (e) => consoleErrors.push(`[${label}, ${currentTest}] uncaught: ${e.message}`));
  return page;
}

async function waitReady(page) {
  await page.waitForFunction(() => document.documentElement.dataset.ready === '1' || !document.getElementById('banner').hidden, null, { timeout: 60000 });
  const banner = await page.$eval('#banner', (b) => (b.hidden ? '' : b.textContent));
  assert(!banner, `page banner: ${banner}`);
}

/** Waits until no fit is pending or running, twice in a row (fits chain into each other). */
async function idle(page, timeout = 60000) {
  for (let i = 0; i < 2; i++) {
    await page.waitForFunction(() => document.documentElement.dataset.busy === '0', null, { timeout, polling: 50 });
    await page.waitForTimeout(120);
  }
}

const text = (page, sel) => page.$eval(sel, (e) => e.textContent.trim());
const num = async (page, sel) => parseFloat((await text(page, sel)).replace('−', '-'));
const visible = (page, sel) => page.$eval(sel, (e) => !e.hidden && e.offsetParent !== null && e.textContent.trim().length > 0);

async function fill(page, values) {
  for (const [name, v] of Object.entries(values)) await page.fill(`[name="${name}"]`, String(v));
}

/** Share of non-white pixels and the number of distinct colours of a canvas. */
function pixels(page, id) {
  return page.$eval(`#${id}`, (c) => {
    const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
    let ink = 0;
    let hash = 0;
    const colours = new Set();
    for (let i = 0; i < d.length; i += 4) {
      const white = d[i] > 245 && d[i + 1] > 245 && d[i + 2] > 245;
      if (d[i + 3] > 0 && !white) {
        ink++;
        if (colours.size < 64) colours.add((d[i] << 16) | (d[i + 1] << 8) | d[i + 2]);
        hash = (hash * 31 + d[i] + 7 * d[i + 1] + 13 * d[i + 2] + i) % 1000000007;
      }
    }
    return { w: c.width, h: c.height, ink: ink / (d.length / 4), colours: colours.size, hash, cssW: c.clientWidth };
  });
}

async function notBlank(page, id) {
  const p = await pixels(page, id);
  assert(p.w > 0 && p.h > 0, `${id}: canvas has no size`);
  assert(p.ink > 0.005 && p.colours >= 3, `${id}: looks blank (ink ${(p.ink * 100).toFixed(2)} %, ${p.colours} colours)`);
  const dpr = await page.evaluate(() => devicePixelRatio);
  assert(Math.abs(p.w - p.cssW * dpr) <= 2, `${id}: canvas is ${p.w} px wide, CSS ${p.cssW} × dpr ${dpr}`);
  return p;
}

/** The value cells of a result table: K0..K2, b0..b2. */
async function kb(page, scope) {
  const out = {};
  for (const k of ['K0', 'K1', 'K2', 'b0', 'b1', 'b2']) out[k] = await num(page, `${scope} [data-q="${k}"]`);
  return out;
}

async function dropFile(page, selector, name, bytes) {
  await page.evaluate(
    ({ selector, name, b64 }) => {
      const raw = atob(b64);
      const data = new Uint8Array(raw.length);
      for (let i = 0; i < raw.length; i++) data[i] = raw.charCodeAt(i);
      const dt = new DataTransfer();
      dt.items.add(new File([data], name, { type: 'application/octet-stream' }));
      const target = document.querySelector(selector);
      for (const type of ['dragenter', 'dragover', 'drop']) target.dispatchEvent(new DragEvent(type, { bubbles: true, cancelable: true, dataTransfer: dt }));
    },
    { selector, name, b64: Buffer.from(bytes).toString('base64') },
  );
}

async function setFile(page, selector, name, buffer) {
  await page.setInputFiles(selector, { name, mimeType: 'application/octet-stream', buffer: Buffer.from(buffer) });
}

async function waitFit(page, exp, file, timeout = 60000) {
  await page.waitForFunction(({ exp, file }) => document.getElementById(`res-${exp}`).dataset.file === file, { exp, file }, { timeout });
  await idle(page, timeout);
}

async function download(page, click) {
  const [dl] = await Promise.all([page.waitForEvent('download', { timeout: 15000 }), click()]);
  const path = join(artifacts, dl.suggestedFilename());
  await dl.saveAs(path);
  return { name: dl.suggestedFilename(), bytes: readFileSync(path) };
}

/**
 * Builds, inside the page, a MWLOGV01 log of n float32 3-vectors on a distorted sphere
 * (magnetometer-like, gauss) as window.__big: a File, so no 12 MB crosses the driver.
 */
function makeBigLog(page, n) {
  return page.evaluate((n) => {
    const rec = 12;
    const buf = new ArrayBuffer(16 + n * rec);
    const u8 = new Uint8Array(buf);
    const dv = new DataView(buf);
    for (let i = 0; i < 8; i++) u8[i] = 'MWLOGV01'.charCodeAt(i);
    dv.setUint32(8, 946684800, true);
    u8[12] = 3;
    u8[13] = 2;
    dv.setUint16(14, rec, true);
    const f = new Float32Array(buf, 16, n * 3);
    let s = 12345;
    const rnd = () => ((s = (s * 1103515245 + 12345) % 2147483648) / 2147483648) * 2 - 1;
    for (let k = 0; k < n; k++) {
      let x, y, z, m;
      do {
        x = rnd();
        y = rnd();
        z = rnd();
        m = Math.hypot(x, y, z);
      } while (m < 0.1 || m > 1);
      f[3 * k] = (0.47 * x) / m / 0.98 + 0.06;
      f[3 * k + 1] = (0.47 * y) / m / 1.02 - 0.02;
      f[3 * k + 2] = (0.47 * z) / m + 0.04;
    }
    window.__big = new File([buf], 'million.bin', { type: 'application/octet-stream' });
    return buf.byteLength;
  }, n);
}

/** Puts window.__big into a file input, as choosing it in the file dialog would. */
function chooseBig(page, selector) {
  return page.evaluate((selector) => {
    const dt = new DataTransfer();
    dt.items.add(window.__big);
    const input = document.querySelector(selector);
    input.files = dt.files;
    input.dispatchEvent(new Event('change', { bubbles: true }));
  }, selector);
}


// ------------------------------------------------------------------ live capture helpers

const LIVE_SEED = 7;
// `calib` (make cli) simulates the sessions a stand-in Pixhawk streams.
const CALIB = process.env.CALIB || join(repo, 'target/release/calib');

/** A simulated capture session as the bytes a serial port carries, and its truth. */
function simulatedSession(sensor) {
  const dir = mkdtempSync(join(tmpdir(), 'imucal-session-'));
  const [out, truth] = [join(dir, 'session.bin'), join(dir, 'truth.json')];
  execFileSync(CALIB, ['simulate', sensor, '--serial', '--seed', String(LIVE_SEED), '--out', out, '--truth', truth], { stdio: 'pipe' });
  const session = { stream: readFileSync(out), truth: JSON.parse(readFileSync(truth, 'utf8')) };
  rmSync(dir, { recursive: true });
  return session;
}
const AUTOPILOT_VIDS = [0x26ac, 0x3185, 0x3162, 0x2dae, 0x3163, 0x1209, 0x0483];

/**
 * Runs in the page before its scripts (page.addInitScript): replaces navigator.serial with
 * a stand-in whose requestPort() resolves a port that replays `b64` (raw MAVLink bytes) in
 * `chunk`-byte pieces every `delayMs`. What the page does is recorded in window.__serial:
 * the chooser's options, open()'s options, every write. Before clicking Connect a test may
 * set window.__serialPlan = {from, to, end: 'hold' | 'lost'}: replay bytes [from, to), then
 * keep the port open ('hold') or fail the stream as a pulled cable does ('lost').
 */
function installFakeSerial({ b64, chunk, delayMs, vendor }) {
  const raw = Uint8Array.from(atob(b64), (c) => c.charCodeAt(0));
  const log = (window.__serial = { requests: [], opens: [], writes: [], closes: 0, finished: false });
  const serial = new EventTarget();
  class FakePort extends EventTarget {
    constructor(plan) {
      super();
      this.plan = plan;
      this.readable = null;
      this.writable = null;
    }
    getInfo() {
      return { usbVendorId: vendor, usbProductId: 0x0011 };
    }
    async open(options) {
      log.opens.push(options);
      if (!options || !Number.isFinite(options.baudRate)) throw new TypeError("Failed to execute 'open' on 'SerialPort': required member baudRate is undefined.");
      if (this.readable) throw new DOMException('The port is already open.', 'InvalidStateError');
      this.readable = new ReadableStream({
        start: (c) => {
          this.ctrl = c;
          this.pump();
        },
        cancel: () => {
          this.cancelled = true;
        },
      });
      this.writable = new WritableStream({
        write: (bytes) => {
          if (this.lost) throw new DOMException('The device has been lost.', 'NetworkError');
          log.writes.push(Array.from(bytes));
        },
      });
    }
    async pump() {
      const { from, to, end } = this.plan;
      for (let o = from; o < to; o += chunk) {
        await new Promise((r) => setTimeout(r, delayMs));
        if (this.cancelled) return;
        this.ctrl.enqueue(raw.slice(o, Math.min(o + chunk, to)));
      }
      log.finished = true;
      if (end === 'lost') {
        this.lost = true;
        this.ctrl.error(new DOMException('The device has been lost.', 'NetworkError'));
        this.readable = null;
      }
    }
    async close() {
      log.closes++;
      this.readable = null;
      this.writable = null;
    }
  }
  serial.requestPort = async (options) => {
    log.requests.push(JSON.parse(JSON.stringify(options ?? {})));
    const plan = { from: 0, to: raw.length, end: 'hold', ...(window.__serialPlan || {}) };
    return new FakePort(plan);
  };
  serial.getPorts = async () => [];
  Object.defineProperty(Navigator.prototype, 'serial', { configurable: true, get: () => serial });
}

/** A fresh browser context (its own storage), its requests recorded in ctx.allRequests. */
async function newContext(options = {}) {
  const context = await ctx.browser.browser().newContext({ viewport: { width: 1280, height: 900 }, acceptDownloads: true, locale: 'en-US', ...options });
  context.on('request', (r) => ctx.allRequests.push(r.url()));
  return context;
}

/** MAVLink v2 frames in a byte array: [{msgid, sysid, compid}]. */
function mavlinkFrames(bytes) {
  const out = [];
  for (let i = 0; i + 12 <= bytes.length; ) {
    if (bytes[i] !== 0xfd) {
      i++;
      continue;
    }
    const len = bytes[i + 1];
    const signed = bytes[i + 2] & 1;
    out.push({ msgid: bytes[i + 7] | (bytes[i + 8] << 8) | (bytes[i + 9] << 16), sysid: bytes[i + 5], compid: bytes[i + 6] });
    i += 12 + len + (signed ? 13 : 0);
  }
  return out;
}

/** The simulator's true CAL_ACC0_* and K, b for a seed (the session replays the same simulation). */
function liveTruth(seed) {
  const truth = lab.simulate('acc', seed).truth;
  const c = truth.cal;
  const cal = {};
  ['X', 'Y', 'Z'].forEach((a, i) => {
    cal[`CAL_ACC0_${a}OFF`] = c.off[i];
    cal[`CAL_ACC0_${a}SCALE`] = c.scale[i];
  });
  return { cal, scale: truth.scale, bias: truth.bias };
}

const liveCount = (page) => page.$eval('#live-count', (e) => Number(e.dataset.n || 0));
const waitLiveCount = (page, n, timeout = 60000) => page.waitForFunction((n) => Number(document.getElementById('live-count').dataset.n || 0) === n, n, { timeout, polling: 50 });

/** Checks the fit of tab 1 against the simulator's truth for LIVE_SEED. */
async function checkLiveFit(page, name) {
  await waitFit(page, 'acc', name);
  assert((await text(page, '#npoints-acc')) === '10', 'the fit uses the 10 captured points');
  assert((await text(page, '#res-acc [data-q="points"]')) === '10', 'ten points fitted');
  const truth = liveTruth(LIVE_SEED);
  const r = await kb(page, '#res-acc');
  for (let i = 0; i < 3; i++) {
    near(r[`K${i}`], truth.scale[i], 0.005, `live capture: K${i} vs the simulator's truth`);
    near(r[`b${i}`], truth.bias[i], 0.05, `live capture: b${i} vs the simulator's truth`);
  }
  assert(/HIGHRES_IMU/.test(await text(page, '#warn-acc-file')), 'tab 1 says the capture came from HIGHRES_IMU and what that means for CAL');
}

// ------------------------------------------------------------------ the suite

const tests = [];
const test = (name, fn) => tests.push({ name, fn });
const ctx = {}; // shared between tests: browser, page, url

test('the page loads with its module, makes no foreign request, and shows the sample on a first visit', async () => {
  const { page, requests } = ctx;
  await page.goto(ctx.url, { waitUntil: 'load' });
  await waitReady(page);
  await page.waitForFunction(() => document.getElementById('res-acc').dataset.file && document.getElementById('res-mag').dataset.file, null, { timeout: 60000 });
  await idle(page);
  const foreign = requests.filter((u) => !u.startsWith(ctx.url) && !u.startsWith('data:') && !u.startsWith('blob:'));
  assert(!foreign.length, `requests outside the page's origin: ${foreign.join(', ')}`);
  assert(await page.$('#res-acc .truth-wrap'), 'the simulated sample shows no true values beside the fitted ones');
  for (const exp of ['acc', 'mag']) {
    for (let i = 0; i < 3; i++) {
      near(await num(page, `#res-${exp} [data-q="fK${i}"]`), await num(page, `#res-${exp} [data-q="tK${i}"]`), 0.01, `${exp} sample: K${i} vs its true value`);
      near(await num(page, `#res-${exp} [data-q="fb${i}"]`), await num(page, `#res-${exp} [data-q="tb${i}"]`), exp === 'acc' ? 0.05 : 0.01, `${exp} sample: b${i} vs its true value`);
    }
  }
  await notBlank(page, 'plot-acc-series');
  await notBlank(page, 'plot-acc-resid');
});

test('accelerometer: the course log, its header, the CAL fields and the course numbers', async () => {
  const { page } = ctx;
  await page.click('#tab-acc');
  if (haveCourse) {
    await setFile(page, '#file-acc', 'e_acc1_A.bin', course('e_acc1_A.bin'));
    await fill(page, { ...ACC_CAL, g: '9.8' });
    await waitFit(page, 'acc', 'e_acc1_A.bin');
    assert((await text(page, '#hdr-acc [data-q="format"]')) === 'MWLOGV01', 'header format');
    assert((await text(page, '#hdr-acc [data-q="fields"]')) === '6', 'header fields');
    assert((await text(page, '#hdr-acc [data-q="records"]')).replace(/\D/g, '') === '18353', 'header records');
    assert(/single|float32/i.test(await text(page, '#hdr-acc [data-q="value_type"]')), 'header value type');
    const r = await kb(page, '#res-acc');
    const want = { K0: 0.9912, K1: 0.9974, K2: 0.9947, b0: 0.0168, b1: 0.2691, b2: 0.1253 };
    for (const [k, v] of Object.entries(want)) near(r[k], v, 6e-5, `accelerometer ${k}`);
    near(await num(page, '#res-acc [data-q="cost_before"]'), 0.3376, 1e-4, 'cost before');
    near(await num(page, '#res-acc [data-q="cost_after"]'), 0.001049, 2e-6, 'cost after');
    assert((await text(page, '#npoints-acc')) === '10', 'ten feature points');
    for (const q of ['sK0', 'sb0', 'iterations', 'termination']) assert((await text(page, `#res-acc [data-q="${q}"]`)) !== '—', `${q} shown`);
  } else {
    await page.click('#sample-acc');
    await idle(page);
  }
  for (const id of ['plot-acc-series', 'plot-acc-resid', 'plot-acc-index']) await notBlank(page, id);
  await page.screenshot({ path: join(artifacts, 'tab-accelerometer.png'), fullPage: true });
  // For the README: the accelerometer tab from the top down to the end of its result.
  const bottom = await page.$eval('#res-acc', (e) => e.getBoundingClientRect().bottom + window.scrollY + 8);
  await page.screenshot({ path: join(repo, 'web/screenshot.png'), fullPage: true, clip: { x: 0, y: 0, width: 1280, height: Math.ceil(bottom) } });
});

test('g comparison: the g = 1 column is K/9.8 and b does not change', async () => {
  const { page } = ctx;
  await page.click('#tab-g');
  await page.waitForFunction(() => document.querySelector('#g-table [data-q="g1-K0"]'), null, { timeout: 30000 });
  for (let i = 0; i < 3; i++) {
    const k98 = await num(page, `#g-table [data-q="g98-K${i}"]`);
    const k1 = await num(page, `#g-table [data-q="g1-K${i}"]`);
    near(k1, k98 / 9.8, 3e-6, `g = 1 K${i} = K/9.8`);
    near(await num(page, `#g-table [data-q="g1-b${i}"]`), await num(page, `#g-table [data-q="g98-b${i}"]`), 2e-5, `b${i} unchanged with g`);
    near(await num(page, `#g-table [data-q="g98-K${i}"]`), await num(page, `#res-acc [data-q="K${i}"]`), 2e-6, `g = 9.8 column equals tab 1, K${i}`);
  }
  if (haveCourse) {
    const want = [0.1011, 0.1018, 0.1015];
    for (let i = 0; i < 3; i++) near(await num(page, `#g-table [data-q="g1-K${i}"]`), want[i], 6e-5, `course g = 1 K${i}`);
  }
});

test('attitude: pitch and roll from accdata.mat coincide for both calibrations', async () => {
  const { page } = ctx;
  await page.click('#tab-g');
  const name = haveCourse ? 'accdata.mat' : null;
  if (name) {
    await setFile(page, '#file-att', name, course(name));
    await page.waitForFunction((n) => document.getElementById('att-diff').dataset.source === n, name, { timeout: 30000 });
    assert((await text(page, '#hdr-att [data-q="format"]')) === 'MAT', 'attitude file read as MAT');
  } else {
    await page.waitForFunction(() => document.getElementById('att-diff').dataset.source, null, { timeout: 30000 });
  }
  await idle(page);
  const diff = parseFloat(await page.$eval('#att-diff', (e) => e.dataset.maxdiff));
  assert(diff < 1e-6, `pitch/roll differ by ${diff}° between g = 9.8 and g = 1`);
  await notBlank(page, 'plot-att');
  await page.screenshot({ path: join(artifacts, 'tab-g-comparison.png'), fullPage: true });
});

test('magnetometer: a .params file fills CAL_MAG0_*, e3_m_A.bin by drag and drop, the course numbers', async () => {
  const { page } = ctx;
  await page.click('#tab-mag');
  const params = ['# Onboard parameters for Vehicle 1', '#', '# Vehicle-Id Component-Id Name Value Type'];
  for (const [k, v] of Object.entries(MAG_CAL)) params.push(`1\t1\t${k}\t${v}\t9`);
  params.push('1\t1\tCAL_ACC0_XOFF\t0.5\t9');
  await setFile(page, '#params-mag', 'course-mag.params', params.join('\n') + '\n');
  await page.waitForFunction(() => document.querySelector('[name="CAL_MAG0_XOFF"]').value === '0.064', null, { timeout: 10000 });
  assert((await page.inputValue('[name="CAL_MAG0_ZOFF"]')) === '-0.053', 'CAL_MAG0_ZOFF filled from the .params file');
  assert((await page.inputValue('[name="CAL_ACC0_XOFF"]')) !== '0.5', 'the magnetometer .params drop must not touch the accelerometer fields');
  if (haveCourse) {
    await dropFile(page, '#drop-mag', 'e3_m_A.bin', course('e3_m_A.bin'));
    await waitFit(page, 'mag', 'e3_m_A.bin');
    assert((await text(page, '#hdr-mag [data-q="records"]')).replace(/\D/g, '') === '240', '240 magnetometer records');
    const r = await kb(page, '#res-mag');
    const want = { K0: 0.9853, K1: 1.0202, K2: 1.0004, b0: -0.1448, b1: -0.0334, b2: 0.0898 };
    for (const [k, v] of Object.entries(want)) near(r[k], v, 6e-5, `magnetometer ${k}`);
    near(await num(page, '#res-mag [data-q="cost_before"]'), 2.7905, 2e-4, 'magnetometer cost before');
    near(await num(page, '#res-mag [data-q="cost_after"]'), 0.4698, 2e-4, 'magnetometer cost after');
    near(await num(page, '#res-mag [data-q="cost_px4"]'), 0.5521, 2e-4, "PX4's own calibration cost");
    near(await num(page, '#res-mag [data-q="mean_norm"]'), 0.47174, 1e-5, 'mean norm (gauss)');
  } else {
    await dropFile(page, '#drop-mag', 'sample.bin', Buffer.alloc(0));
    await page.click('#sample-mag');
    await idle(page);
  }
  for (const id of ['plot-mag-series', 'plot-mag-resid', 'plot-mag-index', 'plot-mag-sphere']) await notBlank(page, id);
  // Rotating the 3D view with the mouse and with the keyboard redraws it.
  await page.$eval('#plot-mag-sphere', (c) => c.scrollIntoView({ block: 'center' }));
  await page.waitForTimeout(100);
  const before = await pixels(page, 'plot-mag-sphere');
  const box = await page.$eval('#plot-mag-sphere', (c) => {
    const r = c.getBoundingClientRect();
    return { x: r.x + r.width / 2, y: r.y + r.height / 2 };
  });
  await page.mouse.move(box.x, box.y);
  await page.mouse.down();
  await page.mouse.move(box.x + 80, box.y + 30, { steps: 5 });
  await page.mouse.up();
  await page.waitForTimeout(150);
  const dragged = await pixels(page, 'plot-mag-sphere');
  assert(dragged.hash !== before.hash, 'dragging did not rotate the sphere');
  await page.focus('#plot-mag-sphere');
  await page.keyboard.press('ArrowLeft');
  await page.waitForTimeout(150);
  assert((await pixels(page, 'plot-mag-sphere')).hash !== dragged.hash, 'the arrow keys did not rotate the sphere');
  await page.screenshot({ path: join(artifacts, 'tab-magnetometer.png'), fullPage: true });
});

test('exports: PX4 .params, MATLAB, JSON, CSV of residuals, and a PNG of a plot', async () => {
  const { page } = ctx;
  await page.click('#tab-acc');
  await idle(page);
  const params = await download(page, () => page.click('#res-acc [data-export="params"]'));
  assert(/CAL_ACC0_XSCALE/.test(params.bytes.toString()), `the .params export names CAL_ACC0_XSCALE: ${params.bytes.toString().slice(0, 200)}`);
  const m = await download(page, () => page.click('#res-acc [data-export="matlab"]'));
  assert(/Ka\s*=\s*diag\(\[/.test(m.bytes.toString()) && /ba\s*=\s*\[/.test(m.bytes.toString()), 'MATLAB lines Ka = diag([...]); ba = [...];');
  const j = await download(page, () => page.click('#res-acc [data-export="json"]'));
  const json = JSON.parse(j.bytes.toString());
  assert(json.report && Array.isArray(json.report.scale), 'JSON export holds the report');
  if (haveCourse) near(json.report.scale[0], 0.9912, 6e-5, 'JSON K_x');
  const csv = await download(page, () => page.click('#res-acc [data-export="csv"]'));
  assert(csv.bytes.toString().trim().split(/\r?\n/).length >= (haveCourse ? 11 : 7), 'CSV has a header and one line per point');
  const png = await download(page, () => page.click('button.png[data-canvas="plot-acc-resid"]'));
  assert(png.bytes.subarray(1, 4).toString() === 'PNG' && png.name.endsWith('.png'), 'the PNG export is a PNG file');
});

test('a 1,000,000-sample fit shows progress, keeps the page responsive, and can be cancelled', async () => {
  const { page } = ctx;
  await page.click('#tab-mag');
  await idle(page);
  await makeBigLog(page, 1_000_000);
  await page.evaluate(() => {
    const m = (window.__monitor = { gaps: [], texts: [], ticks: 0, last: performance.now(), on: true });
    const frame = () => {
      const now = performance.now();
      m.gaps.push(now - m.last);
      m.last = now;
      if (m.on) requestAnimationFrame(frame);
    };
    requestAnimationFrame(frame);
    m.timer = setInterval(() => m.ticks++, 50);
    const out = document.getElementById('prog-mag-text');
    new MutationObserver(() => m.texts.push(out.textContent)).observe(out, { childList: true, characterData: true, subtree: true });
  });
  const t0 = Date.now();
  await chooseBig(page, '#file-mag');
  await waitFit(page, 'mag', 'million.bin', 180000);
  const seconds = (Date.now() - t0) / 1000;
  const mon = await page.evaluate(() => {
    const m = window.__monitor;
    m.on = false;
    clearInterval(m.timer);
    return { gaps: m.gaps, texts: m.texts, ticks: m.ticks };
  });
  const iterTexts = [...new Set(mon.texts.filter((s) => /Iteration|迭代/.test(s)))];
  assert(iterTexts.length >= 2, `progress did not update per iteration: ${JSON.stringify(mon.texts.slice(0, 8))}`);
  const worst = Math.max(...mon.gaps.slice(1));
  console.log(`      1e6 samples: ${seconds.toFixed(1)} s, ${iterTexts.length} progress updates, ${mon.ticks} timer ticks, worst frame gap ${worst.toFixed(0)} ms`);
  assert(worst < 500, `the main thread froze for ${worst.toFixed(0)} ms`);
  assert(mon.ticks >= Math.floor((seconds * 1000) / 50 / 4), `timer ticks ${mon.ticks} in ${seconds} s: the main thread was blocked`);
  assert((await text(page, '#res-mag [data-q="points"]')) === '1000000', 'all 1,000,000 samples fitted');
  const bigK = await num(page, '#res-mag [data-q="K0"]');

  // A second long fit, cancelled while it runs: the last good result stays and is marked stale.
  await page.fill('[name="CAL_MAG0_XOFF"]', '0.07');
  await page.waitForFunction(() => /Iteration|迭代/.test(document.getElementById('prog-mag-text').textContent) && !document.getElementById('cancel-mag').hidden, null, { timeout: 60000, polling: 20 });
  await page.click('#cancel-mag');
  await page.waitForFunction(() => !document.getElementById('stale-mag').hidden, null, { timeout: 5000 });
  assert(/Cancelled|取消/.test(await text(page, '#prog-mag-text')), 'the page says the fit was cancelled');
  near(await num(page, '#res-mag [data-q="K0"]'), bigK, 1e-12, 'the last good result is kept after cancelling');
  // A fresh worker answers again.
  await page.fill('[name="CAL_MAG0_XOFF"]', String(MAG_CAL.CAL_MAG0_XOFF));
  if (haveCourse) {
    await setFile(page, '#file-mag', 'e3_m_A.bin', course('e3_m_A.bin'));
    await waitFit(page, 'mag', 'e3_m_A.bin');
    near(await num(page, '#res-mag [data-q="K0"]'), 0.9853, 6e-5, 'magnetometer after the restart');
  } else {
    await page.click('#sample-mag');
    await idle(page);
  }
  assert(await page.$eval('#stale-mag', (e) => e.hidden), 'not stale after a good fit');
});

test('bad input: a wrong file, a truncated log, a NaN field, too few points, degenerate points', async () => {
  const { page } = ctx;
  await page.click('#tab-acc');
  await idle(page);
  const base = haveCourse ? course('e_acc1_A.bin') : null;
  const good = await kb(page, '#res-acc');
  const goodName = await page.$eval('#res-acc', (e) => e.dataset.file);
  try {

  // 1. Not a log at all.
  await setFile(page, '#file-acc', 'notes.bin', Buffer.from('These are my lecture notes, not a Pixhawk log.\n'.repeat(20)));
  await page.waitForFunction(() => !document.getElementById('err-acc-file').hidden, null, { timeout: 15000 });
  await idle(page);
  const msg = await text(page, '#err-acc-file');
  assert(msg.length > 10, 'a wrong file gives a message next to the file input');
  assert(await visible(page, '#stale-acc'), 'the last good result is marked stale');
  near(await num(page, '#res-acc [data-q="K0"]'), good.K0, 1e-12, 'the last good result is kept');

  // 2. A truncated log: a clear message or warning, never silence.
  if (base) {
    await setFile(page, '#file-acc', 'truncated.bin', base.subarray(0, base.length - 7));
    await page.waitForFunction(() => !document.getElementById('err-acc-file').hidden || document.querySelectorAll('#warn-acc-file li').length > 0, null, { timeout: 15000 });
    await idle(page);
  }

  // 3. A field that is not a number.
  if (base) {
    await setFile(page, '#file-acc', 'e_acc1_A.bin', base);
    await waitFit(page, 'acc', 'e_acc1_A.bin');
  } else {
    await page.click('#sample-acc');
    await idle(page);
  }
  await page.fill('[name="CAL_ACC0_XOFF"]', 'abc');
  await page.waitForFunction(() => !document.getElementById('err-acc-cal').hidden, null, { timeout: 5000 });
  await idle(page);
  assert(/CAL_ACC0_XOFF/.test(await text(page, '#err-acc-cal')), 'the NaN message names the field');
  assert((await page.getAttribute('[name="CAL_ACC0_XOFF"]', 'aria-invalid')) === 'true', 'the field is marked invalid');
  assert(await visible(page, '#stale-acc'), 'stale after a NaN field');
  await page.fill('[name="CAL_ACC0_XOFF"]', ACC_CAL.CAL_ACC0_XOFF);
  await idle(page);
  assert(await page.$eval('#err-acc-cal', (e) => e.hidden), 'the NaN message goes once the field is fixed');
  assert(await page.$eval('#stale-acc', (e) => e.hidden), 'no longer stale once the field is fixed');

  // 4. Too few points.
  await setFile(page, '#file-acc', 'three.csv', '9.8,0,0\n0,9.8,0\n0,0,9.8\n');
  await page.waitForFunction(() => [...document.querySelectorAll('#panel-acc .msg, #err-options')].some((e) => !e.hidden && e.classList.contains('error')), null, { timeout: 15000 });
  await idle(page);
  assert(await visible(page, '#stale-acc'), 'stale after too few points');

  // 5. Degenerate points: all on one face.
  const flat = Array.from({ length: 30 }, (_, k) => `${(0.01 * Math.sin(k)).toFixed(4)},${(0.01 * Math.cos(k)).toFixed(4)},9.8`).join('\n');
  await setFile(page, '#file-acc', 'one-face.csv', flat + '\n');
  await idle(page);
  await page.waitForTimeout(300);
  const flagged = await page.evaluate(() => {
    const err = [...document.querySelectorAll('#panel-acc .msg.error')].some((e) => !e.hidden);
    const v = document.querySelector('#res-acc [data-q="verdict"]');
    const un = document.querySelector('#res-acc ul[data-q="unidentifiable"]');
    const fresh = document.getElementById('res-acc').dataset.file === 'one-face.csv';
    return err || (fresh && ((v && v.dataset.level !== 'pass') || !!un));
  });
  assert(flagged, 'degenerate points are neither reported as an error nor flagged by the verdict');
  } finally {
    // Back to the good file for the remaining tests.
    if (base) {
      await setFile(page, '#file-acc', 'e_acc1_A.bin', base);
      await waitFit(page, 'acc', 'e_acc1_A.bin');
    } else {
      await page.click('#sample-acc');
      await idle(page);
    }
  }
  assert(goodName, 'had a good result');
});

test('language: the switch, ?lang=zh, and error messages in Chinese', async () => {
  const { page } = ctx;
  await page.click('#lang-toggle');
  await page.waitForFunction(() => document.documentElement.lang.startsWith('zh'));
  assert(/加速度计/.test(await text(page, '#tab-acc')), 'tab 1 in Chinese');
  assert(/磁力计/.test(await text(page, '#tab-mag')), 'tab 3 in Chinese');
  assert(/刻度因子|零偏/.test(await text(page, '#res-acc')), 'result labels in Chinese');
  await setFile(page, '#file-att', 'garbage.bin', Buffer.from([1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18]));
  await page.waitForFunction(() => !document.getElementById('err-att-file').hidden, null, { timeout: 15000 });
  const zh = await text(page, '#err-att-file');
  assert(/[\u4e00-\u9fff]/.test(zh), `the error message is not in Chinese: ${zh}`);
  await page.click('#lang-toggle');
  await page.waitForFunction(() => document.documentElement.lang === 'en');
  const en = await text(page, '#err-att-file');
  assert(!/[\u4e00-\u9fff]/.test(en) && en.length > 5, `the same error in English: ${en}`);
  if (haveCourse) {
    await setFile(page, '#file-att', 'accdata.mat', course('accdata.mat'));
    await page.waitForFunction(() => document.getElementById('err-att-file').hidden, null, { timeout: 15000 });
  }
  const other = watch(await ctx.browser.newPage(), 'zh');
  await other.goto(`${ctx.url}?lang=zh`);
  await waitReady(other);
  assert(/加速度计/.test(await text(other, '#tab-acc')), '?lang=zh opens in Chinese');
  assert((await other.$eval('#lang-toggle', (b) => b.textContent)) === 'English', 'the switch offers English');
  await other.close();
});

test('reload: form values, the chosen tab and the last loaded files come back', async () => {
  const { page } = ctx;
  await page.click('#tab-mag');
  await page.selectOption('#opt-model', 'diag');
  await idle(page);
  await page.waitForTimeout(300);
  const kBefore = await num(page, '#res-acc [data-q="K0"]');
  await page.reload();
  await waitReady(page);
  await idle(page);
  assert((await page.getAttribute('#tab-mag', 'aria-selected')) === 'true', 'the magnetometer tab is selected again');
  for (const [k, v] of Object.entries(ACC_CAL)) assert((await page.inputValue(`[name="${k}"]`)) === v, `${k} kept`);
  assert((await page.inputValue('[name="CAL_MAG0_XOFF"]')) === '0.064', 'CAL_MAG0_XOFF kept');
  const name = haveCourse ? 'e_acc1_A.bin' : null;
  if (name) {
    await page.waitForFunction((n) => document.getElementById('res-acc').dataset.file === n, name, { timeout: 30000 });
    assert((await page.$eval('#name-mag', (o) => o.value)) === 'e3_m_A.bin', 'the magnetometer file is back');
  }
  near(await num(page, '#res-acc [data-q="K0"]'), kBefore, 1e-12, 'the same result after the reload');
});

test('keyboard and layout: tabs with the arrow keys, a label on every input, readable at 360 px', async () => {
  const { page } = ctx;
  await page.focus('#tab-mag');
  await page.keyboard.press('ArrowLeft');
  assert((await page.getAttribute('#tab-g', 'aria-selected')) === 'true', 'ArrowLeft selects the previous tab');
  assert(await page.evaluate(() => document.activeElement.id === 'tab-g'), 'and focuses it');
  await page.keyboard.press('Home');
  assert((await page.getAttribute('#tab-acc', 'aria-selected')) === 'true', 'Home selects the first tab');
  const unlabelled = await page.evaluate(() =>
    [...document.querySelectorAll('input, select, textarea')]
      .filter((i) => !(i.labels && i.labels.length) && !i.getAttribute('aria-label') && !i.getAttribute('aria-labelledby'))
      .map((i) => i.id || i.name),
  );
  assert(!unlabelled.length, `inputs without a label: ${unlabelled.join(', ')}`);
  await page.setViewportSize({ width: 360, height: 780 });
  await page.waitForTimeout(400);
  const overflow = await page.evaluate(() => document.documentElement.scrollWidth - document.documentElement.clientWidth);
  assert(overflow <= 1, `the page scrolls sideways by ${overflow} px at 360 px`);
  await notBlank(page, 'plot-acc-resid');
  await page.screenshot({ path: join(artifacts, 'narrow-360.png'), fullPage: true });
  await page.click('#large-toggle');
  await page.setViewportSize({ width: 1280, height: 900 });
  await page.waitForTimeout(300);
  await page.screenshot({ path: join(artifacts, 'large-type.png') });
  await page.click('#large-toggle');
});

test('live capture: without Web Serial the tab explains why and offers the file route', async () => {
  const context = await newContext();
  try {
    await context.addInitScript(() => {
      delete Navigator.prototype.serial;
    });
    const page = watch(await context.newPage(), 'no-serial');
    await page.goto(ctx.url, { waitUntil: 'load' });
    await waitReady(page);
    await page.click('#tab-live');
    await page.waitForFunction(() => !document.getElementById('live-unsupported').hidden, null, { timeout: 15000 });
    const msg = await text(page, '#live-unsupported');
    assert(/Web Serial/.test(msg) && /Firefox/.test(msg) && /e_acc1_A\.bin/.test(msg) && /tab 1/.test(msg), `the explanation names the reason and the file route: ${msg}`);
    assert(await page.$eval('#live-connect', (b) => b.disabled), 'Connect is disabled without Web Serial');
    assert(await page.$eval('#options', (e) => e.hidden), 'the fit options are hidden on the live tab');
    await page.click('#lang-toggle');
    assert(/Web Serial/.test(await text(page, '#live-unsupported')) && /[\u4e00-\u9fff]/.test(await text(page, '#live-unsupported')), 'the explanation in Chinese');
    assert(/实时采集/.test(await text(page, '#tab-live')), 'tab 4 in Chinese');
    await page.click('#lang-toggle');
  } finally {
    await context.close();
  }
});

test('live capture: a stand-in Pixhawk streams a session; the 10 poses light up, HEARTBEAT and COMMAND_LONG go out, tab 1 fits the capture', async () => {
  const { stream } = simulatedSession('acc');
  ctx.liveStream = stream;
  const context = await newContext();
  ctx.liveContext = context;
  await context.addInitScript(installFakeSerial, { b64: Buffer.from(stream).toString('base64'), chunk: 4096, delayMs: 8, vendor: 0x26ac });
  const page = watch(await context.newPage(), 'live');
  ctx.livePage = page;
  await page.goto(ctx.url, { waitUntil: 'load' });
  await waitReady(page);
  await idle(page);
  await page.click('#tab-live');
  await page.waitForFunction(() => !document.getElementById('live-connect').disabled, null, { timeout: 15000 });
  assert(await page.$eval('#live-unsupported', (e) => e.hidden), 'no "unsupported" message where Web Serial exists');
  await page.check('input[name="live-sensor"][value="mag"]');
  await page.waitForFunction(() => document.querySelectorAll('#live-guide li.face progress').length === 6, null, { timeout: 5000 });
  assert(/upside down/.test(await text(page, '#live-guide li.face[data-face="+z"]')), 'the magnetometer capture shows the six faces by name');
  await page.check('input[name="live-sensor"][value="acc"]');
  await page.waitForFunction(() => document.querySelectorAll('#live-guide li.pose').length === 10, null, { timeout: 5000 });
  assert((await page.$$('#live-guide li.pose svg polygon')).length >= 20, 'each pose picture shows the board');
  // The board's CAL_ACC0_* (HIGHRES_IMU is calibrated on PX4): the simulator's values.
  const truth = liveTruth(LIVE_SEED);
  await page.click('#tab-acc');
  await fill(page, truth.cal);
  await idle(page);
  await page.click('#tab-live');

  const seen = [];
  await page.exposeFunction('__lit', (n) => seen.push(n));
  await page.evaluate(() => {
    new MutationObserver(() => window.__lit(document.querySelectorAll('#live-guide li.pose.lit').length)).observe(document.getElementById('live-guide'), { subtree: true, attributes: true, attributeFilter: ['class'] });
  });
  await page.click('#live-connect');
  await page.waitForFunction(() => /HIGHRES_IMU/.test(document.getElementById('live-stream').textContent), null, { timeout: 15000 });
  const note = await text(page, '#live-stream');
  assert(/already calibrated/.test(note) && /CAL_ACC0_\*/.test(note), `the page says the stream is calibrated and CAL must be undone: ${note}`);
  await page.waitForFunction(() => Number(document.getElementById('live-count').dataset.n || 0) >= 3, null, { timeout: 30000, polling: 50 });
  assert(/Hz/.test(await text(page, '#live-link [data-q="rate"]')), 'the message rate is shown');
  near(parseFloat(await text(page, '#live-link [data-q="rate"]')), 250, 2, 'message rate (Hz)');
  assert((await text(page, '#live-link [data-q="crc_errors"]')) === '0', 'link health: no CRC errors');
  assert(/PX4/.test(await text(page, '#live-link [data-q="device"]')), 'the device is named by its USB vendor id');
  await notBlank(page, 'plot-live-sphere');
  await page.screenshot({ path: join(artifacts, 'live-capturing.png'), fullPage: true });

  // Done: the capture goes to tab 1 by itself and is fitted there.
  await page.waitForFunction(() => document.getElementById('tab-acc').getAttribute('aria-selected') === 'true', null, { timeout: 60000 });
  const name = await page.$eval('#name-acc', (o) => o.value);
  assert(/^live-acc-\d{8}-\d{6}\.bin$/.test(name), `the capture is loaded in tab 1 as a .bin: ${name}`);
  await checkLiveFit(page, name);
  ctx.liveName = name;

  await page.click('#tab-live');
  assert((await liveCount(page)) === 10, '10 points captured');
  assert((await page.$$('#live-guide li.pose.lit')).length === 10, 'all ten pose pictures lit');
  assert(new Set(seen).size >= 5 && Math.max(...seen) === 10, `the pictures lit up one by one: ${[...new Set(seen)].join(', ')}`);
  assert((await page.$$('#live-coverage .chip.on')).length === 6, 'coverage: all six axis directions reached');
  assert((await page.$eval('#live-state', (e) => e.dataset.state)) === 'done', 'the state line says the capture is complete');

  const log = await page.evaluate(() => window.__serial);
  assert(log.requests.length === 1, 'one port request');
  const vids = (log.requests[0].filters || []).map((f) => f.usbVendorId);
  for (const v of AUTOPILOT_VIDS) assert(vids.includes(v), `the chooser filters for vendor 0x${v.toString(16)}: ${vids.map((x) => x.toString(16))}`);
  assert(log.opens[0] && log.opens[0].baudRate === 115200, `open() with baudRate 115200: ${JSON.stringify(log.opens[0])}`);
  const frames = log.writes.flatMap((w) => mavlinkFrames(w));
  const heartbeats = frames.filter((f) => f.msgid === 0);
  const commands = frames.filter((f) => f.msgid === 76);
  assert(heartbeats.length >= 1 && log.writes.some((w) => w[0] === 0xfd && w[7] === 0 && w[8] === 0 && w[9] === 0), `the page sent a HEARTBEAT (0xFD frame, msgid 0): ${frames.map((f) => f.msgid)}`);
  assert(commands.length >= 1, `the page sent a COMMAND_LONG (msgid 76): ${frames.map((f) => f.msgid)}`);
  assert(heartbeats.every((f) => f.sysid === 255), 'the HEARTBEAT comes from a ground station id (255)');

  // The downloads of the capture.
  const bin = await download(page, () => page.click('#live-bin'));
  assert(bin.bytes.subarray(0, 8).toString() === 'MWLOGV01' && bin.bytes[12] === 6, 'the .bin is the course logger layout with 6 fields');
  const csv = await download(page, () => page.click('#live-csv'));
  assert(csv.bytes.toString().trim().split(/\r?\n/).length >= 10000, 'the .csv has one line per sample');
  await page.screenshot({ path: join(artifacts, 'live-done.png'), fullPage: true });
  await page.setViewportSize({ width: 360, height: 780 });
  await page.waitForTimeout(300);
  const overflow = await page.evaluate(() => document.documentElement.scrollWidth - document.documentElement.clientWidth);
  assert(overflow <= 1, `the live tab scrolls sideways by ${overflow} px at 360 px`);
  await page.screenshot({ path: join(artifacts, 'live-narrow-360.png'), fullPage: true });
  await page.setViewportSize({ width: 1280, height: 900 });
});

test('live capture: redo a pose; the redo is kept across a reload and replayed', async () => {
  const page = ctx.livePage;
  assert(page, 'the previous live test left its page');
  await page.click('#tab-live');
  const tile = await page.$('#live-guide li.pose.lit[data-pose="3"]');
  assert(tile, 'pose 4 (on its left side) is lit');
  const point = Number(await tile.getAttribute('data-point'));
  await page.click('#live-guide li.pose[data-pose="3"] button');
  await waitLiveCount(page, 9, 5000);
  assert(!(await page.$('#live-guide li.pose.lit[data-pose="3"]')), 'the redone pose is no longer lit');
  await page.waitForFunction(() => /dropped/.test(document.getElementById('live-state').textContent), null, { timeout: 5000 });
  await page.waitForTimeout(400); // one write to IndexedDB
  await page.reload();
  await waitReady(page);
  await page.click('#tab-live');
  await page.waitForFunction(() => document.querySelectorAll('#live-offers li').length > 0, null, { timeout: 15000 });
  const offer = await page.$('#live-offers li[data-state="unfinished"]');
  assert(offer, 'the capture with a redone pose is offered as unfinished');
  assert(/9 points/.test(await offer.textContent()), `the offer counts 9 points: ${await offer.textContent()}`);
  await offer.$eval('button[data-act="resume"]', (b) => b.click());
  await waitLiveCount(page, 9, 15000);
  assert(!(await page.$('#live-guide li.pose.lit[data-pose="3"]')), 'after the replay the redone pose is still open');
  assert(Number.isInteger(point), 'had the point index');
});

test('live capture: a pulled cable is reported, the points survive a reload, and resuming completes the capture', async () => {
  const page = ctx.livePage;
  const stream = ctx.liveStream;
  const cut = 280000;
  await page.click('#tab-live');
  await page.click('#live-new');
  await waitLiveCount(page, 0, 5000);
  assert((await page.$$('#live-guide li.pose.lit')).length === 0, 'a new capture starts with no pose lit');
  await page.evaluate((cut) => {
    window.__serialPlan = { from: 0, to: cut, end: 'lost' };
  }, cut);
  await page.click('#live-connect');
  await page.waitForFunction(() => /disconnected|断开/.test(document.getElementById('live-msg').textContent) && document.getElementById('live-msg').classList.contains('error'), null, { timeout: 30000 });
  const n = await liveCount(page);
  assert(n >= 3 && n < 10, `some points before the cable was pulled: ${n}`);
  const msg = await text(page, '#live-msg');
  assert(new RegExp(`${n} points`).test(msg) && /kept/.test(msg), `the loss is reported with what was kept: ${msg}`);
  assert(!(await page.$eval('#live-connect', (b) => b.disabled)), 'Connect is available again');
  await page.waitForTimeout(400);

  await page.reload();
  await waitReady(page);
  await page.click('#tab-live');
  await page.waitForFunction(() => document.querySelector('#live-offers li[data-state="unfinished"]'), null, { timeout: 15000 });
  const offers = await page.$$eval('#live-offers li[data-state="unfinished"]', (ls) => ls.map((l) => ({ sid: l.dataset.sid, text: l.textContent })));
  const mine = offers.find((o) => new RegExp(`${n} points`).test(o.text));
  assert(mine, `the interrupted capture is offered after the reload: ${JSON.stringify(offers)}`);
  const bin = await download(page, () => page.click(`#live-offers li[data-sid="${mine.sid}"] button[data-act="bin"]`));
  assert(bin.bytes.subarray(0, 8).toString() === 'MWLOGV01', 'the unfinished capture downloads as a .bin');
  await page.click(`#live-offers li[data-sid="${mine.sid}"] button[data-act="resume"]`);
  await waitLiveCount(page, n, 15000);
  assert(/Resumed/.test(await text(page, '#live-msg')), 'the page says it resumed');

  // The board is plugged in again and streams on from where the cable was pulled.
  await page.evaluate((cut) => {
    window.__serialPlan = { from: cut, end: 'hold' };
  }, cut);
  await page.click('#live-connect');
  await page.waitForFunction(() => document.getElementById('tab-acc').getAttribute('aria-selected') === 'true', null, { timeout: 60000 });
  const name = await page.$eval('#name-acc', (o) => o.value);
  await checkLiveFit(page, name);
  await page.click('#tab-live');
  assert((await liveCount(page)) === 10, '10 points after resuming');
  assert(stream.length > cut, 'the stream was cut inside');
  await ctx.liveContext.close();
});

test('live capture: a stand-in Pixhawk turned on its six faces fills the face bars, and tab 3 fits the capture', async () => {
  const session = simulatedSession('mag');
  const { stream } = session;
  const context = await newContext();
  await context.addInitScript(installFakeSerial, { b64: Buffer.from(stream).toString('base64'), chunk: 4096, delayMs: 4, vendor: 0x3162 });
  const page = watch(await context.newPage(), 'live-mag');
  await page.goto(ctx.url, { waitUntil: 'load' });
  await waitReady(page);
  await idle(page);
  // The board's CAL_MAG0_* (HIGHRES_IMU is calibrated on PX4): the simulator's values.
  const c = session.truth.cal;
  const cal = {};
  ['X', 'Y', 'Z'].forEach((a, i) => {
    cal[`CAL_MAG0_${a}OFF`] = c.off[i];
    cal[`CAL_MAG0_${a}SCALE`] = c.scale[i];
  });
  await page.click('#tab-mag');
  await fill(page, cal);
  await idle(page);
  await page.click('#tab-live');
  await page.waitForFunction(() => !document.getElementById('live-connect').disabled, null, { timeout: 15000 });
  await page.check('input[name="live-sensor"][value="mag"]');
  await page.click('#live-connect');
  // Done: the 240 samples go to tab 3 by themselves.
  await page.waitForFunction(() => document.getElementById('tab-mag').getAttribute('aria-selected') === 'true', null, { timeout: 90000 });
  const name = await page.$eval('#name-mag', (o) => o.value);
  assert(/^live-mag-\d{8}-\d{6}\.bin$/.test(name), `the capture is loaded in tab 3 as a .bin: ${name}`);
  await waitFit(page, 'mag', name);
  const r = await kb(page, '#res-mag');
  const m = await num(page, '#res-mag [data-q="mean_norm"]');
  const F = session.truth.magnitude;
  for (let i = 0; i < 3; i++) {
    // Normalised by the mean norm m rather than the true field F: K·m/F and b/m.
    near(r[`K${i}`], session.truth.scale[i] * (m / F), 0.01, `live magnetometer: K${i} vs the truth`);
    near(r[`b${i}`], session.truth.bias[i] / m, 0.01, `live magnetometer: b${i} vs the truth`);
  }
  await page.click('#tab-live');
  const bars = await page.$$eval('#live-guide li.face progress', (ps) => ps.map((p) => Number(p.value)));
  assert(bars.length === 6 && bars.every((v) => v === 40), `all six face bars full: ${bars}`);
  await page.screenshot({ path: join(artifacts, 'live-mag-done.png'), fullPage: true });
  await context.close();
});

test('offline: after the first visit the page, its module and a fit work with no network', async () => {
  const server = await serve(root);
  const context = await newContext();
  try {
    const page = watch(await context.newPage(), 'offline');
    await page.goto(server.url, { waitUntil: 'load' });
    await waitReady(page);
    await page.waitForFunction(() => document.getElementById('res-acc').dataset.file, null, { timeout: 60000 });
    await page.evaluate(() => navigator.serviceWorker.ready.then(() => true));
    await page.waitForFunction(() => navigator.serviceWorker.controller, null, { timeout: 15000 });
    const script = await page.evaluate(() => navigator.serviceWorker.controller.scriptURL);
    assert(script === new URL('sw.js', server.url).href, `the service worker beside index.html controls the page: ${script}`);
    // Every file of the page is in the cache before the network goes.
    await page.waitForFunction(async () => {
      const keys = await caches.keys();
      const c = keys.find((k) => k.startsWith('imucal-'));
      if (!c) return false;
      const cache = await caches.open(c);
      const need = ['index.html', 'web/main.js', 'web/capture.js', 'web/serial.js', 'web/worker.js', 'web/pkg/imucal_wasm_bg.wasm'];
      return (await Promise.all(need.map((p) => cache.match(new URL(p, location.href).href)))).every(Boolean);
    }, null, { timeout: 15000, polling: 100 });
    await context.setOffline(true);
    await server.close();
    await page.reload({ waitUntil: 'load' });
    await waitReady(page);
    await page.waitForFunction(() => document.getElementById('res-acc').dataset.file, null, { timeout: 60000 });
    await page.click('#sample-acc');
    await page.waitForFunction(() => /sample-acc-/.test(document.getElementById('res-acc').dataset.file), null, { timeout: 60000 });
    await idle(page);
    for (let i = 0; i < 3; i++) near(await num(page, `#res-acc [data-q="fK${i}"]`), await num(page, `#res-acc [data-q="tK${i}"]`), 0.01, `offline fit: K${i} vs its true value`);
    await notBlank(page, 'plot-acc-resid');
    await page.click('#tab-live');
    assert((await page.$$('#live-guide li.pose')).length === 10, 'the live tab works offline too');
  } finally {
    await context.close();
    await server.close().catch(() => {});
  }
});

test('every request of every page went to 127.0.0.1', async () => {
  const all = [...ctx.requests, ...ctx.allRequests];
  const foreign = all.filter((u) => !u.startsWith('data:') && !u.startsWith('blob:') && new URL(u).hostname !== '127.0.0.1');
  assert(all.length > 20, `requests were recorded (${all.length})`);
  assert(!foreign.length, `requests to other hosts: ${[...new Set(foreign)].join(', ')}`);
});

test('no console errors and no Content-Security-Policy violations', async () => {
  const unique = [...new Set(consoleErrors)];
  assert(!unique.length, `${consoleErrors.length} console errors:\n  ${unique.slice(0, 12).map((e) => e.slice(0, 300)).join('\n  ')}`);
});

// ------------------------------------------------------------------ runner

async function main() {
  if (!existsSync(join(root, 'web/pkg/imucal_wasm.js')) || !existsSync(join(root, 'web/pkg/imucal_wasm_bg.wasm'))) {
    shout([`web/pkg/ is missing under ${root}: the calibration module must be built first.`]);
    console.log(`0 passed, ${tests.length} failed`);
    process.exit(1);
  }
  if (!haveCourse) {
    shout([
      `COURSE DATA NOT FOUND in ${courseDir}`,
      'Using the page\'s simulated sample instead. The course\'s published numbers',
      '(K 0.9912/0.9974/0.9947, 0.9853/1.0202/1.0004) are NOT checked in this run.',
      'Put the recordings in ../shared/course-data or set COURSE_DATA=dir.',
    ]);
  }
  lab = await import(pathToFileURL(join(root, 'web/pkg/imucal_wasm.js')).href);
  lab.initSync({ module: readFileSync(join(root, 'web/pkg/imucal_wasm_bg.wasm')) });
  const server = await serve(root);
  const browser = await chromium.launch({ executablePath: process.env.CHROMIUM || '/usr/bin/chromium', headless: true, args: FLAGS });
  const context = await browser.newContext({ viewport: { width: 1280, height: 900 }, acceptDownloads: true, locale: 'en-US' });
  const page = watch(await context.newPage(), 'main');
  const requests = [];
  context.on('request', (r) => requests.push(r.url()));
  Object.assign(ctx, { browser: context, page, url: server.url, requests, allRequests: [] });

  let passed = 0;
  let failed = 0;
  // E2E_ONLY=regex runs only the matching tests (for working on one; the suite runs them all).
  const only = process.env.E2E_ONLY ? new RegExp(process.env.E2E_ONLY) : null;
  for (const { name, fn } of tests) {
    if (only && !only.test(name)) continue;
    const t0 = Date.now();
    currentTest = name;
    try {
      await fn();
      passed++;
      console.log(`ok    ${name} (${((Date.now() - t0) / 1000).toFixed(1)} s)`);
    } catch (e) {
      failed++;
      console.log(`FAIL  ${name}\n      ${String(e instanceof Check ? e.message : e.stack || e).replace(/\n/g, '\n      ')}`);
      await page.screenshot({ path: join(artifacts, `failure-${tests.indexOf(tests.find((x) => x.name === name)) + 1}.png`), fullPage: true }).catch(() => {});
    }
  }
  await browser.close();
  await server.close();
  if (!haveCourse) shout(['COURSE DATA NOT FOUND: the course numbers were NOT checked (simulated sample used).']);
  console.log(`${passed} passed, ${failed} failed`);
  process.exit(failed ? 1 : 0);
}

main().catch((e) => {
  console.error(e);
  console.log(`0 passed, ${tests.length} failed`);
  process.exit(1);
});
