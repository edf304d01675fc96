// @ts-check
// Tab 4, live capture: a Pixhawk on USB (serial.js) feeds the calibration module's
// LiveCapture; this file owns the panel: connect, link health, the guided capture (pose
// tiles or face bars, a 3D view, coverage, a cue on each capture, redo), hand-over to the
// calibration tabs, and persistence.
//
// Nothing lost: a session is a pure function of the bytes received (plus the poses the
// student chose to redo), so those are what is kept. Every FLUSH_MS the operations since
// the last write are appended to IndexedDB (store.js, 'live-chunks'); on load, kept sessions
// are offered for resuming (replaying the operations into a fresh LiveCapture) or download.
// The tab's script, strings (i18n-live.js) and module load when it first opens (main.js).
// The DOM is redrawn at most every RENDER_MS, whatever the byte rate.

import * as serial from './serial.js';
import { t, both, pick, addStrings, translate } from './i18n.js';
import { strings } from './i18n-live.js';
import * as figures from './figures.js';
import * as store from './store.js';
import { $, download } from './dom.js';
import * as board from './board.js';

/** @typedef {typeof import('./pkg/imucal_live_wasm.js')} LiveModule */
/** @typedef {import('./pkg/imucal_live_wasm.js').LiveCapture} LiveCapture */
/** @typedef {import('./pkg/imucal_live_wasm.js').LiveStatus} LiveStatus */
/** @typedef {import('./pkg/imucal_live_wasm.js').LiveEvent} LiveEvent */
/** @typedef {import('./pkg/imucal_live_wasm.js').FeaturePoint} FeaturePoint */
/** @typedef {import('./pkg/imucal_live_wasm.js').DecoderStats} DecoderStats */
/** @typedef {import('./pkg/imucal_live_wasm.js').Face} Face */

/**
 * Hands a finished capture's .bin to the tab of its sensor (main.js wires files.js's
 * deliverCapture): its IMU stream, and the calibration the board applied as [[name, value]].
 * @typedef {(sensor: 'acc' | 'mag', name: string, buf: ArrayBuffer, opts: {stream: LiveStatus['stream'], board: Array<[string, number]> | null}) => void} Deliver
 */

const RENDER_MS = 100;
const SPHERE_MS = 250;
const FLUSH_MS = 250;
const STREAM_HZ = 250;
const NO_DATA_MS = 4000;
const TRAIL = 120; // live readings kept for the 3D view
const KEEP_FINISHED = 3; // sessions already handed to a tab that are kept for download
const G = 9.80665;
const PER_FACE = 40;
const POINTS = 10;

/**
 * The course's 10 poses as the direction of the accelerometer reading (body frame, x
 * forward, y right, z down): level, the four sides, upside down, four tilts of 37°.
 */
const POSES = [
  [0, 0, -1],
  [0, -1, 0],
  [1, 0, 0],
  [0, 1, 0],
  [-1, 0, 0],
  [0, 0, 1],
  [0, -0.6, -0.8],
  [0.6, 0, -0.8],
  [-0.6, 0, -0.8],
  [0, 0.6, -0.8],
];
/** A captured point belongs to a pose picture when it is within this angle of it. */
const POSE_MATCH_DEG = 25;
/**
 * Magnetometer faces in the order of status().faces, with the reading's direction.
 * @type {Array<[Face, number[]]>}
 */
const FACES = [
  ['+x', [1, 0, 0]],
  ['-x', [-1, 0, 0]],
  ['+y', [0, 1, 0]],
  ['-y', [0, -1, 0]],
  ['+z', [0, 0, 1]],
  ['-z', [0, 0, -1]],
];

/** @type {LiveModule | null} */
let lab = null;
/** @type {Deliver | null} */
let deliver = null;

const S = {
  sensor: 'acc',
  /** @type {LiveCapture | null} */
  cap: null,
  meta: null, // {sid, sensor, started, updated, bytes, points, done, delivered}
  seq: 0, // next chunk number
  ops: [], // not yet written: Uint8Array (bytes) | {t: 'r', index}
  saveFailed: false,
  link: null,
  device: null,
  connecting: false,
  connectedAt: 0,
  lastDataAt: 0,
  streamTimer: 0,
  /** @type {LiveStatus | null} */
  status: null,
  dirty: true,
  trail: [],
  lastAcc: null,
  flash: { pose: -1, face: -1, until: 0 },
  note: null, // {key, vars} for the state line: the last capture, rejection or hand-over
  msg: null, // {msg: {en, zh}, kind}
  offers: [],
  sound: true,
  audio: null,
  lastSphere: 0,
  rates: [], // [time, bytes_in] for the wall-clock byte rate
};

// ---------------------------------------------------------------- set-up

/**
 * Wires the panel. Safe to call before a Pixhawk is ever seen.
 * @param {{lab: LiveModule, deliver: Deliver}} deps
 */
export async function init(deps) {
  addStrings(strings);
  translate($('panel-live'));
  lab = deps.lab;
  deliver = deps.deliver;
  S.sensor = selectedSensor();
  wire();
  board.init(() => ({ cap: S.cap, link: S.link, meta: S.meta, file: S.meta ? fileName('bin') : null }));
  buildGuide();
  setInterval(tick, RENDER_MS);
  setInterval(flush, FLUSH_MS);
  const save = () => flush();
  window.addEventListener('pagehide', save);
  document.addEventListener('visibilitychange', () => {
    if (document.visibilityState === 'hidden') save();
  });
  if (serial.support() === 'ok') navigator.serial.addEventListener?.('disconnect', (e) => {
    if (S.link && e.target === S.link.port) S.link.deviceGone();
  });
  await refreshOffers({ prune: true });
  render();
}

