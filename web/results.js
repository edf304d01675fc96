// @ts-check
// A fit's result card, the same for the accelerometer and the magnetometer: the verdict,
// K and b with their σ, the matrix, the facts, what could not be identified, warnings, every
// parameter, the simulator's truth; and the downloads. Numbers come from the core as they
// are; this file only formats and lays them out.

import { t, pick, both } from './i18n.js';
import * as figures from './figures.js';
import { $, AXES, el, row, td, fmt, fmtCost, bilingual, setMsg, download, plotError } from './dom.js';
import { state } from './state.js';
import { exportText } from './exports.js';

/** @typedef {import('./state.js').FitResult} FitResult */
/** @typedef {import('./pkg/imucal_wasm.js').Termination} Termination */
/** @typedef {import('./exports.js').ExportFormat} ExportFormat */

/** @param {'acc' | 'mag'} exp */
function unitsFor(exp) {
  return exp === 'mag'
    ? { b: t('res.normalised'), resid: t('res.normalised'), cost: `${t('res.normalised')}²` }
    : { b: 'm/s²', resid: 'm/s²', cost: '(m/s²)²' };
}

/**
 * Renders the result card of `exp`; returns its result, or null.
 * @param {'acc' | 'mag'} exp
 * @returns {FitResult | null}
 */
export function renderFit(exp) {
  const body = $(`body-${exp}`);
  const out = state.res[exp];
  body.textContent = '';
  const canvases = exp === 'mag' ? ['plot-mag-resid', 'plot-mag-index', 'plot-mag-sphere'] : ['plot-acc-resid', 'plot-acc-index'];
  if (!out) {
    body.append(el('p', { class: 'note', text: t('res.none') }));
    for (const id of canvases) figures.clear($(id));
    return null;
  }
  const r = out.result.report;
  const res = out.result;
  const u = unitsFor(exp);

  if (r.verdict) {
    const v = r.verdict;
    const level = String(v.level).toLowerCase();
    body.append(el('div', { class: `verdict level-${level}`, 'data-q': 'verdict', 'data-level': level }, el('strong', { text: `${t('res.verdict')}: ${t(`verdict.${level}`)}. ` }), pick(v.reason)));
  }

  // K and b with σ
  const kb = el('table', { class: 'num kb' });
  kb.append(el('caption', { text: `${t('res.K')} · ${t('res.b')}` }));
  const headCells = [t('res.axis'), `K`, `σ(K)`, `b (${u.b})`, `σ(b)`];
  if (exp === 'mag' && res.bias_gauss) headCells.push(`b (gauss)`);
  kb.append(el('thead', {}, row(headCells, true)));
  const tb = el('tbody');
  for (let i = 0; i < 3; i++) {
    const cells = [
      el('th', { scope: 'row', text: AXES[i] }),
      td(fmt(r.scale[i]), `K${i}`),
      td(fmt(r.scale_sigma[i]), `sK${i}`, 'sigma'),
      td(fmt(r.bias[i]), `b${i}`),
      td(fmt(r.bias_sigma[i]), `sb${i}`, 'sigma'),
    ];
    if (exp === 'mag' && res.bias_gauss) cells.push(td(fmt(res.bias_gauss[i]), `bg${i}`));
    tb.append(row(cells));
  }
  kb.append(tb);
  body.append(el('div', { class: 'table-wrap' }, kb));

  if (r.model && r.model !== 'diag' && r.matrix) {
    const m = el('table', { class: 'num matrix' });
    m.append(el('caption', { text: t('res.matrix') }));
    r.matrix.forEach((mr, i) => m.append(row([el('th', { scope: 'row', text: AXES[i] }), ...mr.map((v, j) => td(fmt(v), `M${i}${j}`))])));
    body.append(el('div', { class: 'table-wrap' }, m));
  }
  if (r.misalignment) {
    body.append(el('p', {}, el('strong', { text: `${t('res.misalign')}: ` }), `[${r.misalignment.map((v) => fmt(v)).join(', ')}] rad`));
  }

  const dl = el('dl', { class: 'facts' });
  const fact = (key, value, q) => dl.append(el('dt', { text: t(key) }), el('dd', { 'data-q': q, text: value }));
  fact('res.cost_before', `${fmtCost(r.cost_before)} ${u.cost}`, 'cost_before');
  fact('res.cost_after', `${fmtCost(r.cost_after)} ${u.cost}`, 'cost_after');
  if (exp === 'mag' && res.cost_px4 != null) fact('res.cost_px4', `${fmtCost(res.cost_px4)} ${u.cost}`, 'cost_px4');
  if (r.rms_before != null) fact('res.rms_before', `${fmt(r.rms_before)} ${u.resid}`, 'rms_before');
  if (r.rms_after != null) fact('res.rms_after', `${fmt(r.rms_after)} ${u.resid}`, 'rms_after');
  fact('res.iterations', String(r.iterations), 'iterations');
  fact('res.termination', termination(r.termination), 'termination');
  fact('res.points', String(r.points), 'points');
  if (res.source) fact('res.source', t(`res.source_${res.source}`), 'source');
  if (exp === 'mag' && res.mean_norm != null) fact('res.mean_norm', `${fmt(res.mean_norm, 5)} gauss`, 'mean_norm');
  body.append(dl);

  const un = el('div', { class: 'unident' }, el('h3', { text: t('res.unident_h') }));
  if (r.unidentifiable && r.unidentifiable.length) {
    const ul = el('ul', { 'data-q': 'unidentifiable' });
    for (const u2 of r.unidentifiable) ul.append(el('li', {}, el('code', { text: (u2.parameters ?? []).join(', ') }), ': ', pick(u2.reason)));
    un.append(ul);
  } else un.append(el('p', { 'data-q': 'unidentifiable', text: t('res.unident_none') }));
  body.append(un);

  const warnings = [...(r.warnings ?? []), ...(res.warnings ?? [])];
  const seen = new Set();
  const uniq = warnings.filter((w) => !seen.has(w.en) && seen.add(w.en));
  if (uniq.length) {
    body.append(el('h3', { text: t('res.warnings_h') }), el('ul', { class: 'warnings' }, ...uniq.map((w) => el('li', { text: pick(w) }))));
  }

  // all parameters with σ
  if (r.param_names && r.params) {
    const pt = el('table', { class: 'num params' });
    pt.append(el('thead', {}, row([t('res.param'), t('res.value'), t('res.sigma')], true)));
    const pb = el('tbody');
    r.param_names.forEach((n, i) => pb.append(row([el('th', { scope: 'row', text: n }), td(fmt(r.params[i])), td(fmt(r.sigma?.[i]), null, 'sigma')])));
    pt.append(pb);
    body.append(el('details', { class: 'all-params' }, el('summary', { text: t('res.params_h') }), el('div', { class: 'table-wrap' }, pt)));
  }

  // the simulated sample's true values, beside the fit in their units (the core's comparison)
  if (res.truth) {
    const c = res.truth;
    const tt = el('table', { class: 'num truth' });
    tt.append(el('caption', { text: t('res.truth_h') }));
    tt.append(el('thead', {}, row([t('res.axis'), `K ${t('res.truth')}`, `K ${t('res.fitted')}`, `b ${t('res.truth')} (${c.bias_unit})`, `b ${t('res.fitted')} (${c.bias_unit})`], true)));
    const b2 = el('tbody');
    for (let i = 0; i < 3; i++) b2.append(row([el('th', { scope: 'row', text: AXES[i] }), td(fmt(c.scale_true[i]), `tK${i}`), td(fmt(c.scale_fitted[i]), `fK${i}`), td(fmt(c.bias_true[i]), `tb${i}`), td(fmt(c.bias_fitted[i]), `fb${i}`)]));
    tt.append(b2);
    body.append(el('div', { class: 'table-wrap truth-wrap' }, tt));
    if (exp === 'mag') body.append(el('p', { class: 'note', text: t('res.truth_mag_note') }));
  }

  const card = $(`res-${exp}`);
  card.dataset.file = out.fileName ?? '';
  card.dataset.count = String(Number(card.dataset.count || 0) + 1);
  drawFit(exp);
  return out;
}

