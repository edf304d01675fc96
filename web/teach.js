// @ts-check
// The teacher's view: `index.html?teach=EXERCISE` (a built-in id, or the address of an
// exercise file beside the page). The teacher drops the class's answers (the answers file,
// student,K_x,…, or the result JSONs students downloaded); the exercise module grades them
// in a worker (worker-teach.js, the core's ClassReport, what `calib exercise grade --json`
// prints) and this file lays out what it decided: the summary, the score histogram and the
// per-quantity mistakes (drawn by the module's plotters code on canvases, as `--report`
// draws its SVG), the copies, a sortable and filterable table in pages, and the gradebooks (Moodle,
// Canvas) and the full JSON as downloads. Nothing leaves the browser. main.js imports this
// file only when the address has ?teach=.

import init, { exercise as readExercise, drawClass } from './pkg-exercise/imucal_exercise_wasm.js';
import { dict, t, pick, both, lang } from './i18n.js';
import { EXERCISE_DICT } from './i18n-exercise.js';
import { TEACH_DICT } from './i18n-teach.js';
import { $, el, bilingual, download } from './dom.js';
import { state } from './state.js';
import { fetchSpec, specUrl } from './exercise-spec.js';

/** @typedef {import('./pkg-exercise/imucal_exercise_wasm.js').ClassReport} ClassReport */
/** @typedef {import('./pkg-exercise/imucal_exercise_wasm.js').StudentReport} StudentReport */
/** @typedef {import('./pkg-exercise/imucal_exercise_wasm.js').Verdict} Verdict */

Object.assign(dict, EXERCISE_DICT, TEACH_DICT);

const tv = state.teach;
/** @type {Worker | null} */
let worker = null;
/** Resolves at the worker's first message ('ready' or 'fatal'). */
let workerReady = Promise.resolve();

function panel() {
  let p = $('teach');
  if (!p) {
    p = el('section', { id: 'teach', class: 'card exercise teach', 'aria-labelledby': 'teach-title' });
    document.head.append(el('link', { rel: 'stylesheet', href: new URL('./exercise.css', import.meta.url).href }));
    document.querySelector('nav.tabs').before(p);
  }
  return p;
}

/** @param {any} msg @param {string} [kind] */
function message(msg, kind = 'error') {
  tv.msg = msg ? { msg: bilingual(msg), kind, code: msg.code ?? null } : null;
  render();
}

/** The worker, started once; its messages change the store and lay the view out again. */
function grader() {
  if (worker) return worker;
  worker = new Worker(new URL('./worker-teach.js', import.meta.url), { type: 'module' });
  workerReady = new Promise((resolve) => worker?.addEventListener('message', () => resolve(), { once: true }));
  worker.onmessage = ({ data }) => {
    if (data.type === 'progress') {
      tv.progress = { done: data.done, total: data.total };
      renderProgress();
    } else if (data.type === 'students') {
      // The report's students arrive in parts, each a short task to receive.
      tv.incoming.push(...data.students);
    } else if (data.type === 'result') {
      const report = { ...data.report, students: tv.incoming };
      Object.assign(tv, { report, incoming: [], moodle: data.moodle, canvas: data.canvas, ms: data.ms, progress: null, msg: null, page: 0 });
      render();
    } else if (data.type === 'error' || data.type === 'fatal') {
      Object.assign(tv, { report: null, progress: null });
      message(data.error);
    }
  };
  return worker;
}

/**
 * Reads the dropped files: one answers file (CSV), or result files (JSON), and sends them
 * to the worker.
 * @param {File[]} files
 */
async function gradeFiles(files) {
  if (!files.length) return;
  const json = files.filter((f) => /\.json$/i.test(f.name));
  const msg = { op: 'grade', spec: tv.spec, course: tv.course ? tv.course.slice().buffer : null };
  if (json.length) {
    const results = [];
    for (const f of json) {
      const text = await f.text();
      try {
        results.push({ name: f.name, value: JSON.parse(text) });
      } catch (e) {
        message(both('teach.bad_json', { file: f.name, detail: e.message }));
        return;
      }
    }
    Object.assign(msg, { results });
  } else {
    Object.assign(msg, { csv: await files[0].text() });
  }
  Object.assign(tv, { report: null, incoming: [], msg: null, progress: { done: 0, total: 0 } });
  render();
  grader().postMessage(msg);
}

/** What a verdict's cell shows: ✓, the named mistake, ✗, or – for no answer. @param {Verdict} v */
const mark = (v) => (v.correct ? '✓' : v.mistake ?? v.cause ?? (v.value == null ? '–' : '✗'));

