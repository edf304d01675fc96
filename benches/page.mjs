// The page in headless Chromium: how long a course file takes from being chosen to its
// numbers on screen, and how long the main thread is blocked while a 1e6-sample log is
// read, fitted and drawn. Drives the real page (index.html, web/, web/pkg) from the same
// static server as the end-to-end tests.
//
//   node benches/page.mjs [REPEATS] [BIG_REPEATS]      (defaults 7 and 3)
//
// env: COURSE_DATA=dir (default ../shared/course-data), CHROMIUM=path, BIG_N (1000000),
// ULOG=file.ulg and ULOG_N (a PX4 ULog dropped in tab 1 after the large log, measured the same
// way; `make bench` writes one of 1e6 sensor_accel samples with the fixtures' generator),
// LAB_ROOT=dir (the page to serve; default this checkout), TRACE=file (a Chrome trace of
// the large drops, for chrome://tracing or Perfetto; each drop is marked "bench-drop"),
// TRACE_CATEGORIES=a,b,… (the trace's categories; fewer weigh less on the timings).
// Prints one JSON object ({"kind": "page", …}) on stdout; progress goes to stderr.
//
// "Dropped" is the moment the file input's input/change event fires (page.setInputFiles,
// as a file chosen or dropped): the file's bytes are already in the browser, so moving
// them over the driver is not counted. "On screen" is the first frame painted after the
// result card shows the file's K values: a MutationObserver sees the card, then
// requestAnimationFrame and a message posted from it mark the end of that frame. The
// figures are drawn by the module (plotters, through web/figures.js) in tasks of their own
// after that frame; each canvas counts its draws in `data-draws`, and <html data-drawing>
// is "1" while figures wait. "Figures" is the end of the frame after every visible canvas
// of the tab (the raw series and the fit's figures) has been drawn again and none waits.
// How often each canvas was drawn per drop is reported too (more than once is waste). The
// drop → result times are medians over REPEATS drops of the same file.
//
// The 1e6-sample log (3 float32 fields, MWLOGV01, a distorted sphere as a magnetometer
// sees it) is built here in Node before anything is measured. From its drop until its
// result is painted every `longtask` entry (PerformanceObserver, buffered) is kept: the
// longest and their number are reported, each with the last worker message before it, so
// it is clear which step blocked (reading the File, the structured clone of a result,
// rendering, drawing).

