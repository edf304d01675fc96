// @ts-check
// The page's one state object, and the settings that survive a reload (localStorage via
// store.js): form fields, tab, language, type size, where the CAL values came from.

import { lang } from './i18n.js';
import * as store from './store.js';
import { setLarge } from './dom.js';

/** @typedef {import('./engine.js').FitReply} FitReply */
/** @typedef {import('./engine.js').CompareReply} CompareReply */
/** @typedef {import('./pkg/imucal_wasm.js').Inspection} Inspection */
/** @typedef {import('./pkg/imucal_wasm.js').Truth} Truth */

/**
 * A log loaded into a slot: `info` is the module's Inspection once the worker has read it,
 * `bad` when it could not; `stream` names a live capture's IMU stream PX4 had calibrated.
 * @typedef {{name: string, truth: Truth | null, stream: string | null, info: Inspection | null, bad: boolean, size: number}} LoadedFile
 */

/**
 * A fit's reply as the page keeps it, with the log's name.
 * @typedef {FitReply & {fileName: string}} FitResult
 */

/**
 * The analysis experiment's reply as kept, with the slot its attitude recording came from.
 * @typedef {CompareReply & {attSource: 'att' | 'acc'}} GResult
 */

export const state = {
  tab: 'acc',
  large: false,
  /** @type {{acc: LoadedFile | null, att: LoadedFile | null, mag: LoadedFile | null}} */
  files: { acc: null, att: null, mag: null },
  /**
   * The last good result of each (g holds the attitude).
   * @type {{acc: FitResult | null, g: GResult | null, mag: FitResult | null}}
   */
  res: { acc: null, g: null, mag: null },
  stale: { acc: false, g: false, mag: false },
  status: { acc: null, g: null, att: null, mag: null }, // {key, vars} | {progress}
  running: { acc: false, g: false, att: false, mag: false },
  gen: { acc: 0, g: 0, att: 0, mag: 0, 'inspect-acc': 0, 'inspect-att': 0, 'inspect-mag': 0 },
  msgs: {}, // message box id → {msg: {en, zh}, kind}
  fitBox: {}, // experiment → the message box its last fit error went to
  warnings: { acc: [], mag: [], att: [] },
  // Where each sensor's CAL_* values came from: {source: 'none' | 'sample' | 'typed' |
  // 'params' | 'board', file (the sample or .params file), log (the log they were set for),
  // stream (a live capture's IMU stream, when PX4 had calibrated it)}.
  calFrom: { acc: { source: 'none' }, mag: { source: 'none' } },
  /**
   * The worker's queue.
   * @type {import('./engine.js').Engine | null}
   */
  engine: null,
  lastAccRequest: null, // the request of the last accelerometer fit, which tab 2 repeats
  nextSeed: 1, // the simulator's seed for the next sample
};

/** The form's named fields, the settings a reload restores. */
export function allFormInputs() {
  return [.../** @type {NodeListOf<HTMLInputElement | HTMLSelectElement>} */ (document.querySelectorAll('main input[name]:not([type=file]), main select[name]'))];
}

export function collectSettings() {
  const fields = {};
  for (const input of allFormInputs()) {
    if (input.type === 'radio') {
      if (input.checked) fields[input.name] = input.value;
    } else fields[input.name] = input.value;
  }
  return { lang: lang(), tab: state.tab, large: state.large, fields, seed: state.nextSeed, calFrom: state.calFrom };
}

let saveTimer = 0;

export function saveSoon() {
  if (saveTimer) clearTimeout(saveTimer);
  else store.pending(1);
  saveTimer = setTimeout(() => {
    saveTimer = 0;
    store.saveSettings(collectSettings());
    store.pending(-1);
  }, 150);
}

export function applySettings(s) {
  if (!s) return;
  if (s.fields) {
    for (const input of allFormInputs()) {
      if (!(input.name in s.fields)) continue;
      if (input.type === 'radio') input.checked = input.value === s.fields[input.name];
      else input.value = s.fields[input.name];
    }
  }
  if (s.large) setLarge(true);
  if (s.seed) state.nextSeed = s.seed;
  if (s.calFrom?.acc && s.calFrom?.mag) state.calFrom = s.calFrom;
  if (s.tab) state.tab = s.tab;
}
