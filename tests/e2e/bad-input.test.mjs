// What a student may drop on the page by mistake: a wrong file, a truncated log, a field
// that is not a number, too few points, degenerate points; issue 10's #6 (a log of zeros, a
// constant log) and #10 (a log dropped on the .params input).

import { after, before } from 'node:test';
import {
  ACC_CAL, assert, calibRun, course, courseDataTest, dropFile, fitCount, haveCourse, idle, kb, labTest, mwlog, near, newSample, num,
  openLab, pageChecksTest, setFile, text, visible, waitFit, waitReady, artifact,
  COURSE_FILES, needs,
  courseAccLog,
} from './helpers.mjs';

let lab;
before(async () => {
  lab = await openLab();
  const { page } = lab;
  if (haveCourse) {
    await courseAccLog(page);
  }
});
after(() => lab?.close());

courseDataTest();

/** Back to a good file in tab 1. */
async function good(page) {
  if (haveCourse) {
    const since = await fitCount(page, 'acc');
    await setFile(page, '#file-acc', 'e_acc1_A.bin', course('e_acc1_A.bin'));
    await waitFit(page, 'acc', 'e_acc1_A.bin', { since });
  } else {
    await newSample(page, 'acc');
  }
}

labTest('bad input: a wrong file, a truncated log, a NaN field, too few points, degenerate points', async () => {
  const { page } = lab;
  await page.click('#tab-acc');
  await idle(page);
  const base = haveCourse ? course('e_acc1_A.bin') : null;
  const before = await kb(page, '#res-acc');
  const goodName = await page.$eval('#res-acc', (e) => e.dataset.file);
  try {
    // 1. Not a log at all.
    await setFile(page, '#file-acc', 'notes.bin', Buffer.from('These are my lecture notes, not a Pixhawk log.\n'.repeat(20)));
    await page.waitForFunction(() => !document.getElementById('err-acc-file').hidden, null, { timeout: 15000 });
    await idle(page);
    const msg = await text(page, '#err-acc-file');
    assert.ok(msg.length > 10, 'a wrong file gives a message next to the file input');
    assert.ok(await visible(page, '#stale-acc'), 'the last good result is marked stale');
    near(await num(page, '#res-acc [data-q="K0"]'), before.K0, 1e-12, 'the last good result is kept');

    // 2. A truncated log: a clear message or warning, never silence.
    if (base) {
      await setFile(page, '#file-acc', 'truncated.bin', base.subarray(0, base.length - 7));
      await page.waitForFunction(() => !document.getElementById('err-acc-file').hidden || document.querySelectorAll('#warn-acc-file li').length > 0, null, { timeout: 15000 });
      await idle(page);
    }

    // 3. A field that is not a number.
    await good(page);
    await page.fill('[name="CAL_ACC0_XOFF"]', 'abc');
    await page.waitForFunction(() => !document.getElementById('err-acc-cal').hidden, null, { timeout: 5000 });
    await idle(page);
    assert.match(await text(page, '#err-acc-cal'), /CAL_ACC0_XOFF/, 'the NaN message names the field');
    assert.equal(await page.getAttribute('[name="CAL_ACC0_XOFF"]', 'aria-invalid'), 'true', 'the field is marked invalid');
    assert.ok(await visible(page, '#stale-acc'), 'stale after a NaN field');
    await page.fill('[name="CAL_ACC0_XOFF"]', ACC_CAL.CAL_ACC0_XOFF);
    await idle(page);
    assert.ok(await page.$eval('#err-acc-cal', (e) => e.hidden), 'the NaN message goes once the field is fixed');
    assert.ok(await page.$eval('#stale-acc', (e) => e.hidden), 'no longer stale once the field is fixed');

    // 4. Too few points.
    await setFile(page, '#file-acc', 'three.csv', '9.8,0,0\n0,9.8,0\n0,0,9.8\n');
    await page.waitForFunction(() => [...document.querySelectorAll('#panel-acc .msg, #err-options')].some((e) => !e.hidden && e.classList.contains('error')), null, { timeout: 15000 });
    await idle(page);
    assert.ok(await visible(page, '#stale-acc'), 'stale after too few points');

    // 5. Degenerate points: all on one face.
    const flat = Array.from({ length: 30 }, (_, k) => `${(0.01 * Math.sin(k)).toFixed(4)},${(0.01 * Math.cos(k)).toFixed(4)},9.8`).join('\n');
    const since = await fitCount(page, 'acc');
    await setFile(page, '#file-acc', 'one-face.csv', flat + '\n');
    // Either a fit of the file (flagged by its verdict) or an error next to it.
    await page.waitForFunction((since) => {
      const card = document.getElementById('res-acc');
      const fitted = card.dataset.file === 'one-face.csv' && Number(card.dataset.count || 0) > since;
      const err = [...document.querySelectorAll('#panel-acc .msg.error')].some((e) => !e.hidden && e.textContent.trim());
      return fitted || err;
    }, since, { timeout: 30000, polling: 20 });
    await idle(page);
    const flagged = await page.evaluate(() => {
      const err = [...document.querySelectorAll('#panel-acc .msg.error')].some((e) => !e.hidden);
      const v = document.querySelector('#res-acc [data-q="verdict"]');
      const un = document.querySelector('#res-acc ul[data-q="unidentifiable"]');
      const fresh = document.getElementById('res-acc').dataset.file === 'one-face.csv';
      return err || (fresh && ((v && v.dataset.level !== 'pass') || !!un));
    });
    assert.ok(flagged, 'degenerate points are neither reported as an error nor flagged by the verdict');
  } finally {
    // Back to the good file for the remaining tests.
    await good(page);
  }
  assert.ok(goodName, 'had a good result');
});

