// Tab 4's gyroscope mode from a stand-in Pixhawk (calib simulate gyro --serial): the guide
// names the steps and one tile per turn; each turn is said as it is recorded; the cable is
// pulled half way and the capture goes on; the finished session goes to tab 5, which fits
// it as calib fit gyro fits calib capture gyro's table of the same bytes.

import { after, before } from 'node:test';
import { join } from 'node:path';
import { readFileSync } from 'node:fs';
import { LIVE_SEED, assert, calibJson, download, firstVisit, labTest, near, openLab, openLive, pixhawkContext, printed, simulatedSession, text, waitFit } from './helpers.mjs';

let lab;
before(async () => {
  lab = await openLab({ visit: false });
});
after(() => lab?.close());

labTest('live capture, gyroscope mode: hold, turn, hold; each turn is counted and tab 5 fits the session as calib does', async () => {
  const session = simulatedSession('gyro', LIVE_SEED);
  const context = await pixhawkContext(lab, session.stream, { chunk: 4096, delayMs: 8, vendor: 0x26ac });
  try {
    const page = lab.watch(await context.newPage(), 'live-gyro');
    lab.shot = page;
    await firstVisit(page, lab.url);
    await openLive(page);
    await page.waitForFunction(() => !document.getElementById('live-connect').disabled, null, { timeout: 15000 });
    await page.check('input[name="live-sensor"][value="gyro"]');
    await page.waitForFunction(() => document.querySelectorAll('#live-turns li.turn').length === 12, null, { timeout: 5000 });
    const steps = await text(page, '#live-guide .gyro-steps');
    assert.ok(/30 s/.test(steps) && /2 s/.test(steps) && /30°/.test(steps), `the steps give the core's hold times and tilt: ${steps}`);
    assert.match(await text(page, '#live-guide'), /to add to the board's current CAL_GYRO0_\* values/, 'the guide says the stream is already calibrated');

    // Half the stream, then the cable is pulled: the turns so far are shown and kept.
    const half = Math.floor(session.stream.length / 2);
    await page.evaluate((to) => {
      window.__serialPlan = { from: 0, to, end: 'lost' };
    }, half);
    await page.click('#live-connect');
    await page.waitForFunction(() => /disconnected|断开/.test(document.getElementById('live-msg').textContent), null, { timeout: 60000 });
    // The message is set as the cable goes, the panel on the view's next tick: wait until
    // the count shows the turns the message says were kept, then read all three at once.
    await page.waitForFunction(() => {
      const kept = /its (\d+) turns are kept/.exec(document.getElementById('live-msg').textContent);
      return kept !== null && document.getElementById('live-count').dataset.n === kept[1];
    }, null, { timeout: 15000 });
    const seen = await page.evaluate(() => ({
      n: Number(document.getElementById('live-count').dataset.n),
      count: document.getElementById('live-count').textContent.trim(),
      lit: document.querySelectorAll('#live-turns li.turn.lit').length,
      msg: document.getElementById('live-msg').textContent,
    }));
    const n = seen.n;
    assert.ok(n >= 2 && n < 12, `some turns before the cable was pulled: ${n}`);
    assert.match(seen.count, new RegExp(`^${n} of 12 turns$`));
    assert.equal(seen.lit, n, 'one tile lit per turn recorded');
    assert.match(seen.msg, new RegExp(`its ${n} turns are kept`), 'the loss says what was kept');

    // Plugged in again: the stream goes on, and the session ends with its twelfth turn.
    await page.evaluate((from) => {
      window.__serialPlan = { from, end: 'hold' };
    }, half);
    const notes = [];
    await page.exposeFunction('__note', (s) => notes.push(s));
    await page.evaluate(() => {
      new MutationObserver(() => window.__note(document.getElementById('live-state').textContent)).observe(document.getElementById('live-state'), { childList: true, characterData: true, subtree: true });
    });
    await page.click('#live-connect');
    await page.waitForFunction(() => document.getElementById('tab-gyro').getAttribute('aria-selected') === 'true', null, { timeout: 90000 });
    assert.ok(notes.some((s) => /Turn recorded: \d+ of 12 \(\d+°\)/.test(s)), `each turn is said as it is recorded: ${notes.slice(-5).join(' | ')}`);
    await page.waitForFunction(() => /^live-gyro-\d{8}-\d{6}\.csv$/.test(/** @type {HTMLOutputElement} */ (document.getElementById('name-imu'))?.value ?? ''), null, { timeout: 60000 });
    const name = await page.$eval('#name-imu', (o) => o.value);
    await waitFit(page, 'imu', name);

    // calib: the same bytes captured, and that table fitted.
    const table = join(session.dir, 'capture-gyro.csv');
    const summary = calibJson(['capture', 'gyro', session.file, '--out', table]);
    assert.deepEqual([summary.kept, summary.done], [12, true]);
    const ref = calibJson(['fit', 'gyro', table]);
    for (let i = 0; i < 3; i++) printed(await text(page, `#res-imu [data-q="gyro-K${i}"]`), ref.gyro.model.scale[i], `gyroscope K${i}`);
    for (const [param, value] of ref.px4_params) printed(await text(page, `#res-imu [data-q="${param}"]`), value, param);
    const intervals = await page.$eval('#res-imu [data-q="intervals"]', (e) => Number(e.dataset.intervals));
    assert.equal(intervals, ref.intervals.length, 'the still intervals as calib finds them');
    // PX4's offsets are −b of the simulated gyroscope.
    for (let i = 0; i < 3; i++) near(ref.px4_params[i][1], -session.truth.gyro.bias[i], 1e-3, `CAL_GYRO0 offset ${i}`);

    // The capture's table, downloaded from tab 4, is calib capture gyro's byte for byte.
    await openLive(page);
    assert.match(await text(page, '#live-count'), /^12 of 12 turns$/);
    assert.match(await text(page, '#live-state'), /Sent to tab 5/);
    const csv = await download(page, () => page.click('#live-csv'));
    assert.match(csv.name, /^live-gyro-.*\.csv$/);
    assert.ok(csv.bytes.equals(readFileSync(table)), 'the page\'s table is calib capture gyro\'s');
  } finally {
    lab.shot = null;
    await context.close();
  }
});
