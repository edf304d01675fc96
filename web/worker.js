// @ts-check
// The lab's computing worker: loads the calibration module and runs every heavy call
// (reading logs, fits, the g comparison, attitude, the simulator) off the main thread. A
// flight log (ULog, DataFlash) makes it load the module's second build, which reads them.
//
// Message protocol (all messages are plain objects).
//
// main → worker
//   {op: 'file', slot, bytes: ArrayBuffer, keep} keep a file for later calls; bytes are TRANSFERRED.
//   {op: 'file', slot, file: File, keep}         the same for a File, read here first (later
//                                                messages wait; an unreadable one answers
//                                                the next call with worker.unreadable_file).
//                                                slot is 'acc' | 'att' | 'mag'. With keep
//                                                ({name, truth, stream}) the file is also stored for the
//                                                next visit (persist.saveFile) → {type: 'kept', slot,
//                                                kept}; otherwise no reply.
//   {op: 'drop', slot}                           forget a file. No reply.
//   {id, op: 'inspect', slot}                    → result: the module's Inspection.
//   {id, op: 'fitAcc', slot, request}            → progress per LM iteration, then result
//                                                  {result, plot, full, jobId}.
//   {id, op: 'fitMag', slot, request}            → same, for the magnetometer.
//   {id, op: 'compareG', slot, attSlot, request} → result {g98, g1, plot98, plot1, scale_ratio, bias_difference,
//                                                  attitude, full}: the module's compareG with the file of
//                                                  attSlot as the attitude recording (AttitudeComparison:
//                                                  {g98, g1: {index, records, pitch, roll, flagged},
//                                                  max_pitch_difference_deg, max_roll_difference_deg}).
//   {id, op: 'simulate', kind: 'acc'|'mag', seed}
//                                                → result {bytes: ArrayBuffer (transferred), truth}.
//   fitImu, simulateImu                          tab 5's: worker-imu.js
//   {id, op: 'calibrateFlight', slot, args: Partial<FlightArgs>}
//                                                → result: FlightReply (calib fit flight --json's
//                                                  object and the figures' data), tab 6's.
//   {id, op: 'flightCsv', slot, args}            → result: the per-point CSV's text.
//   {id, op: 'simulateFlight', seed}             → result {bytes: ArrayBuffer (transferred), truth}.
//   {id, op: 'export', exp: 'acc'|'mag', of: jobId, format: 'params'|'matlab'|'json'|'csv'}
//                                                → result: the text, made from the full result of fit job
//                                                  `of` if it is still the last one kept here (otherwise
//                                                  an error with code 'worker.no_result').
//
// worker → main
//   {type: 'ready'}                              the module is loaded; calls can be sent.
//   {type: 'fatal', error}                       the module could not be loaded.
//   {type: 'kept', slot, kept}                   a file sent with keep was stored (kept false: too big).
//   {id, type: 'progress', iteration, cost, lambda}
//   {id, type: 'result', result}                 typed arrays inside `result` are transferred, except
//                                                a fit's (kept here for exports): only its `plot` moves.
//   {id, type: 'error', error: {message, en, zh, code, params}}
//
// Large results: the figures' data (`plot`) are copies of the per-point arrays, moved to the
// main thread, where the module thins them as it draws; point clouds are thinned here by the
// module first. When a fit has more than FULL_LIMIT points, `result` is sent without its
// per-point arrays (`full: false`) and exports come from the copy kept here.

import init, * as first from './pkg/imucal_wasm.js';
import * as persist from './persist.js';
import { exportText } from './exports.js';

const FULL_LIMIT = 20000; // points; above this the main thread gets a slim result
const CLOUD_POINTS = 3000; // points per cloud on the sphere
const SERIES_POINTS = 1500; // records of the raw series and the attitude curves

// The module in use: the first visit's, until a PX4 ULog or ArduPilot DataFlash log arrives;
// its readers are in a second build of the module (the same exports and more), loaded then.
let lab = first;
let logsModule = null;

function loadLogsModule() {
  logsModule ??= import('./pkg/imucal_wasm_logs.js').then(async (m) => {
    await m.default();
    lab = m;
  });
  return logsModule.catch((e) => {
    logsModule = null;
    throw e;
  });
}

/** The module once loadLogsModule has resolved: the second build, with the flight calls. */
const logsLab = () => /** @type {typeof import('./pkg/imucal_wasm_logs.js')} */ (/** @type {unknown} */ (lab));

const imu = (msg) => loadLogsModule().then(() => import('./worker-imu.js')).then((m) => m[msg.op](lab, msg, bytesOf, errorOf));

