// @ts-check
// The page: boots the module and the worker, wires the tabs, language, type size and the
// form's events, and restores the last visit. Each tab has its script (tab-*.js); files.js
// loads logs, fits.js runs the experiments in the worker (worker.js), dom.js and state.js are
// shared.

import init, * as lab from './pkg/imucal_wasm.js';
import { t, both, translate, setLang, lang, initialLang } from './i18n.js';
import * as figures from './figures.js';
import { Engine } from './engine.js';
import * as store from './store.js';
import { takeOver, laterVisit } from './offline.js';
import { $, banner, renderMsg, setLarge, savePng } from './dom.js';
import { state, saveSoon, applySettings } from './state.js';
import { OPTION_FIELDS } from './form.js';
import { renderFile, renderCalFrom, handleFile, handleParams, loadSample, deliverCapture, restoreFiles, setCalFrom } from './files.js';
import { scheduleFit, renderStatus, refreshBusy } from './fits.js';
import { exportResult } from './results.js';
import { renderAcc } from './tab-acc.js';
import { renderMag } from './tab-mag.js';
import { renderG, renderAtt } from './tab-g.js';

/** @typedef {import('./exports.js').ExportFormat} ExportFormat */

const TABS = ['acc', 'g', 'mag', 'live'];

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
  if (name === 'live' && state.engine) openCapture();
  figures.redrawAll($(`panel-${name}`));
  saveSoon();
}

function switchLang(l) {
  setLang(l);
  const url = new URL(location.href);
  if (url.searchParams.has('lang')) {
    url.searchParams.set('lang', l);
    history.replaceState(null, '', url);
  }
  renderAll();
  saveSoon();
}

function renderLangButton() {
  const b = $('lang-toggle');
  const other = lang() === 'zh' ? 'en' : 'zh';
  b.textContent = other === 'zh' ? '中文' : 'English';
  b.lang = other === 'zh' ? 'zh-CN' : 'en';
  b.dataset.to = other;
}

function renderAll() {
  translate();
  renderLangButton();
  document.title = `imucal · ${t('app.title')}`;
  for (const id of Object.keys(state.msgs)) if (id === 'banner') banner(state.msgs.banner?.msg);
  else renderMsg(id);
  for (const slot of /** @type {const} */ (['acc', 'att', 'mag'])) renderFile(slot);
  renderCalFrom('acc');
  renderCalFrom('mag');
  renderAcc();
  renderMag();
  renderG();
  renderAtt();
  for (const exp of ['acc', 'g', 'mag']) renderStatus(exp);
  if (capture) capture.render();
  figures.redrawAll();
}