function wire() {
  $('live-connect').addEventListener('click', connect);
  $('live-disconnect').addEventListener('click', () => S.link?.close());
  $('live-send').addEventListener('click', () => handOver());
  $('live-bin').addEventListener('click', () => downloadCurrent('bin'));
  $('live-csv').addEventListener('click', () => downloadCurrent('csv'));
  $('live-new').addEventListener('click', () => {
    if (S.link) return;
    flush();
    startSession(selectedSensor());
    setMsg(null);
  });
  $('live-sound').addEventListener('change', (e) => {
    S.sound = e.target.checked;
  });
  for (const r of /** @type {NodeListOf<HTMLInputElement>} */ (document.querySelectorAll('input[name="live-sensor"]'))) {
    r.addEventListener('change', () => {
      const sensor = selectedSensor();
      if (S.link) return;
      if (!S.cap || S.meta.sensor !== sensor) {
        flush();
        S.cap = null;
        S.meta = null;
      }
      S.sensor = sensor;
      buildGuide();
      S.dirty = true;
    });
  }
  $('live-guide').addEventListener('click', (e) => {
    const b = e.target.closest('button[data-redo]');
    if (b) redo(Number(b.dataset.redo));
  });
  $('live-offers').addEventListener('click', (e) => {
    const b = e.target.closest('button[data-sid]');
    if (!b) return;
    const { sid, act } = b.dataset;
    if (act === 'resume') resume(sid);
    else if (act === 'bin' || act === 'csv') downloadKept(sid, act);
    else if (act === 'discard') discard(sid);
  });
}

function selectedSensor() {
  return /** @type {HTMLInputElement | null} */ (document.querySelector('input[name="live-sensor"]:checked'))?.value === 'mag' ? 'mag' : 'acc';
}

function setSensorRadio(sensor) {
  for (const r of /** @type {NodeListOf<HTMLInputElement>} */ (document.querySelectorAll('input[name="live-sensor"]'))) r.checked = r.value === sensor;
  S.sensor = sensor;
}

// ---------------------------------------------------------------- sessions

function startSession(sensor) {
  S.sensor = sensor;
  S.cap = new lab.LiveCapture(sensor);
  const now = Date.now();
  S.meta = { sid: `live-${now}-${Math.random().toString(36).slice(2, 8)}`, sensor, started: now, updated: now, bytes: 0, points: 0, done: false, delivered: false };
  S.seq = 0;
  S.ops = [];
  S.trail = [];
  S.lastAcc = null;
  S.note = null;
  S.saveFailed = false;
  buildGuide();
  S.dirty = true;
}

/** Writes the operations received since the last call (one transaction). */
export function flush() {
  if (!S.meta || !S.ops.length) return;
  const records = [];
  let pending = [];
  const emit = () => {
    if (!pending.length) return;
    const n = pending.reduce((a, b) => a + b.byteLength, 0);
    const data = new Uint8Array(n);
    let o = 0;
    for (const p of pending) {
      data.set(p, o);
      o += p.byteLength;
    }
    records.push({ t: 'b', data: data.buffer });
    S.meta.bytes += n;
    pending = [];
  };
  for (const op of S.ops) {
    if (op instanceof Uint8Array) pending.push(op);
    else {
      emit();
      records.push(op);
    }
  }
  emit();
  S.ops = [];
  const st = S.cap ? S.cap.status() : null;
  if (st) {
    S.meta.points = S.meta.sensor === 'mag' ? st.mag_samples.length : st.points.length;
    S.meta.done = !!st.done;
    S.meta.board = board.applied(st) ?? S.meta.board ?? null;
  }
  S.meta.updated = Date.now();
  const seq = S.seq;
  S.seq += records.length;
  store.liveAppend({ ...S.meta }, seq, records).then((ok) => {
    if (!ok && !S.saveFailed) {
      S.saveFailed = true;
      setMsg(both('live.save_failed'), 'error');
    }
  });
}

/** Replays a kept session into a fresh LiveCapture: {cap, count}. */
async function replay(meta) {
  const ops = await store.liveOps(meta.sid);
  const cap = new lab.LiveCapture(meta.sensor);
  for (const op of ops) {
    if (op && op.t === 'b') cap.push(new Uint8Array(op.data));
    else if (op && op.t === 'r') cap.redo(op.index);
  }
  return { cap, count: ops.length };
}

async function resume(sid) {
  if (S.link || S.connecting) return setMsg(both('live.resume_busy'), 'error');
  const meta = S.offers.find((m) => m.sid === sid);
  if (!meta) return;
  flush();
  let out;
  try {
    out = await replay(meta);
  } catch (e) {
    return setMsg(both('live.replay_failed', { detail: pick(errText(e)) }), 'error');
  }
  setSensorRadio(meta.sensor);
  S.cap = out.cap;
  S.meta = { ...meta };
  S.seq = out.count;
  S.ops = [];
  S.trail = [];
  S.note = null;
  buildGuide();
  const st = S.cap.status();
  const n = meta.sensor === 'mag' ? st.mag_samples.length : st.points.length;
  setMsg(both(st.done ? 'live.resumed_done' : 'live.resumed', { n, kb: Math.round(meta.bytes / 1024) }), 'info');
  S.dirty = true;
  if (st.done && !meta.delivered) handOver();
  await refreshOffers();
}

