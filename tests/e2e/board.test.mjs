// Tab 4 with the board in the loop (issue 13): a stand-in serial port wired to `calib
// simulate --board-serve`, a simulated board that answers the parameter protocol with its
// CAL_* applied to the stream. The page reads its parameters (progress shown, the CAL
// fields marked "from the board"), the fit recovers the simulator's truth with no value
// typed by hand, writing sets exactly the fitted values (read back from the board), Restore
// writes the old ones back, the magnetometer's sym fit writes ODIAG, a failing verdict offers
// no write, a pulled cable mid-write says which were written, and a board that never answers
// leaves the capture working; tab 6's compass calibration of a flight log is written the same way.

import { after, before } from 'node:test';
import { join } from 'node:path';
import { LIVE_SEED, assert, boardContext, calibJson, calibRun, checkLiveFit, download, fill, firstVisit, idle, labTest, liveTruth, openLab, openLive, pageChecksTest, screenshot, tempDir, text, waitFit, waitReady } from './helpers.mjs';

let lab;
before(async () => {
  lab = await openLab({ visit: false });
});
after(() => lab?.close());

const f32 = Math.fround;

/** A page of `context` on tab 4, connected to the board; resolves when the board's list is read. */
async function connect(context, label, sensor = 'acc') {
  const page = lab.watch(await context.newPage(), label);
  lab.shot = page;
  await firstVisit(page, lab.url);
  await openLive(page);
  await page.waitForFunction(() => !document.getElementById('live-connect').disabled, null, { timeout: 15000 });
  await page.check(`input[name="live-sensor"][value="${sensor}"]`);
  await page.click('#live-connect');
  return page;
}

const writeState = (page) => page.$eval('#board-write-status', (e) => ({ code: e.dataset.code, finished: e.dataset.finished, text: e.textContent.trim() }));
const itemStates = (page) => page.$$eval('#board-write-list li', (ls) => Object.fromEntries(ls.map((l) => [l.dataset.name, l.dataset.state])));

/** Opens the confirmation, checks its rows, downloads the old values, writes; resolves when the write has ended. */
async function confirmAndWrite(page, button) {
  await page.click(button);
  await page.waitForFunction(() => !document.getElementById('board-confirm').hidden, null, { timeout: 5000 });
  const rows = await page.$$eval('#board-plan tbody tr', (rs) => rs.map((r) => ({ name: r.dataset.name, old: Number(r.querySelector('[data-q="old"]').textContent), new: Number(r.querySelector('[data-q="new"]').textContent) })));
  const old = await download(page, () => page.click('#board-old'));
  await page.click('#board-go');
  await page.waitForFunction(() => document.getElementById('board-write-status').dataset.finished === '1', null, { timeout: 60000, polling: 50 });
  return { rows, old: old.bytes.toString('utf8') };
}

