// @ts-check
// An exercise on the student's own recording (data.source "recording"): the panel asks for
// the .bin the course logger wrote and the board's .params (chosen, or dropped on the box, or
// the capture of tab 4, which writes the course logger's .bin),
// the exercise module checks the recording against the logger's rules and the experiment's
// needs, and this file lays out what it found: a table (rule, measured, limit, verdict, in
// the chosen language), the reasons of the rules that failed, and the file's SHA-256, which
// the result carries so a teacher can match it to the upload. The answers are then checked
// against the lab's fit of that file, as exercise.js does for any exercise. exercise.js
// imports this file; it imports nothing of exercise.js (open() comes as a callback).

import { exerciseRecording } from './pkg-exercise/imucal_exercise_wasm.js';
import { t, pick } from './i18n.js';
import { el } from './dom.js';
import { state } from './state.js';
import { liveFileName } from './live-files.js';

/** @typedef {import('./pkg-exercise/imucal_exercise_wasm.js').RecordingCheck} RecordingCheck */
/** @typedef {import('./pkg-exercise/imucal_exercise_wasm.js').Finding} Finding */

const ex = state.exercise;

/** The files the student gave. */
function own() {
  if (!ex.own) ex.own = { bin: null, binName: '', params: null, paramsName: '', check: null, noCapture: false };
  return ex.own;
}

/**
 * The exercise module on the student's recording, or null before a .bin is loaded.
 * @param {Record<string, string> | null} answers
 */
export function callRecording(answers) {
  const o = own();
  if (!o.bin) return null;
  const r = exerciseRecording(ex.spec, ex.student, answers, o.bin, o.params ?? undefined);
  o.check = r.recording;
  return r;
}

/** What the result carries about the recording: its hash and the verdict with its reasons. */
export function recordingResult() {
  const c = ex.own?.check;
  if (!c) return {};
  const findings = c.findings.map((f) => ({ rule: f.rule, passed: f.passed, measured: f.measured, limit: f.limit, code: f.note.code }));
  return { file: ex.own.binName, sha256: c.sha256, recording: { accepted: c.accepted, passed: c.passed, total: c.total, reason: c.reason, findings } };
}

/** A count as it is, a measurement with 4 significant digits. */
function figure(x) {
  return x === null ? '–' : String(Number(x.toPrecision(4)));
}

const BOUND = { at_least: '≥', at_most: '≤', exactly: '=' };

/** @param {Finding} f */
function findingRow(f) {
  const verdict = `${f.passed ? '✓' : '✗'} ${t(f.passed ? 'ex.rule_pass' : 'ex.rule_fail')}`;
  return el(
    'tr',
    { 'data-rule': f.rule, class: f.passed ? 'pass' : 'fail' },
    el('td', { text: String(f.number) }),
    el('td', { class: 'rule', text: pick(f.name) }),
    el('td', { class: 'measured', text: `${figure(f.measured)} ${f.unit}`.trim() }),
    el('td', { class: 'limit', text: `${BOUND[f.bound]} ${figure(f.limit)} ${f.unit}`.trim() }),
    el('td', { class: 'rule-verdict', text: verdict }),
  );
}

/** @param {RecordingCheck} c */
function findings(c) {
  const head = el('tr', {}, ...['#', t('ex.rule'), t('ex.measured'), t('ex.limit'), t('ex.rule_verdict')].map((h) => el('th', { text: h })));
  const table = el('table', { id: 'ex-recording', class: 'num ex-findings' }, el('thead', {}, head), el('tbody', {}, ...c.findings.map(findingRow)));
  const out = el('div', { class: 'ex-recording' }, el('div', { class: 'table-wrap' }, table));
  const key = c.accepted ? 'ex.own_accepted' : 'ex.own_down';
  out.append(el('p', { id: 'ex-recording-verdict', role: 'status', class: c.accepted ? 'verdict correct' : 'verdict wrong', text: t(key, { passed: c.passed, total: c.total }) }));
  const failed = c.findings.filter((f) => !f.passed);
  if (failed.length) out.append(el('ul', { id: 'ex-recording-reasons' }, ...failed.map((f) => el('li', { 'data-code': f.note.code, text: `${f.number}. ${pick(f.note)}` }))));
  out.append(el('p', { id: 'ex-sha256', class: 'note' }, `${t('ex.sha256', { file: ex.own.binName })} `, el('code', { text: c.sha256 })));
  return out;
}

/**
 * Reads the files chosen or dropped: a .params (or .txt) is the board's parameters, anything
 * else the recording.
 * @param {FileList | File[]} files
 * @param {() => void} changed
 */
async function take(files, changed) {
  const o = own();
  for (const file of files) {
    const bytes = new Uint8Array(await file.arrayBuffer());
    if (/\.(params|txt)$/i.test(file.name)) Object.assign(o, { params: bytes, paramsName: file.name });
    else Object.assign(o, { bin: bytes, binName: file.name });
  }
  Object.assign(o, { check: null, noCapture: false });
  changed();
}

/**
 * Takes tab 4's capture of the experiment's sensor as the recording, its .bin as the tab
 * downloads it.
 * @param {() => void} changed
 */
function takeCapture(changed) {
  const o = own();
  const live = state.live;
  const sensor = ex.preview?.experiment === 'mag-design' ? 'mag' : 'acc';
  if (!live.cap || live.meta?.sensor !== sensor) {
    o.noCapture = true;
    return changed();
  }
  Object.assign(o, { bin: live.cap.log().slice(), binName: liveFileName('bin', live.meta), check: null, noCapture: false });
  changed();
}

/** @param {string} id @param {string} label @param {string} accept @param {() => void} changed */
function chooser(id, label, accept, changed) {
  const input = el('input', { type: 'file', id, accept });
  input.addEventListener('change', () => take(input.files, changed));
  return el('p', {}, el('label', { for: id, text: `${label} ` }), input);
}

/**
 * The student's own recording: the two file choosers (the box takes dropped files too), then
 * the recording's findings and hash once the module checked it.
 * @param {() => void} changed  opens the exercise again with the files
 */
export function recordingBlock(changed) {
  const o = own();
  const box = el('div', { class: 'ex-own', id: 'ex-own' });
  box.addEventListener('dragover', (e) => e.preventDefault());
  box.addEventListener('drop', (e) => {
    e.preventDefault();
    if (e.dataTransfer?.files.length) take(e.dataTransfer.files, changed);
  });
  box.append(el('p', { class: 'note', text: t('ex.own_note') }));
  box.append(chooser('ex-own-bin', t('ex.own_bin'), '.bin', changed), chooser('ex-own-params', t('ex.own_params'), '.params,.txt', changed));
  const capture = el('button', { type: 'button', class: 'btn small', id: 'ex-own-live', text: t('ex.own_live') });
  capture.addEventListener('click', () => takeCapture(changed));
  box.append(el('div', { class: 'actions' }, capture));
  if (o.noCapture) box.append(el('p', { class: 'msg error', role: 'alert', id: 'ex-own-no-capture', text: t('ex.own_no_capture') }));
  const names = [o.binName, o.paramsName].filter(Boolean);
  if (names.length) box.append(el('p', { class: 'note', id: 'ex-own-files', text: t('ex.own_files', { files: names.join(', ') }) }));
  if (o.check) box.append(findings(o.check));
  return box;
}
