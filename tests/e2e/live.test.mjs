// Tab 4, live capture from a stand-in Pixhawk (headless Chromium has navigator.serial, but
// its chooser never answers): the explanation without Web Serial, a whole accelerometer
// session (poses, HEARTBEAT and COMMAND_LONG, the hand-over to tab 1, the downloads), a
// redo kept across a reload, a pulled cable, a magnetometer session; issue 10's #8 (the
// page's .bin is calib capture's) and #12 (a capture never inherits the sample's CAL values).

import { after, before } from 'node:test';
import {
  AUTOPILOT_VIDS, LIVE_SEED, assert, calibJson, checkLiveFit, download, fill, firstVisit, idle, kb, labTest, liveCount, liveTruth,
  mavlinkFrames, near, notBlank, num, openLab, overflow, pageChecksTest, pixhawkContext, printed, resize, saved, screenshot, simulatedSession,
  tempDir, text, truthCal, waitFit, waitLiveCount, waitReady, openLive,
} from './helpers.mjs';
import { join } from 'node:path';

let lab;
before(async () => {
  lab = await openLab({ visit: false });
});
after(() => lab?.close());

const live = {}; // what the acc session leaves for the tests after it: page, context, stream, .bin

/** Clicks Connect and waits until the capture has gone to `tab` ('acc' or 'mag'); its name. */
async function captureTo(page, tab, timeout = 90000) {
  await page.click('#live-connect');
  await page.waitForFunction((tab) => document.getElementById(`tab-${tab}`).getAttribute('aria-selected') === 'true', tab, { timeout });
  return page.$eval(`#name-${tab}`, (o) => o.value);
}

labTest('live capture: without Web Serial the tab explains why and offers the file route', async () => {
  const context = await lab.newContext();
  try {
    await context.addInitScript(() => {
      delete Navigator.prototype.serial;
    });
    const page = lab.watch(await context.newPage(), 'no-serial');
    lab.shot = page;
    await page.goto(lab.url, { waitUntil: 'load' });
    await waitReady(page);
    await openLive(page);
    await page.waitForFunction(() => !document.getElementById('live-unsupported').hidden, null, { timeout: 15000 });
    const msg = await text(page, '#live-unsupported');
    assert.ok(/Web Serial/.test(msg) && /Firefox/.test(msg) && /e_acc1_A\.bin/.test(msg) && /tab 1/.test(msg), `the explanation names the reason and the file route: ${msg}`);
    assert.ok(await page.$eval('#live-connect', (b) => b.disabled), 'Connect is disabled without Web Serial');
    assert.ok(await page.$eval('#options', (e) => e.hidden), 'the fit options are hidden on the live tab');
    await page.click('#lang-toggle');
    assert.ok(/Web Serial/.test(await text(page, '#live-unsupported')) && /[\u4e00-\u9fff]/.test(await text(page, '#live-unsupported')), 'the explanation in Chinese');
    assert.match(await text(page, '#tab-live'), /实时采集/, 'tab 4 in Chinese');
    await page.click('#lang-toggle');
    await idle(page);
    // The tab's strings arrive with its script: a page opened in Chinese shows them in Chinese.
    await page.goto(new URL('?lang=zh', lab.url).href, { waitUntil: 'load' });
    await waitReady(page);
    await openLive(page);
    assert.match(await text(page, '#panel-live h2'), /连接 Pixhawk（实时采集）/, 'the capture tab, loaded later, in Chinese from the start');
  } finally {
    lab.shot = null;
    await context.close();
  }
});