async function discard(sid) {
  if (S.meta && S.meta.sid === sid) {
    if (S.link) return;
    S.cap = null;
    S.meta = null;
    S.ops = [];
  }
  await store.liveDelete(sid);
  await refreshOffers();
  S.dirty = true;
}

/** Reads the kept sessions; drops finished ones beyond KEEP_FINISHED. */
async function refreshOffers({ prune = false } = {}) {
  let all = await store.liveSessions();
  if (prune) {
    const finished = all.filter((m) => m.delivered);
    for (const m of finished.slice(KEEP_FINISHED)) await store.liveDelete(m.sid);
    all = await store.liveSessions();
  }
  S.offers = all.filter((m) => m.bytes > 0);
  renderOffers();
}

// ---------------------------------------------------------------- connecting

async function connect() {
  if (S.link || S.connecting) return;
  const support = serial.support();
  if (support !== 'ok') return render();
  S.connecting = true;
  unlockAudio();
  renderButtons();
  try {
    let port;
    try {
      port = await serial.choosePort({ any: $('live-any').checked });
    } catch (e) {
      setMsg(both('live.choose_failed', { detail: pick(errText(e)) }), 'error');
      return;
    }
    if (!port) {
      setMsg(both($('live-any').checked ? 'live.no_port_any' : 'live.no_port'), 'info');
      return;
    }
    const sensor = selectedSensor();
    if (!S.cap || S.meta.sensor !== sensor || S.meta.delivered) startSession(sensor);
    const link = new serial.SerialLink(port, { onData, onClose });
    try {
      await link.open();
    } catch (e) {
      setMsg(both('live.open_failed', { detail: pick(errText(e)) }), 'error');
      return;
    }
    S.link = link;
    S.device = serial.vendorOf(port);
    S.connectedAt = performance.now();
    S.lastDataAt = 0;
    S.rates = [];
    link.startHeartbeat(() => S.cap.heartbeat(), 1000);
    askForStream();
    board.connected();
    setMsg(both('live.connected'), 'info');
  } finally {
    S.connecting = false;
    S.dirty = true;
    renderButtons();
  }
}

/** Asks for HIGHRES_IMU now, and again every 3 s until a stream arrives. */
function askForStream() {
  clearInterval(S.streamTimer);
  const ask = () => {
    if (!S.link) return clearInterval(S.streamTimer);
    if (S.cap.status().stream) return clearInterval(S.streamTimer);
    S.link.send(S.cap.requestStream(STREAM_HZ));
  };
  ask();
  S.streamTimer = setInterval(ask, 3000);
}

function onData(chunk) {
  if (!S.cap) return;
  const bytes = chunk.slice();
  S.ops.push(bytes);
  S.lastDataAt = performance.now();
  let events;
  try {
    events = S.cap.push(bytes);
  } catch (e) {
    setMsg(errText(e), 'error');
    return;
  }
  for (const e of events) event(e);
  board.pump();
  S.dirty = true;
}

function onClose({ lost, error }) {
  clearInterval(S.streamTimer);
  S.link = null;
  board.closed();
  flush();
  const st = S.cap ? S.cap.status() : null;
  const n = st ? (S.meta.sensor === 'mag' ? st.mag_samples.length : st.points.length) : 0;
  if (lost && !(st && st.done)) {
    const detail = error ? `(${pick(errText(error))})` : '';
    setMsg(both('live.lost', { n, detail }), 'error');
  } else setMsg(both('live.disconnected', { n }), 'info');
  S.dirty = true;
  refreshOffers();
  renderButtons();
}

// ---------------------------------------------------------------- events

/** @param {LiveEvent} e */
function event(e) {
  const now = performance.now();
  // `source` is autopilot, stream, acc or mag; the capture machines' events add `kind`.
  switch (e.source === 'acc' || e.source === 'mag' ? e.kind : e.source) {
    case 'autopilot': {
      const a = /** @type {Extract<LiveEvent, {source: 'autopilot'}>} */ (e);
      if (S.link) setMsg(both('live.connected_ap', { sys: a.sysid, comp: a.compid }), 'info');
      // Ask again, now addressed to the autopilot that answered.
      if (S.link && !S.cap.status().stream) S.link.send(S.cap.requestStream(STREAM_HZ));
      break;
    }
    case 'point_captured': {
      const p = /** @type {Extract<LiveEvent, {kind: 'point_captured'}>} */ (e);
      S.note = { key: 'live.captured', vars: { n: p.index + 1, total: POINTS } };
      S.flash = { pose: p.index, face: -1, until: now + 1500 };
      cue('point');
      break;
    }
    case 'rejected': {
      const r = /** @type {Extract<LiveEvent, {kind: 'rejected'}>} */ (e).reason;
      S.note = r?.kind === 'too_close' ? { key: 'live.rejected_close', vars: { k: (r.nearest ?? 0) + 1 } } : { key: 'live.rejected_steady' };
      break;
    }
    case 'accepted': {
      const m = /** @type {Extract<LiveEvent, {kind: 'accepted'}>} */ (e);
      const f = FACES.findIndex(([name]) => name === m.face);
      S.flash = { pose: -1, face: f, until: now + 400 };
      if (m.face_count === PER_FACE) {
        S.note = { key: 'live.face_full', vars: { face: m.face } };
        cue('point');
      }
      break;
    }
    case 'done':
      cue('done');
      flush();
      handOver();
      break;
    default:
      break;
  }
}

