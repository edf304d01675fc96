// Exercises written on the page (?write): acc-basic typed into the form downloads as the
// bytes of web/exercises/acc-basic.json, which `calib exercise check` accepts as its
// canonical text; a bad value is named by its field path beside the input, in English and
// Chinese; the draft survives a reload; the preview is the student's panel with the
// student's own data; a student page opened on a written file (?exercise=URL) checks the
// answers as `calib exercise grade` does; a course file with its CAL values and an
// exercise's own mistake are written as calib writes them; ?write=acc-g starts from a
// built-in exercise.

import { after, before } from 'node:test';
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { ACC_CAL, assert, artifact, calibJson, calibRun, download, labTest, openLab, pageChecksTest, root, tempDir, text, waitReady } from './helpers.mjs';

const STUDENT = '2024001';
const builtIn = (id) => readFileSync(join(root, `web/exercises/${id}.json`));
const ACC = builtIn('acc-basic');
const spec = JSON.parse(ACC.toString('utf8'));
// Files the test server serves beside the page once the form has written them.
const extra = {};

let lab;
before(async () => {
  lab = await openLab({ visit: false, extra });
});
after(async () => {
  await lab?.close();
});

async function openForm(page, query = 'write') {
  await page.goto(`${lab.url}?${query}`);
  await waitReady(page);
  await page.waitForFunction(() => document.documentElement.dataset.exerciseForm === 'ready', null, { timeout: 60000 });
}

const valid = (page) => page.$eval('#write', (w) => w.dataset.valid === '1');

/** `calib exercise check FILE` and `--print`: {status, said, printed}. */
function calibCheck(path) {
  const r = calibRun(['exercise', 'check', path]);
  return { status: r.status, said: r.stdout + r.stderr, printed: calibRun(['exercise', 'check', path, '--print']).stdout };
}

/** The problem shown beside a field: {field, code, text, invalid: the input's aria-invalid, beside: same row}. */
function problem(page, input) {
  return page.evaluate((input) => {
    const e = document.getElementById('wf-error');
    const c = document.getElementById(input);
    return e && { field: e.dataset.field, code: e.dataset.code, en: e.querySelector('[lang="en"]').textContent, zh: e.querySelector('[lang="zh-CN"]').textContent, invalid: c.getAttribute('aria-invalid'), beside: e.parentElement === c.parentElement || e.parentElement.contains(c) };
  }, input);
}

labTest('#1 acc-basic typed into the form downloads as web/exercises/acc-basic.json, which calib exercise check accepts', async () => {
  const { page } = lab;
  await openForm(page);
  assert.equal(await text(page, '#wf-title'), 'Write an exercise');
  assert.equal(await page.inputValue('#wf-id'), '', 'a first visit starts from an empty exercise');
  await page.fill('#wf-id', spec.id);
  for (const key of ['title', 'statement']) for (const l of ['en', 'zh']) await page.fill(`#wf-${key}-${l}`, spec[key][l]);
  await page.selectOption('#wf-experiment', spec.experiment);
  assert.equal(await page.inputValue('#wf-source'), 'simulator');
  assert.equal((await problem(page, 'wf-id'))?.field, 'quantities', 'no quantity yet: the list is named');
  for (const [i, q] of spec.quantities.entries()) {
    await page.click('#wf-q-add');
    if (i === 0) {
      // The quantities offered are the experiment's own.
      const offered = await page.$$eval('#wf-q-0-name option', (os) => os.map((o) => o.value));
      assert.deepEqual(offered, ['K_x', 'K_y', 'K_z', 'b_x', 'b_y', 'b_z', 'cost_before', 'cost_after']);
      assert.equal((await problem(page, 'wf-q-0-tolerance'))?.field, 'quantities[0].tolerance', 'a tolerance is needed');
    }
    await page.selectOption(`#wf-q-${i}-name`, q.name);
    await page.fill(`#wf-q-${i}-tolerance`, String(q.tolerance));
  }
  for (const [i, h] of spec.hints.entries()) {
    await page.click('#wf-hint-add');
    assert.equal((await problem(page, `wf-hint-${i}-en`))?.field, `hints[${i}].en`);
    await page.fill(`#wf-hint-${i}-en`, h.en);
    await page.fill(`#wf-hint-${i}-zh`, h.zh);
  }
  assert.ok(await valid(page), 'the exercise is valid');
  assert.equal(await text(page, '#wf-status'), 'A valid exercise: calib exercise check accepts this file.');
  assert.equal(await page.$('#wf-error'), null);
  assert.equal(await page.textContent('#wf-text'), ACC.toString('utf8'), 'the file shown is the built-in text');
  const dl = await download(page, () => page.click('#wf-download'));
  assert.equal(dl.name, 'acc-basic.json');
  assert.ok(dl.bytes.equals(ACC), `the downloaded bytes (${dl.bytes.length}) are web/exercises/acc-basic.json's (${ACC.length})`);
  const c = calibCheck(dl.path);
  assert.equal(c.status, 0, c.said);
  assert.match(c.said, /^acc-basic: a valid exercise of acc-basic .*\nits text is the canonical layout\n$/);
  assert.equal(c.printed, ACC.toString('utf8'), 'calib exercise check --print writes the same bytes');
});

