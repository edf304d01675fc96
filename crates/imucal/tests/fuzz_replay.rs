//! Replays every file in `tests/fixtures/fuzz/` (fuzzer findings and hand-made hostile
//! inputs, see `gen_fuzz_fixtures.py` there) through every reader and the fit, as the fuzz
//! targets in `fuzz/` do; the named ones must also give their particular answer.
#![allow(clippy::unwrap_used, clippy::panic)]

// Every #[test] also runs in wasm32, under wasm-bindgen-test in Node (`make test-node`).
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

mod common;

use std::time::Duration;

use common::Stopwatch;
use imucal::fit::model::ModelKind;
use imucal::fit::{fit, FitOptions, Start};
use imucal::io::matfile::{self, MatError};
use imucal::io::ulog::{self, Sensor, TopicChoice, UlogError};
use imucal::io::{csv, dataflash, input, mwlog, params, tlog};
use imucal::mavlink::{decode_all, FrameDecoder};
use nalgebra::Vector3;

fn fixture(name: &str) -> Vec<u8> {
    common::fixture(&format!("fuzz/{name}"))
}

/// What each fuzz target does with its input (the fit target's decoding included).
fn every_target(bytes: &[u8]) {
    let _ = input::load(bytes);
    let _ = mwlog::read(bytes);
    if let Ok(file) = matfile::read(bytes) {
        for m in &file.matrices {
            let _ = m.to_samples();
        }
    }
    if let Ok(s) = csv::read(bytes) {
        let _ = csv::read(csv::write(&s, None).as_bytes());
    }
    if let Ok(set) = params::read(bytes) {
        let _ = params::read(params::write(&set).as_bytes());
    }
    let _ = tlog::read(bytes);
    let _ = tlog::decode(bytes);
    if let Ok(log) = dataflash::read(bytes) {
        let _ = log.parameters();
        for sensor in [Sensor::Acc, Sensor::Mag] {
            let _ = dataflash::sensor_samples(&log, sensor, None);
        }
    }
    #[cfg(feature = "logs")]
    flight_target(bytes);
    if let Ok(mut log) = ulog::read(bytes) {
        let _ = (log.info(), log.info_multiple(), log.default_parameters(), log.logging());
        for sensor in [Sensor::Acc, Sensor::Mag] {
            let _ = ulog::sensor_samples(&mut log, &TopicChoice { sensor, ..TopicChoice::default() });
        }
    }
    let (whole, _) = decode_all(bytes);
    for chunk in [1, 7, 64] {
        let mut d = FrameDecoder::new();
        let mut n = 0;
        for c in bytes.chunks(chunk) {
            d.push(c);
            while d.next_frame().is_some() {
                n += 1;
            }
        }
        d.finish();
        while d.next_frame().is_some() {
            n += 1;
        }
        assert_eq!(n, whole.len(), "chunks of {chunk} found other frames");
    }
    let points: Vec<Vector3<f64>> = bytes
        .chunks_exact(6)
        .take(48)
        .map(|c| {
            let v = |i: usize| f64::from(i16::from_le_bytes([c[i], c[i + 1]])) / 1000.0;
            Vector3::new(v(0), v(2), v(4))
        })
        .collect();
    for model in [ModelKind::Diag, ModelKind::Seed, ModelKind::Sym, ModelKind::Tri] {
        for start in [Start::Given, Start::ClosedForm] {
            let mut options = FitOptions::new(model, 9.8);
            options.start = start;
            options.lm.max_iterations = 60;
            if let Ok(r) = fit(&points, &options) {
                assert!(r.params.iter().all(|p| p.is_finite()), "{model:?}: {:?}", r.params);
            }
        }
    }
}

/// The flight target: the in-flight calibration with the log's fixes and with a place given,
/// and its per-point table.
#[cfg(feature = "logs")]
fn flight_target(bytes: &[u8]) {
    use imucal::experiment::{calibrate_flight_file, flight_per_point_csv};
    use imucal::inflight::{FlightOptions, Place};
    let place =
        Place { latitude_deg: 63.43, longitude_deg: 10.4, height_m: 50.0, year: 2025, month: 6, day: 1 };
    for place in [None, Some(place)] {
        let options = FlightOptions { place, ..FlightOptions::default() };
        if let Ok((cal, data)) = calibrate_flight_file(bytes, None, &options) {
            assert_eq!(flight_per_point_csv(&cal, &data).lines().count(), 1 + cal.samples_used);
        }
    }
}

