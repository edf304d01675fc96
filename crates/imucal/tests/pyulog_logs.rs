//! Real PX4 logs (issue #20): the five of pyulog's own test suite, from early ULog (the compass
//! inside sensor_combined) to 1.15 in development, copied to `fixtures/pyulog/` (its README.md
//! names the source). `fixtures/gen_pyulog_reference.py` writes what pyulog 1.3 reads from
//! them to `pyulog/reference.json`; the ULog reader must read the same (topic instances,
//! message counts, field names, first and last timestamps, parameters, dropouts, info). Then
//! what `calib info`, `calib fit flight` and `calib fit mag` make of them: each log is
//! answered, with a verdict or one of the core's own errors, and no board parameters after a
//! Fail.
#![cfg(feature = "logs")]
#![allow(clippy::panic, clippy::unwrap_used)] // a failing test panics with its context

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

mod common;

use std::collections::BTreeMap;

use imucal::experiment::{self, FlightFileError};
use imucal::fit::Level;
use imucal::inflight::FlightOptions;
use imucal::io::input;
use imucal::io::ulog::{self, Scalar, Sensor, TopicChoice, UlogError};
use imucal::Bilingual;
use serde_json::{json, Value};

const REFERENCE: &str = include_str!("fixtures/pyulog/reference.json");

const LOGS: [&str; 5] = [
    "sample.ulg",
    "sample_appended_multiple.ulg",
    "sample_log_small.ulg",
    "sample_logging_tagged_and_default_params.ulg",
    "sample_px4_events.ulg",
];

fn bytes(file: &str) -> Vec<u8> {
    common::fixture(&format!("pyulog/{file}"))
}

fn reference(file: &str) -> Value {
    let all: Value = serde_json::from_str(REFERENCE).expect("reference.json is JSON");
    assert!(all[file].is_object(), "{file} is not in reference.json");
    all[file].clone()
}

/// pyulog's datasets (`r`): (name, multi_id, messages).
fn datasets(r: &Value) -> Vec<(String, u8, usize)> {
    r["datasets"]
        .as_array()
        .expect("datasets")
        .iter()
        .map(|d| {
            let count = |key: &str| d[key].as_u64().unwrap_or_else(|| panic!("{key}: {d}"));
            (
                d["name"].as_str().expect("name").to_string(),
                count("multi_id") as u8,
                count("messages") as usize,
            )
        })
        .collect()
}

/// What our reader reads from `file`, compared with pyulog's reading.
fn reads_as_pyulog(file: &str) {
    let data = bytes(file);
    let mut log = ulog::read(&data).unwrap_or_else(|e| panic!("{file}: {e}"));
    let r = reference(file);
    assert_eq!(Value::from(log.start_us), r["start_timestamp"], "{file}: start");
    assert!(log.warnings.is_empty(), "{file}: {:?}", log.warnings);

    // The same topic instances with data, each with pyulog's message count, field names in
    // order, and first and last timestamp.
    let with_data: Vec<(String, u8, usize)> = log
        .subscriptions
        .iter()
        .enumerate()
        .filter(|(_, s)| !s.messages.is_empty())
        .map(|(k, s)| (s.name.clone(), s.multi_id, k))
        .collect();
    let mut ours = Vec::new();
    for (name, multi_id, k) in with_data {
        let leaves = log.leaves(&name).unwrap_or_else(|e| panic!("{file}: {name}: {e}"));
        let stamp = leaves.iter().find(|l| l.name == "timestamp").expect("timestamp");
        assert_eq!(stamp.scalar, Scalar::U64, "{file}: {name}");
        let messages = &log.subscriptions[k].messages;
        let at = |m: Option<&&[u8]>| m.and_then(|m| Scalar::read_u64(m, stamp.offset));
        ours.push(json!({
            "name": name, "multi_id": multi_id, "messages": messages.len(),
            "fields": leaves.iter().map(|l| l.name.as_str()).collect::<Vec<_>>(),
            "first_timestamp": at(messages.first()), "last_timestamp": at(messages.last()),
        }));
    }
    let mut theirs = r["datasets"].as_array().expect("datasets").clone();
    let key = |d: &Value| (d["name"].as_str().unwrap_or("").to_string(), d["multi_id"].as_u64());
    ours.sort_by_key(key);
    theirs.sort_by_key(key);
    assert_eq!(ours.len(), theirs.len(), "{file}: datasets");
    for (o, t) in ours.iter().zip(&theirs) {
        assert_eq!(o, t, "{file}: dataset");
    }

    // The initial parameters: as many, and the sensor ones with pyulog's values.
    assert_eq!(Value::from(log.parameters.len()), r["parameter_count"], "{file}: parameter count");
    let sensor: BTreeMap<&String, &f64> = log
        .parameters
        .iter()
        .filter(|(k, _)| ["CAL_ACC", "CAL_MAG", "SENS_BOARD_ROT"].iter().any(|p| k.starts_with(p)))
        .collect();
    let want = r["parameters"].as_object().expect("parameters");
    assert_eq!(sensor.len(), want.len(), "{file}: sensor parameters");
    for (name, value) in want {
        assert_eq!(log.parameters.get(name).copied(), value.as_f64(), "{file}: {name}");
    }
    assert_eq!(Value::from(log.changed_parameters.len()), r["changed_parameters"], "{file}: changes");

    let total_ms: u64 = log.dropouts.iter().map(|d| u64::from(d.duration_ms)).sum();
    assert_eq!(Value::from(log.dropouts.len()), r["dropouts"]["count"], "{file}: dropouts");
    assert_eq!(Value::from(total_ms), r["dropouts"]["total_ms"], "{file}: dropout time");

    // INFO: the same keys, each value as pyulog has it (its integers as our f64).
    let info = log.info().expect("info");
    let want = r["info"].as_object().expect("info");
    assert_eq!(info.keys().collect::<Vec<_>>(), want.keys().collect::<Vec<_>>(), "{file}: info keys");
    for (key, value) in want {
        let ours = serde_json::to_value(&info[key]).expect("serialised");
        let same = ours == *value || (value.is_number() && ours.as_f64() == value.as_f64());
        assert!(same, "{file}: info {key}: {ours} against pyulog's {value}");
    }
    let multiple: Vec<String> = log.info_multiple().expect("info_multiple").into_keys().collect();
    assert_eq!(Value::from(multiple), r["info_multiple"], "{file}: info_multiple keys");
    let lines = log.logging().expect("logging");
    let tagged = lines.iter().filter(|l| l.tag.is_some()).count();
    assert_eq!(Value::from(lines.len() - tagged), r["logged_messages"]["plain"], "{file}: logging");
    assert_eq!(Value::from(tagged), r["logged_messages"]["tagged"], "{file}: tagged logging");
}

