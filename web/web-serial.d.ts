// Web Serial (https://wicg.github.io/serial/), which TypeScript's DOM library does not
// declare yet: only what serial.js and tab-live.js use. Chromium-based browsers have it
// in a secure context; Firefox and Safari do not (`navigator.serial` is then undefined).
// Not named serial.d.ts: tsc would take that for the declaration of serial.js.

interface SerialPortFilter {
  usbVendorId?: number;
  usbProductId?: number;
}

interface SerialPortRequestOptions {
  filters?: SerialPortFilter[];
}

interface SerialPortInfo {
  usbVendorId?: number;
  usbProductId?: number;
}

interface SerialOptions {
  baudRate: number;
}

interface SerialPort extends EventTarget {
  /** Null until opened, and while a fatal error has ended the stream. */
  readonly readable: ReadableStream<Uint8Array> | null;
  readonly writable: WritableStream<Uint8Array> | null;
  getInfo(): SerialPortInfo;
  open(options: SerialOptions): Promise<void>;
  close(): Promise<void>;
}

interface Serial extends EventTarget {
  requestPort(options?: SerialPortRequestOptions): Promise<SerialPort>;
}

interface Navigator {
  readonly serial?: Serial;
}
