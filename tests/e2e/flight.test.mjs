// Tab 6, the compass in flight: it opens with the simulated flight; the generated PX4 flight (crates/imucal/tests/fixtures,
// gen_flight.py) dropped on the tab gives what `calib fit flight --json` gives, to the
// printed digits: the mounting found, the fits' RMS, the proposed fit's parameters and PX4's
// and ArduPilot's; another fit chosen shows its own parameters; the downloads are the
// autopilots' files; a log without attitude says why; a place given in part is refused;
// the file and the fields come back after a reload; Chinese labels the same numbers.

import { after, before } from 'node:test';
import { join } from 'node:path';
import { readFileSync } from 'node:fs';
import { assert, calibJson, calibRun, download, labTest, notBlank, openLab, printed, repo, screenshot, setFile, tempDir, text, waitFit, idle, refit } from './helpers.mjs';

const FIXTURES = join(repo, 'crates/imucal/tests/fixtures');
const FLIGHT = 'flight-px4.ulg';

let lab;
before(async () => {
  lab = await openLab();
});
after(() => lab?.close());

async function openFlight(page) {
  await page.click('#tab-flight');
  await page.waitForFunction(() => document.getElementById('panel-flight')?.dataset.ready === '1', null, { timeout: 60000 });
}

labTest('tab 6 opens with the simulated flight: its mounting and offsets as calib finds them in calib simulate flight', async () => {
  const { page } = lab;
  await openFlight(page);
  await waitFit(page, 'flight', 'sample-flight-1.ulg');
  const path = join(tempDir(), 'sample-flight-1.ulg');
  calibRun(['simulate', 'flight', '--seed', '1', '--out', path, '--truth', `${path}.json`]);
  const ref = calibJson(['fit', 'flight', path]);
  const truth = JSON.parse(readFileSync(`${path}.json`, 'utf8'));
  assert.equal(ref.orientation.used, truth.mounting, 'calib finds the simulated mounting');
  assert.match(await text(page, '#res-flight [data-q="mounting"]'), new RegExp(`used ${truth.mounting} \\(`));
  for (const [n, v] of ref.px4_params.slice(0, 3)) printed(await text(page, `#res-flight [data-q="${n}"]`), v, n);
  assert.equal(await page.$eval('#res-flight [data-q="verdict"]', (e) => e.dataset.level), ref.verdict.level);
});

labTest('tab 6 calibrates a flight log as calib fit flight does: mounting, fits, parameters, figures', async () => {
  const { page } = lab;
  await setFile(page, '#file-flight', FLIGHT, readFileSync(join(FIXTURES, FLIGHT)));
  await waitFit(page, 'flight', FLIGHT);
  const ref = calibJson(['fit', 'flight', join(FIXTURES, FLIGHT)]);
  const mounting = await text(page, '#res-flight [data-q="mounting"]');
  assert.match(mounting, /configured 0 \(none\); best 2 \(yaw 90°\)/);
  assert.match(mounting, /used 2 \(yaw 90°\)/);
  for (let k = 0; k < ref.fits.length; k++) {
    printed(await text(page, `#res-flight [data-q="fit-rms-${k}"]`), 1000 * ref.fits[k].rms_gauss, `fit ${k}'s RMS (mG)`);
  }
  const proposed = await text(page, `#res-flight [data-q="fit-name-${ref.proposed}"]`);
  assert.equal(proposed, 'offsets + soft iron + interference (proposed)');
  const fit = ref.fits[ref.proposed];
  for (const [i, n] of fit.param_names.entries()) printed(await text(page, `#res-flight [data-q="p-${n}"]`), fit.params[i], n);
  for (const [n, v] of ref.px4_params) printed(await text(page, `#res-flight [data-q="${n}"]`), v, n);
  for (const [n, v] of ref.ardupilot_params) printed(await text(page, `#res-flight [data-q="${n}"]`), v, n);
  printed(await text(page, '#res-flight [data-q="heading-after"]'), ref.checks.heading_rms_after_deg, 'heading after');
  printed(await text(page, '#res-flight [data-q="coverage"]').then((s) => s.replace('%', '')), 100 * ref.checks.coverage, 'coverage');
  const verdict = await page.$eval('#res-flight [data-q="verdict"]', (e) => e.dataset.code);
  assert.equal(verdict, ref.verdict.reason.code);
  const heads = await page.$$eval('#res-flight th', (ths) => ths.map((th) => th.textContent));
  assert.ok(heads.includes('RMS field error (mG)'), `the RMS column names its unit: ${heads.join(' | ')}`);
  for (const id of ['plot-flight-error', 'plot-flight-heading', 'plot-flight-current', 'plot-flight-coverage']) await notBlank(page, id);
  await screenshot(page, 'tab-flight.png', { fullPage: true });

  // The downloads: PX4's .params with the rotation as an integer, ArduPilot's NAME,VALUE.
  const px4 = (await download(page, () => page.click('#flight-px4'))).bytes.toString();
  assert.match(px4, /\tCAL_MAG0_ROT\t2\t6\n/, px4);
  const ap = (await download(page, () => page.click('#flight-ardupilot'))).bytes.toString();
  assert.ok(ap.split('\n').includes('COMPASS_ORIENT,2'), ap);
  const csv = (await download(page, () => page.click('#flight-csv'))).bytes.toString();
  assert.equal(csv.trim().split('\n').length, 1 + ref.samples_used);

  // Another fit chosen: its parameters, not the proposal's.
  const offsets = ref.fits.findIndex((f) => f.variant.stage === 'offsets' && !f.variant.interference);
  await page.check(`#res-flight input[name="flight_fit"][value="${offsets}"]`);
  await idle(page);
  printed(await text(page, '#res-flight [data-q="CAL_MAG0_XOFF"]'), -ref.fits[offsets].offsets[0], 'CAL_MAG0_XOFF of the offsets fit');
  assert.equal(await text(page, '#res-flight [data-q="CAL_MAG0_XSCALE"]'), '1.000000');
});

