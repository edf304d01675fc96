//! A real ArduPilot log (issue #20: "MAG 8 samples, a Fail"): the DataFlash test log of
//! pymavlink's own suite, a second of SITL at CMAC in 2017 (EKF2, two IMUs, three compasses),
//! copied to `fixtures/pymavlink/` (its README.md names the source).
//! `fixtures/gen_pymavlink_reference.py` writes what pymavlink's DFReader reads from it to
//! `pymavlink/reference.json`; the DataFlash reader must read the same (message counts,
//! columns, parameters, first and last times). Then what `calib info`, `calib fit flight` and
//! `calib fit mag` make of it: each answers, with a verdict or one of the core's own errors.
#![cfg(feature = "logs")]
#![allow(clippy::panic, clippy::unwrap_used)] // a failing test panics with its context

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

mod common;

use imucal::experiment::{self, FlightFileError};
use imucal::fit::Level;
use imucal::inflight::{FlightError, FlightOptions, Place, WmmError};
use imucal::io::dataflash;
use imucal::io::input;
use imucal::Bilingual;
use serde_json::{json, Map, Value};

const REFERENCE: &str = include_str!("fixtures/pymavlink/reference.json");

fn bytes() -> Vec<u8> {
    common::fixture("pymavlink/test.BIN")
}

fn reference() -> Value {
    serde_json::from_str(REFERENCE).expect("reference.json is JSON")
}

/// pymavlink's message counts, by type.
fn counts(r: &Value) -> Vec<(String, usize)> {
    let counts = r["counts"].as_object().expect("counts");
    counts.iter().map(|(t, n)| (t.clone(), n.as_u64().expect("a count") as usize)).collect()
}

#[test]
fn the_log_reads_as_pymavlink_reads_it() {
    let data = bytes();
    let log = dataflash::read(&data).expect("read");
    let r = reference();
    // The last message is cut off by the end of the file (64 KiB of a longer log); pymavlink
    // drops it too.
    assert!(log.cut && log.skipped == 0, "{} skipped, cut {}", log.skipped, log.cut);
    assert_eq!(log.counts(), counts(&r));
    for (name, columns) in r["columns"].as_object().expect("columns") {
        let format = log.formats.iter().flatten().find(|f| f.name == *name).expect("a FMT");
        assert_eq!(json!(format.labels), *columns, "{name}");
    }
    // Every name logged once, so our first value is pymavlink's last; the same float32.
    let parameters = log.parameters();
    assert_eq!(Value::from(parameters.len()), r["parameter_count"]);
    assert_eq!(r["parameter_count"], r["counts"]["PARM"]);
    let compass: Map<String, Value> = parameters
        .iter()
        .filter(|(k, _)| k.starts_with("COMPASS_"))
        .map(|(k, v)| (k.clone(), json!(v)))
        .collect();
    let want = r["parameters"].as_object().expect("parameters");
    assert_eq!(compass.keys().collect::<Vec<_>>(), want.keys().collect::<Vec<_>>());
    for (name, value) in want {
        let (ours, theirs) = (compass[name].as_f64().unwrap() as f32, value.as_f64().unwrap() as f32);
        assert_eq!(ours.to_bits(), theirs.to_bits(), "{name}: {ours} against pymavlink's {theirs}");
    }
    for (name, span) in r["time_us"].as_object().expect("time_us") {
        let stamps: Vec<u64> =
            log.named(name).filter_map(|(f, body)| f.number(body, "TimeUS")).map(|t| t as u64).collect();
        assert_eq!(json!([stamps.first(), stamps.last()]), *span, "{name}");
    }
    // EKF2's quaternion (NKQ1), no EKF3 (XKQ): the flight reads ATT.
    assert!(r["time_us"]["XKQ"].is_null() && r["time_us"]["NKQ1"].is_array());
}

