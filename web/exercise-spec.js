// @ts-check
// An exercise's file, for the student's panel (exercise.js, ?exercise=) and the teacher's
// view (teach.js, ?teach=): a built-in id (web/exercises/ID.json) or the address of a JSON
// file on the lab's own site, fetched and parsed; every failure a bilingual message.

import { both } from './i18n.js';

export const BUILT_IN = ['acc-basic', 'acc-g', 'mag-design', 'gyro-basic'];

/**
 * The exercise's address: a built-in id's file beside this script, or `param` as an address
 * relative to the page.
 * @param {string | null} param
 */
export function specUrl(param) {
  if (!param) throw both('ex.none');
  return BUILT_IN.includes(param) ? new URL(`./exercises/${param}.json`, import.meta.url) : new URL(param, document.baseURI);
}

/**
 * The exercise's JSON as `JSON.parse` returns it (the module reads and checks it); only
 * the lab's own origin, as the Content-Security-Policy allows.
 * @param {URL} url
 */
export async function fetchSpec(url) {
  if (url.origin !== location.origin) throw both('ex.other_origin', { url: url.href });
  let response;
  try {
    response = await fetch(url);
  } catch (e) {
    throw both('ex.fetch', { url: url.href, detail: e.message });
  }
  if (!response.ok) throw both('ex.fetch', { url: url.href, detail: `HTTP ${response.status}` });
  const text = await response.text();
  try {
    return JSON.parse(text);
  } catch (e) {
    throw both('ex.bad_json', { url: url.href, detail: e.message });
  }
}
