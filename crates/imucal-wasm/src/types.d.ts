// imucal-wasm's types, generated from the Rust types by ts-rs: do not edit.
// UPDATE_TYPES=1 cargo test -p imucal-wasm types writes it again.

/**
 * Which input a message is about, so a surface shows it next to that input rather than
 * guessing from the code.
 */
export type About = "file" | "calibration" | "options" | "fit" | "link" | "exercise";

/**
 * The accelerometer calibration of one instance (`CAL_ACC0_*`).
 */
export type AccCal = { 
/**
 * `CAL_ACC0_XOFF, YOFF, ZOFF` (m/s²).
 */
off: [number, number, number], 
/**
 * `CAL_ACC0_XSCALE, YSCALE, ZSCALE`.
 */
scale: [number, number, number], };

/**
 * The overlapping Allan deviation of one axis at log-spaced cluster times.
 */
export type AllanCurve = { 
/**
 * Cluster times `τ = m τ₀` (s), increasing.
 */
tau_s: Array<number>, 
/**
 * `σ(τ)`, in the unit of the samples.
 */
deviation: Array<number>, 
/**
 * The estimate's relative uncertainty, `1 / √(2 (n/m − 1))`.
 */
uncertainty: Array<number>, };

/**
 * A fitted model and how to apply it to an attitude recording.
 */
export type AttitudeArgs = { 
/**
 * The fitted model, `report.model`.
 */
model: ModelKind, 
/**
 * Its parameters, `report.params`.
 */
params: Array<number>, course_sign: boolean, max_points: number | null, };

/**
 * The g = 9.8 and g = 1 fits applied to one attitude recording.
 */
export type AttitudeComparison = { 
/**
 * Under the g = 9.8 fit.
 */
g98: AttitudeSeries, 
/**
 * Under the g = 1 fit (the same `index`).
 */
g1: AttitudeSeries, 
/**
 * max |θ(9.8) − θ(1)| over every record, degrees: ≈ 0, the angles use only directions.
 */
max_pitch_difference_deg: number, 
/**
 * max |φ(9.8) − φ(1)| over every record, degrees.
 */
max_roll_difference_deg: number, };

/**
 * How an attitude recording is shown.
 */
export type AttitudeOptions = { 
/**
 * Apply the bias as the course's attitude script does, `M (x − b)`.
 */
course_sign: boolean, 
/**
 * Records shown at most (default 4000).
 */
max_points: number | null, };

/**
 * Pitch and roll (radians) of the records of a recording under a fitted model.
 */
export type AttitudeSeries = { 
/**
 * Record number in the input of each value (0-based): the x axis of a figure.
 */
index: Float64Array, 
/**
 * Records in the input (the last `index` is below it).
 */
records: number, 
/**
 * θ per value of `index`, radians.
 */
pitch: Float64Array, 
/**
 * φ per value of `index`, radians.
 */
roll: Float64Array, 
/**
 * Records (of all, not only those shown) whose vector was zero or whose arcsine
 * argument had to be clamped.
 */
flagged: number, };

/**
 * One axis of a recording: its curve and the figures fitted to it.
 */
export type AxisNoise = { 
/**
 * `"x"`, `"y"` or `"z"`.
 */
axis: string, curve: AllanCurve, figures: NoiseFigures, };

/**
 * One of PX4's calibration parameters as a form shows it: its name, which of the
 * calibration's triples it belongs to, its axis, and the value that changes nothing.
 */
export type CalField = { 
/**
 * `CAL_ACC0_XOFF`, …
 */
name: string, 
/**
 * `"off"`, `"scale"` or `"odiag"`: the field of [`AccCal`] or [`MagCal`].
 */
part: string, 
/**
 * 0, 1, 2 for X, Y, Z.
 */
axis: number, 
/**
 * PX4's default (0 for OFF and ODIAG, 1 for SCALE).
 */
identity: number, 
/**
 * Whether only a positive value makes sense (a scale).
 */
positive: boolean, };

/**
 * The calibration PX4 applied before a log was recorded, by sensor: what an experiment
 * undoes. `None` for a sensor: PX4 applied none (its defaults).
 */
export type Calibration = { 
/**
 * `CAL_ACC0_*`.
 */
acc: AccCal | null, 
/**
 * `CAL_MAG0_*`.
 */
mag: MagCal | null, };

/**
 * The analysis experiment's two fits side by side.
 */