import { chromium } from 'playwright-core';
import { existsSync, readFileSync, statSync } from 'node:fs';
import { basename, dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { serve } from '../tests/e2e/server.mjs';

const repo = resolve(dirname(fileURLToPath(import.meta.url)), '..');
const root = resolve(process.env.LAB_ROOT || repo); // the page served (index.html, web/)
const courseDir = resolve(process.env.COURSE_DATA || join(repo, '../shared/course-data'));
const REPEATS = Math.max(1, Number(process.argv[2] || 7));
const BIG_REPEATS = Math.max(1, Number(process.argv[3] || 3));
const BIG_N = Number(process.env.BIG_N || 1_000_000);
const FLAGS = ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run', '--disable-background-networking', '--disable-component-update', '--disable-sync'];
const ACC_CAL = { CAL_ACC0_XOFF: '-0.006', CAL_ACC0_YOFF: '-0.265', CAL_ACC0_ZOFF: '-0.136', CAL_ACC0_XSCALE: '0.992', CAL_ACC0_YSCALE: '0.999', CAL_ACC0_ZSCALE: '0.994', g: '9.8' };
const MAG_CAL = { CAL_MAG0_XOFF: 0.064, CAL_MAG0_YOFF: 0.014, CAL_MAG0_ZOFF: -0.053, CAL_MAG0_XSCALE: 1, CAL_MAG0_YSCALE: 1, CAL_MAG0_ZSCALE: 1, CAL_MAG0_XODIAG: 0, CAL_MAG0_YODIAG: 0, CAL_MAG0_ZODIAG: 0 };

const log = (...a) => console.error(...a);
const median = (v) => {
  const s = [...v].sort((a, b) => a - b);
  const n = s.length;
  return n % 2 ? s[(n - 1) / 2] : 0.5 * (s[n / 2 - 1] + s[n / 2]);
};
const r1 = (x) => Math.round(x * 10) / 10;

/** A MWLOGV01 log of n float32 3-vectors on a distorted sphere (gauss), as one Buffer. */
function bigLog(n) {
  const rec = 12;
  const buf = Buffer.alloc(16 + n * rec);
  buf.write('MWLOGV01', 0, 'latin1');
  buf.writeUInt32LE(946684800, 8);
  buf[12] = 3; // fields
  buf[13] = 2; // float32
  buf.writeUInt16LE(rec, 14);
  let s = 12345;
  const rnd = () => ((s = (s * 1103515245 + 12345) % 2147483648) / 2147483648) * 2 - 1;
  for (let k = 0, o = 16; k < n; k++, o += rec) {
    let x, y, z, m;
    do {
      x = rnd();
      y = rnd();
      z = rnd();
      m = Math.hypot(x, y, z);
    } while (m < 0.1 || m > 1);
    buf.writeFloatLE((0.47 * x) / m / 0.98 + 0.06, o);
    buf.writeFloatLE((0.47 * y) / m / 1.02 - 0.02, o + 4);
    buf.writeFloatLE((0.47 * z) / m + 0.04, o + 8);
  }
  return buf;
}

/** Runs in the page before its scripts: long tasks, the drop moment, the worker's messages. */
function instrument() {
  const m = (window.__bench = { longtasks: [], drop: null, worker: [] });
  try {
    new PerformanceObserver((list) => {
      for (const e of list.getEntries()) m.longtasks.push({ start: e.startTime, duration: e.duration });
    }).observe({ type: 'longtask', buffered: true });
    m.longtaskApi = true;
  } catch {
    m.longtaskApi = false;
  }
  const onPick = (e) => {
    if (e.target && e.target.type === 'file' && e.target.id !== 'bench-staging' && m.drop == null) {
      m.drop = performance.now();
      performance.mark('bench-drop');
    }
  };
  window.addEventListener('input', onPick, true);
  window.addEventListener('change', onPick, true);
  const Base = window.Worker;
  window.Worker = class extends Base {
    constructor(...args) {
      super(...args);
      this.addEventListener('message', (ev) => {
        const d = ev.data;
        if (d && d.type && d.type !== 'progress') m.worker.push({ t: performance.now(), dir: 'in', id: d.id, type: d.type });
      });
    }
    postMessage(msg, transfer) {
      m.worker.push({ t: performance.now(), dir: 'out', id: msg && msg.id, op: msg && msg.op });
      return super.postMessage(msg, transfer);
    }
  };
}

/** Arms the page to stamp the first painted frame that shows `exp`'s result for `name`. */
function arm(page, exp, name) {
  return page.evaluate(
    ({ exp, name }) => {
      const m = window.__bench;
      const card = document.getElementById(`res-${exp}`);
      const before = Number(card.dataset.count || 0);
      m.drop = null;
      m.result = null;
      m.worker = [];
      const shown = () => card.dataset.file === name && Number(card.dataset.count || 0) > before && card.querySelector('[data-q="K0"]')?.textContent.trim();
      const mo = new MutationObserver(() => {
        if (!shown()) return;
        mo.disconnect();
        const dom = performance.now();
        requestAnimationFrame(() => {
          const ch = new MessageChannel();
          ch.port1.onmessage = () => {
            m.result = { dom, painted: performance.now(), K0: card.querySelector('[data-q="K0"]').textContent.trim() };
          };
          ch.port2.postMessage(0);
        });
      });
      mo.observe(card, { attributes: true, childList: true, subtree: true });
      // The figures (drawn by the module, web/figures.js) come in tasks of their own after
      // the numbers, one per task. Every visible canvas of the tab counts: the raw series
      // (redrawn for the new file after inspect) and the fit's figures. Each canvas counts
      // its draws in data-draws, and <html data-drawing="1"> while figures wait in the
      // queue: "figures on screen" is the end of the frame after every canvas has been drawn
      // again for this drop, with the result shown and nothing left in the queue.
      const html = document.documentElement;
      const figures = [...document.querySelectorAll(`#panel-${exp} canvas`)].filter((c) => c.offsetParent !== null);
      const draws = (c) => Number(c.dataset.draws || 0);
      const before0 = new Map(figures.map((c) => [c, draws(c)]));
      m.figures = null;
      m.figureDraws = null;
      const figuresDone = () => html.dataset.drawing !== '1' && figures.every((c) => draws(c) > before0.get(c));
      const fo = new MutationObserver(() => {
        if (m.figures || !shown() || !figuresDone()) return;
        fo.disconnect();
        const at = performance.now();
        requestAnimationFrame(() => {
          const ch = new MessageChannel();
          ch.port1.onmessage = () => {
            m.figures = { drawn: at, painted: performance.now(), count: figures.length };
          };
          ch.port2.postMessage(0);
        });
      });
      // The draws of each canvas since the drop, read again once the page is idle: more
      // than one means a figure was drawn twice for one drop.
      m.countDraws = () => Object.fromEntries(figures.map((c) => [c.id, draws(c) - before0.get(c)]));
      // The longest gap between two animation frames in the same window: what a person
      // sees as a stall, whichever thread or step causes it.
      m.frameGap = 0;
      let last = performance.now();
      const frame = (now) => {
        m.frameGap = Math.max(m.frameGap, now - last);
        last = now;
        if (!m.figures) requestAnimationFrame(frame);
      };
      requestAnimationFrame(frame);
      for (const c of figures) fo.observe(c, { attributes: true, attributeFilter: ['data-draws'] });
      fo.observe(html, { attributes: true, attributeFilter: ['data-drawing'] });
      fo.observe(card, { attributes: true, childList: true, subtree: true });
    },
    { exp, name },
  );
}

async function idle(page) {
  for (let i = 0; i < 2; i++) {
    await page.waitForFunction(() => document.documentElement.dataset.busy === '0' && document.documentElement.dataset.drawing !== '1', null, { timeout: 180000, polling: 50 });
    await page.waitForTimeout(150);
  }
}

/** The phases of one drop from the worker messages: read, inspect, fit, render. */
function phases(b) {
  const ops = new Map();
  let fileAt = null;
  for (const e of b.worker) if (e.dir === 'out') {
    if (e.op === 'file' && fileAt == null) fileAt = e.t;
    if (e.id != null) ops.set(e.id, { op: e.op, out: e.t });
  }
  for (const e of b.worker) if (e.dir === 'in' && ops.has(e.id)) ops.get(e.id).in = e.t;
  const last = (op) => [...ops.values()].filter((o) => o.op === op && o.in != null).pop();
  const ins = last('inspect');
  const fit = last('fitAcc') || last('fitMag');
  const out = { total_ms: b.result.painted - b.drop, dom_ms: b.result.dom - b.drop, figures_ms: b.figures.painted - b.drop, last_draw_ms: b.figures.drawn - b.drop };
  if (fileAt != null) out.read_ms = fileAt - b.drop;
  if (ins) out.inspect_ms = ins.in - ins.out;
  if (fit) {
    out.fit_ms = fit.in - fit.out;
    out.render_ms = b.result.painted - fit.in;
  }
  if (ins && fit) out.between_ms = fit.out - ins.in;
  return out;
}

/**
 * Hands the file to the page: the driver first puts it into a spare file input of its own
 * (for 12 MB that takes the page a second of decoding, which is the driver's cost, not the
 * page's), then, in a task of its own, the File is moved into the page's input and its
 * input and change events fire, as when a student chooses the file: that is the drop.
 */
async function dropAndWait(page, exp, name, buffer, timeout = 60000) {
  await page.evaluate(() => {
    if (document.getElementById('bench-staging')) return;
    const input = Object.assign(document.createElement('input'), { type: 'file', id: 'bench-staging', hidden: true });
    input.addEventListener('input', (e) => e.stopPropagation(), true);
    input.addEventListener('change', (e) => e.stopPropagation(), true);
    document.body.append(input);
  });
  // A file over Playwright's 50 MB buffer limit is given by its path (its name is then the
  // path's last part).
  await page.setInputFiles('#bench-staging', typeof buffer === 'string' ? buffer : { name, mimeType: 'application/octet-stream', buffer });
  await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => setTimeout(r, 50))));
  await arm(page, exp, name);
  await page.evaluate((exp) => {
    const staged = document.getElementById('bench-staging');
    const input = document.getElementById(`file-${exp}`);
    input.files = staged.files;
    input.dispatchEvent(new Event('input', { bubbles: true }));
    input.dispatchEvent(new Event('change', { bubbles: true }));
  }, exp);
  await page.waitForFunction(() => window.__bench.result && window.__bench.figures, null, { timeout, polling: 20 });
  const b = await page.evaluate(() => {
    const { countDraws, ...rest } = window.__bench;
    return rest;
  });
  return { b, phase: phases(b) };
}

