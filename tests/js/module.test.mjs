// Every exported call of the built modules (web/pkg, `make wasm`) run on the course's own
// files: the numbers, their units and ranges, the invariants between fields, and the typed
// arrays the adapter makes. The shapes themselves are declared from the Rust types (the
// modules' .d.ts) and the page is checked against them by tsc (`make check`).
// Run with `node --test tests/js/`. The course files are read from ../shared/course-data
// beside the checkout (or $COURSE_DATA); without them, or without the module, the tests say
// so loudly, and fail under CI.

import test from 'node:test';
import assert from 'node:assert/strict';
import { existsSync, readFileSync } from 'node:fs';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';

const repo = resolve(dirname(fileURLToPath(import.meta.url)), '../..');
const pkg = join(repo, 'web/pkg');
const courseDir = resolve(process.env.COURSE_DATA || join(repo, '../shared/course-data'));
const built = existsSync(join(pkg, 'imucal_wasm_bg.wasm'));
const haveCourse = existsSync(join(courseDir, 'e_acc1_A.bin'));

function missing(what) {
  const msg = `MODULE NOT CHECKED: ${what}`;
  if (process.env.CI) throw new Error(msg);
  console.error(`\n*** ${msg} ***\n`);
}

let lab = null;
async function module() {
  if (!lab) {
    lab = await import(join(pkg, 'imucal_wasm.js'));
    lab.initSync({ module: readFileSync(join(pkg, 'imucal_wasm_bg.wasm')) });
  }
  return lab;
}

/** The lab's module built with the flight-log readers (web/pkg/imucal_wasm_logs.js): the same exports. */
async function logsModule() {
  const logs = await import(join(pkg, 'imucal_wasm_logs.js'));
  logs.initSync({ module: readFileSync(join(pkg, 'imucal_wasm_logs_bg.wasm')) });
  return logs;
}

/** The live capture's own module (web/pkg/imucal_live_wasm.js), loaded by the capture tab. */
async function liveModule() {
  const live = await import(join(pkg, 'imucal_live_wasm.js'));
  live.initSync({ module: readFileSync(join(pkg, 'imucal_live_wasm_bg.wasm')) });
  return live;
}

const course = (name) => new Uint8Array(readFileSync(join(courseDir, name)));
const ready = () => {
  if (!built) missing('web/pkg is not built (make wasm)');
  if (!haveCourse) missing(`the course data is missing in ${courseDir}`);
  return built && haveCourse;
};
const skip = !(built && haveCourse) && 'module or course data missing (see stderr)';

const ACC_CAL = {
  CAL_ACC0_XOFF: -0.006, CAL_ACC0_YOFF: -0.265, CAL_ACC0_ZOFF: -0.136,
  CAL_ACC0_XSCALE: 0.992, CAL_ACC0_YSCALE: 0.999, CAL_ACC0_ZSCALE: 0.994,
};
const MAG_CAL = {
  CAL_MAG0_XOFF: 0.064, CAL_MAG0_YOFF: 0.014, CAL_MAG0_ZOFF: -0.053,
  CAL_MAG0_XSCALE: 1, CAL_MAG0_YSCALE: 1, CAL_MAG0_ZSCALE: 1,
};