/** The value a column sorts by. @param {StudentReport} s @param {string} key */
function sortValue(s, key) {
  if (key === 'row' || key === 'score') return s[key];
  if (key === 'student') return s.student;
  if (key === 'copy') return s.copy ? s.copy.matches : -1;
  const v = s.answers.find((a) => a.quantity === key);
  return v ? `${v.correct ? 0 : v.cause ? 1 : v.value == null ? 3 : 2}${v.cause ?? ''}` : '';
}

/** The students the filter keeps, in the table's order. @param {ClassReport} r */
function shown(r) {
  const f = tv.filter.trim().toLowerCase();
  const kept = r.students.filter(
    (s) => (!tv.copiesOnly || s.copy) && (!f || s.student.toLowerCase().includes(f) || s.answers.some((a) => a.cause === f || a.mistake === f)),
  );
  const { key, dir } = tv.sort;
  return kept.sort((a, b) => {
    const x = sortValue(a, key);
    const y = sortValue(b, key);
    return (x < y ? -1 : x > y ? 1 : a.row - b.row) * dir;
  });
}

/** Students a page of the table shows: the browser lays a table out again whole after each
 * change, so a page is kept small enough for a frame. */
const PAGE_ROWS = 100;

/** One student's row. @param {StudentReport} s */
function studentRow(s) {
  const cells = s.answers.map((v) =>
    el('td', { class: v.correct ? 'right' : 'wrong', 'data-quantity': v.quantity, 'data-cause': v.cause ?? null, 'data-mistake': v.mistake ?? null, title: pick(v.note), text: mark(v) }),
  );
  const copy = s.copy ? t('teach.copy_cell', { matches: s.copy.matches, of: s.copy.of }) : '';
  return el('tr', { 'data-student': s.student, class: s.copy ? 'copy' : null }, el('td', { text: String(s.row) }), el('th', { scope: 'row', text: s.student }), el('td', { class: 'score', text: String(s.score) }), ...cells, el('td', { class: 'copy-of', text: copy }));
}

/**
 * The table of the students on page `tv.page` of those the filter keeps.
 * @param {ClassReport} r @param {StudentReport[]} rows
 */
function table(r, rows) {
  const columns = [
    ['row', t('teach.row')],
    ['student', t('teach.student')],
    ['score', t('teach.score')],
    ...r.quantities.map((q) => [q, q]),
    ['copy', t('teach.copy_col')],
  ];
  const head = el(
    'tr',
    {},
    ...columns.map(([key, label]) => {
      const sorted = tv.sort.key === key;
      const b = el('button', { type: 'button', class: 'sort', 'data-sort': key, title: t('teach.sort', { column: label }), text: label + (sorted ? (tv.sort.dir > 0 ? ' ▲' : ' ▼') : '') });
      return el('th', { scope: 'col', 'aria-sort': sorted ? (tv.sort.dir > 0 ? 'ascending' : 'descending') : null }, b);
    }),
  );
  const body = el('tbody', {}, ...rows.slice(tv.page * PAGE_ROWS, (tv.page + 1) * PAGE_ROWS).map(studentRow));
  const tbl = el('table', { id: 'teach-table', class: 'teach-table' }, el('thead', {}, head), body);
  tbl.addEventListener('click', (e) => {
    const b = /** @type {HTMLElement} */ (e.target).closest('button.sort');
    if (!(b instanceof HTMLElement)) return;
    const key = b.dataset.sort;
    tv.sort = { key, dir: tv.sort.key === key ? -tv.sort.dir : 1 };
    tv.page = 0;
    renderTable();
  });
  return tbl;
}

/** The pages' buttons: the previous and the next page, and which students are shown.
 * @param {number} count the students the filter keeps */
function pager(count) {
  const pages = Math.max(1, Math.ceil(count / PAGE_ROWS));
  const go = (/** @type {number} */ to) => () => {
    tv.page = to;
    renderTable();
  };
  const prev = el('button', { type: 'button', id: 'teach-prev', text: t('teach.prev') });
  const next = el('button', { type: 'button', id: 'teach-next', text: t('teach.next') });
  Object.assign(prev, { disabled: tv.page === 0, onclick: go(tv.page - 1) });
  Object.assign(next, { disabled: tv.page >= pages - 1, onclick: go(tv.page + 1) });
  const from = count ? tv.page * PAGE_ROWS + 1 : 0;
  const to = Math.min(count, (tv.page + 1) * PAGE_ROWS);
  return el('p', { class: 'teach-pages', id: 'teach-pages' }, prev, ' ', el('span', { id: 'teach-page', text: t('teach.page', { from, to, count, page: tv.page + 1, pages }) }), ' ', next);
}

