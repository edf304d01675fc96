// @ts-check
// The file panels of the three experiments: loading a log (file, sample, live capture or a
// restored copy), its header as the core inspected it, the .params route into the CAL
// fields, and where each CAL value came from.

import * as lab from './pkg/imucal_wasm.js';
import { t, both, pick } from './i18n.js';
import * as figures from './figures.js';
import { pending, loadFile, MAX_KEPT_BYTES } from './persist.js';
import { $, el, bilingual, setMsg, plotError } from './dom.js';
import { state } from './state.js';
import { saveSoon } from './settings.js';
import { scheduleFit, setStatus, setRunning, setStale } from './fits.js';
import { selectTab } from './tabs.js';
import { renderAttSource } from './tab-g.js';

/** PX4's CAL_* names of a sensor, in PX4's order (the core's). */
function calNames(sensor) {
  return lab.calFields(sensor).map((f) => f.name);
}

export function setCalFrom(sensor, from) {
  state.calFrom[sensor] = from;
  renderCalFrom(sensor);
  saveSoon();
}

/**
 * A new log in the tab of `sensor`: values that belonged to another recording (a sample's
 * truth, a board's parameters) go back to the identity, so nothing is undone that this log
 * never had; typed values and a .params file stay, and the line beside the fields says
 * which log they were set for.
 */
function calForNewLog(sensor, log) {
  const from = state.calFrom[sensor];
  if (from.source === 'typed' || from.source === 'params') {
    renderCalFrom(sensor);
    return;
  }
  // 'board' values, like a sample's, belong to the capture they came with.
  for (const f of lab.calFields(sensor)) {
    /** @type {HTMLInputElement} */ (document.querySelector(`[name="${f.name}"]`)).value = String(f.identity);
  }
  setCalFrom(sensor, { source: 'none', log });
}

/**
 * A flight log whose topic PX4 had calibrated: the core undoes the log's own CAL_* unless
 * other values are given, so the fields show those, marked as the log's.
 * @param {'acc' | 'mag'} sensor
 * @param {import('./pkg/imucal_wasm.js').Inspection} info
 */
function calFromLog(sensor, info) {
  const read = info.ulog;
  if (!read?.calibrated || !Object.keys(read.calibration).length || state.calFrom[sensor].source !== 'none') return;
  for (const f of lab.calFields(sensor)) {
    /** @type {HTMLInputElement} */ (document.querySelector(`[name="${f.name}"]`)).value = String(read.calibration[f.name] ?? f.identity);
  }
  setCalFrom(sensor, { source: 'log', log: state.files[sensor].name, topic: read.topic });
}

/** The line beside the CAL fields: where their values came from, and what they must undo. */
export function renderCalFrom(sensor) {
  const box = $(`cal-from-${sensor}`);
  if (!box) return;
  const from = state.calFrom[sensor];
  const f = state.files[sensor];
  const log = f?.name ?? '–';
  const prefix = sensor === 'mag' ? 'CAL_MAG0_' : 'CAL_ACC0_';
  const parts = [];
  if (from.source === 'sample') parts.push(t('cal.from_sample', { file: from.file }));
  else if (from.source === 'board') parts.push(t('cal.from_board', { log: from.log }));
  else if (from.source === 'params') parts.push(t('cal.from_params', { file: from.file }));
  else if (from.source === 'typed') parts.push(t('cal.from_typed'));
  else if (from.source === 'log') parts.push(t('cal.from_log', { log: from.log, topic: from.topic, prefix }));
  else if (f?.stream) parts.push(t('cal.none_calibrated', { log, stream: f.stream, prefix }));
  else parts.push(t('cal.none', { log, prefix }));
  if ((from.source === 'typed' || from.source === 'params') && from.log && from.log !== log) parts.push(t('cal.other_log', { other: from.log, log }));
  if (from.source !== 'none' && f?.stream) parts.push(t('cal.board_values', { log, stream: f.stream, prefix }));
  box.textContent = parts.join(' ');
  box.dataset.source = from.source;
  box.classList.toggle('warn', from.source === 'none' && !!f?.stream);
}

export async function handleFile(slot, file, { routed = false } = {}) {
  if (!file) return;
  if (!routed && /\.params$/i.test(file.name) && slot !== 'att') return handleParams(slot, file);
  if (slot !== 'att') calForNewLog(slot, file.name);
  // The worker reads the File itself: this thread never holds a large log's bytes.
  await loadBytes(slot, file.name, file, { persist: true });
}

