//! The lab's WebAssembly adapter: each export is one delegation to `imucal` plus error
//! conversion. Results are plain objects shaped like the core's report types (the same
//! fields `calib --json` prints); the per-point data are typed arrays. This is the contract
//! the page reads (checked field by field by `tests/js/contract.test.mjs` on the course's
//! files); the page reads nothing that is not listed here.
//!
//! Exercises for a course website (`?exercise=`) are not in this module: their one call,
//! `exercise(spec, student, answers?, courseBytes?)`, is the exercise module's
//! (`crates/imucal-exercise-wasm`, built to `web/pkg-exercise/`, its contract in that crate's
//! docs, checked by `tests/js/exercise-contract.test.mjs`), which the page loads only for
//! an exercise, so that this module (the first visit's) does not grow with it.
//!
//! # Messages and errors
//! Every message is a **Note** `{code: string, en: string, zh: string, params: {name:
//! number | string | null}}` (`params` holds the values the sentence quotes; a non-finite
//! number is `null`). A failed call throws a JS `Error` whose `message` is the English
//! sentence, with the properties `en`, `zh`, `code` and `params` of the same Note.
//!
//! # Units
//! Accelerometer m/s²; magnetometer gauss, and *normalised* (divided by `mean_norm`) in
//! `points`, `calibrated` and the report's `bias`; angles radians unless a name ends in
//! `_deg`. "Vec3" is `[x, y, z]`; a "flat Float64Array" of n vectors is `x0, y0, z0, x1, …`
//! (length 3n).
//!
//! # `inspect(bytes: Uint8Array, maxPoints?: number, sensor?: "acc" | "mag") → Inspection`
//! `format` ("MWLOGV01" | "MWLOG" | "MAT" | "CSV" | "ULOG" | "DATAFLASH"), `fields`, `value_type`
//! (string | null),
//! `records`, `wall_clock_s` (number | null), `first_timestamp_us`, `last_timestamp_us`
//! (number | null), `has_timestamps` (bool), `variable` (string | null), `logged_points`
//! (`[{index, value: Vec3}]`, rows 4–6 as logged, before any undo), `kind` ("acc" | "mag" |
//! "points" | "stream"), `mean_norm` (of the fields used), `roles` (`[{first (0-based),
//! count (1 or 3), role: "accelerometer" | "magnetometer" | "gyroscope" | "counts" |
//! "logged_points" | "time" | "constant" | "other", reason: Note}]`), `fields_used`
//! (FieldChoice | null), `first_record`, `last_record` (number[]), `warnings` (Note[]; an all-zero or
//! constant log is `experiment.all_zero` / `experiment.constant` here), `ulog` (null, or
//! for a flight log (PX4 ULog, or ArduPilot DataFlash: topic "IMU" | "MAG") the topic read for
//! `sensor` (default "acc"): `{topic, sensor ("acc" | "mag"), instance,
//! other_instances: number[], topics: [name, messages][] (by name), calibrated (bool), fields: string[],
//! rate_hz (number | null), parameters: {CAL_…: value} (the log's, for that sensor),
//! calibration: {CAL_ACC0_…: value} (a calibrated topic's, named for instance 0; what the fits
//! undo), calibration_instance (number | null), dropouts, note: Note (the topic read), notes:
//! Note[] (also in `warnings`)}`), `series` (`{index:
//! number[], rows: number[][]}`: at most `maxPoints` (default 4000) records of rows 1–3,
//! with their record numbers) and `marks` (record numbers of the logged points).
//!
//! # `fitAcc(bytes, request?, onProgress?) → Outcome`, `fitMag(bytes, request?, onProgress?) → Outcome`
//! `request` is the core's `Request` (`{g, cal: {CAL_ACC0_XOFF: …}, undo, model, start, init,
//! p_min, p_max, jacobian, dp, max_iterations, tol_gradient, tol_step, points, detector}`, all
//! optional). A flight log is read for the fit's sensor; a calibrated topic's own calibration is
//! undone when `request.cal` holds none for that sensor but the identity (PX4's exact
//! inverse), and its notes (`ulog.topic`, `ulog.calibration`, …) come first in `warnings`.
//! `onProgress({iteration, cost, lambda, accepted})` is called per LM iteration; a
//! `false` return cancels (error `experiment.cancelled`). The **Outcome**:
//! - `report`: the **FitReport** (below);
//! - `points`: flat Float64Array (3n), the fitted points after PX4's calibration was undone
//!   (normalised for the magnetometer: never normalise them again);
//! - `point_norms`: Float64Array (n), ‖x‖ of each point;
//! - `calibrated`: flat Float64Array (3n), the points through the fitted model;
//! - `indices`: number[] (n), the record number of each point in the input;
//! - `source`: "logged" | "detect" | "as_is";
//! - `fields`: the **FieldChoice** `{fields (0-based first field fitted), role,
//!   points_fields, gyro_fields (number | null), raw_counts (bool: K in (m/s²)/count),
//!   chosen (bool), note: Note}`; `request.fields` / `request.points_fields` (0-based)
//!   override the roles;
//! - `warnings`: Note[] (the experiment's checks; the report has its own);
//! - `mean_norm`, `bias_gauss` (Vec3), `residuals_px4` (Float64Array, n), `cost_px4`:
//!   magnetometer only, `null` for the accelerometer;
//! - `px4_params`: `[name, value][]` in PX4's convention (`CAL_ACC0_XOFF`, …);
//! - `px4_unwritable`: Note | null: why `px4_params` must not be written to a board
//!   (`board.verdict_fail`, `board.model`, `board.counts`, `board.not_finite`); `null` when
//!   they may be.
//!
//! **FitReport**: `model` ("diag" | "seed" | "sym"), `target` (g, or 1), `params`,
//! `param_names` (string[], the same length), `init_params`, `start_params`,
//! `closed_form_start` (bool), `scale` (Vec3: K's diagonal, or S's), `bias` (Vec3, added
//! before the matrix), `matrix` (3×3, rows), `misalignment` (Vec3 | null), `sigma`
//! ((number | null)[] per parameter), `scale_sigma` and `bias_sigma` ((number | null)[3]:
//! σ of `scale` and `bias`, for every model), `correlation` ((number | null)[][]),
//! `cost_before`, `cost_start`, `cost_after`, `iterations`, `termination` (string),
//! `history` (`[{iteration, cost, lambda, accepted}]`), `points` (count n),
//! `residuals_before`, `residuals_after` (Float64Array, n: ‖h‖ − target), `rms_before`,
//! `rms_after`, `p_min`, `p_max`, `unidentifiable` (`[{parameters: string[], indices:
//! number[], relative_eigenvalue: number | null, reason: Note}]`), `coverage`
//! (`{scatter_eigenvalues: number[3], mean_direction, flatness, faces: number[6],
//! missing_faces: string[]}`), `warnings` (Note[]), `verdict` (`{level: "pass" | "warn" |
//! "fail", reason: Note}`).
//!
//! # `compareG(bytes, request?, attitudeBytes?, attitudeOptions?) → Comparison`
//! `{g98: Outcome, g1: Outcome, scale_ratio: Vec3 (K(9.8)/K(1), ≈ 9.8), bias_difference:
//! Vec3 (b(9.8) − b(1), ≈ 0), attitude: AttitudeComparison | null}`. With `attitudeBytes`
//! (a recording such as accdata.mat) both fits are applied to it: **AttitudeComparison**
//! `{g98: Attitude, g1: Attitude, max_pitch_difference_deg, max_roll_difference_deg}` (over
//! every record). `attitudeOptions`: `{course_sign?: bool, max_points?: number}` (default
//! 4000 points shown).
//!
//! # `attitude(bytes, {model, params, course_sign?, max_points?}) → Attitude`
//! The fitted model (`report.model`, `report.params`) applied to every record, `M (x + b)`,
//! or `M (x − b)` with `course_sign`. **Attitude**: `index` (Float64Array: record numbers,
//! the figure's x axis), `records` (records in the input), `pitch`, `roll` (Float64Array
//! radians, same length as `index`), `flagged` (records clamped or without gravity).
//!
//! # `simulate(kind: "acc" | "mag", seed) → {bytes: Uint8Array, truth}`
//! `truth`: `{scale: Vec3, bias: Vec3, transform: 3×3 | null, cal: {CAL_ACC0_XOFF: …} (PX4
//! names), magnitude, noise}`.
//!
//! # `readParams(bytes) → {NAME: value}`
//! A `.params` file; a log given instead throws `params.binary_log`.
//!
//! # `paramsText(names: string[], values: Float64Array) → string`
//! A QGroundControl `.params` file of REAL32 parameters, each written as the float32 a board
//! stores (the fit's `px4_params`, a write's old values).
//!
//! The live capture (`LiveCapture`) is the other module, `imucal-live-wasm`, which the page
//! loads when its capture tab is first opened.
//!
//! # Two builds
//! `make wasm` builds this crate twice: `imucal_wasm` without the PX4 ULog and ArduPilot
//! DataFlash readers (the module a first visit loads), and `imucal_wasm_logs` with them
//! (feature `logs`). Given such a log, the first build throws `input.reader_not_included`
//! (`params.format`: "PX4 ULog" | "ArduPilot DataFlash"), and the page's worker loads the
//! second, whose exports are the same, and calls it instead.