labTest('#2 a bad value is named by its field beside the input, in English and Chinese; the experiment chooses the quantities', async () => {
  const { page } = lab;
  await page.fill('#wf-q-0-tolerance', '-0.002');
  let p = await problem(page, 'wf-q-0-tolerance');
  assert.deepEqual([p.field, p.code, p.invalid, p.beside], ['quantities[0].tolerance', 'exercise.bad_value', 'true', true]);
  assert.equal(p.en, 'the exercise\'s field "quantities[0].tolerance" is invalid: -0.002 is not a tolerance; it must be a positive number in the quantity\'s unit');
  assert.equal(p.zh, '练习文件的字段“quantities[0].tolerance”无效：-0.002 不是有效的容差；应为正数，单位与该量相同');
  assert.equal(await page.$eval('#wf-download', (b) => b.disabled), true, 'nothing to download');
  assert.equal(await page.$eval('#wf-problem', (e) => e.dataset.field), 'quantities[0].tolerance', 'the status names it too');
  // In Chinese the page says so, and the problem is still in both languages.
  await page.click('#lang-toggle');
  await page.waitForFunction(() => document.getElementById('wf-title').textContent === '编写练习');
  assert.match(await text(page, '#wf-status'), /^还不是有效的练习：/);
  p = await problem(page, 'wf-q-0-tolerance');
  assert.deepEqual([p.field, p.invalid], ['quantities[0].tolerance', 'true']);
  assert.match(p.en, /quantities\[0\]\.tolerance/);
  assert.match(p.zh, /字段“quantities\[0\]\.tolerance”无效/);
  await page.click('#lang-toggle');
  await page.waitForFunction(() => document.getElementById('wf-title').textContent === 'Write an exercise');
  // Text where a number belongs.
  await page.fill('#wf-q-0-tolerance', '0.002');
  await page.fill('#wf-q-3-tolerance', '0,005');
  p = await problem(page, 'wf-q-3-tolerance');
  assert.deepEqual([p.field, p.code], ['quantities[3].tolerance', 'exercise.wrong_type']);
  assert.match(p.en, /must be a number, not text/);
  await page.fill('#wf-q-3-tolerance', '0.005');
  assert.ok(await valid(page));
  assert.equal(await page.$('#wf-error'), null);
  assert.equal(await page.$eval('#wf-q-0-tolerance', (i) => i.getAttribute('aria-invalid')), null, 'no longer marked');
  // Another experiment offers its own quantities; one it does not have is named.
  await page.selectOption('#wf-experiment', 'gyro-basic');
  assert.deepEqual(await page.$$eval('#wf-q-1-name option', (os) => os.map((o) => o.value)), ['K_y', 'bg_x', 'bg_y', 'bg_z', 'Kg_x', 'Kg_y', 'Kg_z']);
  p = await problem(page, 'wf-q-0-name');
  assert.deepEqual([p.field, p.invalid], ['quantities[0].name', 'true']);
  assert.match(p.en, /"K_x" is not a quantity of the gyro-basic experiment/);
  await page.selectOption('#wf-experiment', 'acc-basic');
  assert.ok(await valid(page));
  // An angle asks for its record.
  await page.selectOption('#wf-experiment', 'acc-g');
  await page.selectOption('#wf-q-6-name', 'pitch');
  assert.equal((await problem(page, 'wf-q-6-record'))?.field, 'quantities[6].record');
  await page.fill('#wf-q-6-record', '7251');
  assert.ok(await valid(page));
  await page.selectOption('#wf-q-6-name', 'cost_after');
  await page.selectOption('#wf-experiment', 'acc-basic');
  assert.equal(await page.textContent('#wf-text'), ACC.toString('utf8'), 'back to the built-in text');
});

