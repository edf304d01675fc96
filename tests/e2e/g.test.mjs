// Tab 2, the g comparison and the attitude: the g = 1 column is K/9.8 with b unchanged,
// pitch and roll of accdata.mat coincide for both calibrations; issue 10's #3 (attitude with
// the fitted matrix, over the record index) and #4 (the ratio column's label and values).

import { after, before } from 'node:test';
import {
  ACC_CAL_ARGS, assert, calibRun, course, courseDataTest, coursePath, draws, haveCourse, idle, labTest, near, notBlank,
  num, openLab, pageChecksTest, refit, screenshot, setFile, text,
  COURSE_FILES, needs,
  courseAccLog, labModule,
} from './helpers.mjs';

let lab;
before(async () => {
  lab = await openLab();
  // Tab 1 holds the course's log and CAL values, as after the basic experiment.
  const { page } = lab;
  if (haveCourse) {
    await courseAccLog(page);
  }
});
after(() => lab?.close());

courseDataTest();

/** Waits until the g table shows the g = 1 column for the current tab-1 fit. */
async function gTable(page) {
  await page.click('#tab-g');
  await page.waitForFunction(() => document.querySelector('#g-table [data-q="g1-K0"]'), null, { timeout: 30000 });
  await idle(page);
}

labTest('g comparison: the g = 1 column is K/9.8 and b does not change', async () => {
  const { page } = lab;
  await gTable(page);
  for (let i = 0; i < 3; i++) {
    const k98 = await num(page, `#g-table [data-q="g98-K${i}"]`);
    const k1 = await num(page, `#g-table [data-q="g1-K${i}"]`);
    near(k1, k98 / 9.8, 3e-6, `g = 1 K${i} = K/9.8`);
    near(await num(page, `#g-table [data-q="g1-b${i}"]`), await num(page, `#g-table [data-q="g98-b${i}"]`), 2e-5, `b${i} unchanged with g`);
    near(await num(page, `#g-table [data-q="g98-K${i}"]`), await num(page, `#res-acc [data-q="K${i}"]`), 2e-6, `g = 9.8 column equals tab 1, K${i}`);
  }
  if (haveCourse) {
    const want = [0.1011, 0.1018, 0.1015];
    for (let i = 0; i < 3; i++) near(await num(page, `#g-table [data-q="g1-K${i}"]`), want[i], 6e-5, `course g = 1 K${i}`);
  }
});

labTest('attitude: pitch and roll from accdata.mat coincide for both calibrations', async () => {
  const { page } = lab;
  await page.click('#tab-g');
  if (haveCourse) {
    await setFile(page, '#file-att', 'accdata.mat', course('accdata.mat'));
    await page.waitForFunction((n) => document.getElementById('att-diff').dataset.source === n, 'accdata.mat', { timeout: 30000 });
    assert.equal(await text(page, '#hdr-att [data-q="format"]'), 'MAT', 'attitude file read as MAT');
  } else {
    await page.waitForFunction(() => document.getElementById('att-diff').dataset.source, null, { timeout: 30000 });
  }
  await idle(page);
  const diff = parseFloat(await page.$eval('#att-diff', (e) => e.dataset.maxdiff));
  assert.ok(diff < 1e-6, `pitch/roll differ by ${diff}° between g = 9.8 and g = 1`);
  await notBlank(page, 'plot-att');
  await screenshot(page, 'tab-g-comparison.png');
});

// ------------------------------------------------------------------ issue 10

labTest('#4 the ratio column reads K(g = 9.8) / K(g = 1) and its cells are 9.8', async () => {
  const { page } = lab;
  await gTable(page);
  const header = await page.$$eval('#g-table thead th', (ths) => ths.map((t) => t.textContent.trim()));
  assert.ok(header.some((h) => /ratio\s*K\(g\s*=\s*9\.8\)\s*\/\s*K\(g\s*=\s*1\)/.test(h)), `the header names the ratio K(g = 9.8) / K(g = 1): ${JSON.stringify(header)}`);
  for (let i = 0; i < 3; i++) {
    const cell = await num(page, `#g-table [data-q="ratio-K${i}"]`);
    near(cell, 9.8, 9.8e-5, `ratio K${i} (to 1e-5 relative)`);
    const k98 = await num(page, `#g-table [data-q="g98-K${i}"]`);
    const k1 = await num(page, `#g-table [data-q="g1-K${i}"]`);
    near(cell, k98 / k1, 9.8 * 2e-4, `ratio K${i} is the g = 9.8 column over the g = 1 column`);
  }
});

