// The lab's computing worker: loads the calibration module and runs every heavy call
// (reading logs, fits, the g comparison, attitude, the simulator) off the main thread.
//
// Message protocol (all messages are plain objects).
//
// main → worker
//   {op: 'file', slot, bytes: ArrayBuffer, keep} keep a file for later calls; bytes are TRANSFERRED.
//                                                slot is 'acc' | 'att' | 'mag'. With keep
//                                                ({name, truth}) the file is also stored for the
//                                                next visit (store.saveFile) → {type: 'kept', slot,
//                                                kept}; otherwise no reply.
//   {op: 'drop', slot}                           forget a file. No reply.
//   {id, op: 'inspect', slot}                    → result: the lab.inspect() summary, with
//                                                  series {rows, index, marks} as Float64Arrays and
//                                                  logged_points as a count.
//   {id, op: 'fitAcc', slot, request}            → progress per LM iteration, then result
//                                                  {result, plot, full, jobId}.
//   {id, op: 'fitMag', slot, request}            → same, for the magnetometer.
//   {id, op: 'compareG', slot, request}          → result {g98, g1, scale_ratio, bias_difference, full}.
//   {id, op: 'attitude', slot, cals: [{scale, bias}, {scale, bias}]}
//                                                → result {series: [pitch98, roll98, pitch1, roll1] (degrees,
//                                                  decimated to ≤ 1500 samples), index, n, maxDiff: [pitch, roll]}.
//   {id, op: 'simulate', kind: 'acc'|'mag', seed}
//                                                → result {bytes: ArrayBuffer (transferred), truth}.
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
//   {id, type: 'error', error: {message, zh, code}}
//
// Large results: per-point arrays (points, residuals) are turned into Float64Arrays in `plot`
// and thinned for drawing (residuals to their envelope); when a fit has more than
// FULL_LIMIT points, `result` is sent without its per-point arrays (`full: false`) and
// exports come from the copy kept here.

import init, * as lab from './pkg/imucal_wasm.js';
import * as store from './store.js';
import { exportText } from './exports.js';

// What is drawn is thinned here, so that no drawing blocks the page's thread for long and
// less crosses to it: a 1e6-sample log is drawn from at most these many values per curve.
const FULL_LIMIT = 20000; // points; above this the main thread gets a slim result
const PLOT_POINTS = 1500; // residuals drawn per series (the smallest and largest of each run)
const SPHERE_POINTS = 1000; // points drawn per cloud on the sphere
const SERIES_POINTS = 1500; // time-series and attitude samples drawn per curve

const files = new Map();
const lastFull = new Map();

function errorOf(e) {
  if (e && typeof e === 'object') {
    return {
      message: String(e.message ?? e),
      zh: e.zh ? String(e.zh) : undefined,
      code: e.code ? String(e.code) : e.name === 'RangeError' ? 'worker.range' : 'worker.exception',
    };
  }
  return { message: String(e), code: 'worker.exception' };
}

function noFile(slot) {
  const err = new Error(`No file is loaded for "${slot}". Load a log first.`);
  err.zh = `尚未为“${slot}”载入文件，请先载入日志。`;
  err.code = 'worker.no_file';
  return err;
}