/** Hands the capture to the accelerometer or magnetometer tab, as if its .bin were dropped there. */
function handOver() {
  if (!S.cap) return;
  let bytes;
  try {
    bytes = S.cap.log();
  } catch (e) {
    return setMsg(errText(e), 'error');
  }
  const st = S.cap.status();
  const buf = bytes.slice().buffer;
  deliver(S.meta.sensor, fileName('bin'), buf, { stream: st.stream, board: board.applied(st) ?? S.meta.board ?? null });
  S.meta.delivered = true;
  S.meta.done = !!st.done;
  S.note = { key: S.meta.sensor === 'mag' ? 'live.sent_mag' : 'live.sent_acc' };
  store.liveSaveMeta({ ...S.meta });
  S.dirty = true;
}

function redo(index) {
  if (!S.cap) return;
  flush();
  const dropped = S.cap.redo(index);
  if (!dropped) return;
  S.ops.push({ t: 'r', index });
  S.meta.delivered = false;
  S.meta.done = false;
  flush();
  S.note = { key: 'live.redo', vars: { n: index + 1 } };
  renderLive(true);
  $('live-state').focus();
}

// ---------------------------------------------------------------- cues

function unlockAudio() {
  try {
    if (!S.audio && window.AudioContext) S.audio = new AudioContext();
    S.audio?.resume?.();
  } catch {
    S.audio = null;
  }
}

/** A short beep (and the tile's flash, drawn by renderGuide). */
function cue(kind) {
  if (!S.sound || !S.audio || S.audio.state !== 'running') return;
  try {
    const notes = kind === 'done' ? [660, 880, 1100] : [880];
    notes.forEach((f, i) => {
      const o = S.audio.createOscillator();
      const g = S.audio.createGain();
      const t0 = S.audio.currentTime + i * 0.14;
      o.frequency.value = f;
      g.gain.setValueAtTime(0.0001, t0);
      g.gain.exponentialRampToValueAtTime(0.2, t0 + 0.01);
      g.gain.exponentialRampToValueAtTime(0.0001, t0 + 0.12);
      o.connect(g).connect(S.audio.destination);
      o.start(t0);
      o.stop(t0 + 0.13);
    });
  } catch {
    /* no sound: the visual cue remains */
  }
}

// ---------------------------------------------------------------- downloads

function stamp(ms) {
  const d = new Date(ms);
  const p = (n) => String(n).padStart(2, '0');
  return `${d.getFullYear()}${p(d.getMonth() + 1)}${p(d.getDate())}-${p(d.getHours())}${p(d.getMinutes())}${p(d.getSeconds())}`;
}

function fileName(ext, meta = S.meta) {
  return `live-${meta.sensor}-${stamp(meta.started)}.${ext}`;
}

function save(cap, meta, ext) {
  try {
    const blob = ext === 'csv' ? new Blob([cap.csv()], { type: 'text/csv;charset=utf-8' }) : new Blob([cap.log()], { type: 'application/octet-stream' });
    download(blob, fileName(ext, meta));
  } catch (e) {
    setMsg(errText(e), 'error');
  }
}

function downloadCurrent(ext) {
  if (S.cap) save(S.cap, S.meta, ext);
}

async function downloadKept(sid, ext) {
  if (S.meta && S.meta.sid === sid && S.cap) return save(S.cap, S.meta, ext);
  const meta = S.offers.find((m) => m.sid === sid);
  if (!meta) return;
  try {
    const { cap } = await replay(meta);
    save(cap, meta, ext);
    cap.free?.();
  } catch (e) {
    setMsg(both('live.replay_failed', { detail: pick(errText(e)) }), 'error');
  }
}

// ---------------------------------------------------------------- rendering

function errText(e) {
  if (e && typeof e === 'object' && 'en' in e && !('message' in e)) return e;
  const en = e && e.message ? String(e.message) : String(e);
  return { en, zh: e && e.zh ? String(e.zh) : en };
}

function setMsg(msg, kind = 'info') {
  S.msg = msg ? { msg, kind } : null;
  renderMsg();
}

function renderMsg() {
  const box = $('live-msg');
  const m = S.msg;
  box.hidden = !m;
  box.textContent = m ? pick(m.msg) : '';
  box.classList.toggle('info', !!m && m.kind === 'info');
  box.classList.toggle('error', !m || m.kind !== 'info');
  box.setAttribute('role', m && m.kind === 'info' ? 'status' : 'alert');
}

function tick() {
  if (S.link) board.pump();
  // No data for a while after connecting: say what to check (once per silence).
  if (S.link && !S.lastDataAt && performance.now() - S.connectedAt > NO_DATA_MS && !(S.msg && S.msg.noData)) {
    setMsg(both('live.no_data'), 'error');
    S.msg.noData = true;
  }
  if (S.link && S.lastDataAt && S.msg && S.msg.noData) setMsg(both('live.connected'), 'info');
  if (S.flash.until && performance.now() > S.flash.until) {
    S.flash = { pose: -1, face: -1, until: 0 };
    S.dirty = true;
  }
  if (!S.dirty) return;
  S.dirty = false;
  renderLive();
}

