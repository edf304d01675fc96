// @ts-check
// Tab 6, the compass in flight: loaded when the tab first opens (main.js), with its strings
// and the module's second build, which reads flight logs. The student drops a PX4 ULog or an
// ArduPilot DataFlash log; the worker runs the core's calibrate_flight_file (what `calib fit
// flight` runs) and flight-view.js shows what comes back; the tab opens with a simulated
// flight (the core's simulate_flight). The place and date are typed only for a log without a
// GPS fix; the magnetometer instance only to choose another than the log's first; a field
// that is not a number stops the run with its message.

import { both } from './i18n.js';
import { strings } from './i18n-flight.js';
import * as persist from './persist.js';
import { $, bilingual, setMsg, download } from './dom.js';
import { state } from './state.js';
import { renderFlight } from './flight-view.js';
import { once, buildPanel, fileZone, debouncer, numberReader, mark } from './tab-parts.js';

/** The seed of the built-in flight. */
const SAMPLE_SEED = 1;

const PANEL = `
<div class="grid">
  <div class="card">
    <h2 data-i18n="flight.file_h"></h2>
    <div class="drop" id="drop-flight">
      <label for="file-flight" class="drop-label"><span data-i18n="file.drop"></span><span class="hint" data-i18n="flight.file_hint"></span></label>
      <input type="file" id="file-flight" accept=".ulg,.bin">
    </div>
    <p class="file-name"><span data-i18n="file.loaded"></span> <output id="name-flight">–</output></p>
    <p><button type="button" class="btn" id="sample-flight" data-i18n="flight.sample"></button></p>
    <div class="msg error" id="err-flight-file" role="alert" hidden></div>
  </div>
  <div class="card">
    <h2 data-i18n="flight.place_h"></h2>
    <div class="fields">
      <label for="flight-lat"><span data-i18n="flight.lat"></span> <small>°</small></label><input type="text" inputmode="decimal" id="flight-lat" name="flight_lat" autocomplete="off">
      <label for="flight-lon"><span data-i18n="flight.lon"></span> <small>°</small></label><input type="text" inputmode="decimal" id="flight-lon" name="flight_lon" autocomplete="off">
      <label for="flight-height"><span data-i18n="flight.height"></span> <small>m</small></label><input type="text" inputmode="decimal" id="flight-height" name="flight_height" autocomplete="off">
      <label for="flight-date"><span data-i18n="flight.date"></span></label><input type="text" id="flight-date" name="flight_date" autocomplete="off">
    </div>
    <p class="explain" data-i18n="flight.place_help"></p>
    <div class="fields">
      <label for="flight-instance"><span data-i18n="flight.instance"></span></label><input type="text" inputmode="numeric" id="flight-instance" name="flight_instance" autocomplete="off">
    </div>
    <p class="explain" data-i18n="flight.instance_help"></p>
    <p><label><input type="checkbox" id="flight-keep" name="flight_keep" value="1"> <span data-i18n="flight.keep_orientation"></span></label></p>
    <p><label><input type="checkbox" id="flight-no-interference" name="flight_no_interference" value="1"> <span data-i18n="flight.no_interference"></span></label></p>
    <div class="msg error" id="err-flight-options" role="alert" hidden></div>
  </div>
</div>
<div class="card results" id="res-flight" aria-live="polite">
  <h2 data-i18n="flight.res_h"></h2>
  <div class="status"><progress id="prog-flight" hidden></progress> <output id="prog-flight-text" class="prog-text"></output></div>
  <p class="stale-badge" id="stale-flight" hidden data-i18n="res.stale"></p>
  <div class="msg error" id="err-flight-fit" role="alert" hidden></div>
  <div id="body-flight"><p class="note" data-i18n="flight.none"></p></div>
  <div class="exports">
    <button type="button" class="btn small" id="flight-px4" disabled data-i18n="flight.download_px4"></button>
    <button type="button" class="btn small" id="flight-ardupilot" disabled data-i18n="flight.download_ardupilot"></button>
    <button type="button" class="btn small" id="flight-csv" disabled data-i18n="flight.download_csv"></button>
    <button type="button" class="btn small" id="flight-json" disabled data-i18n="flight.download_json"></button>
  </div>
</div>
<div class="card">
  <h2 data-i18n="flight.figures_h"></h2>
  <div class="grid2">
    <figure class="plot"><canvas id="plot-flight-error" role="img" data-i18n-aria-label="flight.fig_error"></canvas><figcaption data-i18n="flight.fig_error"></figcaption></figure>
    <figure class="plot"><canvas id="plot-flight-heading" role="img" data-i18n-aria-label="flight.fig_heading"></canvas><figcaption data-i18n="flight.fig_heading"></figcaption></figure>
    <figure class="plot"><canvas id="plot-flight-current" role="img" data-i18n-aria-label="flight.fig_current"></canvas><figcaption data-i18n="flight.fig_current"></figcaption></figure>
    <figure class="plot"><canvas id="plot-flight-coverage" role="img" data-i18n-aria-label="flight.fig_coverage"></canvas><figcaption data-i18n="flight.fig_coverage"></figcaption></figure>
  </div>
</div>`;

