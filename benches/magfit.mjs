// The compass in flight, side by side with ArduPilot's MAGFit: the same DataFlash log
// (benches/gen_flight_dataflash.py) chosen in the lab's tab 6 and in MAGFit's page, in the
// same headless Chromium, from the file's input event to the fitted parameters on screen.
//
//   node benches/magfit.mjs LOG.bin [REPEATS] [LOG2.bin …]     (REPEATS default 5)
//
// env: WEBTOOLS (ArduPilot/WebTools: a checkout or a bare git dir; default
// /work/.mirror/ArduPilot+WebTools/repo), JSDFP (Williangalvani/JsDataflashParser, the same;
// default /work/.mirror/Williangalvani+JsDataflashParser/repo), MAGFIT_DIR (where MAGFit's tree
// is assembled, default target/bench/magfit, outside git), CHROMIUM, LAB_ROOT (the lab's page,
// default this checkout), ONLY=lab|magfit. Prints one JSON object per log ({"kind": "magfit",
// …}) on stdout; progress on stderr.
//
// MAGFit's tree: WebTools with the parser at modules/JsDataflashParser and four npm packages
// at the paths its index.html names (plotly.js-dist-min 2.31, ml-matrix 6.11, @popperjs/core
// 2, tippy.js 6), installed with `npm install --prefix MAGFIT_DIR/npm`, not into the repo's
// package.json. Built once; delete MAGFIT_DIR to build it again.
//
// What is timed, in each page, from the file input's change event (setInputFiles: the bytes
// are already in the browser):
//   lab     the result card #res-flight counts one more result for the file and shows the
//           proposed fit's PX4 (CAL_MAG0_XOFF) and ArduPilot (COMPASS_OFS_X) parameters:
//           "params" is the end of the frame that shows them; "figures" the end of the frame
//           after every figure of the tab has been drawn and none waits. Every `longtask`
//           entry (PerformanceObserver) from the change event to the figures is kept.
//   MAGFit  its FileReader, then load(): parse, undo the calibration, every fit of every
//           compass (calculate()), the plots; its loading overlay hides when load() returns
//           ("fits"). Then, in the same task, the checkbox of the fit that matches the log
//           ("Offsets and iron" with "Battery 1 current") is clicked, as a person chooses the
//           fit whose parameters to save: its values land in the COMPASS_* inputs, and
//           "params" is the end of the frame that shows them.
// The two pages alternate, each run in a fresh page of its own browser context (no state
// left from the run before); each page is loaded and idle before its file is set, and the
// file is set twice: "first" on the fresh page, then "again" on the same page. The bytes
// reach the page through a hidden input of the harness beforehand, so Playwright's transfer
// is not timed. Medians over REPEATS runs, after one untimed run of each page.