/** Everything, e.g. after a language switch. */
export function render() {
  renderSupport();
  renderMsg();
  renderOffers();
  buildGuide();
  renderLive(true);
}

function renderSupport() {
  const support = serial.support();
  const box = $('live-unsupported');
  box.hidden = support === 'ok';
  box.textContent = support === 'ok' ? '' : t(support === 'insecure' ? 'live.insecure' : 'live.unsupported');
  renderButtons();
}

function renderButtons() {
  const ok = serial.support() === 'ok' && !!lab;
  const connected = !!S.link;
  $('live-connect').disabled = !ok || connected || S.connecting;
  $('live-disconnect').disabled = !connected;
  $('live-any').disabled = !ok || connected;
  for (const r of /** @type {NodeListOf<HTMLInputElement>} */ (document.querySelectorAll('input[name="live-sensor"]'))) r.disabled = connected || S.connecting;
  const has = !!S.cap && !!S.status && S.status.samples > 0;
  for (const id of ['live-bin', 'live-csv', 'live-send']) $(id).disabled = !has;
  $('live-new').disabled = connected || !S.cap;
  $('panel-live').dataset.connected = connected ? '1' : '0';
}

function renderLive(force = false) {
  S.status = S.cap ? S.cap.status() : null;
  const a = S.status && S.status.latest_acc;
  if (a && (!S.lastAcc || a.some((v, i) => v !== S.lastAcc[i]))) {
    S.lastAcc = a;
    S.trail.push(a.map((v) => v / G));
    if (S.trail.length > TRAIL) S.trail.shift();
  }
  renderButtons();
  renderLink(S.status);
  renderStream(S.status);
  renderGuide(S.status);
  renderState(S.status);
  renderSphere(S.status, force);
  board.render(S.status);
}

function dd(dl, key, value, q) {
  const dt = document.createElement('dt');
  dt.textContent = t(key);
  const d = document.createElement('dd');
  d.textContent = value;
  if (q) d.dataset.q = q;
  dl.append(dt, d);
}

/** @param {LiveStatus | null} st */
function renderLink(st) {
  const dl = $('live-link');
  dl.textContent = '';
  const now = performance.now();
  if (S.link) {
    const dev = S.device || {};
    const hex = (v) => (v == null ? '?' : `0x${v.toString(16).padStart(4, '0')}`);
    dd(dl, 'live.device', `${dev.vendor ?? t('live.device_other')} (USB ${hex(dev.usbVendorId)}:${hex(dev.usbProductId)})`, 'device');
  }
  if (!st) return;
  const link = /** @type {Partial<DecoderStats>} */ (st.link || {});
  dd(dl, 'live.link_state', t(S.link ? 'live.state_connected' : 'live.state_closed'), 'link_state');
  dd(dl, 'live.autopilot', st.autopilot ? t('live.autopilot_id', { sys: st.autopilot[0], comp: st.autopilot[1] }) : t('live.none_yet'), 'autopilot');
  dd(dl, 'live.rate', st.rate_hz ? `${st.rate_hz.toFixed(1)} Hz` : '—', 'rate');
  S.rates.push([now, link.bytes_in ?? 0]);
  while (S.rates.length > 2 && now - S.rates[0][0] > 3000) S.rates.shift();
  const [t0, b0] = S.rates[0];
  const bps = S.link && now - t0 > 500 ? (((link.bytes_in ?? 0) - b0) * 1000) / (now - t0) : null;
  dd(dl, 'live.bytes', `${(link.bytes_in ?? 0).toLocaleString('en-US')}${bps != null ? ` (${(bps / 1024).toFixed(1)} KB/s)` : ''}`, 'bytes_in');
  dd(dl, 'live.frames', (link.good_frames ?? 0).toLocaleString('en-US'), 'good_frames');
  dd(dl, 'live.crc', String(link.crc_errors ?? 0), 'crc_errors');
  dd(dl, 'live.dropped', String(link.dropped_bytes ?? 0), 'dropped_bytes');
  dd(dl, 'live.samples', (st.samples ?? 0).toLocaleString('en-US'), 'samples');
  const frames = link.frames || {};
  const names = Object.keys(frames).sort();
  if (names.length) dd(dl, 'live.messages', names.map((n) => `${n} ${frames[n]}`).join(', '), 'messages');
  const bad = (link.crc_errors ?? 0) + (link.dropped_bytes ?? 0) > 0.02 * Math.max(1, link.bytes_in ?? 0);
  dl.classList.toggle('unhealthy', bad);
}

/** @param {LiveStatus | null} st */
function renderStream(st) {
  const box = $('live-stream');
  const stream = st && st.stream;
  box.dataset.stream = stream ? stream[0] : '';
  box.dataset.calibration = stream ? stream[1] : '';
  if (!stream) {
    box.textContent = t('live.stream_none');
    return;
  }
  const [name, cal] = stream;
  const key = cal === 'calibrated' ? 'live.stream_calibrated' : cal === 'mag_uncalibrated' ? 'live.stream_mag_uncal' : 'live.stream_raw';
  const read = cal !== 'raw_counts' && st.board?.applied ? ` ${t('brd.stream_read')}` : '';
  box.textContent = `${t('live.stream_uses', { name })} ${t(key)}${read}`;
}