labTest('tab 6 in Chinese labels the same numbers', async () => {
  const { page } = lab;
  await page.click('#lang-toggle');
  await idle(page);
  const heads = await page.$$eval('#res-flight th', (ths) => ths.map((th) => th.textContent));
  assert.ok(heads.includes('磁场误差均方根（毫高斯）'), heads.join(' | '));
  assert.match(await text(page, '#res-flight [data-q="mounting"]'), /已配置 0 \(none\)；最佳 2 \(yaw 90°\)/);
  await page.click('#lang-toggle');
  await idle(page);
});

labTest('tab 6: a place given in part is refused, a log without attitude says why, and a reload keeps the file', async () => {
  const { page } = lab;
  await openFlight(page);
  await page.fill('#flight-lat', '63.4');
  await idle(page);
  assert.match(await text(page, '#err-flight-options'), /latitude, longitude and date together/);
  assert.equal(await page.$eval('#stale-flight', (e) => e.hidden), false, 'the last result is marked stale');
  await refit(page, 'flight', () => page.fill('#flight-lat', ''));
  await page.reload();
  await openFlight(page);
  await waitFit(page, 'flight', FLIGHT);
  assert.match(await text(page, '#res-flight [data-q="mounting"]'), /used 2/);
  const bytes = readFileSync(join(FIXTURES, 'ulog-mag-only.ulg'));
  await setFile(page, '#file-flight', 'ulog-mag-only.ulg', bytes);
  await page.waitForFunction(() => !document.getElementById('err-flight-file').hidden, null, { timeout: 60000 });
  assert.match(await text(page, '#err-flight-file'), /the log has no attitude \(vehicle_attitude\)/);
});

labTest('tab 6: the magnetometer instance: not a whole number is refused, one the log lacks names those it has, 0 is used and named', async () => {
  const { page } = lab;
  await openFlight(page);
  await setFile(page, '#file-flight', FLIGHT, readFileSync(join(FIXTURES, FLIGHT)));
  await waitFit(page, 'flight', FLIGHT);
  await page.fill('#flight-instance', '1.5');
  await idle(page);
  assert.equal(await text(page, '#err-flight-options'), 'The magnetometer instance 1.5 is not a whole number from 0 to 255');
  assert.equal(await page.$eval('#flight-instance', (e) => e.getAttribute('aria-invalid')), 'true');
  await page.fill('#flight-instance', '1');
  await page.waitForFunction(() => ['err-flight-file', 'err-flight-fit'].some((id) => !document.getElementById(id).hidden), null, { timeout: 60000 });
  const shown = await page.$$eval('#err-flight-file, #err-flight-fit', (es) => es.filter((e) => !e.hidden).map((e) => e.textContent).join(' '));
  const ref = calibRun(['fit', 'flight', join(FIXTURES, FLIGHT), '--instance', '1']);
  assert.equal(ref.status, 1);
  assert.match(ref.stderr, /has no instance 1 with data \(instances: 0 \(1200\)\)/);
  assert.match(shown, /the ULog topic sensor_mag has no instance 1 with data \(instances: 0 \(1200\)\); choose one of those/);
  assert.ok(!/--instance/.test(shown), 'the page names no command-line flag');
  await refit(page, 'flight', () => page.fill('#flight-instance', '0'));
  assert.match(await text(page, '#res-flight [data-q="log"]'), /sensor_mag instance 0: /);
  assert.equal(await page.$eval('#flight-instance', (e) => e.getAttribute('aria-invalid')), null);
  await refit(page, 'flight', () => page.fill('#flight-instance', ''));
});
