// Tab 1, the accelerometer: the course log, its header, the CAL fields and the course
// numbers; the exports; and what issue 10 says a student reads wrong here (#1 the feature
// points, #2 σ for every model, #11 the wrong sensor), checked against `calib`.

import { after, before } from 'node:test';
import {
  ACC_CAL_ARGS, assert, calibJson, calibRun, course, courseDataTest, coursePath, download, en, firstSentence, fitCount, haveCourse,
  idle, kb, labTest, near, newSample, notBlank, num, openLab, pageChecksTest, printed, refit, screenshot, setFile, text,
  COURSE_FILES, needs, tempDir,
  courseAccLog,
} from './helpers.mjs';
import { readFileSync } from 'node:fs';
import { join } from 'node:path';

let lab;
before(async () => {
  lab = await openLab();
});
after(() => lab?.close());

courseDataTest();

/** Tab 1 with e_acc1_A.bin and the course's CAL values (g = 9.8, the model `model`). */
async function courseLog(page, model = 'diag') {
  await courseAccLog(page, { model });
}

labTest('accelerometer: the course log, its header, the CAL fields and the course numbers', async () => {
  const { page } = lab;
  await page.click('#tab-acc');
  if (haveCourse) {
    await courseLog(page);
    assert.equal(await text(page, '#hdr-acc [data-q="format"]'), 'MWLOGV01', 'header format');
    assert.equal(await text(page, '#hdr-acc [data-q="fields"]'), '6', 'header fields');
    assert.equal((await text(page, '#hdr-acc [data-q="records"]')).replace(/\D/g, ''), '18353', 'header records');
    assert.match(await text(page, '#hdr-acc [data-q="value_type"]'), /single|float32/i, 'header value type');
    const r = await kb(page, '#res-acc');
    const want = { K0: 0.9912, K1: 0.9974, K2: 0.9947, b0: 0.0168, b1: 0.2691, b2: 0.1253 };
    for (const [k, v] of Object.entries(want)) near(r[k], v, 6e-5, `accelerometer ${k}`);
    near(await num(page, '#res-acc [data-q="cost_before"]'), 0.3376, 1e-4, 'cost before');
    near(await num(page, '#res-acc [data-q="cost_after"]'), 0.001049, 2e-6, 'cost after');
    assert.equal(await text(page, '#npoints-acc'), '10', 'ten feature points');
    for (const q of ['sK0', 'sb0', 'iterations', 'termination']) assert.notEqual(await text(page, `#res-acc [data-q="${q}"]`), '—', `${q} shown`);
  } else {
    await newSample(page, 'acc');
  }
  for (const id of ['plot-acc-series', 'plot-acc-resid', 'plot-acc-index']) await notBlank(page, id);
  await screenshot(page, 'tab-accelerometer.png');
  // What the README shows: the accelerometer tab from the top down to the end of its
  // result. Written into tests/artifacts/ only; web/screenshot.png is updated by hand.
  const bottom = await page.$eval('#res-acc', (e) => e.getBoundingClientRect().bottom + window.scrollY + 8);
  await screenshot(page, 'screenshot.png', { clip: { x: 0, y: 0, width: 1280, height: Math.ceil(bottom) } });
});