function angle(a, b) {
  const na = Math.hypot(...a);
  const nb = Math.hypot(...b);
  if (!na || !nb) return 180;
  const c = (a[0] * b[0] + a[1] * b[1] + a[2] * b[2]) / (na * nb);
  return (Math.acos(Math.max(-1, Math.min(1, c))) * 180) / Math.PI;
}

/**
 * Which pose picture each captured point belongs to: greedy by the smallest angle.
 * @param {FeaturePoint[]} points
 */
function matchPoses(points) {
  const pairs = [];
  points.forEach((p, i) => POSES.forEach((q, j) => pairs.push([angle(p.value, q), i, j])));
  pairs.sort((a, b) => a[0] - b[0]);
  const byPose = new Array(POSES.length).fill(-1);
  const used = new Set();
  for (const [deg, i, j] of pairs) {
    if (deg > POSE_MATCH_DEG) break;
    if (byPose[j] >= 0 || used.has(i)) continue;
    byPose[j] = i;
    used.add(i);
  }
  const others = points.map((_, i) => i).filter((i) => !used.has(i));
  return { byPose, others };
}

function buildGuide() {
  const guide = $('live-guide');
  guide.textContent = '';
  guide.dataset.sensor = S.sensor;
  if (S.sensor === 'acc') {
    $('live-guide-h').textContent = t('live.poses_h');
    const ol = document.createElement('ol');
    ol.className = 'poses';
    POSES.forEach((u, j) => {
      const li = document.createElement('li');
      li.className = 'pose';
      li.dataset.pose = String(j);
      const fig = poseIcon(u);
      const cap = document.createElement('span');
      cap.className = 'pose-name';
      cap.textContent = `${j + 1}. ${t(`pose.${j}`)}`;
      const val = document.createElement('output');
      val.className = 'pose-value';
      const b = document.createElement('button');
      b.type = 'button';
      b.className = 'btn small';
      b.hidden = true;
      b.textContent = t('live.redo_btn');
      li.append(fig, cap, val, b);
      ol.append(li);
    });
    const extra = document.createElement('ul');
    extra.className = 'pose-extra';
    extra.id = 'live-extra';
    guide.append(ol, extra);
  } else {
    $('live-guide-h').textContent = t('live.faces_h');
    const ul = document.createElement('ul');
    ul.className = 'faces';
    FACES.forEach(([name, u], f) => {
      const li = document.createElement('li');
      li.className = 'face';
      li.dataset.face = name;
      li.dataset.i = String(f);
      const label = document.createElement('span');
      label.className = 'face-name';
      label.textContent = `${name} · ${t(`face.${name}`)}`;
      const bar = document.createElement('progress');
      bar.max = PER_FACE;
      bar.value = 0;
      bar.setAttribute('aria-label', `${name} · ${t(`face.${name}`)}`);
      const n = document.createElement('output');
      n.className = 'face-count';
      n.textContent = `0 / ${PER_FACE}`;
      li.append(poseIcon(u), label, bar, n);
      ul.append(li);
    });
    guide.append(ul);
  }
  S.dirty = true;
}

function fmt3(v) {
  return v.map((x) => x.toFixed(2)).join(', ');
}

/** @param {LiveStatus | null} st */
function renderGuide(st) {
  const guide = $('live-guide');
  if (guide.dataset.sensor !== S.sensor) buildGuide();
  const prog = $('live-progress');
  const count = $('live-count');
  const cov = $('live-coverage');
  if (S.sensor === 'acc') {
    const points = st ? st.points : [];
    const { byPose, others } = matchPoses(points);
    for (const li of guide.querySelectorAll('li.pose')) {
      const j = Number(li.dataset.pose);
      const i = byPose[j];
      const lit = i >= 0;
      li.classList.toggle('lit', lit);
      li.classList.toggle('flash', lit && i === S.flash.pose);
      li.dataset.point = lit ? String(i) : '';
      li.querySelector('.pose-value').textContent = lit ? `#${i + 1}: ${fmt3(points[i].value)}` : '';
      const b = li.querySelector('button');
      b.hidden = !lit;
      if (lit) {
        b.dataset.redo = String(i);
        b.setAttribute('aria-label', t('live.redo_aria', { n: i + 1, pose: t(`pose.${j}`) }));
      }
    }
    const extra = $('live-extra');
    extra.textContent = '';
    for (const i of others) {
      const li = document.createElement('li');
      li.className = `pose-other${i === S.flash.pose ? ' flash' : ''}`;
      li.append(`${t('live.other_pose', { n: i + 1 })}: ${fmt3(points[i].value)} `);
      const b = document.createElement('button');
      b.type = 'button';
      b.className = 'btn small';
      b.dataset.redo = String(i);
      b.textContent = t('live.redo_btn');
      li.append(b);
      extra.append(li);
    }
    prog.max = POINTS;
    prog.value = points.length;
    count.textContent = t('live.count_acc', { n: points.length, total: POINTS });
    count.dataset.n = String(points.length);
    // Coverage: the six axis directions, each reached by a point within 35°.
    const dirs = FACES.map(([name, u]) => [name, points.some((p) => angle(p.value, u) < 35)]);
    const tilted = points.filter((p) => FACES.every(([, u]) => angle(p.value, u) >= 20)).length;
    renderCoverage(cov, dirs, t('live.coverage_acc', { k: dirs.filter((d) => d[1]).length, tilted }));
  } else {
    const faces = st && st.faces ? st.faces : [0, 0, 0, 0, 0, 0];
    for (const li of guide.querySelectorAll('li.face')) {
      const f = Number(li.dataset.i);
      li.querySelector('progress').value = faces[f];
      li.querySelector('.face-count').textContent = `${faces[f]} / ${PER_FACE}`;
      li.classList.toggle('lit', faces[f] >= PER_FACE);
      li.classList.toggle('flash', f === S.flash.face);
    }
    const total = faces.reduce((a, b) => a + b, 0);
    prog.max = PER_FACE * 6;
    prog.value = total;
    count.textContent = t('live.count_mag', { n: total, total: PER_FACE * 6 });
    count.dataset.n = String(total);
    const dirs = FACES.map(([name], f) => [name, faces[f] > 0]);
    renderCoverage(cov, dirs, t('live.coverage_mag', { k: faces.filter((n) => n >= PER_FACE).length }));
  }
}