function bytesOf(slot) {
  const b = files.get(slot);
  if (!b) throw noFile(slot);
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

/** Every k-th element so that at most `max` remain; returns [values, originalIndex]. */
function decimate(arr, max) {
  const n = arr ? arr.length : 0;
  const step = Math.max(1, Math.ceil(n / max));
  const m = Math.ceil(n / step);
  const v = new Float64Array(m);
  const idx = new Float64Array(m);
  for (let i = 0, j = 0; i < n; i += step, j++) {
    v[j] = arr[i];
    idx[j] = i;
  }
  return [v, idx];
}

/**
 * At most `max` values of a residual vector for drawing: when it is longer, its smallest and
 * largest value per run of points, in their order, so the spread and every outlier stay
 * visible; returns [values, originalIndex]. Non-finite values are skipped.
 */
function envelope(arr, max) {
  const n = arr ? arr.length : 0;
  if (n <= max) return decimate(arr, max);
  const buckets = Math.max(1, Math.floor(max / 2));
  const v = new Float64Array(2 * buckets);
  const idx = new Float64Array(2 * buckets);
  let j = 0;
  for (let b = 0; b < buckets; b++) {
    const from = Math.floor((b * n) / buckets);
    const to = Math.floor(((b + 1) * n) / buckets);
    let lo = -1;
    let hi = -1;
    for (let i = from; i < to; i++) {
      const x = arr[i];
      if (!Number.isFinite(x)) continue;
      if (lo < 0 || x < arr[lo]) lo = i;
      if (hi < 0 || x > arr[hi]) hi = i;
    }
    if (lo < 0) continue;
    const [a, c] = lo <= hi ? [lo, hi] : [hi, lo];
    v[j] = arr[a];
    idx[j++] = a;
    v[j] = arr[c];
    idx[j++] = c;
  }
  return [v.subarray(0, j).slice(), idx.subarray(0, j).slice()];
}

/** Every step-th point of a flat x, y, z array, at most `max` points. */
function flatPoints(points, max) {
  const n = points ? Math.floor(points.length / 3) : 0;
  const step = Math.max(1, Math.ceil(n / max));
  const out = new Float64Array(Math.ceil(n / step) * 3);
  for (let i = 0, j = 0; i < n; i += step, j += 3) out.set(points.subarray(3 * i, 3 * i + 3), j);
  return out;
}

/** Plot data for a fit result plus, for large fits, the result without per-point arrays. */
function shapeFit(result, jobId) {
  const r = result.report;
  const n = r.points ?? (r.residuals_after ? r.residuals_after.length : 0);
  const [before, idx] = envelope(r.residuals_before, PLOT_POINTS);
  const [after] = envelope(r.residuals_after, PLOT_POINTS);
  const plot = {
    residualsBefore: before,
    residualsAfter: after,
    residualIndex: idx,
    costs: Float64Array.from((r.history ?? []).map((h) => h.cost)),
  };
  if (result.residuals_px4) plot.residualsPx4 = envelope(result.residuals_px4, PLOT_POINTS)[0];
  if (result.points) {
    plot.pointsBefore = flatPoints(result.points, SPHERE_POINTS);
  }
  if (result.calibrated) plot.pointsAfter = flatPoints(result.calibrated, SPHERE_POINTS);
  plot.decimated = n > PLOT_POINTS;
  const full = n <= FULL_LIMIT;
  let sent = result;
  if (!full) {
    sent = { ...result, points: undefined, calibrated: undefined, residuals_px4: undefined };
    sent.report = { ...r, residuals_before: undefined, residuals_after: undefined };
  }
  return { result: sent, plot, full, jobId };
}

function toDegrees(a) {
  const out = new Float64Array(a.length);
  for (let i = 0; i < a.length; i++) out[i] = (a[i] * 180) / Math.PI;
  return out;
}

function maxAbsDiff(a, b) {
  let m = 0;
  for (let i = 0; i < a.length; i++) {
    const d = Math.abs(a[i] - b[i]);
    if (d > m) m = d;
  }
  return m;
}

const ops = {
  inspect(msg) {
    const info = lab.inspect(bytesOf(msg.slot), SERIES_POINTS);
    const s = info.series ?? {};
    const logged = Array.isArray(info.logged_points) ? info.logged_points : null;
    const marks = info.marks ?? s.marks ?? (logged ? logged.map((p) => p.index) : []);
    info.series = {
      rows: (s.rows ?? []).map((r) => Float64Array.from(r)),
      index: Float64Array.from(s.index ?? []),
      marks: Float64Array.from(marks),
    };
    delete info.marks;
    if (logged) info.logged_points = logged.length;
    return info;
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
    const res = lab.compareG(bytesOf(msg.slot), msg.request);
    const a = shapeFit(res.g98);
    const b = shapeFit(res.g1);
    return {
      g98: a.result,
      g1: b.result,
      plot98: a.plot,
      plot1: b.plot,
      scale_ratio: res.scale_ratio,
      bias_difference: res.bias_difference,
      full: a.full && b.full,
    };
  },
  attitude(msg) {
    const bytes = bytesOf(msg.slot);
    const [c98, c1] = msg.cals;
    const a = lab.attitude(bytes, c98);
    const b = lab.attitude(bytes, c1);
    const p98 = toDegrees(a.pitch);
    const r98 = toDegrees(a.roll);
    const p1 = toDegrees(b.pitch);
    const r1 = toDegrees(b.roll);
    const [dp98, index] = decimate(p98, SERIES_POINTS);
    return {
      series: [dp98, decimate(r98, SERIES_POINTS)[0], decimate(p1, SERIES_POINTS)[0], decimate(r1, SERIES_POINTS)[0]],
      index,
      n: p98.length,
      maxDiff: [maxAbsDiff(p98, p1), maxAbsDiff(r98, r1)],
    };
  },
  simulate(msg) {
    const sim = lab.simulate(msg.kind, msg.seed);
    const bytes = sim.bytes instanceof Uint8Array ? sim.bytes : new Uint8Array(sim.bytes);
    const buf = bytes.byteOffset === 0 && bytes.byteLength === bytes.buffer.byteLength ? bytes.buffer : bytes.slice().buffer;
    return { bytes: buf, truth: sim.truth };
  },
  export(msg) {
    const kept = lastFull.get(msg.exp);
    const res = kept && kept.id === msg.of ? kept.res : null;
    if (!res) {
      const err = new Error('There is no full result to export; run the fit again.');
      err.zh = '没有可导出的完整结果，请重新运行拟合。';
      err.code = 'worker.no_result';
      throw err;
    }
    return exportText(res, msg.exp, msg.format);
  },
};

function handle(msg) {
  if (msg.op === 'file') {
    files.set(msg.slot, new Uint8Array(msg.bytes));
    if (msg.keep) {
      const { slot } = msg;
      store
        .saveFile(slot, { name: msg.keep.name, bytes: msg.bytes, truth: msg.keep.truth ?? null })
        .then((kept) => self.postMessage({ type: 'kept', slot, kept }), () => self.postMessage({ type: 'kept', slot, kept: null }));
    }
    return;
  }
  if (msg.op === 'drop') {
    files.delete(msg.slot);
    return;
  }
  const { id } = msg;
  const fn = ops[msg.op];
  try {
    if (!fn) throw Object.assign(new Error(`Unknown operation ${msg.op}`), { code: 'worker.unknown_op' });
    const progress = (p) => {
      self.postMessage({ id, type: 'progress', iteration: p.iteration, cost: p.cost, lambda: p.lambda });
    };
    const result = fn(msg, progress);
    // A fit's full result stays here for exports, so only its fresh plot arrays move.
    const moved = result && result.plot ? result.plot : result;
    self.postMessage({ id, type: 'result', result }, [...transferables(moved)]);
  } catch (e) {
    self.postMessage({ id, type: 'error', error: errorOf(e) });
  }
}

// Messages that arrive while the module loads wait here.
const early = [];
let ready = false;
self.onmessage = (ev) => {
  if (ready) handle(ev.data);
  else early.push(ev.data);
};

init()
  .then(() => {
    ready = true;
    self.postMessage({ type: 'ready' });
    for (const m of early.splice(0)) handle(m);
  })
  .catch((e) => {
    self.postMessage({ type: 'fatal', error: errorOf(e) });
  });