labTest('the board in the loop: its parameters are read with progress, the fit needs no typed value, writing sets exactly the fitted values, Restore writes the old ones back', async () => {
  // Lost, reordered and repeated replies: the page asks again for what is missing.
  const { context, board } = await boardContext(lab, { args: ['--lose', '0.1', '--reorder', '--repeat', '0.2'] });
  try {
    const page = await connect(context, 'board');
    const seen = [];
    await page.exposeFunction('__progress', (s) => seen.push(s));
    await page.evaluate(() => {
      const box = document.getElementById('board-progress');
      new MutationObserver(() => window.__progress(box.textContent)).observe(box, { childList: true, characterData: true, subtree: true });
    });
    await page.waitForFunction(() => document.getElementById('board-progress').dataset.state === 'complete', null, { timeout: 30000, polling: 50 });
    const count = Object.keys(board.params()).length;
    assert.equal(await text(page, '#board-progress'), `${count} of ${count} parameters`, 'the progress line counts the whole list');
    assert.ok(seen.some((s) => /^\d+ of \d+ parameters$/.test(s)), `progress was shown: ${[...new Set(seen)].join(' | ')}`);
    const truth = await liveTruth(LIVE_SEED);
    for (const [name, value] of Object.entries(truth.cal)) {
      assert.equal(f32(Number(await page.$eval(`#board-values tr[data-name="${name}"] td`, (e) => e.textContent))), f32(value), `${name} as the board holds it`);
    }
    const boardFile = await download(page, () => page.click('#board-params'));
    assert.match(boardFile.bytes.toString('utf8'), /1\t1\tCAL_ACC0_XOFF\t-?[\d.]+\t9\n/, 'the board\'s .params download');
    assert.equal(boardFile.bytes.toString('utf8').split('\n').filter((l) => /^1\t1\t/.test(l)).length, count, 'every parameter in it');

    // The capture goes to tab 1 with the board's values in the CAL fields: nothing typed.
    await page.waitForFunction(() => document.getElementById('tab-acc').getAttribute('aria-selected') === 'true', null, { timeout: 90000 });
    const name = await page.$eval('#name-acc', (o) => o.value);
    assert.equal(await page.$eval('#cal-from-acc', (e) => e.dataset.source), 'board');
    assert.match(await text(page, '#cal-from-acc'), /from the board/);
    for (const [n, v] of Object.entries(truth.cal)) assert.equal(f32(Number(await page.$eval(`[name="${n}"]`, (i) => i.value))), f32(v), `${n} filled from the board`);
    await checkLiveFit(page, name);

    // Write: old → new for the six CAL_ACC0_*, confirmed, the old values offered first.
    await openLive(page);
    await page.waitForFunction(() => !document.getElementById('board-write').disabled, null, { timeout: 15000 });
    assert.equal(await page.$eval('#board-write-why', (e) => e.dataset.code), 'ok');
    assert.ok(await page.$eval('#board-confirm', (e) => e.hidden), 'nothing is written, or proposed, before the click');
    assert.equal((await board.params()).CAL_ACC0_XOFF, truth.cal.CAL_ACC0_XOFF, 'the board is untouched so far');
    const k = {};
    for (const q of ['K0', 'K1', 'K2', 'b0', 'b1', 'b2']) k[q] = Number(await page.$eval(`#res-acc [data-q="${q}"]`, (e) => e.textContent));
    const { rows, old } = await confirmAndWrite(page, '#board-write');
    assert.deepEqual(rows.map((r) => r.name), ['CAL_ACC0_XOFF', 'CAL_ACC0_YOFF', 'CAL_ACC0_ZOFF', 'CAL_ACC0_XSCALE', 'CAL_ACC0_YSCALE', 'CAL_ACC0_ZSCALE']);
    rows.forEach((r, i) => {
      assert.equal(f32(r.old), f32(truth.cal[r.name]), `${r.name}: old is the board's value`);
      // PX4's convention: OFF = −b, SCALE = diag K (the table shows six decimals, the row the float32).
      const want = i < 3 ? -k[`b${i}`] : k[`K${i - 3}`];
      assert.ok(Math.abs(r.new - want) <= 5e-7, `${r.name}: new ${r.new} is the fit's ${want}`);
    });
    for (const r of rows) assert.match(old, new RegExp(`1\\t1\\t${r.name}\\t${String(r.old).replace('.', '\\.')}\\t9\\n`), `the old values' .params holds ${r.name}`);
    const done = await writeState(page);
    assert.equal(done.code, 'board.write_progress', `the write ended well: ${done.text}`);
    assert.match(done.text, /6 of 6 parameters written/);
    assert.ok(Object.values(await itemStates(page)).every((s) => s === 'written'), 'each parameter is marked written');
    const back = board.params();
    for (const r of rows) assert.equal(f32(back[r.name]), f32(r.new), `${r.name} read back from the board is the fitted value`);
    await screenshot(page, 'board-written.png');

    // Restore writes the saved old values back.
    assert.ok(await page.$eval('#board-restore', (b) => !b.hidden && !b.disabled), 'Restore is offered after a write');
    const restore = await confirmAndWrite(page, '#board-restore');
    restore.rows.forEach((r) => assert.equal(f32(r.new), f32(truth.cal[r.name]), `Restore proposes ${r.name}'s old value`));
    assert.match((await writeState(page)).text, /6 of 6 parameters written/);
    const restored = board.params();
    for (const [n, v] of Object.entries(truth.cal)) assert.equal(f32(restored[n]), f32(v), `${n} restored on the board`);
    await idle(page);

    // A reload keeps the board's values with the capture: tab 1 still undoes exactly them.
    await page.reload({ waitUntil: 'load' });
    await waitReady(page);
    await page.click('#tab-acc');
    await waitFit(page, 'acc', name);
    assert.equal(await page.$eval('#cal-from-acc', (e) => e.dataset.source), 'board', 'after a reload the values are still marked as the board\'s');
    for (const [n, v] of Object.entries(truth.cal)) assert.equal(f32(Number(await page.$eval(`[name="${n}"]`, (i) => i.value))), f32(v), `${n} after a reload`);
    await checkLiveFit(page, name);
  } finally {
    lab.shot = null;
    board.close();
    await context.close();
  }
});