labTest('#3 the draft survives a reload', async () => {
  const { page } = lab;
  await page.fill('#wf-student', STUDENT);
  await page.reload();
  await page.waitForFunction(() => document.documentElement.dataset.exerciseForm === 'ready', null, { timeout: 60000 });
  assert.equal(await page.inputValue('#wf-id'), 'acc-basic');
  assert.equal(await page.inputValue('#wf-statement-zh'), spec.statement.zh);
  assert.equal(await page.inputValue('#wf-q-6-name'), 'cost_after');
  assert.equal(await page.inputValue('#wf-q-6-tolerance'), '0.000003');
  assert.equal(await page.inputValue('#wf-hint-1-zh'), spec.hints[1].zh);
  assert.equal(await page.inputValue('#wf-student'), STUDENT);
  assert.ok(await valid(page));
  const dl = await download(page, () => page.click('#wf-download'));
  assert.ok(dl.bytes.equals(ACC), 'the same bytes after the reload');
});

/** `calib exercise data` and `calib fit acc` for the student: the right answers, as typed. */
function rightAnswers(exercise) {
  const out = join(tempDir(), `${STUDENT}.bin`);
  const r = calibRun(['exercise', 'data', exercise, '--student', STUDENT, '--out', out]);
  assert.equal(r.status, 0, r.stderr);
  const fit = calibJson(['fit', 'acc', out, '--params', out.replace(/\.bin$/, '.params')]).report;
  const answers = { cost_after: fit.cost_after.toExponential(4) };
  for (let i = 0; i < 3; i++) Object.assign(answers, { [`K_${'xyz'[i]}`]: fit.scale[i].toFixed(6), [`b_${'xyz'[i]}`]: fit.bias[i].toFixed(6) });
  return { answers, bin: readFileSync(out) };
}

labTest('#4 the preview is the student\'s panel with that student\'s own data, and follows each valid change', async () => {
  const { page } = lab;
  await page.click('#wf-preview');
  await page.waitForFunction((s) => document.getElementById('write').dataset.previewed === s && document.querySelector('#exercise .answers'), STUDENT, { timeout: 60000 });
  assert.equal(await text(page, '#ex-title'), spec.title.en);
  assert.equal(await text(page, '#exercise .statement'), spec.statement.en);
  assert.deepEqual(await page.$$eval('#exercise .answers input', (is) => is.map((i) => i.name)), spec.quantities.map((q) => q.name));
  const bin = await download(page, () => page.click('#ex-download-bin'));
  assert.ok(bin.bytes.equals(rightAnswers('acc-basic').bin), "the preview's data are calib exercise data's for the student");
  await page.fill('#wf-title-en', 'Week 7: calibrate your accelerometer');
  await page.waitForFunction(() => document.getElementById('ex-title').textContent === 'Week 7: calibrate your accelerometer', null, { timeout: 15000 });
  await page.fill('#wf-title-en', spec.title.en);
});

labTest('#5 a student page opened on a written file checks the answers as calib exercise grade does', async () => {
  const { page } = lab;
  // Another exercise of the same content: its own id, so its own students' data.
  await page.fill('#wf-id', 'week7-acc');
  assert.ok(await valid(page));
  const dl = await download(page, () => page.click('#wf-download'));
  assert.equal(dl.name, 'week7-acc.json');
  assert.equal(dl.bytes.toString('utf8'), ACC.toString('utf8').replace('"id": "acc-basic"', '"id": "week7-acc"'));
  assert.equal(calibCheck(dl.path).status, 0);
  extra['/course/week7-acc.json'] = dl.bytes;
  const student = lab.watch(await lab.context.newPage(), 'student');
  try {
    await student.goto(`${lab.url}?exercise=course/week7-acc.json&student=${STUDENT}`);
    await waitReady(student);
    await student.waitForFunction(() => document.documentElement.dataset.exercise === 'ready', null, { timeout: 60000 });
    assert.equal(await text(student, '#ex-title'), spec.title.en);
    assert.equal(await text(student, '#exercise .statement'), spec.statement.en);
    const { answers, bin } = rightAnswers(dl.path);
    assert.ok(!bin.equals(rightAnswers('acc-basic').bin), 'the written exercise gives the student other data than acc-basic');
    const given = { ...answers, b_y: String(-Number(answers.b_y)) };
    for (const [name, value] of Object.entries(given)) await student.fill(`#exercise input[name="${name}"]`, value);
    await student.click('#ex-check');
    await student.waitForSelector('#ex-score');
    assert.equal(await text(student, '#ex-score'), '6 of 7 correct.');
    const shown = await student.$$eval('#exercise .answers output.verdict', (os) => Object.fromEntries(os.map((o) => [o.dataset.q, [o.classList.contains('correct'), o.dataset.cause ?? null]])));
    const csv = artifact('exercise-form-answers.csv', `student,${Object.keys(given).join(',')}\n${STUDENT},${Object.values(given).join(',')}\n`);
    const [graded] = calibJson(['exercise', 'grade', dl.path, csv]).students;
    assert.equal(graded.score, 6);
    for (const a of graded.answers) assert.deepEqual([a.correct, a.cause], shown[a.quantity], a.quantity);
    assert.deepEqual(shown.b_y, [false, 'sign']);
  } finally {
    await student.close();
  }
});

