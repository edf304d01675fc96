//! The lab's WebAssembly adapter: each export is one delegation to `imucal` plus error
//! conversion. Errors reach JavaScript as `Error`
//! objects whose `message` is English, with `zh` (Chinese) and `code` properties.
//!
//! Results are plain objects (maps become objects, numbers stay numbers), shaped exactly
//! like the core's report types, which `calib --json` prints too.

use std::collections::BTreeMap;
use std::ops::ControlFlow;

use imucal::attitude::BiasSign;
use imucal::experiment::{self, Outcome, Request};
use imucal::{input, params, Bilingual};
use js_sys::{Float64Array, Function, Reflect, Uint8Array};
use serde::{Deserialize, Serialize};
use wasm_bindgen::prelude::*;

/// A JavaScript `Error` carrying both languages and a stable code.
fn js_error(code: &str, en: &str, zh: &str) -> JsValue {
    let error = js_sys::Error::new(en);
    // Setting a property on a fresh Error cannot fail; ignore the impossible case.
    let _ = Reflect::set(&error, &"zh".into(), &zh.into());
    let _ = Reflect::set(&error, &"code".into(), &code.into());
    error.into()
}

fn bilingual(e: &dyn Bilingual) -> JsValue {
    js_error(e.code(), &e.to_string(), &e.zh())
}

fn to_js<T: Serialize>(value: &T) -> Result<JsValue, JsValue> {
    value.serialize(&serde_wasm_bindgen::Serializer::json_compatible()).map_err(|e| {
        js_error("adapter.serialize", &format!("Internal error: {e}"), &format!("内部错误：{e}"))
    })
}

fn from_js<T: for<'de> Deserialize<'de>>(value: JsValue, what: &str) -> Result<T, JsValue> {
    serde_wasm_bindgen::from_value(value).map_err(|e| {
        js_error("adapter.bad_argument", &format!("Bad {what}: {e}"), &format!("{what} 参数有误：{e}"))
    })
}

fn request(value: JsValue) -> Result<Request, JsValue> {
    if value.is_undefined() || value.is_null() {
        return Ok(Request::default());
    }
    from_js(value, "request")
}

fn load(bytes: &[u8]) -> Result<input::Loaded, JsValue> {
    input::load(bytes).map_err(|e| bilingual(&e))
}

