// @ts-check
// Offline support: keeps every file of one build of the lab (the page, its scripts, the
// calibration module) in a cache named after the build, and answers from it. `make wasm`
// writes web/pkg/build.js with the build's hash and its file lists; a new build is a new
// service worker (the browser compares imported scripts byte for byte), which caches the
// new build whole before it takes over and then deletes the old cache, so a page never
// pairs new JavaScript glue with an old module.
//
// FILES are cached when the service worker installs. LATER (the capture tab's scripts and
// module, the exercise panel's and the built-in exercises, which the first visit does not
// use) are cached when a page first fetches them,
// or when the page asks on a later visit ('cache-later'), or at install if the old build
// had them: a first visit fetches only what it shows, and every visit after it is offline
// whole.
//
// All paths are relative to the folder that holds index.html, so the lab works from any
// sub-path. This file is loaded from the sw.js next to index.html with
// importScripts('web/sw.js'), which lets it control the page itself.

const ROOT = new URL(/\/web\/sw\.js$/.test(self.location.pathname) ? '../' : './', self.location.href);
importScripts(new URL('web/pkg/build.js', ROOT).href);
const CACHE = `imucal-${self.BUILD}`;
const FILES = self.FILES.map((p) => new URL(p, ROOT).href);
const LATER = self.LATER.map((p) => new URL(p, ROOT).href);

/** True if an older build's cache holds a LATER file (by its path): that part was used. */
async function hadLater() {
  const paths = self.LATER;
  for (const key of await caches.keys()) {
    if (!key.startsWith('imucal-') || key === CACHE) continue;
    const cache = await caches.open(key);
    if ((await Promise.all(paths.map((p) => cache.match(new URL(p, ROOT).href)))).some(Boolean)) return true;
  }
  return false;
}

const fresh = (urls) => urls.map((url) => new Request(url, { cache: 'reload' }));

self.addEventListener('install', (event) => {
  // All or nothing: a build that cannot be cached whole does not replace the one that works.
  event.waitUntil(
    (async () => {
      const cache = await caches.open(CACHE);
      await cache.addAll(fresh((await hadLater()) ? [...FILES, ...LATER] : FILES));
      await self.skipWaiting();
    })(),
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

// A page asks for the files a first visit left out (the capture tab's, the exercise's) once
// this worker controls it: on a later visit of the lab, or when an exercise opens.
self.addEventListener('message', (event) => {
  if (event.data === 'cache-later') event.waitUntil(caches.open(CACHE).then((cache) => cache.addAll(fresh(LATER))));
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
      // A LATER file of this build is fetched afresh and kept; files outside the build (a
      // teacher's exercise beside the page) come from the network.
      try {
        if (LATER.includes(key)) {
          const response = await fetch(new Request(key, { cache: 'reload' }));
          if (response.ok) await cache.put(key, response.clone());
          return response;
        }
        return await fetch(req);
      } catch {
        return new Response('Offline and not cached.', { status: 503, statusText: 'Offline' });
      }
    }),
  );
});
