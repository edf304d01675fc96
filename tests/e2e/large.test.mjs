// A 1,000,000-sample magnetometer fit: progress per iteration, a responsive page, and a
// cancel that keeps the last good result.

import { after, before } from 'node:test';
import {
  MAG_CAL, assert, chooseBig, course, courseDataTest, fill, fitCount, haveCourse, idle, labTest, makeBigLog, near, newSample, num, openLab,
  pageChecksTest, setFile, text, waitFit,
} from './helpers.mjs';

let lab;
before(async () => {
  lab = await openLab();
  // Tab 3 with the course's CAL_MAG0_* typed in, as after the design experiment.
  await lab.page.click('#tab-mag');
  await fill(lab.page, MAG_CAL);
  await idle(lab.page);
});
after(() => lab?.close());

courseDataTest();

labTest('a 1,000,000-sample fit shows progress, keeps the page responsive, and can be cancelled', async () => {
  const { page } = lab;
  await page.click('#tab-mag');
  await idle(page);
  await makeBigLog(page, 1_000_000);
  await page.evaluate(() => {
    const m = (window.__monitor = { gaps: [], texts: [], ticks: 0, last: performance.now(), on: true });
    const frame = () => {
      const now = performance.now();
      m.gaps.push(now - m.last);
      m.last = now;
      if (m.on) requestAnimationFrame(frame);
    };
    requestAnimationFrame(frame);
    m.timer = setInterval(() => m.ticks++, 50);
    const out = document.getElementById('prog-mag-text');
    new MutationObserver(() => m.texts.push(out.textContent)).observe(out, { childList: true, characterData: true, subtree: true });
  });
  const t0 = Date.now();
  const since = await fitCount(page, 'mag');
  await chooseBig(page, '#file-mag');
  await waitFit(page, 'mag', 'million.bin', { since, timeout: 180000 });
  const seconds = (Date.now() - t0) / 1000;
  const mon = await page.evaluate(() => {
    const m = window.__monitor;
    m.on = false;
    clearInterval(m.timer);
    return { gaps: m.gaps, texts: m.texts, ticks: m.ticks };
  });
  const iterTexts = [...new Set(mon.texts.filter((s) => /Iteration|迭代/.test(s)))];
  assert.ok(iterTexts.length >= 2, `progress did not update per iteration: ${JSON.stringify(mon.texts.slice(0, 8))}`);
  const worst = Math.max(...mon.gaps.slice(1));
  console.log(`# 1e6 samples: ${seconds.toFixed(1)} s, ${iterTexts.length} progress updates, ${mon.ticks} timer ticks, worst frame gap ${worst.toFixed(0)} ms`);
  assert.ok(worst < 500, `the main thread froze for ${worst.toFixed(0)} ms`);
  assert.ok(mon.ticks >= Math.floor((seconds * 1000) / 50 / 4), `timer ticks ${mon.ticks} in ${seconds} s: the main thread was blocked`);
  assert.equal(await text(page, '#res-mag [data-q="points"]'), '1000000', 'all 1,000,000 samples fitted');
  const bigK = await num(page, '#res-mag [data-q="K0"]');

  // A second long fit, cancelled while it runs: the last good result stays and is marked stale.
  await page.fill('[name="CAL_MAG0_XOFF"]', '0.07');
  await page.waitForFunction(() => /Iteration|迭代/.test(document.getElementById('prog-mag-text').textContent) && !document.getElementById('cancel-mag').hidden, null, { timeout: 60000, polling: 20 });
  await page.click('#cancel-mag');
  await page.waitForFunction(() => !document.getElementById('stale-mag').hidden, null, { timeout: 5000 });
  assert.match(await text(page, '#prog-mag-text'), /Cancelled|取消/, 'the page says the fit was cancelled');
  near(await num(page, '#res-mag [data-q="K0"]'), bigK, 1e-12, 'the last good result is kept after cancelling');
  // A fresh worker answers again, on the same dropped file: the page kept the File, not a
  // copy of its bytes, and the new worker gets it read again.
  const refit = await fitCount(page, 'mag');
  await page.fill('[name="CAL_MAG0_XOFF"]', String(MAG_CAL.CAL_MAG0_XOFF));
  await waitFit(page, 'mag', 'million.bin', { since: refit, timeout: 180000 });
  assert.equal(await text(page, '#res-mag [data-q="points"]'), '1000000', 'the restarted worker has the whole file');
  near(await num(page, '#res-mag [data-q="K0"]'), bigK, 1e-12, 'the same file and CAL give the same K after the restart');
  if (haveCourse) {
    const again = await fitCount(page, 'mag');
    await setFile(page, '#file-mag', 'e3_m_A.bin', course('e3_m_A.bin'));
    await waitFit(page, 'mag', 'e3_m_A.bin', { since: again });
    near(await num(page, '#res-mag [data-q="K0"]'), 0.9853, 6e-5, 'magnetometer after the restart');
  } else {
    await newSample(page, 'mag');
  }
  assert.ok(await page.$eval('#stale-mag', (e) => e.hidden), 'not stale after a good fit');
});

pageChecksTest();