/** Waits until the page is idle, then how often each figure was drawn since the drop. */
async function settle(page) {
  await idle(page);
  return page.evaluate(() => window.__bench.countDraws());
}

async function course(page, exp, file) {
  const path = join(courseDir, file);
  if (!existsSync(path)) return { file, missing: true };
  const bytes = readFileSync(path);
  await page.click(`#tab-${exp}`);
  for (const [k, v] of Object.entries(exp === 'mag' ? MAG_CAL : ACC_CAL)) await page.fill(`[name="${k}"]`, String(v));
  await idle(page);
  // One drop first, unmeasured: it loads the same file once so every measured drop is alike.
  await dropAndWait(page, exp, file, bytes);
  await idle(page);
  const runs = [];
  for (let i = 0; i < REPEATS; i++) {
    const { phase, b } = await dropAndWait(page, exp, file, bytes);
    runs.push({ ...phase, K0: b.result.K0, draws: await settle(page) });
  }
  const keys = Object.keys(runs[0]).filter((k) => k.endsWith('_ms'));
  const med = Object.fromEntries(keys.map((k) => [k, r1(median(runs.map((r) => r[k])))]));
  // The most draws of each figure in one drop (1 when no figure is drawn twice).
  const draws = {};
  for (const r of runs) for (const [id, n] of Object.entries(r.draws)) draws[id] = Math.max(draws[id] ?? 0, n);
  log(`  ${file}: drop → numbers ${med.total_ms} ms, figures ${med.figures_ms} ms (median of ${REPEATS}; numbers ${runs.map((r) => r1(r.total_ms)).join(', ')}; figures ${runs.map((r) => r1(r.figures_ms)).join(', ')}); draws per drop ${JSON.stringify(draws)}`);
  return {
    file,
    bytes: bytes.length,
    repeats: REPEATS,
    median: med,
    runs_ms: runs.map((r) => r1(r.total_ms)),
    figures_runs_ms: runs.map((r) => r1(r.figures_ms)),
    draws_per_drop: draws,
    K0: runs[0].K0,
  };
}

