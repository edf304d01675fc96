// @ts-check
// The exercise form: `index.html?write` opens, above the tabs, a form for the exercise file
// a course site hosts (docs/exercises.md, "Writing an exercise on the page"): the id, the
// title and statement in both languages, the experiment (the quantities offered are its
// own), the data source (the simulator, a course file with its CAL values, or the student's
// own recording), the undo convention, the quantities with their tolerances (and the record of pitch and roll),
// hints, the exercise's own mistakes and the course site's origin. `?write=acc-basic` or
// `?write=URL` starts from an existing exercise (then the address becomes `?write`, so a
// reload keeps the edits). main.js imports this file only when the address has ?write.
//
// Every change is saved (exercise-draft.js, localStorage) and read and checked by the
// exercise module (`exerciseText`, the reader of `calib exercise check`): its problem is
// shown in English and Chinese beside the field its path names (`quantities[0].tolerance`,
// the input marked aria-invalid), or the file's canonical text is shown, and downloaded as
// `<id>.json` byte for byte. The preview lays out the student's panel (exercise.js) for the
// student id given, with that student's own data, from the very text downloaded.

import init, { exerciseText, experiments } from './pkg-exercise/imucal_exercise_wasm.js';
import { dict, t, both, pick } from './i18n.js';
import { FORM_DICT } from './i18n-form.js';
import { $, el, bilingual, download } from './dom.js';
import { BUILT_IN, fetchSpec, specUrl } from './exercise-spec.js';
import { ANGLES, RULES, emptyDraft, loadDraft, saveDraft, tree, draftOf } from './exercise-draft.js';

/** @typedef {import('./exercise-draft.js').Draft} Draft */
/** @typedef {{en: string, zh: string, code: string, field: string}} Problem */

Object.assign(dict, FORM_DICT);

/** @type {Draft} */
let draft = emptyDraft();
/** @type {Map<string, string[]>} each experiment's quantities, from the module */
let quantitiesOf = new Map();
/** @type {{text: string, problem: null} | {text: null, problem: Problem} | null} the last check */
let result = null;
/** @type {{en: string, zh: string} | null} a file that could not be opened */
let msg = null;
let previewing = false;
let previewTimer = 0;
/** @type {HTMLElement[]} the controls marked invalid */
let marked = [];

function panel() {
  let p = $('write');
  if (!p) {
    p = el('section', { id: 'write', class: 'card exercise write', 'aria-labelledby': 'wf-title' });
    document.head.append(el('link', { rel: 'stylesheet', href: new URL('./exercise-form.css', import.meta.url).href }));
    document.querySelector('nav.tabs').before(p);
  }
  return p;
}

/** After every change: the draft saved, then read and checked again (laid out again first
 * when rows or choices changed). @param {boolean} [layout] */
function changed(layout = false) {
  saveDraft(draft);
  if (layout) render();
  else check();
}

/**
 * A form control bound to the draft: `set` receives its value on every change; `path` is
 * the field the core names in its problems (data-path).
 * @param {{tag?: string, id: string, path?: string | null, value: string, set: (v: string) => void, options?: string[][], layout?: boolean, attrs?: Record<string, any>}} o
 */
function control({ tag = 'input', id, path = null, value, set, options, layout = false, attrs = {} }) {
  const c = /** @type {HTMLInputElement} */ (el(options ? 'select' : tag, { id, 'data-path': path, ...(tag === 'input' && !options ? { type: 'text', autocomplete: 'off' } : {}), ...attrs }));
  for (const [v, label] of options ?? []) c.append(el('option', { value: v, text: label }));
  c.value = value;
  c.addEventListener(options ? 'change' : 'input', () => {
    set(c.value);
    changed(layout);
  });
  return c;
}

/** A control with its label above it (and a hint under it). @param {string} label @param {HTMLElement} c @param {string} [hint] */
const field = (label, c, hint) => el('div', { class: 'wf-field' }, el('label', { for: c.id, text: label }), c, hint ? el('small', { text: hint }) : null);
/** A label for a control. @param {string} id @param {string} text */
const label = (id, text) => el('label', { for: id, text });
/** A control of a row, with its label above it. @param {string} text @param {HTMLElement} c @param {string} [size] */
const cell = (text, c, size = '') => el('div', { class: `wf-cell ${size}` }, label(c.id, text), c);