// --- the invariants ---------------------------------------------------------------------
const isNum = (v) => typeof v === 'number';
function num(v, what, [lo, hi] = [-Infinity, Infinity]) {
  assert.ok(isNum(v) && Number.isFinite(v), `${what} is not a finite number: ${v}`);
  assert.ok(v >= lo && v <= hi, `${what} = ${v} outside [${lo}, ${hi}]`);
}
function vec3(v, what, range) {
  assert.ok(Array.isArray(v) && v.length === 3, `${what} is not a Vec3: ${JSON.stringify(v)}`);
  v.forEach((x, i) => num(x, `${what}[${i}]`, range));
}
function f64(v, what, length) {
  assert.ok(v instanceof Float64Array, `${what} is not a Float64Array`);
  if (length !== undefined) assert.equal(v.length, length, `${what}.length`);
  assert.ok(v.every(Number.isFinite), `${what} holds a non-finite number`);
}
/** A message a student can read in both languages, under a dotted code. */
function note(n, what) {
  assert.match(n.code, /^[a-z0-9_]+\.[a-z0-9_]+$/, `${what}.code`);
  assert.ok(n.en.length > 0, `${what}.en`);
  assert.ok(/[\u4e00-\u9fff]/.test(n.zh), `${what}.zh is not Chinese: ${n.zh}`);
}
function error(e, what) {
  assert.ok(e instanceof Error, `${what} did not throw an Error`);
  note({ code: e.code, en: e.en, zh: e.zh, params: e.params }, what);
  assert.equal(e.message, e.en, `${what}: message is the English text`);
}
function throws(f, what) {
  try {
    f();
  } catch (e) {
    error(e, what);
    return e;
  }
  assert.fail(`${what} did not throw`);
}

const PARAMS = { diag: 6, seed: 9, sym: 9 };

/** What holds between a report's fields, whatever the data. */
function report(r, what, { target, n }) {
  const p = PARAMS[r.model];
  assert.equal(r.target, target, `${what}.target`);
  for (const key of ['params', 'init_params', 'start_params', 'p_min', 'p_max', 'param_names', 'sigma', 'correlation']) {
    assert.equal(r[key].length, p, `${what}.${key}.length`);
  }
  for (const key of ['cost_before', 'cost_start', 'cost_after', 'rms_before', 'rms_after']) num(r[key], `${what}.${key}`, [0, Infinity]);
  assert.equal(r.history.length, r.iterations + 1, `${what}: the start and each iteration in the history`);
  assert.equal(r.points, n, `${what}.points`);
  f64(r.residuals_before, `${what}.residuals_before`, n);
  f64(r.residuals_after, `${what}.residuals_after`, n);
  for (const u of r.unidentifiable) {
    assert.deepEqual(u.parameters, u.indices.map((j) => r.param_names[j]), `${what}: indices name the parameters`);
    note(u.reason, `${what}.unidentifiable.reason`);
  }
  const c = r.coverage;
  num(c.scatter_eigenvalues.reduce((a, b) => a + b, 0), `${what}.coverage eigenvalue sum`, [0.999, 1.001]);
  num(c.mean_direction, 'mean_direction', [0, 1]);
  num(c.flatness, 'flatness', [0, 1]);
  assert.equal(c.faces.reduce((a, b) => a + b, 0), n, `${what}: every point on a face`);
  r.warnings.forEach((w, i) => note(w, `${what}.warnings[${i}]`));
  note(r.verdict.reason, `${what}.verdict.reason`);
}