mod canvas;

use std::collections::BTreeMap;
use std::ops::ControlFlow;

use imucal::attitude::BiasSign;
use imucal::experiment::{self, AttitudeSeries, Outcome, Request};
use imucal::fit::model::{ErrorModel, ModelKind};
use imucal::io::ulog::{Sensor, TopicChoice};
use imucal::io::{input, params};
use imucal::Note;
use imucal_bridge::{bilingual, from_js, js_error, to_js};
use js_sys::{Float64Array, Function, Reflect, Uint8Array};
use serde::{Deserialize, Serialize};
use wasm_bindgen::prelude::*;

fn request(value: JsValue) -> Result<Request, JsValue> {
    if value.is_undefined() || value.is_null() {
        return Ok(Request::default());
    }
    from_js(value, "request")
}

fn load(bytes: &[u8]) -> Result<input::Loaded, JsValue> {
    input::load(bytes).map_err(|e| bilingual(&e))
}

/// Loads a log for a sensor (a ULog's topic: the accelerometer's or the magnetometer's).
fn load_for(bytes: &[u8], sensor: Sensor) -> Result<input::Loaded, JsValue> {
    input::load_with(bytes, &TopicChoice { sensor, ..TopicChoice::default() }).map_err(|e| bilingual(&e))
}

