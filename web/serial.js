// @ts-check
// The USB serial link to an autopilot (Web Serial): choose and open the port, read it in a
// loop, write to it, send the ground station's HEARTBEAT once a second, close it. It knows
// nothing about MAVLink: the bytes go to `onData` and come from the caller.
//
// A pulled cable is not an exception here: the read loop ends and `onClose({lost: true,
// error})` says so. Recoverable line errors (framing, parity, buffer overrun, break) only
// replace the port's readable stream; the loop carries on with the new one.

/** USB vendor ids of the usual autopilots, for the port chooser's filter. */
export const AUTOPILOT_VENDORS = [
  { id: 0x26ac, name: 'PX4 / 3DR' },
  { id: 0x3185, name: 'Auterion' },
  { id: 0x3162, name: 'Holybro' },
  { id: 0x2dae, name: 'CubePilot' },
  { id: 0x3163, name: 'CUAV' },
  { id: 0x1209, name: 'ArduPilot (pid.codes)' },
  { id: 0x0483, name: 'STMicroelectronics (ArduPilot ChibiOS)' },
];

/** USB CDC ignores the baud rate, but open() requires one. */
export const BAUD_RATE = 115200;

const RECOVERABLE = new Set(['BreakError', 'FramingError', 'ParityError', 'BufferOverrunError']);

/** `promise`, or undefined after `ms` (a lost device may never answer a write or close). */
function within(promise, ms) {
  return Promise.race([promise, new Promise((resolve) => setTimeout(resolve, ms))]);
}

/** 'ok', 'insecure' (Web Serial needs https or localhost) or 'missing' (Firefox, Safari). */
export function support() {
  if (typeof navigator !== 'undefined' && navigator.serial && typeof navigator.serial.requestPort === 'function') return 'ok';
  return typeof window !== 'undefined' && window.isSecureContext === false ? 'insecure' : 'missing';
}

/**
 * Asks the student to choose a port: autopilots only, or (`any`) every serial device.
 * Resolves to the port, or null when the chooser was closed without a choice.
 */
export async function choosePort({ any = false } = {}) {
  const options = any ? {} : { filters: AUTOPILOT_VENDORS.map((v) => ({ usbVendorId: v.id })) };
  try {
    return await navigator.serial.requestPort(options);
  } catch (e) {
    if (e && e.name === 'NotFoundError') return null;
    throw e;
  }
}

/**
 * The vendor's name for a port, if it is one of AUTOPILOT_VENDORS.
 * @param {SerialPort} port
 */
export function vendorOf(port) {
  const info = typeof port.getInfo === 'function' ? port.getInfo() : {};
  const v = AUTOPILOT_VENDORS.find((x) => x.id === info.usbVendorId);
  return { vendor: v ? v.name : null, usbVendorId: info.usbVendorId, usbProductId: info.usbProductId };
}

export class SerialLink {
  /**
   * `onData(Uint8Array)` for every chunk read; `onClose({lost, error})` once, when the link
   * ends (lost: the device went away or failed; otherwise close() was called).
   * @param {SerialPort} port
   * @param {{onData: (chunk: Uint8Array) => void, onClose?: (end: {lost: boolean, error: unknown}) => void}} handlers
   */
  constructor(port, { onData, onClose }) {
    this.port = port;
    this.onData = onData;
    this.onClose = onClose;
    this.reader = null;
    this.writer = null;
    this.closing = false;
    this.closed = false;
    this.heartbeatTimer = 0;
    /** @type {Promise<boolean | void>} */
    this.writes = Promise.resolve(); // the last write queued: true when it was written
    this.bytesIn = 0;
  }

  /** Opens the port and starts reading. Rejects if the port cannot be opened. */
  async open() {
    await this.port.open({ baudRate: BAUD_RATE });
    this.writer = this.port.writable ? this.port.writable.getWriter() : null;
    this.loop = this.readLoop();
  }

  async readLoop() {
    let lost = false;
    let error = null;
    while (!this.closing) {
      const readable = this.port.readable;
      if (!readable) {
        lost = true;
        break;
      }
      this.reader = readable.getReader();
      try {
        for (;;) {
          const { value, done } = await this.reader.read();
          if (done) break;
          if (value && value.byteLength) {
            this.bytesIn += value.byteLength;
            this.onData(value);
          }
        }
        if (!this.closing) lost = true; // the stream ended without close(): the device is gone
        break;
      } catch (e) {
        if (this.closing) break;
        if (e && RECOVERABLE.has(e.name)) continue; // a line error: carry on with the next readable
        lost = true;
        error = e;
        break;
      } finally {
        try {
          this.reader.releaseLock();
        } catch {
          /* already released */
        }
        this.reader = null;
      }
    }
    await this.finish({ lost, error });
  }

  /** Writes `bytes` after every earlier write; never rejects (a failed write ends nothing). */
  send(bytes) {
    if (!this.writer || this.closed) return Promise.resolve(false);
    this.writes = this.writes.then(
      () => this.writer.write(bytes).then(() => true, () => false),
      () => false,
    );
    return this.writes;
  }

  /** Sends `make()` now and every `ms` until the link closes. */
  startHeartbeat(make, ms = 1000) {
    clearInterval(this.heartbeatTimer);
    const beat = () => {
      if (!this.closed) this.send(make());
    };
    beat();
    this.heartbeatTimer = setInterval(beat, ms);
  }

  /** The browser said the device went away: end the link and report it as lost. */
  deviceGone() {
    this.gone = true;
    return this.close();
  }

  /** Closes the link; resolves when the port is released. */
  async close() {
    if (this.closed) return;
    this.closing = true;
    clearInterval(this.heartbeatTimer);
    try {
      await this.reader?.cancel();
    } catch {
      /* the device may already be gone */
    }
    await this.loop;
  }

  async finish({ lost, error }) {
    if (this.closed) return;
    this.closed = true;
    this.closing = true;
    clearInterval(this.heartbeatTimer);
    try {
      await within(this.writes, 500);
      await within(this.writer?.close(), 500);
    } catch {
      /* nothing to flush to a lost device */
    }
    try {
      this.writer?.releaseLock();
    } catch {
      /* already released */
    }
    try {
      await within(this.port.close(), 1000);
    } catch {
      /* a lost port may refuse to close; it is released either way */
    }
    this.onClose?.({ lost: lost || !!this.gone, error });
  }
}
