// What a first visit loads, and what it moves over the network: a fresh browser profile (no
// cache, no service worker, no storage) opens the page in headless Chromium, and every
// request is recorded until the page is ready, its built-in samples are fitted and drawn,
// its service worker has installed and activated, and nothing more was asked for during a
// second.
//
//   node benches/first_visit.mjs
//
// env: CHROMIUM=path, LAB_ROOT=dir (the page to serve; default this checkout).
// Prints one JSON object ({"kind": "first_visit", …}) on stdout; progress goes to stderr.
//
// Two counts:
// - files: each distinct file the server sent, once, compressed with `gzip -9` as a static
//   server would precompress it, and summed (the target: ≤ 350 KB).
// - wire: what went over the network, request by request, as a student on mobile data pays
//   it: every request the server answered (its own log), for the page, its module worker and
//   its service worker alike, with the body it sent, raw and as a compressing server would
//   send it (gzip -9); and beside it what Chromium says it received, CDP's
//   Network.loadingFinished encodedDataLength summed over the page's, the worker's and the
//   service worker's requests (playwright-core enables Network on each target; a response
//   from the HTTP cache or from the service worker receives 0). CDP counts only headers for
//   the scripts the browser itself fetches for a worker (worker.js, sw.js and what it
//   imports), so the server's log is the count. Measured from `python3 -m http.server`, the
//   server of `make serve` (Last-Modified, no Cache-Control: Chromium may keep what it
//   fetched), and from tests/e2e/server.mjs, which forbids caching (`no-store`) as some hosts
//   do. The goal: the wire equals the once-per-file count.