labTest('live capture: a stand-in Pixhawk streams a session; the 10 poses light up, HEARTBEAT and COMMAND_LONG go out, tab 1 fits the capture', async () => {
  const session = simulatedSession('acc');
  Object.assign(live, { stream: session.stream, session });
  const context = await pixhawkContext(lab, session.stream, { chunk: 4096, delayMs: 8, vendor: 0x26ac });
  live.context = context;
  const page = lab.watch(await context.newPage(), 'live');
  live.page = lab.shot = page;
  await firstVisit(page, lab.url);
  await openLive(page);
  await page.waitForFunction(() => !document.getElementById('live-connect').disabled, null, { timeout: 15000 });
  assert.ok(await page.$eval('#live-unsupported', (e) => e.hidden), 'no "unsupported" message where Web Serial exists');
  await page.check('input[name="live-sensor"][value="mag"]');
  await page.waitForFunction(() => document.querySelectorAll('#live-guide li.face progress').length === 6, null, { timeout: 5000 });
  assert.match(await text(page, '#live-guide li.face[data-face="+z"]'), /upside down/, 'the magnetometer capture shows the six faces by name');
  await page.check('input[name="live-sensor"][value="acc"]');
  await page.waitForFunction(() => document.querySelectorAll('#live-guide li.pose').length === 10, null, { timeout: 5000 });
  assert.ok((await page.$$('#live-guide li.pose svg polygon')).length >= 20, 'each pose picture shows the board');
  // The board's CAL_ACC0_* (HIGHRES_IMU is calibrated on PX4): the simulator's values.
  const truth = await liveTruth(LIVE_SEED);
  await page.click('#tab-acc');
  await fill(page, truth.cal);
  await idle(page);
  await openLive(page);

  const seen = [];
  await page.exposeFunction('__lit', (n) => seen.push(n));
  await page.evaluate(() => {
    new MutationObserver(() => window.__lit(document.querySelectorAll('#live-guide li.pose.lit').length)).observe(document.getElementById('live-guide'), { subtree: true, attributes: true, attributeFilter: ['class'] });
  });
  await page.click('#live-connect');
  await page.waitForFunction(() => /HIGHRES_IMU/.test(document.getElementById('live-stream').textContent), null, { timeout: 15000 });
  const note = await text(page, '#live-stream');
  assert.ok(/already calibrated/.test(note) && /CAL_ACC0_\*/.test(note), `the page says the stream is calibrated and CAL must be undone: ${note}`);
  await page.waitForFunction(() => Number(document.getElementById('live-count').dataset.n || 0) >= 3, null, { timeout: 30000, polling: 50 });
  assert.match(await text(page, '#live-link [data-q="rate"]'), /Hz/, 'the message rate is shown');
  near(parseFloat(await text(page, '#live-link [data-q="rate"]')), 250, 2, 'message rate (Hz)');
  assert.equal(await text(page, '#live-link [data-q="crc_errors"]'), '0', 'link health: no CRC errors');
  assert.match(await text(page, '#live-link [data-q="device"]'), /PX4/, 'the device is named by its USB vendor id');
  await notBlank(page, 'plot-live-sphere');
  await screenshot(page, 'live-capturing.png');

  // Done: the capture goes to tab 1 by itself and is fitted there.
  await page.waitForFunction(() => document.getElementById('tab-acc').getAttribute('aria-selected') === 'true', null, { timeout: 60000 });
  const name = await page.$eval('#name-acc', (o) => o.value);
  assert.match(name, /^live-acc-\d{8}-\d{6}\.bin$/, `the capture is loaded in tab 1 as a .bin: ${name}`);
  await checkLiveFit(page, name);

  await openLive(page);
  assert.equal(await liveCount(page), 10, '10 points captured');
  assert.equal((await page.$$('#live-guide li.pose.lit')).length, 10, 'all ten pose pictures lit');
  assert.ok(new Set(seen).size >= 5 && Math.max(...seen) === 10, `the pictures lit up one by one: ${[...new Set(seen)].join(', ')}`);
  assert.equal((await page.$$('#live-coverage .chip.on')).length, 6, 'coverage: all six axis directions reached');
  assert.equal(await page.$eval('#live-state', (e) => e.dataset.state), 'done', 'the state line says the capture is complete');

  const log = await page.evaluate(() => window.__serial);
  assert.equal(log.requests.length, 1, 'one port request');
  const vids = (log.requests[0].filters || []).map((f) => f.usbVendorId);
  for (const v of AUTOPILOT_VIDS) assert.ok(vids.includes(v), `the chooser filters for vendor 0x${v.toString(16)}: ${vids.map((x) => x.toString(16))}`);
  assert.ok(log.opens[0] && log.opens[0].baudRate === 115200, `open() with baudRate 115200: ${JSON.stringify(log.opens[0])}`);
  const frames = log.writes.flatMap((w) => mavlinkFrames(w));
  const heartbeats = frames.filter((f) => f.msgid === 0);
  const commands = frames.filter((f) => f.msgid === 76);
  assert.ok(heartbeats.length >= 1 && log.writes.some((w) => w[0] === 0xfd && w[7] === 0 && w[8] === 0 && w[9] === 0), `the page sent a HEARTBEAT (0xFD frame, msgid 0): ${frames.map((f) => f.msgid)}`);
  assert.ok(commands.length >= 1, `the page sent a COMMAND_LONG (msgid 76): ${frames.map((f) => f.msgid)}`);
  assert.ok(heartbeats.every((f) => f.sysid === 255), 'the HEARTBEAT comes from a ground station id (255)');

  // The downloads of the capture.
  const bin = await download(page, () => page.click('#live-bin'));
  live.bin = bin.bytes;
  assert.ok(bin.bytes.subarray(0, 8).toString() === 'MWLOGV01' && bin.bytes[12] === 6, 'the .bin is the course logger layout with 6 fields');
  const csv = await download(page, () => page.click('#live-csv'));
  assert.ok(csv.bytes.toString().trim().split(/\r?\n/).length >= 10000, 'the .csv has one line per sample');
  await screenshot(page, 'live-done.png');
  await resize(page, { width: 360, height: 780 });
  const sideways = await overflow(page);
  assert.ok(sideways <= 1, `the live tab scrolls sideways by ${sideways} px at 360 px`);
  await screenshot(page, 'live-narrow-360.png');
  await resize(page, { width: 1280, height: 900 });
});

