//! The compass calibrated in flight against independent references: `fixtures/gen_flight.py`
//! writes a PX4 log with a known magnetometer (mounted yaw 90° while CAL_MAG0_ROT says 0,
//! offsets, soft iron, a current's interference, 2 mG of noise) and computes its answer with
//! pyulog, pygeomag (another WMM2025) and SciPy's MINPACK on the same vector cost, and an
//! ArduPilot DataFlash log of the same kind (mounted yaw 180° while COMPASS_ORIENT says 0, the
//! field logged through the log's own COMPASS_* calibration and motor compensation), read back
//! by pymavlink and fitted by MINPACK the same way. Then the flights that cannot be
//! calibrated, and the damaged ones that still can.
#![cfg(feature = "logs")]
#![allow(clippy::panic, clippy::unwrap_used)] // a failing test panics with its context

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

mod common;

use common::fixture;
use imucal::experiment::{calibrate_flight_file, flight_per_point_csv, flight_series, FlightFileError};
use imucal::fit::Level;
use imucal::inflight::vector::VectorFit;
use imucal::inflight::vector::{Stage, Variant};
use imucal::inflight::{calibrate_flight, calibrated, param_map, FlightError, FlightOptions, Mounting};
use imucal::io::flight::Autopilot;
use nalgebra::{Matrix3, Vector3};
use serde_json::Value;
use std::collections::BTreeMap;

const ANSWER: &str = include_str!("fixtures/flight-px4.json");
const ARDUPILOT_ANSWER: &str = include_str!("fixtures/flight-ardupilot.json");

fn answer() -> Value {
    serde_json::from_str(ANSWER).expect("flight-px4.json is JSON")
}

fn numbers(v: &Value) -> Vec<f64> {
    v.as_array().unwrap_or_else(|| panic!("{v}")).iter().map(|x| x.as_f64().expect("a number")).collect()
}

#[test]
fn the_flight_is_calibrated_as_scipy_calibrates_it_and_near_the_truth() {
    let a = answer();
    let (cal, data) =
        calibrate_flight_file(&fixture("flight-px4.ulg"), None, &FlightOptions::default()).unwrap();
    // pygeomag's WMM2025 at the same place and date, to 0.2 nT (the crate works in float32).
    for (ours, theirs) in cal.field.ned_gauss.iter().zip(numbers(&a["field_ned_gauss"])) {
        assert!((ours - theirs).abs() < 2e-6, "{ours} {theirs}");
    }
    assert_eq!((cal.place.year, cal.place.month, cal.place.day), (2025, 6, 1));
    assert_eq!(cal.samples_used, a["samples"].as_u64().unwrap() as usize);
    assert!((cal.checks.coverage - a["coverage"].as_f64().unwrap()).abs() < 1e-12);
    // The mounting: found, confident, named.
    let o = &cal.orientation;
    assert_eq!((o.configured, o.best, o.used), (0, 2, 2), "{o:?}");
    assert!(o.confident);
    assert!(cal.notes.iter().any(|n| n.code == "flight.orientation_wrong"));
    // The proposed fit is SciPy's, parameter for parameter.
    let fit = &cal.fits[cal.proposed];
    assert_eq!(fit.variant, Variant { stage: Stage::SoftIron, interference: true });
    let scipy = &a["scipy_soft_iron_current"];
    let names: Vec<&str> = scipy["names"].as_array().unwrap().iter().map(|n| n.as_str().unwrap()).collect();
    assert_eq!(fit.param_names, names);
    scipy_and_truth_agree(fit, &a);
    // The checks: the heading is right after and wrong before (the mounting was wrong).
    assert!(cal.checks.heading_rms_after_deg < 2.0 && cal.checks.heading_rms_before_deg > 45.0);
    assert!(cal.checks.interference_correlation.unwrap() > 0.9);
    assert_eq!(cal.verdict.level, Level::Warn, "{:?}", cal.verdict);
    assert_eq!(cal.verdict.reason.code, "flight.low_coverage");
    let px4: std::collections::BTreeMap<_, _> = cal.px4_params.iter().cloned().collect();
    assert_eq!(px4["CAL_MAG0_ROT"], 2.0);
    assert_eq!(px4["CAL_MAG_COMP_TYP"], 2.0);
    // The per-point file: a header and one row per sample.
    let csv = flight_per_point_csv(&cal, &data);
    assert_eq!(csv.lines().count(), 1 + cal.samples_used);
    assert!(csv.starts_with("time_s,expected_x"));
}

