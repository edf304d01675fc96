// @ts-check
// The composition root, which nothing imports: boots the module and the worker, wires every
// event of the page to its action, and restores the last visit. The page's state is one
// store (state.js); actions (files.js, fits.js, form.js, settings.js, tabs.js) change it and
// views (tab-*.js, results.js, dom.js) show it. Each button names its action: an id wired
// here, or data-action="…" (with data-exp, data-slot, …) in ACTIONS below.

import init from './pkg/imucal_wasm.js';
import { t, both, translate, setLang, lang, initialLang } from './i18n.js';
import * as figures from './figures.js';
import { Engine } from './engine.js';
import * as persist from './persist.js';
import { takeOver, laterVisit } from './offline.js';
import { $, banner, renderMsg, setLarge, savePng } from './dom.js';
import { state } from './state.js';
import { saveSoon, applySettings } from './settings.js';
import { selectTab, tabForKey, onOpen } from './tabs.js';
import { OPTION_FIELDS, fillDefaults } from './form.js';
import { renderFile, renderCalFrom, handleFile, handleParams, loadSample, deliverCapture, restoreFiles, setCalFrom } from './files.js';
import { scheduleFit, renderStatus, refreshBusy } from './fits.js';
import { exportResult } from './results.js';
import { renderAcc } from './tab-acc.js';
import { renderMag } from './tab-mag.js';
import { renderG, renderAtt } from './tab-g.js';

/** @typedef {import('./exports.js').ExportFormat} ExportFormat */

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
  state.liveTab?.render();
  state.gyro?.render();
  state.flight?.render();
  figures.redrawAll();
}

/**
 * What each button with data-action="…" does: one delegated click handler on the page
 * calls these with the button (its data-exp, data-slot, data-export, data-canvas).
 * @type {Record<string, (b: HTMLElement) => void>}
 */
const ACTIONS = {
  tab: (b) => selectTab(b.dataset.tab),
  lang: () => switchLang(lang() === 'zh' ? 'en' : 'zh'),
  large: () => {
    setLarge(!state.large);
    saveSoon();
    requestAnimationFrame(() => figures.redrawAll());
  },
  sample: (b) => loadSample(b.dataset.exp),
  cancel: (b) => {
    state.engine.cancel(b.dataset.exp);
    state.engine.cancel(`inspect-${b.dataset.exp}`);
  },
  // Each export button names an experiment and a format (index.html).
  export: (b) => exportResult(/** @type {'acc' | 'mag'} */ (b.dataset.exp), /** @type {ExportFormat} */ (b.dataset.export)),
  png: (b) => savePng($(b.dataset.canvas), `imucal-${b.dataset.canvas.replace(/^plot-/, '')}.png`),
};

/**
 * What each file input with data-action="…" does with the file chosen.
 * @type {Record<string, (input: HTMLInputElement, file: File) => void>}
 */
const FILE_ACTIONS = {
  'load-file': (input, file) => handleFile(input.dataset.slot, file),
  'load-params': (input, file) => handleParams(input.dataset.exp, file),
};

function wire() {
  document.addEventListener('click', (e) => {
    const b = /** @type {HTMLElement | null} */ (/** @type {Element} */ (e.target).closest('[data-action]'));
    const act = b && ACTIONS[b.dataset.action];
    if (act) act(b);
  });
  document.addEventListener('change', (e) => {
    const input = /** @type {HTMLInputElement} */ (e.target);
    const act = FILE_ACTIONS[input.dataset?.action];
    if (!act) return;
    const file = input.files[0];
    input.value = '';
    if (file) act(input, file);
  });
  const tablist = /** @type {HTMLElement} */ (document.querySelector('[role=tablist]'));
  tablist.addEventListener('keydown', (e) => {
    const next = tabForKey(e.key);
    if (next == null) return;
    e.preventDefault();
    selectTab(next, true);
  });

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
  let resizeFrame = 0;
  const ro = new ResizeObserver(() => {
    cancelAnimationFrame(resizeFrame);
    resizeFrame = requestAnimationFrame(() => figures.redrawAll($(`panel-${state.tab}`)));
  });
  for (const c of document.querySelectorAll('canvas')) ro.observe(c);
}

