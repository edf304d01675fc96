// Offline support: keeps every file of one build of the lab (the page, its scripts, the
// calibration module) in a cache named after the build, and answers from it. `make wasm`
// writes web/pkg/build.js with the build's hash and its file list; a new build is a new
// service worker (the browser compares imported scripts byte for byte), which caches the
// new build whole before it takes over and then deletes the old cache, so a page never
// pairs new JavaScript glue with an old module.
//
// All paths are relative to the folder that holds index.html, so the lab works from any
// sub-path. This file is loaded from the sw.js next to index.html with
// importScripts('web/sw.js'), which lets it control the page itself.

const ROOT = new URL(/\/web\/sw\.js$/.test(self.location.pathname) ? '../' : './', self.location.href);
importScripts(new URL('web/pkg/build.js', ROOT).href);
const CACHE = `imucal-${self.BUILD}`;
const FILES = self.FILES.map((p) => new URL(p, ROOT).href);
// The exercise panel, its module and the built-in exercises: cached into this build's cache
// the first time a page asks for them (a first visit of the lab does not load them), and
// answered from there afterwards, offline too.
const LAZY = new Set((self.LAZY ?? []).map((p) => new URL(p, ROOT).href));

self.addEventListener('install', (event) => {
  // All or nothing: a build that cannot be cached whole does not replace the one that works.
  event.waitUntil(
    caches
      .open(CACHE)
      .then((cache) => cache.addAll(FILES.map((url) => new Request(url, { cache: 'reload' }))))
      .then(() => self.skipWaiting()),
  );
});

self.addEventListener('activate', (event) => {
  event.waitUntil(
    caches
      .keys()
      .then((keys) => Promise.all(keys.filter((k) => k.startsWith('imucal-') && k !== CACHE).map((k) => caches.delete(k))))
      .then(() => self.clients.claim()),
  );
});

// An exercise page asks for the exercise files once this worker controls it, so that the
// exercise opens offline from then on.
self.addEventListener('message', (event) => {
  if (event.data === 'cache-exercise') event.waitUntil(caches.open(CACHE).then((cache) => cache.addAll([...LAZY])));
});

self.addEventListener('fetch', (event) => {
  const req = event.request;
  if (req.method !== 'GET') return;
  const url = new URL(req.url);
  if (url.origin !== self.location.origin || !url.href.startsWith(ROOT.href)) return;
  // The page itself with any query (?lang=zh) is the same cached index.html.
  const key = req.mode === 'navigate' ? new URL('index.html', ROOT).href : url.origin + url.pathname;
  event.respondWith(
    caches.open(CACHE).then(async (cache) => {
      const cached = await cache.match(key);
      if (cached) return cached;
      if (LAZY.has(key)) {
        const response = await fetch(new Request(key, { cache: 'reload' })).catch(() => null);
        if (response && response.ok) {
          await cache.put(key, response.clone());
          return response;
        }
        if (response) return response;
      }
      // Files outside the build (a teacher's exercise beside the page) come from the network.
      return fetch(req).catch(() => new Response('Offline and not cached.', { status: 503, statusText: 'Offline' }));
    }),
  );
});
