// The page: DOM, state, tabs, debounced re-fits, persistence. The worker (worker.js) computes;
// this thread only reads the form, renders numbers and draws the plots (plots.js).

import init, * as lab from './pkg/imucal_wasm.js';
import { t, pick, both, translate, setLang, lang, initialLang } from './i18n.js';
import * as plots from './plots.js';
import { Engine } from './engine.js';
import * as store from './store.js';
import * as capture from './capture.js';
import { exportText } from './exports.js';

const $ = (id) => document.getElementById(id);
const AXES = ['x', 'y', 'z'];
const ACC_CAL = ['XOFF', 'YOFF', 'ZOFF', 'XSCALE', 'YSCALE', 'ZSCALE'].map((s) => `CAL_ACC0_${s}`);
const MAG_CAL = ['XOFF', 'YOFF', 'ZOFF', 'XSCALE', 'YSCALE', 'ZSCALE', 'XODIAG', 'YODIAG', 'ZODIAG'].map((s) => `CAL_MAG0_${s}`);
const OPTION_FIELDS = ['model', 'start', 'points', 'jacobian', 'init', 'p_min', 'p_max', 'dp', 'max_iterations', 'tol_gradient', 'tol_step'];
const DEBOUNCE_MS = 300;
const SLOT_EXP = { acc: 'acc', att: 'att', mag: 'mag' };

const state = {
  tab: 'acc',
  large: false,
  files: { acc: null, att: null, mag: null }, // {name, info, truth, bad}
  res: { acc: null, g: null, att: null, mag: null }, // the last good result of each
  stale: { acc: false, g: false, att: false, mag: false },
  status: { acc: null, g: null, att: null, mag: null }, // {key, vars} | {progress}
  running: { acc: false, g: false, att: false, mag: false },
  gen: { acc: 0, g: 0, att: 0, mag: 0, 'inspect-acc': 0, 'inspect-att': 0, 'inspect-mag': 0 },
  msgs: {}, // message box id → {msg: {en, zh}, kind}
  fitBox: {}, // experiment → the message box its last fit error went to
  warnings: { acc: [], mag: [], att: [] },
  // Where each sensor's CAL_* values came from: {source: 'none' | 'sample' | 'typed' |
  // 'params' | 'board', file (the sample or .params file), log (the log they were set for),
  // stream (a live capture's IMU stream, when PX4 had calibrated it)}.
  calFrom: { acc: { source: 'none' }, mag: { source: 'none' } },
};
let engine = null;
let nextSeed = 1;
let captureReady = false;

// ---------------------------------------------------------------- messages

function bilingual(e) {
  if (e && typeof e === 'object' && 'en' in e && !('message' in e)) return { en: e.en, zh: e.zh || e.en };
  const en = e && e.message ? String(e.message) : String(e);
  return { en, zh: e && e.zh ? String(e.zh) : en };
}

function setMsg(id, msg, kind = 'error') {
  const el = $(id);
  if (!el) return;
  if (msg) state.msgs[id] = { msg, kind };
  else delete state.msgs[id];
  renderMsg(id);
}

function renderMsg(id) {
  const el = $(id);
  const m = state.msgs[id];
  el.hidden = !m;
  el.textContent = m ? pick(m.msg) : '';
  el.classList.toggle('info', !!m && m.kind === 'info');
  el.classList.toggle('error', !m || m.kind !== 'info');
  el.setAttribute('role', m && m.kind === 'info' ? 'status' : 'alert');
}

function banner(msg) {
  state.msgs.banner = msg ? { msg, kind: 'error' } : undefined;
  const el = $('banner');
  el.hidden = !msg;
  el.textContent = msg ? pick(msg) : '';
}

/** Where a fit error belongs: the file, the CAL fields, the options, or the result. */
function errorBox(exp, e) {
  const code = String(e.code || '');
  const base = exp === 'g' ? 'acc' : exp;
  if (/^(mwlog|mat|matfile|csv|input|file|samples|tlog)\b/.test(code)) return exp === 'att' ? 'err-att-file' : `err-${base}-file`;
  if (/(^|\.)(cal|px4|undo|g)(\.|$)|cal_|gravity/.test(code)) return exp === 'att' ? 'err-att-file' : `err-${base}-cal`;
  if (/^(request|options|lm)\b|init|p_min|p_max|bound|tolerance|iterations/.test(code)) return 'err-options';
  if (exp === 'att') return 'err-att-file';
  return `err-${exp}-fit`;
}

// ---------------------------------------------------------------- formatting

function fmt(v, d = 6) {
  if (v == null || !Number.isFinite(Number(v))) return '—';
  const x = Number(v);
  return (Object.is(x, -0) ? 0 : x).toFixed(d);
}

function fmtCost(v) {
  if (v == null || !Number.isFinite(v)) return '—';
  if (v === 0) return '0';
  const a = Math.abs(v);
  return a >= 1e-3 && a < 1e5 ? String(Number(v.toPrecision(5))) : v.toExponential(4);
}

