// imucal-live-wasm's types, generated from the Rust types by ts-rs: do not edit.
// UPDATE_TYPES=1 cargo test -p imucal-live-wasm types writes it again.

/**
 * Which input a message is about, so a surface shows it next to that input rather than
 * guessing from the code.
 */
export type About = "file" | "calibration" | "options" | "fit" | "link" | "exercise";

/**
 * One parameter as the board sent it, decoded.
 */
export type BoardParam = { 
/**
 * The name.
 */
name: string, 
/**
 * The value ([`decode_value`] with the download's encoding).
 */
value: number, 
/**
 * MAV_PARAM_TYPE code as received (outside 1–10 the value is read as a REAL32).
 */
param_type: number, 
/**
 * Index in the board's list ([`PARAM_INDEX_NONE`] for one outside it).
 */
index: number, 
/**
 * The float as received.
 */
raw: number, };

/**
 * The board's parameters, for the page's panel.
 */
export type BoardStatus = { 
/**
 * Where the download is.
 */
state: DownloadState, progress: Progress, 
/**
 * "137 of 1,024 parameters", or what to do when the board never answered.
 */
note: Note, encoding: ParamEncoding, 
/**
 * The [`calibration_names`] the board holds now, in that order, with their types.
 */
values: Array<BoardParam>, 
/**
 * The calibration the capture was taken with, frozen when the list was complete (or
 * the download gave up); `None` before.
 */
applied: Array<BoardParam> | null, 
/**
 * The write in progress or the last one.
 */
write: WriteReport | null, };

/**
 * How far a sample is already calibrated.
 */
export type Calibration = "calibrated" | "mag_uncalibrated" | "raw_counts";

/**
 * What one accelerometer sample caused.
 */
export type CaptureEvent = { "kind": "point_captured", index: number, value: [number, number, number], sample: number, } | { "kind": "rejected", reason: RejectReason, value: [number, number, number], sample: number, } | { "kind": "done" };

/**
 * Where the accelerometer machine is, for a progress display.
 */
export type CaptureState = { "state": "moving" } | { "state": "awaiting_move" } | { "state": "settling", progress: number, } | { "state": "averaging", n: number, } | { "state": "done" };

/**
 * One of the six faces and the direction of the accelerometer reading on it.
 */
export type CourseFace = { face: Face, direction: [number, number, number], };

/**
 * How much of the sphere a capture reaches.
 */
export type Coverage = { 
/**
 * Each axis direction in [`Face::ALL`]'s order: reached by a point within
 * [`COVERAGE_DEG`] (accelerometer), or holding a sample (magnetometer).
 */
reached: [boolean, boolean, boolean, boolean, boolean, boolean], 
/**
 * Accelerometer: the points at least [`TILTED_DEG`] from every axis direction.
 */
tilted: number, 
/**
 * Magnetometer: each face holding all its samples.
 */
full: [boolean, boolean, boolean, boolean, boolean, boolean], };

/**
 * What the decoder saw. Invariant: `bytes_in = frame_bytes + dropped_bytes + pending`
 * (see [`FrameDecoder::pending`]).
 */
export type DecoderStats = { 
/**
 * Bytes pushed.
 */
bytes_in: number, 
/**
 * Bytes inside good frames.
 */
frame_bytes: number, 
/**
 * Bytes discarded: garbage between frames and the start bytes of rejected candidates.
 */
dropped_bytes: number, 
/**
 * Good frames.
 */
good_frames: number, 
/**
 * Good frames per message name.
 */
frames: { [key in string]: number }, 
/**
 * Good MAVLink 1 frames.
 */
v1_frames: number, 
/**
 * Good MAVLink 2 frames.
 */
v2_frames: number, 
/**
 * Good frames that carried a signature.
 */
signed_frames: number, 
/**
 * Candidates whose checksum did not match.
 */
crc_errors: number, 
/**
 * Candidates with a message id the core does not know (no CRC_EXTRA to check them).
 */
unknown_ids: number, 
/**
 * MAVLink 2 candidates with incompatibility flags other than "signed".
 */
unknown_incompat: number, 
/**
 * Candidates cut off by the end of the input ([`FrameDecoder::finish`]).
 */
incomplete: number, };

/**
 * Where the download is.
 */
export type DownloadState = { "state": "idle" } | { "state": "listing" } | { "state": "receiving" } | { "state": "complete" } | { "state": "incomplete", 
/**
 * The missing indices, ascending.
 */
missing: Array<number>, } | { "state": "no_answer" };

