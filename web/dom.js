// @ts-check
// The one DOM helper of the page: elements, number formatting, message boxes, downloads.
// Every tab's script lays out what the core computed through these; none of them computes.

import { pick } from './i18n.js';
import { state } from './state.js';

/** @typedef {import('./types.js').Bilingual} Bilingual */
/** @typedef {import('./types.js').NoteError} NoteError */

/**
 * The element with this id. Typed loosely: each caller knows which element its id names
 * (an input, a canvas, a table), and the page's ids are checked by the browser tests.
 * @param {string} id
 * @returns {any}
 */
export const $ = (id) => document.getElementById(id);
export const AXES = ['x', 'y', 'z'];

/**
 * {en, zh} of a message in the page's one shape (a Note, or an error carrying its fields),
 * or of anything else thrown.
 * @returns {Bilingual}
 */
export function bilingual(e) {
  if (e == null || typeof e !== 'object') return { en: String(e), zh: String(e) };
  const en = String(e.en ?? e.message ?? e);
  return { en, zh: e.zh ? String(e.zh) : en };
}

export function setMsg(id, msg, kind = 'error') {
  const el = $(id);
  if (!el) return;
  if (msg) state.msgs[id] = { msg, kind };
  else delete state.msgs[id];
  renderMsg(id);
}

/**
 * Where a failed figure of `exp` is reported: its panel's message box.
 * @param {'acc' | 'att' | 'g' | 'mag'} exp
 */
export function plotError(exp) {
  return (e) => {
    const box = exp === 'att' ? 'err-att-file' : exp === 'g' ? 'err-g-fit' : `err-${exp}-fit`;
    setMsg(box, bilingual(e));
  };
}

export function renderMsg(id) {
  const el = $(id);
  const m = state.msgs[id];
  el.hidden = !m;
  el.textContent = m ? pick(m.msg) : '';
  el.classList.toggle('info', !!m && m.kind === 'info');
  el.classList.toggle('error', !m || m.kind !== 'info');
  el.setAttribute('role', m && m.kind === 'info' ? 'status' : 'alert');
}

export function banner(msg) {
  state.msgs.banner = msg ? { msg, kind: 'error' } : undefined;
  const el = $('banner');
  el.hidden = !msg;
  el.textContent = msg ? pick(msg) : '';
}

export function fmt(v, d = 6) {
  if (v == null || !Number.isFinite(Number(v))) return '—';
  const x = Number(v);
  return (Object.is(x, -0) ? 0 : x).toFixed(d);
}

export function fmtCost(v) {
  if (v == null || !Number.isFinite(v)) return '—';
  if (v === 0) return '0';
  const a = Math.abs(v);
  return a >= 1e-3 && a < 1e5 ? String(Number(v.toPrecision(5))) : v.toExponential(4);
}

export function el(tag, attrs = {}, ...children) {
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

export function row(cells, head = false) {
  return el('tr', {}, ...cells.map((c, i) => (typeof c === 'object' && c && c.nodeType ? c : el(head || i === 0 ? 'th' : 'td', { scope: head ? 'col' : i === 0 ? 'row' : null, text: c }))));
}

export function td(text, q, cls) {
  return el('td', { 'data-q': q, class: cls, text });
}

export function setLarge(on) {
  state.large = on;
  document.documentElement.classList.toggle('large', on);
  $('large-toggle').setAttribute('aria-pressed', String(on));
}

/** Saves a Blob as a download named `name`. */
export function download(blob, name) {
  const url = URL.createObjectURL(blob);
  const a = document.createElement('a');
  a.href = url;
  a.download = name;
  document.body.append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(url), 10000);
}

/** Saves a canvas as a PNG file. */
export function savePng(canvas, name) {
  canvas.toBlob((blob) => {
    if (blob) download(blob, name);
  }, 'image/png');
}
