// @ts-check
// What the tabs loaded on their first opening (tab-gyro.js, tab-flight.js) share: building
// the panel once, restoring its fields, its drop zones, the debounce before a run, and a
// number field read as the core takes it (empty: the core's default).

import { addStrings, translate, both } from './i18n.js';
import * as persist from './persist.js';
import { $ } from './dom.js';
import { state } from './state.js';
import { refreshBusy } from './fits.js';

/**
 * `build` run once, however often the returned function is called; a failed build may be
 * tried again.
 * @param {() => Promise<void>} build
 */
export function once(build) {
  /** @type {Promise<void> | null} */
  let building = null;
  return () => {
    building ??= build().catch((e) => {
      building = null;
      throw e;
    });
    return building;
  };
}

/**
 * Fills panel `id` with `html` in the page's language, its strings added, and its named
 * fields as a reload left them.
 * @param {string} id
 * @param {string} html
 * @param {Record<string, {en: string, zh: string}>} strings
 */
export function buildPanel(id, html, strings) {
  addStrings(strings);
  const panel = $(id);
  panel.innerHTML = html;
  translate(panel);
  const saved = persist.loadSettings()?.fields ?? {};
  for (const input of /** @type {NodeListOf<HTMLInputElement>} */ (panel.querySelectorAll('input[name]'))) {
    if (!(input.name in saved)) continue;
    if (input.type === 'checkbox' || input.type === 'radio') input.checked = saved[input.name] === input.value;
    else input.value = saved[input.name];
  }
  return panel;
}

/**
 * A file dropped on `zone` or chosen in its file input `inputId` goes to `take`.
 * @param {HTMLElement} zone
 * @param {string} inputId
 * @param {(file: File) => void} take
 */
export function fileZone(zone, inputId, take) {
  for (const type of ['dragenter', 'dragover', 'dragleave', 'drop']) {
    zone.addEventListener(type, (/** @type {DragEvent} */ e) => {
      e.preventDefault();
      zone.classList.toggle('over', type === 'dragenter' || type === 'dragover');
      const file = type === 'drop' && e.dataTransfer?.files?.[0];
      if (file) take(file);
    });
  }
  $(inputId).addEventListener('change', (/** @type {Event} */ e) => {
    const input = /** @type {HTMLInputElement} */ (e.target);
    const file = input.files?.[0];
    input.value = '';
    if (file) take(file);
  });
}

/**
 * `run` after `delay` ms without another call, the page busy (tag `tag`) meanwhile, and
 * `render` now.
 * @param {string} tag
 * @param {() => void} run
 * @param {() => void} render
 */
export function debouncer(tag, run, render) {
  /** @type {ReturnType<typeof setTimeout> | undefined} */
  let timer;
  return (delay = 300) => {
    clearTimeout(timer);
    state.timers.waiting.add(tag);
    refreshBusy();
    timer = setTimeout(() => {
      state.timers.waiting.delete(tag);
      refreshBusy();
      run();
    }, delay);
    render();
  };
}

/**
 * Number fields read as the core takes them: a reader of field `id` (undefined when empty,
 * the field marked when not a number) and the first problem, in both languages, named by
 * the field's label.
 */
export function numberReader() {
  /** @type {{en: string, zh: string} | null} */
  let bad = null;
  const read = (/** @type {string} */ id) => {
    const input = /** @type {HTMLInputElement} */ ($(id));
    const s = input.value.trim().replace(/^−/, '-').replace(',', '.');
    const v = s === '' ? undefined : Number(s);
    const ok = v === undefined || Number.isFinite(v);
    mark(input, ok);
    if (!ok && !bad) {
      // The field's name in each language, from its label's string.
      const key = /** @type {HTMLElement | null} */ (document.querySelector(`label[for="${id}"] span`))?.dataset.i18n;
      const field = key ? both(key) : { en: id, zh: id };
      bad = { en: both('err.number', { field: field.en, value: input.value }).en, zh: both('err.number', { field: field.zh, value: input.value }).zh };
    }
    return v;
  };
  return { read, problem: () => bad, report: (/** @type {{en: string, zh: string}} */ msg) => (bad ??= msg) };
}

/** Marks `input` invalid for assistive technology and the styles, or clears the mark. */
export function mark(/** @type {HTMLInputElement} */ input, /** @type {boolean} */ ok) {
  if (ok) input.removeAttribute('aria-invalid');
  else input.setAttribute('aria-invalid', 'true');
}
