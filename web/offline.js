// @ts-check
// The page's side of the service worker (web/sw.js, registered as the sw.js beside
// index.html so that it controls the page itself). On a first visit main.js calls
// takeOver() before it loads the module, so the install takes the page's files from the
// HTTP cache and each file crosses the network once (docs/page.md, "Offline"); on a later
// visit laterVisit() checks for a new build and asks for the files a first visit leaves out.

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
