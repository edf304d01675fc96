// @ts-check
// The page's one store: every piece of state the page's modules share, in one object that
// actions change and views read. It imports nothing, so neither the DOM nor any other module
// of the page reaches it. Modules keep only private caches beside it: figures.js what each
// canvas shows (to draw it again), engine.js the worker's queue inside the Engine, form.js
// the core's default request (it never changes).

/** @typedef {typeof import('./pkg/imucal_live_wasm.js')} LiveModule */
/** @typedef {import('./pkg/imucal_live_wasm.js').LiveCapture} LiveCapture */
/** @typedef {import('./pkg/imucal_live_wasm.js').LiveCourse} LiveCourse */
/** @typedef {import('./pkg/imucal_live_wasm.js').LiveStatus} LiveStatus */
/** @typedef {import('./pkg/imucal_live_wasm.js').PlanRow} PlanRow */
/** @typedef {import('./pkg/imucal_live_wasm.js').Note} Note */
/** @typedef {import('./types.js').NoteError} NoteError */

/** @typedef {import('./types.js').LoadedFile} LoadedFile */
/** @typedef {import('./types.js').FitResult} FitResult */
/** @typedef {import('./types.js').GResult} GResult */
/** @typedef {import('./types.js').Deliver} Deliver */
/** @typedef {import('./types.js').LiveMeta} LiveMeta */

