// @ts-check
// The teacher view's worker (teach.js): grades a class with the exercise module off the main
// thread, a few students at a time, so the page stays responsive and shows how far it is.
//
// Message protocol (plain objects).
//
// main → worker
//   {op: 'grade', spec, course: ArrayBuffer | null, csv: string}      the answers file
//   {op: 'grade', spec, course: ArrayBuffer | null, results: [{name, value}]}
//                                                the results students downloaded (parsed JSON)
// worker → main
//   {type: 'ready'}                              the module is loaded.
//   {type: 'fatal', error}                       it could not be.
//   {type: 'progress', done, total}              after each step of STEP students.
//   {type: 'students', students}                 the report's students, PART at a time (a
//                                                part is a short task for the page to receive).
//   {type: 'result', report, moodle, canvas, ms} then the ClassReport (calib exercise grade
//                                                --json's) without its students, the
//                                                gradebooks, the time taken.
//   {type: 'error', error: {en, zh, code, params}}  a bad exercise or answers file.
// A new 'grade' message while one runs starts over (the last one wins).

import init, { Class } from './pkg-exercise/imucal_exercise_wasm.js';

/** Students per step: one step stays well under 50 ms on a laptop. */
const STEP = 4;
/** Students per message of the report. */
const PART = 25;
const scope = /** @type {DedicatedWorkerGlobalScope} */ (/** @type {unknown} */ (self));
let job = 0;

/** @param {any} e */
const plain = (e) => ({ en: e?.en ?? String(e?.message ?? e), zh: e?.zh ?? String(e?.message ?? e), code: e?.code ?? null, params: e?.params ?? {} });

/** @param {any} msg */
async function grade(msg) {
  const id = ++job;
  const t0 = performance.now();
  const cls = new Class(msg.spec, msg.course ? new Uint8Array(msg.course) : undefined);
  try {
    const total = msg.csv != null ? cls.readCsv(msg.csv) : cls.readResults(msg.results);
    let done = 0;
    while (done < total) {
      done = cls.grade(STEP);
      scope.postMessage({ type: 'progress', done, total });
      // Let a newer request in between steps.
      await new Promise((r) => setTimeout(r, 0));
      if (id !== job) return;
    }
    const report = cls.report();
    for (let i = 0; i < report.students.length; i += PART) scope.postMessage({ type: 'students', students: report.students.slice(i, i + PART) });
    report.students = [];
    scope.postMessage({ type: 'result', report, moodle: cls.moodleCsv(), canvas: cls.canvasCsv(), ms: performance.now() - t0 });
  } finally {
    cls.free();
  }
}

const ready = init().then(
  () => scope.postMessage({ type: 'ready' }),
  (e) => scope.postMessage({ type: 'fatal', error: plain(e) }),
);

scope.onmessage = async (event) => {
  await ready;
  try {
    await grade(event.data);
  } catch (e) {
    scope.postMessage({ type: 'error', error: plain(e) });
  }
};
