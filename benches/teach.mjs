// The teacher's view in headless Chromium: a class of N students (default 1,000) graded on
// the page, from the answers file's change event to the frame painted after the view marks
// every row of the table in (its data-graded), and
// every main-thread task and frame over 50 ms ('longtask', 'long-animation-frame') in between.
//
//   node benches/teach.mjs [REPEATS] [STUDENTS]      (defaults 5 and 1000)
//
// env: CALIB (target/release/calib), CHROMIUM, LAB_ROOT (the page served, default this
// checkout; another build's folder compares the two), EXERCISE (acc-basic), CALIB_BEFORE
// (another build's calib, timed alternately with CALIB on the same class).
// Prints one JSON object ({"kind": "teach", …}) on stdout; progress on stderr.
//
// The class is what a class hands in: calib works out each student's right answers (it
// grades an empty sheet and says what it expected); 70 % of the students give them, 10 %
// give b with the opposite sign, 10 % K fitted to g = 1, and 10 % numbers of their own.
// The fixed mix matters: a wrong answer sheet costs the mistakes' fits too.

import { chromium } from 'playwright-core';
import { execFileSync } from 'node:child_process';
import { mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir, cpus, loadavg } from 'node:os';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { serve } from '../tests/e2e/server.mjs';

const repo = resolve(dirname(fileURLToPath(import.meta.url)), '..');
const root = resolve(process.env.LAB_ROOT || repo);
const calib = process.env.CALIB || join(repo, 'target/release/calib');
const exercise = process.env.EXERCISE || 'acc-basic';
const REPEATS = Math.max(1, Number(process.argv[2] || 5));
const N = Math.max(1, Number(process.argv[3] || 1000));
const log = (...a) => console.error(...a);
const median = (v) => {
  const s = [...v].sort((a, b) => a - b);
  return s.length % 2 ? s[(s.length - 1) / 2] : 0.5 * (s[s.length / 2 - 1] + s[s.length / 2]);
};

/** The class's answers file (see the header), made with calib. */
function classCsv(dir) {
  const students = Array.from({ length: N }, (_, i) => `s${String(i).padStart(4, '0')}`);
  const empty = join(dir, 'empty.csv');
  const quantities = JSON.parse(readFileSync(join(repo, 'web/exercises', `${exercise}.json`), 'utf8')).quantities.map((q) => q.name);
  writeFileSync(empty, `student,${quantities.join(',')}\n${students.map((s) => s + ','.repeat(quantities.length)).join('\n')}\n`);
  const report = JSON.parse(execFileSync(calib, ['exercise', 'grade', exercise, empty, '--json'], { encoding: 'utf8', maxBuffer: 1 << 28 }));
  const rows = report.students.map((s, i) => {
    const e = Object.fromEntries(s.answers.map((a) => [a.quantity, a.expected]));
    const kind = i % 10;
    const v = (q) => (kind === 7 && q.startsWith('b') ? -e[q] : kind === 8 && q.startsWith('K') ? e[q] / 9.8 : kind === 9 ? e[q] * 1.1 + 0.01 : e[q]);
    return [s.student, ...quantities.map((q) => String(v(q)))].join(',');
  });
  const path = join(dir, 'class.csv');
  writeFileSync(path, `student,${quantities.join(',')}\n${rows.join('\n')}\n`);
  return path;
}

/**
 * `calib exercise grade` on the class, whole processes, median of REPEATS; with CALIB_BEFORE
 * (another build's calib) the two alternate and must print the same report.
 */
function calibTimes(csv) {
  const grade = (bin) => {
    const t0 = performance.now();
    const out = execFileSync(bin, ['exercise', 'grade', exercise, csv, '--json'], { encoding: 'utf8', maxBuffer: 1 << 28 });
    return { s: (performance.now() - t0) / 1000, out };
  };
  const now = [];
  const before = [];
  for (let r = 0; r < REPEATS; r++) {
    const a = grade(calib);
    now.push(a.s);
    if (!process.env.CALIB_BEFORE) continue;
    const b = grade(process.env.CALIB_BEFORE);
    if (b.out !== a.out) throw new Error('CALIB_BEFORE grades the class differently');
    before.push(b.s);
  }
  return { calib_s: Math.round(median(now) * 1000) / 1000, ...(before.length ? { calib_before_s: Math.round(median(before) * 1000) / 1000 } : {}) };
}

