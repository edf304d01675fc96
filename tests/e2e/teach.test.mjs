// The teacher's view of an exercise: ?teach=acc-basic grades a class's answers on the page
// (the exercise module in a worker) as `calib exercise grade --json` grades them: the same
// scores, verdicts, per-quantity counts and copies, in both languages, from the answers file
// or from the results the students downloaded; the figures drawn; the Moodle and Canvas
// files the ones `calib exercise grade --report` writes; a bad file named by its row; and a
// class of 1,000 students, split over the workers, graded as calib grades it with the main
// thread free.

import { after, before } from 'node:test';
import { readFileSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { assert, artifact, calibJson, calibRun, download, labTest, notBlank, openLab, pageChecksTest, root, tempDir, text, waitReady } from './helpers.mjs';

// acc-basic with a mistake of its own: K fitted to g = 10.
const own = {
  ...JSON.parse(readFileSync(join(root, 'web/exercises/acc-basic.json'), 'utf8')),
  id: 'own-acc',
  mistakes: [{ id: 'g_ten', text: { en: 'the fit to g = 10: fit to 9.8 m/s²', zh: '以 g = 10 拟合的结果：请以 9.8 m/s² 拟合' }, g: 10, quantities: ['K_x', 'K_y', 'K_z'] }],
};
let ownPath;
let lab;
before(async () => {
  ownPath = join(tempDir(), 'own-acc.json');
  writeFileSync(ownPath, JSON.stringify(own));
  lab = await openLab({ visit: false, extra: { '/course/own-acc.json': JSON.stringify(own) } });
});
after(async () => {
  await lab?.close();
});

const Q = ['K_x', 'K_y', 'K_z', 'b_x', 'b_y', 'b_z', 'cost_after'];
const STUDENTS = ['s1', 's2', 's3', 's4', 's5', 's6'];

/** The lab's values for each student: calib grades empty answers and says what was expected. */
function expected(students) {
  const csv = artifact('teach-empty.csv', `student,${Q.join(',')}\n${students.map((s) => `${s}${','.repeat(Q.length)}`).join('\n')}\n`);
  return Object.fromEntries(calibJson(['exercise', 'grade', 'acc-basic', csv]).students.map((s) => [s.student, Object.fromEntries(s.answers.map((a) => [a.quantity, a.expected]))]));
}

/** The class: s1 right; s2 hands in s1's answers; s3 the sign of b; s4 K fitted to g = 1; s5 nothing; s6 only K right. */
function classAnswers() {
  const e = expected(STUDENTS);
  const rows = {
    s1: e.s1,
    s2: e.s1,
    s3: { ...e.s3, b_x: -e.s3.b_x, b_y: -e.s3.b_y, b_z: -e.s3.b_z },
    s4: { ...e.s4, K_x: e.s4.K_x / 9.8, K_y: e.s4.K_y / 9.8, K_z: e.s4.K_z / 9.8 },
    s5: {},
    s6: { K_x: e.s6.K_x, K_y: e.s6.K_y, K_z: e.s6.K_z },
  };
  return rows;
}

const toCsv = (rows) => `student,${Q.join(',')}\n${Object.entries(rows).map(([s, v]) => [s, ...Q.map((q) => (v[q] == null ? '' : String(v[q])))].join(',')).join('\n')}\n`;

async function openTeach(page, query) {
  await page.goto(`${lab.url}?${query}`);
  await waitReady(page);
  await page.waitForFunction(() => document.documentElement.dataset.teach === 'ready', null, { timeout: 60000 });
}

async function graded(page, n, timeout = 120000) {
  await page.waitForFunction((n) => document.getElementById('teach')?.dataset.graded === String(n), n, { timeout, polling: 50 });
}

/** The table as a teacher reads it, page after page from the first: per student the row,
 * score, each cell's mark and cause, the copy cell. */
async function table(page) {
  const turn = async (id) => {
    const label = await page.$eval('#teach-page', (e) => e.textContent);
    await page.click(id);
    await page.waitForFunction((s) => document.getElementById('teach-page')?.textContent !== s, label);
  };
  while (!(await page.$eval('#teach-prev', (b) => b.disabled))) await turn('#teach-prev');
  const all = {};
  for (;;) {
    Object.assign(all, await tablePage(page));
    if (await page.$eval('#teach-next', (b) => b.disabled)) return all;
    await turn('#teach-next');
  }
}

/** The rows of the table's page on screen (see `table`). */
function tablePage(page) {
  return page.$$eval('#teach-table tbody tr', (trs) =>
    Object.fromEntries(
      trs.map((tr) => [
        tr.dataset.student,
        {
          row: Number(tr.cells[0].textContent),
          score: Number(tr.querySelector('.score').textContent),
          copy: tr.classList.contains('copy'),
          copyText: tr.querySelector('.copy-of').textContent,
          cells: Object.fromEntries([...tr.querySelectorAll('td[data-quantity]')].map((td) => [td.dataset.quantity, { mark: td.textContent, cause: td.dataset.cause ?? null, right: td.classList.contains('right'), title: td.title }])),
        },
      ]),
    ),
  );
}

/** The per-quantity table: {quantity: {right, wrong, unanswered, mistakes}}. */
function perQuantity(page) {
  return page.$$eval('#teach-quantities tbody tr', (trs) =>
    Object.fromEntries(trs.map((tr) => [tr.dataset.quantity, Object.fromEntries([...tr.querySelectorAll('td[data-n]')].map((td) => [td.dataset.n, td.textContent]))])),
  );
}

/** The page's table and counts are calib's report, to the cell. */
async function sameAsCalib(page, ref, lang) {
  const shown = await table(page);
  assert.deepEqual(Object.keys(shown).sort(), ref.students.map((s) => s.student).sort());
  for (const s of ref.students) {
    const row = shown[s.student];
    assert.equal(row.score, s.score, `${s.student}'s score`);
    assert.equal(row.row, s.row, `${s.student}'s row`);
    assert.equal(row.copy, s.copy != null, `${s.student} flagged`);
    for (const a of s.answers) {
      const cell = row.cells[a.quantity];
      assert.equal(cell.right, a.correct, `${s.student} ${a.quantity}`);
      assert.equal(cell.cause, a.cause, `${s.student} ${a.quantity} cause`);
      assert.equal(cell.title, lang === 'zh' ? a.note.zh : a.note.en, `${s.student} ${a.quantity} sentence`);
    }
  }
  const counts = await perQuantity(page);
  for (const q of ref.per_quantity) {
    const c = counts[q.quantity];
    assert.deepEqual([Number(c.right), Number(c.wrong), Number(c.unanswered)], [q.right, q.wrong, q.unanswered], q.quantity);
    assert.equal(c.mistakes, q.mistakes.map((m) => `${m.mistake ?? m.cause} × ${m.count}`).join(', '), `${q.quantity}'s mistakes`);
  }
}

labTest('#1 the class table and counts are calib exercise grade --json, the copy flagged, the figures drawn', async () => {
  const { page } = lab;
  const csv = artifact('teach-class.csv', toCsv(classAnswers()));
  const ref = calibJson(['exercise', 'grade', 'acc-basic', csv]);
  assert.deepEqual(ref.copies, ['s2'], 'calib flags the copy');
  await openTeach(page, 'teach=acc-basic&lang=en');
  assert.match(await text(page, '#teach-title'), /The class: Basic experiment/);
  await page.setInputFiles('#teach-file', csv);
  await graded(page, STUDENTS.length);
  await sameAsCalib(page, ref, 'en');
  const shown = await table(page);
  assert.match(shown.s2.copyText, /7 fit s1/);
  assert.match(await text(page, '#teach-copies'), /s2 \(row 3\): 7 answers fit s1 \(row 2\), \d their own data/);
  assert.equal(await text(page, '#teach-summary'), `6 students · mean score ${ref.mean.toFixed(2)} of 7 · 1 flagged as copies`);
  await notBlank(page, 'teach-scores');
  await notBlank(page, 'teach-mistakes');
  // Sorted by score, highest first; filtered to the copies.
  await page.click('#teach-table button[data-sort="score"]');
  await page.click('#teach-table button[data-sort="score"]');
  const order = await page.$$eval('#teach-table tbody tr', (trs) => trs.map((tr) => Number(tr.querySelector('.score').textContent)));
  assert.deepEqual(order, [...order].sort((a, b) => b - a));
  await page.check('#teach-copies-only');
  assert.deepEqual(await page.$$eval('#teach-table tbody tr', (trs) => trs.map((tr) => tr.dataset.student)), ['s2']);
  await page.uncheck('#teach-copies-only');
  await page.fill('#teach-filter', 'sign');
  assert.deepEqual(await page.$$eval('#teach-table tbody tr', (trs) => trs.map((tr) => tr.dataset.student)), ['s3']);
  await page.fill('#teach-filter', '');
});

labTest('#2 the downloads are the Moodle and Canvas files and the JSON calib --report writes', async () => {
  const { page } = lab;
  const csv = artifact('teach-class.csv', toCsv(classAnswers()));
  const dir = join(tempDir(), 'report');
  const r = calibRun(['exercise', 'grade', 'acc-basic', csv, '--report', dir]);
  assert.equal(r.status, 0, r.stderr);
  await openTeach(page, 'teach=acc-basic&lang=en');
  await page.setInputFiles('#teach-file', csv);
  await graded(page, STUDENTS.length);
  const moodle = await download(page, () => page.click('#teach-moodle'));
  assert.equal(moodle.name, 'acc-basic-moodle.csv');
  assert.ok(moodle.bytes.equals(readFileSync(join(dir, 'moodle.csv'))), 'the Moodle file is calib’s');
  const canvas = await download(page, () => page.click('#teach-canvas'));
  assert.ok(canvas.bytes.equals(readFileSync(join(dir, 'canvas.csv'))), 'the Canvas file is calib’s');
  const json = await download(page, () => page.click('#teach-json'));
  assert.deepEqual(JSON.parse(json.bytes.toString('utf8')), JSON.parse(readFileSync(join(dir, 'report.json'), 'utf8')));
});

labTest('#3 in Chinese, the same table with the Chinese sentences; a language switch keeps it', async () => {
  const { page } = lab;
  const csv = artifact('teach-class.csv', toCsv(classAnswers()));
  const ref = calibJson(['exercise', 'grade', 'acc-basic', csv]);
  await openTeach(page, 'teach=acc-basic&lang=zh');
  assert.match(await text(page, '#teach-title'), /全班结果：基础实验/);
  await page.setInputFiles('#teach-file', csv);
  await graded(page, STUDENTS.length);
  await sameAsCalib(page, ref, 'zh');
  assert.equal(await text(page, '#teach-summary'), `6 名学生 · 平均分 ${ref.mean.toFixed(2)}（满分 7）· 1 名疑似抄袭`);
  assert.match(await text(page, '#teach-copies'), /s2（第 3 行）：7 个答案与 s1（第 2 行）相符/);
  await page.click('#lang-toggle');
  await page.waitForFunction(() => document.documentElement.lang === 'en');
  await graded(page, STUDENTS.length);
  await sameAsCalib(page, ref, 'en');
});

labTest('#4 the results students downloaded are graded as their answers file is', async () => {
  const { page } = lab;
  const rows = classAnswers();
  const csv = artifact('teach-class.csv', toCsv(rows));
  const ref = calibJson(['exercise', 'grade', 'acc-basic', csv]);
  await openTeach(page, 'teach=acc-basic&lang=en');
  const files = Object.entries(rows).map(([student, v]) => ({
    name: `acc-basic-${student}-result.json`,
    mimeType: 'application/json',
    buffer: Buffer.from(JSON.stringify({ type: 'imucal-exercise-result', exercise: 'acc-basic', student, answers: Object.fromEntries(Q.map((q) => [q, v[q] == null ? '' : String(v[q])])), score: 7, total: 7 })),
  }));
  await page.setInputFiles('#teach-file', files);
  await graded(page, STUDENTS.length);
  const shown = await table(page);
  for (const s of ref.students) {
    assert.equal(shown[s.student].score, s.score, s.student);
    assert.equal(shown[s.student].copy, s.copy != null, s.student);
  }
});

labTest('#5 a bad answers file is named by its row, in both languages', async () => {
  const { page } = lab;
  for (const [lang, want] of [
    ['en', /row 3 of the answers file is the student "a" again \(first in row 2\)/],
    ['zh', /答案文件第 3 行的学生 "a" 重复出现（首次出现在第 2 行）/],
  ]) {
    await openTeach(page, `teach=acc-basic&lang=${lang}`);
    await page.setInputFiles('#teach-file', { name: 'twice.csv', mimeType: 'text/csv', buffer: Buffer.from('student,K_x\na,1\na,2\n') });
    await page.waitForSelector('#teach-msg[data-code="answers.twice"]');
    assert.match(await text(page, '#teach-msg'), want);
  }
  await page.setInputFiles('#teach-file', { name: 'text.csv', mimeType: 'text/csv', buffer: Buffer.from('student,K_x,b_x\na,1,0\nb,one,0\n') });
  await page.waitForSelector('#teach-msg[data-code="answers.not_a_number"]');
  assert.match(await text(page, '#teach-msg'), /第 3 行 K_x 列的 "one" 不是数字/);
});

labTest('#6 an exercise’s own mistake is named in the table and counted, as calib names it', async () => {
  const { page } = lab;
  const empty = artifact('teach-own-empty.csv', `student,${Q.join(',')}\nw1${','.repeat(Q.length)}\n`);
  const [e] = calibJson(['exercise', 'grade', ownPath, empty]).students;
  const right = Object.fromEntries(e.answers.map((a) => [a.quantity, a.expected]));
  const csv = artifact('teach-own.csv', toCsv({ w1: { ...right, K_x: (right.K_x * 10) / 9.8 } }));
  const ref = calibJson(['exercise', 'grade', ownPath, csv]);
  const kx = ref.students[0].answers.find((a) => a.quantity === 'K_x');
  assert.deepEqual([kx.cause, kx.mistake], ['exercise', 'g_ten'], 'calib names the exercise’s own mistake');
  await openTeach(page, 'teach=course/own-acc.json&lang=en');
  await page.setInputFiles('#teach-file', csv);
  await graded(page, 1);
  await sameAsCalib(page, ref, 'en');
  const cell = await page.$eval('#teach-table tr[data-student="w1"] td[data-quantity="K_x"]', (td) => [td.textContent, td.dataset.mistake, td.title]);
  assert.equal(cell[0], 'g_ten');
  assert.equal(cell[1], 'g_ten');
  assert.match(cell[2], /: the fit to g = 10: fit to 9\.8 m\/s²$/);
});

labTest('#7 1,000 students graded in workers as calib grades them, the main thread never busy over 50 ms', async () => {
  const { page } = lab;
  const n = 1000;
  const students = Array.from({ length: n }, (_, i) => `b${i}`);
  const e = expected(students);
  // A class's mix: right, b's sign, K fitted to g = 1, numbers of their own (no two alike).
  const rows = Object.fromEntries(students.map((s, i) => {
    const v = e[s];
    const kind = i % 4;
    return [s, Object.fromEntries(Q.map((q, k) => [q, kind === 0 ? v[q] : kind === 1 && q.startsWith('b') ? -v[q] : kind === 2 && q.startsWith('K') ? v[q] / 9.8 : kind === 3 ? 1 + k * 0.01 + i * 1e-4 : v[q]]))];
  }));
  const csv = artifact('teach-1000.csv', toCsv(rows));
  const ref = calibJson(['exercise', 'grade', 'acc-basic', csv]);
  await openTeach(page, 'teach=acc-basic&lang=en');
  const cores = await page.evaluate(() => navigator.hardwareConcurrency);
  await page.evaluate(() => {
    window.longTasks = [];
    new PerformanceObserver((list) => window.longTasks.push(...list.getEntries().map((e) => e.duration))).observe({ type: 'longtask', buffered: false });
  });
  const t0 = Date.now();
  await page.setInputFiles('#teach-file', csv);
  await graded(page, n, 300000);
  const wall = Date.now() - t0;
  const worker = await page.$eval('#teach-time', (e) => e.textContent);
  const longTasks = await page.evaluate(() => window.longTasks);
  console.log(`# teach: ${n} students in ${wall} ms (${worker}), ${cores} cores; main-thread tasks over 50 ms: ${JSON.stringify(longTasks.map(Math.round))}`);
  // A page of 100 at a time, the filter's students in the table's order.
  assert.equal(await page.$eval('#teach-page', (e) => e.textContent), 'students 1–100 of 1000 (page 1 of 10)');
  assert.equal(await page.$$eval('#teach-table tbody tr', (trs) => trs.length), 100);
  // The students split over the workers come back whole and in order: calib's report, to the cell.
  await sameAsCalib(page, ref, 'en');
  assert.ok(longTasks.every((d) => d <= 50), `main-thread tasks over 50 ms: ${longTasks.map(Math.round).join(', ')}`);
});

pageChecksTest();
