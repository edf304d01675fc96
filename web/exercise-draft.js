// @ts-check
// The exercise form's draft (exercise-form.js, ?write): what the teacher typed, every field
// as text, kept in localStorage so that a reload loses nothing; the exercise's JSON tree
// built from it, for the exercise module to read and check (`exerciseText`, the same reader
// as `calib exercise check`); and a draft made from an exercise file's tree, to start from
// an existing exercise. No DOM here: the form lays the draft out.

/** @typedef {{en: string, zh: string}} Pair */
/** @typedef {{name: string, tolerance: string, record: string}} QuantityRow */
/** @typedef {{name: string, value: string}} CalRow */
/** @typedef {{id: string, en: string, zh: string, rule: 'g' | 'undo' | 'factor', value: string, quantities: string}} MistakeRow */
/**
 * @typedef {object} Draft
 * @property {string} id
 * @property {Pair} title
 * @property {Pair} statement
 * @property {string} experiment
 * @property {'simulator' | 'course' | 'recording'} source
 * @property {string} file the course file's name
 * @property {CalRow[]} cal its CAL_* values
 * @property {'course' | 'px4'} undo
 * @property {QuantityRow[]} quantities
 * @property {Pair[]} hints
 * @property {MistakeRow[]} mistakes
 * @property {string} origin
 * @property {string} student the preview's student id
 */

const KEY = 'imucal.exercise-form.v1';
/** The quantities read at a record. */
export const ANGLES = ['pitch', 'roll'];
export const RULES = /** @type {const} */ (['g', 'undo', 'factor']);

/** @returns {Draft} */
export function emptyDraft() {
  return {
    id: '',
    title: { en: '', zh: '' },
    statement: { en: '', zh: '' },
    experiment: 'acc-basic',
    source: 'simulator',
    file: '',
    cal: [],
    undo: 'course',
    quantities: [],
    hints: [],
    mistakes: [],
    origin: '',
    student: '',
  };
}

/** The draft kept by the last visit, or null. @returns {Draft | null} */
export function loadDraft() {
  try {
    const saved = JSON.parse(localStorage.getItem(KEY) ?? 'null');
    return saved && typeof saved === 'object' ? { ...emptyDraft(), ...saved } : null;
  } catch {
    return null;
  }
}

/** @param {Draft} d */
export function saveDraft(d) {
  try {
    localStorage.setItem(KEY, JSON.stringify(d));
  } catch {
    /* storage full or disabled: the draft lives as long as the page */
  }
}

/**
 * A number as typed: a JSON number when it is one, else the text itself, which the reader
 * then names as text where a number belongs (`0,002`, `small`).
 * @param {string} text
 */
function num(text) {
  const s = text.trim();
  const x = Number(s);
  return /^[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?$/.test(s) && Number.isFinite(x) ? x : s;
}

/** @param {Pair} p */
const pair = (p) => ({ en: p.en, zh: p.zh });

/**
 * The exercise's JSON tree, as a file would hold it: an empty number is left out (the
 * reader names it missing), the optional fields only when given.
 * @param {Draft} d
 */
export function tree(d) {
  /** @type {Record<string, any>} */
  const t = { id: d.id, title: pair(d.title), statement: pair(d.statement), experiment: d.experiment };
  t.data =
    d.source === 'course'
      ? { source: 'course', file: d.file, cal: Object.fromEntries(d.cal.filter((c) => c.name.trim() || c.value.trim()).map((c) => [c.name.trim(), num(c.value)])) }
      : { source: d.source === 'recording' ? 'recording' : 'simulator' };
  if (d.undo === 'px4') t.undo = 'px4';
  t.quantities = d.quantities.map((q) => {
    /** @type {Record<string, any>} */
    const out = { name: q.name };
    if (ANGLES.includes(q.name) && q.record.trim()) out.record = num(q.record);
    if (q.tolerance.trim()) out.tolerance = num(q.tolerance);
    return out;
  });
  t.hints = d.hints.map(pair);
  t.mistakes = d.mistakes.map((m) => {
    /** @type {Record<string, any>} */
    const out = { id: m.id, text: { en: m.en, zh: m.zh } };
    if (m.rule === 'undo') out.undo = m.value === 'null' ? null : m.value;
    else if (m.value.trim()) out[m.rule] = num(m.value);
    const names = m.quantities.split(/[\s,]+/).filter(Boolean);
    if (names.length) out.quantities = names;
    return out;
  });
  if (d.origin.trim()) t.origin = d.origin.trim();
  return t;
}

/** Text of a value as the form holds it. @param {unknown} v */
function text(v) {
  if (v == null) return '';
  return typeof v === 'object' ? JSON.stringify(v) : String(v);
}

/** @param {any} v @returns {Pair} */
const pairOf = (v) => ({ en: text(v?.en), zh: text(v?.zh) });
/** @param {any} v @returns {any[]} */
const items = (v) => (Array.isArray(v) ? v : []);

/**
 * The draft of an exercise file's tree (as `JSON.parse` returns it), read leniently: the
 * form then shows what is wrong with it, as the module names it.
 * @param {any} t
 * @param {string} [student]
 * @returns {Draft}
 */
export function draftOf(t, student = '') {
  const data = t?.data ?? {};
  return {
    id: text(t?.id),
    title: pairOf(t?.title),
    statement: pairOf(t?.statement),
    experiment: text(t?.experiment) || 'acc-basic',
    source: data.source === 'course' || data.source === 'recording' ? data.source : 'simulator',
    file: text(data.file),
    cal: Object.entries(data.cal && typeof data.cal === 'object' ? data.cal : {}).map(([name, value]) => ({ name, value: text(value) })),
    undo: t?.undo === 'px4' ? 'px4' : 'course',
    quantities: items(t?.quantities).map((q) => ({ name: text(q?.name), tolerance: text(q?.tolerance), record: text(q?.record) })),
    hints: items(t?.hints).map(pairOf),
    mistakes: items(t?.mistakes).map((m) => {
      const rule = RULES.find((r) => m && r in m) ?? 'factor';
      return { id: text(m?.id), ...pairOf(m?.text), rule, value: rule === 'undo' && m.undo === null ? 'null' : text(m?.[rule]), quantities: items(m?.quantities).map(text).join(' ') };
    }),
    origin: text(t?.origin),
    student,
  };
}
