// An exercise on the student's own recording (data.source "recording"): the student drops the
// course's e_acc1_A.bin and chooses its .params; the page checks the recording first (every
// rule passed, with the numbers `calib exercise recording` measures), shows the file's SHA-256
// (computed here with node:crypto), then checks the right answers (calib's fit of the same
// file) as correct; the result carries the hash and the verdict. The same file with one
// pose's feature point removed (built here, never committed) is graded down with the
// failing rule's reason, in English and in Chinese; a cut file is refused; and tab 4's capture
// of a stand-in Pixhawk, taken as the recording, passes every rule.

import { after, before } from 'node:test';
import { createHash } from 'node:crypto';
import { readFileSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import {
  assert, ACC_CAL, course as courseFile, coursePath, calibJson, courseDataTest, needs, setFile, dropFile, download, labTest, openLab, tempDir, text, waitReady,
  pageChecksTest, repo, simulatedSession, pixhawkContext, openLive, truthCal,
} from './helpers.mjs';

const STUDENT = '2024001';
const EXERCISE = join(repo, 'crates/imucal/tests/fixtures/exercise-recording.json');
// The course's CAL_* of e_acc1_A.bin (the course data README), as QGroundControl writes them.
const PARAMS = `# Onboard parameters\n${Object.entries(ACC_CAL).map(([k, v]) => `1\t1\t${k}\t${v}\t9`).join('\n')}\n`;

let lab;
let paramsPath;
before(async () => {
  paramsPath = join(tempDir(), 'e_acc1_A.params');
  writeFileSync(paramsPath, PARAMS);
  lab = await openLab({ visit: false, extra: { '/course/acc-recording.json': readFileSync(EXERCISE, 'utf8') } });
});
after(async () => {
  await lab?.close();
});

courseDataTest();

async function openExercise(page, lang) {
  await page.goto(`${lab.url}?exercise=course/acc-recording.json&student=${STUDENT}&lang=${lang}`);
  await waitReady(page);
  await page.waitForFunction(() => document.documentElement.dataset.exercise === 'ready', null, { timeout: 60000 });
}

/** Drops the .bin on the panel's box and chooses the .params; waits for the findings. */
async function giveFiles(page, name, bin) {
  await dropFile(page, '#ex-own', name, bin);
  await page.waitForSelector('#ex-recording tr[data-rule="params"].fail', { timeout: 60000 });
  await setFile(page, '#ex-own-params', 'e_acc1_A.params', Buffer.from(PARAMS));
  await page.waitForSelector('#ex-recording tr[data-rule="params"].pass', { timeout: 60000 });
}

/** The findings table as the student reads it: {rule: {measured, limit, verdict, passed}}. */
function findings(page) {
  return page.$$eval('#ex-recording tbody tr', (rows) =>
    Object.fromEntries(rows.map((r) => [r.dataset.rule, { measured: r.querySelector('.measured').textContent, limit: r.querySelector('.limit').textContent, verdict: r.querySelector('.rule-verdict').textContent, passed: r.classList.contains('pass'), rule: r.querySelector('.rule').textContent }])),
  );
}

/** The 0-based records of the log's feature points (rows 4–6 not zero). */
function pointRecords(bin) {
  const out = [];
  for (let k = 0, at = 16; at + 24 <= bin.length; k++, at += 24) if (bin.subarray(at + 12, at + 24).some((b) => b !== 0)) out.push(k);
  return out;
}

labTest("#1 the course's own recording passes every rule, its hash is shown, right answers are correct", needs('e_acc1_A.bin'), async () => {
  const { page } = lab;
  await openExercise(page, 'en');
  assert.match(await text(page, '#exercise .ex-own .note'), /grades your own recording/);
  const bin = courseFile('e_acc1_A.bin');
  await giveFiles(page, 'e_acc1_A.bin', bin);
  const ref = calibJson(['exercise', 'recording', EXERCISE, coursePath('e_acc1_A.bin'), paramsPath]);
  assert.equal(ref.accepted, true);
  const shown = await findings(page);
  assert.deepEqual(Object.keys(shown), ref.findings.map((f) => f.rule));
  for (const f of ref.findings) {
    const row = shown[f.rule];
    assert.equal(row.passed, true, `${f.rule}: ${row.verdict}`);
    assert.equal(row.verdict, '✓ passed');
    assert.equal(row.rule, f.name.en);
    // The measured number and the limit as calib measures them, to the digits printed.
    assert.equal(parseFloat(row.measured), Number(f.measured.toPrecision(4)), `${f.rule} measured: ${row.measured}`);
    assert.equal(parseFloat(row.limit.replace(/^[≥≤=] /, '')), Number(f.limit.toPrecision(4)), `${f.rule} limit: ${row.limit}`);
  }
  assert.equal(shown.points.measured, '10');
  assert.equal(shown.distinct.limit, '≥ 3 °');
  assert.equal(shown.stillness.limit, '≤ 0.049 m/s²');
  assert.equal(await text(page, '#ex-recording-verdict'), 'Recording accepted: 7 of 7 rules passed.');
  // The hash shown is the file's SHA-256.
  const sha = createHash('sha256').update(bin).digest('hex');
  assert.equal(await text(page, '#ex-sha256 code'), sha);
  assert.equal(ref.sha256, sha);
  assert.match(await text(page, '#ex-sha256'), /SHA-256 of e_acc1_A\.bin/);
  // The right answers: calib's fit of the same file with the same .params.
  const fit = calibJson(['fit', 'acc', coursePath('e_acc1_A.bin'), '--params', paramsPath]);
  const answers = {
    K_x: fit.report.scale[0].toFixed(6), K_y: fit.report.scale[1].toFixed(6), K_z: fit.report.scale[2].toFixed(6),
    b_x: fit.report.bias[0].toFixed(6), b_y: fit.report.bias[1].toFixed(6), b_z: fit.report.bias[2].toFixed(6),
    cost_after: fit.report.cost_after.toExponential(4),
  };
  for (const [name, value] of Object.entries(answers)) await page.fill(`#exercise input[name="${name}"]`, value);
  await page.click('#ex-check');
  await page.waitForSelector('#ex-score');
  assert.equal(await text(page, '#ex-score'), '7 of 7 correct.');
  const verdicts = await page.$$eval('#exercise .answers output.verdict', (os) => os.map((o) => o.classList.contains('correct')));
  assert.deepEqual(verdicts, Array(7).fill(true));
  // The result names the graded file by its hash, with the recording's verdict.
  const res = JSON.parse((await download(page, () => page.click('#ex-download-result'))).bytes.toString('utf8'));
  assert.deepEqual([res.exercise, res.student, res.score, res.total, res.file, res.sha256], ['acc-recording', STUDENT, 7, 7, 'e_acc1_A.bin', sha]);
  assert.deepEqual([res.recording.accepted, res.recording.passed, res.recording.total, res.recording.reason], [true, 7, 7, null]);
});

labTest('#2 a recording with one pose missing is graded down with the reason, in English and Chinese', needs('e_acc1_A.bin'), async () => {
  const { page } = lab;
  const bin = Buffer.from(courseFile('e_acc1_A.bin'));
  const records = pointRecords(bin);
  assert.equal(records.length, 10);
  const at = 16 + records[8] * 24;
  bin.fill(0, at + 12, at + 24);
  const missing = join(tempDir(), 'e_acc1_A-9.bin');
  writeFileSync(missing, bin);
  const ref = calibJson(['exercise', 'recording', EXERCISE, missing, paramsPath]);
  const reason = ref.findings.find((f) => f.rule === 'points').note;
  await openExercise(page, 'en');
  await giveFiles(page, 'e_acc1_A-9.bin', bin);
  const shown = await findings(page);
  assert.equal(shown.points.passed, false);
  assert.equal(shown.points.measured, '9');
  assert.equal(shown.points.limit, '= 10');
  assert.equal(shown.points.verdict, '✗ failed');
  assert.ok(Object.entries(shown).every(([rule, f]) => f.passed === (rule !== 'points')), JSON.stringify(shown));
  assert.equal(await text(page, '#ex-recording-verdict'), 'Recording graded down: 6 of 7 rules passed.');
  const li = await text(page, '#ex-recording-reasons li[data-code="recording.points_missing"]');
  assert.equal(li, `2. ${reason.en}`);
  assert.match(li, /only 9 feature points \(rows 4–6\) where the logger keeps 10, one per pose: 1 pose\(s\) missing/);
  assert.equal(await text(page, '#ex-sha256 code'), createHash('sha256').update(bin).digest('hex'));
  // In Chinese: the same rule, its reason, the verdict.
  await page.click('#lang-toggle');
  await page.waitForFunction(() => /不合格/.test(document.getElementById('ex-recording-verdict')?.textContent ?? ''));
  assert.equal(await text(page, '#ex-recording-reasons li'), `2. ${reason.zh}`);
  assert.match(await text(page, '#ex-recording-reasons li'), /只有 9 个特征点/);
  assert.equal((await findings(page)).points.verdict, '✗ 未通过');
  assert.equal((await findings(page)).points.rule, ref.findings[1].name.zh);
  assert.equal(await text(page, '#ex-recording-verdict'), '记录不合格：7 条规则中通过 6 条。');
  // The answers are still checked, against the lab's fit of that file.
  await page.fill('#exercise input[name="K_x"]', '1');
  await page.click('#ex-check');
  await page.waitForSelector('#ex-score');
  const res = JSON.parse((await download(page, () => page.click('#ex-download-result'))).bytes.toString('utf8'));
  assert.equal(res.recording.accepted, false);
  assert.equal(res.recording.reason.code, 'recording.points_missing');
});

labTest('#3 a cut recording is refused with a clear error', needs('e_acc1_A.bin'), async () => {
  const { page } = lab;
  await openExercise(page, 'en');
  const bin = courseFile('e_acc1_A.bin');
  await dropFile(page, '#ex-own', 'cut.bin', bin.subarray(0, bin.length - 7));
  await page.waitForSelector('#ex-msg[data-code="exercise.truncated_recording"]', { timeout: 60000 });
  assert.match(await text(page, '#ex-msg'), /the recording ends inside a record \(at byte 440464, 17 of its 24 bytes\)/);
});

labTest("#4 the capture of tab 4 is taken as the student's recording", async () => {
  const session = simulatedSession('acc');
  const context = await pixhawkContext(lab, session.stream, { chunk: 4096, delayMs: 8, vendor: 0x26ac });
  const page = lab.watch(await context.newPage(), 'live');
  lab.shot = page;
  try {
    await openExercise(page, 'en');
    // Nothing captured yet: the panel says where to capture.
    await page.click('#ex-own-live');
    assert.match(await text(page, '#ex-own-no-capture'), /Tab 4 holds no capture of this experiment’s sensor yet/);
    await openLive(page);
    await page.waitForFunction(() => !document.getElementById('live-connect').disabled, null, { timeout: 15000 });
    await page.click('#live-connect');
    // Done: the capture goes to tab 1 by itself.
    await page.waitForFunction(() => document.getElementById('tab-acc').getAttribute('aria-selected') === 'true', null, { timeout: 90000 });
    const name = await page.$eval('#name-acc', (o) => o.value);
    await page.click('#ex-own-live');
    await page.waitForSelector('#ex-recording', { timeout: 60000 });
    const cal = truthCal(session.truth, 'acc').names;
    const params = Object.entries(cal).map(([k, v]) => `1\t1\t${k}\t${v}\t9`).join('\n');
    await setFile(page, '#ex-own-params', 'board.params', Buffer.from(params));
    await page.waitForSelector('#ex-recording tr[data-rule="params"].pass', { timeout: 60000 });
    const shown = await findings(page);
    assert.deepEqual(Object.entries(shown).filter(([, f]) => !f.passed).map(([rule]) => rule), [], JSON.stringify(shown));
    assert.equal(shown.points.measured, '10');
    assert.equal(await text(page, '#ex-recording-verdict'), 'Recording accepted: 7 of 7 rules passed.');
    assert.match(await text(page, '#ex-sha256'), new RegExp(`SHA-256 of ${name.replace(/\./g, '\\.')}`));
  } finally {
    lab.shot = null;
    await page.close();
  }
});

pageChecksTest();
