// @ts-check
// Persistence: settings (form values, tab, language, type size) in localStorage; the last
// loaded files (their bytes) in IndexedDB; live captures as the raw bytes received, in
// append-only chunks. All fail quietly (private windows, quotas): the page then simply
// starts fresh next time.
//
// Live captures: 'live' holds one record per session {sid, sensor, started, updated, bytes,
// points, done, delivered}; 'live-chunks' holds its operations under the key [sid, seq]:
// {t: 'b', data: ArrayBuffer} (bytes received) or {t: 'r', index} (a pose the student
// chose to redo). Replaying them in seq order into a fresh LiveCapture restores the session.

const SETTINGS_KEY = 'imucal.settings.v1';
const DB_NAME = 'imucal';
const STORE = 'files';
const LIVE = 'live';
const CHUNKS = 'live-chunks';
export const MAX_KEPT_BYTES = 64 * 1024 * 1024;

// <html data-saving="1"> while a write is pending on the page's thread (settings not yet
// written, a transaction not yet complete, a file the worker is still keeping); the
// end-to-end tests wait on it before a reload. No-op in the worker.
let writes = 0;
/** The page's globals, absent in the worker (which imports this file too). */
const page = /** @type {any} */ (globalThis);

export function pending(delta) {
  writes = Math.max(0, writes + delta);
  if (page.document) page.document.documentElement.dataset.saving = writes ? '1' : '0';
}

export function loadSettings() {
  try {
    const s = page.localStorage.getItem(SETTINGS_KEY);
    return s ? JSON.parse(s) : null;
  } catch {
    return null;
  }
}

export function saveSettings(settings) {
  try {
    page.localStorage.setItem(SETTINGS_KEY, JSON.stringify(settings));
  } catch {
    /* storage full or disabled: nothing to keep */
  }
}

let dbPromise = null;
function db() {
  if (!dbPromise) {
    dbPromise = new Promise((resolve) => {
      try {
        const req = indexedDB.open(DB_NAME, 2);
        req.onupgradeneeded = () => {
          const d = req.result;
          for (const name of [STORE, LIVE, CHUNKS]) if (!d.objectStoreNames.contains(name)) d.createObjectStore(name);
        };
        req.onsuccess = () => resolve(req.result);
        req.onerror = () => resolve(null);
        req.onblocked = () => resolve(null);
      } catch {
        resolve(null);
      }
    });
  }
  return dbPromise;
}

/**
 * Runs `fn` on the object stores `stores` (one name, or several: `fn` then gets each) in one
 * transaction; resolves to the result of the request `fn` returns, once it is complete.
 * @param {IDBTransactionMode} mode
 * @param {(...stores: IDBObjectStore[]) => IDBRequest | undefined} fn
 * @param {string | string[]} [stores]
 */
function tx(mode, fn, stores = STORE) {
  if (mode !== 'readwrite') return run(mode, fn, stores);
  pending(1);
  return run(mode, fn, stores).finally(() => pending(-1));
}

/**
 * @param {IDBTransactionMode} mode
 * @param {(...stores: IDBObjectStore[]) => IDBRequest | undefined} fn
 * @param {string | string[]} stores
 */
async function run(mode, fn, stores) {
  const d = await db();
  if (!d) return undefined;
  return new Promise((resolve) => {
    try {
      const t = d.transaction(stores, mode);
      const req = Array.isArray(stores) ? fn(...stores.map((n) => t.objectStore(n))) : fn(t.objectStore(stores));
      t.oncomplete = () => resolve(req?.result);
      t.onerror = () => resolve(undefined);
      t.onabort = () => resolve(undefined);
    } catch {
      resolve(undefined);
    }
  });
}

/** Keeps {name, bytes: ArrayBuffer, truth?} under `slot`. */
export function saveFile(slot, record) {
  if (record.bytes.byteLength > MAX_KEPT_BYTES) return Promise.resolve(false);
  return tx('readwrite', (s) => s.put(record, slot)).then(() => true);
}

export function loadFile(slot) {
  return tx('readonly', (s) => s.get(slot));
}

export function deleteFile(slot) {
  return tx('readwrite', (s) => s.delete(slot));
}

// ---------------------------------------------------------------- live captures

const chunkRange = (sid) => IDBKeyRange.bound([sid, 0], [sid, Infinity]);

/**
 * Appends `ops` (see the top of this file) to session `meta.sid` from sequence number
 * `seq` on, and updates its record, in one transaction. Resolves true when written.
 */
export function liveAppend(meta, seq, ops) {
  return tx(
    'readwrite',
    (live, chunks) => {
      ops.forEach((op, i) => chunks.put(op, [meta.sid, seq + i]));
      return live.put(meta, meta.sid);
    },
    [LIVE, CHUNKS],
  ).then((r) => r !== undefined);
}

/** Updates a session's record only. */
export function liveSaveMeta(meta) {
  return tx('readwrite', (live) => live.put(meta, meta.sid), LIVE);
}

/** Every kept session's record, newest first. */
export async function liveSessions() {
  const all = (await tx('readonly', (live) => live.getAll(), LIVE)) ?? [];
  return all.sort((a, b) => (b.updated ?? 0) - (a.updated ?? 0));
}

/** A session's operations in order. */
export async function liveOps(sid) {
  return (await tx('readonly', (chunks) => chunks.getAll(chunkRange(sid)), CHUNKS)) ?? [];
}

export function liveDelete(sid) {
  return tx(
    'readwrite',
    (live, chunks) => {
      chunks.delete(chunkRange(sid));
      return live.delete(sid);
    },
    [LIVE, CHUNKS],
  );
}