// ------------------------------------------------------------------ issue 10

const RECORDS = 600;
const zeroLog = () => mwlog(Array.from({ length: RECORDS }, () => [0, 0, 0]));
const constantLog = () => mwlog(Array.from({ length: RECORDS }, () => [0.12, -0.34, 9.79]));

/**
 * Drops `bytes` as `name` in tab 1 and returns the message shown next to the file (English),
 * after checking that no result is shown as its fit.
 */
async function refused(page, name, bytes) {
  await page.click('#tab-acc');
  const since = await fitCount(page, 'acc');
  await setFile(page, '#file-acc', name, bytes);
  await page.waitForFunction(({ name, since }) => {
    const card = document.getElementById('res-acc');
    const fitted = card.dataset.file === name && Number(card.dataset.count || 0) > since;
    const err = [...document.querySelectorAll('#panel-acc .msg.error')].some((e) => !e.hidden && e.textContent.trim());
    return fitted || err;
  }, { name, since }, { timeout: 30000, polling: 20 });
  await idle(page);
  const shown = await page.$eval('#res-acc', (e) => e.dataset.file);
  const message = await page.$eval('#err-acc-file', (e) => (e.hidden ? '' : e.textContent.trim()));
  const elsewhere = await page.$$eval('#panel-acc .msg.error', (es) => es.filter((e) => !e.hidden && e.id !== 'err-acc-file').map((e) => `${e.id}: ${e.textContent.trim()}`));
  assert.notEqual(shown, name, `${name} is shown as a fit (${await text(page, '#res-acc [data-q="verdict"]').catch(() => 'no verdict')}); message: "${message}"`);
  assert.ok(message, `a message next to the file for ${name} (elsewhere: ${JSON.stringify(elsewhere)})`);
  return message;
}

/** The same file under ?lang=zh in a second page: the Chinese message next to the file. */
async function refusedZh(name, bytes) {
  const page = lab.watch(await lab.context.newPage(), `zh-${name}`);
  try {
    await page.goto(`${lab.url}?lang=zh`);
    await waitReady(page);
    await idle(page);
    return await refused(page, name, bytes);
  } finally {
    await page.close();
  }
}

/** calib's sentence for the same bytes (stderr, in `lang`), and its exit status. */
function calibSays(name, bytes, lang) {
  const path = artifact(name, bytes);
  const r = calibRun(['fit', 'acc', path], { LANG: lang, LC_ALL: lang });
  return { status: r.status, text: r.stderr.trim().replace(/^calib:\s*/, '') };
}

labTest('#6 a log of zeros is refused next to the file: "every sample is zero", in both languages', async () => {
  const { page } = lab;
  try {
    const enText = await refused(page, 'zeros.bin', zeroLog());
    assert.match(enText, /every sample is zero/i, `the message says every sample is zero: "${enText}"`);
    const zh = await refusedZh('zeros.bin', zeroLog());
    assert.match(zh, /[\u4e00-\u9fff]/, `the message under ?lang=zh is Chinese: "${zh}"`);
    assert.match(zh, /零/, `the Chinese message says the samples are zero: "${zh}"`);
    const ref = calibSays('zeros.bin', zeroLog(), 'zh_CN.UTF-8');
    assert.notEqual(ref.status, 0, 'calib fit acc exits non-zero on a log of zeros');
    assert.ok(zh.replace(/\s/g, '').includes(ref.text.replace(/\s/g, '')), `the page's Chinese message is calib's: page "${zh}", calib "${ref.text}"`);
  } finally {
    await good(page);
  }
});