labTest('exports: PX4 .params, MATLAB, JSON, CSV of residuals, and a PNG of a plot', async () => {
  const { page } = lab;
  await page.click('#tab-acc');
  await idle(page);
  const params = await download(page, () => page.click('#res-acc [data-export="params"]'));
  assert.match(params.bytes.toString(), /CAL_ACC0_XSCALE/, `the .params export names CAL_ACC0_XSCALE: ${params.bytes.toString().slice(0, 200)}`);
  const m = await download(page, () => page.click('#res-acc [data-export="matlab"]'));
  assert.ok(/Ka\s*=\s*diag\(\[/.test(m.bytes.toString()) && /ba\s*=\s*\[/.test(m.bytes.toString()), 'MATLAB lines Ka = diag([...]); ba = [...];');
  const j = await download(page, () => page.click('#res-acc [data-export="json"]'));
  const json = JSON.parse(j.bytes.toString());
  assert.ok(json.report && Array.isArray(json.report.scale), 'JSON export holds the report');
  if (haveCourse) near(json.report.scale[0], 0.9912, 6e-5, 'JSON K_x');
  const csv = await download(page, () => page.click('#res-acc [data-export="csv"]'));
  const rows = csv.bytes.toString().trim().split(/\r?\n/).map((line) => line.split(','));
  assert.deepEqual(rows[0], ['index', 'x', 'y', 'z', 'norm', 'residual_before', 'residual_after'], 'the per-point CSV names its columns as calib --per-point does');
  assert.equal(rows.length - 1, json.points.length / 3, 'the CSV has one row per fitted point');
  for (const [i, r] of rows.slice(1).entries()) {
    const [norm, before, after] = [Number(r[4]), Number(r[5]), Number(r[6])];
    near(norm, Math.hypot(Number(r[1]), Number(r[2]), Number(r[3])), 1e-9, `row ${i + 1}: norm is ‖(x, y, z)‖`);
    near(before, norm - 9.8, 1e-9, `row ${i + 1}: residual before is ‖x‖ − g`);
    near(after, json.report.residuals_after[i], 1e-12, `row ${i + 1}: residual after is the fit's`);
  }
  if (haveCourse) {
    // The same file through calib: the same rows (the residuals to rounding, natively).
    const out = join(tempDir(), 'per-point.csv');
    const r = calibRun(['fit', 'acc', coursePath('e_acc1_A.bin'), ...ACC_CAL_ARGS, '--per-point', out]);
    assert.equal(r.status, 0, `calib fit acc --per-point: ${r.stderr}`);
    const calibRows = readFileSync(out, 'utf8').trim().split(/\r?\n/).map((line) => line.split(','));
    assert.equal(calibRows.length, rows.length, 'calib --per-point has as many rows as the page');
    assert.deepEqual(calibRows.map((r) => r.slice(0, 4)), rows.map((r) => r.slice(0, 4)), 'index, x, y, z as calib writes them');
    for (const [i, r] of calibRows.slice(1).entries()) near(Number(r[6]), Number(rows[i + 1][6]), 1e-9, `row ${i + 1}: residual after vs calib`);
  }
  const png = await download(page, () => page.click('button.png[data-canvas="plot-acc-resid"]'));
  assert.ok(png.bytes.subarray(1, 4).toString() === 'PNG' && png.name.endsWith('.png'), 'the PNG export is a PNG file');
});

labTest('a failing fit offers no PX4 values: the .params export gives the reason instead', async () => {
  const { page } = lab;
  await page.click('#tab-acc');
  await idle(page);
  // Bounds that keep K far below 1: the fit cannot reach g, and its verdict fails.
  await refit(page, 'acc', () => page.fill('[name="p_max"]', '0.5,0.5,0.5,1,1,1'));
  assert.match(await text(page, '#res-acc .verdict'), /do not use/, 'the verdict fails');
  await page.click('#res-acc [data-export="params"]');
  await page.waitForFunction(() => /nothing is written/.test(document.getElementById('err-acc-fit').textContent), null, { timeout: 15000 });
  assert.match(await text(page, '#err-acc-fit'), /nothing is written to the board after a failing fit/);
  await refit(page, 'acc', () => page.fill('[name="p_max"]', ''));
});

// ------------------------------------------------------------------ issue 10

/** calib's feature points after the undo: the fit's flat `points`, as vectors. */
function calibPoints(fit) {
  return Array.from({ length: fit.points.length / 3 }, (_, i) => fit.points.slice(3 * i, 3 * i + 3));
}

labTest('#1 the feature-points table: 10 rows of x, y, z and ‖x‖ after the undo, as calib gives them', needs(...COURSE_FILES), async () => {
  const { page } = lab;
  await courseLog(page);
  const fit = calibJson(['fit', 'acc', coursePath('e_acc1_A.bin'), ...ACC_CAL_ARGS]);
  const want = calibPoints(fit);
  assert.equal(want.length, 10, 'calib finds the 10 logged feature points');
  assert.equal(await text(page, '#npoints-acc'), '10', '"Feature points found: 10"');
  const rows = await page.$$eval('#points-acc tbody tr', (trs) => trs.length);
  assert.equal(rows, 10, `the table has 10 rows, not ${rows}`);
  for (let i = 0; i < 10; i++) {
    for (let a = 0; a < 3; a++) printed(await text(page, `#points-acc [data-q="p${i}-${a}"]`), want[i][a], `point ${i + 1}, ${'xyz'[a]}`);
    printed(await text(page, `#points-acc [data-q="p${i}-norm"]`), fit.point_norms[i], `point ${i + 1}, ‖x‖`);
  }
});

labTest('#2 σ(K) and σ(b) are shown for every model and equal calib\'s scale_sigma and bias_sigma', needs(...COURSE_FILES), async () => {
  const { page } = lab;
  try {
    for (const model of ['diag', 'seed', 'sym', 'tri']) {
      await courseLog(page, model);
      const fit = calibJson(['fit', 'acc', coursePath('e_acc1_A.bin'), ...ACC_CAL_ARGS, '--model', model]);
      const sK = fit.report.scale_sigma;
      const sb = fit.report.bias_sigma;
      assert.ok(Array.isArray(sK) && Array.isArray(sb), `calib fit acc --model ${model} --json has scale_sigma and bias_sigma: ${Object.keys(fit).join(', ')}`);
      for (let i = 0; i < 3; i++) {
        const k = await text(page, `#res-acc [data-q="sK${i}"]`);
        const b = await text(page, `#res-acc [data-q="sb${i}"]`);
        assert.notEqual(k, '—', `${model}: σ(K${i}) is shown`);
        assert.notEqual(b, '—', `${model}: σ(b${i}) is shown`);
        printed(k, sK[i], `${model}: σ(K${i})`);
        printed(b, sb[i], `${model}: σ(b${i})`);
      }
    }
  } finally {
    await refit(lab.page, 'acc', () => lab.page.selectOption('[name="model"]', 'diag'));
  }
});

labTest('#11 MagRaw.mat in the accelerometer tab: the verdict first says these look like magnetometer data', needs('e_acc1_A.bin', 'MagRaw.mat'), async () => {
  const { page } = lab;
  await page.click('#tab-acc');
  const since = await fitCount(page, 'acc');
  await setFile(page, '#file-acc', 'MagRaw.mat', course('MagRaw.mat'));
  await page.waitForFunction((since) => {
    const card = document.getElementById('res-acc');
    const err = [...document.querySelectorAll('#panel-acc .msg.error')].some((e) => !e.hidden && e.textContent.trim());
    return (card.dataset.file === 'MagRaw.mat' && Number(card.dataset.count || 0) > since) || err;
  }, since, { timeout: 60000, polling: 20 });
  await idle(page);
  const shown = await page.$eval('#res-acc', (e) => e.dataset.file);
  assert.equal(shown, 'MagRaw.mat', `MagRaw.mat is fitted and judged, not refused: ${await text(page, '#panel-acc')}`.slice(0, 600));
  const verdict = await page.$eval('#res-acc [data-q="verdict"]', (v) => {
    const strong = v.querySelector('strong')?.textContent ?? '';
    return v.textContent.slice(strong.length).trim();
  });
  const first = firstSentence(verdict);
  assert.match(first, /look like magnetometer data/i, `the verdict's first sentence names the likely cause: "${verdict}"`);
  assert.match(verdict, /use tab 3, the magnetometer/, `the page says which tab, where calib names its command: "${verdict}"`);
  const r = calibRun(['fit', 'acc', coursePath('MagRaw.mat'), '--json']);
  assert.equal(r.status, 0, r.stderr);
  const ref = en(JSON.parse(r.stdout).report.verdict.reason);
  assert.match(firstSentence(ref), /look like magnetometer data/i, `calib fit acc MagRaw.mat says the same first: "${ref}"`);
});

labTest('the file panel says what each field is and why, as calib info does', needs('e_acc1_A.bin'), async () => {
  const { page } = lab;
  await courseLog(page);
  const info = calibJson(['info', coursePath('e_acc1_A.bin')]);
  assert.ok(info.roles?.length >= 2, `calib info names the roles: ${JSON.stringify(info.roles)}`);
  for (const r of info.roles) {
    const shown = await text(page, `#hdr-acc [data-q="role-${r.first}"]`);
    assert.ok(shown.includes(en(r.reason)), `fields from ${r.first + 1}: the page says "${shown}", calib "${en(r.reason)}"`);
  }
  assert.match(await text(page, '#hdr-acc [data-q="role-0"]'), /^accelerometer: /, 'fields 1–3 are the accelerometer');
  assert.match(await text(page, '#hdr-acc [data-q="role-3"]'), /^logged feature points: /, 'fields 4–6 are the logged feature points');
  assert.equal(await text(page, '#hdr-acc [data-q="fields_used"]'), en(info.fields_used.note), 'the fields used, as calib info says');
});

pageChecksTest();