labTest('live capture: redo a pose; the redo is kept across a reload and replayed', async () => {
  const page = live.page;
  assert.ok(page, 'the previous live test left its page');
  lab.shot = page;
  await openLive(page);
  const tile = await page.$('#live-guide li.pose.lit[data-pose="3"]');
  assert.ok(tile, 'pose 4 (on its left side) is lit');
  const point = Number(await tile.getAttribute('data-point'));
  await page.click('#live-guide li.pose[data-pose="3"] button');
  await waitLiveCount(page, 9, 5000);
  assert.ok(!(await page.$('#live-guide li.pose.lit[data-pose="3"]')), 'the redone pose is no longer lit');
  await page.waitForFunction(() => /dropped/.test(document.getElementById('live-state').textContent), null, { timeout: 5000 });
  await saved(page); // the redo is written to IndexedDB
  await page.reload();
  await waitReady(page);
  await openLive(page);
  await page.waitForFunction(() => document.querySelectorAll('#live-offers li').length > 0, null, { timeout: 15000 });
  const offer = await page.$('#live-offers li[data-state="unfinished"]');
  assert.ok(offer, 'the capture with a redone pose is offered as unfinished');
  assert.match(await offer.textContent(), /9 points/, 'the offer counts 9 points');
  await offer.$eval('button[data-action="live-resume"]', (b) => b.click());
  await waitLiveCount(page, 9, 15000);
  assert.ok(!(await page.$('#live-guide li.pose.lit[data-pose="3"]')), 'after the replay the redone pose is still open');
  assert.ok(Number.isInteger(point), 'had the point index');
});

labTest('live capture: a pulled cable is reported, the points survive a reload, and resuming completes the capture', async () => {
  const page = live.page;
  assert.ok(page, 'the first live test left its page');
  lab.shot = page;
  const stream = live.stream;
  const cut = 280000;
  await openLive(page);
  await page.click('#live-new');
  await waitLiveCount(page, 0, 5000);
  assert.equal((await page.$$('#live-guide li.pose.lit')).length, 0, 'a new capture starts with no pose lit');
  await page.evaluate((cut) => {
    window.__serialPlan = { from: 0, to: cut, end: 'lost' };
  }, cut);
  await page.click('#live-connect');
  await page.waitForFunction(() => /disconnected|断开/.test(document.getElementById('live-msg').textContent) && document.getElementById('live-msg').classList.contains('error'), null, { timeout: 30000 });
  const n = await liveCount(page);
  assert.ok(n >= 3 && n < 10, `some points before the cable was pulled: ${n}`);
  const msg = await text(page, '#live-msg');
  assert.ok(new RegExp(`${n} points`).test(msg) && /kept/.test(msg), `the loss is reported with what was kept: ${msg}`);
  assert.ok(!(await page.$eval('#live-connect', (b) => b.disabled)), 'Connect is available again');
  await saved(page);

  await page.reload();
  await waitReady(page);
  await openLive(page);
  await page.waitForFunction(() => document.querySelector('#live-offers li[data-state="unfinished"]'), null, { timeout: 15000 });
  const offers = await page.$$eval('#live-offers li[data-state="unfinished"]', (ls) => ls.map((l) => ({ sid: l.dataset.sid, text: l.textContent })));
  const mine = offers.find((o) => new RegExp(`${n} points`).test(o.text));
  assert.ok(mine, `the interrupted capture is offered after the reload: ${JSON.stringify(offers)}`);
  const bin = await download(page, () => page.click(`#live-offers li[data-sid="${mine.sid}"] button[data-action="live-kept"][data-ext="bin"]`));
  assert.equal(bin.bytes.subarray(0, 8).toString(), 'MWLOGV01', 'the unfinished capture downloads as a .bin');
  await page.click(`#live-offers li[data-sid="${mine.sid}"] button[data-action="live-resume"]`);
  await waitLiveCount(page, n, 15000);
  assert.match(await text(page, '#live-msg'), /Resumed/, 'the page says it resumed');

  // The board is plugged in again and streams on from where the cable was pulled.
  await page.evaluate((cut) => {
    window.__serialPlan = { from: cut, end: 'hold' };
  }, cut);
  await page.click('#live-connect');
  await page.waitForFunction(() => document.getElementById('tab-acc').getAttribute('aria-selected') === 'true', null, { timeout: 60000 });
  const name = await page.$eval('#name-acc', (o) => o.value);
  await checkLiveFit(page, name);
  await openLive(page);
  assert.equal(await liveCount(page), 10, '10 points after resuming');
  assert.ok(stream.length > cut, 'the stream was cut inside');
  await live.context.close();
  lab.shot = null;
});

