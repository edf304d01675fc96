// Tab 3, the magnetometer: a .params file fills CAL_MAG0_*, e3_m_A.bin by drag and drop,
// the course numbers, the rotatable sphere; issue 10's #9 (b in gauss and the mean norm as
// calib gives them) and #11 (AccRaw.mat here is named as accelerometer data).

import { after, before } from 'node:test';
import {
  MAG_CAL, MAG_CAL_ARGS, assert, calibJson, calibRun, course, courseDataTest, coursePath, draws, dropFile, en, firstSentence, fitCount,
  haveCourse, idle, kb, labTest, near, newSample, notBlank, num, openLab, pageChecksTest, pixels, printed, redrawn, screenshot, setFile, text, waitFit,
  COURSE_FILES, needs, labModule, repo,
} from './helpers.mjs';
import { readFileSync as readFixture } from 'node:fs';

let lab;
before(async () => {
  lab = await openLab();
});
after(() => lab?.close());

courseDataTest();

const paramsFile = () => {
  const lines = ['# Onboard parameters for Vehicle 1', '#', '# Vehicle-Id Component-Id Name Value Type'];
  for (const [k, v] of Object.entries(MAG_CAL)) lines.push(`1\t1\t${k}\t${v}\t9`);
  lines.push('1\t1\tCAL_ACC0_XOFF\t0.5\t9');
  return lines.join('\n') + '\n';
};

labTest('magnetometer: a .params file fills CAL_MAG0_*, e3_m_A.bin by drag and drop, the course numbers', async () => {
  const { page } = lab;
  await page.click('#tab-mag');
  await setFile(page, '#params-mag', 'course-mag.params', paramsFile());
  await page.waitForFunction(() => document.querySelector('[name="CAL_MAG0_XOFF"]').value === '0.064', null, { timeout: 10000 });
  assert.equal(await page.inputValue('[name="CAL_MAG0_ZOFF"]'), '-0.053', 'CAL_MAG0_ZOFF filled from the .params file');
  assert.notEqual(await page.inputValue('[name="CAL_ACC0_XOFF"]'), '0.5', 'the magnetometer .params drop must not touch the accelerometer fields');
  if (haveCourse) {
    const since = await fitCount(page, 'mag');
    await dropFile(page, '#drop-mag', 'e3_m_A.bin', course('e3_m_A.bin'));
    await waitFit(page, 'mag', 'e3_m_A.bin', { since });
    assert.equal((await text(page, '#hdr-mag [data-q="records"]')).replace(/\D/g, ''), '240', '240 magnetometer records');
    const r = await kb(page, '#res-mag');
    const want = { K0: 0.9853, K1: 1.0202, K2: 1.0004, b0: -0.1448, b1: -0.0334, b2: 0.0898 };
    for (const [k, v] of Object.entries(want)) near(r[k], v, 6e-5, `magnetometer ${k}`);
    near(await num(page, '#res-mag [data-q="cost_before"]'), 2.7905, 2e-4, 'magnetometer cost before');
    near(await num(page, '#res-mag [data-q="cost_after"]'), 0.4698, 2e-4, 'magnetometer cost after');
    near(await num(page, '#res-mag [data-q="cost_px4"]'), 0.5521, 2e-4, "PX4's own calibration cost");
    near(await num(page, '#res-mag [data-q="mean_norm"]'), 0.47174, 1e-5, 'mean norm (gauss)');
  } else {
    await dropFile(page, '#drop-mag', 'sample.bin', Buffer.alloc(0));
    await newSample(page, 'mag');
  }
  for (const id of ['plot-mag-series', 'plot-mag-resid', 'plot-mag-index', 'plot-mag-sphere']) await notBlank(page, id);
  // Rotating the 3D view with the mouse and with the keyboard redraws it.
  await page.$eval('#plot-mag-sphere', (c) => c.scrollIntoView({ block: 'center' }));
  await idle(page);
  const before = await pixels(page, 'plot-mag-sphere');
  const box = await page.$eval('#plot-mag-sphere', (c) => {
    const r = c.getBoundingClientRect();
    return { x: r.x + r.width / 2, y: r.y + r.height / 2 };
  });
  let n = await draws(page, 'plot-mag-sphere');
  await page.mouse.move(box.x, box.y);
  await page.mouse.down();
  await page.mouse.move(box.x + 80, box.y + 30, { steps: 5 });
  await page.mouse.up();
  await redrawn(page, 'plot-mag-sphere', n);
  const dragged = await pixels(page, 'plot-mag-sphere');
  assert.notEqual(dragged.hash, before.hash, 'dragging did not rotate the sphere');
  await page.focus('#plot-mag-sphere');
  n = await draws(page, 'plot-mag-sphere');
  await page.keyboard.press('ArrowLeft');
  await redrawn(page, 'plot-mag-sphere', n);
  assert.notEqual((await pixels(page, 'plot-mag-sphere')).hash, dragged.hash, 'the arrow keys did not rotate the sphere');
  await screenshot(page, 'tab-magnetometer.png');
});

// ------------------------------------------------------------------ issue 10

