//! The whole IMU (feature `imu`, in the `imucal_wasm_logs` build only, which the page fetches
//! when the gyroscope tab first opens): `calib fit gyro`'s experiment, the sensors' noise
//! and Kalibr's `imu.yaml` of it, the built-in session, and their figures. A session is one table whose fields 1–3 are the
//! accelerometer and 4–6 the gyroscope, or the accelerometer's table and the gyroscope's
//! (`gyroBytes`); the rate is `rateHz`, else the timestamps'.

use imucal::experiment::{self, GyroRequest};
use imucal::io::input;
use imucal::Samples;
use imucal_bridge::{bilingual, from_js, to_js};
use imucal_plot::{AllanAxis, Lang, StillSeries, TurnAngles};
use js_sys::Uint8Array;
use serde::Deserialize;
use wasm_bindgen::prelude::*;

use crate::canvas::draw;
use crate::{floats, set};

fn tables(bytes: &[u8], gyro_bytes: Option<Vec<u8>>) -> Result<(Samples, Option<Samples>), JsValue> {
    let table = |b: &[u8]| input::load(b).map(|l| l.samples).map_err(|e| bilingual(&e));
    Ok((table(bytes)?, gyro_bytes.as_deref().map(table).transpose()?))
}

fn gyro_request(value: JsValue) -> Result<GyroRequest, JsValue> {
    if value.is_undefined() || value.is_null() {
        return Ok(GyroRequest::default());
    }
    from_js(value, "request")
}

/// The whole IMU from still poses and turns (`calib fit gyro --json`'s object).
#[wasm_bindgen(js_name = fitImu, unchecked_return_type = "GyroOutcome")]
pub fn fit_imu(
    bytes: &[u8],
    gyro_bytes: Option<Vec<u8>>,
    #[wasm_bindgen(unchecked_param_type = "Partial<GyroRequest> | undefined")] request: JsValue,
    rate_hz: Option<f64>,
) -> Result<JsValue, JsValue> {
    let request = gyro_request(request)?;
    let (acc, gyro) = tables(bytes, gyro_bytes)?;
    let outcome = experiment::calibrate_imu_tables(&acc, gyro.as_ref(), rate_hz, &request)
        .map_err(|e| bilingual(&e))?;
    to_js(&outcome)
}

/// Both sensors' Allan deviation over the request's initial still period (`still.initial_s`).
#[wasm_bindgen(js_name = imuNoise, unchecked_return_type = "ImuNoise")]
pub fn imu_noise(
    bytes: &[u8],
    gyro_bytes: Option<Vec<u8>>,
    #[wasm_bindgen(unchecked_param_type = "Partial<GyroRequest> | undefined")] request: JsValue,
    rate_hz: Option<f64>,
) -> Result<JsValue, JsValue> {
    let initial_s = gyro_request(request)?.still.initial_s;
    let (acc, gyro) = tables(bytes, gyro_bytes)?;
    to_js(&experiment::imu_noise(&acc, gyro.as_ref(), rate_hz, initial_s).map_err(|e| bilingual(&e))?)
}

/// Kalibr's `imu.yaml` of an `ImuNoise`'s `kalibr` figures (`calib allan --kalibr`'s file),
/// naming the ROS topic `topic` (`/imu0` when none).
#[wasm_bindgen(js_name = kalibrYaml)]
pub fn kalibr_yaml(
    #[wasm_bindgen(unchecked_param_type = "KalibrImu")] kalibr: JsValue,
    topic: Option<String>,
) -> Result<String, JsValue> {
    let kalibr: imucal::noise::KalibrImu = from_js(kalibr, "kalibr")?;
    Ok(kalibr.yaml(topic.as_deref().unwrap_or(imucal::noise::KALIBR_TOPIC)))
}

