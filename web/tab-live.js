// @ts-check
// Tab 4, live capture: a Pixhawk on USB feeds the calibration module's LiveCapture. This
// file wires the panel and runs its clock; the concerns are apart: live-session.js (the
// session, kept in IndexedDB and replayed), live-link.js (the serial link and the
// session's events), live-view.js (the panel drawn from the store), live-pose.js (the
// pose pictures), live-gyro.js (the gyroscope mode's guide), board.js (the board's parameters and the write). The tab's scripts,
// strings (i18n-live.js) and module load when it first opens (main.js). The DOM is redrawn
// at most every RENDER_MS, whatever the byte rate.

import * as serial from './serial.js';
import { both, addStrings, translate } from './i18n.js';
import { strings } from './i18n-live.js';
import { $, setMsg } from './dom.js';
import { state } from './state.js';
import * as board from './board.js';
import { startSession, flush, resume, discard, refreshOffers, handOver, redo, downloadCurrent, downloadKept } from './live-session.js';
import { connect } from './live-link.js';
import { render, renderLive, buildGuide, selectedSensor } from './live-view.js';

export { render };

/** @typedef {import('./state.js').LiveModule} LiveModule */
/** @typedef {import('./state.js').Deliver} Deliver */

const S = state.live;
const RENDER_MS = 100;
const FLUSH_MS = 250;
const NO_DATA_MS = 4000;

/**
 * What each generated button of the panel (data-action="…") does: the redo buttons of the
 * guide (data-point), and the kept sessions' (data-sid, data-ext).
 * @type {Record<string, (b: HTMLElement) => void>}
 */
const ACTIONS = {
  'live-redo': (b) => {
    if (b.dataset.point) redo(Number(b.dataset.point));
  },
  'live-resume': (b) => resume(b.dataset.sid),
  'live-kept': (b) => downloadKept(b.dataset.sid, b.dataset.ext === 'csv' ? 'csv' : 'bin'),
  'live-discard': (b) => discard(b.dataset.sid),
};

/**
 * Wires the panel. Safe to call before a Pixhawk is ever seen.
 * @param {{lab: LiveModule, deliver: Deliver}} deps
 */
export async function init(deps) {
  addStrings(strings);
  translate($('panel-live'));
  S.lab = deps.lab;
  S.course = deps.lab.course();
  S.deliver = deps.deliver;
  S.sensor = selectedSensor();
  wire();
  board.init();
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
    setMsg('live-msg', null);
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
  $('panel-live').addEventListener('click', (e) => {
    const b = /** @type {HTMLElement | null} */ (/** @type {Element} */ (e.target).closest('[data-action]'));
    const act = b && ACTIONS[b.dataset.action];
    if (act) act(b);
  });
}

function tick() {
  if (S.link) board.pump();
  // No data for a while after connecting: say what to check (once per silence).
  const msg = state.msgs['live-msg'];
  if (S.link && !S.lastDataAt && performance.now() - S.connectedAt > NO_DATA_MS && !msg?.noData) {
    setMsg('live-msg', both('live.no_data'), 'error');
    state.msgs['live-msg'].noData = true;
  }
  if (S.link && S.lastDataAt && msg?.noData) setMsg('live-msg', both('live.connected'), 'info');
  if (S.flash.until && performance.now() > S.flash.until) {
    S.flash = { pose: -1, face: -1, until: 0 };
    S.dirty = true;
  }
  if (!S.dirty) return;
  S.dirty = false;
  renderLive();
}
