// The exercise module's contract (web/pkg-exercise, `make wasm`): `exercise()` run on each
// built-in exercise, every field the page reads checked against the shapes documented in
// crates/imucal-exercise-wasm/src/lib.rs; the students' .bin pinned to the FNV-1a values of
// the native tests (crates/imucal/tests/exercise.rs), so the built module gives every student
// the bytes `calib exercise data` writes; and a bad exercise's error naming its field.

import test from 'node:test';
import assert from 'node:assert/strict';
import { existsSync, readFileSync } from 'node:fs';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';

const repo = resolve(dirname(fileURLToPath(import.meta.url)), '../..');
const pkg = join(repo, 'web/pkg-exercise');
const built = existsSync(join(pkg, 'imucal_exercise_wasm_bg.wasm'));
if (!built) {
  const msg = 'EXERCISE CONTRACT NOT CHECKED: web/pkg-exercise is not built (make wasm)';
  if (process.env.CI) throw new Error(msg);
  console.error(`\n*** ${msg} ***\n`);
}
const skip = !built && 'module missing (see stderr)';

let mod = null;
async function lab() {
  if (!mod) {
    mod = await import(join(pkg, 'imucal_exercise_wasm.js'));
    mod.initSync({ module: readFileSync(join(pkg, 'imucal_exercise_wasm_bg.wasm')) });
  }
  return mod;
}

const spec = (id) => JSON.parse(readFileSync(join(repo, 'web/exercises', `${id}.json`), 'utf8'));
const fnv1a = (bytes) => {
  let h = 0xcbf29ce484222325n;
  for (const b of bytes) h = ((h ^ BigInt(b)) * 0x100000001b3n) & 0xffffffffffffffffn;
  return h;
};
const bilingual = (v, what) => assert.ok(typeof v.en === 'string' && v.en && typeof v.zh === 'string' && v.zh, `${what}: {en, zh}`);
const note = (n, what) => {
  assert.ok(typeof n.code === 'string' && n.code, `${what}.code`);
  bilingual(n, what);
  assert.equal(typeof n.params, 'object', `${what}.params`);
};

