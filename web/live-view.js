// @ts-check
// Tab 4's panel as the store holds it: the buttons, the link's facts, the stream, the guide
// (pose tiles, face bars or turn tiles (live-gyro.js), with the coverage), the state line, the 3D view and the kept
// sessions. What the guide shows is decided by the core (LiveStatus: which point stands for
// which pose, the coverage, the link's health, readings in g); this file lays it out.

import * as serial from './serial.js';
import { t } from './i18n.js';
import * as figures from './figures.js';
import { $, bilingual, renderMsg, setMsg } from './dom.js';
import { state } from './state.js';
import * as board from './board.js';
import { poseIcon } from './live-pose.js';
import { buildGyroGuide, renderGyroGuide, gyroStateText } from './live-gyro.js';

/** @typedef {import('./pkg/imucal_live_wasm.js').LiveStatus} LiveStatus */
/** @typedef {import('./pkg/imucal_live_wasm.js').DecoderStats} DecoderStats */
/** @typedef {import('./types.js').LiveSensor} LiveSensor */

const S = state.live;
const SPHERE_MS = 250;
const TRAIL = 120; // live readings kept for the 3D view
const NO_COVERAGE = { reached: [false, false, false, false, false, false], tilted: 0, full: [false, false, false, false, false, false] };

/** @returns {LiveSensor} */
export function selectedSensor() {
  const v = /** @type {HTMLInputElement | null} */ (document.querySelector('input[name="live-sensor"]:checked'))?.value;
  return v === 'mag' || v === 'gyro' ? v : 'acc';
}

/** @param {LiveSensor} sensor */
export function setSensorRadio(sensor) {
  for (const r of /** @type {NodeListOf<HTMLInputElement>} */ (document.querySelectorAll('input[name="live-sensor"]'))) r.checked = r.value === sensor;
  S.sensor = sensor;
}