labTest('#6 a course file with its CAL values, PX4\'s convention, an own mistake and an origin: written as calib writes them', async () => {
  const { page } = lab;
  await page.selectOption('#wf-source', 'course');
  assert.equal((await problem(page, 'wf-file'))?.field, 'data.file');
  await page.fill('#wf-file', 'e_acc1_A.bin');
  for (const [i, [name, value]] of Object.entries(ACC_CAL).entries()) {
    await page.click('#wf-cal-add');
    await page.fill(`#wf-cal-${i}-name`, name);
    await page.fill(`#wf-cal-${i}-value`, value);
  }
  await page.fill('#wf-cal-0-name', 'ACC0_XOFF');
  assert.equal((await problem(page, 'wf-cal-0-value'))?.field, 'data.cal.ACC0_XOFF');
  await page.fill('#wf-cal-0-name', 'CAL_ACC0_XOFF');
  await page.selectOption('#wf-undo', 'px4');
  await page.click('#wf-m-add');
  await page.fill('#wf-m-0-id', 'g_ten');
  await page.fill('#wf-m-0-en', 'this is the fit to g = 10');
  await page.fill('#wf-m-0-zh', '这是以 g = 10 拟合的结果');
  await page.selectOption('#wf-m-0-rule', 'g');
  await page.fill('#wf-m-0-value', '10');
  await page.fill('#wf-m-0-quantities', 'K_x K_y pitch');
  const p = await problem(page, 'wf-m-0-quantities');
  assert.deepEqual([p.field, p.invalid], ['mistakes[0].quantities[2]', 'true']);
  await page.fill('#wf-m-0-quantities', 'K_x K_y K_z');
  await page.fill('#wf-origin', 'https://course.example.edu');
  assert.ok(await valid(page), await text(page, '#wf-status'));
  const dl = await download(page, () => page.click('#wf-download'));
  const c = calibCheck(dl.path);
  assert.equal(c.status, 0, c.said);
  assert.match(c.said, /its text is the canonical layout/);
  assert.equal(c.printed, dl.bytes.toString('utf8'));
  const file = JSON.parse(dl.bytes.toString('utf8'));
  assert.deepEqual(file.data, { source: 'course', file: 'e_acc1_A.bin', cal: Object.fromEntries(Object.entries(ACC_CAL).map(([k, v]) => [k, Number(v)])) });
  assert.deepEqual([file.undo, file.origin, file.mistakes], ['px4', 'https://course.example.edu', [{ id: 'g_ten', text: { en: 'this is the fit to g = 10', zh: '这是以 g = 10 拟合的结果' }, g: 10, quantities: ['K_x', 'K_y', 'K_z'] }]]);
});

labTest('#7 ?write=acc-g starts from the built-in exercise, and the address becomes ?write', async () => {
  const context = await lab.newContext();
  const page = lab.watch(await context.newPage(), 'from');
  try {
    await openForm(page, 'write=acc-g');
    assert.equal(new URL(page.url()).search, '?write=');
    assert.equal(await page.inputValue('#wf-q-12-name'), 'pitch');
    assert.equal(await page.inputValue('#wf-q-12-record'), '7251');
    assert.ok(await valid(page));
    const dl = await download(page, () => page.click('#wf-download'));
    assert.ok(dl.bytes.equals(builtIn('acc-g')), 'the same bytes as the built-in file');
    await page.fill('#wf-q-12-record', '0');
    assert.equal((await problem(page, 'wf-q-12-record'))?.field, 'quantities[12].record');
    await page.reload();
    await page.waitForFunction(() => document.documentElement.dataset.exerciseForm === 'ready', null, { timeout: 60000 });
    assert.equal(await page.inputValue('#wf-q-12-record'), '0', 'the reload keeps the edit');
  } finally {
    await page.close();
  }
});

pageChecksTest();