/** Builds the tab once (main.js, on its first opening). */
export const init = once(build);

const schedule = debouncer('flight', run, renderFlight);

async function build() {
  const lab = await import('./pkg/imucal_wasm_logs.js');
  await lab.default();
  state.flight = { lab, render: renderFlight, file: null, reply: null, chosen: null, stale: false, running: false, gen: 0 };
  const panel = buildPanel('panel-flight', PANEL, strings);
  fileZone($('drop-flight'), 'file-flight', loadFile);
  $('sample-flight').addEventListener('click', loadSample);
  $('flight-px4').addEventListener('click', () => downloadParams('px4'));
  $('flight-ardupilot').addEventListener('click', () => downloadParams('ardupilot'));
  $('flight-csv').addEventListener('click', downloadCsv);
  $('flight-json').addEventListener('click', downloadJson);
  $('body-flight').addEventListener('change', (/** @type {Event} */ e) => {
    const input = /** @type {HTMLInputElement} */ (e.target);
    if (input.name !== 'flight_fit' || !state.flight) return;
    state.flight.chosen = Number(input.value);
    renderFlight();
  });
  panel.addEventListener('input', (/** @type {Event} */ e) => {
    if (/** @type {HTMLInputElement} */ (e.target).name !== 'flight_fit') schedule();
  });
  const kept = await persist.loadFile('flight');
  if (kept?.bytes) {
    state.engine.setFile('flight', kept.bytes);
    state.flight.file = kept.name;
    schedule(0);
  } else await loadSample();
  panel.dataset.ready = '1';
}

/** The built-in flight: the same simulated flight on every visit, not kept. */
async function loadSample() {
  const sample = await state.engine.call('simulateFlight', { seed: SAMPLE_SEED }, { tag: 'flight' });
  const name = `sample-flight-${SAMPLE_SEED}.ulg`;
  state.engine.setFile('flight', sample.bytes);
  persist.deleteFile('flight');
  if (state.flight) Object.assign(state.flight, { file: name, chosen: null });
  schedule(0);
}

/** A dropped or chosen log, kept for the next visit. @param {File} file */
function loadFile(file) {
  state.engine.setFile('flight', file, { name: file.name });
  if (state.flight) Object.assign(state.flight, { file: file.name, chosen: null });
  schedule(0);
}

/**
 * The core's FlightArgs from the fields; null, with the message shown and the field marked,
 * when one is not a number or the place is given in part.
 */