function wire() {
  const tablist = /** @type {HTMLElement} */ (document.querySelector('[role=tablist]'));
  tablist.addEventListener('click', (e) => {
    const target = /** @type {Element} */ (e.target);
    const b = /** @type {HTMLElement | null} */ (target.closest('[role=tab]'));
    if (b) selectTab(b.dataset.tab);
  });
  tablist.addEventListener('keydown', (e) => {
    const i = TABS.indexOf(state.tab);
    let j = null;
    if (e.key === 'ArrowRight') j = (i + 1) % TABS.length;
    else if (e.key === 'ArrowLeft') j = (i + TABS.length - 1) % TABS.length;
    else if (e.key === 'Home') j = 0;
    else if (e.key === 'End') j = TABS.length - 1;
    if (j == null) return;
    e.preventDefault();
    selectTab(TABS[j], true);
  });

  $('lang-toggle').addEventListener('click', () => switchLang(lang() === 'zh' ? 'en' : 'zh'));
  $('large-toggle').addEventListener('click', () => {
    setLarge(!state.large);
    saveSoon();
    requestAnimationFrame(() => figures.redrawAll());
  });

  for (const slot of ['acc', 'att', 'mag']) {
    $(`file-${slot}`).addEventListener('change', (e) => {
      const file = e.target.files[0];
      e.target.value = '';
      handleFile(slot, file);
    });
  }
  for (const exp of ['acc', 'mag']) {
    $(`params-${exp}`).addEventListener('change', (e) => {
      const file = e.target.files[0];
      e.target.value = '';
      if (file) handleParams(exp, file);
    });
    $(`sample-${exp}`).addEventListener('click', () => loadSample(exp));
    $(`cancel-${exp}`).addEventListener('click', () => {
      state.engine.cancel(exp);
      state.engine.cancel(`inspect-${exp}`);
    });
  }
  for (const zone of /** @type {NodeListOf<HTMLElement>} */ (document.querySelectorAll('.drop'))) {
    zone.addEventListener('dragenter', (e) => {
      e.preventDefault();
      zone.classList.add('over');
    });
    zone.addEventListener('dragover', (e) => {
      e.preventDefault();
      if (e.dataTransfer) e.dataTransfer.dropEffect = 'copy';
    });
    zone.addEventListener('dragleave', () => zone.classList.remove('over'));
    zone.addEventListener('drop', (e) => {
      e.preventDefault();
      zone.classList.remove('over');
      const file = e.dataTransfer?.files?.[0];
      if (!file) return;
      if (zone.dataset.params) handleParams(zone.dataset.params, file);
      else handleFile(zone.dataset.slot, file);
    });
  }
  // A file dropped anywhere else must not navigate away from the page.
  window.addEventListener('dragover', (e) => e.preventDefault());
  window.addEventListener('drop', (e) => e.preventDefault());

  const main = $('main');
  main.addEventListener('input', (e) => {
    const input = e.target;
    if (!input.name || input.type === 'file' || input.closest('#panel-live')) return;
    saveSoon();
    const sensor = /^CAL_ACC0_/.test(input.name) ? 'acc' : /^CAL_MAG0_/.test(input.name) ? 'mag' : null;
    if (sensor) setCalFrom(sensor, { source: 'typed', log: state.files[sensor]?.name });
    if (input.dataset.exp === 'acc') scheduleFit('acc');
    else if (input.dataset.exp === 'mag') scheduleFit('mag');
    else if (OPTION_FIELDS.includes(input.name) || input.name === 'undo') {
      scheduleFit('acc');
      scheduleFit('mag');
    }
  });
  main.addEventListener('change', (e) => {
    const input = e.target;
    if (input.closest('#panel-live')) {
      saveSoon();
      return;
    }
    if (input.tagName === 'SELECT' || input.type === 'radio') {
      saveSoon();
      scheduleFit('acc');
      scheduleFit('mag');
    }
  });
  for (const b of /** @type {NodeListOf<HTMLButtonElement>} */ (document.querySelectorAll('[data-export]'))) {
    // Each button names an experiment and a format (index.html).
    b.addEventListener('click', () => exportResult(/** @type {'acc' | 'mag'} */ (b.dataset.exp), /** @type {ExportFormat} */ (b.dataset.export)));
  }
  for (const b of /** @type {NodeListOf<HTMLButtonElement>} */ (document.querySelectorAll('button.png'))) {
    b.addEventListener('click', () => savePng($(b.dataset.canvas), `imucal-${b.dataset.canvas.replace(/^plot-/, '')}.png`));
  }

  let resizeFrame = 0;
  const ro = new ResizeObserver(() => {
    cancelAnimationFrame(resizeFrame);
    resizeFrame = requestAnimationFrame(() => figures.redrawAll($(`panel-${state.tab}`)));
  });
  for (const c of document.querySelectorAll('canvas')) ro.observe(c);
}

let capture = null; // the capture tab (web/tab-live.js), once it has loaded
let captureLoading = null;

/** Loads the capture tab's script and module on its first opening: the first visit does not fetch them. */
function openCapture() {
  captureLoading ??= Promise.all([import('./tab-live.js'), import('./pkg/imucal_live_wasm.js')])
    .then(async ([tab, live]) => {
      await live.default();
      await tab.init({ lab: live, deliver: deliverCapture });
      capture = tab;
      $('live-unavailable').hidden = true;
      $('panel-live').dataset.ready = '1';
    })
    .catch((e) => {
      captureLoading = null;
      const offline = e instanceof TypeError && !navigator.onLine;
      $('live-unavailable').hidden = false;
      $('live-unavailable').textContent = t(offline ? 'err.live_offline' : 'err.live_module', { detail: e.message });
    });
  return captureLoading;
}

async function main() {
  // On a first visit the service worker installs while the page starts (web/offline.js):
  // the module is fetched by its install alone, and this page and the worker get it from
  // its cache.
  const offline = takeOver();
  const saved = store.loadSettings();
  setLang(initialLang(saved?.lang));
  applySettings(saved);
  wire();
  selectTab(saved?.tab ?? 'acc');
  renderAll();

  await offline;
  try {
    await init();
  } catch (e) {
    banner(both('err.wasm', { detail: e.message }));
    return;
  }
  state.engine = new Engine(new URL('./worker.js', import.meta.url));
  state.engine.onFatal = (e) => banner(both('err.wasm', { detail: e.message }));
  state.engine.onCrash = (e) => banner(both('err.worker', { detail: e.message }));
  state.engine.onActivity = () => setTimeout(refreshBusy, 0);
  if (state.tab === 'live') openCapture();
  // A course exercise (?exercise=): its panel and module are loaded only then.
  if (new URLSearchParams(location.search).has('exercise')) {
    import('./exercise.js').then((m) => m.start()).catch((e) => banner(both('err.unknown', { detail: e.message })));
  }

  const restored = await restoreFiles();
  if (!restored) {
    await loadSample('acc');
    await loadSample('mag');
  }
  // On a later visit: a check for a new build, and the files the first visit left out.
  laterVisit();
  document.documentElement.dataset.ready = '1';
}

window.addEventListener('unhandledrejection', (e) => {
  banner(both('err.unknown', { detail: e.reason?.message ?? String(e.reason) }));
});

main();