/** Loads the capture tab's script and module on its first opening: the first visit does not fetch them. */
function openCapture() {
  state.liveLoading ??= Promise.all([import('./tab-live.js'), import('./pkg/imucal_live_wasm.js')])
    .then(async ([tab, live]) => {
      await live.default();
      await tab.init({ lab: live, deliver: deliverLive });
      state.liveTab = tab;
      $('live-unavailable').hidden = true;
      $('panel-live').dataset.ready = '1';
    })
    .catch((e) => {
      state.liveLoading = null;
      const offline = e instanceof TypeError && !navigator.onLine;
      $('live-unavailable').hidden = false;
      $('live-unavailable').textContent = t(offline ? 'err.live_offline' : 'err.live_module', { detail: e.message });
    });
  return state.liveLoading;
}

/**
 * A tab's script, loaded and built on its first opening; the tab once it has (null: it
 * failed, and the next opening tries again).
 * @template {{init: () => Promise<void>}} T
 * @param {() => Promise<T>} load
 */
function tabLoader(load) {
  /** @type {Promise<T | null> | null} */
  let loading = null;
  return () => {
    loading ??= load()
      .then(async (tab) => {
        await tab.init();
        return tab;
      })
      .catch((e) => {
        loading = null;
        banner(both('err.unknown', { detail: e.message }));
        return null;
      });
    return loading;
  };
}

/** Tabs 5 and 6. */
const openGyro = tabLoader(() => import('./tab-gyro.js'));
const openFlight = tabLoader(() => import('./tab-flight.js'));

/**
 * A finished live capture to its tab: tab 5 takes a gyroscope capture's table.
 * @type {import('./types.js').Deliver}
 */
function deliverLive(sensor, name, buf, opts) {
  if (sensor !== 'gyro') return deliverCapture(sensor, name, buf, opts);
  selectTab('gyro');
  openGyro().then((tab) => tab?.receive(name, buf));
}

async function main() {
  // On a first visit the service worker installs while the page starts (web/offline.js):
  // the module is fetched by its install alone, and this page and the worker get it from
  // its cache.
  const offline = takeOver();
  const saved = persist.loadSettings();
  setLang(initialLang(saved?.lang));
  applySettings(saved);
  onOpen('live', openCapture);
  onOpen('gyro', openGyro);
  onOpen('flight', openFlight);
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
  // The fit options nobody set start at the core's defaults.
  fillDefaults();
  state.engine = new Engine(new URL('./worker.js', import.meta.url));
  state.engine.onFatal = (e) => banner(both('err.wasm', { detail: e.message }));
  state.engine.onCrash = (e) => banner(both('err.worker', { detail: e.message }));
  state.engine.onActivity = () => setTimeout(refreshBusy, 0);
  if (state.tab === 'live') openCapture();
  if (state.tab === 'gyro') openGyro();
  if (state.tab === 'flight') openFlight();
  // A course exercise (?exercise=): its panel and module are loaded only then.
  if (new URLSearchParams(location.search).has('exercise')) {
    import('./exercise.js').then((m) => m.start()).catch((e) => banner(both('err.unknown', { detail: e.message })));
  }
  // The teacher's view of an exercise's class (?teach=): likewise.
  if (new URLSearchParams(location.search).has('teach')) {
    import('./teach.js').then((m) => m.start()).catch((e) => banner(both('err.unknown', { detail: e.message })));
  }
  // The exercise form (?write): likewise.
  if (new URLSearchParams(location.search).has('write')) {
    import('./exercise-form.js').then((m) => m.start()).catch((e) => banner(both('err.unknown', { detail: e.message })));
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