import { chromium } from 'playwright-core';
import { execFileSync } from 'node:child_process';
import { copyFileSync, cpSync, existsSync, mkdirSync, readFileSync, rmSync, statSync } from 'node:fs';
import { basename, dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { serve } from '../tests/e2e/server.mjs';

const repo = resolve(dirname(fileURLToPath(import.meta.url)), '..');
const labRoot = resolve(process.env.LAB_ROOT || repo);
const WEBTOOLS = process.env.WEBTOOLS || '/work/.mirror/ArduPilot+WebTools/repo';
const JSDFP = process.env.JSDFP || '/work/.mirror/Williangalvani+JsDataflashParser/repo';
const MAGFIT_DIR = resolve(process.env.MAGFIT_DIR || join(repo, 'target/bench/magfit'));
const FLAGS = ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run', '--disable-background-networking', '--disable-component-update', '--disable-sync'];
const NPM = { 'plotly.js-dist-min': '2.31', 'ml-matrix': '6.11', '@popperjs/core': '2', 'tippy.js': '6' };
// npm file → where MAGFit's index.html looks for it
const PLACES = [
  ['plotly.js-dist-min/plotly.min.js', 'modules/plotly.js/dist/plotly.min.js'],
  ['ml-matrix/matrix.umd.js', 'modules/build/matrix/matrix.umd.js'],
  ['@popperjs/core/dist/umd/popper.min.js', 'modules/build/floating-ui/dist/umd/popper.min.js'],
  ['tippy.js/dist/tippy-bundle.umd.min.js', 'modules/build/tippyjs/dist/tippy-bundle.umd.min.js'],
];

const args = process.argv.slice(2);
const logs = args.filter((a) => !/^\d+$/.test(a));
const REPEATS = Math.max(1, Number(args.find((a) => /^\d+$/.test(a)) || 5));
const ONLY = process.env.ONLY || '';
if (!logs.length) {
  console.error('usage: node benches/magfit.mjs LOG.bin [REPEATS] [LOG2.bin …]');
  process.exit(2);
}

const say = (...a) => console.error(...a);
const median = (v) => {
  const s = [...v].sort((a, b) => a - b);
  const n = s.length;
  return n ? (n % 2 ? s[(n - 1) / 2] : 0.5 * (s[n / 2 - 1] + s[n / 2])) : null;
};
const r1 = (x) => (x == null ? null : Math.round(x * 10) / 10);

/** A tree from a checkout (copied) or a bare git dir (git archive HEAD). */
function unpack(src, dest) {
  mkdirSync(dest, { recursive: true });
  if (existsSync(join(src, 'HEAD')) && existsSync(join(src, 'objects'))) {
    execFileSync('sh', ['-c', `git --git-dir="${src}" archive HEAD | tar -x -C "${dest}"`], { stdio: 'inherit' });
  } else {
    cpSync(src, dest, { recursive: true, filter: (p) => !p.includes('/.git') });
  }
  return execFileSync('sh', ['-c', `git --git-dir="${existsSync(join(src, '.git')) ? join(src, '.git') : src}" rev-parse HEAD 2>/dev/null || echo unknown`]).toString().trim();
}

/** MAGFit's tree, assembled once: {root, webtools, parser, npm: {name: version}}. */
function magfitTree() {
  const stamp = join(MAGFIT_DIR, 'tree.json');
  if (existsSync(stamp)) return JSON.parse(readFileSync(stamp, 'utf8'));
  say(`assembling MAGFit in ${MAGFIT_DIR}`);
  rmSync(MAGFIT_DIR, { recursive: true, force: true });
  const root = join(MAGFIT_DIR, 'WebTools');
  const webtools = unpack(WEBTOOLS, root);
  rmSync(join(root, 'modules/JsDataflashParser'), { recursive: true, force: true });
  const parser = unpack(JSDFP, join(root, 'modules/JsDataflashParser'));
  const npmDir = join(MAGFIT_DIR, 'npm');
  mkdirSync(npmDir, { recursive: true });
  execFileSync('npm', ['install', '--prefix', npmDir, '--no-save', '--no-package-lock', '--no-audit', '--no-fund', ...Object.entries(NPM).map(([n, v]) => `${n}@${v}`)], { stdio: ['ignore', 'ignore', 'inherit'] });
  for (const [from, to] of PLACES) {
    mkdirSync(dirname(join(root, to)), { recursive: true });
    copyFileSync(join(npmDir, 'node_modules', from), join(root, to));
  }
  const npm = Object.fromEntries(Object.keys(NPM).map((n) => [n, JSON.parse(readFileSync(join(npmDir, 'node_modules', n, 'package.json'), 'utf8')).version]));
  const tree = { root, webtools, parser, npm };
  execFileSync('sh', ['-c', `cat > "${stamp}"`], { input: JSON.stringify(tree) });
  return tree;
}

/** Runs in every page before its scripts: long tasks and the moment a file is chosen. */
function instrument() {
  const m = (window.__bench = { longtasks: [], pick: null });
  try {
    new PerformanceObserver((list) => {
      for (const e of list.getEntries()) m.longtasks.push({ start: e.startTime, duration: e.duration });
    }).observe({ type: 'longtask', buffered: true });
    m.longtaskApi = true;
  } catch {
    m.longtaskApi = false;
  }
  window.addEventListener('change', (e) => {
    if (e.target && e.target.type === 'file' && e.target.id !== 'bench-staging' && m.pick == null) m.pick = performance.now();
  }, true);
  // The lab's worker messages (ops out, results in), to split the time into its steps.
  m.worker = [];
  const Base = window.Worker;
  window.Worker = class extends Base {
    constructor(...a) {
      super(...a);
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
  // The end of the frame that paints what is in the DOM now: rAF, then a task after it.
  m.painted = (f) => requestAnimationFrame(() => {
    const ch = new MessageChannel();
    ch.port1.onmessage = () => f(performance.now());
    ch.port2.postMessage(0);
  });
}

/** Arms the lab's tab 6: stamps the parameters' frame and the figures' frame. */
function armLab(name) {
  const m = window.__bench;
  const card = document.getElementById('res-flight');
  const before = Number(card.dataset.count || 0);
  const html = document.documentElement;
  const q = (k) => card.querySelector(`[data-q="${k}"]`)?.textContent.trim();
  const shown = () => card.dataset.file === name && Number(card.dataset.count || 0) > before && q('CAL_MAG0_XOFF') && q('COMPASS_OFS_X');
  m.params = null;
  m.figures = null;
  const mo = new MutationObserver(() => {
    if (m.params || !shown()) return;
    mo.disconnect();
    const dom = performance.now();
    const values = Object.fromEntries(['COMPASS_OFS_X', 'COMPASS_OFS_Y', 'COMPASS_OFS_Z', 'COMPASS_DIA_X', 'COMPASS_DIA_Y', 'COMPASS_DIA_Z', 'COMPASS_ODI_X', 'COMPASS_ODI_Y', 'COMPASS_ODI_Z', 'COMPASS_SCALE', 'COMPASS_MOT_X', 'COMPASS_MOT_Y', 'COMPASS_MOT_Z', 'CAL_MAG0_XOFF'].map((k) => [k, q(k)]));
    m.painted((t) => (m.params = { dom, painted: t, values }));
  });
  mo.observe(card, { attributes: true, childList: true, subtree: true });
  const figures = [...document.querySelectorAll('#panel-flight canvas')];
  const draws = (c) => Number(c.dataset.draws || 0);
  const before0 = new Map(figures.map((c) => [c, draws(c)]));
  const done = () => m.params && html.dataset.drawing !== '1' && figures.filter((c) => c.offsetParent !== null).every((c) => draws(c) > before0.get(c));
  const check = () => {
    if (m.figures || !done()) return;
    fo.disconnect();
    clearInterval(poll);
    const at = performance.now();
    m.painted((t) => (m.figures = { drawn: at, painted: t, count: figures.filter((c) => c.offsetParent !== null).length }));
  };
  const fo = new MutationObserver(check);
  for (const c of figures) fo.observe(c, { attributes: true, attributeFilter: ['data-draws'] });
  fo.observe(html, { attributes: true, attributeFilter: ['data-drawing'] });
  fo.observe(card, { attributes: true, childList: true, subtree: true });
  const poll = setInterval(check, 20); // the params frame ends after the last mutation
}

/** Arms MAGFit: when load() returns (the overlay hides), chooses the fit and stamps its parameters. */
function armMagfit() {
  const m = window.__bench;
  const overlay = document.getElementById('loading');
  m.fits = null;
  m.params = null;
  m.error = null;
  window.alert = (msg) => (m.error = String(msg));
  window.confirm = () => true;
  const mo = new MutationObserver(() => {
    if (m.fits || m.pick == null || overlay.style.visibility !== 'hidden') return;
    mo.disconnect();
    m.fits = performance.now();
    const box = document.getElementById('MAG0Offsets and ironBattery 1 current');
    if (!box || box.disabled) {
      m.error = `no valid "Offsets and iron" fit with battery current (${box ? 'disabled' : 'missing'})`;
      return;
    }
    box.click(); // update_hidden: the plots redrawn, the COMPASS_* inputs set from this fit
    const dom = performance.now();
    const names = ['COMPASS_OFS_X', 'COMPASS_OFS_Y', 'COMPASS_OFS_Z', 'COMPASS_DIA_X', 'COMPASS_DIA_Y', 'COMPASS_DIA_Z', 'COMPASS_ODI_X', 'COMPASS_ODI_Y', 'COMPASS_ODI_Z', 'COMPASS_SCALE', 'COMPASS_MOT_X', 'COMPASS_MOT_Y', 'COMPASS_MOT_Z'];
    const values = Object.fromEntries(names.map((n) => [n, document.getElementById(n)?.value]));
    const info = document.getElementById('MAG_1_PARAM_INFO')?.textContent;
    m.painted((t) => (m.params = { dom, painted: t, values, info }));
  });
  mo.observe(overlay, { attributes: true, attributeFilter: ['style'] });
}

/** One file chosen on a page already loaded and armed: what it took, from the change event. */
async function drop(page, kind, file, input, errors) {
  await page.waitForTimeout(300); // the page idle before the file is chosen
  await page.evaluate((input) => {
    window.__bench.longtasks = [];
    window.__bench.pick = null;
    // A FileList of its own each time: the lab empties its input after reading it.
    const el = document.querySelector(input);
    window.__benchFile ??= document.getElementById('bench-staging').files[0];
    const dt = new DataTransfer();
    dt.items.add(window.__benchFile);
    el.files = dt.files;
    el.dispatchEvent(new Event('input', { bubbles: true }));
    el.dispatchEvent(new Event('change', { bubbles: true }));
  }, input);
  const end = kind === 'lab' ? 'figures' : 'params';
  await page.waitForFunction((end) => window.__bench[end] || window.__bench.error, end, { timeout: 300000, polling: 50 });
  const b = await page.evaluate(() => JSON.parse(JSON.stringify(window.__bench)));
  if (b.error) throw new Error(`${kind}: ${b.error}`);
  const t0 = b.pick;
  const last = kind === 'lab' ? b.figures.painted : b.params.painted;
  const inWindow = b.longtasks.filter((e) => e.start + e.duration >= t0 && e.start <= last);
  const tasks = inWindow.map((e) => r1(e.duration));
  const out = {
    params_ms: r1(b.params.painted - t0),
    longtasks: tasks.length,
    longest_task_ms: tasks.length ? Math.max(...tasks) : 0,
    longtask_api: b.longtaskApi,
    tasks: inWindow.map((e) => [r1(e.start - t0), r1(e.duration)]),
    values: b.params.values,
  };
  if (kind === 'lab') {
    // Each worker call after the pick: its op, when it was sent and answered (ms from the pick).
    const sent = new Map();
    const calls = [];
    for (const w of b.worker.filter((w) => w.t >= t0)) {
      if (w.dir === 'out' && w.id != null) sent.set(w.id, w);
      else if (w.dir === 'in' && sent.has(w.id)) calls.push([sent.get(w.id).op, r1(sent.get(w.id).t - t0), r1(w.t - t0)]);
    }
    Object.assign(out, { figures_ms: r1(b.figures.painted - t0), figures: b.figures.count, worker_calls: calls });
  } else Object.assign(out, { fits_ms: r1(b.fits - t0), info: b.params.info });
  if (errors.length) out.page_errors = errors.slice(0, 5);
  return out;
}

/**
 * A fresh page of its own context: loaded and idle, then the file chosen twice: "first" on
 * the freshly opened page (the lab's worker then also fetches and compiles its flight-log
 * module), "again" the same file chosen once more on the same page.
 */
async function run(browser, kind, url, file, bytes) {
  const context = await browser.newContext({ viewport: { width: 1280, height: 900 }, locale: 'en-US' });
  await context.addInitScript(instrument);
  const page = await context.newPage();
  const errors = [];
  page.on('pageerror', (e) => errors.push(e.message));
  try {
    await page.goto(url, { waitUntil: 'load' });
    const lab = kind === 'lab';
    const input = lab ? '#file-flight' : '#fileItem';
    const quiet = () => page.waitForFunction(() => document.documentElement.dataset.busy === '0' && document.documentElement.dataset.drawing !== '1', null, { timeout: 60000 });
    if (lab) {
      await page.waitForFunction(() => document.documentElement.dataset.ready === '1', null, { timeout: 60000 });
      await page.click('#tab-flight');
      await page.waitForFunction(() => document.getElementById('panel-flight')?.dataset.ready === '1', null, { timeout: 60000 });
      await quiet();
    } else {
      await page.waitForFunction(() => document.getElementById('loading') && typeof Plotly !== 'undefined' && typeof mlMatrix !== 'undefined', null, { timeout: 60000 });
    }
    // The bytes go to a hidden input of the harness first (Playwright decodes them on the
    // page's main thread, a task of about a second for 2 MB that no person's drop has), then
    // the page's own input gets the File and its change event, as page.mjs does.
    await page.evaluate(() => {
      const staged = Object.assign(document.createElement('input'), { type: 'file', id: 'bench-staging', hidden: true });
      staged.addEventListener('change', (e) => e.stopPropagation(), true);
      staged.addEventListener('input', (e) => e.stopPropagation(), true);
      document.body.append(staged);
    });
    await page.setInputFiles('#bench-staging', { name: file, mimeType: 'application/octet-stream', buffer: bytes });
    const out = {};
    for (const which of ['first', 'again']) {
      if (lab) await quiet();
      await page.evaluate(lab ? armLab : armMagfit, file);
      out[which] = await drop(page, kind, file, input, errors);
    }
    return out;
  } finally {
    await context.close();
  }
}

const summary = (runs, keys) => Object.fromEntries(keys.map((k) => [k, r1(median(runs.map((r) => r[k]).filter((x) => x != null)))]));

const tree = ONLY === 'lab' ? null : magfitTree();
const labServer = await serve(labRoot);
const magServer = tree ? await serve(tree.root) : null;
const browser = await chromium.launch({ executablePath: process.env.CHROMIUM || '/usr/bin/chromium', headless: true, args: FLAGS });
try {
  for (const path of logs) {
    const bytes = readFileSync(path);
    const name = basename(path);
    const truthPath = path.replace(/\.bin$/, '.json');
    const truth = existsSync(truthPath) ? JSON.parse(readFileSync(truthPath, 'utf8')) : null;
    const runs = { lab: [], magfit: [] };
    const again = { lab: [], magfit: [] };
    const load = () => Math.round(Number(readFileSync('/proc/loadavg', 'utf8').split(' ')[0]) * 100) / 100;
    const loads = [load()];
    // One untimed run of each first (the browser's caches, V8's code cache), then alternate.
    for (let k = -1; k < REPEATS; k++) {
      for (const kind of ['lab', 'magfit']) {
        if (ONLY && ONLY !== kind) continue;
        const url = kind === 'lab' ? labServer.url : `${magServer.url}MAGFit/index.html`;
        const both = await run(browser, kind, url, name, bytes);
        for (const [which, r] of Object.entries(both)) {
          say(`${name} ${kind} ${k < 0 ? '(untimed)' : `#${k + 1}`} ${which}: params ${r.params_ms} ms${r.figures_ms != null ? `, figures ${r.figures_ms} ms` : ''}${r.fits_ms != null ? `, fits ${r.fits_ms} ms` : ''}, long tasks ${r.longtasks} (longest ${r.longest_task_ms} ms)`);
        }
        if (k >= 0) {
          runs[kind].push(both.first);
          again[kind].push(both.again);
        }
      }
      loads.push(load());
    }
    const side = (v, keys) => (v.length ? { ...summary(v, keys), longtasks: v.map((r) => r.longtasks), longest_task_ms: Math.max(...v.map((r) => r.longest_task_ms)), runs: v.map((r) => keys.map((k) => r[k])) } : null);
    const lab_again = side(again.lab, ['params_ms', 'figures_ms']);
    if (lab_again) lab_again.worker_calls = again.lab.at(-1).worker_calls;
    const magfit_again = side(again.magfit, ['fits_ms', 'params_ms']);
    const lab = runs.lab.length ? { ...summary(runs.lab, ['params_ms', 'figures_ms']), worker_calls: runs.lab.at(-1).worker_calls, slowest_params_ms: Math.max(...runs.lab.map((r) => r.params_ms)), longtasks: runs.lab.map((r) => r.longtasks), longest_task_ms: Math.max(...runs.lab.map((r) => r.longest_task_ms)), tasks: runs.lab.map((r) => r.tasks), longtask_api: runs.lab[0].longtask_api, values: runs.lab.at(-1).values, runs: runs.lab.map((r) => [r.params_ms, r.figures_ms]) } : null;
    const magfit = runs.magfit.length ? { ...summary(runs.magfit, ['fits_ms', 'params_ms']), longtasks: runs.magfit.map((r) => r.longtasks), longest_task_ms: Math.max(...runs.magfit.map((r) => r.longest_task_ms)), values: runs.magfit.at(-1).values, info: runs.magfit.at(-1).info, runs: runs.magfit.map((r) => [r.fits_ms, r.params_ms]) } : null;
    console.log(JSON.stringify({
      kind: 'magfit',
      log: name,
      bytes: statSync(path).size,
      mag_samples: truth?.mag_samples ?? null,
      minutes: truth?.minutes ?? null,
      repeats: REPEATS,
      load: loads,
      chromium: browser.version(),
      magfit_tree: tree && { webtools: tree.webtools, parser: tree.parser, npm: tree.npm },
      lab,
      magfit,
      ratio: lab && magfit ? Math.round((magfit.params_ms / lab.params_ms) * 10) / 10 : null,
      again: { lab: lab_again, magfit: magfit_again, ratio: lab_again && magfit_again ? Math.round((magfit_again.params_ms / lab_again.params_ms) * 10) / 10 : null },
      truth: truth?.ardupilot_params ?? null,
    }));
  }
} finally {
  await browser.close();
  await labServer.close();
  await magServer?.close();
}
