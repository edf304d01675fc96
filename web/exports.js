// The texts a fit result is downloaded as: PX4 parameters for QGroundControl, MATLAB lines
// in the course script's form, the residuals as CSV, the whole result as JSON. Plain
// formatting of numbers the result already holds, so it is done here rather than in the
// module (whose float formatting and argument decoding for it cost 5 KB gzipped).

/** `v` as the float32 PX4 stores, in the shortest decimal form that reads back to it. */
export function float32Text(v) {
  const f = Math.fround(v);
  if (!Number.isFinite(f)) return String(f);
  for (let digits = 1; digits < 9; digits++) {
    const s = f.toPrecision(digits);
    if (Math.fround(Number(s)) === f) return String(Number(s));
  }
  return String(Number(f.toPrecision(9)));
}

/**
 * QGroundControl `.params` lines (vehicle 1, component 1, tab-separated, type 9 =
 * MAV_PARAM_TYPE_REAL32) for the result's `px4_params` ([[name, value], …]).
 */
export function paramsText(result) {
  const lines = ['# Onboard parameters for Vehicle 1', '# Vehicle-Id\tComponent-Id\tName\tValue\tType'];
  for (const [name, value] of result.px4_params ?? []) lines.push(`1\t1\t${name}\t${float32Text(value)}\t9`);
  return lines.join('\n') + '\n';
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