import { chromium } from 'playwright-core';
import { execFileSync } from 'node:child_process';
import { existsSync, readFileSync, statSync } from 'node:fs';
import { dirname, join, relative, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { serve, servePython } from '../tests/e2e/server.mjs';

const repo = resolve(dirname(fileURLToPath(import.meta.url)), '..');
const root = resolve(process.env.LAB_ROOT || repo);
// The flags of tests/e2e/helpers.mjs (TOOLCHAIN.md).
const FLAGS = ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run', '--disable-background-networking', '--disable-component-update', '--disable-sync'];
const log = (...a) => console.error(...a);

/** The repository file a served path maps to, as the server maps it ('/' → index.html). */
function fileOf(path) {
  let file = join(root, path);
  if (existsSync(file) && statSync(file).isDirectory()) file = join(file, 'index.html');
  return existsSync(file) ? relative(root, file) : null;
}

const gzipped = new Map();
/** A file's size compressed with `gzip -9` (a repository path). */
function gzip9(file) {
  if (!gzipped.has(file)) gzipped.set(file, execFileSync('gzip', ['-9', '-c'], { input: readFileSync(join(root, file)), maxBuffer: 1 << 30 }).length);
  return gzipped.get(file);
}

/**
 * Every request of a first visit from `server` ({url, requests}): the page's, its module
 * worker's and its service worker's, each with what it received from the network.
 * Resolves to {browser version, ready_ms, service_worker, requests: [{path, by, status,
 * from_service_worker, bytes}], served: the server's log}.
 */
async function firstVisit(server) {
  const browser = await chromium.launch({ executablePath: process.env.CHROMIUM || '/usr/bin/chromium', headless: true, args: FLAGS });
  try {
    // A new context is a fresh profile: empty HTTP cache, no service worker, no storage.
    const context = await browser.newContext({ viewport: { width: 1280, height: 900 }, locale: 'en-US' });
    const origin = new URL(server.url).origin;
    const requests = [];
    let last = Date.now();
    // playwright-core follows the page, its dedicated workers and the service worker over CDP
    // (Network.enable on each target); a request's size is CDP's Network.loadingFinished
    // encodedDataLength in the target that made it.
    const record = async (req, failed) => {
      const url = new URL(req.url());
      if (url.origin !== origin) return;
      last = Date.now();
      const res = failed ? null : await req.response();
      const sizes = failed ? null : await req.sizes().catch(() => null);
      requests.push({
        path: decodeURIComponent(url.pathname),
        by: req.serviceWorker() ? 'service worker' : null, // the page or its worker: below
        status: res?.status() ?? null,
        failed: failed ? (req.failure()?.errorText ?? 'failed') : null,
        from_service_worker: res?.fromServiceWorker() ?? false,
        bytes: sizes ? sizes.responseHeadersSize + sizes.responseBodySize : 0,
      });
    };
    context.on('requestfinished', (r) => void record(r, false));
    context.on('requestfailed', (r) => void record(r, true));
    const page = await context.newPage();
    // The page's own target: which of the page's and the worker's requests were the page's.
    const cdp = await context.newCDPSession(page);
    const own = new Map(); // path → requests the page itself made
    cdp.on('Network.requestWillBeSent', (e) => {
      const url = new URL(e.request.url);
      const path = decodeURIComponent(url.pathname);
      if (url.origin === origin) own.set(path, (own.get(path) ?? 0) + 1);
    });
    await cdp.send('Network.enable');
    const errors = [];
    page.on('pageerror', (e) => errors.push(e.message));
    const t0 = Date.now();
    await page.goto(server.url, { waitUntil: 'load' });
    await page.waitForFunction(() => document.documentElement.dataset.ready === '1', null, { timeout: 120000 });
    const readyMs = Date.now() - t0;
    await page.waitForFunction(() => document.documentElement.dataset.busy === '0' && document.documentElement.dataset.drawing !== '1', null, { timeout: 120000, polling: 50 });
    const sw = await page.evaluate(async () => {
      if (!('serviceWorker' in navigator)) return { supported: false };
      const reg = await Promise.race([navigator.serviceWorker.ready, new Promise((r) => setTimeout(() => r(null), 60000))]);
      const w = reg?.active;
      if (w && w.state !== 'activated') await Promise.race([new Promise((r) => w.addEventListener('statechange', () => w.state === 'activated' && r())), new Promise((r) => setTimeout(r, 30000))]);
      return { supported: true, active: !!reg?.active, state: reg?.active?.state ?? null, controls: !!navigator.serviceWorker.controller, caches: await caches.keys() };
    });
    // Then nothing more for a second: whatever else the first visit loads has been asked for.
    let n = -1;
    while (n !== server.requests.length + requests.length || Date.now() - last < 1000) {
      n = server.requests.length + requests.length;
      await page.waitForTimeout(250);
    }
    if (errors.length) throw new Error(`page errors: ${errors.join('; ')}`);
    // A path's first requests outside the service worker are the page's, the rest its worker's.
    const seen = new Map();
    for (const r of requests) {
      if (r.by) continue;
      const k = (seen.get(r.path) ?? 0) + 1;
      seen.set(r.path, k);
      r.by = k <= (own.get(r.path) ?? 0) ? 'page' : 'worker';
    }
    return { chromium: browser.version(), ready_ms: readyMs, service_worker: sw, requests, served: server.requests.map((r) => (typeof r === 'string' ? { path: r, status: null } : r)) };
  } finally {
    await browser.close();
  }
}

/**
 * The wire of one visit: each request the server answered, with its body (a 304 answers
 * If-Modified-Since with headers only), raw and gzip -9, grouped by file ('/' and
 * '/index.html' are one); `by` names who asked for the file without the service worker
 * answering (page, worker, service worker).
 */
function wire(visit) {
  const byFile = new Map();
  const entry = (path) => {
    const file = fileOf(path) ?? path;
    if (!byFile.has(file)) byFile.set(file, { file, paths: [], requests: 0, bodies: 0, bytes: 0, gzip: 0, cdp_bytes: 0, askers: new Set() });
    const e = byFile.get(file);
    if (!e.paths.includes(path)) e.paths.push(path);
    return e;
  };
  for (const r of visit.served) {
    const e = entry(r.path);
    e.requests++;
    if (fileOf(r.path) && (r.status === null || r.status === 200)) {
      e.bodies++;
      e.bytes += statSync(join(root, e.file)).size;
      e.gzip += gzip9(e.file);
    }
  }
  for (const r of visit.requests) {
    if (!byFile.has(fileOf(r.path) ?? r.path)) continue;
    const e = entry(r.path);
    e.cdp_bytes += r.bytes;
    if (!r.from_service_worker) e.askers.add(r.by);
  }
  const files = [...byFile.values()].sort((a, b) => a.file.localeCompare(b.file)).map(({ askers, ...e }) => ({ ...e, by: [...askers].sort() }));
  const sum = (k) => files.reduce((s, e) => s + e[k], 0);
  return {
    requests: sum('requests'),
    bodies: sum('bodies'),
    bytes: sum('bytes'),
    gzip: sum('gzip'),
    cdp_bytes: visit.requests.reduce((s, r) => s + r.bytes, 0),
    twice: files.filter((e) => e.requests > 1).map((e) => `${e.file} ${e.requests}× (${e.by.join(', ')})`),
    files,
    // Answered by the service worker from its cache (no network): path (who asked).
    from_service_worker: [...new Set(visit.requests.filter((r) => r.from_service_worker).map((r) => `${r.path} (${r.by})`))].sort(),
  };
}

/** Each distinct file the server sent with a body, once: raw and gzip -9. */
function files(visit) {
  const out = [];
  const missing = [];
  for (const r of visit.served) {
    if (r.status !== null && r.status !== 200) continue;
    const file = fileOf(r.path);
    if (!file) {
      missing.push(r.path);
      continue;
    }
    const by = [...new Set(visit.requests.filter((q) => q.path === r.path && !q.from_service_worker).map((q) => q.by))].sort();
    const known = out.find((f) => f.file === file); // '/' and '/index.html' are one file
    if (known) {
      known.requests++;
      if (!known.paths.includes(r.path)) known.paths.push(r.path);
      known.by = [...new Set([...known.by, ...by])].sort();
      continue;
    }
    out.push({ file, paths: [r.path], requests: 1, by, raw: statSync(join(root, file)).size, gzip: gzip9(file) });
  }
  out.sort((a, b) => a.file.localeCompare(b.file));
  return { files: out, missing };
}

async function main() {
  if (!existsSync(join(root, 'web/pkg/imucal_wasm_bg.wasm'))) throw new Error('web/pkg is missing: build the module first (make wasm)');
  const result = { kind: 'first_visit' };
  for (const [name, start] of [['python', () => servePython(root)], ['no_store', () => serve(root)]]) {
    const server = await start();
    let visit;
    try {
      visit = await firstVisit(server);
    } finally {
      await server.close();
    }
    const w = wire(visit);
    const kb = (b) => (b / 1024).toFixed(1);
    log(`first visit from ${name === 'python' ? 'python3 -m http.server' : 'a no-store server'}: ${w.requests} requests, ${kb(w.bytes)} KB of bodies (${kb(w.gzip)} KB gzip -9; CDP counted ${kb(w.cdp_bytes)} KB); ready after ${visit.ready_ms} ms`);
    for (const e of w.files) log(`  ${e.paths.join(', ')}: ${e.requests}× (${e.by.join(', ')}), ${kb(e.gzip)} KB gzip -9`);
    if (w.twice.length) log(`  over the network more than once: ${w.twice.join('; ')}`);
    if (name === 'python') {
      // The per-file table and the visit's facts come from the server a student runs.
      const { files: list, missing } = files(visit);
      Object.assign(result, {
        chromium: visit.chromium,
        ready_ms: visit.ready_ms,
        service_worker: visit.service_worker,
        files: list,
        total: { raw: list.reduce((s, f) => s + f.raw, 0), gzip: list.reduce((s, f) => s + f.gzip, 0), requests: visit.served.length },
        not_found: missing,
      });
      log(`  ${list.length} files, ${kb(result.total.raw)} KB raw, ${kb(result.total.gzip)} KB gzip -9 once each`);
    }
    result.wire ??= {};
    result.wire[name] = { ready_ms: visit.ready_ms, ...w };
  }
  console.log(JSON.stringify(result));
}

main().catch((e) => {
  console.error(e);
  process.exit(1);
});
