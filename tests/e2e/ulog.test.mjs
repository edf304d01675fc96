// PX4 ULog (.ulg) dropped on the page: tab 1 reads sensor_accel, tab 3 sensor_mag, and a log
// with only PX4's calibrated topics (sensor_combined) is undone with the log's own CAL_ACC0_*.
// The logs are written by the committed generator (crates/imucal/tests/fixtures/gen_ulog.py
// --flight: poses held still with K and b known, a turn over a sphere for the magnetometer);
// the numbers the page shows are compared with `calib fit … --json` on the same file.
import { after, before } from 'node:test';
import { execFileSync } from 'node:child_process';
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import {
  assert, calibJson, dropFile, fitCount, idle, labTest, openLab, pageChecksTest, printed, repo, tempDir, text, waitFit,
} from './helpers.mjs';

const GEN = join(repo, 'crates/imucal/tests/fixtures/gen_ulog.py');
const dir = tempDir();

/** The generator's calibration session with `n` accelerometer samples. */
function flight(name, n, ...flags) {
  const path = join(dir, name);
  execFileSync('python3', [GEN, '--flight', path, String(n), ...flags]);
  return path;
}

let lab;
let raw;
let calibrated;
before(async () => {
  raw = flight('flight.ulg', 8000);
  calibrated = flight('calibrated-only.ulg', 8000, '--calibrated-only');
  lab = await openLab();
});
after(() => lab?.close());

/** Drops `path` on tab `exp` and waits for its fit. */
async function drop(page, exp, path) {
  const name = path.split('/').pop();
  await page.click(`#tab-${exp}`);
  await idle(page);
  const since = await fitCount(page, exp);
  await dropFile(page, `#drop-${exp}`, name, readFileSync(path));
  await waitFit(page, exp, name, { since });
  await idle(page);
}

/** K and b on the page against calib's scale and bias, to the printed digits. */
async function sameAsCalib(page, exp, fit) {
  for (let a = 0; a < 3; a++) {
    printed(await text(page, `#res-${exp} [data-q="K${a}"]`), fit.report.scale[a], `${exp} K${'xyz'[a]}`);
    printed(await text(page, `#res-${exp} [data-q="b${a}"]`), fit.report.bias[a], `${exp} b${'xyz'[a]}`);
  }
  printed(await text(page, `#res-${exp} [data-q="cost_after"]`), fit.report.cost_after, `${exp} cost after`);
}

const warnings = (page, exp) => page.$$eval(`#warn-${exp}-file li`, (li) => li.map((e) => e.textContent));

labTest('a ULog in tab 1: sensor_accel read, its topic and parameters in the file panel, the fit equal to calib', async () => {
  const { page } = lab;
  await drop(page, 'acc', raw);
  assert.equal(await text(page, '#hdr-acc [data-q="format"]'), 'ULOG', 'header format');
  assert.equal((await text(page, '#hdr-acc [data-q="records"]')).replace(/\D/g, ''), '8000', 'header records');
  assert.match(await text(page, '#hdr-acc [data-q="ulog_topic"]'), /^read sensor_accel instance 0 \(8000 samples at 200\.000 Hz, raw/, 'the topic row');
  assert.match(await text(page, '#hdr-acc [data-q="ulog_params"]'), /CAL_ACC0_XOFF = 0\.12\b/, "the log's parameters");
  assert.match(await text(page, '#hdr-acc [data-q="role-0"]'), /accelerometer/, 'fields 1–3 are the accelerometer');
  await sameAsCalib(page, 'acc', calibJson(['fit', 'acc', raw]));
});

labTest('a ULog in tab 3: sensor_mag read, the fit equal to calib', async () => {
  const { page } = lab;
  await drop(page, 'mag', raw);
  assert.match(await text(page, '#hdr-mag [data-q="ulog_topic"]'), /^read sensor_mag instance 0 \(2000 samples at 50\.000 Hz/, 'the topic row');
  assert.match(await text(page, '#hdr-mag [data-q="ulog_params"]'), /CAL_MAG0_XOFF = 0\.05\b/, "the log's magnetometer parameters");
  assert.doesNotMatch(await text(page, '#hdr-mag [data-q="ulog_params"]'), /CAL_ACC0/, 'only the magnetometer parameters');
  await sameAsCalib(page, 'mag', calibJson(['fit', 'mag', raw]));
});

labTest("a ULog with only sensor_combined: PX4's calibration undone with the log's CAL_ACC0_*, as calib undoes it", async () => {
  const { page } = lab;
  await drop(page, 'acc', calibrated);
  assert.match(await text(page, '#hdr-acc [data-q="ulog_topic"]'), /^read sensor_combined instance 0 .*calibrated by PX4/, 'the topic row');
  assert.ok((await warnings(page, 'acc')).some((w) => /CAL_ACC0_\* \(XOFF=0\.12, XSCALE=1\.004/.test(w)), 'the panel says which calibration is undone');
  // The fields hold the log's own values, marked as the log's, and nothing says none are known.
  assert.equal(await page.$eval('[name="CAL_ACC0_XOFF"]', (e) => e.value), '0.12', "CAL_ACC0_XOFF is the log's");
  assert.equal(await page.$eval('[name="CAL_ACC0_ZSCALE"]', (e) => e.value), '0.991', "CAL_ACC0_ZSCALE is the log's");
  assert.equal(await page.$eval('#cal-from-acc', (e) => e.dataset.source), 'log');
  assert.match(await text(page, '#cal-from-acc'), /^Values from calibrated-only\.ulg itself: PX4 calibrated its sensor_combined/);
  const fit = calibJson(['fit', 'acc', calibrated]);
  assert.equal(fit.warnings[1].code, 'ulog.calibration');
  await sameAsCalib(page, 'acc', fit);
  // The generator's truth, through PX4's calibration and back.
  for (const [a, k] of [1.012, 0.987, 1.004].entries()) assert.ok(Math.abs(fit.report.scale[a] - k) < 3e-4, `K${a} ${fit.report.scale[a]} vs ${k}`);
});

labTest("an ArduPilot DataFlash log in tab 1: IMU read, INS_ACC* undone, the fit equal to calib", async () => {
  const { page } = lab;
  const df = join(repo, 'crates/imucal/tests/fixtures/dataflash-reference.bin');
  await drop(page, 'acc', df);
  assert.equal(await text(page, '#hdr-acc [data-q="format"]'), 'DATAFLASH', 'header format');
  assert.match(await text(page, '#hdr-acc [data-q="ulog_topic"]'), /^read IMU instance 0 \(24 samples at 200\.000 Hz, corrected by ArduPilot/, 'the topic row');
  assert.match(await text(page, '#hdr-acc [data-q="ulog_params"]'), /INS_ACCSCAL_Z = 0\.991(,|$)/, "the log's INS_ACC* parameters");
  await sameAsCalib(page, 'acc', calibJson(['fit', 'acc', df]));
});

pageChecksTest();