labTest('live capture: a stand-in Pixhawk turned on its six faces fills the face bars, and tab 3 fits the capture', async () => {
  const session = simulatedSession('mag');
  const context = await pixhawkContext(lab, session.stream, { chunk: 4096, delayMs: 4, vendor: 0x3162 });
  try {
    const page = lab.watch(await context.newPage(), 'live-mag');
    lab.shot = page;
    await firstVisit(page, lab.url);
    // The board's CAL_MAG0_* (HIGHRES_IMU is calibrated on PX4): the simulator's values.
    await page.click('#tab-mag');
    await fill(page, truthCal(session.truth, 'mag').names);
    await idle(page);
    await openLive(page);
    await page.waitForFunction(() => !document.getElementById('live-connect').disabled, null, { timeout: 15000 });
    await page.check('input[name="live-sensor"][value="mag"]');
    // Done: the 240 samples go to tab 3 by themselves.
    const name = await captureTo(page, 'mag');
    assert.match(name, /^live-mag-\d{8}-\d{6}\.bin$/, `the capture is loaded in tab 3 as a .bin: ${name}`);
    await waitFit(page, 'mag', name);
    const r = await kb(page, '#res-mag');
    const m = await num(page, '#res-mag [data-q="mean_norm"]');
    const F = session.truth.magnitude;
    for (let i = 0; i < 3; i++) {
      // Normalised by the mean norm m rather than the true field F: K·m/F and b/m.
      near(r[`K${i}`], session.truth.scale[i] * (m / F), 0.01, `live magnetometer: K${i} vs the truth`);
      near(r[`b${i}`], session.truth.bias[i] / m, 0.01, `live magnetometer: b${i} vs the truth`);
    }
    await openLive(page);
    const bars = await page.$$eval('#live-guide li.face progress', (ps) => ps.map((p) => Number(p.value)));
    assert.ok(bars.length === 6 && bars.every((v) => v === 40), `all six face bars full: ${bars}`);
    await screenshot(page, 'live-mag-done.png');
  } finally {
    lab.shot = null;
    await context.close();
  }
});

// ------------------------------------------------------------------ issue 10

labTest('#8 the page\'s captured .bin is byte for byte calib capture\'s on the same recording', async () => {
  if (!live.bin) {
    // The session above did not get as far as its download: capture one here.
    const session = simulatedSession('acc');
    const context = await pixhawkContext(lab, session.stream, { chunk: 4096, delayMs: 8, vendor: 0x26ac });
    try {
      const page = lab.watch(await context.newPage(), 'live-bin');
      lab.shot = page;
      await firstVisit(page, lab.url);
      await openLive(page);
      await page.waitForFunction(() => !document.getElementById('live-connect').disabled, null, { timeout: 15000 });
      await page.check('input[name="live-sensor"][value="acc"]');
      await captureTo(page, 'acc');
      await openLive(page);
      await page.waitForFunction(() => !document.getElementById('live-bin').disabled, null, { timeout: 15000 });
      Object.assign(live, { session, bin: (await download(page, () => page.click('#live-bin'))).bytes });
    } finally {
      lab.shot = null;
      await context.close();
    }
  }
  const out = join(tempDir(), 'calib-capture.bin');
  calibJson(['capture', 'acc', live.session.file, '--out', out]);
  const { readFileSync } = await import('node:fs');
  const ref = readFileSync(out);
  const same = Buffer.compare(live.bin, ref) === 0;
  let first = -1;
  if (!same) for (let i = 0; i < Math.max(live.bin.length, ref.length) && first < 0; i++) if (live.bin[i] !== ref[i]) first = i;
  assert.ok(same, `the page's .bin (${live.bin.length} bytes) and calib capture's (${ref.length} bytes) differ first at byte ${first} (header: page ${live.bin.subarray(0, 16).toString('hex')}, calib ${ref.subarray(0, 16).toString('hex')})`);
});

