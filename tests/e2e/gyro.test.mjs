// Tab 5, the whole IMU: the built-in session opens the tab with the gyroscope's and the
// accelerometer's calibration, PX4's offsets and the noise; calib fit gyro on the same
// session written as a file is the reference. A table without the gyroscope is named in
// the file's box; imu_tk's two tables dropped give calib's numbers and its imu.yaml; a field
// that is not a number stops the fit with its message; the fields come back after a reload.

import { after, before } from 'node:test';
import { join } from 'node:path';
import { pathToFileURL } from 'node:url';
import { readFileSync, writeFileSync } from 'node:fs';
import {
  assert, calibJson, download, dropFile, idle, labTest, notBlank, openLab, pageChecksTest, printed, root, setFile, tempDir, text, visible, waitFit, waitReady,
} from './helpers.mjs';

const SAMPLE = 'sample-imu-1.csv';

let lab;
before(async () => {
  lab = await openLab();
});
after(() => lab?.close());

/** Opens tab 5 and waits until its script and module run and `file` is fitted. */
async function openGyro(page, file = SAMPLE) {
  await page.click('#tab-gyro');
  await page.waitForFunction(() => document.getElementById('panel-gyro').dataset.ready === '1', null, { timeout: 60000 });
  await waitFit(page, 'imu', file);
}

/** The built-in session as calib reads it: the module's own simulateImu, in Node. */
async function sessionFile() {
  const m = await import(pathToFileURL(join(root, 'web/pkg/imucal_wasm_logs.js')).href);
  m.initSync({ module: readFileSync(join(root, 'web/pkg/imucal_wasm_logs_bg.wasm')) });
  const path = join(tempDir(), SAMPLE);
  writeFileSync(path, m.simulateImu(1).bytes);
  return path;
}

