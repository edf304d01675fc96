// A tiny static file server for the end-to-end tests: 127.0.0.1, a free port, the MIME
// types the lab needs (application/wasm for the module), no caching, no directory listing.
// And servePython: the server a student runs, for what its caching headers change.

import { spawn } from 'node:child_process';
import { createServer } from 'node:http';
import { readFile, stat } from 'node:fs/promises';
import { extname, join, normalize, resolve, sep } from 'node:path';
import { createInterface } from 'node:readline';

const TYPES = {
  '.html': 'text/html; charset=utf-8',
  '.js': 'text/javascript; charset=utf-8',
  '.mjs': 'text/javascript; charset=utf-8',
  '.css': 'text/css; charset=utf-8',
  '.json': 'application/json; charset=utf-8',
  '.wasm': 'application/wasm',
  '.png': 'image/png',
  '.svg': 'image/svg+xml',
  '.ico': 'image/x-icon',
  '.txt': 'text/plain; charset=utf-8',
  '.md': 'text/markdown; charset=utf-8',
  '.bin': 'application/octet-stream',
  '.mat': 'application/octet-stream',
};

/**
 * Serves `root` on 127.0.0.1; resolves to {url, port, close(), requests: [paths]}. `extra`
 * maps a path ('/x/ex.json') to a body served as well (a test's file, kept out of the tree).
 */
export function serve(root, extra = {}) {
  const base = resolve(root);
  const requests = [];
  const server = createServer(async (req, res) => {
    const path = decodeURIComponent(new URL(req.url, 'http://127.0.0.1').pathname);
    requests.push(path);
    if (Object.hasOwn(extra, path)) {
      const body = Buffer.from(extra[path]);
      res.writeHead(200, { 'Content-Type': TYPES[extname(path).toLowerCase()] ?? 'application/octet-stream', 'Content-Length': body.length, 'Cache-Control': 'no-store' });
      res.end(req.method === 'HEAD' ? undefined : body);
      return;
    }
    let file = normalize(join(base, path));
    if (file !== base && !file.startsWith(base + sep)) {
      res.writeHead(403).end('forbidden');
      return;
    }
    try {
      if ((await stat(file)).isDirectory()) file = join(file, 'index.html');
      const body = await readFile(file);
      res.writeHead(200, {
        'Content-Type': TYPES[extname(file).toLowerCase()] ?? 'application/octet-stream',
        'Content-Length': body.length,
        'Cache-Control': 'no-store',
      });
      res.end(req.method === 'HEAD' ? undefined : body);
    } catch {
      res.writeHead(404, { 'Content-Type': 'text/plain' }).end('not found');
    }
  });
  return new Promise((ok, fail) => {
    server.once('error', fail);
    server.listen(0, '127.0.0.1', () => {
      const { port } = server.address();
      ok({ url: `http://127.0.0.1:${port}/`, port, requests, close: () => new Promise((r) => {
        server.close(r);
        server.closeAllConnections?.();
      }) });
    });
  });
}

/**
 * The lab as a student serves it (`make serve`): `python3 -m http.server` on 127.0.0.1 and a
 * free port. It sends Last-Modified and no Cache-Control, so Chromium may keep what it
 * fetched (heuristic caching) and asks again with If-Modified-Since (304). Resolves to
 * {url, port, requests: [{method, path, status}] from its access log, close()}.
 */
export function servePython(root) {
  const child = spawn('python3', ['-u', '-m', 'http.server', '--bind', '127.0.0.1', '--directory', resolve(root), '0'], { stdio: ['ignore', 'pipe', 'pipe'] });
  const requests = [];
  // One access-log line per request on stderr: … "GET /web/main.js HTTP/1.1" 200 -
  createInterface({ input: child.stderr }).on('line', (line) => {
    const m = /"(\w+) (\S+) HTTP\/[\d.]+" (\d{3})/.exec(line);
    if (m) requests.push({ method: m[1], path: decodeURIComponent(new URL(m[2], 'http://127.0.0.1').pathname), status: Number(m[3]) });
  });
  const closed = new Promise((r) => child.once('exit', r));
  const close = () => {
    if (child.exitCode === null && child.signalCode === null) child.kill();
    return closed;
  };
  return new Promise((ok, fail) => {
    child.once('error', fail);
    child.once('exit', (code) => fail(new Error(`python3 -m http.server exited (${code}) before it served`)));
    createInterface({ input: child.stdout }).on('line', (line) => {
      const m = /port (\d+)/.exec(line);
      if (m) ok({ url: `http://127.0.0.1:${m[1]}/`, port: Number(m[1]), requests, close });
    });
  });
}