labTest('a dropped file the worker cannot read is named next to the file, in both languages', async () => {
  const { page } = lab;
  // The worker reads a dropped File itself; make that read fail there, as for a file that
  // was removed from the disk after it was chosen.
  const worker = page.workers().find((w) => /\/worker\.js/.test(w.url()));
  assert.ok(worker, `the lab's worker runs (workers: ${page.workers().map((w) => w.url())})`);
  await worker.evaluate(() => {
    self.__arrayBuffer = Blob.prototype.arrayBuffer;
    Blob.prototype.arrayBuffer = () => Promise.reject(new Error('the file was removed'));
  });
  try {
    const msg = await refused(page, 'gone.bin', mwlog(Array.from({ length: 400 }, (_, k) => [0.1, -0.2, 9.8 + 1e-3 * (k % 7)])));
    assert.match(msg, /could not be read: the file was removed/, `the message says the file could not be read, and why: "${msg}"`);
    await page.click('#lang-toggle');
    await page.waitForFunction(() => document.documentElement.lang.startsWith('zh'));
    const zh = await page.$eval('#err-acc-file', (e) => (e.hidden ? '' : e.textContent.trim()));
    assert.match(zh, /无法读取文件/, `the Chinese message says the file could not be read: "${zh}"`);
    await page.click('#lang-toggle');
    await page.waitForFunction(() => document.documentElement.lang === 'en');
  } finally {
    await worker.evaluate(() => {
      Blob.prototype.arrayBuffer = self.__arrayBuffer;
    });
    await good(page);
  }
});

labTest('#6 a constant log is refused next to the file: "constant", in both languages', async () => {
  const { page } = lab;
  try {
    const enText = await refused(page, 'constant.bin', constantLog());
    // The core's sentence: "every sample is the same vector (…) in all N records".
    assert.match(enText, /constant|every sample is the same vector/i, `the message says the data are constant: "${enText}"`);
    const zh = await refusedZh('constant.bin', constantLog());
    assert.match(zh, /[\u4e00-\u9fff]/, `the message under ?lang=zh is Chinese: "${zh}"`);
    const ref = calibSays('constant.bin', constantLog(), 'zh_CN.UTF-8');
    assert.notEqual(ref.status, 0, 'calib fit acc exits non-zero on a constant log');
    assert.ok(zh.replace(/\s/g, '').includes(ref.text.replace(/\s/g, '')), `the page's Chinese message is calib's: page "${zh}", calib "${ref.text}"`);
  } finally {
    await good(page);
  }
});

// eslint-disable-next-line no-control-regex
const CONTROL = /[\u0000-\u0008\u000b-\u001f\u007f-\u009f]/;

labTest('#10 a .bin log dropped on the .params input is named as a binary log, without mojibake', needs(...COURSE_FILES), async () => {
  const { page } = lab;
  await page.click('#tab-acc');
  await idle(page);
  const bin = course('e_acc1_A.bin');
  for (const how of ['drop', 'choose']) {
    const before = { count: await fitCount(page, 'acc') };
    // Counts every rendering of the message box (the same sentence written again counts too).
    await page.evaluate(() => {
      const box = document.getElementById('err-acc-cal');
      window.__calMsgs = 0;
      window.__calObserver?.disconnect();
      window.__calObserver = new MutationObserver(() => window.__calMsgs++);
      window.__calObserver.observe(box, { childList: true, characterData: true, subtree: true, attributes: true, attributeFilter: ['hidden'] });
    });
    if (how === 'drop') await dropFile(page, '#drop-params-acc', 'e_acc1_A.bin', bin);
    else await setFile(page, '#params-acc', 'e_acc1_A.bin', bin);
    await page.waitForFunction((b) => {
      const box = document.getElementById('err-acc-cal');
      const card = document.getElementById('res-acc');
      return (window.__calMsgs > 0 && !box.hidden && box.textContent.trim()) || Number(card.dataset.count || 0) > b.count;
    }, before, { timeout: 15000, polling: 20 });
    await idle(page);
    const msg = await page.$eval('#err-acc-cal', (e) => (e.hidden ? '' : e.textContent.trim()));
    const routed = (await page.$eval('#res-acc', (e) => e.dataset.file)) === 'e_acc1_A.bin' && (await fitCount(page, 'acc')) > before.count;
    if (msg) {
      assert.ok(!msg.includes('\uFFFD'), `${how}: the message holds no U+FFFD: "${msg}"`);
      assert.ok(!CONTROL.test(msg), `${how}: the message holds no control characters: ${JSON.stringify(msg)}`);
      assert.ok(msg.length < 400, `${how}: one short message, not the file's bytes (${msg.length} characters)`);
      if (!routed) {
        assert.match(msg, /binary log/i, `${how}: the message names the file as a binary log: "${msg}"`);
        assert.match(msg, /MWLOGV01/, `${how}: the message names the format: "${msg}"`);
      }
    } else {
      assert.ok(routed, `${how}: neither a message nor the log input took the file`);
    }
    // The same in Chinese.
    await page.click('#lang-toggle');
    await page.waitForFunction(() => document.documentElement.lang.startsWith('zh'));
    const zh = await page.$eval('#err-acc-cal', (e) => (e.hidden ? '' : e.textContent.trim()));
    assert.ok(!zh.includes('\uFFFD') && !CONTROL.test(zh) && zh.length < 400, `${how}: the Chinese message has no mojibake: ${JSON.stringify(zh)}`);
    await page.click('#lang-toggle');
    await page.waitForFunction(() => document.documentElement.lang === 'en');
  }
  await good(page);
});

pageChecksTest();