labTest('#3 attitude after a sym fit: the fitted matrix, an x axis over the records, the record count in the text', needs(...COURSE_FILES), async () => {
  const { page } = lab;
  try {
    await page.click('#tab-g');
    await page.waitForFunction(() => document.getElementById('att-diff').dataset.source === 'accdata.mat', null, { timeout: 30000 });
    await idle(page);
    const drawsBefore = await draws(page, 'plot-att');
    await refit(page, 'acc', () => page.selectOption('[name="model"]', 'sym'));
    await page.waitForFunction(() => document.getElementById('att-diff').dataset.source === 'accdata.mat', null, { timeout: 30000 });
    await idle(page);
    const drawsAfter = await draws(page, 'plot-att');
    const records = 1501; // accdata.mat: 3 × 1501
    const sentence = await text(page, '#att-diff');
    const counts = (sentence.match(/\d[\d,\u2009 ]*\d|\d/g) ?? []).map((s) => Number(s.replace(/[,\u2009 ]/g, '')));
    assert.ok(counts.includes(records), `the text counts the ${records} records of accdata.mat: "${sentence}"`);
    const xMax = await page.$eval('#plot-att', (c) => c.dataset.xMax);
    assert.ok(xMax != null, 'the attitude figure carries data-x-max (the end of its x axis)');
    assert.ok(Number(xMax) >= records - 1 && Number(xMax) <= records, `the attitude x axis ends at the record count ${records}, not ${xMax}`);
    // The curves use the fitted matrix: calib's comparison of the same sym fits applied to
    // the same recording gives the records and the differences the page prints. (Both
    // differences are rounding noise, ~1e-14°, so they agree to 1e-6° rather than digit by digit.)
    const r = calibRun(['compare-g', coursePath('e_acc1_A.bin'), ...ACC_CAL_ARGS, '--model', 'sym', '--attitude', coursePath('accdata.mat'), '--json']);
    assert.equal(r.status, 0, `calib compare-g … --model sym --attitude accdata.mat --json: ${r.stderr}`);
    const att = JSON.parse(r.stdout).attitude;
    assert.ok(att, 'calib compare-g --attitude --json gives the attitude comparison');
    assert.equal(att.g98.records, records, "calib's attitude covers the 1501 records");
    const p = att.max_pitch_difference_deg;
    const q = att.max_roll_difference_deg;
    const pageMax = Number(await page.$eval('#att-diff', (e) => e.dataset.maxdiff));
    near(pageMax, Math.max(p, q), 1e-6, 'the largest pitch/roll difference (degrees) vs calib compare-g');
    // The figure was drawn again for the sym fit.
    assert.ok(drawsAfter > drawsBefore, `the attitude figure was redrawn for the sym fit (${drawsBefore} → ${drawsAfter} draws)`);
  } finally {
    await refit(page, 'acc', () => page.selectOption('[name="model"]', 'diag'));
  }
});

labTest('a magnetometer log on the attitude slot is named as such, against the recording the slot expects', async () => {
  const { page } = lab;
  await page.click('#tab-g');
  const mag = (await labModule()).simulate('mag', 3).bytes;
  await setFile(page, '#file-att', 'mag-sample.bin', mag);
  await page.waitForFunction(() => /magnetometer/.test(document.getElementById('warn-att-file')?.textContent ?? ''), null, { timeout: 30000 });
  const warning = await text(page, '#warn-att-file');
  assert.match(warning, /looks like magnetometer data; this tab expects a slow-rotation recording/, `the attitude slot's warning: ${warning}`);
  assert.doesNotMatch(warning, /kind\./, `no message key shows through: ${warning}`);
});

pageChecksTest();
