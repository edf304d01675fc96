//! The live-capture module of the lab: the page's capture tab loads it when the tab is first
//! opened, so the first visit of the page does not fetch it (the lab's other module is
//! `imucal-wasm`). Each method is one delegation to `imucal::capture::LiveSession`; messages
//! and errors are Notes, as in `imucal-wasm`. What the methods return is declared in
//! TypeScript from the Rust types (`types.d.ts`, in the `.d.ts` beside the module).
//!
//! The board's parameters are read in the same session; the time `nowMs` is any millisecond
//! clock and only decides when to ask again (call `poll` every 100 ms and after each `push`).

use imucal_bridge::{bilingual, js_error, to_js};
use wasm_bindgen::prelude::*;

#[wasm_bindgen(typescript_custom_section)]
const TYPES: &str = include_str!("types.d.ts");

/// A live capture from a Pixhawk: the page pushes the serial port's bytes, sends what
/// `heartbeat` and `requestStream` return, and shows `status`. Replaying the same bytes
/// into a new session restores it (the page keeps them in IndexedDB).
#[wasm_bindgen]
#[derive(Debug)]
pub struct LiveCapture(imucal::capture::LiveSession);

#[wasm_bindgen]
impl LiveCapture {
    /// A session for `"acc"` (10 poses), `"mag"` (6 faces) or `"gyro"` (the whole IMU: an
    /// initial still period, then turns between holds).
    #[wasm_bindgen(constructor)]
    pub fn new(sensor: &str) -> Result<LiveCapture, JsValue> {
        let sensor = match sensor {
            "acc" => imucal::capture::Sensor::Acc,
            "mag" => imucal::capture::Sensor::Mag,
            "gyro" => imucal::capture::Sensor::Gyro,
            _ => {
                let en = format!("unknown sensor {sensor:?}: choose \"acc\", \"mag\" or \"gyro\"");
                let zh = format!("未知的传感器 {sensor:?}：请选择 \"acc\"、\"mag\" 或 \"gyro\"");
                return Err(js_error("live.unknown_sensor", &en, &zh));
            }
        };
        imucal::capture::LiveSession::new(sensor).map(LiveCapture).map_err(|e| bilingual(&e))
    }

    /// Feeds received bytes; returns the events they caused.
    #[wasm_bindgen(unchecked_return_type = "LiveEvent[]")]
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
    #[wasm_bindgen(unchecked_return_type = "FeaturePoint | null")]
    pub fn redo(&mut self, index: usize) -> Result<JsValue, JsValue> {
        to_js(&self.0.redo(index))
    }

    /// Stream, link health, rate, points or face counts.
    #[wasm_bindgen(unchecked_return_type = "LiveStatus")]
    pub fn status(&self) -> Result<JsValue, JsValue> {
        to_js(&self.0.status())
    }

    /// The capture as the course logger's `.bin` (float32 MWLOGV01).
    pub fn log(&self) -> Result<Vec<u8>, JsValue> {
        self.0.log_bytes().map_err(|e| bilingual(&e))
    }

    /// The capture as CSV; a gyroscope capture as the whole-IMU tab's timed table.
    pub fn csv(&self) -> String {
        self.0.log_csv()
    }

    /// Bytes that start reading the board's parameters (empty before its HEARTBEAT: they
    /// go out with a later `poll`).
    #[wasm_bindgen(js_name = startParams)]
    pub fn start_params(&mut self, now_ms: f64) -> Vec<u8> {
        self.0.start_params(now_ms as u64)
    }

    /// Bytes to send now: parameter re-requests, the write's next PARAM_SET.
    pub fn poll(&mut self, now_ms: f64) -> Vec<u8> {
        self.0.poll(now_ms as u64)
    }

    /// Old → new for writing `values[i]` to `names[i]`: `[{name, old, new, param_type}]`.
    #[wasm_bindgen(js_name = writePlan, unchecked_return_type = "PlanRow[]")]
    pub fn write_plan(&self, names: Vec<String>, values: &[f64]) -> Result<JsValue, JsValue> {
        to_js(&self.0.write_plan(&pairs(names, values)).map_err(|e| bilingual(&e))?)
    }

    /// Starts writing them: the first PARAM_SET's bytes.
    #[wasm_bindgen(js_name = beginWrite)]
    pub fn begin_write(
        &mut self,
        names: Vec<String>,
        values: &[f64],
        now_ms: f64,
    ) -> Result<Vec<u8>, JsValue> {
        self.0.begin_write(&pairs(names, values), now_ms as u64).map_err(|e| bilingual(&e))
    }

    /// Ends a running write (the link closed).
    #[wasm_bindgen(js_name = stopWrite)]
    pub fn stop_write(&mut self) {
        self.0.stop_write()
    }

    /// Every parameter the board sent, as a QGroundControl `.params` file.
    #[wasm_bindgen(js_name = paramsText)]
    pub fn params_text(&self) -> String {
        self.0.params_text()
    }
}

/// What a live capture aims at, before any byte arrives: the course's poses, the six faces
/// with their directions, the points and samples per face wanted.
#[wasm_bindgen(unchecked_return_type = "LiveCourse")]
pub fn course() -> Result<JsValue, JsValue> {
    to_js(&imucal::capture::LiveCourse::default())
}

fn pairs(names: Vec<String>, values: &[f64]) -> Vec<(String, f64)> {
    names.into_iter().zip(values.iter().copied()).collect()
}

/// This module's declarations: every type its methods return.
pub fn declarations() -> imucal_bridge::types::Declarations {
    use imucal::capture::{FeaturePoint, LiveCourse, LiveEvent, LiveStatus, PlanRow};
    imucal_bridge::types::Declarations::default()
        .add::<LiveCourse>()
        .add::<LiveEvent>()
        .add::<FeaturePoint>()
        .add::<LiveStatus>()
        .add::<PlanRow>()
}

imucal_bridge::types_test!(declarations());