export type Comparison = { g98: Outcome, g1: Outcome, 
/**
 * K(g = 9.8) / K(g = 1), per axis: 9.8 in theory.
 */
scale_ratio: [number, number, number], 
/**
 * b(g = 9.8) − b(g = 1): zero in theory.
 */
bias_difference: [number, number, number], 
/**
 * Both fits applied to an attitude recording, when one was given ([`compare_attitude`]).
 */
attitude: AttitudeComparison | null, };

/**
 * How the points cover the sphere of directions.
 */
export type Coverage = { 
/**
 * Eigenvalues (ascending) of `mean(d dᵀ)` for the unit directions `d` of `x + b`;
 * they sum to 1 and are each 1/3 for an even cover.
 */
scatter_eigenvalues: [number, number, number], 
/**
 * Length of the mean direction: 0 for an even cover, near 1 when all point one way.
 */
mean_direction: number, 
/**
 * `√(λmin/λmax)` of the covariance of the points themselves: 0 when they lie in a plane.
 */
flatness: number, 
/**
 * Points per face `+x, −x, +y, −y, +z, −z` (the face of a direction is its largest
 * component).
 */
faces: [number, number, number, number, number, number], 
/**
 * Faces with no point, named `"+x"`, `"-z"`, ….
 */
missing_faces: Array<string>, };

/**
 * Every `step`-th record's first three rows, at most `max` records, for plotting.
 */
export type Decimated = { 
/**
 * The record number of each value.
 */
index: Float64Array, 
/**
 * Fields 1–3 (as many as the log has), one array each.
 */
rows: Float64Array[], 
/**
 * The record numbers of the logged feature points, marked on the figure.
 */
marks: Float64Array, };

/**
 * The thresholds of the capture rule (see the module docs); `Default` is the course's.
 */
export type DetectorOptions = { 
/**
 * Sample rate (Hz): 250 for the course logger.
 */
rate_hz: number, 
/**
 * Angular rate below which the board is still (rad/s): 0.1.
 */
gyro_threshold: number, 
/**
 * The board must be still for more than this long before averaging (s): 1.
 */
still_seconds: number, 
/**
 * Samples averaged into one point: 100.
 */
window: number, 
/**
 * The norms in the window must have a standard deviation below this times `g`: 0.005.
 */
norm_std_factor: number, 
/**
 * A new point must be at least this times `g` from every earlier one: 0.1.
 */
min_distance_factor: number, 
/**
 * Capture stops after this many points: 10.
 */
max_points: number, 
/**
 * Gravity in the stream's unit: 9.8 (m/s²), or 1 for a stream in g.
 */
g: number, 
/**
 * Without a gyro: the window over which the tilt rate is estimated (s): 0.2.
 */
tilt_seconds: number, };

/**
 * The field the model gives at a [`Place`].
 */
export type EarthField = { 
/**
 * North, east and down components (gauss).
 */
ned_gauss: [number, number, number], 
/**
 * `|B|` (gauss) and its 1σ from NOAA's error model.
 */
intensity_gauss: number, intensity_sigma_gauss: number, 
/**
 * Declination (east of true north) and inclination (below the horizontal), degrees.
 */
declination_deg: number, inclination_deg: number, };

/**
 * One EKF2 parameter suggested from the recording.
 */
export type Ekf2Param = { 
/**
 * `EKF2_GYR_NOISE`, …
 */
name: string, 
/**
 * The sensor's own value, `None` when the recording does not show that noise (a random
 * walk needs a still recording long enough for the curve to turn up).
 */
value: number | null, 
/**
 * `rad/s`, `m/s²`, `rad/s²` or `m/s³`.
 */
unit: string, 
/**
 * PX4's default, for comparison.
 */
px4_default: number, };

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
 * The fields an experiment used, and why.
 */
export type FieldChoice = { 
/**
 * First field (0-based) of the fitted 3-vector.
 */
fields: number, 
/**
 * Its role, as classified (whatever was asked for).
 */
role: Role, 
/**
 * First field of the logged feature points, if any.
 */
points_fields: number | null, 
/**
 * First field of the gyroscope used by the stillness detector, if any.
 */
gyro_fields: number | null, 
/**
 * The fitted vector looks like raw counts: the fit works in counts.
 */
raw_counts: boolean, 
/**
 * Whether the request chose the fields (`--fields`, `--points-fields`).
 */
chosen: boolean, 
/**
 * Which fields are used, in both languages.
 */
note: Note, };

/**
 * A field or a group of three fields, with its role and why.
 */
export type FieldRole = { 
/**
 * First field, 0-based (the page and `calib` print it 1-based).
 */
first: number, 
/**
 * 1 or 3 fields.
 */
count: number, role: Role, 
/**
 * Why, with the statistics quoted.
 */
reason: Note, };