/// The fit is SciPy's parameter for parameter (to 1e-7), its RMS SciPy's, and every parameter
/// within 4σ of the truth the generator flew.
fn scipy_and_truth_agree(fit: &VectorFit, a: &Value) {
    let scipy = &a["scipy_soft_iron_current"];
    let names: Vec<&str> = scipy["names"].as_array().unwrap().iter().map(|n| n.as_str().unwrap()).collect();
    assert_eq!(fit.param_names, names);
    for ((ours, theirs), name) in fit.params.iter().zip(numbers(&scipy["params"])).zip(&names) {
        assert!((ours - theirs).abs() < 1e-7, "{name}: {ours} against SciPy's {theirs}");
    }
    assert!((fit.rms_gauss - scipy["rms_gauss"].as_f64().unwrap()).abs() < 1e-8);
    let truth = &a["truth"];
    let m = &truth["M"];
    let true_params = [
        numbers(&truth["b"]),
        vec![m[0][0].as_f64().unwrap(), m[1][1].as_f64().unwrap(), m[2][2].as_f64().unwrap()],
        vec![m[0][1].as_f64().unwrap(), m[0][2].as_f64().unwrap(), m[1][2].as_f64().unwrap()],
        numbers(&truth["c"]),
    ]
    .concat();
    for (k, t) in true_params.iter().enumerate() {
        let sigma = fit.sigma[k].unwrap();
        assert!(
            (fit.params[k] - t).abs() < 4.0 * sigma,
            "{}: {} ± {sigma} against {t}",
            names[k],
            fit.params[k]
        );
    }
}

/// What ArduPilot makes of a raw sample `m` (sensor frame, gauss) with `p`, as
/// AP_Compass_Backend does it: `rotate_field` (COMPASS_ORIENT, an external compass), then
/// `correct_field` (milligauss): `+= OFS`, `*= SCALE`, the DIA/ODI matrix, `+= MOT · current`
/// (COMPASS_MOTCT 2).
fn ardupilot_apply(p: &BTreeMap<String, f64>, m: Vector3<f64>, amps: f64) -> Vector3<f64> {
    let v = |n: &str| p[&format!("COMPASS_{n}")];
    assert_eq!(v("MOTCT"), 2.0);
    let rotation = Mounting::of(Autopilot::ArduPilot, v("ORIENT") as u8).unwrap().matrix();
    let [ox, oy, oz] = ["OFS_X", "OFS_Y", "OFS_Z"].map(v);
    let [dx, dy, dz, ex, ey, ez] = ["DIA_X", "DIA_Y", "DIA_Z", "ODI_X", "ODI_Y", "ODI_Z"].map(v);
    let ellipse = Matrix3::new(dx, ex, ey, ex, dy, ez, ey, ez, dz);
    let corrected = ellipse * ((rotation * m * 1000.0 + Vector3::new(ox, oy, oz)) * v("SCALE"));
    (corrected + Vector3::new(v("MOT_X"), v("MOT_Y"), v("MOT_Z")) * amps) / 1000.0
}

#[test]
fn the_ardupilot_flight_is_undone_and_calibrated_as_scipy_does_it() {
    let a: Value = serde_json::from_str(ARDUPILOT_ANSWER).expect("flight-ardupilot.json is JSON");
    let bytes = fixture("flight-ardupilot.bin");
    let (cal, data) = calibrate_flight_file(&bytes, None, &FlightOptions::default()).unwrap();
    assert_eq!((cal.autopilot.as_str(), cal.topic.as_str(), cal.instance), ("ardupilot", "MAG", 0));
    assert_eq!(cal.attitude_source, "ATT");
    // The fixes' place and GPS week and time of week give pygeomag's field and the date.
    let date: Vec<u64> = a["date"].as_array().unwrap().iter().map(|v| v.as_u64().unwrap()).collect();
    assert_eq!(date, [u64::from(cal.place.year), u64::from(cal.place.month), u64::from(cal.place.day)]);
    let place = numbers(&a["place"]);
    assert!(
        (cal.place.latitude_deg - place[0]).abs() < 1e-9 && (cal.place.longitude_deg - place[1]).abs() < 1e-9
    );
    assert!((cal.place.height_m - place[2]).abs() < 1e-9);
    for (ours, theirs) in cal.field.ned_gauss.iter().zip(numbers(&a["field_ned_gauss"])) {
        assert!((ours - theirs).abs() < 2e-6, "{ours} {theirs}");
    }
    assert_eq!(cal.samples_used, a["samples"].as_u64().unwrap() as usize);
    assert!((cal.checks.coverage - a["coverage"].as_f64().unwrap()).abs() < 1e-12);
    assert_eq!(cal.interference_source.as_deref(), Some("BAT.Curr"));
    // The mounting, in ArduPilot's table: yaw 180° where COMPASS_ORIENT said none.
    let o = &cal.orientation;
    assert_eq!((o.configured, o.best, o.used), (0, 4, 4), "{o:?}");
    assert!(o.confident);
    assert!(cal.notes.iter().any(|n| n.code == "flight.orientation_wrong"));
    let fit = &cal.fits[cal.proposed];
    assert_eq!(fit.variant, Variant { stage: Stage::SoftIron, interference: true });
    scipy_and_truth_agree(fit, &a);
    assert!(cal.checks.heading_rms_after_deg < 2.0 && cal.checks.heading_rms_before_deg > 90.0);
    assert_ne!(cal.verdict.level, Level::Fail, "{:?}", cal.verdict);
    // The parameters, set on the board, give the fit's calibrated field from the raw one.
    let ap = param_map(&cal.ardupilot_params);
    assert_eq!((ap["COMPASS_ORIENT"], ap["COMPASS_MOTCT"]), (4.0, 2.0));
    let expected = calibrated(&data, fit);
    let aligned = &data.aligned;
    for ((m, u), h) in aligned.raw.iter().zip(&aligned.interference).zip(&expected) {
        let board = ardupilot_apply(&ap, *m, *u);
        assert!((board - h).norm() < 1e-12, "{board} against {h}");
    }
}

