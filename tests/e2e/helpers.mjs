// What every end-to-end test file shares: the static server (server.mjs), Debian's Chromium
// driven by playwright-core with the flags of TOOLCHAIN.md, a stand-in navigator.serial,
// near() on top of node:assert/strict, pixel checks, file drops, downloads, `calib` as the
// independent reference, and a screenshot into tests/artifacts/ when a test fails.
//
// Each *.test.mjs file opens its own browser and page in before() (openLab) and closes them
// in after(), so the files are independent of each other and of their order:
//
//   node --test --test-concurrency=1 tests/e2e/                  (the suite; make test-e2e)
//   node --test tests/e2e/acc.test.mjs                           (one file)
//   node --test --test-name-pattern='#4' tests/e2e/g.test.mjs    (one test)
//
// Environment: COURSE_DATA=dir (the course's recordings, default ../shared/course-data
// beside the repository), CHROMIUM=path, LAB_ROOT=dir (the folder served), CALIB=path.
// Without the recordings the tests say so loudly and use the page's simulated sample; under
// CI=true that is a failure.
//
// The page exposes what the tests wait on, never a fixed sleep: <html data-ready>,
// data-busy (a fit pending or running), data-drawing (figures queued), data-saving (a write
// to localStorage or IndexedDB pending); a result card's data-file and data-count; a
// canvas's data-draws (one more per draw).

