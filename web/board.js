// @ts-check
// Tab 4, the board's parameters beside the live capture (the module's LiveCapture reads and
// writes them; this file owns the card): the download's progress, the calibration the
// board applied (which goes with the capture to tab 1 or 3), the board's .params file, and
// the write of a fit: old → new, a confirmation, the old values offered as a .params file
// first, the write's progress, what was and was not written, and Restore.
//
// Safety: the write is offered only for a fit of this capture that the core says may be
// written (`px4_unwritable` null: not a failing verdict, a model PX4 stores), or for tab 6's
// chosen compass calibration of a flight log when the core gave its parameters (none after
// a Fail: `withheld` says why), and only after the student confirms the table of old → new
// values.

import { paramsText } from './pkg/imucal_wasm.js';
import { t, pick } from './i18n.js';
import { $, download, el } from './dom.js';
import { state } from './state.js';
import { liveFileName } from './live-files.js';
import { fitName } from './flight-view.js';

/** @typedef {import('./pkg/imucal_live_wasm.js').LiveStatus} LiveStatus */
/** @typedef {import('./pkg/imucal_live_wasm.js').PlanRow} PlanRow */
/** @typedef {import('./state.js').FitResult} FitResult */

// The card's own state is the store's `board`; the session it reads is the store's `live`.
const B = state.board;

/** The live tab's session: its capture, the serial link, its record and the name of its .bin. */
function live() {
  const { cap, link, meta } = state.live;
  return { cap, link, meta, file: meta ? liveFileName('bin', meta) : null };
}

/** Wires the card's buttons. */
export function init() {
  $('board-params').addEventListener('click', () => {
    const { cap } = live();
    if (cap) save(cap.paramsText(), 'board');
  });
  $('board-write').addEventListener('click', () => propose('write'));
  $('board-write-flight').addEventListener('click', () => propose('flight'));
  $('board-restore').addEventListener('click', () => propose('restore'));
  $('board-old').addEventListener('click', () => {
    const rows = B.confirm?.rows ?? [];
    save(paramsText(rows.map((r) => r.name), Float64Array.from(rows, (r) => r.old)), 'board-old');
  });
  $('board-cancel').addEventListener('click', () => {
    B.confirm = null;
    render();
  });
  $('board-go').addEventListener('click', go);
}

const now = () => performance.now();

function save(text, stem) {
  const stamp = new Date().toISOString().replace(/[-:]/g, '').replace('T', '-').slice(0, 15);
  download(new Blob([text], { type: 'text/plain;charset=utf-8' }), `${stem}-${stamp}.params`);
}

/** The link opened: ask for AUTOPILOT_VERSION and the parameter list. */
export function connected() {
  const { cap, link } = live();
  if (cap && link) link.send(cap.startParams(now()));
}

/** Sends what the session wants sent now (re-requests, the write's next PARAM_SET). */
export function pump() {
  const { cap, link } = live();
  if (!cap || !link) return;
  const bytes = cap.poll(now());
  if (bytes.length) link.send(bytes);
}

/** The link closed or was lost: a running write ends, with what was written named. */
export function closed() {
  live().cap?.stopWrite();
}

/**
 * The calibration the capture was taken with, [[name, value]], or null.
 * @param {LiveStatus | null} st
 * @returns {Array<[string, number]> | null}
 */
export function applied(st) {
  const a = st?.board?.applied;
  return a ? a.map((p) => [p.name, p.value]) : null;
}

/**
 * The fit of this capture, if tab 1 or 3 holds one.
 * @returns {FitResult | null}
 */
function fitOfCapture() {
  const { meta, file } = live();
  if (!meta) return null;
  const out = state.res[meta.sensor === 'mag' ? 'mag' : 'acc'];
  if (!out || out.fileName !== file || state.stale[meta.sensor === 'mag' ? 'mag' : 'acc']) return null;
  return out;
}

/**
 * Tab 6's chosen fit of a flight log, as this board's parameters: PX4's set, or
 * ArduPilot's when the board lists those names and not PX4's; null when tab 6 holds none.
 * @param {Set<string>} names the board's parameters
 * @returns {{file: string, fit: string, pairs: Array<[string, number]> | null, withheld: any} | null}
 */
function flightOffer(names) {
  const f = state.flight;
  const r = f?.reply?.result;
  if (!f || !r || f.stale || f.running) return null;
  const k = f.chosen ?? r.proposed;
  const set = r.params_by_fit[k];
  const offer = { file: f.reply.fileName, fit: r.fits[k] ? fitName(r.fits[k]) : '', withheld: r.withheld };
  if (!set) return { ...offer, pairs: null };
  const listed = (/** @type {Array<[string, number]>} */ pairs) => pairs.every(([n]) => names.has(n));
  return { ...offer, pairs: !listed(set.px4) && listed(set.ardupilot) ? set.ardupilot : set.px4 };
}

/** The board's parameter names. @param {LiveStatus | null | undefined} st */
const boardNames = (st) => new Set((st?.board?.values ?? []).map((p) => p.name));

/** @param {'write' | 'restore' | 'flight'} mode */
function propose(mode) {
  const { cap } = live();
  B.error = null;
  let pairs;
  if (mode === 'restore') pairs = B.old;
  else if (mode === 'flight') pairs = flightOffer(boardNames(cap?.status()))?.pairs;
  else {
    const out = fitOfCapture();
    if (!out || out.result.px4_unwritable) return render();
    pairs = out.result.px4_params;
  }
  if (!cap || !pairs?.length) return render();
  try {
    B.confirm = { mode, rows: cap.writePlan(pairs.map(([n]) => n), Float64Array.from(pairs, ([, v]) => v)) };
  } catch (e) {
    B.error = e;
  }
  render();
}