#[test]
fn kept_mounting_and_no_interference_are_the_users_choice() {
    let options = FlightOptions { keep_orientation: true, no_interference: true, ..FlightOptions::default() };
    let (cal, _) = calibrate_flight_file(&fixture("flight-px4.ulg"), None, &options).unwrap();
    assert_eq!((cal.orientation.best, cal.orientation.used), (2, 0));
    assert_eq!(cal.fits.len(), 4);
    assert!(cal.fits.iter().all(|f| !f.variant.interference));
    // Under the wrong mounting no fit is good.
    assert!(cal.checks.rms_after_gauss > 0.05);
}

#[test]
fn logs_without_attitude_or_that_are_not_flight_logs_say_why() {
    let err = |bytes: &[u8]| calibrate_flight_file(bytes, None, &FlightOptions::default()).unwrap_err();
    assert_eq!(
        err(&fixture("ulog-mag-only.ulg")),
        FlightFileError::Flight(FlightError::NoAttitude { topic: "vehicle_attitude".into() })
    );
    assert_eq!(err(&fixture("mwlog-timestamped-double-2fields.bin")), FlightFileError::NotFlightLog);
    assert!(matches!(err(b""), FlightFileError::Empty(_)));
    assert!(matches!(err(&fixture("ulog-cut.ulg")), FlightFileError::Flight(FlightError::NoAttitude { .. })));
}

#[test]
fn a_lost_fix_attitude_gaps_a_time_jump_and_a_slow_magnetometer_still_calibrate() {
    let bytes = fixture("flight-px4.ulg");
    let options = FlightOptions::default();
    let base = flight_series(&bytes, None).unwrap();

    // The fix lost after 10 s: the place is the median of the fixes there were.
    let mut s = base.clone();
    s.fixes.retain(|f| f.t_us < 11_000_000);
    let (cal, _) = calibrate_flight(&s, &options).unwrap();
    assert!((cal.place.latitude_deg - 63.43).abs() < 1e-6);

    // Ten seconds without attitude: those samples are left out, and said so.
    let mut s = base.clone();
    let keep: Vec<bool> = s.attitude_t_us.iter().map(|&t| !(20_000_000..30_000_000).contains(&t)).collect();
    let mut k = keep.iter();
    s.attitude_t_us.retain(|_| *k.next().unwrap());
    let mut k = keep.iter();
    s.attitude_q.retain(|_| *k.next().unwrap());
    let (cal, _) = calibrate_flight(&s, &options).unwrap();
    assert!(cal.samples_used < cal.samples_total - 150, "{}", cal.samples_used);
    assert!(cal.notes.iter().any(|n| n.code == "flight.left_out"));
    assert_eq!(cal.orientation.used, 2);

    // The magnetometer's clock jumps back 5 s halfway: each sample still meets its attitude.
    let mut s = base.clone();
    let stamps = s.mag.samples.timestamps_us.as_mut().unwrap();
    let half = stamps.len() / 2;
    for t in &mut stamps[half..] {
        *t -= 5_000_000;
    }
    let (cal, _) = calibrate_flight(&s, &options).unwrap();
    assert_eq!(cal.samples_used, cal.samples_total);

    // 1 Hz (SDLOG_PROFILE's default rate): 60 samples, still the mounting, fewer fits usable.
    let mut s = base.clone();
    let mag = &mut s.mag.samples;
    let keep: Vec<usize> = (0..mag.len()).step_by(20).collect();
    mag.values = keep.iter().flat_map(|&k| mag.values[3 * k..3 * k + 3].to_vec()).collect();
    let stamps: Vec<u64> = keep.iter().map(|&k| mag.timestamps_us.as_ref().unwrap()[k]).collect();
    mag.timestamps_us = Some(stamps);
    let (cal, _) = calibrate_flight(&s, &options).unwrap();
    assert_eq!(cal.samples_used, 60);
    assert_eq!(cal.orientation.best, 2);

    // Fewer than 50 samples: refused with the counts.
    let mut s = base;
    let mag = &mut s.mag.samples;
    mag.values.truncate(3 * 40);
    mag.timestamps_us.as_mut().unwrap().truncate(40);
    let err = calibrate_flight(&s, &options).unwrap_err();
    assert_eq!(err, FlightError::TooFewSamples { kept: 40, total: 40, without_attitude: 0, minimum: 50 });
}