/** What holds between an outcome's fields, and the typed arrays the adapter makes. */
function outcome(o, what, { target, n, mag }) {
  report(o.report, `${what}.report`, { target, n });
  f64(o.points, `${what}.points`, 3 * n);
  f64(o.point_norms, `${what}.point_norms`, n);
  f64(o.calibrated, `${what}.calibrated`, 3 * n);
  for (let k = 0; k < n; k++) {
    const [x, y, z] = o.points.subarray(3 * k, 3 * k + 3);
    assert.ok(Math.abs(Math.hypot(x, y, z) - o.point_norms[k]) < 1e-12, `${what}.point_norms[${k}] is ‖x‖`);
  }
  assert.equal(o.indices.length, n);
  assert.ok(o.indices.every((i, k) => k === 0 || i > o.indices[k - 1]), `${what}.indices rise`);
  o.warnings.forEach((w, i) => note(w, `${what}.warnings[${i}]`));
  if (o.px4_unwritable !== null) note(o.px4_unwritable, `${what}.px4_unwritable`);
  if (o.report.verdict.level === 'fail') {
    // A failing fit offers no values at all, and says why instead.
    assert.equal(o.px4_unwritable?.code, 'board.verdict_fail', `${what}: a failing fit is never writable`);
    assert.equal(o.px4_params.length, 0, `${what}: a failing fit offers no PX4 values`);
  } else assert.ok(o.px4_params.length >= 6, `${what}: PX4's values`);
  const prefix = mag ? 'CAL_MAG0_' : 'CAL_ACC0_';
  for (const [name, v] of o.px4_params) {
    assert.ok(name.startsWith(prefix), name);
    num(v, name);
  }
  if (mag) {
    num(o.mean_norm, `${what}.mean_norm (gauss)`, [0.15, 0.95]);
    vec3(o.bias_gauss, `${what}.bias_gauss`, [-1.3, 1.3]);
    f64(o.residuals_px4, `${what}.residuals_px4`, n);
    num(o.cost_px4, `${what}.cost_px4`, [0, Infinity]);
    // Normalised: the points' norms are ≈ 1, never to be divided again.
    o.point_norms.forEach((v, k) => num(v, `${what}.point_norms[${k}]`, [0.5, 1.5]));
  } else {
    for (const key of ['mean_norm', 'bias_gauss', 'residuals_px4', 'cost_px4']) assert.equal(o[key], null, `${what}.${key}`);
  }
}

function attitudeSeries(a, what, records) {
  f64(a.index, `${what}.index`);
  assert.equal(a.records, records, `${what}.records`);
  assert.ok(a.index.length <= records && a.index[0] === 0 && a.index[a.index.length - 1] < records, `${what}.index runs over the records`);
  assert.ok(a.index.every((k, i) => Number.isInteger(k) && (i === 0 || k > a.index[i - 1])));
  f64(a.pitch, `${what}.pitch`, a.index.length);
  f64(a.roll, `${what}.roll`, a.index.length);
  assert.ok(a.pitch.every((v) => Math.abs(v) <= Math.PI / 2 + 1e-12), `${what}.pitch in radians`);
  assert.ok(Number.isInteger(a.flagged) && a.flagged >= 0);
}

// --- the calls --------------------------------------------------------------------------
test('inspect: the course log and an attitude recording', { skip }, async () => {
  if (!ready()) return;
  const { inspect } = await module();
  const info = inspect(course('e_acc1_A.bin'), 1000);
  assert.equal(info.format, 'MWLOGV01');
  assert.equal(info.fields, 6);
  assert.equal(info.value_type, 'single');
  assert.equal(info.records, 18353);
  assert.ok(isNum(info.wall_clock_s));
  assert.equal(info.has_timestamps, false);
  assert.equal(info.first_timestamp_us, null);
  assert.equal(info.variable, null);
  assert.equal(info.kind, 'acc');
  num(info.mean_norm, 'mean_norm (m/s²)', [9.5, 10.1]);
  assert.equal(info.logged_points.length, 10);
  for (const p of info.logged_points) {
    assert.ok(Number.isInteger(p.index));
    vec3(p.value, 'logged point');
  }
  info.warnings.forEach((w, i) => note(w, `warnings[${i}]`));
  assert.ok(info.series.index.length <= 1000 && info.series.rows.length === 3);
  assert.ok(info.series.rows.every((r) => r.length === info.series.index.length));
  assert.deepEqual(Array.from(info.series.marks), info.logged_points.map((p) => p.index));
  f64(info.series.index, 'series.index');
  const mat = inspect(course('accdata.mat'));
  assert.equal(mat.format, 'MAT');
  assert.equal(mat.variable, 'acc');
  assert.equal(mat.records, 1501);
});

