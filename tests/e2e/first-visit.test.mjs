// What a first visit costs over the network, as a student on mobile data pays it: from
// `python3 -m http.server` (the server of `make serve`), every file of the first visit
// crosses the network once, the module is fetched by the service worker's install and
// never by the page or its worker, and the next visit works offline. A service worker that
// cannot install leaves the lab loading from the network as any page.

import { after, before } from 'node:test';
import { assert, idle, labTest, near, num, openLab, pageChecksTest, root, serve, tempDir, waitReady } from './helpers.mjs';
import { servePython } from './server.mjs';
import { cpSync, readFileSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import vm from 'node:vm';

let lab;
before(async () => {
  lab = await openLab({ visit: false });
});
after(() => lab?.close());

/** web/pkg/build.js as the service worker reads it: {BUILD, FILES, LATER, SHA256}. */
function manifest(dir = root) {
  const self = {};
  vm.runInNewContext(readFileSync(join(dir, 'web/pkg/build.js'), 'utf8'), { self });
  return JSON.parse(JSON.stringify(self)); // this realm's arrays and objects
}

/** The file of the lab a served path is ('/' is index.html). */
const fileOf = (path) => (path.endsWith('/') ? `${path}index.html` : path).slice(1);

/** Opens the lab and waits until it is ready, fitted, drawn and its service worker in control. */
async function visit(page, url) {
  await page.goto(url, { waitUntil: 'load' });
  await waitReady(page);
  await page.waitForFunction(() => document.getElementById('res-acc').dataset.file && document.getElementById('res-mag').dataset.file, null, { timeout: 60000 });
  await idle(page);
}

/** Waits until the server has been asked nothing for a second. */
async function quiet(page, server) {
  for (let n = -1; n !== server.requests.length; ) {
    n = server.requests.length;
    await page.waitForTimeout(1000);
  }
}

labTest('a first visit fetches each file over the network once; page and worker get the module from the service worker', async () => {
  const server = await servePython(root);
  const context = await lab.newContext();
  // Every request the page, its module worker and its service worker make, and who answered.
  const asked = [];
  context.on('requestfinished', async (r) => {
    const res = await r.response();
    asked.push({ path: new URL(r.url()).pathname, bySw: Boolean(r.serviceWorker()), fromSw: Boolean(res?.fromServiceWorker()) });
  });
  try {
    const page = lab.watch(await context.newPage(), 'first-visit');
    lab.shot = page;
    await visit(page, server.url);
    await page.waitForFunction(() => navigator.serviceWorker.controller?.state === 'activated', null, { timeout: 30000 });
    await quiet(page, server);

    const { FILES, LATER } = manifest();
    const count = new Map();
    for (const r of server.requests) count.set(fileOf(r.path), (count.get(fileOf(r.path)) ?? 0) + 1);
    const twice = [...count].filter(([, n]) => n > 1).map(([f, n]) => `${f} ${n}×`);
    assert.deepEqual(twice, [], `each file crosses the network once on a first visit (the server answered ${server.requests.map((r) => `${r.path} ${r.status}`).join(', ')})`);
    assert.deepEqual(server.requests.filter((r) => r.status !== 200), [], 'every request has its answer in full (no 304, no 404)');
    for (const f of FILES) assert.ok(count.has(f), `${f} (a file of the first visit) came from the server`);
    assert.deepEqual(LATER.filter((f) => count.has(f)), [], 'the first visit does not fetch the capture tab, the flight-log readers or the exercise');

    // The module: fetched by the service worker's install; the page's and the worker's requests
    // for it were answered from its cache, never from the network or the HTTP cache.
    const wasm = '/web/pkg/imucal_wasm_bg.wasm';
    assert.equal(count.get(wasm.slice(1)), 1, 'the module crosses the network once');
    const wasmAsked = asked.filter((a) => a.path === wasm && !a.bySw);
    assert.ok(wasmAsked.length >= 2, `the page and its worker both asked for the module (${wasmAsked.length} requests)`);
    assert.ok(wasmAsked.every((a) => a.fromSw), 'the service worker answered every request of the page and the worker for the module');
    // The page fetched itself only what it loads before the service worker takes over: the
    // module worker's script and the module came from the install, through the cache.
    const direct = [...new Set(asked.filter((a) => !a.bySw && !a.fromSw).map((a) => fileOf(a.path)))].sort();
    assert.deepEqual(direct, FILES.filter((f) => f !== wasm.slice(1) && f !== 'web/worker.js').sort(), 'the page fetched index.html, its style sheet and its scripts itself, nothing more');

    // The next visit, with no network at all: the lab and its fit.
    await context.setOffline(true);
    await server.close();
    await visit(page, server.url);
    for (let i = 0; i < 3; i++) near(await num(page, `#res-acc [data-q="fK${i}"]`), await num(page, `#res-acc [data-q="tK${i}"]`), 0.01, `offline fit: K${i} vs its true value`);
  } finally {
    lab.shot = null;
    await context.close();
    await server.close();
  }
});

labTest('a service worker that cannot install leaves the lab loading from the network', async () => {
  // A build whose module is not the one build.js names (a copy to the server left half done):
  // its service worker never installs, and the first visit goes on without it.
  const copy = tempDir();
  for (const f of ['index.html', 'sw.js', 'web']) cpSync(join(root, f), join(copy, f), { recursive: true });
  const m = manifest(copy);
  const wasm = 'web/pkg/imucal_wasm_bg.wasm';
  const build = readFileSync(join(copy, 'web/pkg/build.js'), 'utf8');
  writeFileSync(join(copy, 'web/pkg/build.js'), build.replace(m.SHA256[wasm], '0123456789abcdef'));
  const server = await serve(copy);
  const context = await lab.newContext();
  try {
    const page = lab.watch(await context.newPage(), 'no-install');
    lab.shot = page;
    await visit(page, server.url);
    const sw = await page.evaluate(async () => {
      const reg = await navigator.serviceWorker.getRegistration();
      return { controlled: Boolean(navigator.serviceWorker.controller), active: Boolean(reg?.active), caches: await caches.keys() };
    });
    assert.deepEqual(sw, { controlled: false, active: false, caches: [] }, 'no service worker and no cache of the half-copied build');
    for (let i = 0; i < 3; i++) near(await num(page, `#res-acc [data-q="fK${i}"]`), await num(page, `#res-acc [data-q="tK${i}"]`), 0.01, `fit without a service worker: K${i} vs its true value`);
  } finally {
    lab.shot = null;
    await context.close();
    await server.close();
  }
});

pageChecksTest();