#[test]
fn every_fuzz_fixture_is_answered_quickly() {
    let mut names = common::names_in(&common::fixtures_dir().join("fuzz"));
    names.retain(|n| !n.ends_with(".py"));
    assert!(names.len() >= 6, "{names:?}");
    for name in &names {
        let start = Stopwatch::start();
        every_target(&fixture(name));
        // Debug build, shared machine: generous, but a hang or a quadratic blow-up fails.
        assert!(start.elapsed() < Duration::from_secs(20), "{name} took {:?}", start.elapsed());
    }
}

#[test]
fn headers_claiming_huge_sizes_are_refused_not_allocated() {
    // 320 GB claimed, 16 bytes present: refused from the sizes alone.
    let e = matfile::read(&fixture("matfile-claims-320-gb.mat")).unwrap_err();
    assert!(matches!(e, MatError::Truncated { .. } | MatError::DataLength { .. }), "{e:?}");
    // A compressed element claiming 4 GiB: refused as cut short, with the bytes missing.
    let e = matfile::read(&fixture("matfile-compressed-claims-4-gib.mat")).unwrap_err();
    // The element would end at 128 + 8 + 0xFFFF_FFF0; on 32-bit targets (wasm32) that passes
    // usize::MAX, and the reader reports usize::MAX as the end.
    let end = usize::try_from(128u64 + 8 + 0xFFFF_FFF0).unwrap_or(usize::MAX);
    let missing = end - 247;
    assert_eq!(e, MatError::Truncated { offset: 128, needed: missing }, "{e:?}");
    let e = matfile::read(&fixture("matfile-inflated-dims-overflow.mat")).unwrap_err();
    assert!(matches!(e, MatError::DataLength { .. } | MatError::Truncated { .. }), "{e:?}");
    let log = mwlog::read(&fixture("mwlog-largest-record-no-body.bin")).unwrap();
    assert_eq!((log.header.fields, log.samples.len()), (255, 0));
    let (frames, stats) = decode_all(&fixture("mavlink-start-bytes-only.bin"));
    assert!(frames.is_empty());
    assert_eq!(stats.good_frames, 0);
    let read = tlog::read(&fixture("tlog-every-frame-claims-255.tlog"));
    assert!(read.frames.is_empty());
    // ULog: names that would flatten to gigabytes, and a format that contains itself.
    let bytes = fixture("ulog-names-flatten-to-gigabytes.ulg");
    let mut log = ulog::read(&bytes).unwrap();
    let e = ulog::sensor_samples(&mut log, &TopicChoice::default()).unwrap_err();
    assert_eq!(e, UlogError::FormatTooLarge { name: "w".into() });
    // A DataFlash IMU whose instance column says 255 (found by the dataflash target: the
    // parameters' name suffix overflowed).
    let df = fixture("dataflash-instance-255.bin");
    let log = dataflash::read(&df).unwrap();
    for sensor in [Sensor::Acc, Sensor::Mag] {
        let _ = dataflash::sensor_samples(&log, sensor, Some(255));
    }
    let e = ulog::read(&fixture("ulog-format-contains-itself.ulg")).unwrap_err();
    assert_eq!(e, UlogError::FormatTooLarge { name: "loop".into() });
}

#[cfg(feature = "logs")]
#[test]
fn a_gps_week_and_time_of_week_beyond_any_date_give_no_date() {
    use imucal::experiment::flight_series;
    // GWk typed uint32 and 4e9, GMS a double and 1e300: the UTC time overflowed u64. Such a
    // fix has no date; the place is still read.
    let series = flight_series(&fixture("flight-gps-week-overflows.bin"), None).unwrap();
    assert_eq!(series.fixes.len(), 2);
    assert!(series.fixes.iter().all(|f| f.utc_us.is_none()), "{:?}", series.fixes);
    assert!((series.fixes[0].latitude_deg - 63.43).abs() < 1e-9);
}