/**
 * One fit's parameters for both autopilots.
 */
export type FitParams = { px4: Array<[string, number]>, ardupilot: Array<[string, number]>, };

/**
 * Everything a fit found.
 */
export type FitReport = { 
/**
 * The model fitted.
 */
model: ModelKind, 
/**
 * Target norm.
 */
target: number, 
/**
 * Fitted parameters.
 */
params: Array<number>, 
/**
 * Their names.
 */
param_names: Array<string>, 
/**
 * Parameters before calibration (`init`, default identity): `cost_before` is there.
 */
init_params: Array<number>, 
/**
 * Where LM started (`init`, or the closed-form fit).
 */
start_params: Array<number>, 
/**
 * Whether the closed-form start was used.
 */
closed_form_start: boolean, 
/**
 * The points of the subsample LM converged on first, for a large fit (`start_params`
 * is where it ended; see [`SUBSAMPLE_ABOVE`](super::SUBSAMPLE_ABOVE)).
 */
subsample_start: number | null, 
/**
 * Diagonal scale (`K`, or `S`'s diagonal).
 */
scale: [number, number, number], 
/**
 * Bias `b`, added before the matrix.
 */
bias: [number, number, number], 
/**
 * The matrix applied to `x + b`, row by row.
 */
matrix: [[number, number, number], [number, number, number], [number, number, number]], 
/**
 * The misalignments of `T` (the seed's angles, tri's `mis_yz mis_zy mis_zx`), only when
 * determined: tri's when the poses cover the sphere, the seed's never in practice.
 */
misalignment: [number, number, number] | null, 
/**
 * Standard deviation per parameter (`None` where undetermined or without degrees of freedom).
 */
sigma: Array<number | null>, 
/**
 * σ of `scale`'s three entries (K's diagonal, or `S`'s for `sym`), from `sigma`.
 */
scale_sigma: [number | null, number | null, number | null], 
/**
 * σ of `bias`'s three entries, from `sigma`.
 */
bias_sigma: [number | null, number | null, number | null], 
/**
 * Correlation matrix (`None` where undetermined).
 */
correlation: Array<Array<number | null>>, 
/**
 * Cost at `init_params`.
 */
cost_before: number, 
/**
 * Cost at `start_params`.
 */
cost_start: number, 
/**
 * Cost at `params`.
 */
cost_after: number, 
/**
 * LM iterations.
 */
iterations: number, 
/**
 * Why LM stopped.
 */
termination: Termination, 
/**
 * Cost and λ per iteration.
 */
history: Array<Iteration>, 
/**
 * Number of points.
 */
points: number, 
/**
 * `‖h‖ − g` per point at `init_params`; empty unless the options asked for per-point
 * data ([`FitOptions::per_point`](super::FitOptions::per_point)).
 */
residuals_before: Float64Array, 
/**
 * `‖h‖ − g` per point at `params`; empty like `residuals_before`.
 */
residuals_after: Float64Array, 
/**
 * RMS of `‖h‖ − g` at `init_params`, in the target's units (`√(cost_before / points)`).
 */
rms_before: number, 
/**
 * RMS of `‖h‖ − g` at `params` (`√(cost_after / points)`).
 */
rms_after: number, 
/**
 * The bounds used.
 */
p_min: Array<number>, 
/**
 * The bounds used.
 */
p_max: Array<number>, 
/**
 * What could not be determined.
 */
unidentifiable: Array<Unidentifiable>, 
/**
 * How the points cover the sphere.
 */
coverage: Coverage, 
/**
 * Remarks.
 */
warnings: Array<Note>, 
/**
 * Overall judgement.
 */
verdict: Verdict, };

/**
 * What the page's fields ask: the place and date when the log has no fix, and the two
 * choices `calib fit flight` offers.
 */
export type FlightArgs = { place: Place | null, keep_orientation: boolean, no_interference: boolean, instance: number | null, };

/**
 * What the in-flight calibration found.
 */
export type FlightCalibration = { autopilot: string, 
/**
 * The magnetometer read (topic or message) and its instance.
 */
topic: string, instance: number, attitude_source: string, place: Place, 
/**
 * `gps` or `given`.
 */
place_source: string, field: EarthField, samples_total: number, samples_used: number, 
/**
 * The interference series fitted against (`battery_status.current_a`, …) and its unit.
 */
interference_source: string | null, interference_unit: string | null, orientation: OrientationSearch, fits: Array<VectorFit>, 
/**
 * Index into `fits`.
 */
proposed: number, checks: FlightChecks, verdict: Verdict, notes: Array<Note>, 
/**
 * The board parameters for the proposed fit (empty on a Fail, `withheld` says why).
 */
px4_params: Array<[string, number]>, ardupilot_params: Array<[string, number]>, 
/**
 * Every fit's parameters, in the order of `fits`, for a user who picks another one
 * (empty on a Fail).
 */
params_by_fit: Array<FitParams>, withheld: Note | null, };

