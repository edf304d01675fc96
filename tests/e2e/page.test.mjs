// The page as a whole: the first visit, the language, a reload, the keyboard and narrow
// screens, offline use, and that nothing leaves 127.0.0.1 or lands in the console.

import { after, before } from 'node:test';
import {
  ACC_CAL, MAG_CAL, assert, course, courseDataTest, fill, firstVisit, fitCount, haveCourse, idle, labTest, near, notBlank, num, openLab,
  newSample, overflow, pageChecksTest, resize, saved, screenshot, serve, setFile, tempDir, text, waitFit, waitReady, root,
  courseAccLog, openLive,
} from './helpers.mjs';
import { createHash } from 'node:crypto';
import { appendFileSync, cpSync, readFileSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';

let lab;
before(async () => {
  lab = await openLab({ visit: false });
});
after(() => lab?.close());

courseDataTest();

labTest('the page loads with its module, makes no foreign request, and shows the sample on a first visit', async () => {
  const { page } = lab;
  await firstVisit(page, lab.url);
  const foreign = lab.requests.filter((u) => !u.startsWith(lab.url) && !u.startsWith('data:') && !u.startsWith('blob:'));
  assert.ok(!foreign.length, `requests outside the page's origin: ${foreign.join(', ')}`);
  assert.ok(await page.$('#res-acc .truth-wrap'), 'the simulated sample shows no true values beside the fitted ones');
  for (const [exp, unit] of [['acc', 'm/s²'], ['mag', 'gauss']]) {
    const heads = await page.$$eval(`#res-${exp} .truth thead th`, (ths) => ths.map((th) => th.textContent));
    assert.deepEqual(heads.slice(3), [`b true (${unit})`, `b fitted (${unit})`], `${exp} sample: the bias columns name their unit`);
    for (let i = 0; i < 3; i++) {
      near(await num(page, `#res-${exp} [data-q="fK${i}"]`), await num(page, `#res-${exp} [data-q="tK${i}"]`), 0.01, `${exp} sample: K${i} vs its true value`);
      near(await num(page, `#res-${exp} [data-q="fb${i}"]`), await num(page, `#res-${exp} [data-q="tb${i}"]`), exp === 'acc' ? 0.05 : 0.01, `${exp} sample: b${i} vs its true value`);
    }
  }
  await notBlank(page, 'plot-acc-series');
  await notBlank(page, 'plot-acc-resid');
});

labTest('#5 the subtitle names the model the lab fits, h = T K (x + b), in both languages', async () => {
  const { page } = lab;
  const model = /h\s*=\s*T\s*K\s*\(x\s*\+\s*b\)/;
  const enText = await text(page, '.subtitle');
  assert.match(enText, model, `the English subtitle: ${enText}`);
  const zhPage = lab.watch(await lab.context.newPage(), 'zh-subtitle');
  try {
    await zhPage.goto(`${lab.url}?lang=zh`);
    await waitReady(zhPage);
    const zh = await text(zhPage, '.subtitle');
    assert.match(zh, /[\u4e00-\u9fff]/, `the subtitle under ?lang=zh is in Chinese: ${zh}`);
    assert.match(zh, model, `the Chinese subtitle: ${zh}`);
  } finally {
    await zhPage.close();
  }
});

labTest('language: the switch, ?lang=zh, and error messages in Chinese', async () => {
  const { page } = lab;
  await page.click('#lang-toggle');
  await page.waitForFunction(() => document.documentElement.lang.startsWith('zh'));
  assert.match(await text(page, '#tab-acc'), /加速度计/, 'tab 1 in Chinese');
  assert.match(await text(page, '#tab-mag'), /磁力计/, 'tab 3 in Chinese');
  assert.match(await text(page, '#res-acc'), /刻度因子|零偏/, 'result labels in Chinese');
  await setFile(page, '#file-att', 'garbage.bin', Buffer.from([1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18]));
  await page.waitForFunction(() => !document.getElementById('err-att-file').hidden, null, { timeout: 15000 });
  const zh = await text(page, '#err-att-file');
  assert.match(zh, /[\u4e00-\u9fff]/, `the error message is not in Chinese: ${zh}`);
  await page.click('#lang-toggle');
  await page.waitForFunction(() => document.documentElement.lang === 'en');
  const enText = await text(page, '#err-att-file');
  assert.ok(!/[\u4e00-\u9fff]/.test(enText) && enText.length > 5, `the same error in English: ${enText}`);
  if (haveCourse) {
    await setFile(page, '#file-att', 'accdata.mat', course('accdata.mat'));
    await page.waitForFunction(() => document.getElementById('err-att-file').hidden, null, { timeout: 15000 });
  }
  const other = lab.watch(await lab.context.newPage(), 'zh');
  await other.goto(`${lab.url}?lang=zh`);
  await waitReady(other);
  assert.match(await text(other, '#tab-acc'), /加速度计/, '?lang=zh opens in Chinese');
  assert.equal(await other.$eval('#lang-toggle', (b) => b.textContent), 'English', 'the switch offers English');
  await other.close();
  await idle(page);
});

labTest('reload: form values, the chosen tab and the last loaded files come back', async () => {
  const { page } = lab;
  // The course files with their CAL values, as a student leaves the lab.
  await page.click('#tab-acc');
  if (haveCourse) {
    await courseAccLog(page);
  } else {
    await fill(page, ACC_CAL);
    await idle(page);
  }
  await page.click('#tab-mag');
  if (haveCourse) {
    const since = await fitCount(page, 'mag');
    await setFile(page, '#file-mag', 'e3_m_A.bin', course('e3_m_A.bin'));
    await fill(page, MAG_CAL);
    await waitFit(page, 'mag', 'e3_m_A.bin', { since });
  } else {
    await fill(page, MAG_CAL);
    await idle(page);
  }
  await page.selectOption('#opt-model', 'diag');
  await idle(page);
  await saved(page);
  const kBefore = await num(page, '#res-acc [data-q="K0"]');
  await page.reload();
  await waitReady(page);
  await idle(page);
  assert.equal(await page.getAttribute('#tab-mag', 'aria-selected'), 'true', 'the magnetometer tab is selected again');
  for (const [k, v] of Object.entries(ACC_CAL)) assert.equal(await page.inputValue(`[name="${k}"]`), v, `${k} kept`);
  assert.equal(await page.inputValue('[name="CAL_MAG0_XOFF"]'), '0.064', 'CAL_MAG0_XOFF kept');
  if (haveCourse) {
    await page.waitForFunction((n) => document.getElementById('res-acc').dataset.file === n, 'e_acc1_A.bin', { timeout: 30000 });
    assert.equal(await page.$eval('#name-mag', (o) => o.value), 'e3_m_A.bin', 'the magnetometer file is back');
  }
  await idle(page);
  near(await num(page, '#res-acc [data-q="K0"]'), kBefore, 1e-12, 'the same result after the reload');
});

labTest('keyboard and layout: tabs with the arrow keys, a label on every input, readable at 360 px', async () => {
  const { page } = lab;
  await page.focus('#tab-mag');
  await page.keyboard.press('ArrowLeft');
  assert.equal(await page.getAttribute('#tab-g', 'aria-selected'), 'true', 'ArrowLeft selects the previous tab');
  assert.ok(await page.evaluate(() => document.activeElement.id === 'tab-g'), 'and focuses it');
  await page.keyboard.press('Home');
  assert.equal(await page.getAttribute('#tab-acc', 'aria-selected'), 'true', 'Home selects the first tab');
  const unlabelled = await page.evaluate(() =>
    [...document.querySelectorAll('input, select, textarea')]
      .filter((i) => !(i.labels && i.labels.length) && !i.getAttribute('aria-label') && !i.getAttribute('aria-labelledby'))
      .map((i) => i.id || i.name),
  );
  assert.ok(!unlabelled.length, `inputs without a label: ${unlabelled.join(', ')}`);
  await idle(page);
  await resize(page, { width: 360, height: 780 }, 'plot-acc-resid');
  const sideways = await overflow(page);
  assert.ok(sideways <= 1, `the page scrolls sideways by ${sideways} px at 360 px`);
  await notBlank(page, 'plot-acc-resid');
  await screenshot(page, 'narrow-360.png');
  await page.click('#large-toggle');
  await resize(page, { width: 1280, height: 900 }, 'plot-acc-resid');
  await screenshot(page, 'large-type.png', { fullPage: false });
  await page.click('#large-toggle');
  await idle(page);
});

labTest('offline: the first visit caches what it shows, the next one the capture tab too; then everything works with no network', async () => {
  const server = await serve(root);
  const context = await lab.newContext();
  // Which of these paths the lab's one cache holds.
  const inCache = (page, paths) =>
    page.evaluate(async (paths) => {
      const key = (await caches.keys()).find((k) => k.startsWith('imucal-'));
      if (!key) return paths.map(() => false);
      const cache = await caches.open(key);
      return Promise.all(paths.map(async (p) => Boolean(await cache.match(new URL(p, location.href).href))));
    }, paths);
  const FIRST = ['index.html', 'web/main.js', 'web/worker.js', 'web/pkg/imucal_wasm_bg.wasm'];
  const LATER = ['web/tab-live.js', 'web/live-session.js', 'web/live-link.js', 'web/live-view.js', 'web/live-pose.js', 'web/live-gyro.js', 'web/live-files.js', 'web/serial.js', 'web/i18n-live.js', 'web/board.js', 'web/pkg/imucal_live_wasm.js', 'web/pkg/imucal_live_wasm_bg.wasm'];
  try {
    const page = lab.watch(await context.newPage(), 'offline');
    lab.shot = page;
    await page.goto(server.url, { waitUntil: 'load' });
    await waitReady(page);
    await page.waitForFunction(() => document.getElementById('res-acc').dataset.file, null, { timeout: 60000 });
    await page.evaluate(() => navigator.serviceWorker.ready.then(() => true));
    await page.waitForFunction(() => navigator.serviceWorker.controller, null, { timeout: 15000 });
    const script = await page.evaluate(() => navigator.serviceWorker.controller.scriptURL);
    assert.equal(script, new URL('sw.js', server.url).href, `the service worker beside index.html controls the page: ${script}`);
    await page.waitForFunction(async (need) => {
      const key = (await caches.keys()).find((k) => k.startsWith('imucal-'));
      const cache = key && (await caches.open(key));
      return cache && (await Promise.all(need.map((p) => cache.match(new URL(p, location.href).href)))).every(Boolean);
    }, FIRST, { timeout: 15000, polling: 100 });
    assert.deepEqual(await inCache(page, LATER), LATER.map(() => false), 'the first visit does not fetch the capture tab');
    // The next visit, still online: the capture tab's files join the cache.
    await idle(page);
    await saved(page);
    await page.reload({ waitUntil: 'load' });
    await waitReady(page);
    await page.waitForFunction(async (need) => {
      const key = (await caches.keys()).find((k) => k.startsWith('imucal-'));
      const cache = key && (await caches.open(key));
      return cache && (await Promise.all(need.map((p) => cache.match(new URL(p, location.href).href)))).every(Boolean);
    }, LATER, { timeout: 15000, polling: 100 });
    await idle(page);
    await saved(page);
    await context.setOffline(true);
    await server.close();
    await page.reload({ waitUntil: 'load' });
    await waitReady(page);
    await page.waitForFunction(() => document.getElementById('res-acc').dataset.file, null, { timeout: 60000 });
    await idle(page);
    await newSample(page, 'acc');
    for (let i = 0; i < 3; i++) near(await num(page, `#res-acc [data-q="fK${i}"]`), await num(page, `#res-acc [data-q="tK${i}"]`), 0.01, `offline fit: K${i} vs its true value`);
    await notBlank(page, 'plot-acc-resid');
    await openLive(page);
    assert.equal((await page.$$('#live-guide li.pose')).length, 10, 'the live tab works offline too');
  } finally {
    lab.shot = null;
    await context.close();
    await server.close().catch(() => {});
  }
});

labTest('offline: a capture tab never opened online says so, in plain words', async () => {
  const server = await serve(root);
  const context = await lab.newContext();
  try {
    // Not watched: the failed fetch of the tab's files is the console error this test causes.
    const page = await context.newPage();
    await page.goto(server.url, { waitUntil: 'load' });
    await waitReady(page);
    await page.waitForFunction(() => navigator.serviceWorker.controller, null, { timeout: 15000 });
    await idle(page);
    await context.setOffline(true);
    await server.close();
    await page.click('#tab-live');
    await page.waitForFunction(() => !document.getElementById('live-unavailable').hidden, null, { timeout: 15000 });
    assert.match(await text(page, '#live-unavailable'), /open it once while online/);
    assert.equal(await page.$$eval('#live-guide li.pose', (l) => l.length), 0, 'no half-loaded capture tab');
  } finally {
    await context.close();
    await server.close().catch(() => {});
  }
});

labTest('offline: a new build of the lab replaces the cached one whole, never file by file', async () => {
  // A copy of the lab, so its files can change as a course site's update would.
  const copy = tempDir();
  for (const f of ['index.html', 'sw.js', 'web']) cpSync(join(root, f), join(copy, f), { recursive: true });
  const server = await serve(copy);
  const context = await lab.newContext();
  const cached = (page) =>
    page.evaluate(async () => {
      const keys = (await caches.keys()).filter((k) => k.startsWith('imucal-'));
      const cache = keys.length === 1 ? await caches.open(keys[0]) : null;
      const css = cache ? await (await cache.match(new URL('web/style.css', location.href).href))?.text() : null;
      return { keys, css };
    });
  try {
    const page = lab.watch(await context.newPage(), 'sw-update');
    await page.goto(server.url, { waitUntil: 'load' });
    await waitReady(page);
    await page.waitForFunction(() => navigator.serviceWorker.controller, null, { timeout: 15000 });
    const build = (text) => /self\.BUILD = '([^']+)'/.exec(text)[1];
    const first = build(readFileSync(join(copy, 'web/pkg/build.js'), 'utf8'));
    const before = await cached(page);
    assert.deepEqual(before.keys, [`imucal-${first}`], 'the first build is cached under its hash');

    // A build half copied to the server: build.js names a new build, but one of its files
    // still has the old bytes. That build never installs; the cached one stays, whole.
    const sha = (file) => createHash('sha256').update(readFileSync(join(copy, file))).digest('hex').slice(0, 16);
    const oldCss = sha('web/style.css');
    const manifest = readFileSync(join(copy, 'web/pkg/build.js'), 'utf8');
    assert.ok(manifest.includes(`"web/style.css": "${oldCss}"`), 'build.js names each file\'s SHA-256');
    writeFileSync(join(copy, 'web/pkg/build.js'), manifest.replace(first, 'half-build').replace(oldCss, '0123456789abcdef'));
    const update = () =>
      page.evaluate(async () => {
        const reg = await navigator.serviceWorker.getRegistration();
        await reg.update();
        const w = reg.installing;
        if (w) await new Promise((r) => w.addEventListener('statechange', () => ['redundant', 'activated'].includes(w.state) && r()));
        return w?.state ?? null;
      });
    assert.equal(await update(), 'redundant', 'a build whose files are not all its own does not install');
    assert.deepEqual((await cached(page)).keys, [`imucal-${first}`], 'the cached build stays in use');

    // The next build: one file changed, and build.js names the build and that file's SHA-256
    // anew (as `make wasm` does).
    appendFileSync(join(copy, 'web/style.css'), '\n/* the next build */\n');
    writeFileSync(join(copy, 'web/pkg/build.js'), manifest.replace(first, 'next-build').replace(oldCss, sha('web/style.css')));
    await update();
    // The new service worker caches the new build whole, takes over, then drops the old cache.
    await page.waitForFunction(() => {
      caches.keys().then((k) => (window.__keys = k.filter((x) => x.startsWith('imucal-'))));
      return window.__keys?.length === 1 && window.__keys[0] === 'imucal-next-build';
    }, null, { timeout: 20000, polling: 100 });
    const after = await cached(page);
    assert.deepEqual(after.keys, ['imucal-next-build'], 'the old build is gone once the new one is cached');
    assert.match(after.css, /the next build/, 'the new cache holds the new files');
    assert.doesNotMatch(before.css, /the next build/, 'the old cache held the old files');
  } finally {
    await context.close();
    await server.close().catch(() => {});
  }
});

pageChecksTest();
