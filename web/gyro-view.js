// @ts-check
// Tab 5's view: the files, the status, and what the core returned for the whole IMU (the
// shape `calib fit gyro --json` prints, and the Allan deviation of `calib allan --json`)
// laid out as tables and figures. Nothing here computes.

import { t, pick } from './i18n.js';
import * as figures from './figures.js';
import { $, AXES, el, row, td, fmt, bilingual, setMsg } from './dom.js';
import { state } from './state.js';

/** @typedef {import('./pkg/imucal_wasm.js').GyroOutcome} GyroOutcome */
/** @typedef {import('./pkg/imucal_wasm.js').AxisNoise} AxisNoise */

const sigma = (/** @type {number | null | undefined} */ s) => (s == null ? '—' : `± ${Number(s).toExponential(2)}`);
const sci = (/** @type {number | null | undefined} */ v) => (v == null ? '—' : Number(v).toExponential(3));
const worst = (/** @type {number[]} */ a) => a.reduce((m, v) => Math.max(m, v), 0);

/** A table of `head` over `rows`. */
function table(head, rows) {
  return el('div', { class: 'table-wrap' }, el('table', { class: 'num' }, el('thead', {}, row(head, true)), el('tbody', {}, ...rows)));
}

export function renderGyro() {
  const g = state.gyro;
  if (!g) return;
  $('name-imu').value = g.file ?? '–';
  $('name-imu-gyro').value = g.gyroFile ?? '–';
  $('imu-gyro-clear').hidden = !g.gyroFile;
  $('prog-imu').hidden = !g.running;
  $('prog-imu-text').textContent = g.running ? t('imu.running') : '';
  $('stale-imu').hidden = !g.stale;
  $('res-imu').classList.toggle('is-stale', g.stale);
  const reply = g.reply;
  if (!reply) return;
  const card = $('res-imu');
  // Stamped once per reply, not per run: a run still going shows the last reply as it was.
  if (card.dataset.shown !== String(reply.gen)) {
    card.dataset.shown = String(reply.gen);
    card.dataset.file = reply.fileName;
    card.dataset.count = String(Number(card.dataset.count || 0) + 1);
  }
  renderResult(reply.result);
  renderNoise(reply.noise);
  drawFigures(reply);
}

/** @param {GyroOutcome} o */
function renderResult(o) {
  const body = $('body-imu');
  body.textContent = '';
  const turns = o.intervals.length - 1;
  if (o.notes.length) body.append(el('ul', { class: 'warnings', 'data-q': 'imu-notes' }, ...o.notes.map((n) => el('li', { 'data-code': n.code, text: pick(n) }))));
  body.append(el('p', { 'data-q': 'intervals', 'data-intervals': String(o.intervals.length), 'data-multiple': String(o.multiple), text: t('imu.intervals', { n: o.intervals.length, turns, m: o.multiple }) }));

  const a = o.acc;
  body.append(el('h3', { text: t('imu.acc_h') }));
  body.append(table([t('imu.axis'), 'K', 'σ K', 'b (m/s²)', 'σ b'], AXES.map((x, i) => row([x, td(fmt(a.scale[i]), `acc-K${i}`), td(sigma(a.scale_sigma[i])), td(fmt(a.bias[i]), `acc-b${i}`), td(sigma(a.bias_sigma[i]))]))));
  if (a.model !== 'diag') {
    body.append(el('p', { class: 'note', text: t('imu.acc_matrix', { model: a.model }) }));
    body.append(table(['', ...AXES], a.matrix.map((r, i) => row([AXES[i], ...r.map((v, j) => td(fmt(v), `acc-M${i}${j}`))]))));
  }
  if (a.misalignment) body.append(el('p', { class: 'note', text: t('imu.acc_misalignment', { angles: a.misalignment.map((v) => fmt(v)).join(', ') }) }));

  const m = o.gyro.model;
  body.append(el('h3', { text: t('imu.gyro_h') }));
  body.append(table([t('imu.axis'), 'K', 'b (rad/s)'], AXES.map((x, i) => row([x, td(fmt(m.scale[i]), `gyro-K${i}`), td(fmt(m.bias[i], 7), `gyro-b${i}`)]))));
  body.append(el('h3', { text: t('imu.px4_h') }));
  body.append(table([t('imu.param'), `${t('imu.value')} (rad/s)`], o.px4_params.map(([name, v]) => row([name, td(fmt(v, 7), name)]))));
  body.append(el('h3', { text: t('imu.ardupilot_h') }));
  body.append(table([t('imu.param'), `${t('imu.value')} (rad/s)`], o.ardupilot_params.map(([name, v]) => row([name, td(fmt(v, 7), name)]))));
  body.append(el('p', { class: 'note', text: t('imu.px4_note') }));
  body.append(el('p', { class: 'note', text: t('imu.transform') }));
  body.append(table(['', ...AXES], m.transform.map((r, i) => row([AXES[i], ...r.map((v, j) => td(fmt(v), `gyro-T${i}${j}`))]))));
  const f = o.gyro;
  body.append(el('p', { class: 'note', text: t('imu.gyro_note', { iterations: f.iterations, termination: f.termination, after: worst(f.angles_after_deg).toFixed(3), before: worst(f.angles_before_deg).toFixed(3) }) }));
  body.append(el('h3', { text: t('imu.params_h') }));
  body.append(table([t('imu.param'), t('imu.value'), 'σ'], f.param_names.map((n, i) => row([n, td(fmt(f.params[i], 7), `gyro-p-${n}`), td(sigma(f.sigma[i]), `gyro-s-${n}`)]))));
}