/**
 * The checks of the verdict, with their numbers.
 */
export type FlightChecks = { 
/**
 * The measured field's strength over WMM's (the one-scale fit's `1/k`), when that fit
 * determines it.
 */
field_ratio: number | null, 
/**
 * The calibrated field's mean inclination minus WMM's (degrees), before and after.
 */
inclination_error_before_deg: number, inclination_error_after_deg: number, 
/**
 * RMS of the compass heading minus the log's yaw (degrees), before and after.
 */
heading_rms_before_deg: number, heading_rms_after_deg: number, 
/**
 * Fraction of the 80 attitude bins with samples.
 */
coverage: number, 
/**
 * The largest correlation of a field error component (offsets fitted, no
 * interference term) with the current or throttle.
 */
interference_correlation: number | null, 
/**
 * Weighted RMS field error (gauss) with the log's calibration and with the proposed fit.
 */
rms_before_gauss: number, rms_after_gauss: number, };

/**
 * What the flight's figures show, per sample (at most `max` samples, evenly spaced): the
 * field error's norm (milligauss) and the heading error (degrees) with the log's own
 * calibration and with the proposed fit, the interference series, the field's strength
 * (gauss) before and after, and the expected field's direction in the body frame (azimuth
 * and elevation, degrees: the attitude coverage).
 */
export type FlightFigures = { t_s: Array<number>, error_before_mgauss: Array<number>, error_after_mgauss: Array<number>, heading_before_deg: Array<number>, heading_after_deg: Array<number>, 
/**
 * Empty without an interference series.
 */
interference: Array<number>, strength_before_gauss: Array<number>, strength_after_gauss: Array<number>, azimuth_deg: Array<number>, elevation_deg: Array<number>, };

/**
 * `calibrateFlight`'s reply: `calib fit flight --json`'s object and the figures' data.
 */
export type FlightReply = { result: FlightCalibration, figures: FlightFigures, };

/**
 * What the simulated compass is.
 */
export type FlightTruth = { 
/**
 * PX4's rotation id of the real mounting.
 */
mounting: number, 
/**
 * Offsets (gauss), soft iron (rows), interference (gauss per ampere).
 */
b: [number, number, number], m: [[number, number, number], [number, number, number], [number, number, number]], c: [number, number, number], noise_gauss: number, place: Place, };

/**
 * The format a file was read as.
 */
export type Format = "MWLOGV01" | "MWLOG" | "MAT" | "CSV" | "ULOG" | "DATAFLASH";

/**
 * A fitted gyroscope.
 */
export type GyroFit = { model: GyroModel, 
/**
 * The parameters fitted ([`GYRO_PARAMS`], the bias ones only when fitted), their values
 * and σ (`None` where `JᵀJ` is singular).
 */
param_names: Array<string>, params: Array<number>, sigma: Array<number | null>, 
/**
 * The angle between the carried and the seen gravity direction after each turn (°),
 * at LM's start (`T = I`, `K` from the turns' angles, the still bias) and after.
 */
angles_before_deg: Array<number>, angles_after_deg: Array<number>, termination: Termination, iterations: number, };

/**
 * `ω = T K (x + b)` for a gyroscope.
 */
export type GyroModel = { 
/**
 * `T` (`transform[row][col]`), unit diagonal.
 */
transform: [[number, number, number], [number, number, number], [number, number, number]], scale: [number, number, number], 
/**
 * `b` in the rates' unit.
 */
bias: [number, number, number], };

/**
 * The whole IMU's calibration.
 */
export type GyroOutcome = { 
/**
 * The threshold multiple kept, and the still intervals it gave (those used: long enough).
 */
multiple: number, intervals: Array<StillInterval>, 
/**
 * The accelerometer's fit on the intervals' first records.
 */
acc: FitReport, gyro: GyroFit, 
/**
 * PX4 stores the gyroscope's offsets only (`CAL_GYRO0_{X,Y,Z}OFF`, rad/s, subtracted):
 * `−b` in rad/s ([`gyro_checks`](super::gyro_checks)). Its scale and misalignment are
 * for the report.
 */
px4_params: Array<[string, number]>, 
/**
 * ArduPilot's `INS_GYROFFS_{X,Y,Z}` (rad/s, subtracted): the same offsets.
 */
ardupilot_params: Array<[string, number]>, 
/**
 * The rates' unit when not rad/s, saturated turns, turns too fast for the rate.
 */
notes: Array<Note>, };

