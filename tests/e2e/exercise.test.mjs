// Exercises for a course website: ?exercise=…&student=… opens the task; the student's data
// downloaded are `calib exercise data`'s bytes; loaded into the tab they fit as `calib fit`
// fits them; the answers are checked as `calib exercise grade` checks them (right ones and
// each named mistake), in both languages; a framing course page receives the result by
// postMessage at the exercise's origin; a bad exercise file is named by its field; the
// exercise opens offline once it was opened online; and gyro-basic's session goes to tab 5.

import { after, before } from 'node:test';
import { readFileSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import {
  assert, artifact, course as courseFile, calibJson, courseDataTest, needs, setFile, calibRun, download, labTest, openLab, printed, serve, tempDir, text, waitFit, waitReady,
  pageChecksTest, root,
} from './helpers.mjs';

const STUDENT = '2024001';
// The framing course page (another origin: its own server) and the exercises it names.
let course;
const frameOrigin = () => course.url.replace(/\/$/, '');
const builtIn = JSON.parse(readFileSync(join(root, 'web/exercises/acc-basic.json'), 'utf8'));

let lab;
let framedPath;
before(async () => {
  // The course's page frames the lab; its origin is the one the exercise names.
  course = await serve(tempDir(), {
    '/frame.html':
      '<!doctype html><meta charset="utf-8"><title>course</title><link rel="icon" href="data:,"><script src="frame.js"></script><iframe id="lab" width="1200" height="900" allow="serial"></iframe>',
    '/frame.js':
      "window.received = []; addEventListener('message', (e) => window.received.push({ origin: e.origin, data: e.data })); addEventListener('DOMContentLoaded', () => { document.getElementById('lab').src = new URLSearchParams(location.search).get('lab'); });",
  });
  const framed = { ...builtIn, id: 'framed', origin: frameOrigin() };
  framedPath = join(tempDir(), 'framed.json');
  writeFileSync(framedPath, JSON.stringify(framed));
  const courseEx = { ...builtIn, id: 'course-acc', data: { source: 'course', file: 'e_acc1_A.bin', cal: { CAL_ACC0_XOFF: -0.006, CAL_ACC0_YOFF: -0.265, CAL_ACC0_ZOFF: -0.136, CAL_ACC0_XSCALE: 0.992, CAL_ACC0_YSCALE: 0.999, CAL_ACC0_ZSCALE: 0.994 } } };
  const bad = { ...builtIn, quantities: [builtIn.quantities[0], { name: 'b_x', tolerance: 'small' }] };
  lab = await openLab({
    visit: false,
    extra: { '/course/course-acc.json': JSON.stringify(courseEx), '/course/framed.json': JSON.stringify(framed), '/course/bad.json': JSON.stringify(bad), '/course/broken.json': '{"id": "x",' },
  });
});
after(async () => {
  await lab?.close();
  await course?.close();
});

courseDataTest();

async function openExercise(page, query) {
  await page.goto(`${lab.url}?${query}`);
  await waitReady(page);
  await page.waitForFunction(() => document.documentElement.dataset.exercise === 'ready', null, { timeout: 60000 });
}

/** `calib exercise data` for the student: {bin, params} bytes and paths. */
function calibData(exercise, student) {
  const out = join(tempDir(), `${exercise.replace(/\W/g, '_')}-${student}.bin`);
  const r = calibRun(['exercise', 'data', exercise, '--student', student, '--out', out]);
  assert.equal(r.status, 0, r.stderr);
  return { bin: readFileSync(out), params: readFileSync(out.replace(/\.bin$/, '.params')), binPath: out, paramsPath: out.replace(/\.bin$/, '.params') };
}

/** The verdicts the page shows: {quantity: {correct, cause, text}}. */
function verdicts(page) {
  return page.$$eval('#exercise .answers output.verdict', (os) =>
    Object.fromEntries(os.map((o) => [o.dataset.q, { correct: o.classList.contains('correct'), cause: o.dataset.cause ?? null, text: o.textContent }])),
  );
}

labTest('#1 the task opens with the student id, and its data are calib exercise data byte for byte', async () => {
  const { page } = lab;
  await openExercise(page, `exercise=acc-basic&student=${STUDENT}`);
  assert.match(await text(page, '#ex-title'), /Basic experiment: calibrate your accelerometer/);
  assert.match(await text(page, '#exercise .statement'), /fit h = K \(x \+ b\)/);
  const names = await page.$$eval('#exercise .answers input', (is) => is.map((i) => i.name));
  assert.deepEqual(names, builtIn.quantities.map((q) => q.name), 'the inputs are named after the quantities');
  const ref = calibData('acc-basic', STUDENT);
  const bin = await download(page, () => page.click('#ex-download-bin'));
  assert.equal(bin.name, `acc-basic-${STUDENT}.bin`);
  assert.ok(bin.bytes.equals(ref.bin), `the page's .bin (${bin.bytes.length} bytes) is calib exercise data's (${ref.bin.length})`);
  const params = await download(page, () => page.click('#ex-download-params'));
  assert.ok(params.bytes.equals(ref.params), "the page's .params is calib exercise data's");
});

labTest('#2 loaded into tab 1 with its CAL values, the data fit as calib fit fits them', async () => {
  const { page } = lab;
  await openExercise(page, `exercise=acc-basic&student=${STUDENT}`);
  const ref = calibData('acc-basic', STUDENT);
  const fit = calibJson(['fit', 'acc', ref.binPath, '--params', ref.paramsPath]);
  await page.click('#ex-load');
  await waitFit(page, 'acc', `acc-basic-${STUDENT}.bin`);
  for (let i = 0; i < 3; i++) {
    printed(await text(page, `#res-acc [data-q="K${i}"]`), fit.report.scale[i], `K${i}`);
    printed(await text(page, `#res-acc [data-q="b${i}"]`), fit.report.bias[i], `b${i}`);
  }
  assert.match(await text(page, '#cal-from-acc'), new RegExp(`acc-basic-${STUDENT}\\.params`));
});

labTest('#3 right answers pass and each named mistake is recognised, as calib exercise grade says', async () => {
  const { page } = lab;
  await openExercise(page, `exercise=acc-basic&student=${STUDENT}`);
  const ref = calibData('acc-basic', STUDENT);
  const right = calibJson(['fit', 'acc', ref.binPath, '--params', ref.paramsPath]);
  const notUndone = calibJson(['fit', 'acc', ref.binPath]);
  const answers = {
    K_x: right.report.scale[0].toFixed(6),
    K_y: (right.report.scale[1] / 9.8).toFixed(7), // g = 1 instead of 9.8
    K_z: right.report.bias[2].toFixed(6), // b for K
    b_x: right.report.bias[0].toFixed(6),
    b_y: (-right.report.bias[1]).toFixed(6), // PX4's OFF, −b
    b_z: notUndone.report.bias[2].toFixed(6), // PX4's calibration not undone
    cost_after: right.report.cost_after.toExponential(4),
  };
  for (const [name, value] of Object.entries(answers)) await page.fill(`#exercise input[name="${name}"]`, value);
  await page.click('#ex-check');
  await page.waitForSelector('#ex-score');
  const shown = await verdicts(page);
  const want = { K_x: null, K_y: 'g_one', K_z: 'swapped', b_x: null, b_y: 'sign', b_z: 'not_undone', cost_after: null };
  for (const [q, cause] of Object.entries(want)) {
    assert.equal(shown[q].correct, cause === null, `${q}: ${shown[q].text}`);
    assert.equal(shown[q].cause, cause, `${q}: ${shown[q].text}`);
  }
  assert.match(shown.b_y.text, /opposite sign.*PX4's CAL_\*OFF is −b/);
  assert.equal(await text(page, '#ex-score'), '3 of 7 correct.');
  // calib exercise grade on the same answers: the same verdicts.
  const csv = artifact('exercise-answers.csv', `student,${Object.keys(answers).join(',')}\n${STUDENT},${Object.values(answers).join(',')}\n`);
  const [graded] = calibJson(['exercise', 'grade', 'acc-basic', csv]).students;
  assert.equal(graded.score, 3);
  for (const a of graded.answers) assert.deepEqual([a.correct, a.cause], [shown[a.quantity].correct, shown[a.quantity].cause], a.quantity);
  // The result downloaded: exercise, student, answers, verdicts.
  const res = JSON.parse((await download(page, () => page.click('#ex-download-result'))).bytes.toString('utf8'));
  assert.deepEqual([res.exercise, res.student, res.score, res.total], ['acc-basic', STUDENT, 3, 7]);
  assert.deepEqual(res.answers, answers);
  assert.deepEqual(res.verdicts.map((v) => v.cause), Object.values(want));
  // The built-in exercise names no course site: nothing is sent.
  assert.match(await text(page, '#ex-sent'), /names no course site/);
});

labTest('#4 in Chinese: the task, the verdicts and the score', async () => {
  const { page } = lab;
  await openExercise(page, `exercise=mag-design&student=${STUDENT}&lang=zh`);
  assert.match(await text(page, '#ex-title'), /标定你的磁力计/);
  const ref = calibData('mag-design', STUDENT);
  const fit = calibJson(['fit', 'mag', ref.binPath, '--params', ref.paramsPath]);
  await page.fill('#exercise input[name="b_x"]', fit.report.bias[0].toFixed(6));
  await page.fill('#exercise input[name="b_y"]', fit.bias_gauss[1].toFixed(6)); // gauss, not normalised
  await page.click('#ex-check');
  await page.waitForSelector('#ex-score');
  const shown = await verdicts(page);
  assert.equal(shown.b_x.correct, true, shown.b_x.text);
  assert.equal(shown.b_y.cause, 'gauss');
  assert.match(shown.b_y.text, /错误.*高斯.*归一化/);
  assert.match(shown.K_x.text, /未作答/);
  assert.match(await text(page, '#ex-score'), /8 个答案中 1 个正确/);
  // Switching the language keeps the answers and says the same in English.
  await page.click('#lang-toggle');
  await page.waitForFunction(() => /Design experiment/.test(document.getElementById('ex-title').textContent));
  assert.equal(await page.inputValue('#exercise input[name="b_x"]'), fit.report.bias[0].toFixed(6));
  assert.match((await verdicts(page)).b_y.text, /b in gauss/);
});

labTest('#5 a framing course page receives the result by postMessage at the origin the exercise names', async () => {
  const page = lab.watch(await lab.context.newPage(), 'frame');
  try {
    const labUrl = `${lab.url}?exercise=course/framed.json&student=${STUDENT}`;
    await page.goto(`${course.url}frame.html?lab=${encodeURIComponent(labUrl)}`);
    const frame = await (await page.waitForSelector('#lab')).contentFrame();
    await frame.waitForFunction(() => document.documentElement.dataset.exercise === 'ready', null, { timeout: 60000 });
    const ref = calibData(framedPath, STUDENT);
    const fit = calibJson(['fit', 'acc', ref.binPath, '--params', ref.paramsPath]);
    await frame.fill('#exercise input[name="K_x"]', fit.report.scale[0].toFixed(6));
    await frame.fill('#exercise input[name="b_x"]', fit.report.bias[0].toFixed(6));
    await frame.click('#ex-check');
    await page.waitForFunction(() => window.received.length > 0, null, { timeout: 15000 });
    const [msg] = await page.evaluate(() => window.received);
    assert.equal(msg.origin, lab.url.replace(/\/$/, ''), 'sent by the lab');
    assert.equal(msg.data.type, 'imucal-exercise-result');
    assert.deepEqual([msg.data.exercise, msg.data.student, msg.data.score, msg.data.total], ['framed', STUDENT, 2, 7]);
    assert.equal(msg.data.verdicts.find((v) => v.quantity === 'K_x').correct, true);
    assert.match(await frame.textContent('#ex-sent'), new RegExp(`sent to the course site \\(${frameOrigin().replace(/[.:/]/g, '\\$&')}\\)`));
    // An exercise that names no origin sends nothing to the page that frames it.
    await page.evaluate(() => { window.received = []; });
    await page.goto(`${course.url}frame.html?lab=${encodeURIComponent(`${lab.url}?exercise=acc-basic&student=${STUDENT}&lang=en`)}`);
    const frame2 = await (await page.waitForSelector('#lab')).contentFrame();
    await frame2.waitForFunction(() => document.documentElement.dataset.exercise === 'ready', null, { timeout: 60000 });
    await frame2.fill('#exercise input[name="K_x"]', fit.report.scale[0].toFixed(6));
    await frame2.click('#ex-check');
    await frame2.waitForSelector('#ex-sent');
    assert.match(await frame2.textContent('#ex-sent'), /names no course site/);
    // A marker posted after the check arrives after anything the check posted (one source, in order).
    await frame2.evaluate(() => window.parent.postMessage('marker', '*'));
    await page.waitForFunction(() => window.received.some((m) => m.data === 'marker'), null, { timeout: 15000 });
    assert.deepEqual(await page.evaluate(() => window.received.map((m) => m.data)), ['marker'], 'nothing but the marker was posted');
  } finally {
    await page.close();
  }
});

labTest('#6 a malformed exercise is named by its field, in both languages', async () => {
  const { page } = lab;
  await openExercise(page, 'exercise=course/bad.json&student=1&lang=en');
  assert.equal(await page.$eval('#ex-msg', (e) => e.dataset.code), 'exercise.wrong_type');
  assert.match(await text(page, '#ex-msg'), /field "quantities\[1\]\.tolerance" must be a number, not text/);
  await openExercise(page, 'exercise=course/bad.json&lang=zh');
  assert.match(await text(page, '#ex-msg'), /字段“quantities\[1\]\.tolerance”应为数字/);
  await openExercise(page, 'exercise=course/broken.json&lang=en');
  assert.match(await text(page, '#ex-msg'), /course\/broken\.json is not valid JSON/);
  // A missing file (its 404 is logged by the browser: a page of its own, not watched for errors).
  const other = await lab.context.newPage();
  try {
    await openExercise(other, 'exercise=course/missing.json&lang=en');
    assert.match(await text(other, '#ex-msg'), /could not be loaded \(HTTP 404\)/);
  } finally {
    await other.close();
  }
});

labTest('#7 without a student id the page asks for one; the exercise opens offline once opened online', async () => {
  const context = await lab.newContext();
  const page = lab.watch(await context.newPage(), 'offline');
  try {
    await openExercise(page, 'exercise=acc-g&lang=en');
    await page.fill('#ex-student', STUDENT);
    await page.click('#ex-start');
    await page.waitForSelector('#exercise input[name="pitch"]');
    assert.match(await text(page, '#exercise .answers'), /pitch.*at record 7251/);
    // The service worker keeps the exercise's files once it controls the page.
    await page.evaluate(() => navigator.serviceWorker.ready);
    await page.reload();
    await page.waitForFunction(() => navigator.serviceWorker.controller, null, { timeout: 30000 });
    await page.waitForFunction(() => document.documentElement.dataset.exercise === 'ready', null, { timeout: 60000 });
    await page.waitForFunction(async () => (await caches.keys()).length && (await Promise.all((await caches.keys()).map(async (k) => (await caches.open(k)).match(new URL('web/pkg-exercise/imucal_exercise_wasm_bg.wasm', location.href).href)))).some(Boolean), null, { timeout: 30000 });
    await context.setOffline(true);
    await openExercise(page, `exercise=acc-g&student=${STUDENT}`);
    assert.match(await text(page, '#ex-title'), /Analysis experiment/);
    const ref = calibData('acc-g', STUDENT);
    const bin = await download(page, () => page.click('#ex-download-bin'));
    assert.ok(bin.bytes.equals(ref.bin), 'offline, the same bytes');
  } finally {
    await context.setOffline(false);
    await page.close();
  }
});

labTest('#8 a course-file exercise: the student loads the file, and the course\'s published numbers pass', needs('e_acc1_A.bin'), async () => {
  const { page } = lab;
  await openExercise(page, `exercise=course/course-acc.json&student=${STUDENT}&lang=en`);
  assert.match(await text(page, '#exercise .ex-data'), /uses the course file e_acc1_A\.bin/);
  assert.equal(await page.$('#exercise .answers'), null, 'no answers before the file');
  await setFile(page, '#ex-course', 'e_acc1_A.bin', courseFile('e_acc1_A.bin'));
  await page.waitForSelector('#exercise .answers');
  const published = { K_x: '0.9912', K_y: '0.9974', K_z: '0.9947', b_x: '0.0168', b_y: '0.2691', b_z: '0.1253', cost_after: '0.001049' };
  for (const [name, value] of Object.entries(published)) await page.fill(`#exercise input[name="${name}"]`, value);
  await page.click('#ex-check');
  await page.waitForSelector('#ex-score');
  assert.equal(await text(page, '#ex-score'), '7 of 7 correct.');
});

labTest('#9 gyro-basic: the session loaded into tab 5 fits as calib fit gyro, and the answers read there get their verdicts', async () => {
  const { page } = lab;
  await openExercise(page, `exercise=gyro-basic&student=${STUDENT}`);
  assert.match(await text(page, '#ex-title'), /calibrate your gyroscope/);
  const labels = await page.$$eval('#exercise .answers label', (ls) => ls.map((l) => l.textContent.trim()));
  assert.deepEqual(labels.map((l) => l.split(' ')[0]), ['bg_x', 'bg_y', 'bg_z', 'Kg_x', 'Kg_y', 'Kg_z'], 'the quantities the student answers');
  assert.match(labels[0], /± 0\.0002/);
  // The data: the session's table alone, calib exercise data's bytes.
  const out = join(tempDir(), `gyro-basic-${STUDENT}.csv`);
  const r = calibRun(['exercise', 'data', 'gyro-basic', '--student', STUDENT, '--out', out]);
  assert.equal(r.status, 0, r.stderr);
  const csv = await download(page, () => page.click('#ex-download-bin'));
  assert.equal(csv.name, `gyro-basic-${STUDENT}.csv`);
  assert.ok(csv.bytes.equals(readFileSync(out)), "the page's .csv is calib exercise data's");
  assert.equal(await page.$('#ex-download-params'), null, 'a raw session has no .params to download');
  assert.match(await text(page, '#exercise .ex-data .note'), /raw readings at 100 Hz/);
  // Loaded into tab 5, it fits as calib fit gyro fits the file.
  const fit = calibJson(['fit', 'gyro', out]);
  await page.click('#ex-load');
  // Tab 5's script loads on its first opening.
  await page.waitForFunction(() => document.getElementById('panel-gyro').dataset.ready === '1', null, { timeout: 60000 });
  await waitFit(page, 'imu', `gyro-basic-${STUDENT}.csv`);
  assert.equal(await page.$eval('#tab-gyro', (b) => b.getAttribute('aria-selected')), 'true');
  const shown = {};
  for (let i = 0; i < 3; i++) {
    shown[`Kg_${'xyz'[i]}`] = await text(page, `#res-imu [data-q="gyro-K${i}"]`);
    shown[`bg_${'xyz'[i]}`] = await text(page, `#res-imu [data-q="gyro-b${i}"]`);
    printed(shown[`Kg_${'xyz'[i]}`], fit.gyro.model.scale[i], `K${i}`);
    printed(shown[`bg_${'xyz'[i]}`], fit.gyro.model.bias[i], `b${i}`);
  }
  assert.match(await text(page, '#exercise [role="status"]'), new RegExp(`Loaded into tab 5: gyro-basic-${STUDENT}\\.csv`));
  // The student types what tab 5 shows, with two of the named mistakes.
  const answers = { ...shown, bg_y: (Number(shown.bg_y) * 180 / Math.PI).toFixed(5), bg_z: String(-Number(shown.bg_z)) };
  for (const [name, value] of Object.entries(answers)) await page.fill(`#exercise input[name="${name}"]`, value);
  await page.click('#ex-check');
  await page.waitForSelector('#ex-score');
  const v = await verdicts(page);
  const want = { bg_x: null, bg_y: 'degrees', bg_z: 'sign', Kg_x: null, Kg_y: null, Kg_z: null };
  for (const [q, cause] of Object.entries(want)) {
    assert.equal(v[q].correct, cause === null, `${q}: ${v[q].text}`);
    assert.equal(v[q].cause, cause, `${q}: ${v[q].text}`);
  }
  assert.match(v.bg_x.text, /^✓ correct: .* is within 0\.0002 of the lab's fit of your data/);
  assert.match(v.bg_y.text, /^✗ wrong: .* is the bias in degrees per second: give it in rad\/s/);
  assert.match(v.bg_z.text, /opposite sign: the model is ω = T K \(x \+ b\).*CAL_GYRO0_\*OFF is −b/);
  assert.equal(await text(page, '#ex-score'), '4 of 6 correct.');
  // calib exercise grade on the same answers: the same verdicts.
  const file = artifact('exercise-gyro-answers.csv', `student,${Object.keys(answers).join(',')}\n${STUDENT},${Object.values(answers).join(',')}\n`);
  const [graded] = calibJson(['exercise', 'grade', 'gyro-basic', file]).students;
  for (const a of graded.answers) assert.deepEqual([a.correct, a.cause], [v[a.quantity].correct, v[a.quantity].cause], a.quantity);
});

pageChecksTest();
