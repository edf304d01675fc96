// What a first visit loads: a fresh browser profile (no cache, no service worker, no
// storage) opens the page in headless Chromium, and every request the static server answers
// is recorded until the page is ready, its built-in samples are fitted and drawn, and its
// service worker has installed (it fetches the whole build into its cache) and activated.
// Each distinct file served from the checkout is then compressed with `gzip -9`, as a
// static server would precompress it, and the sizes are summed.
//
//   node benches/first_visit.mjs
//
// env: CHROMIUM=path, LAB_ROOT=dir (the page to serve; default this checkout).
// Prints one JSON object ({"kind": "first_visit", …}) on stdout; progress goes to stderr.
//
// A file fetched twice (by the page, then again by the service worker's install with
// `cache: 'reload'`) is counted once, with its number of requests; "who" says whether the
// page (its scripts and the module worker) asked for it, the service worker, or both.

import { chromium } from 'playwright-core';
import { execFileSync } from 'node:child_process';
import { existsSync, readFileSync, statSync } from 'node:fs';
import { dirname, join, relative, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { serve } from '../tests/e2e/server.mjs';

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

const gzip9 = (bytes) => execFileSync('gzip', ['-9', '-c'], { input: bytes, maxBuffer: 1 << 30 }).length;

async function main() {
  if (!existsSync(join(root, 'web/pkg/imucal_wasm_bg.wasm'))) throw new Error('web/pkg is missing: build the module first (make wasm)');
  const server = await serve(root);
  const browser = await chromium.launch({ executablePath: process.env.CHROMIUM || '/usr/bin/chromium', headless: true, args: FLAGS });
  try {
    // A new context is a fresh profile: empty HTTP cache, no service worker, no storage.
    const context = await browser.newContext({ viewport: { width: 1280, height: 900 }, locale: 'en-US' });
    const who = new Map(); // path → Set('page' | 'service worker')
    let last = Date.now();
    context.on('request', (req) => {
      const url = new URL(req.url());
      if (url.origin !== new URL(server.url).origin) return;
      const path = decodeURIComponent(url.pathname);
      if (!who.has(path)) who.set(path, new Set());
      who.get(path).add(req.serviceWorker() ? 'service worker' : 'page');
      last = Date.now();
    });
    const page = await context.newPage();
    const errors = [];
    page.on('pageerror', (e) => errors.push(e.message));
    const t0 = Date.now();
    await page.goto(server.url, { waitUntil: 'load' });
    await page.waitForFunction(() => document.documentElement.dataset.ready === '1', null, { timeout: 120000 });
    const readyMs = Date.now() - t0;
    await page.waitForFunction(() => document.documentElement.dataset.busy === '0' && document.documentElement.dataset.drawing !== '1', null, { timeout: 120000, polling: 50 });
    // The service worker registers once the page is ready; its install fetches the build.
    const sw = await page.evaluate(async () => {
      if (!('serviceWorker' in navigator)) return { supported: false };
      const reg = await Promise.race([navigator.serviceWorker.ready, new Promise((r) => setTimeout(() => r(null), 60000))]);
      const w = reg?.active;
      if (w && w.state !== 'activated') await Promise.race([new Promise((r) => w.addEventListener('statechange', () => w.state === 'activated' && r())), new Promise((r) => setTimeout(r, 30000))]);
      return { supported: true, active: !!reg?.active, state: reg?.active?.state ?? null, caches: await caches.keys() };
    });
    // Then nothing more for a second: whatever else the first visit loads has been asked for.
    let n = -1;
    while (n !== server.requests.length || Date.now() - last < 1000) {
      n = server.requests.length;
      await page.waitForTimeout(250);
    }
    if (errors.length) throw new Error(`page errors: ${errors.join('; ')}`);

    const byPath = new Map();
    for (const path of server.requests) byPath.set(path, (byPath.get(path) ?? 0) + 1);
    const files = [];
    const missing = [];
    for (const [path, requests] of byPath) {
      const file = fileOf(path);
      if (!file) {
        missing.push(path);
        continue;
      }
      const bytes = readFileSync(join(root, file));
      const by = [...(who.get(path) ?? [])].sort();
      const known = files.find((f) => f.file === file); // '/' and '/index.html' are one file
      if (known) {
        known.requests += requests;
        known.paths.push(path);
        known.by = [...new Set([...known.by, ...by])].sort();
        continue;
      }
      files.push({ file, paths: [path], requests, by, raw: bytes.length, gzip: gzip9(bytes) });
    }
    files.sort((a, b) => a.file.localeCompare(b.file));
    const total = { raw: files.reduce((s, f) => s + f.raw, 0), gzip: files.reduce((s, f) => s + f.gzip, 0), requests: server.requests.length };
    log(`first visit: ${files.length} files in ${total.requests} requests, ${(total.raw / 1024).toFixed(1)} KB raw, ${(total.gzip / 1024).toFixed(1)} KB gzip -9 (ready after ${readyMs} ms)`);
    for (const f of files) log(`  ${f.file}: ${(f.gzip / 1024).toFixed(1)} KB gzip -9, ${f.requests}× (${f.by.join(', ') || '?'})`);
    if (missing.length) log(`  not found (404): ${missing.join(', ')}`);
    console.log(JSON.stringify({ kind: 'first_visit', chromium: browser.version(), ready_ms: readyMs, service_worker: sw, files, total, not_found: missing }));
  } finally {
    await browser.close();
    await server.close();
  }
}

main().catch((e) => {
  console.error(e);
  process.exit(1);
});