test('every built-in exercise reads, makes the pinned data and grades in the documented shapes', { skip }, async () => {
  const { exercise } = await lab();
  // (exercise, .bin length, FNV-1a of the .bin), as pinned natively and in wasm32.
  const pinned = { 'acc-basic': [240016, 0xc4d5481bb81101f5n], 'acc-g': [240016, 0xfb677eeef18def06n], 'mag-design': [2896, 0xcf4c775edb4e1a27n], 'gyro-basic': [523265, 0x7265e396a958ca98n] };
  for (const id of Object.keys(pinned)) {
    const out = exercise(spec(id), ' 2024001 ', null);
    const e = out.exercise;
    assert.equal(e.id, id);
    bilingual(e.title, 'title');
    bilingual(e.statement, 'statement');
    assert.ok(['acc-basic', 'acc-g', 'mag-design', 'gyro-basic'].includes(e.experiment));
    assert.equal(e.data.source, 'simulator');
    assert.ok(['course', 'px4'].includes(e.undo));
    for (const q of e.quantities) {
      assert.equal(typeof q.name, 'string');
      assert.ok(q.tolerance > 0);
      assert.ok(q.record === null || Number.isInteger(q.record));
    }
    e.hints.forEach((h, i) => bilingual(h, `hints[${i}]`));
    assert.equal(e.origin, null);
    const d = out.data;
    assert.deepEqual([d.exercise, d.student], [id, '2024001']);
    assert.match(d.seed, /^[0-9a-f]{16}$/);
    assert.ok(d.bin instanceof Uint8Array);
    assert.deepEqual([d.bin.length, fnv1a(d.bin)], pinned[id], `${id}: the .bin's bytes`);
    if (id === 'gyro-basic') {
      // The whole IMU's session: raw readings as a table, no CAL_* and no .params.
      assert.deepEqual([d.extension, d.params, d.cal, d.truth], ['csv', '', [], null]);
      assert.ok(d.imu_truth.gyro.scale.every(Number.isFinite));
    } else {
      assert.equal(d.extension, 'bin');
      assert.match(d.params, /^# Onboard parameters for Vehicle 1\n/);
      assert.ok(Array.isArray(d.cal) && d.cal.every(([n, v]) => /^CAL_(ACC|MAG)0_/.test(n) && Number.isFinite(v)));
    }
    assert.equal(out.grade, null);
    const g = exercise(spec(id), '2024001', { [e.quantities[0].name]: '1e9' }).grade;
    assert.deepEqual([g.exercise, g.student, g.score, g.total], [id, '2024001', 0, e.quantities.length]);
    for (const v of g.answers) {
      assert.equal(typeof v.quantity, 'string');
      assert.equal(typeof v.text, 'string');
      assert.ok(v.value === null || Number.isFinite(v.value));
      assert.ok(Number.isFinite(v.expected) && v.tolerance > 0 && typeof v.correct === 'boolean');
      assert.ok(v.cause === null || ['sign', 'swapped', 'g_one', 'g_nine', 'gauss', 'not_undone', 'course_sign', 'radians', 'degrees', 'acc_not_calibrated'].includes(v.cause));
      note(v.note, `${id} ${v.quantity}`);
    }
    assert.equal(g.answers[0].value, 1e9);
    assert.equal(g.answers[1].note.code, 'exercise.no_answer');
  }
  // Without a student the exercise is only read.
  const only = exercise(spec('acc-basic'), '', null);
  assert.deepEqual([only.exercise.id, only.data, only.grade], ['acc-basic', null, null]);
});

test('a bad exercise throws a Note naming the field', { skip }, async () => {
  const { exercise } = await lab();
  const bad = spec('acc-g');
  delete bad.quantities[12].record;
  assert.throws(() => exercise(bad, '1', null), (e) => e.code === 'exercise.missing_field' && e.params.field === 'quantities[12].record' && /quantities\[12\]\.record/.test(e.en) && /quantities\[12\]\.record/.test(e.zh));
  assert.throws(() => exercise({ ...spec('acc-basic'), origin: '*' }, '1', null), (e) => e.code === 'exercise.bad_value' && e.params.field === 'origin');
  // White space is no student: the exercise is only read, not graded.
  assert.equal(exercise(spec('acc-basic'), '   ', {}).grade, null);
  const course = { ...spec('acc-basic'), data: { source: 'course', file: 'e_acc1_A.bin', cal: { CAL_ACC0_XOFF: -0.006 } } };
  assert.throws(() => exercise(course, '1', null), (e) => e.code === 'exercise.course_file_needed' && e.params.file === 'e_acc1_A.bin');
});

test('exerciseText gives the canonical file text, or the problem naming the field; experiments gives the choices', { skip }, async () => {
  const { exerciseText, experiments } = await lab();
  for (const id of ['acc-basic', 'acc-g', 'mag-design', 'gyro-basic']) {
    assert.equal(exerciseText(spec(id)), readFileSync(join(repo, 'web/exercises', `${id}.json`), 'utf8'), `${id}: the built-in file's bytes`);
  }
  const bad = spec('acc-basic');
  bad.quantities[0].tolerance = -1;
  assert.throws(() => exerciseText(bad), (e) => e.code === 'exercise.bad_value' && e.params.field === 'quantities[0].tolerance' && /quantities\[0\]\.tolerance/.test(e.zh));
  const all = experiments();
  assert.deepEqual(all.map(([id]) => id), ['acc-basic', 'acc-g', 'mag-design', 'gyro-basic']);
  assert.deepEqual(all[3][1], ['bg_x', 'bg_y', 'bg_z', 'Kg_x', 'Kg_y', 'Kg_z']);
  assert.ok(all.every(([, names]) => names.length && names.every((n) => typeof n === 'string')));
});

test("exerciseRecording checks the student's own recording and grades it in the documented shapes", { skip }, async () => {
  const { exerciseRecording } = await lab();
  const fixtures = join(repo, 'crates/imucal/tests/fixtures');
  const own = JSON.parse(readFileSync(join(fixtures, 'exercise-recording.json'), 'utf8'));
  const bin = readFileSync(join(fixtures, 'catalogue/recording-10-poses.bin'));
  const params = readFileSync(join(fixtures, 'catalogue/recording-cal.params'));
  const out = exerciseRecording(own, '2024001', { K_x: '1' }, bin, params);
  const r = out.recording;
  assert.match(r.sha256, /^[0-9a-f]{64}$/);
  assert.deepEqual([r.bytes, r.records, r.passed, r.total, r.accepted, r.reason], [bin.length, 1000, 7, 7, true, null]);
  assert.deepEqual(r.findings.map((f) => [f.number, f.rule]), [[1, 'layout'], [2, 'points'], [3, 'point_means'], [4, 'distinct'], [5, 'stillness'], [6, 'faces'], [7, 'params']]);
  for (const f of r.findings) {
    bilingual(f.name, f.rule);
    note(f.note, f.rule);
    assert.ok(['at_least', 'at_most', 'exactly'].includes(f.bound) && Number.isFinite(f.limit) && Number.isFinite(f.measured) && typeof f.unit === 'string', f.rule);
  }
  assert.ok(out.data.bin instanceof Uint8Array && out.data.bin.length === bin.length);
  assert.equal(out.data.cal.length, 6);
  assert.deepEqual([out.grade.score, out.grade.total, out.grade.answers[1].note.code], [0, 7, 'exercise.no_answer']);
  // Without the .params the params rule fails, naming what is needed; a cut file throws.
  const none = exerciseRecording(own, '2024001', null, bin, undefined).recording;
  assert.deepEqual([none.accepted, none.reason.code, none.findings[6].measured], [false, 'recording.no_params', 0]);
  assert.throws(() => exerciseRecording(own, '1', null, bin.subarray(0, bin.length - 7), params), (e) => e.code === 'exercise.truncated_recording' && /ends inside a record/.test(e.en));
});
