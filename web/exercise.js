// @ts-check
// The exercise panel: `index.html?exercise=acc-basic&student=ID` (or `exercise=URL` of a JSON
// file beside the page) opens a course exercise above the tabs: its statement, the student's
// own data (download, or load into the tab with its CAL values; gyro-basic's raw session
// into tab 5, through tab-gyro.js's loadSession), an answer form whose inputs
// are named after the quantities, and a Check button. main.js imports this file only when
// the address has ?exercise=, so the lab's first visit carries none of it.
//
// The exercise module (pkg-exercise/, crates/imucal-exercise-wasm) reads the exercise, makes
// the student's data and checks the answers, the same core functions as `calib exercise`;
// this file lays out what it returns. The result ({type: 'imucal-exercise-result', exercise,
// student, answers, verdicts, score, total}) can be downloaded, and is sent with postMessage
// to the page that frames the lab, at the origin the exercise names (never '*').

import init, { exercise as runExercise } from './pkg-exercise/imucal_exercise_wasm.js';
import { dict, t, pick, both } from './i18n.js';
import { EXERCISE_DICT } from './i18n-exercise.js';
import { $, el, bilingual, download } from './dom.js';
import { state } from './state.js';
import { loadBytes, setCalFrom } from './files.js';
import { selectTab } from './tabs.js';
import { fetchSpec, specUrl } from './exercise-spec.js';
import { callRecording, recordingBlock, recordingResult } from './exercise-recording.js';

/** @typedef {import('./pkg-exercise/imucal_exercise_wasm.js').ExerciseResult} ExerciseResult */
/** @typedef {import('./pkg-exercise/imucal_exercise_wasm.js').Exercise} Exercise */
/** @typedef {import('./pkg-exercise/imucal_exercise_wasm.js').Grade} Grade */

Object.assign(dict, EXERCISE_DICT);

const TAB = { 'acc-basic': 'acc', 'acc-g': 'g', 'mag-design': 'mag', 'gyro-basic': 'gyro' };

// The panel's state lives in the store; `ex` names it here.
const ex = state.exercise;

function panel() {
  let p = $('exercise');
  if (!p) {
    p = el('section', { id: 'exercise', class: 'card exercise', 'aria-labelledby': 'ex-title' });
    const css = el('link', { rel: 'stylesheet', href: new URL('./exercise.css', import.meta.url).href });
    document.head.append(css);
    document.querySelector('nav.tabs').before(p);
  }
  return p;
}

/** The file name of the student's data: the exercise and the id, safe in any file system. */
function stem() {
  return `${ex.run.data.exercise}-${ex.run.data.student}`.replace(/[^A-Za-z0-9_-]/g, '_');
}

/** The panel's message: a Note or an error carrying one (its code kept for the tests). */
function message(msg, kind = 'error') {
  ex.msg = msg ? { msg: bilingual(msg), kind, code: msg.code ?? null } : null;
  render();
}

async function loadSpec(param) {
  const url = specUrl(param);
  ex.url = url.href;
  return fetchSpec(url);
}

/**
 * The student's data (and with `answers` the verdicts) from the exercise module.
 * @param {Record<string, string> | null} [answers]
 */
function call(answers = null) {
  if (ex.preview?.data.source === 'recording') return callRecording(answers);
  return runExercise(ex.spec, ex.student, answers, ex.course ?? undefined);
}

function open() {
  ex.grade = null;
  ex.sent = null;
  try {
    ex.run = call();
    ex.msg = null;
  } catch (e) {
    ex.run = null;
    // A course file is needed first: the panel asks for it.
    if (e.code !== 'exercise.course_file_needed') ex.msg = { msg: bilingual(e), kind: 'error', code: e.code };
  }
  render();
}

async function loadIntoTab() {
  const d = ex.run.data;
  if (ex.run.exercise.experiment === 'gyro-basic') {
    // Tab 5's own script takes the session (a raw table: no CAL values).
    const name = `${stem()}.${d.extension}`;
    selectTab('gyro');
    const tab = await import('./tab-gyro.js');
    await tab.loadSession(name, d.bin.slice().buffer);
    ex.loaded = name;
    render();
    return;
  }
  const slot = ex.run.exercise.experiment === 'mag-design' ? 'mag' : 'acc';
  const bin = `${stem()}.bin`;
  for (const [name, value] of d.cal) {
    const input = /** @type {HTMLInputElement | null} */ (document.querySelector(`input[name="${name}"]`));
    if (input) input.value = String(value);
  }
  setCalFrom(slot, { source: 'params', file: `${stem()}.params`, log: bin });
  selectTab(TAB[ex.run.exercise.experiment]);
  await loadBytes(slot, bin, d.bin.slice().buffer, { persist: true });
  ex.loaded = bin;
  render();
}