labTest('#9 the magnetometer\'s b in gauss and the mean norm are calib\'s bias_gauss and mean_norm', needs(...COURSE_FILES), async () => {
  const { page } = lab;
  await page.click('#tab-mag');
  if ((await page.$eval('#res-mag', (e) => e.dataset.file)) !== 'e3_m_A.bin' || (await page.inputValue('[name="CAL_MAG0_XOFF"]')) !== '0.064') {
    await setFile(page, '#params-mag', 'course-mag.params', paramsFile());
    await page.waitForFunction(() => document.querySelector('[name="CAL_MAG0_XOFF"]').value === '0.064', null, { timeout: 10000 });
    const since = await fitCount(page, 'mag');
    await setFile(page, '#file-mag', 'e3_m_A.bin', course('e3_m_A.bin'));
    await waitFit(page, 'mag', 'e3_m_A.bin', { since });
  }
  await idle(page);
  const ref = calibJson(['fit', 'mag', coursePath('e3_m_A.bin'), ...MAG_CAL_ARGS]);
  const bg = ref.bias_gauss;
  assert.ok(Array.isArray(bg), 'calib fit mag --json gives bias_gauss');
  for (let i = 0; i < 3; i++) {
    const cell = await page.$(`#res-mag [data-q="bg${i}"]`);
    assert.ok(cell, `the page shows b${i} in gauss`);
    printed(await cell.textContent(), bg[i], `b${i} (gauss)`);
  }
  printed(await text(page, '#res-mag [data-q="mean_norm"]'), ref.mean_norm, 'mean norm (gauss)');
});

labTest('#11 AccRaw.mat in the magnetometer tab: the verdict first says these look like accelerometer data', needs('AccRaw.mat'), async () => {
  const { page } = lab;
  await page.click('#tab-mag');
  const since = await fitCount(page, 'mag');
  await setFile(page, '#file-mag', 'AccRaw.mat', course('AccRaw.mat'));
  await page.waitForFunction((since) => {
    const card = document.getElementById('res-mag');
    const err = [...document.querySelectorAll('#panel-mag .msg.error')].some((e) => !e.hidden && e.textContent.trim());
    return (card.dataset.file === 'AccRaw.mat' && Number(card.dataset.count || 0) > since) || err;
  }, since, { timeout: 60000, polling: 20 });
  await idle(page);
  assert.equal(await page.$eval('#res-mag', (e) => e.dataset.file), 'AccRaw.mat', `AccRaw.mat is fitted and judged, not refused: ${(await text(page, '#panel-mag')).slice(0, 600)}`);
  const verdict = await page.$eval('#res-mag [data-q="verdict"]', (v) => {
    const strong = v.querySelector('strong')?.textContent ?? '';
    return v.textContent.slice(strong.length).trim();
  });
  assert.match(firstSentence(verdict), /look like accelerometer data/i, `the verdict's first sentence names the likely cause: "${verdict}"`);
  assert.match(verdict, /use tab 1, the accelerometer/, `the page says which tab, where calib names its command: "${verdict}"`);
  const r = calibRun(['fit', 'mag', coursePath('AccRaw.mat'), '--json']);
  assert.equal(r.status, 0, r.stderr);
  const ref = en(JSON.parse(r.stdout).report.verdict.reason);
  assert.match(firstSentence(ref), /look like accelerometer data/i, `calib fit mag AccRaw.mat says the same first: "${ref}"`);
});

labTest("a new log after the sample puts the sample's CAL_MAG0_* back to the identity", async () => {
  const { page } = lab;
  await page.click('#tab-mag');
  await newSample(page, 'mag');
  const value = (name) => page.$eval(`[name="${name}"]`, (i) => Number(/** @type {HTMLInputElement} */ (i).value));
  assert.notEqual(await value('CAL_MAG0_XOFF'), 0, "the sample fills in the CAL_MAG0_* it was logged with");
  const module = await labModule();
  const since = await fitCount(page, 'mag');
  await setFile(page, '#file-mag', 'another-mag.bin', module.simulate('mag', 9).bytes);
  await waitFit(page, 'mag', 'another-mag.bin', { since });
  for (const f of module.calFields('mag')) {
    assert.equal(await value(f.name), f.identity, `${f.name} is back to ${f.identity} for a log that came with no calibration`);
  }
});

pageChecksTest();

labTest("a flight's one cap of the sphere: LM stops early, the page says why, as calib does", async () => {
  const { page } = lab;
  const cap = `${repo}/crates/imucal/tests/fixtures/flight-mag-cap.txt`;
  await page.click('#tab-mag');
  await idle(page);
  const since = await fitCount(page, 'mag');
  await setFile(page, '#file-mag', 'flight-mag-cap.txt', readFixture(cap));
  await waitFit(page, 'mag', 'flight-mag-cap.txt', { since });
  const fit = calibJson(['fit', 'mag', cap]);
  assert.equal(fit.report.termination, 'undetermined');
  assert.equal(await text(page, '#res-mag [data-q="termination"]'), 'stopped early: the points leave parameters undetermined');
  assert.equal(await text(page, '#res-mag [data-q="iterations"]'), String(fit.report.iterations), 'the iterations calib reports');
  assert.match(await text(page, '#res-mag .verdict'), /do not use/);
});
