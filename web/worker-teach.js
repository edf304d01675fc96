// @ts-check
// The teacher view's worker (teach.js): grades a class with the exercise module off the main
// thread, a few students at a time, so the page stays responsive and shows how far it is.
// When each student has data of their own (the module's `independent`), the students are
// split with helper workers (this same script, one per further core, at most HELPERS): each
// works out its students' lab values (the simulation and the fits, nearly all the time) and
// sends them here, where every student is graded and the class reported.
//
// Message protocol (plain objects).
//
// main → worker
//   {op: 'grade', spec, course: ArrayBuffer | null, csv: string}      the answers file
//   {op: 'grade', spec, course: ArrayBuffer | null, results: [{name, value}]}
//                                                the results students downloaded (parsed JSON)
// worker → main
//   {type: 'ready'}                              the module is loaded, in the helpers too.
//   {type: 'fatal', error}                       it could not be.
//   {type: 'progress', done, total}              at most every REPORT_MS, and when done.
//   {type: 'students', students}                 the report's students, PART at a time (a
//                                                part is a short task for the page to receive).
//   {type: 'result', report, moodle, canvas, ms} then the ClassReport (calib exercise grade
//                                                --json's) without its students, the
//                                                gradebooks, the time taken.
//   {type: 'error', error: {en, zh, code, params}}  a bad exercise or answers file.
// A new 'grade' message while one runs starts over (the last one wins).
//
// worker → helper: {op: 'expect', job, spec, course, csv | results, from, to}
// helper → worker: {type: 'done', job, done} as 'progress'; {type: 'expected', job, from,
//   values} (Expected[] of students from..to) at the end; {type: 'error', job, error}.

import init, { Class } from './pkg-exercise/imucal_exercise_wasm.js';

/** Students per step: one step stays well under 50 ms on a laptop. */
const STEP = 4;
/** Progress messages at most this often (ms). */
const REPORT_MS = 50;
/** Students per message of the report. */
const PART = 25;
/** Helper workers at most, besides this one: one per further core. */
const HELPERS = 3;
/** Fewer students than this per worker are not worth a helper's start. */
const MIN_SHARE = 40;
const scope = /** @type {DedicatedWorkerGlobalScope} */ (/** @type {unknown} */ (self));
let job = 0;

/** @param {any} e */
const plain = (e) => ({ en: e?.en ?? String(e?.message ?? e), zh: e?.zh ?? String(e?.message ?? e), code: e?.code ?? null, params: e?.params ?? {} });

// The next task, through a message port: a timer's would wait 4 ms once five are nested (the
// HTML standard's clamping), which the hundreds of steps of a class's grading add up.
const channel = new MessageChannel();
/** @type {(() => void)[]} */
const queued = [];
channel.port1.onmessage = () => queued.shift()?.();
/** Resolves in a task of its own, after those already queued. @returns {Promise<void>} */
const nextTask = () => new Promise((resolve) => { queued.push(() => resolve()); channel.port2.postMessage(0); });

/** @param {any} msg */
function classOf(msg) {
  const cls = new Class(msg.spec, msg.course ? new Uint8Array(msg.course) : undefined);
  const total = msg.csv != null ? cls.readCsv(msg.csv) : cls.readResults(msg.results);
  return { cls, total };
}

/**
 * `send` as often as a progress bar needs it: at most every REPORT_MS, and always when called
 * with `last` true. More messages would only keep the page's thread busy beside the workers.
 * @param {() => void} send @returns {(last?: boolean) => void}
 */
function throttled(send) {
  let sent = -Infinity;
  return (last = false) => {
    const now = performance.now();
    if (last || now - sent >= REPORT_MS) {
      sent = now;
      send();
    }
  };
}

/** A helper's part: students msg.from..msg.to worked out, in steps. @param {any} msg */
async function expect(msg) {
  const { cls } = classOf(msg);
  let done = 0;
  const report = throttled(() => scope.postMessage({ type: 'done', job: msg.job, done }));
  try {
    for (let i = msg.from; i < msg.to; i += STEP) {
      cls.expect(i, Math.min(i + STEP, msg.to));
      done = Math.min(i + STEP, msg.to) - msg.from;
      report(i + STEP >= msg.to);
      await nextTask();
      if (msg.job !== job) return;
    }
    scope.postMessage({ type: 'expected', job: msg.job, from: msg.from, values: cls.expectedRange(msg.from, msg.to) });
  } finally {
    cls.free();
  }
}

