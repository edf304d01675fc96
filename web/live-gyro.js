// @ts-check
// Tab 4's guide in the gyroscope mode: the three steps (hold for the initial period, turn,
// hold), the current hold's progress and one tile per turn wanted. The core decides what
// each reading means (LiveStatus.gyro, the events); this file lays it out.

import { t } from './i18n.js';
import { state } from './state.js';

/** @typedef {import('./pkg/imucal_live_wasm.js').LiveStatus} LiveStatus */

const S = state.live;

/** Lays out the steps and the turn tiles for the course's targets. */
export function buildGyroGuide(guide) {
  const g = S.course?.gyro;
  if (!g) return;
  const steps = document.createElement('ol');
  steps.className = 'gyro-steps';
  for (const [step, key] of [['initial', 'live.gyro_step_initial'], ['turn', 'live.gyro_step_turn'], ['hold', 'live.gyro_step_hold']]) {
    const li = document.createElement('li');
    li.dataset.step = step;
    li.textContent = t(key, { s: g.still.initial_s, hold: g.hold_s, deg: g.min_turn_deg });
    steps.append(li);
  }
  const hold = document.createElement('progress');
  hold.id = 'live-hold';
  hold.max = 1;
  hold.value = 0;
  hold.setAttribute('aria-label', t('live.gyro_hold_aria'));
  const turns = document.createElement('ol');
  turns.className = 'turns';
  turns.id = 'live-turns';
  for (let k = 1; k <= g.turns; k++) {
    const li = document.createElement('li');
    li.className = 'turn';
    li.dataset.turn = String(k);
    li.textContent = String(k);
    turns.append(li);
  }
  const rejected = document.createElement('p');
  rejected.className = 'hint';
  rejected.id = 'live-rejected';
  const calibrated = document.createElement('p');
  calibrated.className = 'note';
  calibrated.textContent = t('live.gyro_calibrated');
  guide.append(steps, hold, turns, rejected, calibrated);
}

/**
 * The steps' highlight, the hold's bar, the turn tiles.
 * @param {LiveStatus | null} st
 */
export function renderGyroGuide(st) {
  const p = st?.gyro;
  const state = p?.state.state ?? 'initial';
  const step = state === 'initial' ? 'initial' : state === 'moving' || state === 'held' ? 'turn' : 'hold';
  for (const li of /** @type {NodeListOf<HTMLElement>} */ (document.querySelectorAll('#live-guide .gyro-steps li'))) li.classList.toggle('lit', !!p && state !== 'done' && li.dataset.step === step);
  const hold = /** @type {HTMLProgressElement | null} */ (document.getElementById('live-hold'));
  if (hold) {
    const s = p?.state;
    hold.value = s && (s.state === 'initial' || s.state === 'holding') ? s.progress : s && s.state !== 'moving' ? 1 : 0;
  }
  const n = p?.turns ?? 0;
  for (const li of document.querySelectorAll('#live-turns li.turn')) {
    const k = Number(/** @type {HTMLElement} */ (li).dataset.turn);
    li.classList.toggle('lit', k <= n);
    li.classList.toggle('flash', k === S.flash.pose + 1);
  }
  const rejected = document.getElementById('live-rejected');
  if (rejected) rejected.textContent = p?.rejected ? t('live.gyro_rejected', { n: p.rejected }) : '';
}

/**
 * The state line's text in the gyroscope mode.
 * @param {NonNullable<LiveStatus['gyro']>} p
 */
export function gyroStateText(p) {
  const s = p.state;
  if (s.state === 'initial') return t('live.gyro_initial', { p: Math.round(s.progress * 100), s: p.initial_s });
  if (s.state === 'holding') return t('live.gyro_holding', { p: Math.round(s.progress * 100) });
  if (s.state === 'held') return t('live.gyro_held');
  return t('live.gyro_moving');
}

/**
 * What a gyroscope event means for the panel: the state line's note, and the turn tile to
 * flash (its index, or -1).
 * @param {Extract<import('./pkg/imucal_live_wasm.js').LiveEvent, {source: 'gyro'}>} e
 * @returns {{key: string, vars?: Record<string, unknown>, turn: number} | null}
 */
export function gyroNote(e) {
  const r1 = (/** @type {number} */ x) => Math.round(x * 10) / 10;
  switch (e.kind) {
    case 'initial_done':
      return { key: 'live.gyro_initial_done', vars: { s: r1(e.seconds), hz: Math.round(e.rate_hz) }, turn: -1 };
    case 'initial_restarted':
      return { key: 'live.gyro_restarted', vars: { s: r1(e.seconds) }, turn: -1 };
    case 'turn_recorded':
      return { key: 'live.gyro_turn', vars: { n: e.turn, total: e.wanted, deg: Math.round(e.degrees) }, turn: e.turn - 1 };
    case 'turn_too_fast':
      return { key: 'live.gyro_too_fast', vars: { deg: r1(e.degrees), max: e.max }, turn: -1 };
    case 'turn_too_small':
      return { key: 'live.gyro_too_small', vars: { deg: Math.round(e.degrees), min: e.min }, turn: -1 };
    case 'hold_too_short':
      return { key: 'live.gyro_short_hold', vars: { s: r1(e.seconds), want: e.wanted_s }, turn: -1 };
    default:
      return null;
  }
}