/// The request for a loaded file, with a ULog's own calibration to undo when it has one.
fn file_request(loaded: &input::Loaded, request_js: JsValue) -> Result<(Request, Vec<Note>), JsValue> {
    Ok(request(request_js)?.with_file(loaded))
}

/// Calls `on_progress({iteration, cost, lambda, accepted})` per LM iteration; a `false`
/// return cancels the fit.
fn progress(on_progress: Option<Function>) -> impl FnMut(&imucal::fit::lm::Iteration) -> ControlFlow<()> {
    move |it| {
        let Some(f) = &on_progress else { return ControlFlow::Continue(()) };
        let Ok(arg) = to_js(it) else { return ControlFlow::Continue(()) };
        match f.call1(&JsValue::NULL, &arg) {
            Ok(v) if v == JsValue::FALSE => ControlFlow::Break(()),
            _ => ControlFlow::Continue(()),
        }
    }
}

fn flat(points: &[[f64; 3]]) -> Float64Array {
    let values: Vec<f64> = points.iter().flatten().copied().collect();
    Float64Array::from(values.as_slice())
}

/// An outcome as a plain object whose per-point data are typed arrays (`points` and
/// `calibrated` flat x, y, z; the residuals one number per point): one JS allocation each
/// instead of one per point, which is most of the time of a 1e6-point call otherwise.
fn outcome_js(mut outcome: Outcome) -> Result<JsValue, JsValue> {
    let points = flat(&std::mem::take(&mut outcome.points));
    let point_norms = Float64Array::from(std::mem::take(&mut outcome.point_norms).as_slice());
    let calibrated = flat(&std::mem::take(&mut outcome.calibrated));
    let before = std::mem::take(&mut outcome.report.residuals_before);
    let after = std::mem::take(&mut outcome.report.residuals_after);
    let px4 = outcome.residuals_px4.take();
    let out = to_js(&outcome)?;
    Reflect::set(&out, &"points".into(), &points)?;
    Reflect::set(&out, &"point_norms".into(), &point_norms)?;
    Reflect::set(&out, &"calibrated".into(), &calibrated)?;
    if let Some(px4) = px4 {
        Reflect::set(&out, &"residuals_px4".into(), &Float64Array::from(px4.as_slice()))?;
    }
    let report = Reflect::get(&out, &"report".into())?;
    Reflect::set(&report, &"residuals_before".into(), &Float64Array::from(before.as_slice()))?;
    Reflect::set(&report, &"residuals_after".into(), &Float64Array::from(after.as_slice()))?;
    Ok(out)
}