import { chromium } from 'playwright-core';
import assert from 'node:assert/strict';
import { test } from 'node:test';
import { execFileSync, spawn, spawnSync } from 'node:child_process';
import { existsSync, mkdirSync, mkdtempSync, readdirSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { basename, dirname, join, resolve } from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';
import { serve } from './server.mjs';

export { assert, serve };

export const repo = resolve(dirname(fileURLToPath(import.meta.url)), '../..');
export const root = resolve(process.env.LAB_ROOT || repo);
export const courseDir = resolve(process.env.COURSE_DATA || join(repo, '../shared/course-data'));
export const artifacts = join(repo, 'tests/artifacts');
export const CI = process.env.CI === 'true';
export const COURSE_FILES = ['e_acc1_A.bin', 'accdata.mat', 'e3_m_A.bin'];
export const haveCourse = COURSE_FILES.every((f) => existsSync(join(courseDir, f)));
/** A test option: skipped (with the reason) when a course file is missing. */
export const needs = (...files) => {
  const missing = files.filter((f) => !existsSync(join(courseDir, f)));
  return { skip: missing.length ? `needs the course's ${missing.join(', ')}` : false };
};
export const coursePath = (f) => join(courseDir, f);
export const course = (f) => readFileSync(coursePath(f));
// `calib` (make cli): simulates the sessions a stand-in Pixhawk streams, and is the reference.
export const CALIB = process.env.CALIB || join(repo, 'target/release/calib');

export const ACC_CAL = { CAL_ACC0_XOFF: '-0.006', CAL_ACC0_YOFF: '-0.265', CAL_ACC0_ZOFF: '-0.136', CAL_ACC0_XSCALE: '0.992', CAL_ACC0_YSCALE: '0.999', CAL_ACC0_ZSCALE: '0.994' };
export const ACC_CAL_ARGS = ['--cal-off=-0.006,-0.265,-0.136', '--cal-scale', '0.992,0.999,0.994'];
export const MAG_CAL = { CAL_MAG0_XOFF: 0.064, CAL_MAG0_YOFF: 0.014, CAL_MAG0_ZOFF: -0.053, CAL_MAG0_XSCALE: 1, CAL_MAG0_YSCALE: 1, CAL_MAG0_ZSCALE: 1, CAL_MAG0_XODIAG: 0, CAL_MAG0_YODIAG: 0, CAL_MAG0_ZODIAG: 0 };
export const MAG_CAL_ARGS = ['--cal-off=0.064,0.014,-0.053', '--cal-scale', '1,1,1', '--cal-odiag', '0,0,0'];
export const FLAGS = ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run', '--disable-background-networking', '--disable-component-update', '--disable-sync'];
export const VIEWPORT = { width: 1280, height: 900 };
export const LIVE_SEED = 7;
export const AUTOPILOT_VIDS = [0x26ac, 0x3185, 0x3162, 0x2dae, 0x3163, 0x1209, 0x0483];

export function shout(lines) {
  const bar = '!'.repeat(78);
  console.log(`\n${bar}\n${lines.map((l) => `!!! ${l}`).join('\n')}\n${bar}\n`);
}

/** |actual − expected| ≤ tol, with a message naming the quantity. */
export function near(actual, expected, tol, what) {
  assert.ok(Number.isFinite(actual) && Math.abs(actual - expected) <= tol, `${what}: got ${actual}, expected ${expected} ± ${tol}`);
}

/**
 * The page's printed number equals `ref` printed with as many decimals (or, in exponent
 * form, as many significant digits) as the page shows: "to the printed digits".
 */
export function printed(text, ref, what) {
  const s = String(text).trim().replace('−', '-');
  const m = /^(-?\d+)(?:\.(\d+))?(?:e([+-]?\d+))?/i.exec(s);
  assert.ok(m, `${what}: the page shows "${text}", not a number`);
  assert.ok(Number.isFinite(ref), `${what}: no reference value (${ref})`);
  const decimals = (m[2] ?? '').length;
  const want = m[3] != null ? Number(ref).toExponential(decimals) : Number(ref).toFixed(decimals);
  const norm = (x) => x.replace(/^-(0(?:\.0*)?(?:e[+-]?\d+)?)$/i, '$1').replace(/e\+?/i, 'e');
  assert.equal(norm(m[0]), norm(want), `${what}: the page prints ${m[0]}, calib gives ${ref} (${want})`);
}

/** The English text of a Note. */
export function en(note) {
  assert.equal(typeof note?.en, 'string', `a Note has an English text: ${JSON.stringify(note)}`);
  return note.en;
}

/** The first sentence of a text (a full stop followed by a space or the end). */
export function firstSentence(s) {
  const m = /^.*?[.!?](?=\s|$)/s.exec(String(s).trim());
  return (m ? m[0] : String(s)).trim();
}

// ------------------------------------------------------------------ calib

/** Runs calib; returns {status, stdout, stderr}. */
export function calibRun(args, env = {}) {
  const r = spawnSync(CALIB, args, { encoding: 'utf8', env: { ...process.env, ...env }, maxBuffer: 256 << 20 });
  return { status: r.status, stdout: r.stdout ?? '', stderr: r.stderr ?? '' };
}

/** Runs `calib … --json` and parses its output (asserting that it succeeded). */
export function calibJson(args) {
  const r = calibRun([...args, '--json']);
  assert.equal(r.status, 0, `calib ${args.join(' ')} --json failed: ${r.stderr}`);
  return JSON.parse(r.stdout);
}

/** A temporary directory, removed at exit. */
export function tempDir() {
  const dir = mkdtempSync(join(tmpdir(), 'imucal-e2e-'));
  process.on('exit', () => rmSync(dir, { recursive: true, force: true }));
  return dir;
}

/** A simulated capture session as the bytes a serial port carries, its truth and its file. */
export function simulatedSession(sensor, seed = LIVE_SEED) {
  const dir = tempDir();
  const [out, truth] = [join(dir, `session-${sensor}.bin`), join(dir, `truth-${sensor}.json`)];
  execFileSync(CALIB, ['simulate', sensor, '--serial', '--seed', String(seed), '--out', out, '--truth', truth], { stdio: 'pipe' });
  return { stream: readFileSync(out), truth: JSON.parse(readFileSync(truth, 'utf8')), file: out, dir };
}

// ------------------------------------------------------------------ the calibration module in Node

let module = null;
/** The wasm module, loaded in Node (the live tests read the simulator's truth from it). */
export async function labModule() {
  if (!module) {
    module = await import(pathToFileURL(join(root, 'web/pkg/imucal_wasm.js')).href);
    module.initSync({ module: readFileSync(join(root, 'web/pkg/imucal_wasm_bg.wasm')) });
  }
  return module;
}

/**
 * A simulated truth's CAL values as {off, scale, odiag} and as PX4's names ({CAL_ACC0_XOFF: …}),
 * whichever of the two shapes the simulator gives.
 */
export function truthCal(truth, sensor) {
  const c = truth.cal ?? {};
  const prefix = sensor === 'mag' ? 'CAL_MAG0_' : 'CAL_ACC0_';
  const axis = (name, dflt) => ['X', 'Y', 'Z'].map((a) => Number(c[`${prefix}${a}${name}`] ?? dflt));
  const off = c.off ?? axis('OFF', 0);
  const scale = c.scale ?? axis('SCALE', 1);
  const odiag = c.odiag ?? axis('ODIAG', 0);
  const names = {};
  ['X', 'Y', 'Z'].forEach((a, i) => {
    names[`${prefix}${a}OFF`] = off[i];
    names[`${prefix}${a}SCALE`] = scale[i];
  });
  return { off, scale, odiag, names };
}

/** The simulator's true CAL_ACC0_* and K, b for a seed (the session replays the same simulation). */
export async function liveTruth(seed = LIVE_SEED) {
  const truth = (await labModule()).simulate('acc', seed).truth;
  return { cal: truthCal(truth, 'acc').names, scale: truth.scale, bias: truth.bias };
}

// ------------------------------------------------------------------ the browser

let current = null; // the lab of this file (one per test file)
let currentTest = '';
const fileTag = basename(process.argv[1] ?? 'e2e').replace(/\.test\.mjs$|\.mjs$/, '');

/**
 * Starts the static server and Chromium, opens a context and a page. With `visit` the page
 * is loaded and its first-visit sample fitted. Returns the lab:
 * {browser, context, page, url, server, requests, consoleErrors, newContext, watch, close}.
 */
export async function openLab({ visit = true, extra = {} } = {}) {
  mkdirSync(artifacts, { recursive: true });
  for (const f of readdirSync(artifacts)) if (f.startsWith(`failure-${fileTag}-`)) rmSync(join(artifacts, f));
  assert.ok(existsSync(join(root, 'web/pkg/imucal_wasm.js')) && existsSync(join(root, 'web/pkg/imucal_wasm_bg.wasm')), `web/pkg/ is missing under ${root}: build the calibration module first (make wasm)`);
  const server = await serve(root, extra);
  const browser = await chromium.launch({ executablePath: process.env.CHROMIUM || '/usr/bin/chromium', headless: true, args: FLAGS });
  const lab = { browser, server, url: server.url, requests: [], consoleErrors: [], contexts: [] };
  lab.watch = (page, label) => {
    page.on('console', (m) => {
      if (m.type() === 'error') lab.consoleErrors.push(`[${label}, ${currentTest}] ${m.text()}`);
    });
    page.on('pageerror', (e) => lab.consoleErrors.push(`[${label}, ${currentTest}] uncaught: ${e.message}`));
    return page;
  };
  /** A fresh browser context (its own storage); its requests are recorded in lab.requests. */
  lab.newContext = async (options = {}) => {
    const context = await browser.newContext({ viewport: VIEWPORT, acceptDownloads: true, locale: 'en-US', ...options });
    context.on('request', (r) => lab.requests.push(r.url()));
    lab.contexts.push(context);
    return context;
  };
  lab.context = await lab.newContext();
  lab.page = lab.watch(await lab.context.newPage(), fileTag);
  lab.close = async () => {
    await browser.close().catch(() => {});
    await server.close().catch(() => {});
  };
  current = lab;
  if (visit) await firstVisit(lab.page, lab.url);
  return lab;
}

/** Opens the lab and waits until the first-visit sample is fitted in tabs 1 and 3. */
export async function firstVisit(page, url) {
  await page.goto(url, { waitUntil: 'load' });
  await waitReady(page);
  await page.waitForFunction(() => document.getElementById('res-acc').dataset.file && document.getElementById('res-mag').dataset.file, null, { timeout: 60000 });
  await idle(page);
}

/**
 * A test of this file: on failure the page (or `lab.shot`, a page a test set) is saved to
 * tests/artifacts/failure-<file>-<test>.png.
 */
export function labTest(name, options, fn) {
  if (typeof options === 'function') [options, fn] = [{}, options];
  return test(name, { timeout: 300000, ...options }, async (t) => {
    currentTest = name;
    try {
      await fn(t);
    } catch (e) {
      const page = current?.shot && !current.shot.isClosed() ? current.shot : current?.page;
      const slug = name.replace(/[^a-z0-9#]+/gi, '-').replace(/^-|-$/g, '').slice(0, 60);
      await page?.screenshot({ path: join(artifacts, `failure-${fileTag}-${slug}.png`), fullPage: true }).catch(() => {});
      throw e;
    }
  });
}

/** The first test of a file that needs the course's recordings: loud without them, red under CI. */
export function courseDataTest() {
  test('the course recordings are present', (t) => {
    if (haveCourse) return;
    shout([
      `COURSE DATA NOT FOUND in ${courseDir}`,
      "Using the page's simulated sample instead. The course's published numbers",
      '(K 0.9912/0.9974/0.9947, 0.9853/1.0202/1.0004) are NOT checked in this run.',
      'Put the recordings in ../shared/course-data or set COURSE_DATA=dir.',
    ]);
    if (CI) assert.fail(`the course recordings (${COURSE_FILES.join(', ')}) are missing from ${courseDir} and CI=true`);
    t.skip('course data not found');
  });
}

/** The last tests of every file: no foreign request, no console error, no CSP violation. */
export function pageChecksTest() {
  test('every request of this file went to 127.0.0.1', () => {
    const all = current.requests;
    const foreign = all.filter((u) => !u.startsWith('data:') && !u.startsWith('blob:') && new URL(u).hostname !== '127.0.0.1');
    assert.ok(all.length > 10, `requests were recorded (${all.length})`);
    assert.ok(!foreign.length, `requests to other hosts: ${[...new Set(foreign)].join(', ')}`);
  });
  test('no console errors and no Content-Security-Policy violations', () => {
    const unique = [...new Set(current.consoleErrors)];
    assert.ok(!unique.length, `${current.consoleErrors.length} console errors:\n  ${unique.slice(0, 12).map((e) => e.slice(0, 300)).join('\n  ')}`);
  });
}

// ------------------------------------------------------------------ waiting on the page

export async function waitReady(page) {
  await page.waitForFunction(() => document.documentElement.dataset.ready === '1' || !document.getElementById('banner').hidden, null, { timeout: 60000 });
  const banner = await page.$eval('#banner', (b) => (b.hidden ? '' : b.textContent));
  assert.ok(!banner, `page banner: ${banner}`);
}

/** Opens the capture tab and waits until its script and module (fetched on first opening) are running. */
export async function openLive(page) {
  await page.click('#tab-live');
  await page.waitForFunction(() => document.getElementById('panel-live').dataset.ready === '1' || !document.getElementById('live-unavailable').hidden, null, { timeout: 30000 });
  const error = await page.$eval('#live-unavailable', (e) => (e.hidden ? '' : e.textContent));
  assert.ok(!error, `the capture tab did not load: ${error}`);
}

/** One animation frame and the task after it: what the page renders next is on screen. */
export function settle(page) {
  return page.evaluate(() => new Promise((r) => requestAnimationFrame(() => setTimeout(r, 0))));
}

const quiet = () => {
  const d = document.documentElement.dataset;
  return d.busy === '0' && d.drawing !== '1';
};

/**
 * Waits until no fit is pending or running and no figure is queued, and it stays so across
 * a frame (a fit's result starts the next fit in the chain, its figures are drawn later).
 */
export async function idle(page, timeout = 60000) {
  for (;;) {
    await page.waitForFunction(quiet, null, { timeout, polling: 20 });
    await settle(page);
    if (await page.evaluate(quiet)) return;
  }
}

/** Waits until nothing is left to write to localStorage or IndexedDB. */
export async function saved(page, timeout = 15000) {
  await page.waitForFunction(() => document.documentElement.dataset.saving !== '1', null, { timeout, polling: 20 });
}

/** How many results the card of `exp` has rendered so far. */
export const fitCount = (page, exp) => page.$eval(`#res-${exp}`, (e) => Number(e.dataset.count || 0));

/** Waits until tab `exp` shows a fit of `file` (newer than fit number `since`), then idle. */
export async function waitFit(page, exp, file, { since = -1, timeout = 60000 } = {}) {
  await page.waitForFunction(({ exp, file, since }) => {
    const card = document.getElementById(`res-${exp}`);
    return card.dataset.file === file && Number(card.dataset.count || 0) > since;
  }, { exp, file, since }, { timeout, polling: 20 });
  await idle(page, timeout);
}

/** Runs `action` and waits for the fit it starts in tab `exp` (of `file`, default the same file). */
export async function refit(page, exp, action, file = null, timeout = 60000) {
  const since = await fitCount(page, exp);
  const name = file ?? (await page.$eval(`#res-${exp}`, (e) => e.dataset.file));
  await action();
  await waitFit(page, exp, name, { since, timeout });
}

/** Clicks "Load a simulated sample" in tab `exp` and waits for its fit (a new sample-… file). */
export async function newSample(page, exp, timeout = 60000) {
  const since = await fitCount(page, exp);
  await page.click(`#sample-${exp}`);
  await page.waitForFunction(({ exp, since }) => {
    const card = document.getElementById(`res-${exp}`);
    return new RegExp(`^sample-${exp}-`).test(card.dataset.file) && Number(card.dataset.count || 0) > since;
  }, { exp, since }, { timeout, polling: 20 });
  await idle(page, timeout);
}

/** Waits until the canvas has been drawn more than `since` times. */
export const draws = (page, id) => page.$eval(`#${id}`, (c) => Number(c.dataset.draws || 0));
export async function redrawn(page, id, since, timeout = 10000) {
  await page.waitForFunction(({ id, since }) => Number(document.getElementById(id).dataset.draws || 0) > since, { id, since }, { timeout, polling: 20 });
}

/** Sets the viewport and waits until the page has laid out and redrawn its figures at that size. */
export async function resize(page, size, canvas = null) {
  const before = canvas ? await draws(page, canvas) : 0;
  await page.setViewportSize(size);
  await page.waitForFunction((w) => window.innerWidth === w, size.width, { timeout: 5000 });
  if (canvas) await redrawn(page, canvas, before);
  await settle(page);
}

// ------------------------------------------------------------------ reading the page

export const text = (page, sel) => page.$eval(sel, (e) => e.textContent.trim());
export const num = async (page, sel) => parseFloat((await text(page, sel)).replace('−', '-'));
export const visible = (page, sel) => page.$eval(sel, (e) => !e.hidden && e.offsetParent !== null && e.textContent.trim().length > 0);

export async function fill(page, values) {
  for (const [name, v] of Object.entries(values)) await page.fill(`[name="${name}"]`, String(v));
}

/** The value cells of a result table: K0..K2, b0..b2. */
export async function kb(page, scope) {
  const out = {};
  for (const k of ['K0', 'K1', 'K2', 'b0', 'b1', 'b2']) out[k] = await num(page, `${scope} [data-q="${k}"]`);
  return out;
}

/** Share of non-white pixels and the number of distinct colours of a canvas. */
export function pixels(page, id) {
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

/** The canvas shows a figure (ink, several colours) at CSS size × devicePixelRatio. */
export async function notBlank(page, id) {
  await page.waitForFunction((id) => document.getElementById(id).dataset.drawn === '1' && document.documentElement.dataset.drawing !== '1', id, { timeout: 15000, polling: 20 });
  const p = await pixels(page, id);
  assert.ok(p.w > 0 && p.h > 0, `${id}: canvas has no size`);
  assert.ok(p.ink > 0.005 && p.colours >= 3, `${id}: looks blank (ink ${(p.ink * 100).toFixed(2)} %, ${p.colours} colours)`);
  const dpr = await page.evaluate(() => devicePixelRatio);
  assert.ok(Math.abs(p.w - p.cssW * dpr) <= 2, `${id}: canvas is ${p.w} px wide, CSS ${p.cssW} × dpr ${dpr}`);
  return p;
}

/** How far the page scrolls sideways (0 when it fits the viewport). */
export const overflow = (page) => page.evaluate(() => document.documentElement.scrollWidth - document.documentElement.clientWidth);

// ------------------------------------------------------------------ files in and out

/** Drops a file on an element (dragenter, dragover, drop), as a student drags one from the desktop. */
export async function dropFile(page, selector, name, bytes) {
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

/** Chooses a file in a file input, as the file dialog would. */
export async function setFile(page, selector, name, buffer) {
  await page.setInputFiles(selector, { name, mimeType: 'application/octet-stream', buffer: Buffer.from(buffer) });
}

/** Clicks and saves the download into tests/artifacts/: {name, bytes, path}. */
export async function download(page, click) {
  const [dl] = await Promise.all([page.waitForEvent('download', { timeout: 15000 }), click()]);
  mkdirSync(artifacts, { recursive: true });
  const path = join(artifacts, dl.suggestedFilename());
  await dl.saveAs(path);
  return { name: dl.suggestedFilename(), bytes: readFileSync(path), path };
}

/** Writes bytes into tests/artifacts/ (for calib to read, and for a person to look at). */
export function artifact(name, bytes) {
  mkdirSync(artifacts, { recursive: true });
  const path = join(artifacts, name);
  writeFileSync(path, bytes);
  return path;
}

/** A screenshot into tests/artifacts/ (never into the tracked tree). */
export function screenshot(page, name, options = {}) {
  mkdirSync(artifacts, { recursive: true });
  return page.screenshot({ path: join(artifacts, name), fullPage: true, ...options });
}

/**
 * A MWLOGV01 log (the course logger's old layout): `rows` are records of float32 fields,
 * written little-endian after the 16-byte header.
 */
export function mwlog(rows, { clock = 946684800 } = {}) {
  const fields = rows[0].length;
  const rec = 4 * fields;
  const buf = Buffer.alloc(16 + rows.length * rec);
  buf.write('MWLOGV01', 0, 'latin1');
  buf.writeUInt32LE(clock, 8);
  buf[12] = fields;
  buf[13] = 2; // single
  buf.writeUInt16LE(rec, 14);
  rows.forEach((r, k) => r.forEach((v, i) => buf.writeFloatLE(v, 16 + k * rec + 4 * i)));
  return buf;
}

/**
 * Builds, inside the page, a MWLOGV01 log of n float32 3-vectors on a distorted sphere
 * (magnetometer-like, gauss) as window.__big: a File, so no 12 MB crosses the driver.
 */
export function makeBigLog(page, n) {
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
export function chooseBig(page, selector) {
  return page.evaluate((selector) => {
    const dt = new DataTransfer();
    dt.items.add(window.__big);
    const input = document.querySelector(selector);
    input.files = dt.files;
    input.dispatchEvent(new Event('change', { bubbles: true }));
  }, selector);
}

// ------------------------------------------------------------------ the stand-in Pixhawk

/**
 * Runs in the page before its scripts (context.addInitScript): replaces navigator.serial with
 * a stand-in whose requestPort() resolves a port that replays `b64` (raw MAVLink bytes) in
 * `chunk`-byte pieces every `delayMs`. What the page does is recorded in window.__serial:
 * the chooser's options, open()'s options, every write. Before clicking Connect a test may
 * set window.__serialPlan = {from, to, end: 'hold' | 'lost'}: replay bytes [from, to), then
 * keep the port open ('hold') or fail the stream as a pulled cable does ('lost').
 */
export function installFakeSerial({ b64, chunk, delayMs, vendor }) {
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

/** A context whose navigator.serial is a stand-in Pixhawk streaming `stream`. */
export async function pixhawkContext(lab, stream, { chunk = 4096, delayMs = 8, vendor = 0x26ac } = {}) {
  const context = await lab.newContext();
  await context.addInitScript(installFakeSerial, { b64: Buffer.from(stream).toString('base64'), chunk, delayMs, vendor });
  return context;
}

/** MAVLink v2 frames in a byte array: [{msgid, sysid, compid}]. */
export function mavlinkFrames(bytes) {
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

export const liveCount = (page) => page.$eval('#live-count', (e) => Number(e.dataset.n || 0));
export const waitLiveCount = (page, n, timeout = 60000) => page.waitForFunction((n) => Number(document.getElementById('live-count').dataset.n || 0) === n, n, { timeout, polling: 50 });

/** Checks the fit of tab 1 against the simulator's truth for LIVE_SEED. */
export async function checkLiveFit(page, name) {
  await waitFit(page, 'acc', name);
  assert.equal(await text(page, '#npoints-acc'), '10', 'the fit uses the 10 captured points');
  assert.equal(await text(page, '#res-acc [data-q="points"]'), '10', 'ten points fitted');
  const truth = await liveTruth(LIVE_SEED);
  const r = await kb(page, '#res-acc');
  for (let i = 0; i < 3; i++) {
    near(r[`K${i}`], truth.scale[i], 0.005, `live capture: K${i} vs the simulator's truth`);
    near(r[`b${i}`], truth.bias[i], 0.05, `live capture: b${i} vs the simulator's truth`);
  }
  // Beside the file or, since the page says where every CAL value came from, beside the fields.
  const said = `${await text(page, '#warn-acc-file')} ${await text(page, '#cal-from-acc').catch(() => '')}`;
  assert.match(said, /HIGHRES_IMU/, `tab 1 says the capture came from HIGHRES_IMU and what that means for CAL: "${said.trim()}"`);
}

/** Tab 1 with the course's e_acc1_A.bin and its CAL values at g = 9.8 (the basic experiment), fitted with `model` when given. */
export async function courseAccLog(page, { model = null } = {}) {
  await page.click('#tab-acc');
  const since = await fitCount(page, 'acc');
  await setFile(page, '#file-acc', 'e_acc1_A.bin', course('e_acc1_A.bin'));
  await fill(page, { ...ACC_CAL, g: '9.8' });
  if (model) await page.selectOption('[name="model"]', model);
  await waitFit(page, 'acc', 'e_acc1_A.bin', { since });
}

// ------------------------------------------------------------------ an interactive stand-in board

/**
 * In the page: a navigator.serial whose one port is wired to `calib simulate --board-serve`
 * run by the test (window.__boardRead / __boardWrite, exposed by boardContext): what the page
 * writes goes to the board's stdin, what the board writes comes back as the port's readable
 * stream. The board's stdout ending is a pulled cable (a NetworkError, as Chromium reports it).
 */
export function installBoardSerial({ vendor }) {
  const log = (window.__serial = { requests: [], opens: [], writes: [], closes: 0 });
  const serial = new EventTarget();
  class BoardPort extends EventTarget {
    getInfo() {
      return { usbVendorId: vendor, usbProductId: 0x0011 };
    }
    async open(options) {
      log.opens.push(options);
      if (this.readable) throw new DOMException('The port is already open.', 'InvalidStateError');
      this.readable = new ReadableStream({
        pull: async (c) => {
          for (;;) {
            if (this.cancelled) return;
            const b64 = await window.__boardRead();
            if (b64 === null) {
              this.lost = true;
              this.readable = null;
              c.error(new DOMException('The device has been lost.', 'NetworkError'));
              return;
            }
            if (b64) return c.enqueue(Uint8Array.from(atob(b64), (ch) => ch.charCodeAt(0)));
          }
        },
        cancel: () => {
          this.cancelled = true;
        },
      });
      this.writable = new WritableStream({
        write: async (bytes) => {
          if (this.lost) throw new DOMException('The device has been lost.', 'NetworkError');
          log.writes.push(Array.from(bytes));
          await window.__boardWrite(Array.from(bytes));
        },
      });
    }
    async close() {
      log.closes++;
      this.readable = null;
      this.writable = null;
    }
  }
  serial.requestPort = async (options) => {
    log.requests.push(JSON.parse(JSON.stringify(options ?? {})));
    return new BoardPort();
  };
  serial.getPorts = async () => [];
  Object.defineProperty(Navigator.prototype, 'serial', { configurable: true, get: () => serial });
}

/**
 * A context whose serial port is a simulated board answering interactively: `calib simulate
 * SENSOR --board-serve` (started when the page first reads the port; its clock runs `speed`
 * times the wall clock) with its extra `args` (--lose, --reorder, --pull-after-sets …).
 * Returns {context, board}: board.params() reads the board's parameters back ({NAME: value},
 * from its --params-out file), board.truth its simulation's truth, board.sets() the PARAM_SETs
 * it received, board.close() stops it.
 */
export async function boardContext(lab, { sensor = 'acc', seed = LIVE_SEED, speed = 5, args = [], vendor = 0x26ac } = {}) {
  const dir = tempDir();
  const paramsOut = join(dir, 'board.params');
  const truthFile = join(dir, 'truth.json');
  let child = null;
  const chunks = [];
  let ended = false;
  const waiting = [];
  const wake = () => waiting.splice(0).forEach((w) => w());
  const start = () => {
    if (child) return;
    child = spawn(CALIB, ['simulate', sensor, '--seed', String(seed), '--board-serve', '--speed', String(speed), '--params-out', paramsOut, '--truth', truthFile, ...args], { stdio: ['pipe', 'pipe', 'inherit'] });
    child.stdout.on('data', (c) => {
      chunks.push(c);
      wake();
    });
    child.stdout.on('end', () => {
      ended = true;
      wake();
    });
    child.stdin.on('error', () => {});
  };
  const context = await lab.newContext();
  await context.exposeFunction('__boardRead', async () => {
    start();
    if (!chunks.length && !ended) await new Promise((r) => {
      waiting.push(r);
      setTimeout(r, 200);
    });
    if (chunks.length) return Buffer.concat(chunks.splice(0)).toString('base64');
    return ended ? null : '';
  });
  await context.exposeFunction('__boardWrite', (bytes) => {
    start();
    if (!ended && child.stdin.writable) child.stdin.write(Buffer.from(bytes));
  });
  await context.addInitScript(installBoardSerial, { vendor });
  const board = {
    params() {
      const out = {};
      for (const line of readFileSync(paramsOut, 'utf8').split('\n')) {
        const f = line.split('\t');
        if (f.length === 5 && !line.startsWith('#')) out[f[2]] = Number(f[3]);
      }
      return out;
    },
    get truth() {
      return JSON.parse(readFileSync(truthFile, 'utf8'));
    },
    ended: () => ended,
    close() {
      if (child && !ended) child.kill();
    },
  };
  return { context, board };
}