/// Calls `on_progress({iteration, cost, lambda, accepted})` per LM iteration; a `false`
/// return cancels the fit.
fn progress(on_progress: Option<Function>) -> impl FnMut(&imucal::lm::Iteration) -> ControlFlow<()> {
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
    let calibrated = flat(&std::mem::take(&mut outcome.calibrated));
    let before = std::mem::take(&mut outcome.report.residuals_before);
    let after = std::mem::take(&mut outcome.report.residuals_after);
    let px4 = outcome.residuals_px4.take();
    let out = to_js(&outcome)?;
    Reflect::set(&out, &"points".into(), &points)?;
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
pub fn inspect(bytes: &[u8], max_points: Option<usize>) -> Result<JsValue, JsValue> {
    let loaded = load(bytes)?;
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
    let loaded = load(bytes)?;
    let outcome =
        experiment::calibrate_acc(&loaded.samples, &request(request_js)?, &mut progress(on_progress))
            .map_err(|e| bilingual(&e))?;
    outcome_js(outcome)
}

/// The magnetometer experiment (design).
#[wasm_bindgen(js_name = fitMag)]
pub fn fit_mag(bytes: &[u8], request_js: JsValue, on_progress: Option<Function>) -> Result<JsValue, JsValue> {
    let loaded = load(bytes)?;
    let outcome =
        experiment::calibrate_mag(&loaded.samples, &request(request_js)?, &mut progress(on_progress))
            .map_err(|e| bilingual(&e))?;
    outcome_js(outcome)
}

/// The analysis experiment: g = 9.8 and g = 1 side by side.
#[wasm_bindgen(js_name = compareG)]
pub fn compare_g(bytes: &[u8], request_js: JsValue) -> Result<JsValue, JsValue> {
    let loaded = load(bytes)?;
    let comparison =
        experiment::compare_g(&loaded.samples, &request(request_js)?).map_err(|e| bilingual(&e))?;
    let experiment::Comparison { g98, g1, scale_ratio, bias_difference } = comparison;
    let out = js_sys::Object::new();
    Reflect::set(&out, &"g98".into(), &outcome_js(g98)?)?;
    Reflect::set(&out, &"g1".into(), &outcome_js(g1)?)?;
    Reflect::set(&out, &"scale_ratio".into(), &to_js(&scale_ratio)?)?;
    Reflect::set(&out, &"bias_difference".into(), &to_js(&bias_difference)?)?;
    Ok(out.into())
}

#[derive(Deserialize)]
struct AttitudeArgs {
    scale: [f64; 3],
    bias: [f64; 3],
    /// Apply the bias as the course's attitude script does, `K (x − b)`.
    #[serde(default)]
    course_sign: bool,
}

/// Pitch and roll (radians) of every record under the calibration `{scale, bias}`.
#[wasm_bindgen]
pub fn attitude(bytes: &[u8], calibration: JsValue) -> Result<JsValue, JsValue> {
    let loaded = load(bytes)?;
    let args: AttitudeArgs = from_js(calibration, "calibration")?;
    let sign = if args.course_sign { BiasSign::CourseScript } else { BiasSign::Fit };
    let series =
        experiment::attitude(&loaded.samples, args.scale, args.bias, sign).map_err(|e| bilingual(&e))?;
    to_js(&series)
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

/// A live capture from a Pixhawk: the page pushes the serial port's bytes, sends what
/// `heartbeat` and `requestStream` return, and shows `status`. Replaying the same bytes
/// into a new session restores it (the page keeps them in IndexedDB).
#[wasm_bindgen]
#[derive(Debug)]
pub struct LiveCapture(imucal::live::LiveSession);

#[wasm_bindgen]
impl LiveCapture {
    /// A session for `"acc"` (10 poses) or `"mag"` (6 faces).
    #[wasm_bindgen(constructor)]
    pub fn new(sensor: &str) -> Result<LiveCapture, JsValue> {
        let sensor = match sensor {
            "acc" => imucal::live::Sensor::Acc,
            "mag" => imucal::live::Sensor::Mag,
            _ => {
                let en = format!("unknown sensor {sensor:?}: choose \"acc\" or \"mag\"");
                let zh = format!("未知的传感器 {sensor:?}：请选择 \"acc\" 或 \"mag\"");
                return Err(js_error("live.unknown_sensor", &en, &zh));
            }
        };
        imucal::live::LiveSession::new(sensor).map(LiveCapture).map_err(|e| bilingual(&e))
    }

    /// Feeds received bytes; returns the events they caused.
    pub fn push(&mut self, bytes: &[u8]) -> Result<JsValue, JsValue> {
        to_js(&self.0.push(bytes))
    }

    /// The ground station's HEARTBEAT bytes (send once a second).
    pub fn heartbeat(&mut self) -> Vec<u8> {
        self.0.heartbeat()
    }

    /// SET_MESSAGE_INTERVAL bytes asking for HIGHRES_IMU at `hz`.
    #[wasm_bindgen(js_name = requestStream)]
    pub fn request_stream(&mut self, hz: f64) -> Vec<u8> {
        self.0.request_stream(hz)
    }

    /// Drops point `index` so the pose can be redone.
    pub fn redo(&mut self, index: usize) -> Result<JsValue, JsValue> {
        to_js(&self.0.redo(index))
    }

    /// Stream, link health, rate, points or face counts.
    pub fn status(&self) -> Result<JsValue, JsValue> {
        to_js(&self.0.status())
    }

    /// The capture as the course logger's `.bin` (float32 MWLOGV01).
    pub fn log(&self) -> Result<Vec<u8>, JsValue> {
        imucal::mwlog::write(imucal::mwlog::Layout::V01, 0, imucal::mwlog::ValueType::Single, &self.0.log())
            .map_err(|e| bilingual(&e))
    }

    /// The capture as CSV.
    pub fn csv(&self) -> String {
        imucal::csv::write(&self.0.log(), None)
    }
}