#[test]
fn every_log_reads_as_pyulog_reads_it() {
    for file in LOGS {
        reads_as_pyulog(file);
    }
    // The firmware they come from, as the logs name it.
    let hardware: Vec<Value> = LOGS.iter().map(|f| reference(f)["info"]["ver_hw"].clone()).collect();
    assert_eq!(
        hardware,
        ["AUAV_X21", "PX4FMU_V4PRO", "CUBEPILOT_CUBEORANGE", "PX4_SITL", "PX4_SITL"].map(Value::from)
    );
}

/// What `calib info` shows of `file` (its core: the default topic, the magnetometer's when
/// the log has no accelerometer topic, then the inspection).
fn inspect(file: &str) -> experiment::Inspection {
    let data = bytes(file);
    let mut loaded = input::load_with(&data, &TopicChoice::default());
    if matches!(loaded, Err(input::LoadError::Ulog(UlogError::TopicMissing { .. }))) {
        let mag = TopicChoice { sensor: Sensor::Mag, ..TopicChoice::default() };
        loaded = input::load_with(&data, &mag).or(loaded);
    }
    experiment::inspect_loaded(&loaded.unwrap_or_else(|e| panic!("{file}: {e}")))
}

#[test]
fn calib_info_reads_every_log_and_names_its_topics() {
    for file in LOGS {
        let r = reference(file);
        let inspection = inspect(file);
        let read = inspection.ulog.as_ref().expect("a ULog's topic");
        // Every log has sensor_combined: the accelerometer's default when no raw sensor_accel
        // was logged at 5 Hz or more.
        assert_eq!(
            (read.topic.as_str(), read.instance, read.calibrated),
            ("sensor_combined", 0, true),
            "{file}"
        );
        let combined = datasets(&r).into_iter().find(|d| d.0 == "sensor_combined").expect("sensor_combined");
        assert_eq!(inspection.records, combined.2, "{file}");
        assert_eq!(inspection.kind, "stream", "{file}");
        // The topics named: pyulog's, their counts summed over instances.
        let mut topics: BTreeMap<String, usize> = BTreeMap::new();
        for (name, _, n) in datasets(&r) {
            *topics.entry(name).or_default() += n;
        }
        assert_eq!(read.topics, topics.into_iter().collect::<Vec<_>>(), "{file}: topics");
        let codes: Vec<&str> = inspection.warnings.iter().map(|n| n.code).collect();
        assert!(codes.contains(&"ulog.calibration"), "{file}: {codes:?}");
        let dropouts = r["dropouts"]["count"].as_u64().unwrap() as usize;
        assert_eq!(read.dropouts, dropouts, "{file}");
        assert_eq!(codes.contains(&"ulog.dropouts"), dropouts > 0, "{file}: {codes:?}");
    }
}