const TRACE_CATEGORIES = process.env.TRACE_CATEGORIES?.split(',') ?? ['devtools.timeline', 'disabled-by-default-devtools.timeline', 'v8', 'v8.execute', 'v8.gc', 'disabled-by-default-v8.gc', 'blink', 'blink.user_timing', 'IndexedDB', 'toplevel'];

async function big(page, buffer, { exp = 'mag', ext = 'bin', samples = BIG_N } = {}) {
  await page.click(`#tab-${exp}`);
  if (exp === 'mag') for (const [k, v] of Object.entries(MAG_CAL)) await page.fill(`[name="${k}"]`, String(v));
  await idle(page);
  if (process.env.TRACE) await page.context().browser().startTracing(page, { path: process.env.TRACE, categories: TRACE_CATEGORIES });
  const runs = [];
  for (let i = 0; i < BIG_REPEATS; i++) {
    const name = typeof buffer === 'string' ? basename(buffer) : `big-${i}.${ext}`;
    const { b, phase } = await dropAndWait(page, exp, name, buffer, 300000);
    const tasks = b.longtasks.filter((t) => t.start + t.duration >= b.drop && t.start <= b.figures.painted);
    // What the main thread had last heard from or sent to the worker before each long task.
    const before = (t) => {
      const e = b.worker.filter((w) => w.t <= t.start + t.duration).pop();
      if (!e) return 'the drop (reading the file)';
      const op = e.dir === 'out' ? `sent ${e.op}` : `${b.worker.find((w) => w.dir === 'out' && w.id === e.id)?.op ?? '?'} ${e.type}`;
      return op;
    };
    const longest = tasks.reduce((a, t) => (t.duration > (a?.duration ?? -1) ? t : a), null);
    const run = {
      ...Object.fromEntries(Object.entries(phase).map(([k, v]) => [k, r1(v)])),
      longtasks: tasks.length,
      longest_ms: longest ? r1(longest.duration) : 0,
      over_50ms: tasks.filter((t) => t.duration > 50).length,
      frame_gap_ms: r1(b.frameGap),
      tasks: tasks.map((t) => ({ at_ms: r1(t.start - b.drop), ms: r1(t.duration), after: before(t) })),
    };
    log(`  ${samples.toLocaleString('en-US')} samples, run ${i + 1}: drop → numbers ${(phase.total_ms / 1000).toFixed(2)} s, figures ${(phase.figures_ms / 1000).toFixed(2)} s, ${tasks.length} long tasks, longest ${run.longest_ms} ms, longest frame gap ${run.frame_gap_ms} ms`);
    for (const t of run.tasks) log(`      ${t.ms} ms at +${t.at_ms} ms (after: ${t.after})`);
    run.draws = await settle(page);
    runs.push(run);
  }
  if (process.env.TRACE) await page.context().browser().stopTracing();
  return {
    samples,
    bytes: typeof buffer === 'string' ? statSync(buffer).size : buffer.length,
    repeats: BIG_REPEATS,
    longest_ms: r1(median(runs.map((r) => r.longest_ms))),
    longest_max_ms: Math.max(...runs.map((r) => r.longest_ms)),
    longtasks: median(runs.map((r) => r.longtasks)),
    frame_gap_ms: r1(median(runs.map((r) => r.frame_gap_ms))),
    total_s: Math.round(median(runs.map((r) => r.total_ms)) / 10) / 100,
    figures_s: Math.round(median(runs.map((r) => r.figures_ms)) / 10) / 100,
    runs,
  };
}