function el(tag, attrs = {}, ...children) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) {
    if (v == null || v === false) continue;
    if (k === 'class') e.className = v;
    else if (k === 'text') e.textContent = v;
    else if (k.startsWith('data-')) e.setAttribute(k, v);
    else e.setAttribute(k, v === true ? '' : v);
  }
  for (const c of children) if (c != null) e.append(c);
  return e;
}

function row(cells, head = false) {
  return el('tr', {}, ...cells.map((c, i) => (typeof c === 'object' && c && c.nodeType ? c : el(head || i === 0 ? 'th' : 'td', { scope: head ? 'col' : i === 0 ? 'row' : null, text: c }))));
}

function td(text, q, cls) {
  return el('td', { 'data-q': q, class: cls, text });
}

// ---------------------------------------------------------------- form

function fieldValue(name) {
  const input = document.querySelector(`[name="${name}"]:not([type=radio])`) || document.querySelector(`[name="${name}"]:checked`);
  return input ? input.value : '';
}

function fieldLabel(name) {
  const input = document.querySelector(`[name="${name}"]`);
  const label = input && input.id ? document.querySelector(`label[for="${input.id}"]`) : null;
  return label ? label.textContent.replace(/\s+/g, ' ').trim() : name;
}

class InputError extends Error {
  constructor(box, msg, field) {
    super(msg.en);
    this.msg = msg;
    this.box = box;
    this.field = field;
  }
}

function number(name, box, { positive = false, integer = false } = {}) {
  const raw = fieldValue(name).trim().replace(/^−/, '-').replace(',', '.');
  const v = raw === '' ? NaN : Number(raw);
  const field = fieldLabel(name);
  if (!Number.isFinite(v)) throw new InputError(box, both('err.number', { field, value: fieldValue(name) }), name);
  if (integer && (!Number.isInteger(v) || v < 1)) throw new InputError(box, both('err.integer', { field }), name);
  if (positive && !(v > 0)) throw new InputError(box, both('err.positive', { field }), name);
  return v;
}

function list(name, box) {
  const raw = fieldValue(name).trim();
  if (!raw) return null;
  const parts = raw.split(/[\s,;]+/).filter(Boolean).map((s) => Number(s.replace(/^−/, '-')));
  if (!parts.length || parts.some((v) => !Number.isFinite(v))) throw new InputError(box, both('err.list', { field: fieldLabel(name) }), name);
  return parts;
}

function markInvalid(names) {
  for (const input of document.querySelectorAll('input[aria-invalid="true"]')) input.removeAttribute('aria-invalid');
  for (const n of names) document.querySelector(`[name="${n}"]`)?.setAttribute('aria-invalid', 'true');
}

/** The fit request of `exp` from the form, or throws InputError. */
function buildRequest(exp) {
  const sensor = exp === 'mag' ? 'mag' : 'acc';
  const calBox = `err-${sensor}-cal`;
  const cal = {};
  for (const name of sensor === 'mag' ? MAG_CAL : ACC_CAL) {
    cal[name] = number(name, calBox, { positive: /SCALE$/.test(name) });
  }
  const g = sensor === 'mag' ? 1 : number('g', calBox, { positive: true });
  const box = 'err-options';
  return {
    g,
    cal,
    undo: fieldValue('undo') || 'course',
    model: fieldValue('model') || 'diag',
    start: fieldValue('start') || 'given',
    init: list('init', box),
    p_min: list('p_min', box),
    p_max: list('p_max', box),
    dp: number('dp', box),
    jacobian: fieldValue('jacobian') || 'analytic',
    max_iterations: number('max_iterations', box, { integer: true }),
    tol_gradient: number('tol_gradient', box),
    tol_step: number('tol_step', box),
    points: fieldValue('points') || 'auto',
  };
}

/** Validates every field of `exp` and shows the problems next to them; returns the request or null. */
function requestOrShow(exp) {
  const sensor = exp === 'mag' ? 'mag' : 'acc';
  try {
    const req = buildRequest(exp);
    setMsg(`err-${sensor}-cal`, null);
    if (state.msgs['err-options']?.input) setMsg('err-options', null);
    markInvalid(invalidNames(exp === 'mag' ? 'acc' : 'mag'));
    return req;
  } catch (e) {
    if (!(e instanceof InputError)) throw e;
    setMsg(e.box, e.msg);
    if (e.box === 'err-options') state.msgs['err-options'].input = true;
    markInvalid([e.field, ...invalidNames(exp === 'mag' ? 'acc' : 'mag')]);
    return null;
  }
}

/** The fields of the other sensor that are currently invalid (so marking one keeps the other). */
function invalidNames(sensor) {
  try {
    buildRequest(sensor);
    return [];
  } catch (e) {
    return e instanceof InputError && e.box !== 'err-options' ? [e.field] : [];
  }
}

// ---------------------------------------------------------------- settings

function allFormInputs() {
  return [...document.querySelectorAll('main input[name]:not([type=file]), main select[name]')];
}

