// Offline support: keeps the page, its scripts and the calibration module in a cache, and
// answers from the cache first (then refreshes the copy in the background), so the lab
// opens without a network after the first visit. Bump VERSION to drop old copies.
//
// All paths are relative to the folder that holds index.html, so the lab works from any
// sub-path. This file may be registered as web/sw.js, or loaded from a sw.js next to
// index.html with importScripts('web/sw.js') (which lets it control the page itself).

const VERSION = 'imucal-v3';
const ROOT = new URL(/\/web\/sw\.js$/.test(self.location.pathname) ? '../' : './', self.location.href);
const SHELL = [
  './',
  'index.html',
  'sw.js',
  'web/main.js',
  'web/engine.js',
  'web/worker.js',
  'web/i18n.js',
  'web/plots.js',
  'web/store.js',
  'web/serial.js',
  'web/capture.js',
  'web/exports.js',
  'web/style.css',
  'web/pkg/imucal_wasm.js',
  'web/pkg/imucal_wasm_bg.wasm',
].map((p) => new URL(p, ROOT).href);

self.addEventListener('install', (event) => {
  event.waitUntil(
    caches
      .open(VERSION)
      .then((cache) => Promise.all(SHELL.map((url) => cache.add(new Request(url, { cache: 'reload' })).catch(() => {}))))
      .then(() => self.skipWaiting()),
  );
});

self.addEventListener('activate', (event) => {
  event.waitUntil(
    caches
      .keys()
      .then((keys) => Promise.all(keys.filter((k) => k.startsWith('imucal-') && k !== VERSION).map((k) => caches.delete(k))))
      .then(() => self.clients.claim()),
  );
});

self.addEventListener('fetch', (event) => {
  const req = event.request;
  if (req.method !== 'GET') return;
  const url = new URL(req.url);
  if (url.origin !== self.location.origin || !url.href.startsWith(ROOT.href)) return;
  // The page itself with any query (?lang=zh) is the same cached index.html.
  const key = req.mode === 'navigate' ? new URL('index.html', ROOT).href : url.origin + url.pathname;
  event.respondWith(
    caches.open(VERSION).then(async (cache) => {
      const cached = await cache.match(key);
      const fresh = fetch(req)
        .then((res) => {
          if (res.ok && res.type === 'basic') cache.put(key, res.clone());
          return res;
        })
        .catch(() => null);
      if (cached) {
        event.waitUntil(fresh);
        return cached;
      }
      return (await fresh) || new Response('Offline and not cached yet.', { status: 503, statusText: 'Offline' });
    }),
  );
});
