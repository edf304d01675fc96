// @ts-check
// Tab 6's view: the file, the status, and what the core returned for the flight (the shape
// `calib fit flight --json` prints) laid out as tables and figures. Nothing here computes:
// every fit's parameters, the proposal and the verdict are the core's.

import { t, pick } from './i18n.js';
import * as figures from './figures.js';
import { $, el, row, td, fmt, bilingual, setMsg } from './dom.js';
import { state } from './state.js';

/** @typedef {import('./pkg/imucal_wasm.js').FlightCalibration} FlightCalibration */
/** @typedef {import('./pkg/imucal_wasm.js').VectorFit} VectorFit */

const sigma = (/** @type {number | null | undefined} */ s) => (s == null ? '—' : `± ${Number(s).toExponential(2)}`);

/** A table of `head` over `rows`. */
function table(head, rows, q) {
  return el('div', { class: 'table-wrap' }, el('table', { class: 'num', 'data-q': q }, el('thead', {}, row(head, true)), el('tbody', {}, ...rows)));
}

/** A fit's name. @param {VectorFit} f */
export function fitName(f) {
  const stage = t(`flight.stage.${f.variant.stage}`);
  return f.variant.interference ? t('flight.with_interference', { stage }) : stage;
}

export function renderFlight() {
  const f = state.flight;
  if (!f) return;
  $('name-flight').value = f.file ?? '–';
  $('prog-flight').hidden = !f.running;
  $('prog-flight-text').textContent = f.running ? t('flight.running') : '';
  $('stale-flight').hidden = !f.stale;
  $('res-flight').classList.toggle('is-stale', f.stale);
  const reply = f.reply;
  for (const id of ['flight-px4', 'flight-ardupilot', 'flight-csv', 'flight-json']) {
    /** @type {HTMLButtonElement} */ ($(id)).disabled = !reply;
  }
  if (!reply) return;
  const card = $('res-flight');
  if (card.dataset.shown !== String(reply.gen)) {
    card.dataset.shown = String(reply.gen);
    card.dataset.file = reply.fileName;
    card.dataset.count = String(Number(card.dataset.count || 0) + 1);
  }
  const r = reply.result;
  const chosen = f.chosen ?? r.proposed;
  const noParams = !r.params_by_fit.length;
  /** @type {HTMLButtonElement} */ ($('flight-px4')).disabled = noParams;
  /** @type {HTMLButtonElement} */ ($('flight-ardupilot')).disabled = noParams;
  const body = $('body-flight');
  body.textContent = '';
  body.append(summary(r), fits(r, chosen), chosenParams(r, chosen), checks(r), verdict(r));
  drawFigures(reply);
}

/** @param {FlightCalibration} r */
function summary(r) {
  const p = r.place;
  const fld = r.field;
  const o = r.orientation;
  const date = `${p.year}-${String(p.month).padStart(2, '0')}-${String(p.day).padStart(2, '0')}`;
  const rows = [
    row([t('flight.log'), td(t('flight.log_value', { autopilot: r.autopilot === 'px4' ? 'PX4' : 'ArduPilot', topic: r.topic, instance: r.instance, used: r.samples_used, total: r.samples_total, attitude: r.attitude_source }), 'log')]),
    row([t('flight.place'), td(t('flight.place_value', { lat: fmt(p.latitude_deg, 5), lon: fmt(p.longitude_deg, 5), h: fmt(p.height_m, 0), date, source: t(r.place_source === 'gps' ? 'flight.source_gps' : 'flight.source_given') }), 'place')]),
    row([t('flight.field'), td(t('flight.field_value', { n: fmt(fld.ned_gauss[0], 4), e: fmt(fld.ned_gauss[1], 4), d: fmt(fld.ned_gauss[2], 4), f: fmt(fld.intensity_gauss, 4), dec: fmt(fld.declination_deg, 2), inc: fmt(fld.inclination_deg, 2) }), 'field')]),
    row([t('flight.mounting'), td(t('flight.mounting_value', { configured: o.configured_name, best: o.best_name, ratio: fmt(o.ratio, 1), second: o.second_name, confidence: t(o.confident ? 'flight.confident' : 'flight.not_confident'), used: o.used_name }), 'mounting')]),
    row([t('flight.interference'), td(r.interference_source ? `${r.interference_source} (${r.interference_unit})` : t('flight.interference_none'), 'interference')]),
  ];
  const notes = r.notes.length ? el('ul', { class: 'warnings', 'data-q': 'flight-notes' }, ...r.notes.map((n) => el('li', { 'data-code': n.code, text: pick(n) }))) : null;
  return el('div', {}, table(['', ''], rows, 'flight-summary'), notes);
}