function collectSettings() {
  const fields = {};
  for (const input of allFormInputs()) {
    if (input.type === 'radio') {
      if (input.checked) fields[input.name] = input.value;
    } else fields[input.name] = input.value;
  }
  return { lang: lang(), tab: state.tab, large: state.large, fields, seed: nextSeed, calFrom: state.calFrom };
}

let saveTimer = 0;
function saveSoon() {
  if (saveTimer) clearTimeout(saveTimer);
  else store.pending(1);
  saveTimer = setTimeout(() => {
    saveTimer = 0;
    store.saveSettings(collectSettings());
    store.pending(-1);
  }, 150);
}

function applySettings(s) {
  if (!s) return;
  if (s.fields) {
    for (const input of allFormInputs()) {
      if (!(input.name in s.fields)) continue;
      if (input.type === 'radio') input.checked = input.value === s.fields[input.name];
      else input.value = s.fields[input.name];
    }
  }
  if (s.large) setLarge(true);
  if (s.seed) nextSeed = s.seed;
  if (s.calFrom?.acc && s.calFrom?.mag) state.calFrom = s.calFrom;
  if (s.tab) state.tab = s.tab;
}

// ---------------------------------------------------------------- tabs, language, type size

const TABS = ['acc', 'g', 'mag', 'live'];

function selectTab(name, focus = false) {
  if (!TABS.includes(name)) name = 'acc';
  state.tab = name;
  for (const tab of TABS) {
    const b = $(`tab-${tab}`);
    const on = tab === name;
    b.setAttribute('aria-selected', String(on));
    b.tabIndex = on ? 0 : -1;
    $(`panel-${tab}`).hidden = !on;
    if (on && focus) b.focus();
  }
  // The fit options concern the three experiments, not the live capture.
  $('options').hidden = name === 'live';
  plots.redrawAll($(`panel-${name}`));
  saveSoon();
}

function setLarge(on) {
  state.large = on;
  document.documentElement.classList.toggle('large', on);
  $('large-toggle').setAttribute('aria-pressed', String(on));
}

function switchLang(l) {
  setLang(l);
  const url = new URL(location.href);
  if (url.searchParams.has('lang')) {
    url.searchParams.set('lang', l);
    history.replaceState(null, '', url);
  }
  renderAll();
  saveSoon();
}

function renderLangButton() {
  const b = $('lang-toggle');
  const other = lang() === 'zh' ? 'en' : 'zh';
  b.textContent = other === 'zh' ? '中文' : 'English';
  b.lang = other === 'zh' ? 'zh-CN' : 'en';
  b.dataset.to = other;
}

function renderAll() {
  translate();
  renderLangButton();
  document.title = `imucal · ${t('app.title')}`;
  for (const id of Object.keys(state.msgs)) if (id === 'banner') banner(state.msgs.banner?.msg);
  else renderMsg(id);
  for (const slot of ['acc', 'att', 'mag']) renderFile(slot);
  renderCalFrom('acc');
  renderCalFrom('mag');
  renderFit('acc');
  renderFit('mag');
  renderG();
  renderAtt();
  for (const exp of ['acc', 'g', 'mag']) renderStatus(exp);
  if (captureReady) capture.render();
  plots.redrawAll();
}

// ---------------------------------------------------------------- status and progress

function setStatus(exp, status) {
  state.status[exp] = status;
  renderStatus(exp);
}

function renderStatus(exp) {
  const prog = $(`prog-${exp}`);
  const text = $(`prog-${exp}-text`);
  if (!prog) return;
  const s = state.status[exp];
  const cancel = $(`cancel-${exp}`);
  if (cancel) cancel.hidden = !state.running[exp];
  $(`status-${exp}`).classList.toggle('running', state.running[exp]);
  if (!s) {
    prog.hidden = true;
    text.textContent = '';
    return;
  }
  prog.hidden = !state.running[exp] && !s.progress;
  if (s.progress) {
    const max = Math.max(1, Number(fieldValue('max_iterations')) || 100);
    prog.max = max;
    prog.value = Math.min(max, s.progress.iteration);
    text.textContent = t('res.iter_progress', {
      i: s.progress.iteration,
      cost: fmtCost(s.progress.cost),
      lambda: Number(s.progress.lambda).toExponential(1),
    });
    if (!state.running[exp]) prog.hidden = true;
  } else {
    if (state.running[exp]) prog.removeAttribute('value');
    text.textContent = t(s.key, s.vars);
  }
}

function setRunning(exp, on) {
  state.running[exp] = on;
  renderStatus(exp);
}

function setStale(exp, on) {
  state.stale[exp] = on && !!state.res[exp];
  const badge = $(`stale-${exp === 'att' ? 'g' : exp}`);
  if (badge) badge.hidden = !(state.stale[exp] || (exp === 'g' && state.stale.att));
  const card = exp === 'acc' ? $('res-acc') : exp === 'mag' ? $('res-mag') : $('panel-g');
  card?.classList.toggle('is-stale', !!badge && !badge.hidden);
}

// ---------------------------------------------------------------- where the CAL values came from

const IDENTITY = { OFF: 0, SCALE: 1, ODIAG: 0 };