/// Describes a file: format, fields, type, records, feature points, warnings, and a
/// thinned time series for plotting (`series`, with the logged points' rows as `marks`).
#[wasm_bindgen]
pub fn inspect(bytes: &[u8], max_points: Option<usize>, sensor: Option<String>) -> Result<JsValue, JsValue> {
    let sensor = if sensor.as_deref() == Some("mag") { Sensor::Mag } else { Sensor::Acc };
    let loaded = load_for(bytes, sensor)?;
    let inspection = experiment::inspect_loaded(&loaded);
    let marks: Vec<usize> = inspection.logged_points.iter().map(|p| p.index).collect();
    let series = experiment::decimate(&loaded.samples, max_points.unwrap_or(4000));
    to_js(&Inspected { inspection: &inspection, series: &series, marks })
}

/// The inspection's fields with the thinned series and the logged points' rows beside them.
#[derive(Serialize)]
struct Inspected<'a> {
    #[serde(flatten)]
    inspection: &'a experiment::Inspection,
    series: &'a experiment::Decimated,
    marks: Vec<usize>,
}

/// The accelerometer experiment (basic).
#[wasm_bindgen(js_name = fitAcc)]
pub fn fit_acc(bytes: &[u8], request_js: JsValue, on_progress: Option<Function>) -> Result<JsValue, JsValue> {
    let loaded = load_for(bytes, Sensor::Acc)?;
    let (request, notes) = file_request(&loaded, request_js)?;
    let mut outcome = experiment::calibrate_acc(&loaded.samples, &request, &mut progress(on_progress))
        .map_err(|e| bilingual(&e))?;
    outcome.warnings = [notes, std::mem::take(&mut outcome.warnings)].concat();
    outcome_js(outcome)
}

/// The magnetometer experiment (design).
#[wasm_bindgen(js_name = fitMag)]
pub fn fit_mag(bytes: &[u8], request_js: JsValue, on_progress: Option<Function>) -> Result<JsValue, JsValue> {
    let loaded = load_for(bytes, Sensor::Mag)?;
    let (request, notes) = file_request(&loaded, request_js)?;
    let mut outcome = experiment::calibrate_mag(&loaded.samples, &request, &mut progress(on_progress))
        .map_err(|e| bilingual(&e))?;
    outcome.warnings = [notes, std::mem::take(&mut outcome.warnings)].concat();
    outcome_js(outcome)
}

/// Points shown of an attitude recording unless the caller says otherwise.
const ATTITUDE_POINTS: usize = 4000;

#[derive(Deserialize, Default)]
struct AttitudeOptions {
    /// Apply the bias as the course's attitude script does, `M (x − b)`.
    #[serde(default)]
    course_sign: bool,
    max_points: Option<usize>,
}

impl AttitudeOptions {
    fn sign(&self) -> BiasSign {
        if self.course_sign {
            BiasSign::CourseScript
        } else {
            BiasSign::Fit
        }
    }

    fn max_points(&self) -> Option<usize> {
        Some(self.max_points.unwrap_or(ATTITUDE_POINTS))
    }
}

/// An attitude series with its numbers as typed arrays.
fn attitude_js(series: AttitudeSeries) -> Result<JsValue, JsValue> {
    let out = js_sys::Object::new();
    let index: Vec<f64> = series.index.iter().map(|&k| k as f64).collect();
    Reflect::set(&out, &"index".into(), &Float64Array::from(index.as_slice()))?;
    Reflect::set(&out, &"records".into(), &(series.records as f64).into())?;
    Reflect::set(&out, &"pitch".into(), &Float64Array::from(series.pitch.as_slice()))?;
    Reflect::set(&out, &"roll".into(), &Float64Array::from(series.roll.as_slice()))?;
    Reflect::set(&out, &"flagged".into(), &(series.flagged as f64).into())?;
    Ok(out.into())
}

