//! The live-capture module as JavaScript sees it, run in Node by wasm-bindgen-test
//! (`wasm-pack test --node crates/imucal-live-wasm`, in `make test-node`).
#![cfg(target_arch = "wasm32")]
#![allow(clippy::unwrap_used, clippy::panic)]

use imucal_live_wasm::LiveCapture;
use imucal_wasm::fit_acc;
use js_sys::{Array, Reflect};
use wasm_bindgen::JsValue;
use wasm_bindgen_test::wasm_bindgen_test;

fn get(v: &JsValue, path: &str) -> JsValue {
    path.split('.').fold(v.clone(), |v, key| match key.parse::<u32>() {
        Ok(i) => Reflect::get_u32(&v, i).unwrap(),
        Err(_) => Reflect::get(&v, &key.into()).unwrap(),
    })
}

fn num(v: &JsValue, path: &str) -> f64 {
    get(v, path).as_f64().unwrap_or_else(|| panic!("{path} is not a number"))
}

#[wasm_bindgen_test]
fn a_live_capture_of_a_replayed_session_captures_ten_points_in_any_chunking() {
    let (recording, _) = imucal::simulate::session_tlog(3, false).unwrap();
    let stream = imucal::io::tlog::serial_bytes(&imucal::io::tlog::decode(&recording));
    let mut whole = LiveCapture::new("acc").unwrap();
    let events = Array::from(&whole.push(&stream).unwrap());
    assert_eq!(get(&events.get(0), "source").as_string().unwrap(), "autopilot");
    let status = whole.status().unwrap();
    assert_eq!(Array::from(&get(&status, "points")).length(), 10);
    assert_eq!(get(&status, "done"), JsValue::TRUE);
    assert_eq!(get(&status, "stream.0").as_string().unwrap(), "HIGHRES_IMU");

    let mut pieces = LiveCapture::new("acc").unwrap();
    for chunk in stream.chunks(61) {
        pieces.push(chunk).unwrap();
    }
    assert_eq!(pieces.log().unwrap(), whole.log().unwrap());
    let log = whole.log().unwrap();
    // Byte for byte what `calib capture` writes from the recording.
    let summary = imucal::experiment::capture_recording(&recording, false).unwrap();
    assert_eq!(log, imucal::experiment::capture_bytes(&summary).unwrap());
    assert_eq!(&log[..8], b"MWLOGV01");
    // The log fits like the course's own file.
    let fitted = fit_acc(&log, JsValue::UNDEFINED, None).unwrap();
    assert_eq!(num(&fitted, "report.points"), 10.0);
    // The ground station speaks MAVLink 2 from system 255.
    let hb = whole.heartbeat();
    assert_eq!((hb[0], hb[5]), (0xFD, 255));
}

#[wasm_bindgen_test]
fn a_gyroscope_capture_counts_its_turns_and_is_calib_capture_s_table() {
    let (recording, _) = imucal::simulate::imu_session_tlog(2);
    let stream = imucal::io::tlog::serial_bytes(&imucal::io::tlog::decode(&recording));
    let mut cap = LiveCapture::new("gyro").unwrap();
    let events = Array::from(&cap.push(&stream).unwrap());
    let kinds: Vec<String> = events.iter().filter_map(|e| get(&e, "kind").as_string()).collect();
    assert_eq!(kinds.iter().filter(|k| *k == "turn_recorded").count(), 12);
    assert_eq!(kinds.last().map(String::as_str), Some("done"));
    let status = cap.status().unwrap();
    assert_eq!((num(&status, "gyro.turns"), num(&status, "captured")), (12.0, 12.0));
    assert_eq!(get(&status, "gyro.state.state").as_string().unwrap(), "done");
    let summary = imucal::experiment::capture_session(&recording, imucal::capture::Sensor::Gyro).unwrap();
    assert_eq!(cap.csv().into_bytes(), imucal::experiment::capture_bytes(&summary).unwrap());
    assert!(LiveCapture::new("gyroscope").is_err());
}