/** @param {string} id @param {string} text @param {() => void} add */
function adder(id, text, add) {
  const b = el('button', { type: 'button', class: 'btn small', id, text });
  b.addEventListener('click', () => {
    add();
    changed(true);
  });
  return b;
}

/** @param {any[]} list @param {number} i @param {string} id */
function remover(list, i, id) {
  const b = el('button', { type: 'button', class: 'btn small', id, text: t('wf.remove'), 'aria-label': t('wf.remove_row', { n: i + 1 }) });
  b.addEventListener('click', () => {
    list.splice(i, 1);
    changed(true);
  });
  return b;
}

/** @param {string} text @param {string | null} [path] @param {...any} children */
const group = (text, path, ...children) => el('fieldset', { 'data-path': path ?? null }, el('legend', { text }), ...children);

function startBox() {
  const from = control({ id: 'wf-from', value: '', set: () => {}, options: [['', t('wf.empty')], ...BUILT_IN.map((id) => [id, id])] });
  const go = el('button', { type: 'button', class: 'btn small', id: 'wf-start', text: t('wf.start') });
  go.addEventListener('click', () => startFrom(from.value));
  const file = el('input', { type: 'file', id: 'wf-open', accept: '.json,application/json' });
  file.addEventListener('change', async () => {
    const f = file.files?.[0];
    if (!f) return;
    const text = await f.text();
    try {
      draft = draftOf(JSON.parse(text), draft.student);
      msg = null;
    } catch (e) {
      msg = both('wf.bad_json', { file: f.name, detail: e.message });
    }
    changed(true);
  });
  return el('p', { class: 'wf-start' }, label('wf-from', `${t('wf.start_from')} `), from, ' ', go, ' ', label('wf-open', ` ${t('wf.open')} `), file);
}

/** @param {string} id @param {string} path @param {'title' | 'statement'} key @param {'en' | 'zh'} l @param {boolean} [area] */
function text(id, path, key, l, area = false) {
  const c = control({ tag: area ? 'textarea' : 'input', id, path, value: draft[key][l], set: (v) => (draft[key][l] = v), attrs: { lang: langOf(l), ...(area ? { rows: 4 } : {}) } });
  return field(t(`wf.${key}_${l}`), c);
}

function about() {
  const exps = [...quantitiesOf.keys()].map((e) => [e, t(`wf.exp.${e}`)]);
  if (!quantitiesOf.has(draft.experiment)) exps.unshift([draft.experiment, draft.experiment]);
  return group(
    t('wf.about_h'),
    null,
    field(t('wf.id'), control({ id: 'wf-id', path: 'id', value: draft.id, set: (v) => (draft.id = v), attrs: { spellcheck: 'false' } }), t('wf.id_hint')),
    text('wf-title-en', 'title.en', 'title', 'en'),
    text('wf-title-zh', 'title.zh', 'title', 'zh'),
    text('wf-statement-en', 'statement.en', 'statement', 'en', true),
    text('wf-statement-zh', 'statement.zh', 'statement', 'zh', true),
    field(t('wf.experiment'), control({ id: 'wf-experiment', path: 'experiment', value: draft.experiment, options: exps, layout: true, set: (v) => (draft.experiment = v) })),
  );
}

/**
 * A list of the draft as rows, each laid out by `cells` and ending with its Remove button,
 * then the Add button.
 * @template T
 * @param {HTMLElement} box
 * @param {T[]} list
 * @param {string} name the list's field path (`quantities`: the rows are `quantities[i]`), '' for none
 * @param {string} tag the ids' prefix (`wf-q`: `wf-q-0-remove`, `wf-q-add`)
 * @param {(item: T, i: number, p: string, row: HTMLElement) => HTMLElement[]} cells
 * @param {string} addText
 * @param {() => T} make a new row's item
 */
function rows(box, list, name, tag, cells, addText, make) {
  list.forEach((item, i) => {
    const p = `${name}[${i}]`;
    const row = el('div', { class: 'wf-row', 'data-path': name ? p : null });
    row.append(...cells(item, i, p, row), remover(list, i, `${tag}-${i}-remove`));
    box.append(row);
  });
  box.append(adder(`${tag}-add`, addText, () => list.push(make())));
  return box;
}

/** @param {'en' | 'zh'} l */
const langOf = (l) => (l === 'zh' ? 'zh-CN' : 'en');

