// @ts-check
// The main thread's side of the worker (see worker.js for the message protocol).
// One call runs at a time; the rest wait in a queue here, so a call still waiting can be
// dropped without the worker ever seeing it. Cancelling the running call terminates the
// worker and starts a fresh one, which gets every kept file again.

/** @typedef {import('./types.js').NoteError} NoteError */

/** @typedef {import('./types.js').Progress} Progress */
/** @typedef {import('./types.js').Replies} Replies */

export class Engine {
  constructor(url) {
    this.url = url;
    this.files = new Map(); // slot → the File it came from, or an ArrayBuffer (this thread's own copy)
    this.queue = []; // jobs not yet posted
    this.running = null; // the job the worker is computing
    this.nextId = 1;
    this.onFatal = null; // (error) when the module cannot be loaded
    this.onCrash = null; // (error) when the worker dies
    this.onActivity = null; // () after a job starts or ends
    this.start();
  }

  start() {
    this.ready = false;
    // A restarted worker may not have finished keeping a file: its answer is unknown (null).
    for (const resolve of this.keeping?.values() ?? []) resolve(null);
    this.keeping = new Map(); // slot → resolve(kept) of the last file the worker stores
    const w = new Worker(this.url, { type: 'module' });
    this.worker = w;
    w.onmessage = (ev) => this.message(w, ev.data);
    w.onerror = (ev) => {
      ev.preventDefault();
      if (w !== this.worker) return;
      const err = { message: ev.message || 'worker error', code: 'worker.crash' };
      if (!this.ready) this.onFatal?.(err);
      else this.crash(err);
    };
    // The new worker gets every kept file before any call (it reads a File before the
    // messages after it).
    for (const [slot, data] of this.files) this.postFile(slot, data);
  }

  /**
   * Posts a kept file to the worker: a File itself, which the worker reads (reading a
   * 123 MB log here blocked this thread for 150–360 ms), or a copy of a buffer.
   */
  postFile(slot, data, keep = null) {
    if (data instanceof Blob) {
      this.worker.postMessage({ op: 'file', slot, file: data, keep });
      return;
    }
    const copy = data.slice(0);
    this.worker.postMessage({ op: 'file', slot, bytes: copy, keep }, [copy]);
  }

  /**
   * Keeps `data` under `slot` and hands it to the worker: a File (the worker reads it; this
   * thread never holds its bytes), or an ArrayBuffer (the worker gets a copy). With `keep`
   * ({name, truth}) the worker also stores the file for the next visit (IndexedDB), so the
   * copy into storage of a large file never blocks this thread. Resolves to whether it was
   * stored (false: too big), or null when that is unknown or not asked.
   */
  setFile(slot, data, keep = null) {
    this.files.set(slot, data);
    this.postFile(slot, data, keep);
    if (!keep) return Promise.resolve(null);
    this.keeping.get(slot)?.(null);
    return new Promise((resolve) => this.keeping.set(slot, resolve));
  }

  hasFile(slot) {
    return this.files.has(slot);
  }

  message(w, msg) {
    if (w !== this.worker) return; // a terminated worker's late message
    if (msg.type === 'ready') {
      this.ready = true;
      this.pump();
      return;
    }
    if (msg.type === 'fatal') {
      this.onFatal?.(msg.error);
      return;
    }
    if (msg.type === 'kept') {
      const resolve = this.keeping.get(msg.slot);
      this.keeping.delete(msg.slot);
      resolve?.(msg.kept);
      return;
    }
    const job = this.running;
    if (!job || job.id !== msg.id) return;
    if (msg.type === 'progress') {
      job.onProgress?.(msg);
      return;
    }
    this.running = null;
    if (msg.type === 'result') job.resolve(msg.result);
    else job.reject(toError(msg.error));
    this.pump();
  }

  crash(err) {
    const job = this.running;
    this.running = null;
    this.worker.terminate();
    this.start();
    this.onCrash?.(err);
    job?.reject(toError(err));
  }

  pump() {
    this.onActivity?.();
    if (!this.ready || this.running || !this.queue.length) return;
    const job = this.queue.shift();
    this.running = job;
    job.startedAt = performance.now();
    this.worker.postMessage(job.msg);
    this.onActivity?.();
  }

  /**
   * Runs `op` in the worker. `tag` names who asked (e.g. 'acc'): cancel(tag) drops it.
   * Resolves with the result; rejects with an Error carrying `zh` and `code`.
   * @template {keyof Replies} Op
   * @param {Op} op
   * @param {object} fields
   * @param {{tag?: string, onProgress?: (p: Progress) => void}} [options]
   * @returns {Promise<Replies[Op]>}
   */
  call(op, fields, { tag, onProgress } = {}) {
    const id = this.nextId++;
    return new Promise((resolve, reject) => {
      this.queue.push({ id, tag, msg: { id, op, ...fields }, resolve, reject, onProgress });
      this.pump();
    });
  }

  /** Is a job with this tag waiting or running? */
  busy(tag) {
    return (this.running && this.running.tag === tag) || this.queue.some((j) => j.tag === tag);
  }

  /**
   * Drops every job with this tag. A waiting job is simply removed; the running one is
   * stopped by restarting the worker unless `gentle` and it started less than 300 ms ago
   * (then it finishes and its answer is ignored).
   */
  cancel(tag, { gentle = false } = {}) {
    const dropped = this.queue.filter((j) => j.tag === tag);
    this.queue = this.queue.filter((j) => j.tag !== tag);
    for (const j of dropped) j.reject(cancelled());
    const job = this.running;
    if (job && job.tag === tag) {
      if (gentle && performance.now() - job.startedAt < 300) {
        const reject = job.reject;
        job.resolve = () => {};
        job.reject = () => {};
        job.onProgress = null;
        job.tag = undefined;
        reject(cancelled());
      } else {
        this.running = null;
        this.worker.terminate();
        this.start();
        job.reject(cancelled());
      }
    }
  }
}

function cancelled() {
  /** @type {NoteError} */
  const e = new Error('Cancelled');
  e.zh = '已取消';
  e.code = 'cancelled';
  return e;
}

function toError(e) {
  /** @type {NoteError} */
  const err = new Error(e?.message ?? String(e));
  err.zh = e?.zh;
  err.code = e?.code ?? 'worker.exception';
  err.about = e?.about;
  return err;
}
