//! The live-capture module of the lab: the page's capture tab loads it when the tab is first
//! opened, so the first visit of the page does not fetch it (the lab's other module is
//! `imucal-wasm`). Each method is one delegation to `imucal::capture::LiveSession`; messages
//! and errors are Notes, as in `imucal-wasm`'s docs.
//!
//! # `new LiveCapture("acc" | "mag")`
//! `push(bytes) → LiveEvent[]` (`{source: "autopilot", sysid, compid, autopilot}`, `{source:
//! "stream", name, calibration}`, `{source: "acc" | "mag", kind, …}`), `heartbeat()` and
//! `requestStream(hz)` → Uint8Array to send, `redo(index) → FeaturePoint | null`, `status() →
//! {sensor, stream: [name, calibration] | null, autopilot: [sysid, compid] | null, samples,
//! rate_hz, link, state, points: [{index, value}], faces, mag_samples: Vec3[], latest_acc,
//! done}`, `log() → Uint8Array` (the `.bin`, byte for byte what `calib capture` writes),
//! `csv() → string`.

use imucal_bridge::{bilingual, js_error, to_js};
use wasm_bindgen::prelude::*;

/// A live capture from a Pixhawk: the page pushes the serial port's bytes, sends what
/// `heartbeat` and `requestStream` return, and shows `status`. Replaying the same bytes
/// into a new session restores it (the page keeps them in IndexedDB).
#[wasm_bindgen]
#[derive(Debug)]
pub struct LiveCapture(imucal::capture::LiveSession);

#[wasm_bindgen]
impl LiveCapture {
    /// A session for `"acc"` (10 poses) or `"mag"` (6 faces).
    #[wasm_bindgen(constructor)]
    pub fn new(sensor: &str) -> Result<LiveCapture, JsValue> {
        let sensor = match sensor {
            "acc" => imucal::capture::Sensor::Acc,
            "mag" => imucal::capture::Sensor::Mag,
            _ => {
                let en = format!("unknown sensor {sensor:?}: choose \"acc\" or \"mag\"");
                let zh = format!("未知的传感器 {sensor:?}：请选择 \"acc\" 或 \"mag\"");
                return Err(js_error("live.unknown_sensor", &en, &zh));
            }
        };
        imucal::capture::LiveSession::new(sensor).map(LiveCapture).map_err(|e| bilingual(&e))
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
        self.0.log_bytes().map_err(|e| bilingual(&e))
    }

    /// The capture as CSV.
    pub fn csv(&self) -> String {
        imucal::io::csv::write(&self.0.log(), None)
    }
}
