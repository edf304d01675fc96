// @ts-check
// The settings that survive a reload (localStorage via persist.js): form fields, tab,
// language, type size, the simulator's next seed, where the CAL values came from.

import { lang } from './i18n.js';
import * as persist from './persist.js';
import { setLarge } from './dom.js';
import { state } from './state.js';

/** The form's named fields, the settings a reload restores. */
export function allFormInputs() {
  return [.../** @type {NodeListOf<HTMLInputElement | HTMLSelectElement>} */ (document.querySelectorAll('main input[name]:not([type=file]), main select[name]'))];
}

export function collectSettings() {
  // Tabs 5's and 6's fields are on the page once they have opened; until then, as saved.
  const fields = { ...persist.loadSettings()?.fields };
  for (const input of allFormInputs()) {
    if (input.type === 'radio') {
      if (input.checked) fields[input.name] = input.value;
    } else if (input.type === 'checkbox') fields[input.name] = input.checked ? input.value : '';
    else fields[input.name] = input.value;
  }
  return { lang: lang(), tab: state.tab, large: state.large, fields, seed: state.nextSeed, calFrom: state.calFrom };
}

export function saveSoon() {
  const timers = state.timers;
  if (timers.save) clearTimeout(timers.save);
  else persist.pending(1);
  timers.save = setTimeout(() => {
    timers.save = 0;
    persist.saveSettings(collectSettings());
    persist.pending(-1);
  }, 150);
}

export function applySettings(s) {
  if (!s) return;
  if (s.fields) {
    for (const input of allFormInputs()) {
      if (!(input.name in s.fields)) continue;
      if (input.type === 'radio' || input.type === 'checkbox') input.checked = input.value === s.fields[input.name];
      else input.value = s.fields[input.name];
    }
  }
  if (s.large) setLarge(true);
  if (s.seed) state.nextSeed = s.seed;
  if (s.calFrom?.acc && s.calFrom?.mag) state.calFrom = s.calFrom;
  if (s.tab) state.tab = s.tab;
}