function renderCoverage(box, dirs, text) {
  box.textContent = '';
  const p = document.createElement('span');
  p.textContent = `${t('live.coverage')}: `;
  box.append(p);
  for (const [name, on] of dirs) {
    const chip = document.createElement('span');
    chip.className = `chip${on ? ' on' : ''}`;
    chip.textContent = name;
    chip.title = t(on ? 'live.covered' : 'live.not_covered');
    box.append(chip);
  }
  const s = document.createElement('span');
  s.className = 'hint';
  s.textContent = ` ${text}`;
  box.append(s);
}

/** @param {LiveStatus | null} st */
function renderState(st) {
  const line = $('live-state');
  let text;
  if (!st) text = t(serial.support() === 'ok' ? 'live.idle' : 'live.idle_files');
  else if (st.done) text = t('live.done');
  else if (!st.stream) text = t(S.link ? 'live.waiting_stream' : 'live.idle_resume');
  else if (S.sensor === 'mag') text = t('live.guide_mag');
  else {
    const s = st.state;
    text =
      s?.state === 'settling'
        ? t('live.settling', { p: Math.round((s.progress ?? 0) * 100) })
        : s?.state === 'averaging'
          ? t('live.averaging', { n: s.n ?? 0 })
          : s?.state === 'awaiting_move'
            ? t('live.awaiting_move')
            : t('live.moving');
  }
  const note = S.note ? t(S.note.key, S.note.vars) : '';
  line.textContent = note ? `${note} ${text}` : text;
  line.dataset.state = st ? (st.done ? 'done' : st.state?.state ?? (st.stream ? 'streaming' : 'waiting')) : 'idle';
}

/**
 * @param {LiveStatus | null} st
 * @param {boolean} force
 */
function renderSphere(st, force) {
  const canvas = $('plot-live-sphere');
  const now = performance.now();
  if (!lab || (!force && now - S.lastSphere < SPHERE_MS)) {
    if (!force) S.dirty = true; // draw it on a later tick
    return;
  }
  S.lastSphere = now;
  if (!st) return figures.clear(canvas);
  const onError = (e) => setMsg(errText(e), 'error');
  if (S.sensor === 'acc') {
    // The live reading's trail and the captured points, in units of g.
    const trail = Float64Array.from(S.trail.flat());
    const points = Float64Array.from(st.points.flatMap((p) => p.value.map((v) => v / G)));
    figures.sphere(canvas, trail, points, onError);
  } else {
    const poses = Float64Array.from(st.mag_samples.flat());
    figures.coverage(canvas, { poses, faces: Uint32Array.from(st.faces ?? [0, 0, 0, 0, 0, 0]), target: PER_FACE }, onError);
  }
}

function renderOffers() {
  const box = $('live-offers');
  const card = $('live-offers-card');
  box.textContent = '';
  const list = S.offers.filter((m) => !(S.meta && m.sid === S.meta.sid));
  card.hidden = !list.length;
  const unfinished = list.some((m) => !m.delivered);
  $('live-offers-h').textContent = t(unfinished ? 'live.offers_h' : 'live.offers_h_done');
  for (const m of list) {
    const li = document.createElement('li');
    li.dataset.sid = m.sid;
    li.dataset.state = m.delivered ? 'delivered' : 'unfinished';
    const when = new Date(m.started).toLocaleString(document.documentElement.lang);
    const what = t(m.sensor === 'mag' ? 'live.offer_mag' : 'live.offer_acc', { n: m.points ?? 0 });
    const state = t(m.delivered ? 'live.offer_delivered' : m.done ? 'live.offer_done' : 'live.offer_unfinished');
    const text = document.createElement('span');
    text.textContent = `${when} · ${what} · ${Math.max(1, Math.round(m.bytes / 1024))} KB · ${state} `;
    li.append(text);
    for (const [act, key] of [['resume', 'live.resume'], ['bin', 'live.download_bin'], ['csv', 'live.download_csv'], ['discard', 'live.discard']]) {
      const b = document.createElement('button');
      b.type = 'button';
      b.className = 'btn small';
      b.dataset.sid = m.sid;
      b.dataset.act = act;
      b.textContent = t(key);
      li.append(b);
    }
    box.append(li);
  }
}