test('inspect, fitAcc, fitMag: a PX4 ULog, its topic for each sensor', { skip: !built }, async () => {
  if (!built) return missing('web/pkg is not built (make wasm)');
  const bytes = new Uint8Array(readFileSync(join(repo, 'crates/imucal/tests/fixtures/ulog-reference.ulg')));
  // The first visit's module names the build that reads flight logs (the worker then loads it).
  const first = await module();
  for (const sensor of ['acc', 'mag']) {
    const e = throws(() => first.inspect(bytes, 1000, sensor), `the first module given a ULog (${sensor})`);
    assert.equal(e.code, 'input.reader_not_included');
    assert.equal(e.params.format, 'PX4 ULog');
    assert.match(e.zh, /第二个模块/);
  }
  const { inspect, fitAcc, fitMag } = await logsModule();
  const acc = inspect(bytes, 1000);
  assert.equal(acc.format, 'ULOG');
  assert.equal(acc.ulog.topic, 'sensor_accel');
  const info = inspect(bytes, 1000, 'mag');
  const u = info.ulog;
  assert.equal(u.topic, 'sensor_mag');
  assert.equal(u.instance, 0);
  assert.deepEqual(u.other_instances, [1]);
  assert.equal(u.calibrated, false);
  assert.deepEqual(u.fields, ['x', 'y', 'z']);
  num(u.rate_hz, 'ulog.rate_hz (every third 10 ms step)', [33, 34]);
  assert.equal(u.parameters.CAL_MAG0_XOFF, 0.05);
  assert.deepEqual(u.calibration, {});
  assert.equal(u.calibration_instance, null);
  assert.equal(u.dropouts, 1);
  assert.deepEqual(u.topics.find(([t]) => t === 'sensor_accel'), ['sensor_accel', 60]);
  note(u.note, 'ulog.note');
  u.notes.forEach((w, i) => note(w, `ulog.notes[${i}]`));
  assert.equal(info.has_timestamps, true);
  assert.equal(fitAcc(bytes, { points: 'as_is' }).warnings[0].code, 'ulog.topic');
  const mag = fitMag(bytes, {});
  assert.equal(mag.warnings[0].code, 'ulog.topic');
  assert.equal(mag.report.points, 10);
  assert.equal(u.sensor, 'mag');
  // An ArduPilot DataFlash log: the same shape, topic "IMU" or "MAG".
  const df = new Uint8Array(readFileSync(join(repo, 'crates/imucal/tests/fixtures/dataflash-reference.bin')));
  assert.equal(throws(() => first.fitAcc(df, {}), 'the first module given a DataFlash log').params.format, 'ArduPilot DataFlash');
  const imu = inspect(df, 1000);
  assert.equal(imu.format, 'DATAFLASH');
  assert.deepEqual([imu.ulog.topic, imu.ulog.sensor, imu.ulog.instance, imu.fields], ['IMU', 'acc', 0, 6]);
  assert.equal(imu.ulog.calibration.CAL_ACC0_XOFF, 0.12);
  const compass = inspect(df, 1000, 'mag');
  assert.deepEqual([compass.ulog.topic, compass.ulog.sensor], ['MAG', 'mag']);
  num(compass.mean_norm, 'MAG mean norm (gauss)', [0.3, 0.7]);
});