/**
 * How the whole IMU is calibrated.
 */
export type GyroRequest = { 
/**
 * Target norm of the accelerometer (m/s²).
 */
g: number, 
/**
 * The accelerometer's model: tri by default, imu_tk's, whose misalignments also turn
 * the gravity directions the gyroscope is fitted to.
 */
model: ModelKind, still: StillRule, 
/**
 * Threshold multiples tried (imu_tk: 2 to 10).
 */
multiples: Array<number>, 
/**
 * Records of each interval fitted as the accelerometer's points (imu_tk: 100); shorter
 * intervals are left out.
 */
interval_samples: number, 
/**
 * Also fit a correction of the still bias.
 */
fit_bias: boolean, };

/**
 * Both sensors' noise from one still recording, and what it suggests for EKF2 and Kalibr.
 */
export type ImuNoise = { 
/**
 * The records of each sensor used.
 */
records: number, rate_hz: number, 
/**
 * The accelerometer's axes, in m/s².
 */
acc: Array<AxisNoise>, 
/**
 * The gyroscope's axes, in rad/s.
 */
gyro: Array<AxisNoise>, ekf2: Array<Ekf2Param>, kalibr: KalibrImu, };

/**
 * The built-in whole-IMU session with its known answer.
 */
export type ImuSample = { 
/**
 * `time,ax,ay,az,gx,gy,gz` (s, m/s², rad/s), one record a line after the header.
 * Set as a `Uint8Array` beside the rest.
 */
bytes: Uint8Array, truth: ImuTruth, };

/**
 * Both sensors of a session, every `step`-th record, for the time-series figure.
 */
export type ImuSeries = { 
/**
 * The record number of each value.
 */
index: Float64Array, 
/**
 * Each sensor's x of every record kept, then its y, then its z.
 */
acc: Float64Array, gyro: Float64Array, };

/**
 * What the built-in session was simulated with.
 */
export type ImuTruth = { 
/**
 * The accelerometer's `K` (diagonal) and `b` (m/s²).
 */
acc_scale: [number, number, number], acc_bias: [number, number, number], 
/**
 * The gyroscope's `T`, `K` and `b` (rad/s).
 */
gyro: GyroModel, rate_hz: number, 
/**
 * The first still period (s).
 */
initial_s: number, };

/**
 * What a file holds, for `calib info` and the page's header panel.
 */
export type Inspection = { format: Format, fields: number, 
/**
 * The logger's element type (`single`, …) for `.bin` files.
 */
value_type: string | null, records: number, 
/**
 * The board's wall clock in the `.bin` header (seconds; often 2000-01-01, unset).
 */
wall_clock_s: number | null, first_timestamp_us: number | null, last_timestamp_us: number | null, 
/**
 * The `.mat` variable read.
 */
variable: string | null, 
/**
 * The ULog topic read: which instance, the others, the rate, the log's `CAL_*`.
 */
ulog: TopicRead | null, 
/**
 * Whether the format carries a timestamp per record (the timestamped MWLOG layout).
 */
has_timestamps: boolean, 
/**
 * Feature points in rows 4–6 (or the chosen or recognised fields), when they are zero
 * except at a few records.
 */
logged_points: Array<FeaturePoint>, 
/**
 * What each field is, with the reason ([`crate::io::roles`]).
 */
roles: Array<FieldRole>, 
/**
 * The fields an accelerometer fit would use (`None` with fewer than 3 fields).
 */
fields_used: FieldChoice | null, 
/**
 * The first and the last record, as read.
 */
first_record: Array<number>, last_record: Array<number>, 
/**
 * A guess of what the file is: `acc` (a log with points), `points`, `mag`, `stream`.
 */
kind: string, 
/**
 * Mean norm of the fields used (rows 1–3 unless the roles or the choice say otherwise;
 * m/s² or gauss).
 */
mean_norm: number, warnings: Array<Note>, 
/**
 * The log thinned for its time-series figure ([`Inspection::with_series`]); empty
 * unless asked for.
 */
series: Decimated, };

/**
 * One iteration's state after its step was accepted or rejected.
 */
export type Iteration = { 
/**
 * 0 for the initial point.
 */
iteration: number, 
/**
 * Cost at the current parameters.
 */
cost: number, 
/**
 * Damping for the next step.
 */
lambda: number, 
/**
 * Whether this iteration's step was accepted.
 */
accepted: boolean, };

/**
 * How the Jacobian is computed.
 */
