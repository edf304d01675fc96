// The texts a fit result is downloaded as: PX4 parameters for QGroundControl (written by the
// module, the one writer of that text), MATLAB lines in the course script's form, the
// residuals as CSV, the whole result as JSON. The last three are plain formatting of
// numbers the result already holds, done here rather than in the module.

import { paramsText as paramsFile } from './pkg/imucal_wasm.js';

/**
 * The QGroundControl `.params` file of the result's `px4_params` ([[name, value], …]), as
 * the core writes it (`paramsText`: each value the float32 a board stores, in its shortest
 * decimal), the same text as `calib` and the page's board downloads.
 */
export function paramsText(result) {
  const p = result.px4_params ?? [];
  return paramsFile(p.map(([name]) => name), Float64Array.from(p, ([, value]) => value));
}

/**
 * The course script's form of the fitted model, `K{suffix} = diag([...]); b{suffix} = [...];`
 * (`b` a column; suffix "a" for the accelerometer, "m" for the magnetometer), with the full
 * matrix instead of `diag(...)` for the models that have one. The bias is the fit's `b` in
 * `K (x + b)`. Six decimals, as the course prints them.
 */
export function matlabText(result, suffix) {
  const r = result.report;
  const list = (v) => Array.from(v, (x) => Number(x).toFixed(6)).join(' ');
  const k = r.model === 'diag' ? `diag([${list(r.scale)}])` : `[${r.matrix.map(list).join('; ')}]`;
  const b = Array.from(r.bias, (x) => Number(x).toFixed(6)).join('; ');
  return `K${suffix} = ${k};\nb${suffix} = [${b}];\n`;
}

/** The residuals per point: `point,before,after[,px4]`. */
export function csvText(result) {
  const before = result.report.residuals_before ?? [];
  const after = result.report.residuals_after ?? [];
  const px4 = result.residuals_px4;
  const lines = [px4 ? 'point,before,after,px4' : 'point,before,after'];
  const n = Math.min(before.length, after.length);
  for (let k = 0; k < n; k++) lines.push(`${k + 1},${before[k]},${after[k]}${px4 && k < px4.length ? `,${px4[k]}` : ''}`);
  return lines.join('\n') + '\n';
}

/** The whole result, typed arrays as plain arrays. */
export function jsonText(result) {
  return JSON.stringify(result, (k, v) => (ArrayBuffer.isView(v) ? Array.from(v) : v), 1);
}

/** The text of `format` ('params' | 'matlab' | 'csv' | 'json') for a result of `exp`. */
export function exportText(result, exp, format) {
  switch (format) {
    case 'params':
      return paramsText(result);
    case 'matlab':
      return matlabText(result, exp === 'mag' ? 'm' : 'a');
    case 'csv':
      return csvText(result);
    default:
      return jsonText(result);
  }
}
