// @ts-check
// The six tabs: which one is open. Opening tab 4, 5 or 6 also loads its script, through the
// hook main.js gives (onOpen), so this file imports none of it.

import * as figures from './figures.js';
import { $ } from './dom.js';
import { state } from './state.js';
import { saveSoon } from './settings.js';

export const TABS = ['acc', 'g', 'mag', 'live', 'gyro', 'flight'];

/** @type {Record<string, () => void>} */
const opens = {};

/**
 * What opening `tab` does (main.js: load its script).
 * @param {string} tab
 * @param {() => void} open
 */
export function onOpen(tab, open) {
  opens[tab] = open;
}

export function selectTab(name, focus = false) {
  if (!TABS.includes(name)) name = 'acc';
  state.tab = name;
  for (const tab of TABS) {
    const b = $(`tab-${tab}`);
    const on = tab === name;
    b.setAttribute('aria-selected', String(on));
    b.tabIndex = on ? 0 : -1;
    $(`panel-${tab}`).hidden = !on;
    if (on && focus) b.focus();
  }
  // The fit options concern the three experiments of tabs 1–3 only.
  $('options').hidden = name === 'live' || name === 'gyro' || name === 'flight';
  if (state.engine) opens[name]?.();
  figures.redrawAll($(`panel-${name}`));
  saveSoon();
}

/**
 * The tab a key press in the tab list moves to, or null.
 * @param {string} key
 */
export function tabForKey(key) {
  const i = TABS.indexOf(state.tab);
  if (key === 'ArrowRight') return TABS[(i + 1) % TABS.length];
  if (key === 'ArrowLeft') return TABS[(i + TABS.length - 1) % TABS.length];
  if (key === 'Home') return TABS[0];
  if (key === 'End') return TABS[TABS.length - 1];
  return null;
}