export type JacobianChoice = "analytic" | "finite_difference";

/**
 * Kalibr's `imu.yaml` figures (continuous-time densities); `None` where not shown. The page
 * hands them back for the file ([`KalibrImu::yaml`]).
 */
export type KalibrImu = { 
/**
 * m/s²/√Hz.
 */
accelerometer_noise_density: number | null, 
/**
 * m/s³/√Hz.
 */
accelerometer_random_walk: number | null, 
/**
 * rad/s/√Hz.
 */
gyroscope_noise_density: number | null, 
/**
 * rad/s²/√Hz.
 */
gyroscope_random_walk: number | null, 
/**
 * Hz.
 */
update_rate: number, };

/**
 * What a fit is compared with for a simulated sample: the [`Truth`]'s `K`, `b` and
 * magnitude (a whole `Truth` reads as one, its other fields ignored).
 */
export type KnownAnswer = { scale: [number, number, number], bias: [number, number, number], 
/**
 * `‖v‖`: g (m/s²) or the field strength (gauss).
 */
magnitude: number, };

/**
 * Overall judgement.
 */
export type Level = "pass" | "warn" | "fail";

/**
 * The magnetometer calibration of one instance (`CAL_MAG0_*`).
 */
export type MagCal = { 
/**
 * `CAL_MAG0_XOFF, YOFF, ZOFF` (gauss).
 */
off: [number, number, number], 
/**
 * `CAL_MAG0_XSCALE, YSCALE, ZSCALE`: the diagonal of `S`.
 */
scale: [number, number, number], 
/**
 * `CAL_MAG0_XODIAG = S[0][1]`, `YODIAG = S[0][2]`, `ZODIAG = S[1][2]`.
 */
odiag: [number, number, number], };

/**
 * Which error model to fit.
 */
export type ModelKind = "diag" | "seed" | "sym" | "tri";

/**
 * The noise figures of one axis ([module docs](super)); `None` where the curve shows no
 * such noise.
 */
export type NoiseFigures = { 
/**
 * `N` (unit/√Hz): the −½ line at 1 s.
 */
white: number | null, 
/**
 * `B` (unit): the flat part over 0.664.
 */
bias_instability: number | null, 
/**
 * `K` (unit/s/√Hz): the +½ line at 3 s.
 */
random_walk: number | null, };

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
 * The mounting search: each rotation tried, the best, its margin over the next, the one used.
 */
export type OrientationSearch = { configured: number, configured_name: string, best: number, best_name: string, second: number, second_name: string, 
/**
 * The next rotation's cost over the best's.
 */
ratio: number, 
/**
 * The best right-angle rotation's margin over the next right-angle one.
 */
right_angle_ratio: number, 
/**
 * The best beats the others by ArduPilot's margins.
 */
confident: boolean, 
/**
 * The rotation the fits use.
 */
used: number, used_name: string, 
/**
 * Each rotation tried and the RMS of its fit (gauss), best first.
 */
tried: Array<[number, number]>, };

/**
 * What a calibration found, with the data behind it for the plots: the one result of a fit,
 * serialised the same way by `calib --json` and the wasm module (whose per-point arrays are
 * `Float64Array`s of the same layout). Without per-point data ([`Request::per_point_max`],
 * [`Outcome::without_per_point`]) every per-point array is empty; `report.points` still counts
 * the points.
 *
 * [`Request::per_point_max`]: crate::experiment::Request::per_point_max
 */
export type Outcome = { report: FitReport, 
/**
 * The points fitted, after undoing PX4's calibration (normalised for the magnetometer:
 * already divided by `mean_norm`, never to be normalised again); flat `x0, y0, z0, x1, …`.
 */
points: Float64Array, 
/**
 * `‖x‖` of each point of `points` (m/s², or normalised for the magnetometer).
 */
point_norms: Float64Array, 
/**
 * The same points through the fitted model, flat like `points`.
 */
calibrated: Float64Array, 
/**
 * Record index of each point in the input.
 */
indices: Array<number>, source: PointSource, 
/**
 * The fields fitted (and the points' and the gyroscope's), and why.
 */
fields: FieldChoice, 
/**
 * The experiment's notes (the file's first), beside the fit's own in `report.warnings`.
 */
warnings: Array<Note>, 
/**
 * Magnetometer: the mean norm of the undone samples (gauss) that normalised them.
 */
mean_norm: number | null, 
/**
 * Magnetometer: the bias in gauss (normalised bias × mean norm).
 */
bias_gauss: [number, number, number] | null, 
/**
 * Magnetometer: `‖x_PX4 / mean_norm‖ − 1` for the log as PX4 calibrated it.
 */
residuals_px4: Float64Array | null, cost_px4: number | null, 
/**
 * PX4's parameters for this result, in PX4's convention, as `[name, value]` pairs; none
 * after a failing verdict (`px4_unwritable` says why).
 */
px4_params: Array<[string, number]>, 
/**
 * Why `px4_params` must not be written to a board (a failing verdict, a model PX4
 * cannot store, raw counts); `None` when they may be.
 */
px4_unwritable: Note | null, 
/**
 * The fit beside a simulated sample's truth, when the request carried one.
 */
truth: TruthComparison | null, };