function go() {
  const { cap, link } = live();
  const c = B.confirm;
  if (!cap || !link || !c) return;
  try {
    const bytes = cap.beginWrite(c.rows.map((r) => r.name), Float64Array.from(c.rows, (r) => r.new), now());
    // What Restore writes back: the values before the first write of these parameters.
    if (c.mode !== 'restore') B.old = c.rows.map((r) => [r.name, r.old]);
    B.mode = c.mode;
    B.confirm = null;
    link.send(bytes);
  } catch (e) {
    B.error = e;
  }
  render();
}

/** @param {PlanRow[]} rows */
function rowsTable(rows) {
  const body = el('tbody');
  for (const r of rows) body.append(el('tr', { 'data-name': r.name }, el('th', { scope: 'row', text: r.name }), el('td', { 'data-q': 'old', text: String(r.old) }), el('td', { text: '→' }), el('td', { 'data-q': 'new', text: String(r.new) })));
  return el('table', { class: 'num' }, el('thead', {}, el('tr', {}, ...['brd.name', 'brd.old', '', 'brd.new'].map((k) => el('th', { scope: 'col', text: k ? t(k) : '' })))), body);
}

/**
 * Redraws the card from the session's status (`st`, LiveCapture.status()).
 * @param {LiveStatus | null} [st]
 */
export function render(st = state.live.cap?.status()) {
  const card = $('live-board');
  const b = st?.board;
  card.hidden = !b;
  if (!b) return;
  const { link } = live();
  const progress = $('board-progress');
  progress.textContent = pick(b.note);
  progress.dataset.state = b.state.state;
  progress.dataset.code = b.note.code;
  progress.classList.toggle('warn', b.state.state === 'no_answer' || b.state.state === 'incomplete');
  const bar = $('board-bar');
  bar.max = b.progress.count || 1;
  bar.value = b.progress.received;
  const shown = b.applied ?? b.values;
  $('board-values-h').textContent = t(b.applied ? 'brd.applied' : 'brd.values');
  const tbody = $('board-values');
  tbody.textContent = '';
  for (const p of shown) tbody.append(el('tr', { 'data-name': p.name }, el('th', { scope: 'row', text: p.name }), el('td', { 'data-q': 'value', text: String(p.value) })));
  $('board-params').disabled = !b.progress.received;

  // The write.
  const w = b.write;
  const running = !!w && !w.finished;
  const out = fitOfCapture();
  const why = $('board-write-why');
  let reason = null;
  if (!link) reason = t('brd.need_link');
  else if (!b.values.length) reason = t(b.state.state === 'no_answer' ? 'brd.no_params' : 'brd.need_params');
  else if (!out) reason = t('brd.need_fit', { tab: live().meta?.sensor === 'mag' ? 3 : 1 });
  else if (out.result.px4_unwritable) reason = pick(out.result.px4_unwritable);
  why.textContent = reason ?? t('brd.can_write', { n: out.result.px4_params.length, file: out.fileName });
  why.dataset.code = out?.result.px4_unwritable?.code ?? (reason ? 'none' : 'ok');
  $('board-write').disabled = !!reason || running || !!B.confirm;
  $('board-write').hidden = !!out?.result.px4_unwritable;

  // Tab 6's compass calibration.
  const offer = flightOffer(boardNames(st));
  let flightWhy = null;
  if (!offer?.pairs) flightWhy = offer?.withheld ? pick(offer.withheld) : t('brd.flight_none');
  else if (!link) flightWhy = t('brd.need_link');
  else if (!b.values.length) flightWhy = t(b.state.state === 'no_answer' ? 'brd.no_params' : 'brd.need_params');
  const fwhy = $('board-flight-why');
  fwhy.textContent = flightWhy ?? t('brd.flight_can', { n: offer?.pairs?.length ?? 0, fit: offer?.fit ?? '', file: offer?.file ?? '' });
  fwhy.dataset.code = offer?.withheld?.code ?? (flightWhy ? 'none' : 'ok');
  $('board-write-flight').disabled = !!flightWhy || running || !!B.confirm;

  const confirm = $('board-confirm');
  confirm.hidden = !B.confirm;
  if (B.confirm) {
    $('board-confirm-h').textContent = t(B.confirm.mode === 'restore' ? 'brd.confirm_restore' : 'brd.confirm', { n: B.confirm.rows.length });
    $('board-plan').replaceChildren(rowsTable(B.confirm.rows));
    $('board-go').textContent = t(B.confirm.mode === 'restore' ? 'brd.go_restore' : 'brd.go', { n: B.confirm.rows.length });
    $('board-go').disabled = !link;
  }

  const status = $('board-write-status');
  const list = $('board-write-list');
  list.textContent = '';
  status.hidden = !w && !B.error;
  if (B.error) {
    status.textContent = pick(B.error);
    status.dataset.code = B.error.code ?? '';
  } else if (w) {
    status.textContent = `${t(B.mode === 'restore' ? 'brd.restoring' : 'brd.writing')} ${pick(w.note)}`;
    status.dataset.code = w.note.code;
    status.dataset.finished = w.finished ? '1' : '0';
    status.classList.toggle('warn', w.finished && !w.complete);
    for (const [name, s] of w.items) list.append(el('li', { 'data-name': name, 'data-state': s.state, text: `${name}: ${t(`brd.item_${s.state}`)}` }));
  }
  const restore = $('board-restore');
  restore.hidden = !B.old || !w || !w.finished;
  restore.disabled = !link || running || !!B.confirm;
}