/** @param {ClassReport} r */
function quantities(r) {
  const head = el('tr', {}, ...['teach.quantity', 'teach.right', 'teach.wrong', 'teach.unanswered', 'teach.mistakes'].map((k) => el('th', { scope: 'col', text: t(k) })));
  const rows = r.per_quantity.map((q) =>
    el(
      'tr',
      { 'data-quantity': q.quantity },
      el('th', { scope: 'row', text: q.quantity }),
      el('td', { 'data-n': 'right', text: String(q.right) }),
      el('td', { 'data-n': 'wrong', text: String(q.wrong) }),
      el('td', { 'data-n': 'unanswered', text: String(q.unanswered) }),
      el('td', { 'data-n': 'mistakes', text: q.mistakes.map((m) => `${m.mistake ?? m.cause} × ${m.count}`).join(', ') }),
    ),
  );
  return el('table', { id: 'teach-quantities', class: 'teach-table' }, el('thead', {}, head), el('tbody', {}, ...rows));
}

/** @param {ClassReport} r */
function copies(r) {
  const flagged = r.students.filter((s) => s.copy);
  const items = flagged.map((s) => el('li', { 'data-student': s.student, text: t('teach.copy', { student: s.student, row: s.row, ...s.copy }) }));
  if (!items.length) items.push(el('li', { text: t('teach.no_copies') }));
  return el('div', {}, el('h3', { text: t('teach.copies_h') }), el('p', { class: 'note', text: t('teach.copy_rule') }), el('ul', { id: 'teach-copies' }, ...items));
}

function downloads() {
  const id = tv.report.exercise;
  /** @type {[string, string, () => string, string, string][]} */
  const files = [
    ['teach-moodle', 'teach.moodle', () => tv.moodle, 'text/csv', `${id}-moodle.csv`],
    ['teach-canvas', 'teach.canvas', () => tv.canvas, 'text/csv', `${id}-canvas.csv`],
    ['teach-json', 'teach.json', () => JSON.stringify(tv.report, null, 2), 'application/json', `${id}-report.json`],
  ];
  const buttons = files.map(([bid, key, body, type, name]) => {
    const b = el('button', { type: 'button', class: 'btn small', id: bid, text: t(key) });
    b.addEventListener('click', () => download(new Blob([body()], { type }), name));
    return b;
  });
  return el('div', {}, el('h3', { text: t('teach.downloads_h') }), el('div', { class: 'actions' }, ...buttons));
}

/** Draws the two figures with the module (the canvases are laid out first). */
function drawFigures() {
  for (const figure of ['scores', 'mistakes']) {
    const canvas = /** @type {HTMLCanvasElement | null} */ ($(`teach-${figure}`));
    if (!canvas) continue;
    try {
      // Only what the figures show: the module need not read every student's verdicts.
      const { histogram, per_quantity } = tv.report;
      drawClass(canvas, figure, /** @type {ClassReport} */ ({ histogram, per_quantity }), lang(), devicePixelRatio || 1);
      canvas.dataset.drawn = '1';
      canvas.dataset.draws = String(Number(canvas.dataset.draws || 0) + 1);
    } catch (e) {
      message(e);
    }
  }
}

function renderProgress() {
  const p = $('teach-progress');
  if (p) p.textContent = tv.progress ? t('teach.progress', tv.progress) : '';
}

function dropZone() {
  const input = el('input', { type: 'file', id: 'teach-file', multiple: true, accept: '.csv,.txt,.json' });
  input.addEventListener('change', () => gradeFiles([...input.files]));
  const zone = el('div', { class: 'ex-data teach-drop' }, el('p', {}, el('label', { for: 'teach-file', text: `${t('teach.drop')} ` }), input));
  zone.addEventListener('dragover', (e) => e.preventDefault());
  zone.addEventListener('drop', (e) => {
    e.preventDefault();
    gradeFiles([...(e.dataTransfer?.files ?? [])]);
  });
  const s = tv.exercise;
  if (s?.data.source === 'course') {
    const course = el('input', { type: 'file', id: 'teach-course', accept: '.bin,.mat,.csv,.txt' });
    course.addEventListener('change', async () => {
      const f = course.files[0];
      if (f) tv.course = new Uint8Array(await f.arrayBuffer());
    });
    zone.prepend(el('p', {}, el('label', { for: 'teach-course', text: `${t('teach.course_file', { file: s.data.file })} ` }), course));
  }
  return zone;
}