test('fitAcc: the basic experiment, every model', { skip }, async () => {
  if (!ready()) return;
  const { fitAcc, calibration } = await module();
  const seen = [];
  const o = fitAcc(course('e_acc1_A.bin'), { cal: calibration(ACC_CAL) }, (it) => seen.push(it) && true);
  outcome(o, 'fitAcc', { target: 9.8, n: 10 });
  assert.equal(seen.length, o.report.iterations);
  vec3(o.report.scale, 'K', [0.98, 1.0]);
  [0.991169, 0.997422, 0.994741].forEach((k, i) => assert.ok(Math.abs(o.report.scale[i] - k) < 1e-6));
  o.report.scale_sigma.forEach((s, i) => num(s, `σ(K)[${i}]`, [0, 0.01]));
  o.report.bias_sigma.forEach((s, i) => num(s, `σ(b)[${i}]`, [0, 0.1]));
  assert.equal(o.source, 'logged');
  o.point_norms.forEach((v) => num(v, '‖x‖ (m/s²)', [9.3, 10.3]));
  for (const model of ['seed', 'sym']) {
    const r = fitAcc(course('e_acc1_A.bin'), { cal: calibration(ACC_CAL), model });
    outcome(r, `fitAcc ${model}`, { target: 9.8, n: 10 });
    // σ(K) for every model that determines K (the "—" for sym).
    r.report.scale_sigma.forEach((s, i) => num(s, `${model} σ(K)[${i}]`, [0, 0.05]));
  }
  const g1 = fitAcc(course('AccRaw.mat'), { g: 1 });
  outcome(g1, 'fitAcc AccRaw g = 1', { target: 1, n: 10 });
  vec3(g1.report.scale, 'K at g = 1', [0.09, 0.11]);
});

test('fitMag: the design experiment, and the wrong sensor named', { skip }, async () => {
  if (!ready()) return;
  const { fitMag, fitAcc, calibration } = await module();
  const o = fitMag(course('e3_m_A.bin'), { cal: calibration(MAG_CAL) });
  outcome(o, 'fitMag', { target: 1, n: 240, mag: true });
  vec3(o.report.scale, 'K (mag)', [0.9, 1.1]);
  const wrong = fitMag(course('AccRaw.mat'));
  report(wrong.report, 'fitMag AccRaw', { target: 1, n: 10 });
  assert.equal(wrong.report.verdict.level, 'fail');
  assert.equal(wrong.report.verdict.reason.code, 'check.mag_looks_like_acc');
  num(wrong.report.verdict.reason.params.mean_norm, 'mean_norm', [9.5, 10.1]);
  const other = fitAcc(course('MagRaw.mat'), { points: 'as_is' });
  assert.equal(other.report.verdict.reason.code, 'check.acc_looks_like_mag');
});

test('compareG and attitude: the analysis experiment on the record-number axis', { skip }, async () => {
  if (!ready()) return;
  const { compareG, attitude, calibration } = await module();
  const rotation = course('accdata.mat');
  const c = compareG(course('e_acc1_A.bin'), { cal: calibration(ACC_CAL) }, rotation, { max_points: 500 });
  outcome(c.g98, 'g98', { target: 9.8, n: 10 });
  outcome(c.g1, 'g1', { target: 1, n: 10 });
  vec3(c.scale_ratio, 'K(9.8)/K(1)', [9.8 - 1e-6, 9.8 + 1e-6]);
  vec3(c.bias_difference, 'b(9.8) − b(1)', [-1e-6, 1e-6]);
  attitudeSeries(c.attitude.g98, 'attitude.g98', 1501);
  attitudeSeries(c.attitude.g1, 'attitude.g1', 1501);
  assert.ok(c.attitude.g98.index.length <= 500);
  num(c.attitude.max_pitch_difference_deg, 'max pitch difference (°)', [0, 1e-5]);
  num(c.attitude.max_roll_difference_deg, 'max roll difference (°)', [0, 1e-5]);
  assert.equal(compareG(course('e_acc1_A.bin'), { cal: calibration(ACC_CAL) }).attitude, null);
  // A sym fit applied whole to the recording.
  const { report } = c.g98;
  const a = attitude(rotation, { model: report.model, params: report.params });
  attitudeSeries(a, 'attitude', 1501);
  assert.equal(a.index.length, 1501);
  const course_sign = attitude(rotation, { model: report.model, params: report.params, course_sign: true, max_points: 100 });
  attitudeSeries(course_sign, 'attitude (course sign)', 1501);
  throws(() => attitude(rotation, { model: 'sym', params: [1, 1, 1] }), 'attitude with 3 parameters for sym');
});