function check() {
  /** @type {Record<string, string>} */
  const answers = {};
  for (const input of $('exercise').querySelectorAll('.answers input')) answers[input.name] = input.value;
  ex.answers = answers;
  try {
    ex.grade = call(answers).grade;
    ex.msg = null;
  } catch (e) {
    ex.grade = null;
    ex.msg = { msg: bilingual(e), kind: 'error', code: e.code };
  }
  ex.sent = null;
  if (ex.grade) send();
  render();
}

function result() {
  const g = ex.grade;
  return { type: 'imucal-exercise-result', exercise: g.exercise, student: g.student, answers: ex.answers, verdicts: g.answers, score: g.score, total: g.total, ...recordingResult() };
}

function send() {
  const origin = ex.run.exercise.origin;
  if (!origin || window.parent === window) return;
  try {
    window.parent.postMessage(result(), origin);
    ex.sent = origin;
  } catch (e) {
    ex.msg = { msg: bilingual(e), kind: 'error', code: 'exercise.post_message' };
  }
}

function studentForm() {
  const input = el('input', { type: 'text', id: 'ex-student', name: 'student', value: ex.student, autocomplete: 'off' });
  const go = el('button', { type: 'button', class: 'btn', id: 'ex-start', text: t('ex.start') });
  go.addEventListener('click', () => {
    ex.student = input.value.trim();
    const url = new URL(location.href);
    url.searchParams.set('student', ex.student);
    history.replaceState(null, '', url);
    open();
  });
  return el('p', {}, el('label', { for: 'ex-student', text: `${t('ex.student')} ` }), input, ' ', go, el('br'), el('small', { text: t('ex.student_hint') }));
}

/** @param {Exercise} s */
function dataBlock(s) {
  const box = el('div', { class: 'ex-data' }, el('h3', { text: t('ex.data_h') }));
  if (s.data.source === 'course') {
    const input = el('input', { type: 'file', id: 'ex-course', accept: '.bin,.mat,.csv,.txt' });
    input.addEventListener('change', async () => {
      const file = input.files[0];
      if (!file) return;
      ex.course = new Uint8Array(await file.arrayBuffer());
      open();
    });
    box.append(el('p', {}, el('label', { for: 'ex-course', text: `${t('ex.course_file', { file: s.data.file })} ` }), input));
  }
  // The student's own recording: its files and what its check found; loaded into the tab as it is.
  const ownFile = s.data.source === 'recording';
  if (ownFile) box.append(recordingBlock(open));
  if (!ex.run) return box;
  const ext = ex.run.data.extension;
  const bin = `${stem()}.${ext}`;
  const params = `${stem()}.params`;
  // The whole IMU's session is raw readings: no .params beside it.
  const raw = !ownFile && ex.run.data.params === '';
  if (!ownFile) box.append(el('p', { class: 'note', text: t(raw ? 'ex.data_note_imu' : 'ex.data_note', { bin, params }) }));
  const actions = el('div', { class: 'actions' });
  const b1 = el('button', { type: 'button', class: 'btn small', id: 'ex-download-bin', text: t('ex.download_bin', { ext }) });
  // The module's bytes are a copy out of its memory, never a SharedArrayBuffer's.
  b1.addEventListener('click', () => download(new Blob([/** @type {Uint8Array<ArrayBuffer>} */ (ex.run.data.bin)], { type: 'application/octet-stream' }), bin));
  const b2 = el('button', { type: 'button', class: 'btn small', id: 'ex-download-params', text: t('ex.download_params') });
  b2.addEventListener('click', () => download(new Blob([ex.run.data.params], { type: 'text/plain' }), params));
  const b3 = el('button', { type: 'button', class: 'btn small', id: 'ex-load', text: t('ex.load') });
  b3.addEventListener('click', () => loadIntoTab().catch((e) => message(bilingual(e))));
  actions.append(...(ownFile ? [b3] : raw ? [b1, b3] : [b1, b2, b3]));
  box.append(actions);
  if (ex.loaded) box.append(el('p', { class: 'note', role: 'status', text: t(raw ? 'ex.loaded_imu' : 'ex.loaded', { file: ex.loaded }) }));
  return box;
}