function render() {
  const p = panel();
  p.replaceChildren();
  const s = tv.exercise;
  p.append(el('h2', { id: 'teach-title', text: s ? t('teach.h', { title: pick(s.title) }) : t('ex.h') }));
  if (tv.msg) p.append(el('div', { class: `msg ${tv.msg.kind}`, id: 'teach-msg', role: tv.msg.kind === 'error' ? 'alert' : 'status', 'data-code': tv.msg.code ?? null, text: pick(tv.msg.msg) }));
  if (!s) return;
  p.append(dropZone(), el('p', { id: 'teach-progress', role: 'status' }));
  renderProgress();
  const r = tv.report;
  p.dataset.graded = '';
  if (!r) return;
  p.append(
    el('p', { class: 'note', id: 'teach-time', text: t('teach.graded', { n: r.students.length, ms: Math.round(tv.ms) }) }),
    el('p', { id: 'teach-summary', text: t('teach.summary', { n: r.students.length, mean: r.mean.toFixed(2), total: r.total, copies: r.copies.length }) }),
    el('div', { class: 'teach-figures' }, el('figure', {}, el('figcaption', { text: t('teach.scores_h') }), el('canvas', { id: 'teach-scores', width: 560, height: 300 })), el('figure', {}, el('figcaption', { text: t('teach.quantities_h') }), el('canvas', { id: 'teach-mistakes', width: 560, height: 300 }))),
    quantities(r),
    copies(r),
  );
  const filter = el('input', { type: 'search', id: 'teach-filter', value: tv.filter, placeholder: t('teach.filter_hint'), autocomplete: 'off' });
  filter.addEventListener('input', () => {
    Object.assign(tv, { filter: filter.value, page: 0 });
    renderTable();
  });
  const only = el('input', { type: 'checkbox', id: 'teach-copies-only', checked: tv.copiesOnly });
  only.addEventListener('change', () => {
    Object.assign(tv, { copiesOnly: only.checked, page: 0 });
    renderTable();
  });
  p.append(
    el('h3', { text: t('teach.students_h') }),
    el('p', { class: 'teach-filter' }, el('label', { for: 'teach-filter', text: `${t('teach.filter')} ` }), filter, ' ', only, el('label', { for: 'teach-copies-only', text: ` ${t('teach.copies_only')}` }), ' ', el('span', { id: 'teach-shown' })),
    el('div', { id: 'teach-pages-box' }),
    el('div', { id: 'teach-table-box', class: 'teach-scroll' }),
    downloads(),
  );
  // The figures and the table in the next task: the canvases are laid out first.
  setTimeout(() => {
    drawFigures();
    renderTable();
  }, 0);
}

/** The table and its pages alone (a filter or a sort keeps the input's focus); the view's
 * `data-graded` says how many students were graded once the table is laid out. */
function renderTable() {
  const r = tv.report;
  const box = $('teach-table-box');
  if (!r || !box) return;
  const rows = shown(r);
  tv.page = Math.min(tv.page, Math.max(0, Math.ceil(rows.length / PAGE_ROWS) - 1));
  box.replaceChildren(table(r, rows));
  $('teach-pages-box').replaceChildren(pager(rows.length));
  $('teach-shown').textContent = t('teach.shown', { shown: rows.length, n: r.students.length });
  $('teach').dataset.graded = String(r.students.length);
}

/** Opens the view of the address's exercise (main.js calls this with ?teach=). */
export async function start() {
  message(both('teach.loading'), 'info');
  new MutationObserver(render).observe(document.documentElement, { attributes: true, attributeFilter: ['lang'] });
  try {
    const [spec] = await Promise.all([fetchSpec(specUrl(new URLSearchParams(location.search).get('teach'))), init()]);
    tv.spec = spec;
    // Read here once: a bad exercise file is named before any answers are dropped.
    tv.exercise = readExercise(spec, '', null).exercise;
    tv.msg = null;
    // Ready once the worker's module is loaded: a class dropped then is graded at once.
    grader();
    await workerReady;
  } catch (e) {
    message(e);
  }
  render();
  document.documentElement.dataset.teach = 'ready';
  navigator.serviceWorker?.ready.then((r) => r.active?.postMessage('cache-later')).catch(() => {});
}