/** The fits side by side, each one choosable. @param {FlightCalibration} r @param {number} chosen */
function fits(r, chosen) {
  const rows = r.fits.map((f, k) => {
    const radio = el('input', { type: 'radio', name: 'flight_fit', value: String(k), 'aria-label': fitName(f) });
    /** @type {HTMLInputElement} */ (radio).checked = k === chosen;
    const name = k === r.proposed ? `${fitName(f)} (${t('flight.proposed')})` : fitName(f);
    return row([el('td', {}, radio), td(name, `fit-name-${k}`), td(String(f.params.length), `fit-params-${k}`), td(fmt(1000 * f.rms_gauss, 2), `fit-rms-${k}`), td(f.undetermined.length ? f.undetermined.join(' ') : '—', `fit-undetermined-${k}`)]);
  });
  return el('div', {}, el('h3', { text: t('flight.fits_h') }), table([t('flight.use'), t('flight.fit'), t('flight.params'), t('flight.rms'), t('flight.undetermined')], rows, 'flight-fits'));
}

/** @param {FlightCalibration} r @param {number} chosen */
function chosenParams(r, chosen) {
  const f = r.fits[chosen];
  const out = el('div', {}, el('h3', { text: t('flight.chosen_h', { fit: fitName(f) }) }));
  out.append(table([t('flight.param'), t('flight.value'), 'σ'], f.param_names.map((n, i) => row([n, td(fmt(f.params[i], 6), `p-${n}`), td(sigma(f.sigma[i]), `s-${n}`)])), 'flight-params'));
  out.append(el('p', { class: 'note', text: t('flight.model_note') }));
  const set = r.params_by_fit[chosen];
  if (!set) {
    out.append(el('p', { class: 'note', 'data-q': 'withheld', text: t('flight.withheld', { reason: r.withheld ? pick(r.withheld) : '' }) }));
    return out;
  }
  for (const [key, pairs, digits] of /** @type {const} */ ([['flight.px4_h', set.px4, 6], ['flight.ardupilot_h', set.ardupilot, 3]])) {
    out.append(el('h3', { text: t(key) }));
    out.append(table([t('flight.param'), t('flight.value')], pairs.map(([n, v]) => row([n, td(fmt(v, digits), n)])), key));
  }
  return out;
}

/** @param {FlightCalibration} r */
function checks(r) {
  const c = r.checks;
  const rows = [
    row([t('flight.check.rms'), td(fmt(1000 * c.rms_before_gauss, 2), 'rms-before'), td(fmt(1000 * c.rms_after_gauss, 2), 'rms-after')]),
    row([t('flight.check.heading'), td(fmt(c.heading_rms_before_deg, 2), 'heading-before'), td(fmt(c.heading_rms_after_deg, 2), 'heading-after')]),
    row([t('flight.check.inclination'), td(fmt(c.inclination_error_before_deg, 2), 'inclination-before'), td(fmt(c.inclination_error_after_deg, 2), 'inclination-after')]),
    row([t('flight.check.strength'), td('', ''), td(c.field_ratio == null ? t('flight.not_determined') : fmt(c.field_ratio, 3), 'field-ratio')]),
    row([t('flight.check.coverage'), td('', ''), td(`${fmt(100 * c.coverage, 0)}%`, 'coverage')]),
  ];
  if (c.interference_correlation != null) rows.push(row([t('flight.check.correlation'), td('', ''), td(fmt(c.interference_correlation, 2), 'correlation')]));
  return el('div', {}, el('h3', { text: t('flight.checks_h') }), table([t('flight.check'), t('flight.before'), t('flight.after')], rows, 'flight-checks'));
}

/** @param {FlightCalibration} r */
function verdict(r) {
  return el('p', { class: `verdict ${r.verdict.level}`, 'data-q': 'verdict', 'data-level': r.verdict.level, 'data-code': r.verdict.reason.code, text: `${r.verdict.level.toUpperCase()} — ${pick(r.verdict.reason)}` });
}

/** @param {NonNullable<import('./types.js').FlightTab['reply']>} reply */
function drawFigures(reply) {
  const lab = state.flight?.lab;
  if (!lab) return;
  const g = reply.figures;
  const r = reply.result;
  const onError = (e) => setMsg('err-flight-fit', bilingual(e));
  const canvas = (/** @type {string} */ id) => /** @type {HTMLCanvasElement} */ ($(id));
  figures.draw(canvas('plot-flight-error'), (l, dpr) => lab.drawFlightSeries(canvas('plot-flight-error'), g.t_s, g.error_before_mgauss, g.error_after_mgauss, 'field', l, dpr), onError);
  figures.draw(canvas('plot-flight-heading'), (l, dpr) => lab.drawFlightSeries(canvas('plot-flight-heading'), g.t_s, g.heading_before_deg, g.heading_after_deg, 'heading', l, dpr), onError);
  if (g.interference.length) {
    const throttle = r.interference_unit === 'throttle';
    figures.draw(canvas('plot-flight-current'), (l, dpr) => lab.drawFieldCurrent(canvas('plot-flight-current'), g.interference, g.strength_before_gauss, g.strength_after_gauss, r.field.intensity_gauss, throttle, l, dpr), onError);
  } else figures.clear(canvas('plot-flight-current'));
  figures.draw(canvas('plot-flight-coverage'), (l, dpr) => lab.drawFlightCoverage(canvas('plot-flight-coverage'), g.azimuth_deg, g.elevation_deg, l, dpr), onError);
}