/**
 * A face of the board: the body axis pointing along gravity's reaction, sign included.
 */
export type Face = "+x" | "-x" | "+y" | "-y" | "+z" | "-z";

/**
 * One feature point: the record (sample index) where it was captured and its value.
 */
export type FeaturePoint = { 
/**
 * Record of the log (0-based) at which the point was captured: the last sample of its
 * averaging window.
 */
index: number, 
/**
 * The mean accelerometer vector over the window (m/s², or whatever unit the stream has).
 */
value: [number, number, number], };

/**
 * How the live gyroscope capture tells holds and turns apart.
 */
export type GyroCaptureOptions = { 
/**
 * The variance window and the initial still period (imu_tk's: 101 records, 30 s).
 */
still: StillRule, 
/**
 * The still threshold as a multiple of the initial period's variance norm.
 */
multiple: number, 
/**
 * The shortest hold that ends a turn (s).
 */
hold_s: number, 
/**
 * The least change of the gravity direction a turn must make (°).
 */
min_turn_deg: number, 
/**
 * Turns to record.
 */
turns: number, };

/**
 * What one sample caused.
 */
export type GyroEvent = { "kind": "initial_done", seconds: number, rate_hz: number, } | { "kind": "initial_restarted", seconds: number, } | { "kind": "turn_recorded", turn: number, wanted: number, degrees: number, } | { "kind": "turn_too_fast", degrees: number, max: number, } | { "kind": "turn_too_small", degrees: number, min: number, } | { "kind": "hold_too_short", seconds: number, wanted_s: number, } | { "kind": "done" };

/**
 * The capture's counts, for the panel.
 */
export type GyroProgress = { state: GyroState, 
/**
 * Turns recorded and turns wanted.
 */
turns: number, wanted: number, 
/**
 * Turns rejected (too fast or too small); they stay in the recording.
 */
rejected: number, 
/**
 * Records kept and their length (s).
 */
records: number, seconds: number, 
/**
 * The shortest hold (s) and the initial period (s) asked for.
 */
hold_s: number, initial_s: number, };

/**
 * Where the capture is, for the panel.
 */
export type GyroState = { "state": "initial", progress: number, } | { "state": "holding", progress: number, } | { "state": "held" } | { "state": "moving" } | { "state": "done" };

/**
 * Where one parameter of the write is.
 */
export type ItemState = { "state": "pending" } | { "state": "sending", tries: number, } | { "state": "written", stored: number, } | { "state": "failed", tries: number, echo: number | null, } | { "state": "unconfirmed", tries: number, };

/**
 * What a live capture aims at, before any byte arrives: the guide's pictures and targets.
 */
export type LiveCourse = { 
/**
 * Accelerometer: the course's poses ([`COURSE_POSES`]), as reading directions.
 */
poses: Array<[number, number, number]>, 
/**
 * The six faces in [`Face::ALL`]'s order (the order of `faces` and `coverage`).
 */
faces: Array<CourseFace>, 
/**
 * Accelerometer: the points the capture takes.
 */
points: number, 
/**
 * Magnetometer: the samples wanted on each face.
 */
per_face: number, 
/**
 * Gyroscope: the initial period, the holds and the turns asked for.
 */
gyro: GyroCaptureOptions, };

/**
 * Something the student should see. In JSON `source` names the variant; the capture
 * machines' events keep their own `kind` beside it (`{"source": "acc", "kind": "done"}`).
 */
export type LiveEvent = { "source": "autopilot", sysid: number, compid: number, autopilot: number, } | { "source": "stream", name: string, calibration: Calibration, } | { "source": "acc" } & CaptureEvent | { "source": "mag" } & MagEvent | { "source": "gyro" } & GyroEvent;

/**
 * Where the session is, for the page's panel.
 */