/**
 * Loads a log into `slot`: `data` is its bytes (an ArrayBuffer) or the File they are in.
 * `stream` is set for a live capture whose IMU stream PX4 had calibrated (its message
 * name), so the CAL line can say what the values must undo.
 * @param {'acc' | 'att' | 'mag'} slot
 * @param {string} name
 * @param {ArrayBuffer | Blob} data
 * @param {{truth?: import('./pkg/imucal_wasm.js').Truth | null, persist?: boolean, stream?: string | null}} [options]
 */
export async function loadBytes(slot, name, data, { truth = null, persist = false, stream = null } = {}) {
  const size = data instanceof Blob ? data.size : data.byteLength;
  state.files[slot] = { name, truth, stream, info: null, bad: false, size };
  state.warnings[slot] = [];
  // The worker stores the file for the next visit (a copy of a large file into IndexedDB
  // blocked this thread for 60-120 ms).
  const kept = state.engine.setFile(slot, data, persist ? { name, truth, stream } : null);
  setMsg(`err-${slot}-file`, null);
  if (persist) {
    pending(1);
    // Only a file too big to keep changes the panel; redrawing it otherwise costs a long task.
    kept.then((ok) => {
      pending(-1);
      if (ok !== false) return;
      state.warnings[slot].push(both('file.too_big', { mb: MAX_KEPT_BYTES >> 20 }));
      renderFile(slot);
    });
  }
  renderFile(slot);
  if (slot !== 'att') renderCalFrom(slot);
  await inspect(slot);
}

/** @param {'acc' | 'att' | 'mag'} slot */
async function inspect(slot) {
  const tag = `inspect-${slot}`;
  const gen = ++state.gen[tag];
  const exp = slot === 'att' ? 'g' : slot;
  state.engine.cancel(tag, { gentle: true });
  if (slot !== 'att') setStatus(exp, { key: 'file.reading' });
  setRunning(exp, true);
  try {
    const info = await state.engine.call('inspect', { slot }, { tag });
    if (gen !== state.gen[tag]) return;
    state.files[slot].info = info;
    if (slot !== 'att') calFromLog(slot, info);
    renderFile(slot);
  } catch (e) {
    if (gen !== state.gen[tag] || e.code === 'cancelled') return;
    state.files[slot].bad = true;
    setMsg(`err-${slot}-file`, bilingual(e));
    renderFile(slot);
    setRunning(exp, false);
    setStatus(exp, null);
    if (slot === 'acc') {
      setStale('acc', true);
      setStale('g', true);
    } else if (slot === 'mag') setStale('mag', true);
    return;
  }
  setRunning(exp, false);
  if (slot === 'acc') scheduleFit('acc', 0);
  else if (slot === 'mag') scheduleFit('mag', 0);
  else scheduleFit('att', 0);
}

const EXPECTED = { acc: ['acc', 'points', 'stream'], mag: ['mag', 'points'], att: ['attitude', 'stream', 'acc', 'points'] };

/** @param {'acc' | 'att' | 'mag'} slot */
export function renderFile(slot) {
  const f = state.files[slot];
  $(`name-${slot}`).value = f ? (f.truth ? `${f.name} (${t('file.sample_name')})` : f.name) : '–';
  const hdr = $(`hdr-${slot}`);
  hdr.textContent = '';
  const info = f && !f.bad ? f.info : null;
  if (info) {
    const add = (key, value, q) => hdr.append(el('dt', { text: t(key) }), el('dd', { 'data-q': q, text: value }));
    add('hdr.format', info.format, 'format');
    add('hdr.fields', String(info.fields), 'fields');
    add('hdr.type', String(info.value_type), 'value_type');
    add('hdr.records', Number(info.records).toLocaleString('en-US'), 'records');
    if (info.variable) add('hdr.variable', info.variable, 'variable');
    if (info.ulog) {
      add('hdr.topic', pick(info.ulog.note), 'ulog_topic');
      const params = Object.entries(info.ulog.parameters ?? {}).map(([k, v]) => `${k} = ${v}`).join(', ');
      add('hdr.ulog_params', params || '–', 'ulog_params');
    }
    if (info.wall_clock_s != null) add('hdr.clock', new Date(info.wall_clock_s * 1000).toISOString().replace('T', ' ').slice(0, 19), 'clock');
    add('hdr.timestamps', t(info.has_timestamps ? 'hdr.yes' : 'hdr.no'), 'timestamps');
    if (info.logged_points.length) add('hdr.logged', String(info.logged_points.length), 'logged_points');
    if (info.kind) add('hdr.kind', t(`kind.${info.kind}`), 'kind');
    // What each field looks like, and why (the core's roles); the fields used come after.
    for (const r of info.roles ?? []) {
      const fields = r.count === 1 ? String(r.first + 1) : `${r.first + 1}–${r.first + r.count}`;
      add(t('hdr.role', { fields }), `${t(`role.${r.role}`)}: ${pick(r.reason)}`, `role-${r.first}`);
    }
    if (info.fields_used) add('hdr.fields_used', pick(info.fields_used.note), 'fields_used');
  }
  const warn = $(`warn-${slot}-file`);
  if (warn) {
    warn.textContent = '';
    const list = [...(info?.warnings ?? []), ...(state.warnings[slot] ?? [])];
    if (info && info.kind && !EXPECTED[slot].includes(info.kind)) {
      list.push(both('kind.mismatch', { kind: t(`kind.${info.kind}`), expected: t(`kind.${EXPECTED[slot][0]}`) }));
    }
    for (const w of list) warn.append(el('li', { text: pick(w) }));
  }
  if (slot === 'att') {
    renderAttSource();
    return;
  }
  if (slot === 'acc') $('g-source').value = f ? f.name : '–';
  const canvas = $(`plot-${slot}-series`);
  if (info && info.series) {
    figures.series(canvas, { ...info.series, unit: slot === 'mag' ? 'gauss' : 'm/s2' }, plotError(slot));
  } else if (!f) figures.clear(canvas);
}