function dataBox() {
  const source = control({ id: 'wf-source', path: 'data.source', value: draft.source, layout: true, options: [['simulator', t('wf.source_simulator')], ['course', t('wf.source_course')], ['recording', t('wf.source_recording')]], set: (v) => (draft.source = v === 'course' || v === 'recording' ? v : 'simulator') });
  const undo = control({ id: 'wf-undo', path: 'undo', value: draft.undo, options: [['course', t('wf.undo_course')], ['px4', t('wf.undo_px4')]], set: (v) => (draft.undo = v === 'px4' ? 'px4' : 'course') });
  const box = group(t('wf.data_h'), 'data', field(t('wf.source'), source));
  if (draft.source === 'course') {
    box.append(field(t('wf.file'), control({ id: 'wf-file', path: 'data.file', value: draft.file, set: (v) => (draft.file = v), attrs: { placeholder: 'e_acc1_A.bin' } })));
    const cal = el('div', { class: 'wf-rows', 'data-path': 'data.cal', role: 'group', 'aria-labelledby': 'wf-cal-h' }, el('p', { id: 'wf-cal-h', text: t('wf.cal_h') }));
    // A CAL value's problems name it by its name (`data.cal.CAL_ACC0_XOFF`).
    const calCells = (/** @type {import('./exercise-draft.js').CalRow} */ c, /** @type {number} */ i, _p, /** @type {HTMLElement} */ row) => {
      row.dataset.path = `data.cal.${c.name.trim()}`;
      const name = control({ id: `wf-cal-${i}-name`, value: c.name, attrs: { placeholder: 'CAL_ACC0_XOFF', spellcheck: 'false' }, set: (v) => {
        c.name = v;
        row.dataset.path = `data.cal.${v.trim()}`;
      } });
      const value = control({ id: `wf-cal-${i}-value`, value: c.value, set: (v) => (c.value = v), attrs: { inputmode: 'decimal' } });
      return [cell(t('wf.cal_name', { n: i + 1 }), name, 'wide'), cell(t('wf.cal_value', { n: i + 1 }), value)];
    };
    box.append(rows(cal, draft.cal, '', 'wf-cal', calCells, t('wf.add_cal'), () => ({ name: '', value: '' })));
  }
  box.append(field(t('wf.undo'), undo));
  return box;
}

function quantitiesBox() {
  const names = quantitiesOf.get(draft.experiment) ?? [];
  const cells = (/** @type {import('./exercise-draft.js').QuantityRow} */ q, /** @type {number} */ i, /** @type {string} */ p) => {
    const options = names.map((n) => [n, n]);
    if (!names.includes(q.name)) options.unshift([q.name, t('wf.not_of', { name: q.name || '–' })]);
    const name = control({ id: `wf-q-${i}-name`, path: `${p}.name`, value: q.name, options, layout: true, set: (v) => (q.name = v) });
    const tol = control({ id: `wf-q-${i}-tolerance`, path: `${p}.tolerance`, value: q.tolerance, set: (v) => (q.tolerance = v), attrs: { inputmode: 'decimal', size: 10 } });
    const out = [cell(t('wf.quantity', { n: i + 1 }), name), cell(t('wf.tolerance'), tol, 'narrow')];
    if (ANGLES.includes(q.name)) {
      const rec = control({ id: `wf-q-${i}-record`, path: `${p}.record`, value: q.record, set: (v) => (q.record = v), attrs: { inputmode: 'numeric', size: 8 } });
      out.push(cell(t('wf.record'), rec, 'narrow'));
    }
    return out;
  };
  const next = () => {
    const used = new Set(draft.quantities.map((q) => q.name));
    return { name: names.find((n) => !used.has(n)) ?? names[0] ?? '', tolerance: '', record: '' };
  };
  return rows(group(t('wf.quantities_h'), 'quantities'), draft.quantities, 'quantities', 'wf-q', cells, t('wf.add_quantity'), next);
}

function hintsBox() {
  const cells = (/** @type {import('./exercise-draft.js').Pair} */ h, /** @type {number} */ i, /** @type {string} */ p) =>
    /** @type {const} */ (['en', 'zh']).map((l) => cell(t(`wf.hint_${l}`, { n: i + 1 }), control({ tag: 'textarea', id: `wf-hint-${i}-${l}`, path: `${p}.${l}`, value: h[l], set: (v) => (h[l] = v), attrs: { lang: langOf(l), rows: 2 } }), 'wide'));
  return rows(group(t('wf.hints_h'), 'hints'), draft.hints, 'hints', 'wf-hint', cells, t('wf.add_hint'), () => ({ en: '', zh: '' }));
}