/** The name a helper is started with: it starts no helpers of its own. */
const HELPER_NAME = 'teach-helper';
/** @type {Worker[]} */
const helpers = [];
function helper(k) {
  helpers[k] ??= new Worker(new URL(import.meta.url), { type: 'module', name: HELPER_NAME });
  return helpers[k];
}

/** Resolves at the worker's first message: its module is loaded (or failed). @param {Worker} w */
const started = (w) => new Promise((resolve) => w.addEventListener('message', resolve, { once: true }));

/**
 * Hands students `cuts[k]..cuts[k+1]` to helper k − 1 (k ≥ 1); resolves with their values,
 * reporting each helper's count done through `onDone`.
 * @param {any} msg @param {number} id @param {number[]} cuts @param {(k: number, done: number) => void} onDone
 * @returns {Promise<{from: number, values: (import('./pkg-exercise/imucal_exercise_wasm.js').Expected | null)[]}[]>}
 */
function farmOut(msg, id, cuts, onDone) {
  const parts = [];
  for (let k = 1; k + 1 < cuts.length; k++) {
    const w = helper(k - 1);
    parts.push(new Promise((resolve, reject) => {
      w.onmessage = ({ data }) => {
        if (data.job !== id) return;
        if (data.type === 'done') onDone(k, data.done);
        else if (data.type === 'expected') resolve({ from: data.from, values: data.values });
        else if (data.type === 'error') reject(data.error);
      };
      w.onerror = (e) => reject(plain(e));
      w.postMessage({ ...msg, op: 'expect', job: id, from: cuts[k], to: cuts[k + 1] });
    }));
  }
  return Promise.all(parts);
}

/** @param {any} msg */
async function grade(msg) {
  const id = ++job;
  const t0 = performance.now();
  const { cls, total } = classOf(msg);
  try {
    const workers = cls.independent ? Math.min(1 + spares, Math.floor(total / MIN_SHARE)) : 1;
    const cuts = Array.from({ length: Math.max(workers, 1) + 1 }, (_, k) => Math.round((k * total) / Math.max(workers, 1)));
    const done = cuts.slice(0, -1).map(() => 0);
    const progress = throttled(() => scope.postMessage({ type: 'progress', done: done.reduce((a, b) => a + b, 0), total }));
    const farmed = farmOut(msg, id, cuts, (k, n) => { done[k] = n; progress(); });
    farmed.catch(() => {});
    // A course file's class is graded in order (its values are worked out once).
    const step = cls.independent ? (/** @type {number} */ i, /** @type {number} */ j) => cls.expect(i, j) : (/** @type {number} */ i, /** @type {number} */ j) => cls.grade(j - i);
    for (let i = 0; i < cuts[1]; i += STEP) {
      step(i, Math.min(i + STEP, cuts[1]));
      done[0] = Math.min(i + STEP, cuts[1]);
      progress(done[0] === cuts[1]);
      // Let a newer request in between steps.
      await nextTask();
      if (id !== job) return;
    }
    for (const part of await farmed) cls.setExpected(part.from, part.values);
    if (id !== job) return;
    cls.grade(total);
    const report = cls.report();
    for (let i = 0; i < report.students.length; i += PART) scope.postMessage({ type: 'students', students: report.students.slice(i, i + PART) });
    report.students = [];
    scope.postMessage({ type: 'result', report, moodle: cls.moodleCsv(), canvas: cls.canvasCsv(), ms: performance.now() - t0 });
  } finally {
    cls.free();
  }
}

// The helpers (one per further core; none of a helper's own) load with this worker, while
// the teacher finds the answers file; grade() shares the students among them.
const spares = scope.name === HELPER_NAME ? 0 : Math.min(HELPERS, (navigator.hardwareConcurrency || 1) - 1);
const ready = init().then(
  async () => {
    await Promise.all(Array.from({ length: spares }, (_, k) => started(helper(k))));
    scope.postMessage({ type: 'ready' });
  },
  (e) => scope.postMessage({ type: 'fatal', error: plain(e) }),
);

scope.onmessage = async (event) => {
  await ready;
  const msg = event.data;
  if (msg.op === 'expect') job = msg.job;
  try {
    await (msg.op === 'expect' ? expect(msg) : grade(msg));
  } catch (e) {
    scope.postMessage(msg.op === 'expect' ? { type: 'error', job: msg.job, error: plain(e) } : { type: 'error', error: plain(e) });
  }
};