/** calib capture + calib fit on the same session, with the CAL values its board sent (calib fit --params RECORDING). */
function calibOnSession(sensor, session) {
  const bin = join(session.dir, `capture-${sensor}.bin`);
  calibJson(['capture', sensor, session.file, '--out', bin]);
  return calibJson(['fit', sensor, bin, '--params', session.file]);
}

/** The CAL line of a tab and its fields after a live capture: the board's own values, marked so. */
async function checkBoardCal(page, sensor, session) {
  const from = await page.$eval(`#cal-from-${sensor}`, (e) => ({ source: e.dataset.source, text: e.textContent.trim() }));
  assert.equal(from.source, 'board', `the CAL fields hold the board's values, not the sample's: ${JSON.stringify(from)}`);
  assert.match(from.text, /from the board/, `the line beside the fields says where they came from: "${from.text}"`);
  assert.match(from.text, /HIGHRES_IMU/, `and names the calibrated stream: "${from.text}"`);
  const names = truthCal(session.truth, sensor).names;
  for (const [name, value] of Object.entries(names)) {
    assert.equal(Math.fround(Number(await page.$eval(`[name="${name}"]`, (i) => i.value))), Math.fround(value), `${name} is the board's value, read over MAVLink`);
  }
}

labTest('#12 a live accelerometer capture does not inherit the sample\'s CAL_ACC0_*: the board\'s own values fill tab 1, marked so, and it fits what calib fits with them', async () => {
  const session = simulatedSession('acc');
  const context = await pixhawkContext(lab, session.stream, { chunk: 4096, delayMs: 8, vendor: 0x26ac });
  try {
    const page = lab.watch(await context.newPage(), 'live-cal-acc');
    lab.shot = page;
    await firstVisit(page, lab.url);
    assert.equal(await page.$eval('#cal-from-acc', (e) => e.dataset.source), 'sample', 'on a first visit the sample fills CAL_ACC0_*');
    await openLive(page);
    await page.waitForFunction(() => !document.getElementById('live-connect').disabled, null, { timeout: 15000 });
    await page.check('input[name="live-sensor"][value="acc"]');
    const name = await captureTo(page, 'acc');
    await waitFit(page, 'acc', name);
    await checkBoardCal(page, 'acc', session);
    const ref = calibOnSession('acc', session);
    for (let i = 0; i < 3; i++) {
      const b = await text(page, `#res-acc [data-q="b${i}"]`);
      near(Number(b), session.truth.bias[i], 0.05, `b${i} vs the simulator's truth (the board's CAL undone)`);
      printed(b, ref.report.bias[i], `b${i} vs calib capture + calib fit acc`);
      printed(await text(page, `#res-acc [data-q="K${i}"]`), ref.report.scale[i], `K${i} vs calib capture + calib fit acc`);
    }
  } finally {
    lab.shot = null;
    await context.close();
  }
});

labTest('#12 a live magnetometer capture does not inherit the sample\'s CAL_MAG0_*: the board\'s own values fill tab 3, marked so, and it fits what calib fits with them', async () => {
  const session = simulatedSession('mag');
  const context = await pixhawkContext(lab, session.stream, { chunk: 4096, delayMs: 4, vendor: 0x3162 });
  try {
    const page = lab.watch(await context.newPage(), 'live-cal-mag');
    lab.shot = page;
    await firstVisit(page, lab.url);
    assert.equal(await page.$eval('#cal-from-mag', (e) => e.dataset.source), 'sample', 'on a first visit the sample fills CAL_MAG0_*');
    await openLive(page);
    await page.waitForFunction(() => !document.getElementById('live-connect').disabled, null, { timeout: 15000 });
    await page.check('input[name="live-sensor"][value="mag"]');
    const name = await captureTo(page, 'mag');
    await waitFit(page, 'mag', name);
    await checkBoardCal(page, 'mag', session);
    const ref = calibOnSession('mag', session);
    for (let i = 0; i < 3; i++) {
      const bg = await text(page, `#res-mag [data-q="bg${i}"]`);
      near(Number(bg), session.truth.bias[i], 0.01, `b${i} (gauss) vs the simulator's truth (the board's CAL undone)`);
      printed(bg, ref.bias_gauss[i], `b${i} (gauss) vs calib capture + calib fit mag`);
    }
  } finally {
    lab.shot = null;
    await context.close();
  }
});

pageChecksTest();