/** Everything, e.g. after a language switch. */
export function render() {
  renderSupport();
  renderMsg('live-msg');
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

export function renderButtons() {
  const ok = serial.support() === 'ok' && !!S.lab;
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

export function renderLive(force = false) {
  S.status = S.cap ? S.cap.status() : null;
  const a = S.status && S.status.latest_acc;
  if (a && (!S.lastAcc || a.some((v, i) => v !== S.lastAcc[i]))) {
    S.lastAcc = a;
    S.trail.push(S.status.latest_acc_g);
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
  dl.classList.toggle('unhealthy', !st.link_healthy);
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

function redoButton(point) {
  const b = document.createElement('button');
  b.type = 'button';
  b.className = 'btn small';
  b.dataset.action = 'live-redo';
  b.textContent = t('live.redo_btn');
  if (point != null) b.dataset.point = String(point);
  return b;
}

/** Lays out the guide's tiles (poses) or bars (faces) for the sensor chosen. */
export function buildGuide() {
  const guide = $('live-guide');
  const course = S.course;
  guide.textContent = '';
  guide.dataset.sensor = S.sensor;
  if (!course) return;
  if (S.sensor === 'acc') {
    $('live-guide-h').textContent = t('live.poses_h');
    const ol = document.createElement('ol');
    ol.className = 'poses';
    course.poses.forEach((u, j) => {
      const li = document.createElement('li');
      li.className = 'pose';
      li.dataset.pose = String(j);
      const cap = document.createElement('span');
      cap.className = 'pose-name';
      cap.textContent = `${j + 1}. ${t(`pose.${j}`)}`;
      const val = document.createElement('output');
      val.className = 'pose-value';
      const b = redoButton(null);
      b.hidden = true;
      li.append(poseIcon(u), cap, val, b);
      ol.append(li);
    });
    const extra = document.createElement('ul');
    extra.className = 'pose-extra';
    extra.id = 'live-extra';
    guide.append(ol, extra);
  } else if (S.sensor === 'gyro') {
    $('live-guide-h').textContent = t('live.gyro_h');
    buildGyroGuide(guide);
  } else {
    $('live-guide-h').textContent = t('live.faces_h');
    const ul = document.createElement('ul');
    ul.className = 'faces';
    course.faces.forEach(({ face: name, direction }, f) => {
      const li = document.createElement('li');
      li.className = 'face';
      li.dataset.face = name;
      li.dataset.i = String(f);
      const label = document.createElement('span');
      label.className = 'face-name';
      label.textContent = `${name} · ${t(`face.${name}`)}`;
      const bar = document.createElement('progress');
      bar.max = course.per_face;
      bar.value = 0;
      bar.setAttribute('aria-label', `${name} · ${t(`face.${name}`)}`);
      const n = document.createElement('output');
      n.className = 'face-count';
      n.textContent = `0 / ${course.per_face}`;
      li.append(poseIcon(direction), label, bar, n);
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
  const course = S.course;
  if (!course) return;
  if (guide.dataset.sensor !== S.sensor) buildGuide();
  const prog = $('live-progress');
  const count = $('live-count');
  const cov = $('live-coverage');
  const coverage = st?.coverage ?? NO_COVERAGE;
  const dirs = course.faces.map(({ face }, f) => [face, coverage.reached[f]]);
  const n = st?.captured ?? 0;
  count.dataset.n = String(n);
  if (S.sensor === 'acc') {
    const points = st ? st.points : [];
    const byPose = st?.poses.by_pose ?? [];
    for (const li of guide.querySelectorAll('li.pose')) {
      const j = Number(li.dataset.pose);
      const i = byPose[j] ?? null;
      const lit = i != null;
      li.classList.toggle('lit', lit);
      li.classList.toggle('flash', lit && i === S.flash.pose);
      li.dataset.point = lit ? String(i) : '';
      li.querySelector('.pose-value').textContent = lit ? `#${i + 1}: ${fmt3(points[i].value)}` : '';
      const b = li.querySelector('button');
      b.hidden = !lit;
      if (lit) {
        b.dataset.point = String(i);
        b.setAttribute('aria-label', t('live.redo_aria', { n: i + 1, pose: t(`pose.${j}`) }));
      }
    }
    const extra = $('live-extra');
    extra.textContent = '';
    for (const i of st?.poses.others ?? []) {
      const li = document.createElement('li');
      li.className = `pose-other${i === S.flash.pose ? ' flash' : ''}`;
      li.append(`${t('live.other_pose', { n: i + 1 })}: ${fmt3(points[i].value)} `, redoButton(i));
      extra.append(li);
    }
    prog.max = course.points;
    prog.value = n;
    count.textContent = t('live.count_acc', { n, total: course.points });
    renderCoverage(cov, dirs, t('live.coverage_acc', { k: coverage.reached.filter(Boolean).length, tilted: coverage.tilted }));
  } else if (S.sensor === 'gyro') {
    renderGyroGuide(st);
    prog.max = course.gyro.turns;
    prog.value = n;
    count.textContent = t('live.count_gyro', { n, total: course.gyro.turns });
    renderCoverage(cov, dirs, t('live.coverage_gyro', { k: coverage.reached.filter(Boolean).length }));
  } else {
    const faces = st && st.faces ? st.faces : [0, 0, 0, 0, 0, 0];
    for (const li of guide.querySelectorAll('li.face')) {
      const f = Number(li.dataset.i);
      li.querySelector('progress').value = faces[f];
      li.querySelector('.face-count').textContent = `${faces[f]} / ${course.per_face}`;
      li.classList.toggle('lit', coverage.full[f]);
      li.classList.toggle('flash', f === S.flash.face);
    }
    const total = course.per_face * course.faces.length;
    prog.max = total;
    prog.value = n;
    count.textContent = t('live.count_mag', { n, total });
    renderCoverage(cov, dirs, t('live.coverage_mag', { k: coverage.full.filter(Boolean).length }));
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
  else if (S.sensor === 'gyro') text = st.gyro ? gyroStateText(st.gyro) : t('live.waiting_stream');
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
  line.dataset.state = st ? (st.done ? 'done' : (st.state?.state ?? st.gyro?.state.state ?? (st.stream ? 'streaming' : 'waiting'))) : 'idle';
}

/**
 * @param {LiveStatus | null} st
 * @param {boolean} force
 */
function renderSphere(st, force) {
  const canvas = $('plot-live-sphere');
  const now = performance.now();
  if (!S.lab || (!force && now - S.lastSphere < SPHERE_MS)) {
    if (!force) S.dirty = true; // draw it on a later tick
    return;
  }
  S.lastSphere = now;
  if (!st) return figures.clear(canvas);
  const onError = (e) => setMsg('live-msg', bilingual(e), 'error');
  if (S.sensor !== 'mag') {
    // The live reading's trail and the captured points (or the holds), in units of g.
    figures.sphere(canvas, Float64Array.from(S.trail.flat()), Float64Array.from(st.points_g.flat()), onError);
  } else {
    const poses = Float64Array.from(st.mag_samples.flat());
    figures.coverage(canvas, { poses, faces: Uint32Array.from(st.faces ?? [0, 0, 0, 0, 0, 0]), target: S.course?.per_face ?? 0 }, onError);
  }
}

/** The kept sessions, each with its actions (data-action, data-sid). */
export function renderOffers() {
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
    const what = t(`live.offer_${m.sensor}`, { n: m.points ?? 0 });
    const kept = t(m.delivered ? 'live.offer_delivered' : m.done ? 'live.offer_done' : 'live.offer_unfinished');
    const text = document.createElement('span');
    text.textContent = `${when} · ${what} · ${Math.max(1, Math.round(m.bytes / 1024))} KB · ${kept} `;
    li.append(text);
    for (const [act, ext, key] of [['live-resume', null, 'live.resume'], ['live-kept', 'bin', 'live.download_bin'], ['live-kept', 'csv', 'live.download_csv'], ['live-discard', null, 'live.discard']]) {
      const b = document.createElement('button');
      b.type = 'button';
      b.className = 'btn small';
      b.dataset.sid = m.sid;
      b.dataset.action = act;
      if (ext) b.dataset.ext = ext;
      b.textContent = t(key);
      li.append(b);
    }
    box.append(li);
  }
}
