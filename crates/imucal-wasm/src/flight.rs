//! The compass calibrated in flight (feature `logs`, in the `imucal_wasm_logs` build the
//! flight tab fetches): `calib fit flight`'s experiment, its per-point file and its figures.

use imucal::experiment::{self, FlightFigures};
use imucal::inflight::{FlightCalibration, FlightOptions, Place};
use imucal_bridge::{bilingual, from_js, to_js};
use imucal_plot::{FieldCurrent, FlightCoverage, FlightQuantity, FlightSeries, Lang};
use serde::{Deserialize, Serialize};
use ts_rs::TS;
use wasm_bindgen::prelude::*;

use crate::canvas::draw;

/// Samples the figures get: as many as a curve draws ([`imucal_plot::thin::MAX_CURVE`]), so
/// the reply is small and each scatter plot a short task on the main thread.
const FIGURE_POINTS: usize = imucal_plot::thin::MAX_CURVE;

/// What the page's fields ask: the place and date when the log has no fix, and the two
/// choices `calib fit flight` offers.
#[derive(Debug, Clone, Default, Deserialize, TS)]
#[serde(default)]
pub struct FlightArgs {
    pub place: Option<Place>,
    pub keep_orientation: bool,
    pub no_interference: bool,
    pub instance: Option<u8>,
}

/// `calibrateFlight`'s reply: `calib fit flight --json`'s object and the figures' data.
#[derive(Debug, Clone, Serialize, TS)]
pub struct FlightReply {
    pub result: FlightCalibration,
    pub figures: FlightFigures,
}

fn run(bytes: &[u8], args: JsValue) -> Result<(FlightCalibration, imucal::inflight::FlightData), JsValue> {
    let args: FlightArgs =
        if args.is_undefined() || args.is_null() { FlightArgs::default() } else { from_js(args, "args")? };
    let options = FlightOptions {
        place: args.place,
        keep_orientation: args.keep_orientation,
        no_interference: args.no_interference,
    };
    experiment::calibrate_flight_file(bytes, args.instance, &options).map_err(|e| bilingual(&e))
}

/// The flight log's compass against the World Magnetic Model.
#[wasm_bindgen(js_name = calibrateFlight, unchecked_return_type = "FlightReply")]
pub fn calibrate_flight(
    bytes: &[u8],
    #[wasm_bindgen(unchecked_param_type = "Partial<FlightArgs> | undefined")] args: JsValue,
) -> Result<JsValue, JsValue> {
    let (result, data) = run(bytes, args)?;
    let figures = experiment::flight_figures(&result, &data, FIGURE_POINTS);
    to_js(&FlightReply { result, figures })
}

/// Each sample's expected and calibrated field (`calib fit flight --per-point`'s file).
#[wasm_bindgen(js_name = flightPerPointCsv)]
pub fn flight_per_point_csv(
    bytes: &[u8],
    #[wasm_bindgen(unchecked_param_type = "Partial<FlightArgs> | undefined")] args: JsValue,
) -> Result<String, JsValue> {
    let (result, data) = run(bytes, args)?;
    Ok(experiment::flight_per_point_csv(&result, &data))
}

/// The field error (`quantity` `"field"`, mG) or the heading error (`"heading"`, °) over
/// time, with the log's calibration and after the fit.
#[wasm_bindgen(js_name = drawFlightSeries)]
pub fn draw_flight_series(
    canvas: web_sys::HtmlCanvasElement,
    t_s: &[f64],
    before: &[f64],
    after: &[f64],
    quantity: &str,
    lang: &str,
    pixel_ratio: f64,
) -> Result<(), JsValue> {
    let quantity = if quantity == "heading" { FlightQuantity::Heading } else { FlightQuantity::FieldError };
    let fig = FlightSeries { t_s, before, after, quantity };
    draw(canvas, pixel_ratio, |area| imucal_plot::draw_flight_series(area, &fig, Lang::from_tag(lang)))
}

/// `‖h‖` against the current (or the throttle), before and after, the model's intensity.
#[wasm_bindgen(js_name = drawFieldCurrent)]
#[allow(clippy::too_many_arguments)]
pub fn draw_field_current(
    canvas: web_sys::HtmlCanvasElement,
    interference: &[f64],
    before: &[f64],
    after: &[f64],
    expected: f64,
    throttle: bool,
    lang: &str,
    pixel_ratio: f64,
) -> Result<(), JsValue> {
    let fig = FieldCurrent { interference, throttle, before, after, expected };
    draw(canvas, pixel_ratio, |area| imucal_plot::draw_field_current(area, &fig, Lang::from_tag(lang)))
}

/// The expected field's direction in the body frame (azimuth, elevation in degrees).
#[wasm_bindgen(js_name = drawFlightCoverage)]
pub fn draw_flight_coverage(
    canvas: web_sys::HtmlCanvasElement,
    azimuth_deg: &[f64],
    elevation_deg: &[f64],
    lang: &str,
    pixel_ratio: f64,
) -> Result<(), JsValue> {
    let fig = FlightCoverage { azimuth_deg, elevation_deg };
    draw(canvas, pixel_ratio, |area| imucal_plot::draw_flight_coverage(area, &fig, Lang::from_tag(lang)))
}

/// A QGroundControl `.params` file of the flight's PX4 parameters: the rotation and the
/// compensation type as INT32 (PX4's types), the rest REAL32.
#[wasm_bindgen(js_name = flightParamsText)]
pub fn flight_params_text(names: Vec<String>, values: &[f64]) -> String {
    use imucal::io::params::{write_entries, MAV_PARAM_TYPE_INT32, MAV_PARAM_TYPE_REAL32};
    let kind = |n: &str| {
        if n.ends_with("_ROT") || n.ends_with("COMP_TYP") {
            MAV_PARAM_TYPE_INT32
        } else {
            MAV_PARAM_TYPE_REAL32
        }
    };
    write_entries(names.iter().zip(values).map(|(n, v)| (n.as_str(), *v, kind(n))))
}

/// ArduPilot's parameter file (NAME,VALUE) of the flight's ArduPilot parameters
/// (`calib fit flight --ardupilot`'s).
#[wasm_bindgen(js_name = flightArdupilotText)]
pub fn flight_ardupilot_text(names: Vec<String>, values: &[f64]) -> String {
    let params: Vec<(String, f64)> = names.into_iter().zip(values.iter().copied()).collect();
    imucal::ardupilot::param_file(&params)
}

/// `simulateFlight`'s reply: the simulated flight's ULog and its truth.
#[derive(Debug, Clone, Serialize, TS)]
pub struct SimulatedFlight {
    /// Set as a `Uint8Array` after serialising the rest (one copy, not one number each).
    #[ts(type = "Uint8Array")]
    #[serde(skip_serializing)]
    pub bytes: Vec<u8>,
    pub truth: imucal::simulate::FlightTruth,
}

/// The built-in flight of `seed` (`calib simulate flight`'s): `{bytes: Uint8Array, truth}`.
#[wasm_bindgen(js_name = simulateFlight, unchecked_return_type = "SimulatedFlight")]
pub fn simulate_flight(seed: u32) -> Result<JsValue, JsValue> {
    let (bytes, truth) = imucal::simulate::simulate_flight(u64::from(seed));
    let sample = SimulatedFlight { bytes, truth };
    let out = to_js(&sample)?;
    crate::set(&out, "bytes", &js_sys::Uint8Array::from(sample.bytes.as_slice()))?;
    Ok(out)
}
