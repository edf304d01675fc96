// @ts-check
// The fit request read from the form, with every field checked and its problem shown next
// to it (in both languages).

import { both } from './i18n.js';
import { setMsg } from './dom.js';
import { state } from './state.js';
import * as lab from './pkg/imucal_wasm.js';

/** @typedef {import('./pkg/imucal_wasm.js').Request} Request */

/** @type {Request | null} the module's answer, kept: it never changes */
let defaults = null;

/** The core's default request, the solver's limits written out (once the module is initialised). */
export function defaultRequest() {
  defaults ??= lab.defaultRequest();
  return defaults;
}

/** The form's number fields the core gives a default. */
const DEFAULTED = /** @type {const} */ (['g', 'dp', 'max_iterations', 'tol_gradient', 'tol_step']);

/** Fills each of those fields still empty (not restored from the last visit, not typed) with the core's default. */
export function fillDefaults() {
  const d = defaultRequest();
  for (const name of DEFAULTED) {
    const input = /** @type {HTMLInputElement | null} */ (document.querySelector(`input[name="${name}"]`));
    if (input && input.value.trim() === '') input.value = String(d[name]);
  }
}

export const OPTION_FIELDS = ['model', 'start', 'points', 'fields', 'points_fields', 'jacobian', 'init', 'p_min', 'p_max', 'dp', 'max_iterations', 'tol_gradient', 'tol_step'];

/** A field choice: the 0-based first field, or null for "from the fields' roles". */
function fieldIndex(name) {
  const v = fieldValue(name);
  return v && v !== 'auto' ? Number(v) : null;
}

export function fieldValue(name) {
  /** @type {HTMLInputElement | HTMLSelectElement | null} */
  const input = document.querySelector(`[name="${name}"]:not([type=radio])`) || document.querySelector(`[name="${name}"]:checked`);
  return input ? input.value : '';
}

function fieldLabel(name) {
  const input = document.querySelector(`[name="${name}"]`);
  const label = input && input.id ? document.querySelector(`label[for="${input.id}"]`) : null;
  return label ? label.textContent.replace(/\s+/g, ' ').trim() : name;
}

class InputError extends Error {
  constructor(box, msg, field) {
    super(msg.en);
    this.msg = msg;
    this.box = box;
    this.field = field;
  }
}

function number(name, box, { positive = false, integer = false } = {}) {
  const raw = fieldValue(name).trim().replace(/^−/, '-').replace(',', '.');
  const v = raw === '' ? NaN : Number(raw);
  const field = fieldLabel(name);
  if (!Number.isFinite(v)) throw new InputError(box, both('err.number', { field, value: fieldValue(name) }), name);
  if (integer && (!Number.isInteger(v) || v < 1)) throw new InputError(box, both('err.integer', { field }), name);
  if (positive && !(v > 0)) throw new InputError(box, both('err.positive', { field }), name);
  return v;
}

function list(name, box) {
  const raw = fieldValue(name).trim();
  if (!raw) return null;
  const parts = raw.split(/[\s,;]+/).filter(Boolean).map((s) => Number(s.replace(/^−/, '-')));
  if (!parts.length || parts.some((v) => !Number.isFinite(v))) throw new InputError(box, both('err.list', { field: fieldLabel(name) }), name);
  return parts;
}

function markInvalid(names) {
  for (const input of document.querySelectorAll('input[aria-invalid="true"]')) input.removeAttribute('aria-invalid');
  for (const n of names) document.querySelector(`[name="${n}"]`)?.setAttribute('aria-invalid', 'true');
}

/**
 * The fit request of `exp` from the form, or throws InputError. The choices are the form's
 * options, which the module checks again (an unknown one is its error, shown as any other).
 * @returns {Partial<Request>}
 */
function buildRequest(exp) {
  const sensor = exp === 'mag' ? 'mag' : 'acc';
  const calBox = `err-${sensor}-cal`;
  /** @type {Record<string, number>} */
  const values = {};
  for (const f of lab.calFields(sensor)) values[f.name] = number(f.name, calBox, { positive: f.positive });
  // PX4's names become the request's typed calibration in the core, the one place that maps them.
  const cal = lab.calibration(values);
  const g = sensor === 'mag' ? 1 : number('g', calBox, { positive: true });
  const box = 'err-options';
  const d = defaultRequest();
  return {
    g,
    cal,
    undo: /** @type {Request['undo']} */ (fieldValue('undo') || d.undo),
    model: /** @type {Request['model']} */ (fieldValue('model') || d.model),
    start: /** @type {Request['start']} */ (fieldValue('start') || d.start),
    init: list('init', box),
    p_min: list('p_min', box),
    p_max: list('p_max', box),
    dp: number('dp', box),
    jacobian: /** @type {Request['jacobian']} */ (fieldValue('jacobian') || d.jacobian),
    max_iterations: number('max_iterations', box, { integer: true }),
    tol_gradient: number('tol_gradient', box),
    tol_step: number('tol_step', box),
    points: /** @type {Request['points']} */ (fieldValue('points') || d.points),
    fields: fieldIndex('fields'),
    points_fields: fieldIndex('points_fields'),
  };
}

/** Validates every field of `exp` and shows the problems next to them; returns the request or null. */
export function requestOrShow(exp) {
  const sensor = exp === 'mag' ? 'mag' : 'acc';
  try {
    const req = buildRequest(exp);
    setMsg(`err-${sensor}-cal`, null);
    if (state.msgs['err-options']?.input) setMsg('err-options', null);
    markInvalid(invalidNames(exp === 'mag' ? 'acc' : 'mag'));
    return req;
  } catch (e) {
    if (!(e instanceof InputError)) throw e;
    setMsg(e.box, e.msg);
    if (e.box === 'err-options') state.msgs['err-options'].input = true;
    markInvalid([e.field, ...invalidNames(exp === 'mag' ? 'acc' : 'mag')]);
    return null;
  }
}

/** The fields of the other sensor that are currently invalid (so marking one keeps the other). */
function invalidNames(sensor) {
  try {
    buildRequest(sensor);
    return [];
  } catch (e) {
    return e instanceof InputError && e.box !== 'err-options' ? [e.field] : [];
  }
}
