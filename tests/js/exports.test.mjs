// The download texts of a fit result (web/exports.js): their exact forms, and, with the
// page's module built (web/pkg), that what is written reads back through the lab's own
// .params reader to the float32 values PX4 would store, and that the MATLAB lines hold the
// fitted numbers. Run with `node --test tests/js/` after `make wasm`.

import test from 'node:test';
import assert from 'node:assert/strict';
import { existsSync, readFileSync } from 'node:fs';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { csvText, exportText, matlabText, paramsText } from '../../web/exports.js';

const repo = resolve(dirname(fileURLToPath(import.meta.url)), '../..');
const pkg = join(repo, 'web/pkg');
const courseDir = resolve(process.env.COURSE_DATA || join(repo, '../shared/course-data'));

/** A result shaped like fitAcc's, for the course's published accelerometer calibration. */
function courseResult(model = 'diag') {
  const scale = [0.9912, 0.9974, 0.9947];
  const bias = [0.0168, 0.2691, 0.1253];
  const names = ['XOFF', 'YOFF', 'ZOFF', 'XSCALE', 'YSCALE', 'ZSCALE'].map((n) => `CAL_ACC0_${n}`);
  const params = model === 'diag' ? [...scale, ...bias] : [1, 1, 1, 0.5, 0, 0, ...bias];
  return {
    px4_params: names.map((n, i) => [n, i < 3 ? -bias[i] : scale[i - 3]]),
    indices: [7, 9, 12],
    points: new Float64Array([1, 2, 3, 4, 5, 6, 7, 8, 9]),
    point_norms: new Float64Array([3.7, 8.8, 13.9]),
    residuals_px4: null,
    report: {
      model,
      params,
      scale,
      bias,
      matrix: [
        [1, 0.5, 0],
        [0.5, 1, 0],
        [0, 0, 1],
      ],
      residuals_before: new Float64Array([0.25, -0.5, 1e-7]),
      residuals_after: new Float64Array([0.001, -0.002, 0]),
    },
  };
}

const built = existsSync(join(pkg, 'imucal_wasm_bg.wasm'));
const course = existsSync(join(courseDir, 'e_acc1_A.bin'));
let lab = null;
/** The module, initialised once (exports.js's .params text is the module's). */
async function module() {
  if (!lab) {
    lab = await import(join(pkg, 'imucal_wasm.js'));
    lab.initSync({ module: readFileSync(join(pkg, 'imucal_wasm_bg.wasm')) });
  }
  return lab;
}
const needsModule = { skip: !built && 'web/pkg is not built (make wasm)' };

test('float32 values are written in the shortest form that reads back to the same float32', needsModule, async () => {
  const m = await module();
  const written = (v) => m.paramsText(['P'], new Float64Array([v])).split('\n')[3].split('\t')[3];
  let state = 12345;
  const next = () => ((state = (Math.imul(state, 1103515245) + 12345) >>> 0) / 2 ** 32 - 0.5) * 10 ** ((state % 13) - 6);
  for (let i = 0; i < 2000; i++) {
    const v = next();
    const text = written(v);
    assert.equal(Math.fround(Number(text)), Math.fround(v), `${v} → ${text}`);
    const digits = Number(text).toExponential().replace(/e.*$/, '').replace(/[-.]/g, '').length;
    if (digits > 1) {
      const shorter = Math.fround(v).toPrecision(digits - 1);
      assert.notEqual(Math.fround(Number(shorter)), Math.fround(v), `${text} is not the shortest (${shorter})`);
    }
  }
  assert.equal(written(0.9947), '0.9947');
  assert.equal(written(-0.0168), '-0.0168');
  assert.equal(written(0), '0');
});