test('calFields and calibration: PX4\'s names read into the request\'s typed calibration', { skip: !built }, async () => {
  if (!built) return missing('web/pkg is not built (make wasm)');
  const { calFields, calibration, defaultRequest } = await module();
  // The form's starting values: the core's default request, the solver's limits written out.
  const d = defaultRequest();
  assert.deepEqual([d.g, d.undo, d.model, d.start, d.jacobian, d.points, d.dp], [9.8, 'course', 'diag', 'given', 'analytic', 'auto', -0.001]);
  for (const k of ['max_iterations', 'tol_gradient', 'tol_step']) num(d[k], k, [0, Infinity]);
  assert.deepEqual(calFields('acc').map((f) => f.name), ['XOFF', 'YOFF', 'ZOFF', 'XSCALE', 'YSCALE', 'ZSCALE'].map((n) => `CAL_ACC0_${n}`));
  assert.deepEqual(calFields('mag').filter((f) => f.part === 'odiag').map((f) => [f.name, f.identity]), [['CAL_MAG0_XODIAG', 0], ['CAL_MAG0_YODIAG', 0], ['CAL_MAG0_ZODIAG', 0]]);
  assert.deepEqual(calibration(ACC_CAL), { acc: { off: [-0.006, -0.265, -0.136], scale: [0.992, 0.999, 0.994] }, mag: null });
  const partial = throws(() => calibration({ CAL_ACC0_XOFF: 0.1 }), 'a partial CAL_ACC0_* set');
  assert.equal(partial.code, 'px4.missing');
  assert.equal(partial.params.name, 'CAL_ACC0_YOFF');
});