/// What `calib fit flight` should answer for each log.
#[derive(Clone, Copy)]
enum Flight {
    /// One of the core's errors, by code.
    Refused(&'static str),
    /// A result: its magnetometer topic, its verdict and the verdict's reason.
    Answered(&'static str, Level, &'static str),
}

#[test]
fn the_flight_compass_answers_every_log() {
    use Flight::{Answered, Refused};
    let expected = [
        // Early ULog (no ver_sw_release, and 1.6's): the compass only inside sensor_combined
        // (magnetometer_ga), no sensor_mag nor vehicle_magnetometer; no GPS either.
        ("sample.ulg", Refused("ulog.topic_missing")),
        ("sample_appended_multiple.ulg", Refused("ulog.topic_missing")),
        // PX4 1.11 on a Cube Orange with a GPS fix: 20 minutes with the attitude hardly
        // changing (roll 1°, pitch 0°, yaw within 12°), so the expected field covers one spot
        // of the sphere.
        ("sample_log_small.ulg", Answered("vehicle_magnetometer", Level::Fail, "flight.no_coverage")),
        // SITL (releases 1.13 and 1.15 in development) with a simulated fix: 11 s landed and
        // level, and a 31 s hop to 2 m (roll and pitch within 1°, yaw within 2°); the same.
        (
            "sample_logging_tagged_and_default_params.ulg",
            Answered("vehicle_magnetometer", Level::Fail, "flight.no_coverage"),
        ),
        ("sample_px4_events.ulg", Answered("vehicle_magnetometer", Level::Fail, "flight.no_coverage")),
    ];
    assert_eq!(expected.map(|e| e.0), LOGS);
    for (file, want) in expected {
        let answer = experiment::calibrate_flight_file(&bytes(file), None, &FlightOptions::default());
        match (want, answer) {
            (Refused(code), Err(e)) => {
                assert_eq!(e.code(), code, "{file}: {e}");
                // The error names what the log has instead.
                assert!(
                    matches!(e, FlightFileError::Ulog(_)) && e.to_string().contains("sensor_combined"),
                    "{e}"
                );
            }
            (Answered(topic, level, reason), Ok((cal, _))) => {
                assert_eq!((cal.autopilot.as_str(), cal.topic.as_str()), ("px4", topic), "{file}");
                let n = datasets(&reference(file)).into_iter().find(|d| d.0 == topic).expect("topic").2;
                assert_eq!(cal.samples_total, n, "{file}");
                assert!(cal.samples_used > 0 && cal.samples_used <= n, "{file}");
                assert_eq!((cal.verdict.level, cal.verdict.reason.code), (level, reason), "{file}");
                if level == Level::Fail {
                    assert!(cal.px4_params.is_empty() && cal.ardupilot_params.is_empty(), "{file}");
                    assert!(cal.params_by_fit.is_empty(), "{file}");
                    assert_eq!(cal.withheld.as_ref().map(|n| n.code), Some(reason), "{file}");
                }
            }
            (_, Err(e)) => panic!("{file}: refused with {}: {e}", e.code()),
            (_, Ok((cal, _))) => panic!("{file}: answered {:?}", cal.verdict),
        }
    }
}

#[test]
fn the_norm_fit_of_a_log_covering_one_face_fails_and_offers_no_parameters() {
    // Issue #20's first example: vehicle_magnetometer (319 samples; sensor_mag has 6, below
    // 5 Hz), every sample in one direction. PX4 1.11's topic has no device_id: its calibration is
    // the primary magnetometer's (CAL_MAG_PRIME = CAL_MAG1_ID), not the disabled CAL_MAG0; its
    // samples are sensor_mag's of device 592905 (CAL_MAG1_ID), value for value (pyulog).
    let (loaded, outcome) = common::mag_norm_fit(&bytes("sample_log_small.ulg"));
    let read = loaded.ulog.as_ref().expect("ulog");
    assert_eq!((read.topic.as_str(), loaded.samples.len()), ("vehicle_magnetometer", 319));
    assert_eq!(read.calibration_instance, Some(1));
    let verdict = &outcome.report.verdict;
    assert_eq!((verdict.level, verdict.reason.code), (Level::Fail, "fit.undetermined"), "{verdict:?}");
    let coverage = &outcome.report.coverage;
    // Every sample points the same way (on the edge of two faces, so a few fall on a third).
    assert!(coverage.mean_direction > 0.9999, "{coverage:?}");
    assert_eq!(coverage.missing_faces.len(), 3);
    // After a Fail: no PX4 parameters, and the reason instead.
    assert!(outcome.px4_params.is_empty());
    assert_eq!(outcome.px4_unwritable.as_ref().map(|n| n.code), Some("board.verdict_fail"));
    // The undone samples' mean norm is a field in gauss (the calibrated 0.450 with CAL_MAG1's
    // offsets of up to 0.56 gauss back): no unit warning (a "µT" from the degenerate fit's
    // scale would be wrong).
    let mean = outcome.mean_norm.expect("mean norm");
    assert!((mean - 0.778).abs() < 5e-4, "{mean}");
    let codes: Vec<&str> = outcome.warnings.iter().map(|n| n.code).collect();
    assert!(
        !codes.iter().any(|c| c.starts_with("check.mag_units") || *c == "check.mag_looks_like_acc"),
        "{codes:?}"
    );
    // CAL_MAG1_ROT is 0 (an external compass, not turned): nothing is left not undone.
    assert_eq!(&codes[..3], ["ulog.topic", "ulog.calibration", "ulog.dropouts"]);
    assert!(!codes.contains(&"ulog.not_undone"), "{codes:?}");
}