function calNames(sensor) {
  return sensor === 'mag' ? MAG_CAL : ACC_CAL;
}

function setCalFrom(sensor, from) {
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
function calForNewLog(sensor, log, stream = null) {
  const from = state.calFrom[sensor];
  if (from.source === 'typed' || from.source === 'params') {
    renderCalFrom(sensor);
    return;
  }
  for (const name of calNames(sensor)) {
    document.querySelector(`[name="${name}"]`).value = String(IDENTITY[name.replace(/^CAL_(ACC|MAG)0_[XYZ]/, '')]);
  }
  setCalFrom(sensor, { source: 'none', log, stream });
}

function renderCalFrom(sensor) {
  const box = $(`cal-from-${sensor}`);
  if (!box) return;
  const from = state.calFrom[sensor];
  const log = state.files[sensor]?.name ?? '–';
  const prefix = sensor === 'mag' ? 'CAL_MAG0_' : 'CAL_ACC0_';
  let text;
  if (from.source === 'sample') text = t('cal.from_sample', { file: from.file });
  else if (from.source === 'params') text = t('cal.from_params', { file: from.file });
  else if (from.source === 'typed') text = t('cal.from_typed');
  else if (from.stream) text = t('cal.none_calibrated', { log, stream: from.stream, prefix });
  else text = t('cal.none', { log, prefix });
  if ((from.source === 'typed' || from.source === 'params') && from.log && from.log !== log) text += ` ${t('cal.other_log', { other: from.log, log })}`;
  box.textContent = text;
  box.dataset.source = from.source;
  box.classList.toggle('warn', from.source === 'none' && !!from.stream);
}

// ---------------------------------------------------------------- files

async function handleFile(slot, file) {
  if (!file) return;
  if (/\.params$/i.test(file.name) && slot !== 'att') return handleParams(slot, file);
  let buf;
  try {
    buf = await file.arrayBuffer();
  } catch (e) {
    setMsg(`err-${slot}-file`, both('err.read', { detail: e.message }));
    return;
  }
  if (slot !== 'att') calForNewLog(slot, file.name);
  await loadBytes(slot, file.name, buf, { persist: true });
}

async function loadBytes(slot, name, buf, { truth = null, persist = false } = {}) {
  state.files[slot] = { name, truth, info: null, bad: false, size: buf.byteLength };
  state.warnings[slot] = [];
  // The worker stores the file for the next visit (a copy of a large file into IndexedDB
  // blocked this thread for 60-120 ms).
  const kept = engine.setFile(slot, buf, persist ? { name, truth } : null);
  setMsg(`err-${slot}-file`, null);
  if (persist) {
    store.pending(1);
    // Only a file too big to keep changes the panel; redrawing it otherwise costs a long task.
    kept.then((ok) => {
      store.pending(-1);
      if (ok !== false) return;
      state.warnings[slot].push(both('file.too_big', { mb: store.MAX_KEPT_BYTES >> 20 }));
      renderFile(slot);
    });
  }
  renderFile(slot);
  if (slot !== 'att') renderCalFrom(slot);
  await inspect(slot);
}

async function inspect(slot) {
  const tag = `inspect-${slot}`;
  const gen = ++state.gen[tag];
  const exp = slot === 'att' ? 'g' : slot;
  engine.cancel(tag, { gentle: true });
  if (slot !== 'att') setStatus(exp, { key: 'file.reading' });
  setRunning(exp, true);
  try {
    const info = await engine.call('inspect', { slot }, { tag });
    if (gen !== state.gen[tag]) return;
    state.files[slot].info = info;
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
      setStale('att', true);
    } else setStale(slot, true);
    return;
  }
  setRunning(exp, false);
  if (slot === 'acc') scheduleFit('acc', 0);
  else if (slot === 'mag') scheduleFit('mag', 0);
  else scheduleFit('att', 0);
}

const EXPECTED = { acc: ['acc', 'points', 'stream'], mag: ['mag', 'points'], att: ['attitude', 'stream', 'acc', 'points'] };

function renderFile(slot) {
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
    if (info.wall_clock_s != null) add('hdr.clock', new Date(info.wall_clock_s * 1000).toISOString().replace('T', ' ').slice(0, 19), 'clock');
    add('hdr.timestamps', t(info.has_timestamps ? 'hdr.yes' : 'hdr.no'), 'timestamps');
    if (info.logged_points != null) add('hdr.logged', String(info.logged_points), 'logged_points');
    if (info.kind) add('hdr.kind', t(`kind.${info.kind}`), 'kind');
  }
  const warn = $(`warn-${slot}-file`);
  if (warn) {
    warn.textContent = '';
    const list = [...(info?.warnings ?? []), ...(state.warnings[slot] ?? [])];
    if (info && info.kind && !EXPECTED[slot].includes(info.kind)) {
      list.push(both('kind.mismatch', { kind: t(`kind.${info.kind}`), expected: t(`kind.${slot}`) }));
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
    const s = info.series;
    const rows = s.rows.map((r) => (r instanceof Float64Array ? r : Float64Array.from(r)));
    const index = s.index instanceof Float64Array ? s.index : Float64Array.from(s.index ?? []);
    const marks = Float64Array.from(s.marks ?? []);
    const labels = () => ({
      title: t(slot === 'mag' ? 'plot.series_title_mag' : 'plot.series_title'),
      x: t('plot.record'),
      y: t(slot === 'mag' ? 'plot.mag_y' : 'plot.acc_y'),
      series: AXES.map((a) => `${slot === 'mag' ? 'm' : 'a'}_${a}`),
    });
    plots.series(canvas, rows, index, marks, labels, plotError(slot));
  } else if (!f || f.bad) {
    if (!f) plots.clear(canvas);
  }
}

