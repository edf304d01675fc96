// @ts-check
// Tab 5, the whole IMU (gyroscope): loaded when the tab first opens (main.js), with its
// strings and the module's second build, which has the whole IMU's exports and figures. The
// student drops a session (both sensors in one table, or the accelerometer's and the
// gyroscope's), sets g, the rate and the initial still period (a field that is not a number
// stops the run with its message); the worker runs the core's calibrate_imu_tables and the
// Allan deviation, and gyro-view.js shows what comes back. A live gyroscope capture arrives
// through receive (tab 4). Kalibr's imu.yaml is written by the core from the reply's figures.

import { strings } from './i18n-gyro.js';
import * as persist from './persist.js';
import { $, bilingual, setMsg, download } from './dom.js';
import { state } from './state.js';
import { renderGyro } from './gyro-view.js';
import { once, buildPanel, fileZone, debouncer, numberReader } from './tab-parts.js';

/** The seed of the built-in session: the same session on every visit. */
const SAMPLE_SEED = 1;

const PANEL = `
<div class="grid">
  <div class="card">
    <h2 data-i18n="imu.file_h"></h2>
    <div class="drop" id="drop-imu" data-imu="imu">
      <label for="file-imu" class="drop-label"><span data-i18n="file.drop"></span><span class="hint" data-i18n="imu.file_hint"></span></label>
      <input type="file" id="file-imu" accept=".bin,.csv,.txt,.ulg">
    </div>
    <p class="file-name"><span data-i18n="file.loaded"></span> <output id="name-imu">–</output></p>
    <div class="drop" id="drop-imu-gyro" data-imu="imu-gyro">
      <label for="file-imu-gyro" class="drop-label"><span class="hint" data-i18n="imu.gyro_hint"></span></label>
      <input type="file" id="file-imu-gyro" accept=".bin,.csv,.txt">
    </div>
    <p class="file-name"><span data-i18n="file.loaded"></span> <output id="name-imu-gyro">–</output>
      <button type="button" class="btn small" id="imu-gyro-clear" hidden data-i18n="imu.gyro_clear"></button></p>
    <p><button type="button" class="btn" id="sample-imu" data-i18n="imu.sample"></button></p>
    <div class="msg error" id="err-imu-file" role="alert" hidden></div>
  </div>
  <div class="card">
    <h2 data-i18n="imu.settings_h"></h2>
    <div class="fields">
      <label for="imu-g"><span data-i18n="imu.g"></span> <small>m/s²</small></label><input type="text" inputmode="decimal" id="imu-g" name="imu_g" value="9.80665" autocomplete="off">
      <label for="imu-rate"><span data-i18n="imu.rate"></span> <small>Hz</small></label><input type="text" inputmode="decimal" id="imu-rate" name="imu_rate" autocomplete="off">
      <label for="imu-initial"><span data-i18n="imu.initial"></span> <small>s</small></label><input type="text" inputmode="decimal" id="imu-initial" name="imu_initial" value="30" autocomplete="off">
    </div>
    <p class="explain" data-i18n="imu.initial_help"></p>
    <div class="msg error" id="err-imu-options" role="alert" hidden></div>
  </div>
</div>
<div class="card">
  <h2 data-i18n="imu.series_h"></h2>
  <figure class="plot"><canvas id="plot-imu-series" role="img" data-i18n-aria-label="imu.series_alt"></canvas>
    <figcaption><button type="button" class="btn small png" data-action="png" data-canvas="plot-imu-series" data-i18n="export.png"></button></figcaption></figure>
</div>
<div class="card results" id="res-imu" aria-live="polite">
  <h2 data-i18n="imu.res_h"></h2>
  <div class="status"><progress id="prog-imu" hidden></progress> <output id="prog-imu-text" class="prog-text"></output></div>
  <p class="stale-badge" id="stale-imu" hidden data-i18n="res.stale"></p>
  <div class="msg error" id="err-imu-fit" role="alert" hidden></div>
  <div id="body-imu"></div>
  <figure class="plot"><canvas id="plot-imu-turns" class="wide" role="img" data-i18n-aria-label="imu.turns_alt"></canvas>
    <figcaption><span data-i18n="imu.turns_h"></span> <button type="button" class="btn small png" data-action="png" data-canvas="plot-imu-turns" data-i18n="export.png"></button></figcaption></figure>
</div>
<div class="card" id="noise-imu">
  <h2 data-i18n="imu.noise_h"></h2>
  <div class="msg error" id="err-imu-noise" role="alert" hidden></div>
  <div id="body-imu-noise"></div>
  <div class="exports"><button type="button" class="btn small" id="imu-kalibr" disabled data-i18n="imu.kalibr"></button></div>
  <div class="grid2">
    <figure class="plot"><canvas id="plot-imu-allan" role="img" data-i18n-aria-label="imu.allan_alt"></canvas><figcaption data-i18n="imu.sensor_gyro"></figcaption></figure>
    <figure class="plot"><canvas id="plot-imu-allan-acc" role="img" data-i18n-aria-label="imu.allan_acc_alt"></canvas><figcaption data-i18n="imu.sensor_acc"></figcaption></figure>
  </div>
</div>`;

/** Builds the tab once (main.js on its first opening; the exercise panel before it loads a session). */
export const init = once(build);

const schedule = debouncer('imu', run, renderGyro);

/**
 * A session handed over by the exercise panel: into the tab's slot, kept for the next visit,
 * and fitted as a dropped file is.
 * @param {string} name
 * @param {ArrayBuffer} bytes
 */
