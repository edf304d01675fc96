// Persistence: settings (form values, tab, language, type size) in localStorage; the last
// loaded files (their bytes) in IndexedDB. Both fail quietly (private windows, quotas):
// the page then simply starts fresh next time.

const SETTINGS_KEY = 'imucal.settings.v1';
const DB_NAME = 'imucal';
const STORE = 'files';
export const MAX_KEPT_BYTES = 64 * 1024 * 1024;

export function loadSettings() {
  try {
    const s = localStorage.getItem(SETTINGS_KEY);
    return s ? JSON.parse(s) : null;
  } catch {
    return null;
  }
}

export function saveSettings(settings) {
  try {
    localStorage.setItem(SETTINGS_KEY, JSON.stringify(settings));
  } catch {
    /* storage full or disabled: nothing to keep */
  }
}

let dbPromise = null;
function db() {
  if (!dbPromise) {
    dbPromise = new Promise((resolve) => {
      try {
        const req = indexedDB.open(DB_NAME, 1);
        req.onupgradeneeded = () => req.result.createObjectStore(STORE);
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

async function tx(mode, fn) {
  const d = await db();
  if (!d) return undefined;
  return new Promise((resolve) => {
    try {
      const t = d.transaction(STORE, mode);
      const req = fn(t.objectStore(STORE));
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