function renderAttSource() {
  const f = state.files.att;
  $('name-att').value = f ? f.name : `– ${t('att.using_acc')}`;
}

function plotError(exp) {
  return (e) => {
    const box = exp === 'att' ? 'err-att-file' : exp === 'g' ? 'err-g-fit' : `err-${exp}-fit`;
    setMsg(box, bilingual(e));
  };
}

async function handleParams(exp, file) {
  const box = `err-${exp}-cal`;
  let obj;
  try {
    const bytes = new Uint8Array(await file.arrayBuffer());
    obj = lab.readParams(bytes);
  } catch (e) {
    setMsg(box, bilingual(e));
    return;
  }
  const names = exp === 'mag' ? MAG_CAL : ACC_CAL;
  const values = obj instanceof Map ? Object.fromEntries(obj) : obj;
  let n = 0;
  for (const name of names) {
    if (values && values[name] != null && Number.isFinite(Number(values[name]))) {
      document.querySelector(`[name="${name}"]`).value = String(values[name]);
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

async function loadSample(slot) {
  const seed = nextSeed++;
  saveSoon();
  try {
    const sim = await engine.call('simulate', { kind: slot, seed }, { tag: `sample-${slot}` });
    const truth = sim.truth;
    const name = `sample-${slot}-${seed}.bin`;
    for (const [param, value] of Object.entries(truth.cal)) {
      const input = document.querySelector(`input[name="${param}"]`);
      if (input) input.value = String(value);
    }
    setCalFrom(slot, { source: 'sample', file: name, log: name });
    await loadBytes(slot, name, sim.bytes, { truth, persist: true });
  } catch (e) {
    if (e.code !== 'cancelled') setMsg(`err-${slot}-file`, bilingual(e));
  }
}

// ---------------------------------------------------------------- fits

const timers = {};
const pendingTimers = new Set();

/** <html data-busy="1"> while a fit waits for its debounce or the worker is computing. */
function refreshBusy() {
  const busy = pendingTimers.size > 0 || (engine && (engine.running || engine.queue.length));
  document.documentElement.dataset.busy = busy ? '1' : '0';
}

function scheduleFit(exp, delay = DEBOUNCE_MS) {
  clearTimeout(timers[exp]);
  pendingTimers.add(exp);
  refreshBusy();
  timers[exp] = setTimeout(() => {
    pendingTimers.delete(exp);
    refreshBusy();
    if (exp === 'acc') runFit('acc');
    else if (exp === 'mag') runFit('mag');
    else if (exp === 'att') runAtt();
  }, delay);
}

function clearFitError(exp) {
  const box = state.fitBox[exp];
  if (box) setMsg(box, null);
  delete state.fitBox[exp];
}

function showFitError(exp, e) {
  clearFitError(exp);
  const box = errorBox(exp, e);
  state.fitBox[exp] = box;
  setMsg(box, bilingual(e));
}

async function runFit(exp) {
  const gen = ++state.gen[exp];
  const f = state.files[exp];
  // The fields are checked even without a usable file, so a typo shows at once.
  const request = requestOrShow(exp);
  if (request && (!f || f.bad || !f.info)) return;
  if (!request) {
    engine.cancel(exp, { gentle: true });
    setRunning(exp, false);
    setStatus(exp, null);
    setStale(exp, true);
    if (exp === 'acc') {
      setStale('g', true);
      setStale('att', true);
    }
    return;
  }
  engine.cancel(exp, { gentle: true });
  setRunning(exp, true);
  setStatus(exp, { key: 'res.running' });
  const t0 = performance.now();
  try {
    const out = await engine.call(exp === 'mag' ? 'fitMag' : 'fitAcc', { slot: exp, request }, {
      tag: exp,
      onProgress: (p) => {
        if (gen === state.gen[exp]) setStatus(exp, { progress: p });
      },
    });
    if (gen !== state.gen[exp]) return;
    out.truth = f.truth;
    out.fileName = f.name;
    state.res[exp] = out;
    clearFitError(exp);
    setStale(exp, false);
    setRunning(exp, false);
    setStatus(exp, { key: 'res.done', vars: { ms: Math.round(performance.now() - t0) } });
    renderFit(exp);
  } catch (e) {
    if (gen !== state.gen[exp]) return;
    setRunning(exp, false);
    if (e.code === 'cancelled') {
      setStatus(exp, { key: 'res.cancelled' });
    } else {
      setStatus(exp, null);
      showFitError(exp, e);
    }
    setStale(exp, true);
    if (exp === 'acc') {
      setStale('g', true);
      setStale('att', true);
    }
    return;
  }
  if (exp === 'acc') runG(request);
}

async function runG(request) {
  const gen = ++state.gen.g;
  engine.cancel('g', { gentle: true });
  setRunning('g', true);
  setStatus('g', { key: 'res.running' });
  try {
    const out = await engine.call('compareG', { slot: 'acc', request }, { tag: 'g' });
    if (gen !== state.gen.g) return;
    state.res.g = out;
    clearFitError('g');
    setStale('g', false);
    setRunning('g', false);
    setStatus('g', null);
    renderG();
  } catch (e) {
    if (gen !== state.gen.g) return;
    setRunning('g', false);
    setStatus('g', e.code === 'cancelled' ? { key: 'res.cancelled' } : null);
    if (e.code !== 'cancelled') showFitError('g', e);
    setStale('g', true);
    setStale('att', true);
    return;
  }
  runAtt();
}

async function runAtt() {
  const gen = ++state.gen.att;
  const g = state.res.g;
  if (!g || state.stale.g) return;
  const att = state.files.att;
  if (att && (att.bad || !att.info)) return;
  const slot = att ? 'att' : 'acc';
  const cal = (r) => ({ scale: Array.from(r.report.scale), bias: Array.from(r.report.bias) });
  engine.cancel('att', { gentle: true });
  try {
    const out = await engine.call('attitude', { slot, cals: [cal(g.g98), cal(g.g1)] }, { tag: 'att' });
    if (gen !== state.gen.att) return;
    out.source = slot;
    state.res.att = out;
    clearFitError('att');
    setStale('att', false);
    renderAtt();
  } catch (e) {
    if (gen !== state.gen.att || e.code === 'cancelled') return;
    showFitError('att', e);
    setStale('att', true);
  }
}

// ---------------------------------------------------------------- results

function unitsFor(exp) {
  return exp === 'mag'
    ? { b: t('res.normalised'), resid: t('res.normalised'), cost: `${t('res.normalised')}²` }
    : { b: 'm/s²', resid: 'm/s²', cost: '(m/s²)²' };
}

function renderFit(exp) {
  const body = $(`body-${exp}`);
  const out = state.res[exp];
  body.textContent = '';
  const canvases = exp === 'mag' ? ['plot-mag-resid', 'plot-mag-index', 'plot-mag-sphere'] : ['plot-acc-resid', 'plot-acc-index'];
  if (!out) {
    body.append(el('p', { class: 'note', text: t('res.none') }));
    for (const id of canvases) plots.clear($(id));
    return;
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

  // the simulated sample's true values
  if (out.truth && out.truth.scale) {
    // The magnetometer is fitted normalised: K × (true field / mean norm) and b in gauss
    // are what compare with the simulator's truth.
    const m = exp === 'mag' && res.mean_norm > 0 && out.truth.magnitude > 0 ? out.truth.magnitude / res.mean_norm : 1;
    const fittedB = exp === 'mag' && res.bias_gauss ? res.bias_gauss : r.bias;
    const bUnit = exp === 'mag' ? 'gauss' : 'm/s²';
    const tt = el('table', { class: 'num truth' });
    tt.append(el('caption', { text: t('res.truth_h') }));
    tt.append(el('thead', {}, row([t('res.axis'), `K ${t('res.truth')}`, `K ${t('res.fitted')}`, `b ${t('res.truth')} (${bUnit})`, `b ${t('res.fitted')} (${bUnit})`], true)));
    const b2 = el('tbody');
    for (let i = 0; i < 3; i++) b2.append(row([el('th', { scope: 'row', text: AXES[i] }), td(fmt(out.truth.scale[i]), `tK${i}`), td(fmt(r.scale[i] * m), `fK${i}`), td(fmt(out.truth.bias[i]), `tb${i}`), td(fmt(fittedB[i]), `fb${i}`)]));
    tt.append(b2);
    body.append(el('div', { class: 'table-wrap truth-wrap' }, tt));
    if (exp === 'mag') body.append(el('p', { class: 'note', text: t('res.truth_mag_note') }));
  }

  if (exp === 'acc') renderPoints(res);
  const card = $(`res-${exp}`);
  card.dataset.file = out.fileName ?? '';
  card.dataset.count = String(Number(card.dataset.count || 0) + 1);
  drawFit(exp);
}

function termination(code) {
  const key = `term.${code}`;
  const text = t(key);
  return text === key ? String(code) : text;
}

/** The fitted points as the core gives them: flat x, y, z (after the undo) and their norms. */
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

function drawFit(exp) {
  const out = state.res[exp];
  if (!out) return;
  const p = out.plot;
  const onError = plotError(exp);
  const mag = exp === 'mag';
  const series = mag && p.residualsPx4 ? [p.residualsBefore, p.residualsPx4, p.residualsAfter] : [p.residualsBefore, p.residualsAfter];
  plots.residuals($(`plot-${exp}-resid`), series, () => ({
    title: t('plot.resid_title'),
    x: t('plot.point'),
    y: t(mag ? 'plot.resid_y_mag' : 'plot.resid_y_acc'),
    series: mag && p.residualsPx4 ? [t('plot.raw'), t('plot.px4'), t('plot.after')] : [t(mag ? 'plot.raw' : 'plot.before'), t('plot.after')],
  }), onError);
  plots.index($(`plot-${exp}-index`), p.costs, () => ({
    title: t('plot.index_title'),
    x: t('plot.iteration'),
    y: t('plot.cost'),
    series: [t('res.before'), t('res.after')],
  }), onError);
  if (mag && p.pointsBefore && p.pointsAfter) {
    plots.sphere($('plot-mag-sphere'), p.pointsBefore, p.pointsAfter, () => ({
      title: t('plot.sphere_title'),
      series: [t('plot.raw'), t('plot.after')],
    }), onError);
  }
}

function renderG() {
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

function renderAtt() {
  renderAttSource();
  const out = state.res.att;
  const canvas = $('plot-att');
  const diff = $('att-diff');
  if (!out) {
    plots.clear(canvas);
    diff.textContent = '';
    return;
  }
  const [p, r] = out.maxDiff;
  diff.textContent = t(Math.max(p, r) < 0.01 ? 'att.diff' : 'att.diff_big', { p: p.toExponential(2), r: r.toExponential(2), n: out.n });
  diff.dataset.maxdiff = String(Math.max(p, r));
  diff.dataset.source = out.source === 'att' ? state.files.att?.name ?? '' : state.files.acc?.name ?? '';
  plots.attitude(canvas, out.series, () => ({
    title: t('plot.att_title'),
    x: t('plot.sample'),
    y: t('plot.angle'),
    series: [t('plot.pitch98'), t('plot.roll98'), t('plot.pitch1'), t('plot.roll1')],
  }), plotError('att'));
}

// ---------------------------------------------------------------- exports

const EXT = { params: 'params', matlab: 'm', json: 'json', csv: 'csv' };

async function exportResult(exp, format) {
  const out = state.res[exp];
  const box = `err-${exp}-fit`;
  if (!out) return setMsg(box, both('export.none'));
  if (state.stale[exp]) return setMsg(box, both('export.stale'));
  let text;
  try {
    text = await engine.call('export', { exp, format, of: out.jobId }, { tag: `export-${exp}` });
  } catch (e) {
    if (e.code !== 'worker.no_result' || !out.full) return setMsg(box, bilingual(e));
    try {
      text = exportText(out.result, exp, format);
    } catch (e2) {
      return setMsg(box, bilingual(e2));
    }
  }
  const type = format === 'json' ? 'application/json' : format === 'csv' ? 'text/csv' : 'text/plain';
  plots.download(new Blob([text], { type: `${type};charset=utf-8` }), `imucal-${exp}.${EXT[format]}`);
}

// ---------------------------------------------------------------- wiring

function wire() {
  const tablist = document.querySelector('[role=tablist]');
  tablist.addEventListener('click', (e) => {
    const b = e.target.closest('[role=tab]');
    if (b) selectTab(b.dataset.tab);
  });
  tablist.addEventListener('keydown', (e) => {
    const i = TABS.indexOf(state.tab);
    let j = null;
    if (e.key === 'ArrowRight') j = (i + 1) % TABS.length;
    else if (e.key === 'ArrowLeft') j = (i + TABS.length - 1) % TABS.length;
    else if (e.key === 'Home') j = 0;
    else if (e.key === 'End') j = TABS.length - 1;
    if (j == null) return;
    e.preventDefault();
    selectTab(TABS[j], true);
  });

  $('lang-toggle').addEventListener('click', () => switchLang(lang() === 'zh' ? 'en' : 'zh'));
  $('large-toggle').addEventListener('click', () => {
    setLarge(!state.large);
    saveSoon();
    requestAnimationFrame(() => plots.redrawAll());
  });

  for (const slot of ['acc', 'att', 'mag']) {
    $(`file-${slot}`).addEventListener('change', (e) => {
      const file = e.target.files[0];
      e.target.value = '';
      handleFile(slot, file);
    });
  }
  for (const exp of ['acc', 'mag']) {
    $(`params-${exp}`).addEventListener('change', (e) => {
      const file = e.target.files[0];
      e.target.value = '';
      if (file) handleParams(exp, file);
    });
    $(`sample-${exp}`).addEventListener('click', () => loadSample(exp));
    $(`cancel-${exp}`).addEventListener('click', () => {
      engine.cancel(exp);
      engine.cancel(`inspect-${exp}`);
    });
  }
  for (const zone of document.querySelectorAll('.drop')) {
    zone.addEventListener('dragenter', (e) => {
      e.preventDefault();
      zone.classList.add('over');
    });
    zone.addEventListener('dragover', (e) => {
      e.preventDefault();
      if (e.dataTransfer) e.dataTransfer.dropEffect = 'copy';
    });
    zone.addEventListener('dragleave', () => zone.classList.remove('over'));
    zone.addEventListener('drop', (e) => {
      e.preventDefault();
      zone.classList.remove('over');
      const file = e.dataTransfer?.files?.[0];
      if (!file) return;
      if (zone.dataset.params) handleParams(zone.dataset.params, file);
      else handleFile(zone.dataset.slot, file);
    });
  }
  // A file dropped anywhere else must not navigate away from the page.
  window.addEventListener('dragover', (e) => e.preventDefault());
  window.addEventListener('drop', (e) => e.preventDefault());

  const main = $('main');
  main.addEventListener('input', (e) => {
    const input = e.target;
    if (!input.name || input.type === 'file' || input.closest('#panel-live')) return;
    saveSoon();
    const sensor = /^CAL_ACC0_/.test(input.name) ? 'acc' : /^CAL_MAG0_/.test(input.name) ? 'mag' : null;
    if (sensor) setCalFrom(sensor, { source: 'typed', log: state.files[sensor]?.name });
    if (input.dataset.exp === 'acc') scheduleFit('acc');
    else if (input.dataset.exp === 'mag') scheduleFit('mag');
    else if (OPTION_FIELDS.includes(input.name) || input.name === 'undo') {
      scheduleFit('acc');
      scheduleFit('mag');
    }
  });
  main.addEventListener('change', (e) => {
    const input = e.target;
    if (input.closest('#panel-live')) {
      saveSoon();
      return;
    }
    if (input.tagName === 'SELECT' || input.type === 'radio') {
      saveSoon();
      scheduleFit('acc');
      scheduleFit('mag');
    }
  });
  for (const b of document.querySelectorAll('[data-export]')) {
    b.addEventListener('click', () => exportResult(b.dataset.exp, b.dataset.export));
  }
  for (const b of document.querySelectorAll('button.png')) {
    b.addEventListener('click', () => plots.savePng($(b.dataset.canvas), `imucal-${b.dataset.canvas.replace(/^plot-/, '')}.png`));
  }

  let resizeFrame = 0;
  const ro = new ResizeObserver(() => {
    cancelAnimationFrame(resizeFrame);
    resizeFrame = requestAnimationFrame(() => plots.redrawAll($(`panel-${state.tab}`)));
  });
  for (const c of document.querySelectorAll('canvas')) ro.observe(c);
}

// ---------------------------------------------------------------- live capture

/**
 * A finished live capture arrives here as the course logger's .bin, and is loaded into its
 * tab exactly as a dropped file would be. Its CAL fields never keep another recording's
 * values: the line beside them says whether PX4 had calibrated the stream (and so which
 * values the fit still needs) or that the stream was raw (identity, nothing to undo).
 */
function deliverCapture(sensor, name, buf, { stream }) {
  const slot = sensor === 'mag' ? 'mag' : 'acc';
  const [streamName, calibration] = stream ?? ['?', 'calibrated'];
  const calibrated = calibration === 'calibrated' || (slot === 'acc' && calibration === 'mag_uncalibrated');
  calForNewLog(slot, name, calibrated ? streamName : null);
  loadBytes(slot, name, buf, { persist: true });
  selectTab(slot);
}

function registerServiceWorker() {
  if (!('serviceWorker' in navigator) || !/^https?:$/.test(location.protocol)) return;
  // A service worker controls the pages under its own folder, so the one beside
  // index.html (which imports web/sw.js) is registered: it serves the page offline too.
  const url = new URL('sw.js', document.baseURI);
  navigator.serviceWorker.register(url).catch(() => {});
}

async function restoreFiles() {
  let any = false;
  for (const slot of ['acc', 'att', 'mag']) {
    const rec = await store.loadFile(slot);
    if (rec && rec.bytes) {
      any = true;
      loadBytes(slot, rec.name, rec.bytes, { truth: rec.truth ?? null });
    }
  }
  return any;
}

async function main() {
  const saved = store.loadSettings();
  setLang(initialLang(saved?.lang));
  applySettings(saved);
  wire();
  selectTab(saved?.tab ?? 'acc');
  renderAll();

  try {
    await init();
  } catch (e) {
    banner(both('err.wasm', { detail: e.message }));
    return;
  }
  engine = new Engine(new URL('./worker.js', import.meta.url));
  engine.onFatal = (e) => banner(both('err.wasm', { detail: e.message }));
  engine.onCrash = (e) => banner(both('err.worker', { detail: e.message }));
  engine.onActivity = () => setTimeout(refreshBusy, 0);
  capture
    .init({ lab, deliver: deliverCapture })
    .then(() => {
      captureReady = true;
    })
    .catch((e) => banner(both('err.unknown', { detail: e.message })));

  const restored = await restoreFiles();
  if (!restored) {
    await loadSample('acc');
    await loadSample('mag');
  }
  registerServiceWorker();
  document.documentElement.dataset.ready = '1';
}

window.addEventListener('unhandledrejection', (e) => {
  banner(both('err.unknown', { detail: e.reason?.message ?? String(e.reason) }));
});

main();
