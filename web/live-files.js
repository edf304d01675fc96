// @ts-check
// A live capture's downloads: its .bin (the course logger's layout) or .csv, named after the
// sensor and the time the session started.

import { download, bilingual, setMsg } from './dom.js';

/** @typedef {import('./state.js').LiveMeta} LiveMeta */

function stamp(ms) {
  const d = new Date(ms);
  const p = (n) => String(n).padStart(2, '0');
  return `${d.getFullYear()}${p(d.getMonth() + 1)}${p(d.getDate())}-${p(d.getHours())}${p(d.getMinutes())}${p(d.getSeconds())}`;
}

/**
 * @param {'bin' | 'csv'} ext
 * @param {LiveMeta} meta
 */
export function liveFileName(ext, meta) {
  return `live-${meta.sensor}-${stamp(meta.started)}.${ext}`;
}

/**
 * Downloads capture `cap` of session `meta` as `ext`.
 * @param {import('./pkg/imucal_live_wasm.js').LiveCapture} cap
 * @param {LiveMeta} meta
 * @param {'bin' | 'csv'} ext
 */
export function saveCapture(cap, meta, ext) {
  try {
    // The module's bytes are a copy out of its memory, never a SharedArrayBuffer's.
    const bytes = ext === 'csv' ? null : /** @type {Uint8Array<ArrayBuffer>} */ (cap.log());
    const blob = ext === 'csv' ? new Blob([cap.csv()], { type: 'text/csv;charset=utf-8' }) : new Blob([bytes], { type: 'application/octet-stream' });
    download(blob, liveFileName(ext, meta));
  } catch (e) {
    setMsg('live-msg', bilingual(e), 'error');
  }
}