test('simulate, readParams and LiveCapture', { skip: !built && 'web/pkg is not built (make wasm)' }, async () => {
  if (!built) return missing('web/pkg is not built (make wasm)');
  const { simulate, readParams, inspect } = await module();
  const { LiveCapture, course } = await liveModule();
  for (const kind of ['acc', 'mag']) {
    const s = simulate(kind, 1);
    assert.ok(s.bytes instanceof Uint8Array && s.bytes.length > 16);
    vec3(s.truth.scale, 'truth.scale', [0.9, 1.1]);
    vec3(s.truth.bias, 'truth.bias');
    const prefix = kind === 'mag' ? 'CAL_MAG0_' : 'CAL_ACC0_';
    assert.ok(Object.keys(s.truth.cal).length >= 6);
    for (const [name, v] of Object.entries(s.truth.cal)) {
      assert.ok(name.startsWith(prefix), name);
      num(v, name);
    }
    num(s.truth.magnitude, 'truth.magnitude', kind === 'mag' ? [0.2, 0.7] : [9.7, 9.9]);
  }
  const p = readParams(new TextEncoder().encode('1\t1\tCAL_ACC0_XOFF\t-0.006\t9\n'));
  assert.deepEqual(Object.keys(p), ['CAL_ACC0_XOFF']);
  const e = throws(() => readParams(simulate('acc', 1).bytes), 'readParams of a log');
  assert.equal(e.code, 'params.binary_log');
  assert.equal(e.params.format, 'MWLOGV01');
  assert.ok(!/[\u0000-\u0008]/.test(e.en), 'no raw bytes quoted');
  const bad = throws(() => inspect(new TextEncoder().encode('i,x,y,z,w\n0,1,2,3,4\n')), 'inspect of a 5-column CSV');
  assert.equal(bad.params.columns, 5);
  const zero = new Uint8Array(16 + 24 * 400);
  zero.set(new TextEncoder().encode('MWLOGV01'));
  zero.set([6, 2, 24, 0], 12);
  assert.ok(inspect(zero).warnings.some((w) => w.code === 'experiment.all_zero'));

  const live = new LiveCapture('acc');
  assert.ok(Array.isArray(live.push(new Uint8Array(0))));
  const st = live.status();
  assert.equal(st.sensor, 'acc');
  assert.equal(st.stream, null);
  assert.ok(Array.isArray(st.points) && st.done === false && st.samples === 0);
  // What the guide shows, decided by the core: nothing matched, nothing covered, a healthy link.
  assert.deepEqual(st.poses, { by_pose: Array(10).fill(null), others: [] });
  assert.deepEqual(st.coverage.reached, Array(6).fill(false));
  assert.equal(st.link_healthy, true);
  assert.equal(st.captured, 0);
  assert.equal(st.latest_acc_g, null);
  const c = course();
  assert.equal(c.poses.length, 10);
  assert.deepEqual([c.points, c.per_face], [10, 40]);
  assert.deepEqual(c.faces.map((f) => f.face), ['+x', '-x', '+y', '-y', '+z', '-z']);
  assert.deepEqual(c.faces[5].direction, [0, 0, -1]);
  assert.ok(live.heartbeat() instanceof Uint8Array && live.requestStream(100) instanceof Uint8Array);
  const log = live.log();
  assert.ok(log instanceof Uint8Array);
  assert.equal(new TextDecoder().decode(log.subarray(0, 8)), 'MWLOGV01');
  // The board's unset clock, as `calib capture` writes it (never 0).
  assert.equal(new DataView(log.buffer, log.byteOffset).getUint32(8, true), 946699690);
  const unknown = throws(() => new LiveCapture('baro'), 'LiveCapture of an unknown sensor');
  assert.equal(unknown.code, 'live.unknown_sensor');
  assert.match(unknown.zh, /未知的传感器/);

  // The board's parameters: a PX4-like board's PARAM_VALUEs (pymavlink's fixture).
  assert.equal(live.status().board, null, 'no board before its HEARTBEAT');
  assert.ok(live.startParams(0) instanceof Uint8Array);
  const stream = new Uint8Array(readFileSync(join(repo, 'crates/imucal/tests/fixtures/mavlink-params-bytewise.bin')));
  live.push(stream);
  const polled = live.poll(10);
  assert.ok(polled instanceof Uint8Array && polled.length > 0, 'the deferred AUTOPILOT_VERSION request and list go out with poll');
  const b = live.status().board;
  note(b.note, 'board.note');
  assert.equal(b.encoding, 'bytewise', "pymavlink's PX4-like board sends integers byte-wise");
  assert.equal(b.write, null);
  const text = live.paramsText();
  const line = text.split('\n').find((l) => /^1\t1\t\S+\t\S+\t9$/.test(l));
  assert.ok(line, `a REAL32 parameter in the board's .params: ${text}`);
  const name = line.split('\t')[2];
  const plan = live.writePlan([name], new Float64Array([0.25]));
  assert.equal(plan.length, 1);
  assert.equal(plan[0].name, name);
  num(plan[0].old, 'plan.old');
  assert.equal(plan[0].new, 0.25);
  assert.equal(plan[0].param_type, 9);
  assert.equal(throws(() => live.writePlan(['NOT_ON_BOARD'], new Float64Array([1])), 'writePlan of an unknown name').code, 'board.unknown_param');
  assert.ok(live.beginWrite([name], new Float64Array([0.25]), 20) instanceof Uint8Array);
  assert.equal(throws(() => live.beginWrite([name], new Float64Array([0.25]), 21), 'a second write while one runs').code, 'board.busy');
  live.stopWrite();
  const w = live.status().board.write;
  assert.deepEqual([w.written, w.not_written, w.finished, w.complete], [[], [name], true, false]);
  assert.deepEqual(w.items, [[name, { state: 'unconfirmed', tries: 1 }]]);
  note(w.note, 'write.note');
  assert.equal(w.note.code, 'board.write_stopped');
  const file = lab.paramsText(['CAL_ACC0_XOFF'], new Float64Array([-0.016807]));
  assert.match(file, /\n1\t1\tCAL_ACC0_XOFF\t-0.016807\t9\n$/);
});
