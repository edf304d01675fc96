// @ts-check
// Tab 4's serial link: connecting to a Pixhawk (serial.js), asking for its IMU stream,
// feeding the bytes to the session's LiveCapture, what each of its events means for the
// panel (the state line's note, a tile's flash, a beep), and the link closing.

import * as serial from './serial.js';
import { both, pick } from './i18n.js';
import { $, bilingual, setMsg } from './dom.js';
import { state } from './state.js';
import * as board from './board.js';
import { startSession, flush, handOver, refreshOffers } from './live-session.js';
import { render, renderButtons, selectedSensor } from './live-view.js';
import { gyroNote } from './live-gyro.js';

/** @typedef {import('./pkg/imucal_live_wasm.js').LiveEvent} LiveEvent */

const S = state.live;
const STREAM_HZ = 250;

export async function connect() {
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
      setMsg('live-msg', both('live.choose_failed', { detail: pick(bilingual(e)) }), 'error');
      return;
    }
    if (!port) {
      setMsg('live-msg', both($('live-any').checked ? 'live.no_port_any' : 'live.no_port'), 'info');
      return;
    }
    const sensor = selectedSensor();
    if (!S.cap || S.meta.sensor !== sensor || S.meta.delivered) startSession(sensor);
    const link = new serial.SerialLink(port, { onData, onClose });
    try {
      await link.open();
    } catch (e) {
      setMsg('live-msg', both('live.open_failed', { detail: pick(bilingual(e)) }), 'error');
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
    setMsg('live-msg', both('live.connected'), 'info');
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
    setMsg('live-msg', bilingual(e), 'error');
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
  const n = st ? st.captured : 0;
  const turns = S.meta?.sensor === 'gyro' ? '_gyro' : '';
  if (lost && !(st && st.done)) {
    const detail = error ? `(${pick(bilingual(error))})` : '';
    setMsg('live-msg', both(`live.lost${turns}`, { n, detail }), 'error');
  } else setMsg('live-msg', both(`live.disconnected${turns}`, { n }), 'info');
  S.dirty = true;
  refreshOffers();
  renderButtons();
}

/** @param {LiveEvent} e */
function event(e) {
  const now = performance.now();
  const course = S.course;
  if (e.source === 'gyro') return gyroEvent(e);
  // `source` is autopilot, stream, acc or mag; the capture machines' events add `kind`.
  switch (e.source === 'acc' || e.source === 'mag' ? e.kind : e.source) {
    case 'autopilot': {
      const a = /** @type {Extract<LiveEvent, {source: 'autopilot'}>} */ (e);
      if (S.link) setMsg('live-msg', both('live.connected_ap', { sys: a.sysid, comp: a.compid }), 'info');
      // Ask again, now addressed to the autopilot that answered.
      if (S.link && !S.cap.status().stream) S.link.send(S.cap.requestStream(STREAM_HZ));
      break;
    }
    case 'point_captured': {
      const p = /** @type {Extract<LiveEvent, {kind: 'point_captured'}>} */ (e);
      S.note = { key: 'live.captured', vars: { n: p.index + 1, total: course.points } };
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
      const f = course.faces.findIndex(({ face }) => face === m.face);
      S.flash = { pose: -1, face: f, until: now + 400 };
      if (m.face_count === course.per_face) {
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

/**
 * A gyroscope capture's event: the note the core's event makes, a turn tile's flash; at the
 * end, the hand-over to tab 5.
 * @param {Extract<LiveEvent, {source: 'gyro'}>} e
 */
function gyroEvent(e) {
  if (e.kind === 'done') {
    cue('done');
    flush();
    handOver();
    return;
  }
  const note = gyroNote(e);
  if (!note) return;
  S.note = { key: note.key, vars: note.vars };
  if (note.turn >= 0) {
    S.flash = { pose: note.turn, face: -1, until: performance.now() + 1500 };
    cue('point');
  }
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

/** A short beep (and the tile's flash, drawn by live-view.js). */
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