labTest('the magnetometer: the board\'s CAL_MAG0_* go to tab 3, and a sym fit writes SCALE, OFF and ODIAG', async () => {
  const { context, board } = await boardContext(lab, { sensor: 'mag', speed: 6 });
  try {
    const page = await connect(context, 'board-mag', 'mag');
    await page.waitForFunction(() => document.getElementById('tab-mag').getAttribute('aria-selected') === 'true', null, { timeout: 120000 });
    const name = await page.$eval('#name-mag', (o) => o.value);
    await waitFit(page, 'mag', name);
    assert.equal(await page.$eval('#cal-from-mag', (e) => e.dataset.source), 'board');
    const truth = board.truth;
    for (let i = 0; i < 3; i++) {
      const bg = Number(await text(page, `#res-mag [data-q="bg${i}"]`));
      assert.ok(Math.abs(bg - truth.bias[i]) < 0.01, `b${i} (gauss) ${bg} vs the simulator's ${truth.bias[i]}: the board's CAL_MAG0_* were undone`);
    }
    const count = await page.$eval('#res-mag', (c) => Number(c.dataset.count || 0));
    await page.selectOption('[name="model"]', 'sym');
    await waitFit(page, 'mag', name, { since: count });
    await openLive(page);
    await page.waitForFunction(() => !document.getElementById('board-write').disabled, null, { timeout: 15000 });
    const { rows } = await confirmAndWrite(page, '#board-write');
    assert.deepEqual(rows.map((r) => r.name).sort(), ['OFF', 'SCALE', 'ODIAG'].flatMap((k) => ['X', 'Y', 'Z'].map((a) => `CAL_MAG0_${a}${k}`)).sort());
    assert.ok(rows.filter((r) => /ODIAG/.test(r.name)).some((r) => Math.abs(r.new) > 1e-5), 'the sym fit writes its off-diagonals');
    assert.match((await writeState(page)).text, /9 of 9 parameters written/);
    const back = board.params();
    for (const r of rows) assert.equal(f32(back[r.name]), f32(r.new), `${r.name} read back from the board`);
    await page.click('#tab-mag');
    await page.selectOption('[name="model"]', 'diag');
    await idle(page);
  } finally {
    lab.shot = null;
    board.close();
    await context.close();
  }
});

labTest("tab 6's compass calibration of a flight log is written to the board: the chosen fit's PX4 parameters, read back", async () => {
  const { context, board } = await boardContext(lab);
  try {
    const page = await connect(context, 'board-flight', 'mag');
    await page.waitForFunction(() => document.getElementById('board-progress').dataset.state === 'complete', null, { timeout: 30000, polling: 50 });
    assert.match(await text(page, '#board-flight-why'), /^Tab 6 holds no compass calibration from a flight log/);
    assert.ok(await page.$eval('#board-write-flight', (b) => b.disabled), 'nothing to write before tab 6 has a result');

    // Tab 6 opens with the simulated flight; calib fits the same log.
    await page.click('#tab-flight');
    await page.waitForFunction(() => document.getElementById('panel-flight')?.dataset.ready === '1', null, { timeout: 60000 });
    await waitFit(page, 'flight', 'sample-flight-1.ulg');
    const path = join(tempDir(), 'sample-flight-1.ulg');
    calibRun(['simulate', 'flight', '--seed', '1', '--out', path]);
    const ref = calibJson(['fit', 'flight', path]);
    const fit = await page.$eval('#res-flight input[name="flight_fit"]:checked', (e) => e.getAttribute('aria-label'));

    await openLive(page);
    await page.waitForFunction(() => !document.getElementById('board-write-flight').disabled, null, { timeout: 15000 });
    assert.equal(await text(page, '#board-flight-why'), `The fit “${fit}” of sample-flight-1.ulg (tab 6) gives ${ref.px4_params.length} parameters for the board.`);
    const before = board.params();
    const { rows } = await confirmAndWrite(page, '#board-write-flight');
    assert.deepEqual(rows.map((r) => r.name), ref.px4_params.map(([n]) => n), "the plan is calib's PX4 parameters for the flight");
    rows.forEach((r, i) => assert.equal(f32(r.new), f32(ref.px4_params[i][1]), `${r.name}: new is calib's value`));
    assert.match((await writeState(page)).text, new RegExp(`${rows.length} of ${rows.length} parameters written`));
    const back = board.params();
    for (const r of rows) assert.equal(f32(back[r.name]), f32(r.new), `${r.name} read back from the board is the flight's value`);
    assert.ok(Object.keys(before).length === Object.keys(back).length, 'no parameter added or lost');
    // Restore offers the values the board had before.
    assert.ok(await page.$eval('#board-restore', (b) => !b.hidden && !b.disabled), 'Restore is offered after the write');
  } finally {
    board.close();
    await context.close();
  }
});

