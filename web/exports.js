// @ts-check
// The texts a fit result is downloaded as, each written by the module (the same text as
// `calib`'s): PX4 parameters for QGroundControl, MATLAB lines in the course script's form,
// the per-point CSV of `calib fit --per-point`, and the whole result as JSON.

import { paramsText as paramsFile, perPointCsv, matlabText as matlabLines } from './pkg/imucal_wasm.js';

/** @typedef {import('./pkg/imucal_wasm.js').Outcome} Outcome */
/** @typedef {'params' | 'matlab' | 'csv' | 'json'} ExportFormat */

/**
 * The QGroundControl `.params` file of the result's `px4_params`: each value the float32 a
 * board stores, in its shortest decimal.
 * @param {Outcome} result
 */
export function paramsText(result) {
  const p = result.px4_params;
  // A failing fit carries no parameters, and the reason instead.
  if (!p.length && result.px4_unwritable) throw result.px4_unwritable;
  return paramsFile(p.map(([name]) => name), Float64Array.from(p, ([, value]) => value));
}

/**
 * `K{suffix} = …; b{suffix} = …;` as the course script writes them.
 * @param {Outcome} result
 * @param {string} suffix
 */
export function matlabText(result, suffix) {
  return matlabLines(result.report, suffix);
}

/**
 * Each point: its record, x, y, z, ‖x‖ and the residuals before and after (and PX4's).
 * @param {Outcome} result
 */
export function csvText(result) {
  const r = result.report;
  const px4 = result.residuals_px4 ?? undefined;
  return perPointCsv(Float64Array.from(result.indices), result.points, result.point_norms, r.residuals_before, r.residuals_after, px4);
}

/**
 * The whole result, typed arrays as plain arrays: the shape `calib fit --json` prints.
 * @param {Outcome} result
 */
export function jsonText(result) {
  return JSON.stringify(result, (k, v) => (ArrayBuffer.isView(v) ? Array.from(/** @type {Float64Array} */ (v)) : v), 1);
}

/**
 * The text of `format` for a result of `exp`.
 * @param {Outcome} result
 * @param {'acc' | 'mag'} exp
 * @param {ExportFormat} format
 */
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