function mistakesBox() {
  const undo = [['null', t('wf.undo_null')], ['course', t('wf.undo_course')], ['px4', t('wf.undo_px4')]];
  const cells = (/** @type {import('./exercise-draft.js').MistakeRow} */ m, /** @type {number} */ i, /** @type {string} */ p) => {
    const id = control({ id: `wf-m-${i}-id`, path: `${p}.id`, value: m.id, set: (v) => (m.id = v), attrs: { spellcheck: 'false', size: 12 } });
    const texts = /** @type {const} */ (['en', 'zh']).map((l) => cell(t(`wf.mistake_${l}`), control({ id: `wf-m-${i}-${l}`, path: `${p}.text.${l}`, value: m[l], set: (v) => (m[l] = v), attrs: { lang: langOf(l) } }), 'wide'));
    const rule = control({ id: `wf-m-${i}-rule`, value: m.rule, layout: true, options: RULES.map((r) => [r, t(`wf.rule_${r}`)]), set: (v) => {
      m.rule = RULES.find((r) => r === v) ?? 'factor';
      m.value = m.rule === 'undo' ? 'null' : '';
    } });
    const value = control({ id: `wf-m-${i}-value`, path: `${p}.${m.rule}`, value: m.value, set: (v) => (m.value = v), ...(m.rule === 'undo' ? { options: undo } : { attrs: { inputmode: 'decimal', size: 10 } }) });
    const qs = control({ id: `wf-m-${i}-quantities`, path: `${p}.quantities`, value: m.quantities, set: (v) => (m.quantities = v), attrs: { spellcheck: 'false', placeholder: 'K_x K_y K_z' } });
    return [cell(t('wf.mistake_id', { n: i + 1 }), id), ...texts, cell(t('wf.rule'), rule), cell(t('wf.value'), value, 'narrow'), cell(t('wf.mistake_quantities'), qs, 'wide')];
  };
  const box = rows(group(t('wf.mistakes_h'), 'mistakes'), draft.mistakes, 'mistakes', 'wf-m', cells, t('wf.add_mistake'), () => ({ id: '', en: '', zh: '', rule: 'factor', value: '', quantities: '' }));
  const origin = control({ id: 'wf-origin', path: 'origin', value: draft.origin, set: (v) => (draft.origin = v), attrs: { placeholder: 'https://course.example.edu', spellcheck: 'false' } });
  return el('div', {}, box, field(t('wf.origin'), origin));
}

function fileBox() {
  const dl = el('button', { type: 'button', class: 'btn', id: 'wf-download' });
  dl.addEventListener('click', () => {
    if (result?.text) download(new Blob([result.text], { type: 'application/json' }), `${draft.id}.json`);
  });
  const student = control({ id: 'wf-student', value: draft.student, set: (v) => (draft.student = v), attrs: { spellcheck: 'false' } });
  const show = el('button', { type: 'button', class: 'btn', id: 'wf-preview', text: t('wf.preview') });
  show.addEventListener('click', () => {
    previewing = true;
    preview();
  });
  return el(
    'div',
    {},
    group(t('wf.file_h'), null, el('div', { id: 'wf-status', 'aria-live': 'polite' }), el('div', { class: 'actions' }, dl), el('details', {}, el('summary', { text: t('wf.text') }), el('pre', { id: 'wf-text', class: 'wf-text' }))),
    group(t('wf.preview_h'), null, el('p', {}, label('wf-student', `${t('wf.student')} `), student, ' ', show), el('p', { class: 'note', text: t('wf.preview_note') }), el('p', { class: 'note', id: 'wf-stale', hidden: true, text: t('wf.stale') })),
  );
}

/** The form laid out from the draft, then checked; the focused control keeps the focus. */
function render() {
  const focused = document.activeElement?.id;
  const p = panel();
  p.replaceChildren(el('h2', { id: 'wf-title', text: t('wf.h') }), el('p', { class: 'note', text: t('wf.intro') }));
  if (msg) p.append(el('div', { class: 'msg error', id: 'wf-msg', role: 'alert', text: pick(msg) }));
  p.append(startBox(), about(), dataBox(), quantitiesBox(), hintsBox(), mistakesBox(), fileBox());
  if (focused) $(focused)?.focus();
  check();
}