// ---------------------------------------------------------------- pose pictures

const SVG = 'http://www.w3.org/2000/svg';

/** The rotation (3×3, rows) taking unit vector `u` to `d`, the smallest such turn. */
function rotationTo(u, d) {
  const n = Math.hypot(...u);
  const a = u.map((x) => x / n);
  const c = a[0] * d[0] + a[1] * d[1] + a[2] * d[2];
  if (c < -0.9999) return [[1, 0, 0], [0, -1, 0], [0, 0, -1]]; // upside down: roll half a turn
  const v = [a[1] * d[2] - a[2] * d[1], a[2] * d[0] - a[0] * d[2], a[0] * d[1] - a[1] * d[0]];
  const K = [[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]];
  const K2 = K.map((r, i) => r.map((_, j) => K[i][0] * K[0][j] + K[i][1] * K[1][j] + K[i][2] * K[2][j]));
  const k = 1 / (1 + c);
  return K.map((r, i) => r.map((x, j) => (i === j ? 1 : 0) + x + K2[i][j] * k));
}

const mul = (R, p) => R.map((r) => r[0] * p[0] + r[1] * p[1] + r[2] * p[2]);
const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
const unit = (v) => v.map((x) => x / Math.hypot(...v));
const cross = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
/** An orthographic camera in the level frame (x forward, y right, z down). */
const VIEW = unit([-0.55, 0.45, -0.7]);
const SCREEN_X = unit(cross([0, 0, -1], VIEW));
const SCREEN_Y = cross(SCREEN_X, VIEW); // screen y grows downwards

/**
 * A small picture of the board lying so that its reading points along `u`: the board is
 * turned from level by the smallest rotation and seen from behind, right and above; its top
 * face is blue with an arrow to the nose, its nose face orange.
 */
function poseIcon(u) {
  const R = rotationTo(u, [0, 0, -1]);
  const hx = 1;
  const hy = 0.65;
  const hz = 0.14;
  const view = VIEW; // towards the viewer: behind, to the right of and above the board
  const project = (p) => [dot(SCREEN_X, p), dot(SCREEN_Y, p)];
  const faces = [
    { n: [0, 0, -1], c: [[1, 1], [1, -1], [-1, -1], [-1, 1]].map(([x, y]) => [x * hx, y * hy, -hz]), cls: 'top' },
    { n: [0, 0, 1], c: [[1, 1], [-1, 1], [-1, -1], [1, -1]].map(([x, y]) => [x * hx, y * hy, hz]), cls: 'bottom' },
    { n: [1, 0, 0], c: [[1, 1], [-1, 1], [-1, -1], [1, -1]].map(([y, z]) => [hx, y * hy, z * hz]), cls: 'front' },
    { n: [-1, 0, 0], c: [[1, 1], [1, -1], [-1, -1], [-1, 1]].map(([y, z]) => [-hx, y * hy, z * hz]), cls: 'side' },
    { n: [0, 1, 0], c: [[1, 1], [1, -1], [-1, -1], [-1, 1]].map(([x, z]) => [x * hx, hy, z * hz]), cls: 'side' },
    { n: [0, -1, 0], c: [[1, 1], [-1, 1], [-1, -1], [1, -1]].map(([x, z]) => [x * hx, -hy, z * hz]), cls: 'side' },
  ];
  const svg = document.createElementNS(SVG, 'svg');
  svg.setAttribute('viewBox', '-1.5 -1.5 3 3');
  svg.setAttribute('class', 'pose-icon');
  svg.setAttribute('aria-hidden', 'true');
  let lowest = -Infinity;
  for (const f of faces) {
    const n = mul(R, f.n);
    const pts = f.c.map((p) => project(mul(R, p)));
    for (const [, y] of pts) lowest = Math.max(lowest, y);
    if (dot(n, view) <= 0.01) continue;
    const poly = document.createElementNS(SVG, 'polygon');
    poly.setAttribute('points', pts.map((p) => p.map((v) => v.toFixed(3)).join(',')).join(' '));
    poly.setAttribute('class', f.cls);
    svg.append(poly);
    if (f.cls === 'top' || f.cls === 'bottom') {
      // An arrow to the nose, on the top face or (seen through) on the bottom one.
      const z = f.cls === 'top' ? -hz : hz;
      const a = project(mul(R, [-0.55 * hx, 0, z]));
      const b = project(mul(R, [0.7 * hx, 0, z]));
      const l = project(mul(R, [0.35 * hx, -0.3 * hy, z]));
      const r = project(mul(R, [0.35 * hx, 0.3 * hy, z]));
      const arrow = document.createElementNS(SVG, 'polyline');
      arrow.setAttribute('points', [a, b, l, b, r].map((p) => p.map((v) => v.toFixed(3)).join(',')).join(' '));
      arrow.setAttribute('class', 'nose');
      svg.append(arrow);
    }
  }
  const ground = document.createElementNS(SVG, 'line');
  ground.setAttribute('x1', '-1.4');
  ground.setAttribute('x2', '1.4');
  ground.setAttribute('y1', String(lowest + 0.06));
  ground.setAttribute('y2', String(lowest + 0.06));
  ground.setAttribute('class', 'ground');
  svg.append(ground);
  return svg;
}