/// The analysis experiment: g = 9.8 and g = 1 side by side, and both applied to an
/// attitude recording when one is given.
#[wasm_bindgen(js_name = compareG)]
pub fn compare_g(
    bytes: &[u8],
    request_js: JsValue,
    attitude_bytes: Option<Vec<u8>>,
    attitude_options: JsValue,
) -> Result<JsValue, JsValue> {
    let loaded = load(bytes)?;
    let (request, _) = file_request(&loaded, request_js)?;
    let comparison = experiment::compare_g(&loaded.samples, &request).map_err(|e| bilingual(&e))?;
    let angles = match attitude_bytes {
        Some(attitude_bytes) => {
            let options: AttitudeOptions = if attitude_options.is_undefined() || attitude_options.is_null() {
                AttitudeOptions::default()
            } else {
                from_js(attitude_options, "attitude options")?
            };
            let recording = load(&attitude_bytes)?;
            let c = experiment::compare_attitude(
                &comparison,
                &recording.samples,
                options.sign(),
                options.max_points(),
            )
            .map_err(|e| bilingual(&e))?;
            let out = js_sys::Object::new();
            Reflect::set(&out, &"g98".into(), &attitude_js(c.g98)?)?;
            Reflect::set(&out, &"g1".into(), &attitude_js(c.g1)?)?;
            Reflect::set(&out, &"max_pitch_difference_deg".into(), &c.max_pitch_difference_deg.into())?;
            Reflect::set(&out, &"max_roll_difference_deg".into(), &c.max_roll_difference_deg.into())?;
            JsValue::from(out)
        }
        None => JsValue::NULL,
    };
    let experiment::Comparison { g98, g1, scale_ratio, bias_difference } = comparison;
    let out = js_sys::Object::new();
    Reflect::set(&out, &"g98".into(), &outcome_js(g98)?)?;
    Reflect::set(&out, &"g1".into(), &outcome_js(g1)?)?;
    Reflect::set(&out, &"scale_ratio".into(), &to_js(&scale_ratio)?)?;
    Reflect::set(&out, &"bias_difference".into(), &to_js(&bias_difference)?)?;
    Reflect::set(&out, &"attitude".into(), &angles)?;
    Ok(out.into())
}

#[derive(Deserialize)]
struct AttitudeArgs {
    /// The fitted model, `report.model`.
    model: ModelKind,
    /// Its parameters, `report.params`.
    params: Vec<f64>,
    // The options' fields spelled out: `#[serde(flatten)]`'s map serializer costs 1 KB.
    #[serde(default)]
    course_sign: bool,
    max_points: Option<usize>,
}

/// Pitch and roll (radians) of the records under a fitted model `{model, params}`.
#[wasm_bindgen]
pub fn attitude(bytes: &[u8], calibration: JsValue) -> Result<JsValue, JsValue> {
    let loaded = load(bytes)?;
    let args: AttitudeArgs = from_js(calibration, "calibration")?;
    let model = ErrorModel::new(args.model, args.params).map_err(|e| bilingual(&e))?;
    let options = AttitudeOptions { course_sign: args.course_sign, max_points: args.max_points };
    let series = experiment::attitude(&loaded.samples, &model, options.sign(), options.max_points())
        .map_err(|e| bilingual(&e))?;
    attitude_js(series)
}

#[derive(Serialize)]
struct Simulated<'a> {
    truth: &'a imucal::simulate::Truth,
}

/// A built-in recording (`"acc"` or `"mag"`) with known truth: `{bytes: Uint8Array, truth}`.
#[wasm_bindgen]
pub fn simulate(kind: &str, seed: u32) -> Result<JsValue, JsValue> {
    let sample = experiment::sample(kind == "mag", u64::from(seed)).map_err(|e| bilingual(&e))?;
    let out = to_js(&Simulated { truth: &sample.truth })?;
    Reflect::set(&out, &"bytes".into(), &Uint8Array::from(sample.bytes.as_slice()))?;
    Ok(out)
}

/// A QGroundControl `.params` file as `{NAME: value}`.
#[wasm_bindgen(js_name = readParams)]
pub fn read_params(bytes: &[u8]) -> Result<JsValue, JsValue> {
    let set = params::read(bytes).map_err(|e| bilingual(&e))?;
    let values: BTreeMap<&str, f64> = set.0.iter().map(|(name, p)| (name.as_str(), p.value)).collect();
    to_js(&values)
}

/// A QGroundControl `.params` file of `names[i]` = `values[i]` in that order, each REAL32
/// (the fit's `px4_params`, a write's old values): the one writer of that text.
#[wasm_bindgen(js_name = paramsText)]
pub fn params_text(names: Vec<String>, values: &[f64]) -> String {
    let real32 = params::MAV_PARAM_TYPE_REAL32;
    params::write_entries(names.iter().zip(values).map(|(n, v)| (n.as_str(), *v, real32)))
}

