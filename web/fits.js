// @ts-check
// Running the experiments: debounced fits in the worker, their progress, cancellation, stale
// results, and where an error is shown. The tabs' scripts render what comes back.

import { t } from './i18n.js';
import { $, bilingual, setMsg, fmtCost } from './dom.js';
import { state } from './state.js';
import { fieldValue, requestOrShow, defaultRequest } from './form.js';
import { renderAcc } from './tab-acc.js';
import { renderMag } from './tab-mag.js';
import { renderG, renderAtt } from './tab-g.js';

/** @typedef {import('./state.js').FitResult} FitResult */
/** @typedef {import('./state.js').GResult} GResult */

const DEBOUNCE_MS = 300;

export function setStatus(exp, status) {
  state.status[exp] = status;
  renderStatus(exp);
}

export function renderStatus(exp) {
  const prog = $(`prog-${exp}`);
  const text = $(`prog-${exp}-text`);
  if (!prog) return;
  const s = state.status[exp];
  const cancel = $(`cancel-${exp}`);
  if (cancel) cancel.hidden = !state.running[exp];
  $(`status-${exp}`).classList.toggle('running', state.running[exp]);
  if (!s) {
    prog.hidden = true;
    text.textContent = '';
    return;
  }
  prog.hidden = !state.running[exp] && !s.progress;
  if (s.progress) {
    const max = Math.max(1, Number(fieldValue('max_iterations')) || defaultRequest().max_iterations);
    prog.max = max;
    prog.value = Math.min(max, s.progress.iteration);
    text.textContent = t('res.iter_progress', {
      i: s.progress.iteration,
      cost: fmtCost(s.progress.cost),
      lambda: Number(s.progress.lambda).toExponential(1),
    });
    if (!state.running[exp]) prog.hidden = true;
  } else {
    if (state.running[exp]) prog.removeAttribute('value');
    text.textContent = t(s.key, s.vars);
  }
}

export function setRunning(exp, on) {
  state.running[exp] = on;
  renderStatus(exp);
}

/** Marks the last result of `exp` ('acc', 'g' (with its attitude) or 'mag') as not matching the form. */
export function setStale(exp, on) {
  state.stale[exp] = on && !!state.res[exp];
  const badge = $(`stale-${exp}`);
  if (badge) badge.hidden = !state.stale[exp];
  const card = exp === 'acc' ? $('res-acc') : exp === 'mag' ? $('res-mag') : $('panel-g');
  card?.classList.toggle('is-stale', !!badge && !badge.hidden);
}

/** <html data-busy="1"> while a fit waits for its debounce or the worker is computing. */
export function refreshBusy() {
  const busy = state.timers.waiting.size > 0 || (state.engine && (state.engine.running || state.engine.queue.length));
  document.documentElement.dataset.busy = busy ? '1' : '0';
}

export function scheduleFit(exp, delay = DEBOUNCE_MS) {
  const { fit, waiting } = state.timers;
  clearTimeout(fit[exp]);
  waiting.add(exp);
  refreshBusy();
  fit[exp] = setTimeout(() => {
    waiting.delete(exp);
    refreshBusy();
    if (exp === 'acc') runFit('acc');
    else if (exp === 'mag') runFit('mag');
    else if (exp === 'att') runG();
  }, delay);
}

/** Where a fit error belongs, by what the core says it is about: the file, the CAL fields, the options, or the result. */
function errorBox(exp, e) {
  const base = exp === 'g' ? 'acc' : exp;
  if (e.about === 'file') return exp === 'att' ? 'err-att-file' : `err-${base}-file`;
  if (e.about === 'calibration') return exp === 'att' ? 'err-att-file' : `err-${base}-cal`;
  if (e.about === 'options') return 'err-options';
  if (exp === 'att') return 'err-att-file';
  return `err-${exp}-fit`;
}

function clearFitError(exp) {
  const box = state.fitBox[exp];
  if (box) setMsg(box, null);
  delete state.fitBox[exp];
}

function showFitError(exp, e) {
  clearFitError(exp);
  const box = errorBox(exp, e);
  state.fitBox[exp] = box;
  setMsg(box, bilingual(e));
}

/** @param {'acc' | 'mag'} exp */
async function runFit(exp) {
  const gen = ++state.gen[exp];
  const f = state.files[exp];
  // The fields are checked even without a usable file, so a typo shows at once.
  const request = requestOrShow(exp);
  if (request && (!f || f.bad || !f.info)) return;
  if (!request) {
    state.engine.cancel(exp, { gentle: true });
    setRunning(exp, false);
    setStatus(exp, null);
    setStale(exp, true);
    if (exp === 'acc') {
      setStale('g', true);
    }
    return;
  }
  state.engine.cancel(exp, { gentle: true });
  setRunning(exp, true);
  setStatus(exp, { key: 'res.running' });
  const t0 = performance.now();
  try {
    // A sample's truth goes with the request, so the core compares the fit with it; the
    // reply is kept with the log's name (state.js, FitResult).
    const out = /** @type {FitResult} */ (
      await state.engine.call(exp === 'mag' ? 'fitMag' : 'fitAcc', { slot: exp, request: { ...request, truth: f.truth } }, {
        tag: exp,
        onProgress: (p) => {
          if (gen === state.gen[exp]) setStatus(exp, { progress: p });
        },
      })
    );
    if (gen !== state.gen[exp]) return;
    out.fileName = f.name;
    state.res[exp] = out;
    clearFitError(exp);
    setStale(exp, false);
    setRunning(exp, false);
    setStatus(exp, { key: 'res.done', vars: { ms: Math.round(performance.now() - t0) } });
    if (exp === 'acc') renderAcc();
    else renderMag();
  } catch (e) {
    if (gen !== state.gen[exp]) return;
    setRunning(exp, false);
    if (e.code === 'cancelled') {
      setStatus(exp, { key: 'res.cancelled' });
    } else {
      setStatus(exp, null);
      showFitError(exp, e);
    }
    setStale(exp, true);
    if (exp === 'acc') {
      setStale('g', true);
    }
    return;
  }
  if (exp === 'acc') runG(request);
}

/**
 * The analysis experiment: the acc log's points fitted with g = 9.8 and g = 1, both applied
 * to the attitude recording (tab 2's file, or the acc log itself when there is none).
 */
async function runG(request = state.lastAccRequest) {
  if (!request) return;
  state.lastAccRequest = request;
  const gen = ++state.gen.g;
  const att = state.files.att;
  if (att && !att.bad && !att.info) return; // still being read: its inspect schedules this again
  const attSlot = att && !att.bad ? 'att' : 'acc';
  state.engine.cancel('g', { gentle: true });
  setRunning('g', true);
  setStatus('g', { key: 'res.running' });
  try {
    const out = /** @type {GResult} */ (await state.engine.call('compareG', { slot: 'acc', attSlot, request }, { tag: 'g' }));
    if (gen !== state.gen.g) return;
    out.attSource = attSlot;
    state.res.g = out;
    clearFitError('g');
    clearFitError('att');
    setStale('g', false);
    setRunning('g', false);
    setStatus('g', null);
    renderG();
    renderAtt();
  } catch (e) {
    if (gen !== state.gen.g) return;
    setRunning('g', false);
    setStatus('g', e.code === 'cancelled' ? { key: 'res.cancelled' } : null);
    if (e.code !== 'cancelled') showFitError(attSlot === 'att' && e.about === 'file' ? 'att' : 'g', e);
    setStale('g', true);
  }
}