export type LiveStatus = { sensor: Sensor, 
/**
 * The IMU message in use and what the autopilot applied to it.
 */
stream: [string, Calibration] | null, autopilot: [number, number] | null, 
/**
 * IMU samples fed to the machine.
 */
samples: number, 
/**
 * Message rate of the stream, from the messages' own clocks (Hz).
 */
rate_hz: number | null, 
/**
 * Frames, CRC errors and bytes skipped.
 */
link: DecoderStats, 
/**
 * The link's health from those counts ([`link_healthy`]).
 */
link_healthy: boolean, 
/**
 * Accelerometer: where the machine is.
 */
state: CaptureState | null, 
/**
 * Accelerometer: the points so far; gyroscope: the mean accelerometer of each hold.
 */
points: Array<FeaturePoint>, 
/**
 * Accelerometer: the points in units of standard gravity, for the 3D view.
 */
points_g: Array<[number, number, number]>, 
/**
 * Accelerometer: which point stands for which course pose ([`match_poses`]).
 */
poses: PoseMatch, 
/**
 * Points (accelerometer), accepted samples (magnetometer) or turns recorded (gyroscope)
 * so far.
 */
captured: number, 
/**
 * The axis directions reached ([`acc_coverage`], [`mag_coverage`]).
 */
coverage: Coverage, 
/**
 * Magnetometer: accepted samples per face (+x, −x, +y, −y, +z, −z).
 */
faces: [number, number, number, number, number, number] | null, 
/**
 * Magnetometer: the accepted samples (gauss).
 */
mag_samples: Array<[number, number, number]>, 
/**
 * The latest accelerometer reading (m/s²).
 */
latest_acc: [number, number, number] | null, 
/**
 * The same in units of standard gravity, for the 3D view's trail.
 */
latest_acc_g: [number, number, number] | null, done: boolean, 
/**
 * The board's parameters (`None` before its first HEARTBEAT).
 */
board: BoardStatus | null, 
/**
 * Gyroscope: where the capture is and its counts.
 */
gyro: GyroProgress | null, };

/**
 * What one magnetometer sample caused.
 */
export type MagEvent = { "kind": "accepted", face: Face, sample: number, value: [number, number, number], face_count: number, total: number, } | { "kind": "done" };

/**
 * A message in both languages with its stable code and the values it quotes, as plain
 * data for reports, JSON and the page (which cannot call [`Bilingual`] methods on a value
 * they receive).
 */
export type Note = { 
/**
 * Stable code, e.g. `"mwlog.truncated_record"`.
 */
code: string, 
/**
 * The input the message is about.
 */
about: About, 
/**
 * English.
 */
en: string, 
/**
 * Simplified Chinese.
 */
zh: string, 
/**
 * The values the sentence quotes, by name (`{"points": 5, "params": 6}`).
 */
params: { [key in string]: Value }, };

/**
 * How integers travel in `param_value` (module docs).
 */
export type ParamEncoding = "bytewise" | "c_cast";

/**
 * One row of a write, shown before it is confirmed.
 */
export type PlanRow = { name: string, 
/**
 * What the board holds now.
 */
old: number, 
/**
 * What it will hold: the value as the float32 (or integer) it stores.
 */
new: number, 
/**
 * MAV_PARAM_TYPE code.
 */
param_type: number, };

/**
 * Which captured point stands for which course pose.
 */
export type PoseMatch = { 
/**
 * For each course pose, the index of the point standing for it.
 */
by_pose: Array<number | null>, 
/**
 * The points standing for no pose, in capture order.
 */
others: Array<number>, };

/**
 * How far the download is: "137 of 1,024 parameters".
 */
export type Progress = { 
/**
 * Distinct indices received.
 */
received: number, 
/**
 * The board's count (`None` before the first PARAM_VALUE).
 */
count: number | null, 
/**
 * Replies for an index already received.
 */
duplicates: number, 
/**
 * PARAM_REQUEST_READs sent.
 */
rereads: number, };

/**
 * Why an attempt at a point was not kept.
 */
export type RejectReason = { "kind": "too_close", nearest: number, distance: number, limit: number, } | { "kind": "not_steady", norm_std: number, limit: number, };

/**
 * Which sensor the session captures.
 */
export type Sensor = "acc" | "mag" | "gyro";

/**
 * How still intervals are told apart from motion.
 */
export type StillRule = { 
/**
 * Records in the variance window (made odd and at least 11, as imu_tk does).
 */
window: number, 
/**
 * The first still period whose variance sets the scale (s).
 */
initial_s: number, };

/**
 * A value a message quotes: a number or a piece of text.
 */
export type Value = number | string;

/**
 * What happened to every parameter, for the page and `calib`.
 */
export type WriteReport = { 
/**
 * Confirmed by the board's echo, in the order written.
 */
written: Array<string>, 
/**
 * Everything else: failed, unconfirmed, not sent.
 */
not_written: Array<string>, 
/**
 * Each item's state, in the order given.
 */
items: Array<[string, ItemState]>, 
/**
 * True when nothing more will be sent.
 */
finished: boolean, 
/**
 * True when every item was written.
 */
complete: boolean, 
/**
 * "3 of 9 parameters written", or why the write ended early.
 */
note: Note, };