async function main() {
  if (!existsSync(join(root, 'web/pkg/imucal_wasm_bg.wasm'))) throw new Error('web/pkg is missing: build the module first (make wasm)');
  log(`building the ${BIG_N.toLocaleString('en-US')}-sample log`);
  const bigBytes = bigLog(BIG_N);
  const server = await serve(root);
  const browser = await chromium.launch({ executablePath: process.env.CHROMIUM || '/usr/bin/chromium', headless: true, args: FLAGS });
  try {
    const context = await browser.newContext({ viewport: { width: 1280, height: 900 }, locale: 'en-US' });
    await context.addInitScript(instrument);
    const page = await context.newPage();
    const errors = [];
    page.on('pageerror', (e) => errors.push(e.message));
    await page.goto(server.url, { waitUntil: 'load' });
    await page.waitForFunction(() => document.documentElement.dataset.ready === '1', null, { timeout: 60000 });
    await idle(page);
    const longtaskApi = await page.evaluate(() => window.__bench.longtaskApi);
    const version = browser.version();
    log(`Chromium ${version}; course files`);
    const files = [await course(page, 'acc', 'e_acc1_A.bin'), await course(page, 'mag', 'e3_m_A.bin')];
    log('the large log');
    const large = await big(page, bigBytes);
    // A PX4 ULog (ULOG=path, ULOG_N its sensor_accel samples), dropped in tab 1.
    let ulog = null;
    if (process.env.ULOG) {
      log(`the ULog ${process.env.ULOG}`);
      ulog = await big(page, resolve(process.env.ULOG), { exp: 'acc', ext: 'ulg', samples: Number(process.env.ULOG_N || 0) });
    }
    if (errors.length) throw new Error(`page errors: ${errors.join('; ')}`);
    console.log(JSON.stringify({ kind: 'page', measured: true, chromium: version, longtask_api: longtaskApi, course: files, big: large, ulog }));
  } finally {
    await browser.close();
    await server.close();
  }
}

main().catch((e) => {
  console.error(e);
  process.exit(1);
});