export const state = {
  tab: 'acc',
  large: false,
  /** @type {{acc: LoadedFile | null, att: LoadedFile | null, mag: LoadedFile | null}} */
  files: { acc: null, att: null, mag: null },
  /**
   * The last good result of each (g holds the attitude).
   * @type {{acc: FitResult | null, g: GResult | null, mag: FitResult | null}}
   */
  res: { acc: null, g: null, mag: null },
  stale: { acc: false, g: false, mag: false },
  status: { acc: null, g: null, att: null, mag: null }, // {key, vars} | {progress}
  running: { acc: false, g: false, att: false, mag: false },
  gen: { acc: 0, g: 0, att: 0, mag: 0, 'inspect-acc': 0, 'inspect-att': 0, 'inspect-mag': 0 },
  /** @type {Record<string, {msg: {en: string, zh: string}, kind: string, input?: boolean, noData?: boolean} | undefined>} message box id → its message */
  msgs: {},
  fitBox: {}, // experiment → the message box its last fit error went to
  warnings: { acc: [], mag: [], att: [] },
  // Where each sensor's CAL_* values came from: {source: 'none' | 'sample' | 'typed' |
  // 'params' | 'board' | 'log' (a flight log's own, PX4 having calibrated its topic), file (the sample or .params file), log (the log they were set for),
  // stream (a live capture's IMU stream, when PX4 had calibrated it)}.
  calFrom: { acc: { source: 'none' }, mag: { source: 'none' } },
  /**
   * The worker's queue.
   * @type {import('./engine.js').Engine | null}
   */
  engine: null,
  lastAccRequest: null, // the request of the last accelerometer fit, which tab 2 repeats
  nextSeed: 1, // the simulator's seed for the next sample
  /** Debounces: the settings' write, and each experiment's next fit. */
  timers: {
    save: 0,
    /** @type {Record<string, number>} */
    fit: {},
    /** @type {Set<string>} experiments whose fit waits for its debounce */
    waiting: new Set(),
  },
  /** @type {Promise<void> | null} the capture tab's script and module, loading or loaded */
  liveLoading: null,
  /** @type {{render: () => void} | null} the capture tab once it has loaded */
  liveTab: null,
  /** @type {import('./types.js').GyroTab | null} */
  gyro: null,
  /** @type {import('./types.js').FlightTab | null} */
  flight: null,
  /** The capture tab (tab-live.js and its live-*.js). */
  live: {
    /** @type {LiveModule | null} */
    lab: null,
    /** @type {LiveCourse | null} what a capture aims at: poses, faces, targets */
    course: null,
    /** @type {Deliver | null} */
    deliver: null,
    /** @type {import('./types.js').LiveSensor} */
    sensor: 'acc',
    /** @type {LiveCapture | null} */
    cap: null,
    /** @type {LiveMeta | null} */
    meta: null,
    seq: 0, // next chunk number
    /** @type {Array<Uint8Array | {t: 'r', index: number}>} not yet written: bytes, or a redo */
    ops: [],
    saveFailed: false,
    /** @type {import('./serial.js').SerialLink | null} */
    link: null,
    /** @type {{vendor?: string, usbVendorId?: number, usbProductId?: number} | null} */
    device: null,
    connecting: false,
    connectedAt: 0,
    lastDataAt: 0,
    streamTimer: 0,
    /** @type {LiveStatus | null} */
    status: null,
    dirty: true,
    /** @type {number[][]} the live readings (in g) the 3D view shows */
    trail: [],
    /** @type {number[] | null} */
    lastAcc: null,
    flash: { pose: -1, face: -1, until: 0 },
    /** @type {{key: string, vars?: Record<string, unknown>} | null} the last capture, rejection or hand-over */
    note: null,
    /** @type {LiveMeta[]} */
    offers: [],
    sound: true,
    /** @type {AudioContext | null} */
    audio: null,
    lastSphere: 0,
    /** @type {Array<[number, number]>} [time, bytes_in] for the wall-clock byte rate */
    rates: [],
  },
  /** The board's card in tab 4 (board.js). */
  board: {
    /** @type {{mode: 'write' | 'restore' | 'flight', rows: PlanRow[]} | null} */
    confirm: null,
    /** @type {Array<[string, number]> | null} the last write replaced: what Restore writes back */
    old: null,
    /** @type {'write' | 'restore' | 'flight' | null} the running or last write's mode */
    mode: null,
    /** @type {Note | NoteError | null} what the last click caused */
    error: null,
  },
  /** The exercise panel (exercise.js), with ?exercise= only. */
  exercise: {
    spec: null,
    url: '',
    student: '',
    /** @type {import('./pkg-exercise/imucal_exercise_wasm.js').ExerciseResult | null} the exercise with the student's data */
    run: null,
    /** @type {import('./pkg-exercise/imucal_exercise_wasm.js').Exercise | null} the exercise read without a student */
    preview: null,
    /** @type {Uint8Array | null} */
    course: null,
    /** @type {import('./pkg-exercise/imucal_exercise_wasm.js').Grade | null} */
    grade: null,
    /** @type {Record<string, string>} the answers as typed, by quantity */
    answers: {},
    /** @type {string | null} */
    sent: null,
    /** @type {{msg: {en: string, zh: string}, kind: string, code: string | null} | null} */
    msg: null,
    /** @type {string | null} */
    loaded: null,
    /** @type {{bin: Uint8Array | null, binName: string, params: Uint8Array | null, paramsName: string, check: import('./pkg-exercise/imucal_exercise_wasm.js').RecordingCheck | null, noCapture: boolean} | null} the student's own recording (exercise-recording.js) */
    own: null,
  },
  /** The teacher view (teach.js), with ?teach= only. */
  teach: {
    spec: null,
    /** @type {import('./pkg-exercise/imucal_exercise_wasm.js').Exercise | null} the exercise as read */
    exercise: null,
    /** @type {Uint8Array | null} the course file of an exercise on one */
    course: null,
    /** @type {import('./pkg-exercise/imucal_exercise_wasm.js').ClassReport | null} */
    report: null,
    /** @type {import('./pkg-exercise/imucal_exercise_wasm.js').StudentReport[]} the report's students as they arrive */
    incoming: [],
    moodle: '',
    canvas: '',
    ms: 0,
    /** @type {{done: number, total: number} | null} */
    progress: null,
    /** @type {{msg: {en: string, zh: string}, kind: string, code: string | null} | null} */
    msg: null,
    /** The table's order: a column ('row', 'student', 'score', 'copy' or a quantity) and 1 or -1. */
    sort: { key: 'row', dir: 1 },
    filter: '',
    copiesOnly: false,
    /** The table's page (0-based), of the students the filter keeps in that order. */
    page: 0,
  },
};