export async function loadSession(name, bytes) {
  await init();
  dropGyroTable();
  state.engine.setFile('imu', bytes, { name });
  state.gyro.file = name;
  schedule(0);
}

/** Builds the tab, restores its fields and files (or loads the built-in session) and fits. */
async function build() {
  const lab = await import('./pkg/imucal_wasm_logs.js');
  await lab.default();
  state.gyro = { lab, render: renderGyro, file: null, gyroFile: null, reply: null, stale: false, running: false, gen: 0 };
  const panel = buildPanel('panel-gyro', PANEL, strings);
  for (const zone of /** @type {NodeListOf<HTMLElement>} */ (panel.querySelectorAll('.drop'))) {
    const slot = /** @type {'imu' | 'imu-gyro'} */ (zone.dataset.imu);
    fileZone(zone, `file-${slot}`, (file) => loadFile(slot, file));
  }
  $('sample-imu').addEventListener('click', loadSample);
  $('imu-kalibr').addEventListener('click', downloadKalibr);
  $('imu-gyro-clear').addEventListener('click', () => {
    dropGyroTable();
    schedule(0);
  });
  panel.addEventListener('input', () => schedule());
  const [acc, gyro] = await Promise.all([persist.loadFile('imu'), persist.loadFile('imu-gyro')]);
  if (acc?.bytes) {
    state.engine.setFile('imu', acc.bytes);
    state.gyro.file = acc.name;
    if (gyro?.bytes) {
      state.engine.setFile('imu-gyro', gyro.bytes);
      state.gyro.gyroFile = gyro.name;
    }
    schedule(0);
  } else await loadSample();
  panel.dataset.ready = '1';
}

/**
 * A dropped or chosen file into a slot, kept for the next visit.
 * @param {'imu' | 'imu-gyro'} slot
 * @param {File} file
 */
function loadFile(slot, file) {
  state.engine.setFile(slot, file, { name: file.name });
  if (slot === 'imu') state.gyro.file = file.name;
  else state.gyro.gyroFile = file.name;
  schedule(0);
}

/**
 * A live gyroscope capture's table (tab 4), loaded as if dropped here.
 * @param {string} name
 * @param {ArrayBuffer} bytes
 */
export function receive(name, bytes) {
  dropGyroTable();
  state.engine.setFile('imu', bytes, { name });
  state.gyro.file = name;
  schedule(0);
}

async function loadSample() {
  const sample = await state.engine.call('simulateImu', { seed: SAMPLE_SEED }, { tag: 'imu' });
  const name = `sample-imu-${SAMPLE_SEED}.csv`;
  dropGyroTable();
  state.engine.setFile('imu', sample.bytes, { name });
  state.gyro.file = name;
  schedule(0);
}

/** Back to the gyroscope in fields 4–6 of the session's table. */
function dropGyroTable() {
  state.engine.files.delete('imu-gyro');
  state.engine.worker.postMessage({ op: 'drop', slot: 'imu-gyro' });
  persist.deleteFile('imu-gyro');
  state.gyro.gyroFile = null;
}

/**
 * The request and rate from the fields, as the core's GyroRequest takes them (an empty field:
 * the core's default); null, with the message shown and the field marked, when one is not a
 * number.
 */
function request() {
  const fields = numberReader();
  const out = {
    request: { g: fields.read('imu-g'), still: { initial_s: fields.read('imu-initial') } },
    rate: fields.read('imu-rate'),
  };
  const bad = fields.problem();
  setMsg('err-imu-options', bad);
  return bad ? null : out;
}

/** Kalibr's imu.yaml of the last reply's noise, written by the core. */
function downloadKalibr() {
  const noise = state.gyro.reply?.noise;
  if (!noise) return;
  try {
    download(new Blob([state.gyro.lab.kalibrYaml(noise.kalibr)], { type: 'text/yaml' }), 'imu.yaml');
  } catch (e) {
    setMsg('err-imu-noise', bilingual(e));
  }
}

function clearBoxes() {
  for (const box of ['err-imu-file', 'err-imu-options', 'err-imu-fit']) setMsg(box, null);
}

async function run() {
  const g = state.gyro;
  if (!g.file) return;
  const gen = ++g.gen;
  const fields = request();
  if (!fields) {
    // No run with a field that is not a number: the last reply stays, marked stale.
    Object.assign(g, { stale: !!g.reply, running: false });
    renderGyro();
    return;
  }
  const { request: req, rate } = fields;
  g.running = true;
  renderGyro();
  try {
    const gyroSlot = g.gyroFile ? 'imu-gyro' : null;
    const reply = await state.engine.call('fitImu', { slot: 'imu', gyroSlot, request: req, rate }, { tag: 'imu' });
    if (gen !== g.gen) return;
    Object.assign(g, { reply: { ...reply, fileName: g.file, gen }, stale: false, running: false });
    clearBoxes();
    setMsg('err-imu-noise', reply.noiseError ? bilingual(reply.noiseError) : null);
  } catch (e) {
    if (gen !== g.gen || e?.code === 'cancelled') return;
    Object.assign(g, { stale: !!g.reply, running: false });
    clearBoxes();
    // The core says which input its message is about: the file, the session's settings, or the fit.
    setMsg(e.about === 'file' ? 'err-imu-file' : e.about === 'options' ? 'err-imu-options' : 'err-imu-fit', bilingual(e));
  }
  renderGyro();
}
