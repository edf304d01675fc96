// @ts-check
// The four tabs: which one is open. Opening tab 4 also loads the capture tab's script,
// through the hook main.js gives (onLiveOpen), so this file imports none of it.

import * as figures from './figures.js';
import { $ } from './dom.js';
import { state } from './state.js';
import { saveSoon } from './settings.js';

export const TABS = ['acc', 'g', 'mag', 'live'];

/** @type {() => void} */
let openLive = () => {};

/**
 * What opening tab 4 does (main.js: load the capture tab).
 * @param {() => void} open
 */
export function onLiveOpen(open) {
  openLive = open;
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
  // The fit options concern the three experiments, not the live capture.
  $('options').hidden = name === 'live';
  if (name === 'live' && state.engine) openLive();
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
