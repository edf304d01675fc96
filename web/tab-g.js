// @ts-check
// Tab 2, the analysis experiment: the same points fitted with g = 9.8 and g = 1 side by
// side, and the attitude of a slow rotation under both calibrations.

import { t } from './i18n.js';
import * as figures from './figures.js';
import { $, AXES, el, row, td, fmt, fmtCost, plotError } from './dom.js';
import { state } from './state.js';

export function renderG() {
  const table = $('g-table');
  table.textContent = '';
  const out = state.res.g;
  if (!out) return;
  const a = out.g98.report;
  const b = out.g1.report;
  table.append(el('thead', {}, row([t('g.quantity'), 'g = 9.8', 'g = 1', t('g.ratio'), t('g.diff')], true)));
  const tb = el('tbody');
  for (let i = 0; i < 3; i++) {
    tb.append(row([el('th', { scope: 'row', text: `K_${AXES[i]}` }), td(fmt(a.scale[i]), `g98-K${i}`), td(fmt(b.scale[i]), `g1-K${i}`), td(fmt(out.scale_ratio[i]), `ratio-K${i}`), td('')]));
  }
  for (let i = 0; i < 3; i++) {
    tb.append(row([el('th', { scope: 'row', text: `b_${AXES[i]} (m/s²)` }), td(fmt(a.bias[i]), `g98-b${i}`), td(fmt(b.bias[i]), `g1-b${i}`), td(''), td(Number(out.bias_difference[i]).toExponential(2), `diff-b${i}`)]));
  }
  tb.append(row([el('th', { scope: 'row', text: t('res.cost_before') }), td(fmtCost(a.cost_before), 'g98-cost_before'), td(fmtCost(b.cost_before), 'g1-cost_before'), td(''), td('')]));
  tb.append(row([el('th', { scope: 'row', text: t('res.cost_after') }), td(fmtCost(a.cost_after), 'g98-cost_after'), td(fmtCost(b.cost_after), 'g1-cost_after'), td(''), td('')]));
  tb.append(row([el('th', { scope: 'row', text: t('res.iterations') }), td(String(a.iterations)), td(String(b.iterations)), td(''), td('')]));
  table.append(tb);
  table.dataset.file = state.files.acc?.name ?? '';
}

/** The attitude recording's name, or that the acc log serves as one. */
export function renderAttSource() {
  const f = state.files.att;
  $('name-att').value = f ? f.name : `– ${t('att.using_acc')}`;
}

/** Pitch and roll of the attitude recording under both fits, and how far apart they are. */
export function renderAtt() {
  renderAttSource();
  const out = state.res.g;
  const att = out?.attitude;
  const canvas = $('plot-att');
  const diff = $('att-diff');
  if (!att) {
    figures.clear(canvas);
    diff.textContent = '';
    return;
  }
  const p = att.max_pitch_difference_deg;
  const r = att.max_roll_difference_deg;
  diff.textContent = t(Math.max(p, r) < 0.01 ? 'att.diff' : 'att.diff_big', { p: p.toExponential(2), r: r.toExponential(2), n: att.g98.records });
  diff.dataset.maxdiff = String(Math.max(p, r));
  diff.dataset.records = String(att.g98.records);
  diff.dataset.source = out.attSource === 'att' ? state.files.att?.name ?? '' : state.files.acc?.name ?? '';
  const { g98, g1 } = att;
  figures.attitude(canvas, { pitch: g98.pitch, roll: g98.roll, pitchG1: g1.pitch, rollG1: g1.roll, index: g98.index }, plotError('att'));
}