test('.params lines have QGroundControl form: vehicle, component, name, value, type 9', needsModule, async () => {
  await module();
  const text = paramsText(courseResult());
  const lines = text.split('\n');
  assert.equal(lines[0], '# Onboard parameters for Vehicle 1');
  assert.equal(lines[2], '# Vehicle-Id Component-Id Name Value Type');
  // In the result's order (XOFF, YOFF, ZOFF, XSCALE, …).
  assert.equal(lines[3], '1\t1\tCAL_ACC0_XOFF\t-0.0168\t9');
  assert.equal(lines[8], '1\t1\tCAL_ACC0_ZSCALE\t0.9947\t9');
  assert.equal(lines.length, 10);
  assert.equal(lines[9], '', 'the file ends with a newline');
});

test('MATLAB lines: diag(...) for the diag model, the full matrix otherwise, six decimals', needsModule, async () => {
  await module();
  assert.equal(matlabText(courseResult(), 'a'), 'Ka = diag([0.991200 0.997400 0.994700]);\nba = [0.016800; 0.269100; 0.125300];\n');
  const sym = courseResult('sym');
  const full = matlabText(sym, 'm');
  assert.ok(full.startsWith('Km = [1.000000 0.500000 0.000000; 0.500000 1.000000 0.000000; 0.000000 0.000000 1.000000];\n'), full);
  assert.ok(full.endsWith('bm = [0.016800; 0.269100; 0.125300];\n'), full);
  assert.equal(exportText(courseResult(), 'mag', 'matlab').slice(0, 2), 'Km');
});

test("the per-point CSV is calib fit --per-point's: record, point, norm, residuals (and PX4's)", needsModule, async () => {
  await module();
  const r = courseResult();
  assert.equal(
    csvText(r),
    'index,x,y,z,norm,residual_before,residual_after\n7,1,2,3,3.7,0.25,0.001\n9,4,5,6,8.8,-0.5,-0.002\n12,7,8,9,13.9,0.0000001,0\n',
  );
  r.residuals_px4 = new Float64Array([0.1, 0.2, 0.3]);
  assert.equal(csvText(r).split('\n')[0], 'index,x,y,z,norm,residual_before,residual_after,residual_px4');
  assert.equal(csvText(r).split('\n')[2], '9,4,5,6,8.8,-0.5,-0.002,0.2');
});

test('JSON holds typed arrays as plain arrays', () => {
  const back = JSON.parse(exportText(courseResult(), 'acc', 'json'));
  assert.deepEqual(back.report.residuals_after, [0.001, -0.002, 0]);
  assert.deepEqual(back.points.slice(0, 3), [1, 2, 3]);
});

test('a fit of the course log exports .params that the lab reads back as PX4 float32s', needsModule, async () => {
  assert.ok(course, `the course data are needed: ${courseDir}`);
  const lab = await module();
  const bytes = new Uint8Array(readFileSync(join(courseDir, 'e_acc1_A.bin')));
  const cal = { CAL_ACC0_XOFF: -0.006, CAL_ACC0_YOFF: -0.265, CAL_ACC0_ZOFF: -0.136, CAL_ACC0_XSCALE: 0.992, CAL_ACC0_YSCALE: 0.999, CAL_ACC0_ZSCALE: 0.994 };
  const result = lab.fitAcc(bytes, { g: 9.8, cal: lab.calibration(cal) });
  assert.equal(result.px4_params.length, 6);
  const read = lab.readParams(new TextEncoder().encode(paramsText(result)));
  const values = read instanceof Map ? Object.fromEntries(read) : read;
  for (const [name, value] of result.px4_params) assert.equal(Math.fround(values[name]), Math.fround(value), name);
  // The course's published K (to four decimals) in the MATLAB text.
  const m = /Ka = diag\(\[([^\]]*)\]\);\nba = \[([^\]]*)\];/.exec(matlabText(result, 'a'));
  assert.ok(m, 'MATLAB text has Ka and ba');
  assert.deepEqual(m[1].split(' ').map((x) => Number(Number(x).toFixed(4))), [0.9912, 0.9974, 0.9947]);
  const b = m[2].split('; ').map(Number);
  result.report.bias.forEach((x, i) => assert.ok(Math.abs(b[i] - x) <= 5e-7, `b${i}`));
});