/// At most `max` of the flat x, y, z `points`, evenly spaced (the figures' own decimation),
/// so that a long point cloud crosses from the worker to the page already thinned.
#[wasm_bindgen(js_name = thinPoints)]
pub fn thin_points(points: &[f64], max: usize) -> Vec<f64> {
    imucal_plot::thin::decimate(points.len() / 3, max)
        .into_iter()
        .flat_map(|k| points[3 * k..3 * k + 3].iter().copied())
        .collect()
}

// The figures (imucal-plot), drawn on the page's canvases: see `canvas.rs`. Each takes the
// canvas, plain arrays (a typed array or an array of numbers; `undefined` or an empty array
// for an optional one), a unit (`"m/s2"`, `"g"`, `"normalised"`, `"gauss"`), the language
// (`"en"`, `"zh"`) and `devicePixelRatio`; it sizes the canvas to its CSS size × the ratio.

/// `‖h‖ − target` per point before and after the fit, and with PX4's own calibration.
#[wasm_bindgen(js_name = drawResiduals)]
pub fn draw_residuals(
    canvas: web_sys::HtmlCanvasElement,
    before: &[f64],
    after: &[f64],
    px4: Option<Vec<f64>>,
    unit: &str,
    lang: &str,
    pixel_ratio: f64,
) -> Result<(), JsValue> {
    canvas::residuals(canvas, before, after, px4, unit, lang, pixel_ratio)
}

/// The cost per LM iteration (log scale) and the before/after bars.
#[wasm_bindgen(js_name = drawIndex)]
#[allow(clippy::too_many_arguments)]
pub fn draw_index(
    canvas: web_sys::HtmlCanvasElement,
    costs: &[f64],
    before: f64,
    after: f64,
    px4: Option<f64>,
    unit: &str,
    lang: &str,
    pixel_ratio: f64,
) -> Result<(), JsValue> {
    canvas::index(canvas, costs, before, after, px4, unit, lang, pixel_ratio)
}

/// The raw x, y, z rows over the record index, feature points' records marked.
#[wasm_bindgen(js_name = drawSeries)]
#[allow(clippy::too_many_arguments)]
pub fn draw_series(
    canvas: web_sys::HtmlCanvasElement,
    x: &[f64],
    y: &[f64],
    z: &[f64],
    index: Option<Vec<f64>>,
    marks: &[f64],
    unit: &str,
    lang: &str,
    pixel_ratio: f64,
) -> Result<(), JsValue> {
    canvas::series(canvas, x, y, z, index, marks, unit, lang, pixel_ratio)
}

/// The magnetometer's points (flat x, y, z) before and after on the unit sphere, seen
/// from `yaw`, `pitch` (radians).
#[wasm_bindgen(js_name = drawCloud)]
pub fn draw_cloud(
    canvas: web_sys::HtmlCanvasElement,
    before: &[f64],
    after: &[f64],
    yaw: f64,
    pitch: f64,
    lang: &str,
    pixel_ratio: f64,
) -> Result<(), JsValue> {
    canvas::cloud(canvas, before, after, yaw, pitch, lang, pixel_ratio)
}

/// Pitch and roll (radians in, degrees drawn): g = 9.8 solid, g = 1 dashed.
#[wasm_bindgen(js_name = drawAttitude)]
#[allow(clippy::too_many_arguments)]
pub fn draw_attitude(
    canvas: web_sys::HtmlCanvasElement,
    pitch: &[f64],
    roll: &[f64],
    pitch_g1: Option<Vec<f64>>,
    roll_g1: Option<Vec<f64>>,
    index: Option<Vec<f64>>,
    lang: &str,
    pixel_ratio: f64,
) -> Result<(), JsValue> {
    canvas::attitude(canvas, pitch, roll, pitch_g1, roll_g1, index, lang, pixel_ratio)
}

/// Live capture: the poses (flat x, y, z) on the sphere, and the six face counts
/// (+x, −x, +y, −y, +z, −z) against `target` when given.
#[wasm_bindgen(js_name = drawCoverage)]
#[allow(clippy::too_many_arguments)]
pub fn draw_coverage(
    canvas: web_sys::HtmlCanvasElement,
    poses: &[f64],
    faces: Option<Vec<u32>>,
    target: u32,
    yaw: f64,
    pitch: f64,
    lang: &str,
    pixel_ratio: f64,
) -> Result<(), JsValue> {
    canvas::coverage(canvas, poses, faces, target, yaw, pitch, lang, pixel_ratio)
}