function args() {
  const fields = numberReader();
  const lat = fields.read('flight-lat');
  const lon = fields.read('flight-lon');
  const height = fields.read('flight-height') ?? 0;
  const dateInput = /** @type {HTMLInputElement} */ ($('flight-date'));
  const text = dateInput.value.trim();
  const m = /^(\d{4})-(\d{1,2})-(\d{1,2})$/.exec(text);
  mark(dateInput, text === '' || !!m);
  if (text !== '' && !m) fields.report(both('flight.bad_date', { value: text }));
  // The magnetometer instance: empty for the log's first with data.
  const instance = fields.read('flight-instance');
  const whole = instance === undefined || (Number.isInteger(instance) && instance >= 0 && instance <= 255);
  if (!whole) {
    mark(/** @type {HTMLInputElement} */ ($('flight-instance')), false);
    fields.report(both('flight.bad_instance', { value: String(instance) }));
  }
  const given = [lat, lon, text || undefined].filter((v) => v !== undefined).length;
  if (given > 0 && given < 3) fields.report(both('flight.place_partial'));
  const bad = fields.problem();
  setMsg('err-flight-options', bad);
  if (bad) return null;
  const place = m && lat !== undefined && lon !== undefined
    ? { latitude_deg: lat, longitude_deg: lon, height_m: height, year: Number(m[1]), month: Number(m[2]), day: Number(m[3]) }
    : null;
  return {
    place,
    instance: instance ?? null,
    keep_orientation: /** @type {HTMLInputElement} */ ($('flight-keep')).checked,
    no_interference: /** @type {HTMLInputElement} */ ($('flight-no-interference')).checked,
  };
}

async function run() {
  const f = state.flight;
  if (!f?.file) return;
  const gen = ++f.gen;
  const a = args();
  if (!a) {
    Object.assign(f, { stale: !!f.reply, running: false });
    renderFlight();
    return;
  }
  f.running = true;
  renderFlight();
  try {
    const reply = await state.engine.call('calibrateFlight', { slot: 'flight', args: a }, { tag: 'flight' });
    if (gen !== f.gen) return;
    Object.assign(f, { reply: { ...reply, fileName: f.file, gen, args: a }, stale: false, running: false });
    for (const box of ['err-flight-file', 'err-flight-options', 'err-flight-fit']) setMsg(box, null);
  } catch (e) {
    if (gen !== f.gen || e?.code === 'cancelled') return;
    Object.assign(f, { stale: !!f.reply, running: false });
    setMsg(e.about === 'file' ? 'err-flight-file' : e.about === 'options' ? 'err-flight-options' : 'err-flight-fit', bilingual(e));
  }
  renderFlight();
}

/** The chosen fit's parameters as the autopilot's file. @param {'px4' | 'ardupilot'} which */
function downloadParams(which) {
  const f = state.flight;
  const r = f?.reply?.result;
  const set = r?.params_by_fit[f.chosen ?? r.proposed];
  if (!f || !r || !set) return;
  const pairs = set[which];
  const names = pairs.map((p) => p[0]);
  const values = Float64Array.from(pairs.map((p) => p[1]));
  const stem = (f.file ?? 'flight').replace(/\.[^.]*$/, '');
  if (which === 'px4') download(new Blob([f.lab.flightParamsText(names, values)], { type: 'text/plain' }), `${stem}-compass.params`);
  else download(new Blob([f.lab.flightArdupilotText(names, values)], { type: 'text/plain' }), `${stem}-compass.parm`);
}

async function downloadCsv() {
  const f = state.flight;
  if (!f?.reply) return;
  try {
    const text = await state.engine.call('flightCsv', { slot: 'flight', args: f.reply.args }, { tag: 'flight' });
    download(new Blob([text], { type: 'text/csv' }), `${(f.file ?? 'flight').replace(/\.[^.]*$/, '')}-per-sample.csv`);
  } catch (e) {
    setMsg('err-flight-fit', bilingual(e));
  }
}

function downloadJson() {
  const f = state.flight;
  if (!f?.reply) return;
  const text = JSON.stringify(f.reply.result, null, 2);
  download(new Blob([text], { type: 'application/json' }), `${(f.file ?? 'flight').replace(/\.[^.]*$/, '')}-compass.json`);
}