/**
 * Where and when: WGS 84 latitude and longitude (degrees, north and east positive), height
 * above the ellipsoid (m), and the UTC date.
 */
export type Place = { latitude_deg: number, longitude_deg: number, height_m: number, year: number, month: number, day: number, };

/**
 * Where the accelerometer's points come from.
 */
export type PointSource = "auto" | "logged" | "detect" | "as_is";

/**
 * What the student set on the page, or the teacher on the command line.
 */
export type Request = { 
/**
 * Target norm for the accelerometer (m/s², or 1). The magnetometer always fits to 1.
 */
g: number, 
/**
 * PX4's calibration the log was recorded with, by sensor; `None` for a sensor means
 * none was applied.
 */
cal: Calibration, 
/**
 * How to undo them.
 */
undo: Undo, model: ModelKind, start: Start, init: Array<number> | null, p_min: Array<number> | null, p_max: Array<number> | null, jacobian: JacobianChoice, 
/**
 * Relative finite-difference step (`lm.m`'s `dp`).
 */
dp: number, max_iterations: number | null, 
/**
 * Gradient tolerance (`lm.m`'s `epsilon_1`).
 */
tol_gradient: number | null, 
/**
 * Step tolerance (`lm.m`'s `epsilon_2`).
 */
tol_step: number | null, points: PointSource, 
/**
 * First field (0-based) of the vector to fit; `None`: from the fields' roles
 * (`calib --fields 1-3` is `Some(0)`).
 */
fields: number | null, 
/**
 * First field (0-based) of the logged feature points; `None`: from the roles.
 */
points_fields: number | null, 
/**
 * Sample rate for detection (Hz); `None`: from the timestamps when the input has
 * them, else `detector.rate_hz`.
 */
rate_hz: number | null, 
/**
 * The logger's capture rule, for detection in a stream (the course's by default).
 */
detector: DetectorOptions, 
/**
 * Per-point data in the outcome (each point's norm, the calibrated points, the
 * residuals, the record indices) for at most this many points; `None`: for any number
 * (the page plots them). Above it the outcome is a summary with the fitted points
 * alone: at 1e6 points those vectors are most of the time after LM.
 */
per_point_max: number | null, 
/**
 * A simulated sample's known answer: the outcome then holds the fit beside it
 * ([`Outcome::truth`](crate::experiment::Outcome::truth)).
 */
truth: KnownAnswer | null, };

/**
 * What a field, or a group of three, holds.
 */
export type Role = "accelerometer" | "magnetometer" | "gyroscope" | "counts" | "logged_points" | "time" | "constant" | "other";

/**
 * Which sensor's topic to read.
 */
export type Sensor = "acc" | "mag";

/**
 * A built-in recording with its known answer.
 */
export type Simulated = { 
/**
 * The recording, in the course logger's layout.
 * Set as a `Uint8Array` after serialising the rest (one copy, not one number each).
 */
bytes: Uint8Array, truth: Truth, };

/**
 * `simulateFlight`'s reply: the simulated flight's ULog and its truth.
 */
export type SimulatedFlight = { 
/**
 * Set as a `Uint8Array` after serialising the rest (one copy, not one number each).
 */
bytes: Uint8Array, truth: FlightTruth, };

/**
 * How much of `M` is fitted ([module docs](self)).
 */
export type Stage = "offsets" | "scale" | "diagonal" | "soft_iron";

/**
 * Where LM starts.
 */
export type Start = "given" | "closed_form";

/**
 * Records `start..=end` of a recording, in which the sensor did not move.
 */
export type StillInterval = { start: number, end: number, };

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
 * Why the iteration stopped.
 */
export type Termination = "gradient_small" | "step_small" | "cost_small" | "rounding_limit" | "max_iterations" | "undetermined" | "not_finite" | "cancelled";

/**
 * A sensor topic read from a ULog (or the `IMU` or `MAG` messages of an ArduPilot
 * DataFlash log, [`crate::io::dataflash`]).
 */