/** @param {Exercise} s */
function answerForm(s) {
  const form = el('div', { class: 'answers', role: 'group', 'aria-labelledby': 'ex-answers-h' });
  const verdicts = new Map((ex.grade?.answers ?? []).map((v) => [v.quantity, v]));
  for (const q of s.quantities) {
    const id = `ex-q-${q.name}`;
    const extra = [q.record != null ? t('ex.record', { record: q.record }) : null, t('ex.tolerance', { tolerance: q.tolerance })].filter(Boolean).join(', ');
    const input = el('input', { type: 'text', inputmode: 'decimal', id, name: q.name, value: ex.answers[q.name] ?? '', autocomplete: 'off' });
    // Kept as typed, so that a language switch (which lays the panel out again) loses nothing.
    input.addEventListener('input', () => {
      ex.answers[q.name] = input.value;
    });
    const v = verdicts.get(q.name);
    const verdict = el('output', { for: id, class: v ? `verdict ${v.correct ? 'correct' : 'wrong'}` : 'verdict', 'data-q': q.name, 'data-cause': v?.cause ?? null });
    if (v) verdict.textContent = `${v.correct ? '✓' : '✗'} ${t(v.correct ? 'ex.correct' : 'ex.wrong')}: ${pick(v.note)}`;
    form.append(el('label', { for: id }, q.name, ' ', el('small', { text: extra })), input, verdict);
  }
  const check_ = el('button', { type: 'button', class: 'btn', id: 'ex-check', text: t('ex.check') });
  check_.addEventListener('click', check);
  const out = el('div', { class: 'ex-answers' }, el('h3', { id: 'ex-answers-h', text: t('ex.answers_h') }), form, el('div', { class: 'actions' }, check_));
  if (ex.grade) {
    out.append(el('p', { id: 'ex-score', role: 'status', text: t('ex.score', { score: ex.grade.score, total: ex.grade.total }) }));
    const dl = el('button', { type: 'button', class: 'btn small', id: 'ex-download-result', text: t('ex.download_result') });
    dl.addEventListener('click', () => download(new Blob([JSON.stringify(result(), null, 2)], { type: 'application/json' }), `${stem()}-result.json`));
    out.append(el('div', { class: 'actions' }, dl));
    out.append(el('p', { class: 'note', id: 'ex-sent', text: ex.sent ? t('ex.sent', { origin: ex.sent }) : t('ex.not_sent') }));
  }
  return out;
}

function render() {
  const p = panel();
  p.replaceChildren();
  const s = ex.run?.exercise ?? ex.preview;
  p.append(el('h2', { id: 'ex-title', text: s ? pick(s.title) : t('ex.h') }));
  if (ex.msg) p.append(el('div', { class: `msg ${ex.msg.kind}`, id: 'ex-msg', role: ex.msg.kind === 'error' ? 'alert' : 'status', 'data-code': ex.msg.code ?? null, text: pick(ex.msg.msg) }));
  if (!s) return;
  p.append(el('p', { class: 'statement', text: pick(s.statement) }));
  if (!ex.run || !ex.student) p.append(studentForm());
  if (s.hints.length) {
    const hints = el('details', {}, el('summary', { text: t('ex.hints') }));
    hints.append(el('ul', {}, ...s.hints.map((h) => el('li', { text: pick(h) }))));
    p.append(hints);
  }
  if (ex.run || (s.data.source !== 'simulator' && ex.student)) p.append(dataBlock(s));
  if (ex.run) p.append(answerForm(s));
}

/** Opens the exercise of the address (main.js calls this when ?exercise= is present). */
export async function start() {
  const q = new URLSearchParams(location.search);
  ex.student = (q.get('student') ?? '').trim();
  message(both('ex.loading'), 'info');
  new MutationObserver(render).observe(document.documentElement, { attributes: true, attributeFilter: ['lang'] });
  try {
    const [spec] = await Promise.all([loadSpec(q.get('exercise')), init()]);
    ex.spec = spec;
    ex.msg = null;
    // Read once without a student: a bad file is named before anyone types an id.
    ex.preview = runExercise(ex.spec, '', null).exercise;
  } catch (e) {
    message(e);
  }
  if (ex.preview && ex.student) open();
  else render();
  document.documentElement.dataset.exercise = 'ready';
  // Offline from the next visit on: the service worker keeps the exercise's files.
  navigator.serviceWorker?.ready.then((r) => r.active?.postMessage('cache-later')).catch(() => {});
}

let observed = false;

/**
 * The panel as the student `student` sees the exercise `spec` (its JSON tree): the
 * exercise form's preview (exercise-form.js, ?write), laid out again on every call.
 * @param {any} spec
 * @param {string} student
 */
export async function preview(spec, student) {
  await init();
  if (!observed) new MutationObserver(render).observe(document.documentElement, { attributes: true, attributeFilter: ['lang'] });
  observed = true;
  Object.assign(ex, { spec, student: student.trim(), msg: null, preview: runExercise(spec, '', null).exercise });
  if (ex.student) open();
  else render();
}