const files = new Map();
const lastFull = new Map();

/** An error as the page's one message shape: the module's Note fields, or a plain Error's. */
function errorOf(e) {
  if (e && typeof e === 'object') {
    // An Error has a message; a Note thrown as it is (a core message) has its en.
    const message = String(e.message ?? e.en ?? e);
    return {
      message,
      en: e.en ? String(e.en) : message,
      zh: e.zh ? String(e.zh) : message,
      code: e.code ? String(e.code) : e.name === 'RangeError' ? 'worker.range' : 'worker.exception',
      about: e.about,
      params: e.params ?? {},
    };
  }
  return { message: String(e), en: String(e), zh: String(e), code: 'worker.exception', params: {} };
}

/** @typedef {import('./pkg/imucal_wasm.js').Outcome} Outcome */
/** @typedef {Error & {en: string, zh: string, code: string}} NoteError */

/**
 * An Error in the page's message shape.
 * @param {string} code
 * @param {string} en
 * @param {string} zh
 * @returns {NoteError}
 */
function noteError(code, en, zh) {
  return Object.assign(new Error(en), { en, zh, code });
}

function noFile(slot) {
  return noteError('worker.no_file', `No file is loaded for "${slot}". Load a log first.`, `尚未为“${slot}”载入文件，请先载入日志。`);
}

/** Why a posted File could not be read, by slot: the next call on that slot says so. */
const unreadable = new Map();

function unreadableFile(e) {
  return noteError('worker.unreadable_file', `The file could not be read: ${e?.message ?? e}`, `无法读取文件：${e?.message ?? e}`);
}

function bytesOf(slot) {
  const b = files.get(slot);
  if (!b) throw unreadable.get(slot) ?? noFile(slot);
  return b;
}

/** Every ArrayBuffer under `value`, for the transfer list. */
function transferables(value, out = new Set(), depth = 0) {
  if (value == null || depth > 6) return out;
  if (ArrayBuffer.isView(value)) {
    if (value.buffer instanceof ArrayBuffer && value.byteLength === value.buffer.byteLength) out.add(value.buffer);
  } else if (value instanceof ArrayBuffer) {
    out.add(value);
  } else if (Array.isArray(value)) {
    if (value.length < 64) for (const v of value) transferables(v, out, depth + 1);
  } else if (typeof value === 'object') {
    for (const k of Object.keys(value)) transferables(value[k], out, depth + 1);
  }
  return out;
}

/**
 * Plot data for a fit result plus, for large fits, the result as the core's summary (its
 * per-point arrays empty, as `calib --json` prints one).
 * @param {Outcome} result
 * @param {number} [jobId]
 */
function shapeFit(result, jobId) {
  const r = result.report;
  const copy = (/** @type {Float64Array | null} */ a) => (a ? Float64Array.from(a) : undefined);
  const plot = {
    residualsBefore: copy(r.residuals_before),
    residualsAfter: copy(r.residuals_after),
    residualsPx4: copy(result.residuals_px4),
    costs: Float64Array.from(r.history.map((h) => h.cost)),
    pointsBefore: lab.thinPoints(result.points, CLOUD_POINTS),
    pointsAfter: lab.thinPoints(result.calibrated, CLOUD_POINTS),
  };
  const full = r.points <= FULL_LIMIT;
  let sent = result;
  if (!full) {
    const none = new Float64Array(0);
    sent = { ...result, points: none, point_norms: none, calibrated: none, indices: [], residuals_px4: result.residuals_px4 && none };
    sent.report = { ...r, residuals_before: none, residuals_after: none };
  }
  return { result: sent, plot, full, jobId };
}

