// @ts-check
// Tab 1, the accelerometer (basic experiment): the fit card, the feature points, the figures.

import { $, el, row, td, fmt } from './dom.js';
import { renderFit } from './results.js';

/** @typedef {import('./pkg/imucal_wasm.js').Outcome} Outcome */

export function renderAcc() {
  const out = renderFit('acc');
  if (out) renderPoints(out.result);
}

/**
 * The fitted points as the core gives them: flat x, y, z (after the undo) and their norms.
 * @param {Outcome} res
 */
function renderPoints(res) {
  const table = $('points-acc');
  table.textContent = '';
  $('npoints-acc').value = String(res.report.points);
  const pts = res.points;
  if (!pts) return;
  table.append(el('thead', {}, row(['#', 'x (m/s²)', 'y (m/s²)', 'z (m/s²)', '‖x‖ (m/s²)'], true)));
  const tb = el('tbody');
  const shown = Math.min(200, res.point_norms.length);
  for (let i = 0; i < shown; i++) {
    const cells = [String(i + 1), ...[0, 1, 2].map((a) => td(fmt(pts[3 * i + a], 4), `p${i}-${a}`)), td(fmt(res.point_norms[i], 4), `p${i}-norm`)];
    tb.append(row(cells));
  }
  table.append(tb);
}