labTest('tab 5 opens with the simulated session: K, CAL_GYRO0_XOFF as calib gives them, units, figures', async () => {
  const { page } = lab;
  await openGyro(page);
  const ref = calibJson(['fit', 'gyro', await sessionFile()]);
  for (let i = 0; i < 3; i++) printed(await text(page, `#res-imu [data-q="gyro-K${i}"]`), ref.gyro.model.scale[i], `gyroscope K${i}`);
  const [name, offset] = ref.px4_params[0];
  assert.equal(name, 'CAL_GYRO0_XOFF');
  printed(await text(page, '#res-imu [data-q="CAL_GYRO0_XOFF"]'), offset, 'CAL_GYRO0_XOFF');
  assert.deepEqual(ref.ardupilot_params[0], ['INS_GYROFFS_X', offset], 'ArduPilot subtracts the same offset');
  printed(await text(page, '#res-imu [data-q="INS_GYROFFS_X"]'), offset, 'INS_GYROFFS_X');
  for (let i = 0; i < 3; i++) printed(await text(page, `#res-imu [data-q="acc-K${i}"]`), ref.acc.scale[i], `accelerometer K${i}`);
  const intervals = await page.$eval('#res-imu [data-q="intervals"]', (e) => Number(e.dataset.intervals));
  assert.equal(intervals, ref.intervals.length, 'the still intervals counted as calib counts them');
  const heads = await page.$$eval('#res-imu th', (ths) => ths.map((th) => th.textContent));
  assert.ok(heads.includes('b (rad/s)'), `a column header gives the gyroscope bias's unit: ${heads.join(' | ')}`);
  assert.match(await text(page, '#body-imu'), /PX4 stores the gyroscope's offsets only/);
  for (const id of ['plot-imu-series', 'plot-imu-turns', 'plot-imu-allan']) await notBlank(page, id);
  assert.ok(Number(await text(page, '#body-imu-noise [data-q="N-gyro-x"]')) > 0, 'the gyroscope\'s white noise is shown');
  // EKF2's gyroscope noise is the largest axis's density over √(10 ms), from the same table.
  const densities = await Promise.all(['x', 'y', 'z'].map(async (a) => Number(await text(page, `#body-imu-noise [data-q="N-gyro-${a}"]`))));
  const ekf2 = Number(await text(page, '#body-imu-noise [data-q="EKF2_GYR_NOISE"]'));
  assert.ok(Math.abs(ekf2 / (10 * Math.max(...densities)) - 1) < 1e-3, `EKF2_GYR_NOISE ${ekf2} against N ${densities}`);
  const unit = await page.$eval('#body-imu-noise [data-q="EKF2_GYR_NOISE"]', (td) => td.nextElementSibling?.textContent);
  assert.equal(unit, 'rad/s');
  assert.equal(await page.$('#res-imu [data-q="imu-notes"]'), null, 'rates in rad/s need no note');
});

labTest('the same session in deg/s is named, and PX4 still gets rad/s', async () => {
  const { page } = lab;
  const path = await sessionFile();
  const ref = calibJson(['fit', 'gyro', path]);
  const lines = readFileSync(path, 'utf8').trim().split('\n');
  const degrees = [lines[0], ...lines.slice(1).map((l) => {
    const v = l.split(',');
    return [...v.slice(0, 4), ...v.slice(4).map((x) => String((Number(x) * 180) / Math.PI))].join(',');
  })].join('\n');
  const since = await page.$eval('#res-imu', (e) => Number(e.dataset.count));
  await setFile(page, '#file-imu', 'session-deg.csv', `${degrees}\n`);
  await waitFit(page, 'imu', 'session-deg.csv', { since });
  const codes = await page.$$eval('#res-imu [data-q="imu-notes"] li', (lis) => lis.map((li) => li.dataset.code));
  assert.deepEqual(codes, ['gyro.degrees']);
  assert.match(await text(page, '#res-imu [data-q="imu-notes"]'), /deg\/s, not rad\/s/);
  const [, offset] = ref.px4_params[0];
  const shown = Number(await text(page, '#res-imu [data-q="CAL_GYRO0_XOFF"]'));
  assert.ok(Math.abs(shown - offset) < 1e-4, `CAL_GYRO0_XOFF ${shown} against ${offset} from the rad/s session`);
});

labTest('an accelerometer-only table says the gyroscope is missing, in the file box', async () => {
  const { page } = lab;
  const rows = Array.from({ length: 400 }, (_, k) => `${(k / 100).toFixed(2)} 0.1 -0.2 9.8`).join('\n');
  await setFile(page, '#file-imu', 'acc-only.txt', `${rows}\n`);
  await page.waitForFunction(() => !document.getElementById('err-imu-file').hidden, null, { timeout: 30000 });
  await idle(page);
  assert.match(await text(page, '#err-imu-file'), /no gyroscope/);
  assert.ok(await page.$eval('#err-imu-options', (e) => e.hidden), 'not in the settings box');
  assert.ok(await visible(page, '#stale-imu'), 'the last good result is marked stale');
  await page.click('#lang-toggle');
  assert.match(await text(page, '#err-imu-file'), /陀螺仪/, 'in Chinese too');
  await page.click('#lang-toggle');
});

/** The built-in session as imu_tk's two tables, `time ax ay az` and `time gx gy gz` (the first `records` only, if given). */
function imuTkTables(path, records = Infinity) {
  const rows = readFileSync(path, 'utf8').trim().split('\n').slice(1, 1 + records).map((l) => l.split(','));
  const table = (cols) => `${rows.map((v) => cols.map((c) => v[c]).join(' ')).join('\n')}\n`;
  return { acc: table([0, 1, 2, 3]), gyro: table([0, 4, 5, 6]) };
}

labTest('two imu_tk tables dropped on tab 5: the numbers a student reads are calib fit gyro\'s, and Kalibr\'s imu.yaml is calib allan\'s', async () => {
  const { page } = lab;
  const dir = tempDir();
  const session = await sessionFile();
  const { acc, gyro } = imuTkTables(session);
  const [accPath, gyroPath] = [join(dir, 'acc.txt'), join(dir, 'gyro.txt')];
  writeFileSync(accPath, acc);
  writeFileSync(gyroPath, gyro);
  const ref = calibJson(['fit', 'gyro', accPath, gyroPath]);
  const since = await page.$eval('#res-imu', (e) => Number(e.dataset.count));
  await dropFile(page, '#drop-imu', 'acc.txt', acc);
  await dropFile(page, '#drop-imu-gyro', 'gyro.txt', gyro);
  await waitFit(page, 'imu', 'acc.txt', { since });
  assert.equal(await page.$eval('#name-imu', (o) => o.value), 'acc.txt');
  assert.equal(await page.$eval('#name-imu-gyro', (o) => o.value), 'gyro.txt');
  assert.ok(await page.$eval('#err-imu-file', (e) => e.hidden), 'no file error once both tables are in');
  const intervals = await page.$eval('#res-imu [data-q="intervals"]', (e) => Number(e.dataset.intervals));
  assert.equal(intervals, ref.intervals.length, 'the still intervals as calib finds them');
  for (let i = 0; i < 3; i++) {
    printed(await text(page, `#res-imu [data-q="gyro-K${i}"]`), ref.gyro.model.scale[i], `gyroscope K${i}`);
    printed(await text(page, `#res-imu [data-q="gyro-b${i}"]`), ref.gyro.model.bias[i], `gyroscope b${i}`);
    printed(await text(page, `#res-imu [data-q="acc-K${i}"]`), ref.acc.scale[i], `accelerometer K${i}`);
    printed(await text(page, `#res-imu [data-q="acc-b${i}"]`), ref.acc.bias[i], `accelerometer b${i}`);
  }
  for (const [param, value] of [...ref.px4_params, ...ref.ardupilot_params]) printed(await text(page, `#res-imu [data-q="${param}"]`), value, param);
  for (const [i, n] of ref.gyro.param_names.entries()) printed(await text(page, `#res-imu [data-q="gyro-p-${n}"]`), ref.gyro.params[i], n);

  // The noise is the initial 30 s: calib allan on those records writes the same imu.yaml.
  const first = imuTkTables(session, 3000);
  const [acc30, gyro30, yamlPath] = [join(dir, 'acc30.txt'), join(dir, 'gyro30.txt'), join(dir, 'imu.yaml')];
  writeFileSync(acc30, first.acc);
  writeFileSync(gyro30, first.gyro);
  calibJson(['allan', acc30, gyro30, '--kalibr', yamlPath]);
  const yaml = await download(page, () => page.click('#imu-kalibr'));
  assert.equal(yaml.name, 'imu.yaml');
  assert.equal(yaml.bytes.toString('utf8'), readFileSync(yamlPath, 'utf8'), 'the page\'s imu.yaml is calib allan --kalibr\'s');
});

labTest('a field of tab 5 that is not a number is named in English and Chinese, and nothing is fitted with it', async () => {
  const { page } = lab;
  const since = await page.$eval('#res-imu', (e) => Number(e.dataset.count));
  await page.fill('#imu-g', '9.8x');
  await page.waitForFunction(() => !document.getElementById('err-imu-options').hidden, null, { timeout: 10000 });
  await idle(page);
  assert.match(await text(page, '#err-imu-options'), /Local gravity g is not a number \("9\.8x"\)/);
  assert.equal(await page.getAttribute('#imu-g', 'aria-invalid'), 'true', 'the field is marked');
  assert.equal(await page.$eval('#res-imu', (e) => Number(e.dataset.count)), since, 'no fit ran');
  assert.ok(await visible(page, '#stale-imu'), 'the last result is marked stale');
  await page.click('#lang-toggle');
  assert.match(await text(page, '#err-imu-options'), /当地重力加速度 g 不是数字/, 'in Chinese too');
  await page.click('#lang-toggle');
  await page.fill('#imu-initial', 'abc');
  await idle(page);
  assert.match(await text(page, '#err-imu-options'), /not a number/);
  await page.fill('#imu-g', '9.80665');
  await page.fill('#imu-initial', '30');
  await waitFit(page, 'imu', 'acc.txt', { since });
  assert.ok(await page.$eval('#err-imu-options', (e) => e.hidden), 'the message goes once the fields are numbers');
  assert.equal(await page.getAttribute('#imu-g', 'aria-invalid'), null);
});

labTest('the tab\'s fields come back after a reload', async () => {
  const { page } = lab;
  const since = await page.$eval('#res-imu', (e) => Number(e.dataset.count));
  await page.click('#sample-imu');
  await waitFit(page, 'imu', SAMPLE, { since });
  await page.fill('#imu-initial', '28');
  await page.waitForFunction(() => document.documentElement.dataset.saving !== '1');
  await page.reload({ waitUntil: 'load' });
  await waitReady(page);
  await page.waitForFunction(() => document.getElementById('panel-gyro').dataset.ready === '1', null, { timeout: 60000 });
  await waitFit(page, 'imu', SAMPLE);
  assert.equal(await page.inputValue('#imu-initial'), '28', 'the initial still period is kept');
  assert.ok(await page.$eval('#tab-gyro', (b) => b.getAttribute('aria-selected') === 'true'), 'tab 5 is open again');
});

pageChecksTest();
