// @ts-check
// Offline support: keeps every file of one build of the lab (the page, its scripts, the
// calibration module) in a cache named after the build, and answers from it. `make wasm`
// writes web/pkg/build.js with the build's hash, its file lists and each file's SHA-256; a
// new build is a new service worker (the browser compares imported scripts byte for byte),
// which caches the new build whole before it takes over and then deletes the old cache, so
// a page never pairs new JavaScript glue with an old module.
//
// FILES are cached when the service worker installs. LATER (the capture tab's scripts and
// module, the exercise panel's and the built-in exercises, which the first visit does not
// use) are cached when a page first fetches them, or when the page asks on a later visit
// ('cache-later'), or at install if the old build had them: a first visit fetches only what
// it shows, and every visit after it is offline whole.
//
// Each byte crosses the network once (docs/page.md, "Offline"): a file the HTTP cache holds
// with this build's SHA-256 is taken from it, any other is fetched (`cache: 'reload'`), and
// a file the server sends with other bytes fails the install, so the last build stays whole.
//
// All paths are relative to the folder that holds index.html, so the lab works from any
// sub-path. This file is loaded from the sw.js next to index.html with
// importScripts('web/sw.js'), which lets it control the page itself.

/**
 * The service worker's scope, with the build that web/pkg/build.js declares.
 * @type {ServiceWorkerGlobalScope & {BUILD: string, FILES: string[], LATER: string[], SHA256: Record<string, string>}}
 */
const sw = /** @type {any} */ (self);
const ROOT = new URL(/\/web\/sw\.js$/.test(sw.location.pathname) ? '../' : './', sw.location.href);
importScripts(new URL('web/pkg/build.js', ROOT).href);
const CACHE = `imucal-${sw.BUILD}`;
const href = (path) => new URL(path, ROOT).href;
const FILES = sw.FILES.map(href);
const LATER = sw.LATER.map(href);
const SHA256 = new Map(Object.entries(sw.SHA256).map(([path, hash]) => [href(path), hash]));
const INDEX = href('index.html');

/** True if an older build's cache holds a LATER file (by its path): that part was used. */
async function hadLater() {
  for (const key of await caches.keys()) {
    if (!key.startsWith('imucal-') || key === CACHE) continue;
    const cache = await caches.open(key);
    if ((await Promise.all(LATER.map((url) => cache.match(url)))).some(Boolean)) return true;
  }
  return false;
}

/** A response's SHA-256 as build.js gives it: the first 16 hex digits. */
async function sha256(response) {
  const digest = await crypto.subtle.digest('SHA-256', await response.clone().arrayBuffer());
  return Array.from(new Uint8Array(digest, 0, 8), (b) => b.toString(16).padStart(2, '0')).join('');
}

/**
 * Where the HTTP cache may hold a file: its own URL, and for index.html the addresses the
 * open pages of the lab were loaded from (the folder, index.html, with ?lang=zh …).
 */
async function addresses(url) {
  if (url !== INDEX) return [url];
  const pages = await sw.clients.matchAll({ type: 'window', includeUncontrolled: true });
  const opened = pages
    .map((c) => new URL(c.url))
    .filter((u) => u.origin === ROOT.origin && (u.pathname === ROOT.pathname || u.origin + u.pathname === INDEX))
    .map((u) => u.origin + u.pathname + u.search);
  return [...new Set([...opened, ROOT.href, INDEX])];
}

/**
 * This build's copy of a file: the HTTP cache's if it holds this build's bytes (never asking
 * the network), otherwise the server's. Rejects if the server's bytes are another build's.
 */
async function fetchBuilt(url) {
  const want = SHA256.get(url);
  for (const address of await addresses(url)) {
    const cached = await fetch(new Request(address, { cache: 'only-if-cached', mode: 'same-origin' })).catch(() => null);
    if (cached?.ok && (await sha256(cached)) === want) return cached;
  }
  const response = await fetch(new Request(url, { cache: 'reload' }));
  if (!response.ok) throw new Error(`${url}: HTTP ${response.status}`);
  if ((await sha256(response)) !== want) throw new Error(`${url} is not the file of build ${sw.BUILD}`);
  return response;
}

/** Caches the files of `urls` not cached yet: all of them, or (if one fails) none. */
async function cacheAll(cache, urls) {
  const missing = [];
  for (const url of urls) if (!(await cache.match(url))) missing.push(url);
  const responses = await Promise.all(missing.map(fetchBuilt));
  await Promise.all(missing.map((url, i) => cache.put(url, responses[i])));
}

sw.addEventListener('install', (event) => {
  // All or nothing: a build that cannot be cached whole does not replace the one that works.
  event.waitUntil(
    (async () => {
      const existed = await caches.has(CACHE);
      const cache = await caches.open(CACHE);
      try {
        await cacheAll(cache, (await hadLater()) ? [...FILES, ...LATER] : FILES);
      } catch (e) {
        if (!existed) await caches.delete(CACHE);
        throw e;
      }
      await sw.skipWaiting();
    })(),
  );
});

sw.addEventListener('activate', (event) => {
  event.waitUntil(
    caches
      .keys()
      .then((keys) => Promise.all(keys.filter((k) => k.startsWith('imucal-') && k !== CACHE).map((k) => caches.delete(k))))
      .then(() => sw.clients.claim()),
  );
});

// A page asks for the files a first visit left out (the capture tab's, the exercise's) once
// this worker controls it: on a later visit of the lab, or when an exercise opens.
sw.addEventListener('message', (event) => {
  if (event.data === 'cache-later') event.waitUntil(caches.open(CACHE).then((cache) => cacheAll(cache, LATER)));
});

sw.addEventListener('fetch', (event) => {
  const req = event.request;
  if (req.method !== 'GET') return;
  const url = new URL(req.url);
  if (url.origin !== sw.location.origin || !url.href.startsWith(ROOT.href)) return;
  // The page itself with any query (?lang=zh) is the same cached index.html.
  const key = req.mode === 'navigate' ? INDEX : url.origin + url.pathname;
  event.respondWith(
    caches.open(CACHE).then(async (cache) => {
      const cached = await cache.match(key);
      if (cached) return cached;
      // A LATER file of this build is fetched (once, checked) and kept; files outside the
      // build (a teacher's exercise beside the page) come from the network.
      try {
        if (LATER.includes(key)) {
          const response = await fetchBuilt(key);
          await cache.put(key, response.clone());
          return response;
        }
        return await fetch(req);
      } catch {
        return new Response('Offline and not cached.', { status: 503, statusText: 'Offline' });
      }
    }),
  );
});