/// Both sensors thinned to at most `maxPoints` records, as typed arrays.
#[wasm_bindgen(js_name = imuSeries, unchecked_return_type = "ImuSeries")]
pub fn imu_series(bytes: &[u8], gyro_bytes: Option<Vec<u8>>, max_points: usize) -> Result<JsValue, JsValue> {
    let (acc, gyro) = tables(bytes, gyro_bytes)?;
    let series = experiment::imu_series(&acc, gyro.as_ref(), max_points).map_err(|e| bilingual(&e))?;
    let out: JsValue = js_sys::Object::new().into();
    set(&out, "index", &floats(&series.index))?;
    set(&out, "acc", &floats(&series.acc))?;
    set(&out, "gyro", &floats(&series.gyro))?;
    Ok(out)
}

/// The built-in whole-IMU session of `seed`: `{bytes: Uint8Array, truth}`.
#[wasm_bindgen(js_name = simulateImu, unchecked_return_type = "ImuSample")]
pub fn simulate_imu(seed: u32) -> Result<JsValue, JsValue> {
    let sample = experiment::imu_sample(u64::from(seed));
    let out = to_js(&sample)?;
    set(&out, "bytes", &Uint8Array::from(sample.bytes.as_slice()))?;
    Ok(out)
}

/// Both sensors over the records (`acc`, `gyro`: x of each record, then y, then z, as
/// `imuSeries` gives them), the still intervals (`start, end` pairs) shaded.
#[wasm_bindgen(js_name = drawStillSeries)]
pub fn draw_still_series(
    canvas: web_sys::HtmlCanvasElement,
    index: &[f64],
    acc: &[f64],
    gyro: &[f64],
    intervals: &[f64],
    lang: &str,
    pixel_ratio: f64,
) -> Result<(), JsValue> {
    let n = index.len();
    fn rows(v: &[f64], n: usize) -> [&[f64]; 3] {
        [0, 1, 2].map(|k| v.get(k * n..(k + 1) * n).unwrap_or_default())
    }
    let fig = StillSeries { index, acc: rows(acc, n), gyro: rows(gyro, n), intervals };
    draw(canvas, pixel_ratio, |area| imucal_plot::draw_still_series(area, &fig, Lang::from_tag(lang)))
}

/// The angle left after each turn (°), at the fit's start and after it.
#[wasm_bindgen(js_name = drawTurnAngles)]
pub fn draw_turn_angles(
    canvas: web_sys::HtmlCanvasElement,
    before: &[f64],
    after: &[f64],
    lang: &str,
    pixel_ratio: f64,
) -> Result<(), JsValue> {
    let fig = TurnAngles { before, after };
    draw(canvas, pixel_ratio, |area| imucal_plot::draw_turn_angles(area, &fig, Lang::from_tag(lang)))
}

/// The part of an `AxisNoise` its figure reads.
#[derive(Deserialize)]
struct AxisArg {
    curve: CurveArg,
    figures: FiguresArg,
}

#[derive(Deserialize)]
struct CurveArg {
    tau_s: Vec<f64>,
    deviation: Vec<f64>,
}

#[derive(Deserialize)]
struct FiguresArg {
    white: Option<f64>,
    bias_instability: Option<f64>,
    random_walk: Option<f64>,
}

/// The Allan deviation of each axis (`ImuNoise.gyro` or `.acc`), log-log, with its slopes.
#[wasm_bindgen(js_name = drawAllan)]
pub fn draw_allan(
    canvas: web_sys::HtmlCanvasElement,
    #[wasm_bindgen(unchecked_param_type = "AxisNoise[]")] axes: JsValue,
    lang: &str,
    pixel_ratio: f64,
) -> Result<(), JsValue> {
    let axes: Vec<AxisArg> = from_js(axes, "axes")?;
    let fig: Vec<AllanAxis<'_>> = axes
        .iter()
        .map(|a| {
            let f = &a.figures;
            AllanAxis {
                tau_s: &a.curve.tau_s,
                deviation: &a.curve.deviation,
                figures: [f.white, f.bias_instability, f.random_walk],
            }
        })
        .collect();
    draw(canvas, pixel_ratio, |area| imucal_plot::draw_allan(area, &fig, Lang::from_tag(lang)))
}
