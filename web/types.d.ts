// The shapes the page's own modules pass between them, declared here so the served files
// carry code only: the JS refers to them as import('./types.js').X, and `make check`'s tsc
// reads this file (tsconfig.json). The module's own types are web/pkg/*.d.ts, generated.

import type { About, Comparison, FlightReply, FlightTruth, GyroOutcome, ImuNoise, ImuSeries, ImuTruth, Inspection, Outcome, Truth } from './pkg/imucal_wasm.js';
import type { LiveStatus } from './pkg/imucal_live_wasm.js';

/** A message in both languages, as the page keeps it to show again after a language switch. */
export type Bilingual = { en: string; zh: string };

/**
 * An error carrying the page's message shape (a Note's fields): the worker's, and the
 * module's own (its errors are Notes with `message`).
 */
export type NoteError = Error & { en?: string; zh?: string; code?: string; about?: About; params?: Record<string, unknown> };

// The worker's replies (the protocol at the top of worker.js).

/** The figures' data of a fit: copies of its per-point arrays, and its clouds thinned. */
export interface FitPlot {
  residualsBefore?: Float64Array;
  residualsAfter?: Float64Array;
  residualsPx4?: Float64Array;
  /** Cost per LM iteration. */
  costs: Float64Array;
  pointsBefore: Float64Array;
  pointsAfter: Float64Array;
}

/**
 * A fit (fitAcc, fitMag). `full` false: `result` came without its per-point arrays, and
 * exports come from the copy the worker keeps for job `jobId`.
 */
export type FitReply = { result: Outcome; plot: FitPlot; full: boolean; jobId: number };

/** The analysis experiment (compareG): the module's Comparison, each fit with its plot. */
export type CompareReply = Pick<Comparison, 'g98' | 'g1' | 'scale_ratio' | 'bias_difference' | 'attitude'> & {
  plot98: FitPlot;
  plot1: FitPlot;
  full: boolean;
};

/** A simulated sample: the recording and its known answer. */
export type SimulateReply = { bytes: ArrayBuffer; truth: Truth };

/**
 * The whole IMU (fitImu): `calib fit gyro --json`'s object, the Allan deviation of the
 * initial still period (or why there is none), both sensors thinned for the figure.
 */
export type ImuReply = { result: GyroOutcome; noise: ImuNoise | null; noiseError: NoteError | null; series: ImuSeries };

/** One LM iteration of a running fit. */
export type Progress = { iteration: number; cost: number; lambda: number };

/** Each operation's reply, by `op`. */
export interface Replies {
  inspect: Inspection;
  fitAcc: FitReply;
  fitMag: FitReply;
  compareG: CompareReply;
  simulate: SimulateReply;
  fitImu: ImuReply;
  simulateImu: { bytes: ArrayBuffer; truth: ImuTruth };
  calibrateFlight: FlightReply;
  flightCsv: string;
  simulateFlight: { bytes: ArrayBuffer; truth: FlightTruth };
  /** The text of the export. */
  export: string;
}

// The store's pieces (state.js).

/**
 * A log loaded into a slot: `info` is the module's Inspection once the worker has read it,
 * `bad` when it could not; `stream` names a live capture's IMU stream PX4 had calibrated.
 */
export type LoadedFile = {
  name: string;
  truth: Truth | null;
  stream: string | null;
  info: Inspection | null;
  bad: boolean;
  size: number;
};

/** A fit's reply as the page keeps it, with the log's name. */
export type FitResult = FitReply & { fileName: string };

/** The analysis experiment's reply as kept, with the slot its attitude recording came from. */
export type GResult = CompareReply & { attSource: 'att' | 'acc' };

/** What a live capture records: tab 1's poses, tab 3's faces, or tab 5's turns. */
export type LiveSensor = 'acc' | 'mag' | 'gyro';

/**
 * Hands a finished capture's .bin (a gyroscope capture: its .csv) to the tab of its sensor
 * (main.js: files.js's deliverCapture, or tab 5's receive): its IMU stream, and the
 * calibration the board applied as [[name, value]].
 */
export type Deliver = (
  sensor: LiveSensor,
  name: string,
  buf: ArrayBuffer,
  opts: { stream: LiveStatus['stream']; board: Array<[string, number]> | null },
) => void;

/** A kept live session's record (persist.js, 'live'). */
export type LiveMeta = {
  sid: string;
  sensor: LiveSensor;
  started: number;
  updated: number;
  bytes: number;
  points: number;
  done: boolean;
  delivered: boolean;
  board?: Array<[string, number]> | null;
};

/** Tab 6's state (tab-flight.js): the module it draws with, its file, the last good reply. */
export type FlightTab = {
  render: () => void;
  lab: typeof import('./pkg/imucal_wasm_logs.js');
  file: string | null;
  /** The last good reply, its file, the run (`gen`) and the arguments that gave it. */
  reply: (FlightReply & { fileName: string; gen: number; args: object }) | null;
  /** The fit the student chose instead of the proposed one (an index into `fits`). */
  chosen: number | null;
  stale: boolean;
  running: boolean;
  gen: number;
};

/** Tab 5's state (tab-gyro.js): the module it draws with, its files, the last good reply. */
export type GyroTab = {
  render: () => void;
  lab: typeof import('./pkg/imucal_wasm_logs.js');
  file: string | null;
  gyroFile: string | null;
  /** The last good reply, its file and the run (`gen`) that gave it. */
  reply: (ImuReply & { fileName: string; gen: number }) | null;
  stale: boolean;
  running: boolean;
  gen: number;
};
