// @ts-check
// Tab 4's sessions. Nothing lost: a session is a pure function of the bytes received (plus
// the poses the student chose to redo), so those are what is kept. Every FLUSH_MS
// (tab-live.js) the operations since the last write are appended to IndexedDB
// (persist.js, 'live-chunks'); kept sessions are offered for resuming (replaying the
// operations into a fresh LiveCapture) or download. A finished capture is handed to the
// accelerometer's or magnetometer's tab as if its .bin were dropped there, a gyroscope
// capture to tab 5 as its timed table (.csv).

import { both, pick } from './i18n.js';
import * as persist from './persist.js';
import { $, bilingual, setMsg } from './dom.js';
import { state } from './state.js';
import * as board from './board.js';
import { liveFileName, saveCapture } from './live-files.js';
import { buildGuide, renderOffers, renderLive, setSensorRadio } from './live-view.js';

/** @typedef {import('./state.js').LiveMeta} LiveMeta */

const S = state.live;
const KEEP_FINISHED = 3; // sessions already handed to a tab that are kept for download

/** @param {import('./types.js').LiveSensor} sensor */
export function startSession(sensor) {
  S.sensor = sensor;
  S.cap = new S.lab.LiveCapture(sensor);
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
    S.meta.points = st.captured;
    S.meta.done = !!st.done;
    S.meta.board = board.applied(st) ?? S.meta.board ?? null;
  }
  S.meta.updated = Date.now();
  const seq = S.seq;
  S.seq += records.length;
  persist.liveAppend({ ...S.meta }, seq, records).then((ok) => {
    if (!ok && !S.saveFailed) {
      S.saveFailed = true;
      setMsg('live-msg', both('live.save_failed'), 'error');
    }
  });
}

/**
 * Replays a kept session into a fresh LiveCapture: {cap, count}.
 * @param {LiveMeta} meta
 */
async function replay(meta) {
  const ops = await persist.liveOps(meta.sid);
  const cap = new S.lab.LiveCapture(meta.sensor);
  for (const op of ops) {
    if (op && op.t === 'b') cap.push(new Uint8Array(op.data));
    else if (op && op.t === 'r') cap.redo(op.index);
  }
  return { cap, count: ops.length };
}

/** @param {string} sid */
export async function resume(sid) {
  if (S.link || S.connecting) return setMsg('live-msg', both('live.resume_busy'), 'error');
  const meta = S.offers.find((m) => m.sid === sid);
  if (!meta) return;
  flush();
  let out;
  try {
    out = await replay(meta);
  } catch (e) {
    return setMsg('live-msg', both('live.replay_failed', { detail: pick(bilingual(e)) }), 'error');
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
  setMsg('live-msg', both(st.done ? 'live.resumed_done' : 'live.resumed', { n: st.captured, kb: Math.round(meta.bytes / 1024) }), 'info');
  S.dirty = true;
  if (st.done && !meta.delivered) handOver();
  await refreshOffers();
}

/** @param {string} sid */
export async function discard(sid) {
  if (S.meta && S.meta.sid === sid) {
    if (S.link) return;
    S.cap = null;
    S.meta = null;
    S.ops = [];
  }
  await persist.liveDelete(sid);
  await refreshOffers();
  S.dirty = true;
}

/** Reads the kept sessions; drops finished ones beyond KEEP_FINISHED. */
export async function refreshOffers({ prune = false } = {}) {
  let all = await persist.liveSessions();
  if (prune) {
    const finished = all.filter((m) => m.delivered);
    for (const m of finished.slice(KEEP_FINISHED)) await persist.liveDelete(m.sid);
    all = await persist.liveSessions();
  }
  S.offers = all.filter((m) => m.bytes > 0);
  renderOffers();
}

/** Hands the capture to its tab, as if its .bin (a gyroscope capture: its .csv) were dropped there. */
export function handOver() {
  if (!S.cap) return;
  const gyro = S.meta.sensor === 'gyro';
  let bytes;
  try {
    bytes = gyro ? new TextEncoder().encode(S.cap.csv()) : S.cap.log();
  } catch (e) {
    return setMsg('live-msg', bilingual(e), 'error');
  }
  const st = S.cap.status();
  const buf = bytes.slice().buffer;
  S.deliver(S.meta.sensor, liveFileName(gyro ? 'csv' : 'bin', S.meta), buf, { stream: st.stream, board: board.applied(st) ?? S.meta.board ?? null });
  S.meta.delivered = true;
  S.meta.done = !!st.done;
  S.note = { key: `live.sent_${S.meta.sensor}` };
  persist.liveSaveMeta({ ...S.meta });
  S.dirty = true;
}

/** @param {number} index */
export function redo(index) {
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

/** @param {'bin' | 'csv'} ext */
export function downloadCurrent(ext) {
  if (S.cap) saveCapture(S.cap, S.meta, ext);
}

/**
 * @param {string} sid
 * @param {'bin' | 'csv'} ext
 */
export async function downloadKept(sid, ext) {
  if (S.meta && S.meta.sid === sid && S.cap) return saveCapture(S.cap, S.meta, ext);
  const meta = S.offers.find((m) => m.sid === sid);
  if (!meta) return;
  try {
    const { cap } = await replay(meta);
    saveCapture(cap, meta, ext);
    cap.free?.();
  } catch (e) {
    setMsg('live-msg', both('live.replay_failed', { detail: pick(bilingual(e)) }), 'error');
  }
}