/** @param {import('./pkg/imucal_wasm.js').ImuNoise | null} noise */
function renderNoise(noise) {
  const body = $('body-imu-noise');
  body.textContent = '';
  $('imu-kalibr').disabled = !noise;
  if (!noise) return;
  body.append(el('p', { class: 'note', text: t('imu.noise_records', { n: noise.records, rate: noise.rate_hz }) }));
  const rows = [];
  for (const [key, axes] of /** @type {const} */ ([['gyro', noise.gyro], ['acc', noise.acc]])) {
    for (const a of axes) {
      const q = `${key}-${a.axis}`;
      rows.push(row([`${t(`imu.sensor_${key}`)} ${a.axis}`, td(sci(a.figures.white), `N-${q}`), td(sci(a.figures.bias_instability), `B-${q}`), td(sci(a.figures.random_walk), `RW-${q}`)]));
    }
  }
  body.append(table(['', t('imu.white'), t('imu.bias_instability'), t('imu.random_walk')], rows));
  body.append(el('p', { class: 'note', text: t('imu.noise_unit') }));
  body.append(el('h3', { text: t('imu.ekf2_h') }));
  body.append(table([t('imu.param'), t('imu.value'), t('imu.unit'), t('imu.px4_default')], noise.ekf2.map((p) => row([p.name, td(sci(p.value), p.name), p.unit, String(p.px4_default)]))));
  body.append(el('p', { class: 'note', text: t('imu.ekf2_note') }));
}

/** @param {import('./types.js').ImuReply} reply */
function drawFigures(reply) {
  const lab = state.gyro.lab;
  const o = reply.result;
  const s = reply.series;
  const intervals = o.intervals.flatMap((i) => [i.start, i.end]);
  const onError = (e) => setMsg('err-imu-fit', bilingual(e));
  figures.draw($('plot-imu-series'), (l, dpr) => lab.drawStillSeries($('plot-imu-series'), s.index, s.acc, s.gyro, intervals, l, dpr), onError);
  const turns = o.gyro;
  figures.draw($('plot-imu-turns'), (l, dpr) => lab.drawTurnAngles($('plot-imu-turns'), turns.angles_before_deg, turns.angles_after_deg, l, dpr), onError);
  const noise = reply.noise;
  for (const [id, axes] of /** @type {const} */ ([['plot-imu-allan', noise?.gyro], ['plot-imu-allan-acc', noise?.acc]])) {
    if (axes) figures.draw($(id), (l, dpr) => lab.drawAllan($(id), axes, l, dpr), (e) => setMsg('err-imu-noise', bilingual(e)));
    else figures.clear($(id));
  }
}