/** The problem in both languages, named by its field. @param {Problem} e @param {string} id */
const problemBox = (e, id) =>
  el('div', { class: 'wf-error', id, 'data-field': e.field, 'data-code': e.code }, el('span', { lang: 'en', text: e.en }), el('span', { lang: 'zh-CN', text: e.zh }));

/** The form's element for a field path: the field's own, else its nearest parent's. @param {string} field */
function target(field) {
  for (let f = field; f; ) {
    const found = /** @type {HTMLElement | null} */ ($('write').querySelector(`[data-path="${CSS.escape(f)}"]`));
    if (found) return found;
    const up = f.replace(/(\.[^.[\]]*|\[\d+\])$/, '');
    f = up === f ? '' : up;
  }
  return null;
}

/** The draft read and checked by the module; its problem or its text shown. */
function check() {
  try {
    result = { text: exerciseText(tree(draft)), problem: null };
  } catch (e) {
    result = { text: null, problem: { ...bilingual(e), code: e.code ?? '', field: e.params?.field ?? '' } };
  }
  for (const c of marked) {
    c.removeAttribute('aria-invalid');
    c.removeAttribute('aria-describedby');
  }
  marked = [];
  $('wf-error')?.remove();
  const status = $('wf-status');
  const dl = $('wf-download');
  const problem = result.problem;
  status.replaceChildren(problem ? el('p', { class: 'msg error', text: t('wf.invalid') }) : el('p', { class: 'msg info', id: 'wf-valid', text: t('wf.valid') }));
  if (problem) {
    status.append(problemBox(problem, 'wf-problem'));
    const at = target(problem.field);
    if (at) {
      // A field's control, or a row's (a CAL value named by its name: both its inputs).
      const row = at.matches('.wf-row') ? [...at.querySelectorAll('input, select, textarea')] : [];
      const controls = at.matches('input, select, textarea') ? [at] : row.map((c) => /** @type {HTMLElement} */ (c));
      for (const c of controls) {
        c.setAttribute('aria-invalid', 'true');
        c.setAttribute('aria-describedby', 'wf-error');
      }
      marked = controls;
      (at.closest('.wf-field, .wf-row') ?? at).append(problemBox(problem, 'wf-error'));
    }
  }
  dl.disabled = !!problem;
  $('wf-preview').disabled = !!problem;
  $('wf-stale').hidden = !(problem && previewing);
  dl.textContent = t('wf.download', { name: `${draft.id || 'exercise'}.json` });
  $('wf-text').textContent = result.text ?? '';
  $('write').dataset.valid = problem ? '0' : '1';
  if (previewing) {
    clearTimeout(previewTimer);
    previewTimer = window.setTimeout(preview, 300);
  }
}

/** The student's panel (exercise.js) for the exercise as downloaded, and the id given. */
async function preview() {
  if (!result?.text) return;
  const panelJs = await import('./exercise.js');
  panelJs.preview(JSON.parse(result.text), draft.student);
  $('write').dataset.previewed = draft.student;
}

/** @param {string} param a built-in id or an exercise file's address; '' an empty exercise */
async function startFrom(param) {
  try {
    draft = param ? draftOf(await fetchSpec(specUrl(param)), draft.student) : { ...emptyDraft(), student: draft.student };
    msg = null;
  } catch (e) {
    msg = bilingual(e);
  }
  changed(true);
}

/** Opens the form (main.js calls this when the address has ?write). */
export async function start() {
  panel().append(el('p', { class: 'note', text: t('wf.loading') }));
  new MutationObserver(render).observe(document.documentElement, { attributes: true, attributeFilter: ['lang'] });
  await init();
  quantitiesOf = new Map(experiments());
  draft = loadDraft() ?? emptyDraft();
  const url = new URL(location.href);
  const from = url.searchParams.get('write');
  if (from) {
    await startFrom(from);
    // From now on the draft is what a reload restores.
    url.searchParams.set('write', '');
    history.replaceState(null, '', url);
  }
  render();
  document.documentElement.dataset.exerciseForm = 'ready';
  navigator.serviceWorker?.ready.then((r) => r.active?.postMessage('cache-later')).catch(() => {});
}