const dir = mkdtempSync(join(tmpdir(), 'imucal-teach-bench-'));
const csv = classCsv(dir);
const calibRun = calibTimes(csv);
log(`  calib exercise grade: ${JSON.stringify(calibRun)}`);
const server = await serve(root);
const browser = await chromium.launch({ executablePath: process.env.CHROMIUM || '/usr/bin/chromium', args: ['--headless', '--no-sandbox', '--disable-gpu', '--no-first-run'] });
const runs = [];
try {
  for (let r = 0; r < REPEATS + 1; r++) {
    const context = await browser.newContext();
    const page = await context.newPage();
    await page.addInitScript(() => {
      const b = (window.__bench = { longtasks: [], frames: [], start: 0 });
      new PerformanceObserver((list) => b.longtasks.push(...list.getEntries().map((e) => ({ start: e.startTime, duration: e.duration })))).observe({ type: 'longtask', buffered: true });
      // A task's rendering (style, layout, paint) is not in its 'longtask' entry: frames over
      // 50 ms are counted apart ('long-animation-frame').
      new PerformanceObserver((list) => b.frames.push(...list.getEntries().map((e) => ({ start: e.startTime, duration: e.duration })))).observe({ type: 'long-animation-frame', buffered: true });
      addEventListener('change', () => { b.start = performance.now(); }, true);
      // The end: the frame after the view marks the table whole (data-graded), once painted;
      // not when a poll of the bench's notices it, which adds its own latency.
      new MutationObserver((changes) => {
        if (changes.some((c) => c.target instanceof HTMLElement && c.target.dataset.graded)) requestAnimationFrame(() => setTimeout(() => { b.end = performance.now(); }));
      }).observe(document, { subtree: true, attributes: true, attributeFilter: ['data-graded'] });
    });
    await page.goto(`${server.url}?teach=${exercise}&lang=en`);
    await page.waitForFunction(() => document.documentElement.dataset.teach === 'ready', null, { timeout: 60000 });
    await page.setInputFiles('#teach-file', csv);
    await page.waitForFunction((n) => document.getElementById('teach')?.dataset.graded === String(n), N, { timeout: 600000, polling: 20 });
    await page.waitForFunction(() => window.__bench.end > window.__bench.start, null, { timeout: 10000, polling: 20 });
    const m = await page.evaluate(() => {
      const b = window.__bench;
      const end = b.end;
      const tasks = b.longtasks.filter((t) => t.start + t.duration >= b.start);
      const frames = b.frames.filter((t) => t.start + t.duration >= b.start);
      // The worker's own time, as the view prints it ("… graded in N ms.").
      const worker = Number(/([\d,]+) ms/.exec(document.getElementById('teach-time')?.textContent ?? '')?.[1].replace(/,/g, '') ?? NaN);
      return { ms: end - b.start, worker, longtasks: tasks.length, longest: Math.max(0, ...tasks.map((t) => t.duration)), frames: frames.length, longestFrame: Math.max(0, ...frames.map((t) => t.duration)) };
    });
    await context.close();
    // The first run warms the browser's code cache, as a teacher's second visit is.
    if (r === 0) continue;
    runs.push(m);
    log(`  run ${r}: ${N} students in ${(m.ms / 1000).toFixed(2)} s (the worker ${(m.worker / 1000).toFixed(2)} s), ${m.longtasks} long tasks (longest ${Math.round(m.longest)} ms), ${m.frames} frames over 50 ms (longest ${Math.round(m.longestFrame)} ms)`);
  }
} finally {
  await browser.close();
  await server.close();
}
console.log(JSON.stringify({
  kind: 'teach', exercise, students: N, repeats: REPEATS, cores: cpus().length, load: loadavg().map((l) => Math.round(l * 100) / 100), ...calibRun,
  s: Math.round(median(runs.map((m) => m.ms))) / 1000, worker_s: Math.round(median(runs.map((m) => m.worker))) / 1000, longtasks: Math.max(...runs.map((m) => m.longtasks)), longest_ms: Math.round(Math.max(...runs.map((m) => m.longest))), long_frames: Math.max(...runs.map((m) => m.frames)), longest_frame_ms: Math.round(Math.max(...runs.map((m) => m.longestFrame))),
}));