labTest('a failing verdict offers no write; a model PX4 cannot store says why', async () => {
  const { context, board } = await boardContext(lab, { speed: 6 });
  try {
    const page = await connect(context, 'board-fail');
    await page.waitForFunction(() => document.getElementById('tab-acc').getAttribute('aria-selected') === 'true', null, { timeout: 90000 });
    const name = await page.$eval('#name-acc', (o) => o.value);
    await waitFit(page, 'acc', name);
    // Bounds that keep K far below 1: the fit cannot reach g, and its verdict fails.
    const count = await page.$eval('#res-acc', (c) => Number(c.dataset.count || 0));
    await fill(page, { p_max: '0.5,0.5,0.5,1,1,1' });
    await waitFit(page, 'acc', name, { since: count });
    await openLive(page);
    await page.waitForFunction(() => document.getElementById('board-write-why').dataset.code === 'board.verdict_fail', null, { timeout: 15000 });
    assert.ok(await page.$eval('#board-write', (b) => b.hidden && b.disabled), 'no write button after a failing verdict');
    assert.match(await text(page, '#board-write-why'), /nothing is written to the board/);
    await page.click('#tab-acc');
    await fill(page, { p_max: '' });
    const count2 = await page.$eval('#res-acc', (c) => Number(c.dataset.count || 0));
    await page.selectOption('[name="model"]', 'seed');
    await waitFit(page, 'acc', name, { since: count2 });
    await openLive(page);
    await page.waitForFunction(() => document.getElementById('board-write-why').dataset.code === 'board.model', null, { timeout: 15000 });
    assert.match(await text(page, '#board-write-why'), /PX4 stores only OFF and SCALE/);
    assert.ok(await page.$eval('#board-confirm', (e) => e.hidden));
    const values = board.params();
    for (const [n, v] of Object.entries((await liveTruth(LIVE_SEED)).cal)) assert.equal(f32(values[n]), f32(v), `${n} never written`);
    await page.click('#tab-acc');
    await page.selectOption('[name="model"]', 'diag');
    await idle(page);
  } finally {
    lab.shot = null;
    board.close();
    await context.close();
  }
});

labTest('a cable pulled during the write says exactly which parameters were written', async () => {
  const { context, board } = await boardContext(lab, { speed: 6, args: ['--pull-after-sets', '3'] });
  try {
    const page = await connect(context, 'board-pull');
    await page.waitForFunction(() => document.getElementById('tab-acc').getAttribute('aria-selected') === 'true', null, { timeout: 90000 });
    await waitFit(page, 'acc', await page.$eval('#name-acc', (o) => o.value));
    await openLive(page);
    await page.waitForFunction(() => !document.getElementById('board-write').disabled, null, { timeout: 15000 });
    const { rows } = await confirmAndWrite(page, '#board-write');
    const st = await writeState(page);
    assert.equal(st.code, 'board.write_stopped', `the write was interrupted: ${st.text}`);
    assert.match(st.text, /2 of 6 parameters written/);
    const items = await itemStates(page);
    assert.deepEqual(items, {
      CAL_ACC0_XOFF: 'written',
      CAL_ACC0_YOFF: 'written',
      CAL_ACC0_ZOFF: 'unconfirmed',
      CAL_ACC0_XSCALE: 'pending',
      CAL_ACC0_YSCALE: 'pending',
      CAL_ACC0_ZSCALE: 'pending',
    });
    assert.match(await text(page, '#board-write-list'), /CAL_ACC0_ZOFF: sent, NOT confirmed/);
    assert.match(await text(page, '#live-msg'), /lost|pulled|interrupted|disconnected/i, 'the link is reported lost');
    // The board: the two confirmed and the one in flight hold the new values, the rest the old.
    const back = board.params();
    const truth = await liveTruth(LIVE_SEED);
    rows.slice(0, 3).forEach((r) => assert.equal(f32(back[r.name]), f32(r.new), `${r.name} reached the board`));
    rows.slice(3).forEach((r) => assert.equal(f32(back[r.name]), f32(truth.cal[r.name]), `${r.name} is still the old value`));
  } finally {
    lab.shot = null;
    board.close();
    await context.close();
  }
});

labTest('a board that never answers: a clear message after the bounded tries, and the capture still works', async () => {
  const { context, board } = await boardContext(lab, { speed: 6, args: ['--silent'] });
  try {
    const page = await connect(context, 'board-silent');
    await page.waitForFunction(() => document.getElementById('board-progress').dataset.state === 'no_answer', null, { timeout: 20000, polling: 50 });
    const msg = await text(page, '#board-progress');
    assert.match(msg, /did not answer/);
    assert.match(msg, /must be entered by hand/);
    await page.waitForFunction(() => Number(document.getElementById('live-count').dataset.n || 0) >= 2, null, { timeout: 60000, polling: 50 });
    assert.match(await text(page, '#board-write-why'), /sent no parameters/);
    assert.ok(await page.$eval('#board-write', (b) => b.disabled), 'nothing can be written to it');
  } finally {
    lab.shot = null;
    board.close();
    await context.close();
  }
});

pageChecksTest();
