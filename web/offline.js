// @ts-check
// The page's side of the service worker (web/sw.js, registered as the sw.js beside
// index.html so that it controls the page itself).
//
// On a first visit nothing controls the page: main.js calls takeOver() as it starts, which
// registers the service worker, and waits for it before it loads the calibration module.
// By then the page has its scripts, so the install takes them (and index.html, the style
// sheet) from the HTTP cache, fetches what the page has not loaded yet (the module, the
// worker's script) and takes over the page; the page's and the module worker's requests for
// the module are then answered from its cache. Each file crosses the network once, where
// loading the module first made the page, the worker and the install fetch it each.
// Without a service worker (none in this browser, a file:// page, an install that fails)
// the page goes on from the network.
//
// On a later visit the service worker already answers; once the lab is ready, laterVisit()
// checks for a new build and asks for the files a first visit leaves out (the capture
// tab's, the exercise's: 'cache-later').

const sw = 'serviceWorker' in navigator && /^https?:$/.test(location.protocol) ? navigator.serviceWorker : null;
const returning = Boolean(sw?.controller);
// updateViaCache 'none': a check for a new build asks the server for sw.js and what it
// imports (web/sw.js, web/pkg/build.js), never the HTTP cache.
const register = () => sw.register(new URL('sw.js', document.baseURI), { updateViaCache: 'none' });

/** Resolves once a service worker controls the page, or once none will on this visit. */
export async function takeOver() {
  if (!sw || returning) return;
  let reg;
  try {
    reg = await register();
  } catch {
    return;
  }
  const worker = reg.installing ?? reg.waiting;
  // An active worker that does not control the page: a reload that bypassed it (Shift+reload).
  if (!worker) return;
  await new Promise((done) => {
    sw.addEventListener('controllerchange', done, { once: true });
    worker.addEventListener('statechange', () => worker.state === 'redundant' && done());
    if (sw.controller || worker.state === 'redundant') done();
  });
}

/** On a later visit, once the lab is ready: a check for a new build, and the LATER files. */
export function laterVisit() {
  if (!sw || !returning) return;
  register()
    .then(() => sw.ready)
    .then((r) => r.active?.postMessage('cache-later'))
    .catch(() => {});
}