const ops = {
  inspect(msg) {
    return lab.inspect(bytesOf(msg.slot), SERIES_POINTS, msg.slot === 'mag' ? 'mag' : 'acc');
  },
  fitAcc(msg, progress) {
    const res = lab.fitAcc(bytesOf(msg.slot), msg.request, progress);
    lastFull.set('acc', { id: msg.id, res });
    return shapeFit(res, msg.id);
  },
  fitMag(msg, progress) {
    const res = lab.fitMag(bytesOf(msg.slot), msg.request, progress);
    lastFull.set('mag', { id: msg.id, res });
    return shapeFit(res, msg.id);
  },
  compareG(msg) {
    const res = lab.compareG(bytesOf(msg.slot), msg.request, bytesOf(msg.attSlot), { max_points: SERIES_POINTS });
    const a = shapeFit(res.g98);
    const b = shapeFit(res.g1);
    return {
      g98: a.result,
      g1: b.result,
      plot98: a.plot,
      plot1: b.plot,
      scale_ratio: res.scale_ratio,
      bias_difference: res.bias_difference,
      attitude: res.attitude,
      full: a.full && b.full,
    };
  },
  simulate(msg) {
    const sim = lab.simulate(msg.kind, msg.seed);
    const bytes = sim.bytes instanceof Uint8Array ? sim.bytes : new Uint8Array(sim.bytes);
    const buf = bytes.byteOffset === 0 && bytes.byteLength === bytes.buffer.byteLength ? bytes.buffer : bytes.slice().buffer;
    return { bytes: buf, truth: sim.truth };
  },
  fitImu: imu,
  simulateImu: imu,
  calibrateFlight: (msg) => loadLogsModule().then(() => logsLab().calibrateFlight(bytesOf(msg.slot), msg.args)),
  flightCsv: (msg) => loadLogsModule().then(() => logsLab().flightPerPointCsv(bytesOf(msg.slot), msg.args)),
  simulateFlight: (msg) =>
    loadLogsModule().then(() => {
      const s = logsLab().simulateFlight(msg.seed);
      return { bytes: s.bytes.slice().buffer, truth: s.truth };
    }),
  export(msg) {
    const kept = lastFull.get(msg.exp);
    const res = kept && kept.id === msg.of ? kept.res : null;
    if (!res) {
      throw noteError('worker.no_result', 'There is no full result to export; run the fit again.', '没有可导出的完整结果，请重新运行拟合。');
    }
    return exportText(res, msg.exp, msg.format);
  },
};

function handle(msg) {
  if (msg.op === 'file' && msg.file) {
    // A dropped File is read here, off the page's thread; the messages after it wait.
    files.delete(msg.slot);
    unreadable.delete(msg.slot);
    reading = true;
    msg.file.arrayBuffer().then(
      (bytes) => handle({ ...msg, file: null, bytes }),
      (e) => {
        unreadable.set(msg.slot, unreadableFile(e));
        if (msg.keep) self.postMessage({ type: 'kept', slot: msg.slot, kept: null });
      },
    ).finally(() => {
      reading = false;
      drain();
    });
    return;
  }
  if (msg.op === 'file') {
    files.set(msg.slot, new Uint8Array(msg.bytes));
    if (msg.keep) {
      const { slot } = msg;
      persist
        .saveFile(slot, { name: msg.keep.name, bytes: msg.bytes, truth: msg.keep.truth ?? null, stream: msg.keep.stream ?? null })
        .then((kept) => self.postMessage({ type: 'kept', slot, kept }), () => self.postMessage({ type: 'kept', slot, kept: null }));
    }
    return;
  }
  if (msg.op === 'drop') {
    files.delete(msg.slot);
    unreadable.delete(msg.slot);
    return;
  }
  const { id } = msg;
  const fn = ops[msg.op];
  const progress = (p) => {
    self.postMessage({ id, type: 'progress', iteration: p.iteration, cost: p.cost, lambda: p.lambda });
  };
  try {
    if (!fn) throw Object.assign(new Error(`Unknown operation ${msg.op}`), { code: 'worker.unknown_op' });
    const out = fn(msg, progress);
    if (out?.then) out.then((r) => reply(id, r), (e) => self.postMessage({ id, type: 'error', error: errorOf(e) }));
    else reply(id, out);
  } catch (e) {
    if (e?.code !== 'input.reader_not_included') return self.postMessage({ id, type: 'error', error: errorOf(e) });
    // A flight log: the same call again on the module's build that reads it.
    loadLogsModule()
      .then(() => reply(id, fn(msg, progress)))
      .catch((e2) => self.postMessage({ id, type: 'error', error: errorOf(e2) }));
  }
}

function reply(id, result) {
  // A fit's full result stays here for exports, so only its fresh plot arrays move.
  const moved = result && result.plot ? result.plot : result;
  self.postMessage({ id, type: 'result', result }, [...transferables(moved)]);
}

// Messages that arrive while the module loads, or while a File is read, wait here.
const early = [];
let ready = false;
let reading = false; // a File is being read: the messages after it wait
self.onmessage = (ev) => {
  early.push(ev.data);
  drain();
};

function drain() {
  while (ready && !reading && early.length) handle(early.shift());
}

init()
  .then(() => {
    ready = true;
    self.postMessage({ type: 'ready' });
    drain();
  })
  .catch((e) => {
    self.postMessage({ type: 'fatal', error: errorOf(e) });
  });