export type TopicRead = { 
/**
 * The topic (ULog) or message (DataFlash: `IMU`, `MAG`) read.
 */
topic: string, sensor: Sensor, instance: number, 
/**
 * The topic's other instances with data.
 */
other_instances: Array<number>, 
/**
 * Every topic with data and its message count, by name.
 */
topics: Array<[string, number]>, 
/**
 * Whether PX4 had calibrated these samples.
 */
calibrated: boolean, 
/**
 * The fields read, in order.
 */
fields: Array<string>, 
/**
 * Messages per second, from the timestamps.
 */
rate_hz: number | null, 
/**
 * The log's parameters that bear on the sensor (`CAL_ACC*` or `CAL_MAG*`,
 * `SENS_BOARD_ROT`, `SDLOG_PROFILE`, thermal compensation), as logged.
 */
parameters: { [key in string]: number }, 
/**
 * A calibrated topic's calibration, named for instance 0 (`CAL_ACC0_XOFF`, …): what
 * the experiments undo. Empty for a raw topic.
 */
calibration: { [key in string]: number }, 
/**
 * The `CAL_*n_` instance the calibration came from.
 */
calibration_instance: number | null, dropouts: number, 
/**
 * Which topic and instance were read, at what rate, and the other instances.
 */
note: Note, 
/**
 * What the reader noticed (warnings).
 */
notes: Array<Note>, };

/**
 * The known answer of a simulation.
 */
export type Truth = { 
/**
 * Diagonal of `K`.
 */
scale: [number, number, number], 
/**
 * `b` in `h = T K (x + b)` (m/s² or gauss).
 */
bias: [number, number, number], 
/**
 * `T` (`transform[row][col]`); `None` is the identity.
 */
transform: [[number, number, number], [number, number, number], [number, number, number]] | null, 
/**
 * What PX4 applied before logging.
 */
cal: { [key in string]: number }, 
/**
 * `‖v‖`: g (m/s²) or the field strength (gauss).
 */
magnitude: number, 
/**
 * σ of the sensor noise per axis, in the unit of `x`.
 */
noise: number, };

/**
 * The fitted `K` and `b` beside a simulated sample's truth, per axis, in the truth's units.
 * The magnetometer is fitted normalised, so its `K` is compared times (field strength /
 * mean norm) and its `b` in gauss; the accelerometer's as fitted, at the request's g.
 */
export type TruthComparison = { 
/**
 * The unit of the biases: `"m/s²"` or `"gauss"`.
 */
bias_unit: string, scale_true: [number, number, number], scale_fitted: [number, number, number], bias_true: [number, number, number], bias_fitted: [number, number, number], };

/**
 * How to undo PX4's calibration (see the module docs).
 */
export type Undo = "course" | "px4";

/**
 * A group of parameters the data (or the model) cannot determine.
 */
export type Unidentifiable = { 
/**
 * The parameters' names ([`ModelKind::param_names`]), for display.
 */
parameters: Array<string>, 
/**
 * Their indices in [`FitReport::params`]: what code compares, never the names.
 */
indices: Array<number>, 
/**
 * Smallest relative eigenvalue of the unit-diagonal `JᵀJ` in these directions (NaN,
 * serialised as null, for parameters flagged by their σ instead).
 */
relative_eigenvalue: number, 
/**
 * Why, and what to do.
 */
reason: Note, };

/**
 * A value a message quotes: a number or a piece of text.
 */
export type Value = number | string;

/**
 * A stage with or without the interference term: the parameter layout
 * `b_x b_y b_z, M's part, [c_x c_y c_z]`.
 */
export type Variant = { stage: Stage, interference: boolean, };

/**
 * One variant fitted.
 */
export type VectorFit = { variant: Variant, param_names: Array<string>, params: Array<number>, 
/**
 * 1σ of each parameter (`None`: a null direction of `JᵀJ`).
 */
sigma: Array<number | null>, 
/**
 * Weighted RMS of `‖h − e‖` (gauss) over the samples.
 */
rms_gauss: number, iterations: number, termination: Termination, 
/**
 * The parameters the data cannot determine (a null direction, or σ above the limit), by
 * name.
 */
undetermined: Array<string>, 
/**
 * The offsets `b`, the matrix `M` (rows) and the interference `c`, from `params`.
 */
offsets: [number, number, number], matrix: [[number, number, number], [number, number, number], [number, number, number]], interference: [number, number, number], };

/**
 * The verdict with its reason.
 */
export type Verdict = { 
/**
 * Pass, warn or fail.
 */
level: Level, 
/**
 * Why.
 */
reason: Note, };