/**
 * The residual and index figures of a fit.
 * @param {'acc' | 'mag'} exp
 */
function drawFit(exp) {
  const { result, plot } = state.res[exp];
  const r = result.report;
  const onError = plotError(exp);
  const unit = exp === 'mag' ? 'normalised' : r.target === 1 ? 'g' : 'm/s2';
  figures.residuals($(`plot-${exp}-resid`), { before: plot.residualsBefore, after: plot.residualsAfter, px4: plot.residualsPx4, unit }, onError);
  figures.index($(`plot-${exp}-index`), { costs: plot.costs, before: r.cost_before, after: r.cost_after, px4: result.cost_px4 ?? undefined, unit }, onError);
}

/** @param {Termination} code */
function termination(code) {
  const key = `term.${code}`;
  const text = t(key);
  return text === key ? String(code) : text;
}

const EXT = { params: 'params', matlab: 'm', json: 'json', csv: 'csv' };

/**
 * Downloads the last result of `exp` as `format`.
 * @param {'acc' | 'mag'} exp
 * @param {ExportFormat} format
 */
export async function exportResult(exp, format) {
  const out = state.res[exp];
  const box = `err-${exp}-fit`;
  if (!out) return setMsg(box, both('export.none'));
  if (state.stale[exp]) return setMsg(box, both('export.stale'));
  let text;
  try {
    text = await state.engine.call('export', { exp, format, of: out.jobId }, { tag: `export-${exp}` });
  } catch (e) {
    if (e.code !== 'worker.no_result' || !out.full) return setMsg(box, bilingual(e));
    try {
      text = exportText(out.result, exp, format);
    } catch (e2) {
      return setMsg(box, bilingual(e2));
    }
  }
  const type = format === 'json' ? 'application/json' : format === 'csv' ? 'text/csv' : 'text/plain';
  download(new Blob([text], { type: `${type};charset=utf-8` }), `imucal-${exp}.${EXT[format]}`);
}