#[test]
fn calib_info_reads_the_imu_and_names_the_logs_messages() {
    let r = reference();
    let loaded = input::load(&bytes()).expect("the accelerometer");
    let inspection = experiment::inspect_loaded(&loaded);
    let read = inspection.ulog.as_ref().expect("a DataFlash message");
    // IMU, and the second IMU as IMU2 (an older layout, no instance column).
    assert_eq!((read.topic.as_str(), read.instance, read.other_instances.as_slice()), ("IMU", 0, &[1u8][..]));
    assert_eq!(inspection.records, 45);
    assert_eq!(Value::from(inspection.records), r["counts"]["IMU"]);
    // 45 records in a second: fewer than a stream has, so shown as held points.
    assert_eq!(inspection.kind, "points");
    assert!((inspection.mean_norm - 9.93).abs() < 0.01, "{}", inspection.mean_norm);
    assert_eq!(read.topics, counts(&r), "the messages named: pymavlink's");
    let codes: Vec<&str> = inspection.warnings.iter().map(|n| n.code).collect();
    assert_eq!(codes, ["ulog.calibration", "dataflash.skipped"]);
}

#[test]
fn the_flight_compass_is_refused_with_the_models_epoch_then_too_few_samples() {
    let data = bytes();
    // The GPS dates the log 2017 (week 1973), before the World Magnetic Model's 2020.
    let e = experiment::calibrate_flight_file(&data, None, &FlightOptions::default()).expect_err("2017");
    assert_eq!(e.code(), "wmm.outside_epochs", "{e}");
    let epoch = FlightError::Field(WmmError::OutsideEpochs { year: 2017 });
    assert_eq!(e, FlightFileError::Flight(epoch));
    // Given a place and date the model covers: 8 MAG samples, far below the minimum of 50 (the
    // first, before BAT's first current, has no interference value either).
    let place = Place {
        latitude_deg: -35.363,
        longitude_deg: 149.165,
        height_m: 589.0,
        year: 2020,
        month: 1,
        day: 1,
    };
    let options = FlightOptions { place: Some(place), ..FlightOptions::default() };
    let e = experiment::calibrate_flight_file(&data, None, &options).expect_err("8 samples");
    assert_eq!(e.code(), "flight.too_few", "{e}");
    let too_few = FlightError::TooFewSamples { kept: 7, total: 8, without_attitude: 0, minimum: 50 };
    assert_eq!(e, FlightFileError::Flight(too_few));
}

#[test]
fn the_norm_fit_of_eight_samples_in_one_direction_fails_and_offers_no_parameters() {
    let r = reference();
    let (loaded, outcome) = common::mag_norm_fit(&bytes());
    let read = loaded.ulog.as_ref().expect("MAG");
    assert_eq!((read.topic.as_str(), read.other_instances.as_slice()), ("MAG", &[1u8, 2][..]));
    assert_eq!(Value::from(loaded.samples.len()), r["counts"]["MAG"]);
    assert_eq!(loaded.samples.len(), 8);
    let verdict = &outcome.report.verdict;
    assert_eq!((verdict.level, verdict.reason.code), (Level::Fail, "fit.undetermined"), "{verdict:?}");
    // The vehicle sat level: every sample on the face −z.
    let coverage = &outcome.report.coverage;
    assert_eq!(coverage.faces, [0, 0, 0, 0, 0, 8], "{coverage:?}");
    assert!(coverage.mean_direction > 0.9999, "{coverage:?}");
    // After a Fail: no PX4 parameters, and the reason instead.
    assert!(outcome.px4_params.is_empty());
    assert_eq!(outcome.px4_unwritable.as_ref().map(|n| n.code), Some("board.verdict_fail"));
    // The undone samples' mean norm is a field in gauss (the logged 0.590 with COMPASS_OFS's
    // 58–90 mG taken back off; pymavlink's MAG and COMPASS_* in numpy give 0.62931): no unit
    // warning from the degenerate fit's scale.
    let mean = outcome.mean_norm.expect("mean norm");
    assert!((mean - 0.6293).abs() < 5e-4, "{mean}");
    let codes: Vec<&str> = outcome.warnings.iter().map(|n| n.code).collect();
    assert_eq!(codes, ["dataflash.topic", "ulog.calibration", "dataflash.skipped", "check.too_few_poses"]);
}