export async function handleParams(exp, file) {
  const box = `err-${exp}-cal`;
  let values;
  try {
    const bytes = new Uint8Array(await file.arrayBuffer());
    values = lab.readParams(bytes);
  } catch (e) {
    // A log dropped on the .params input goes where it belongs, and the page says so.
    if (e.code === 'params.binary_log') {
      setMsg(box, both('params.routed', { file: file.name, format: e.params?.format ?? '?' }), 'info');
      return handleFile(exp, file, { routed: true });
    }
    setMsg(box, bilingual(e));
    return;
  }
  const names = calNames(exp);
  let n = 0;
  for (const name of names) {
    if (values && values[name] != null && Number.isFinite(Number(values[name]))) {
      /** @type {HTMLInputElement} */ (document.querySelector(`[name="${name}"]`)).value = String(values[name]);
      n++;
    }
  }
  const prefix = exp === 'mag' ? 'CAL_MAG0_' : 'CAL_ACC0_';
  if (n) {
    setMsg(box, both('params.filled', { n, file: file.name }), 'info');
    setCalFrom(exp, { source: 'params', file: file.name, log: state.files[exp]?.name });
  }
  else setMsg(box, both('params.none', { prefix, file: file.name }));
  saveSoon();
  if (n) scheduleFit(exp);
}

export async function loadSample(slot) {
  const seed = state.nextSeed++;
  saveSoon();
  try {
    const sim = await state.engine.call('simulate', { kind: slot, seed }, { tag: `sample-${slot}` });
    const truth = sim.truth;
    const name = `sample-${slot}-${seed}.bin`;
    for (const [param, value] of Object.entries(truth.cal)) {
      const input = /** @type {HTMLInputElement | null} */ (document.querySelector(`input[name="${param}"]`));
      if (input) input.value = String(value);
    }
    setCalFrom(slot, { source: 'sample', file: name, log: name });
    await loadBytes(slot, name, sim.bytes, { truth, persist: true });
  } catch (e) {
    if (e.code !== 'cancelled') setMsg(`err-${slot}-file`, bilingual(e));
  }
}

/**
 * A finished live capture arrives here as the course logger's .bin, and is loaded into its
 * tab exactly as a dropped file would be. Its CAL fields never keep another recording's
 * values: the line beside them says whether PX4 had calibrated the stream (and so which
 * values the fit still needs) or that the stream was raw (identity, nothing to undo).
 */
export function deliverCapture(sensor, name, buf, { stream, board = null }) {
  const slot = sensor === 'mag' ? 'mag' : 'acc';
  const [streamName, calibration] = stream ?? ['?', 'calibrated'];
  const calibrated = calibration === 'calibrated' || (slot === 'acc' && calibration === 'mag_uncalibrated');
  // The board's own values ([[name, value]], read over MAVLink): exactly what it applied.
  const names = calNames(slot);
  const values = new Map(board ?? []);
  if (calibrated && names.every((n) => values.has(n))) {
    for (const n of names) /** @type {HTMLInputElement} */ (document.querySelector(`[name="${n}"]`)).value = String(values.get(n));
    setCalFrom(slot, { source: 'board', log: name });
  } else calForNewLog(slot, name);
  loadBytes(slot, name, buf, { persist: true, stream: calibrated ? streamName : null });
  selectTab(slot);
}

export async function restoreFiles() {
  let any = false;
  for (const slot of /** @type {const} */ (['acc', 'att', 'mag'])) {
    const rec = await loadFile(slot);
    if (rec && rec.bytes) {
      any = true;
      loadBytes(slot, rec.name, rec.bytes, { truth: rec.truth ?? null, stream: rec.stream ?? null });
    }
  }
  return any;
}
