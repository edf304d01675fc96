//! The DataFlash reader against pymavlink's DFReader: `fixtures/gen_dataflash.py` writes an
//! ArduPilot log with struct.pack and `dataflash-reference.json` with what pymavlink reads;
//! every message's fields, the message counts (garbage and an undefined type skipped, a cut
//! last message dropped), then the IMU and MAG samples undone with the log's own parameters
//! back to the generator's raw values.
#![allow(clippy::panic)] // a failing test panics with its context

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

mod common;

use common::fixture;
use imucal::experiment::Request;
use imucal::io::dataflash;
use imucal::io::input::{self, Format};
use imucal::io::ulog::{Sensor, TopicChoice};
use imucal::px4::{self, Undo};
use imucal::Bilingual;
use nalgebra::Vector3;
use serde_json::Value;

const REFERENCE: &str = include_str!("fixtures/dataflash-reference.json");

fn reference() -> Value {
    serde_json::from_str(REFERENCE).expect("dataflash-reference.json is JSON")
}

#[test]
fn every_message_reads_as_pymavlink_reads_it() {
    let bytes = fixture("dataflash-reference.bin");
    let log = dataflash::read(&bytes).expect("read");
    let r = reference();
    let counts: serde_json::Map<String, Value> =
        log.counts().into_iter().map(|(k, n)| (k, Value::from(n))).collect();
    assert_eq!(Value::Object(counts), r["counts"]);
    assert!(log.cut && log.skipped == 16, "{} skipped, cut {}", log.skipped, log.cut);
    for name in ["IMU", "IMU2", "MAG", "PARM", "ATT"] {
        let want = r["messages"][name].as_array().expect("messages");
        let ours: Vec<_> = log.named(name).collect();
        assert_eq!(ours.len(), want.len(), "{name}");
        for (k, ((f, body), w)) in ours.iter().zip(want).enumerate() {
            for (label, value) in w.as_object().expect("fields") {
                match value {
                    Value::String(text) => {
                        assert_eq!(f.text(body, label).as_deref(), Some(text.as_str()), "{name}[{k}].{label}")
                    }
                    v => assert_eq!(f.number(body, label), v.as_f64(), "{name}[{k}].{label}"),
                }
            }
        }
    }
    assert_eq!(log.parameters()["COMPASS_DIA_Y"], 1.04, "shown as the float32's shortest decimal");
}

#[test]
fn imu_and_mag_undone_with_the_logs_parameters_are_the_raw_values() {
    let bytes = fixture("dataflash-reference.bin");
    let r = reference();
    let loaded = input::load(&bytes).expect("acc");
    assert_eq!(loaded.format, Format::DataFlash);
    let read = loaded.ulog.as_ref().expect("topic");
    assert_eq!((read.topic.as_str(), read.instance, read.other_instances.as_slice()), ("IMU", 0, &[1u8][..]));
    assert_eq!(loaded.samples.fields, 6);
    assert!(loaded.warnings.iter().any(|n| n.code == "dataflash.skipped"));
    let (request, notes) = Request::default().with_file(&loaded).expect("INS_ACC*");
    assert_eq!(notes[0].code, "dataflash.topic");
    assert_eq!(request.undo, Undo::Px4);
    let cal = request.cal.acc.expect("CAL_ACC0_* from INS_ACC*");
    let raw = px4::undo_acc(&loaded.samples.vectors(0), &cal, request.undo);
    let want = r["raw_acc"].as_array().expect("raw_acc");
    assert_eq!(raw.len(), want.len(), "instance 0's IMU (the cut last message is instance 1's)");
    for (u, w) in raw.iter().zip(want) {
        let w: Vec<f64> = w.as_array().expect("xyz").iter().filter_map(Value::as_f64).collect();
        assert!((u - Vector3::new(w[0], w[1], w[2])).norm() < 1e-5, "{u} vs {w:?}");
    }
    let choice = TopicChoice { sensor: Sensor::Mag, ..TopicChoice::default() };
    let mag = input::load_with(&bytes, &choice).expect("mag");
    let (request, _) = Request::default().with_file(&mag).expect("COMPASS_*");
    let cal = request.cal.mag.expect("CAL_MAG0_*");
    assert!((cal.off[0] + 0.09).abs() < 1e-12, "−COMPASS_OFS_X in gauss");
    let raw = px4::undo_mag(&mag.samples.vectors(0), &cal, request.undo).expect("undo");
    let want = r["raw_mag"].as_array().expect("raw_mag");
    assert_eq!(raw.len(), want.len());
    for (u, w) in raw.iter().zip(want) {
        let w: Vec<f64> =
            w.as_array().expect("xyz").iter().filter_map(|v| v.as_f64()).map(|v| v / 1000.0).collect();
        // MAG holds the corrected field rounded to 1 mG: undone, within about 1 mG.
        assert!((u - Vector3::new(w[0], w[1], w[2])).norm() < 1.5e-3, "{u} vs {w:?}");
    }
    let e = input::load_with(
        &bytes,
        &TopicChoice { sensor: Sensor::Mag, instance: Some(4), ..TopicChoice::default() },
    )
    .expect_err("no MAG 4");
    assert_eq!(e.code(), "dataflash.instance_missing");
}
