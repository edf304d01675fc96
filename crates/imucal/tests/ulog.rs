//! The ULog reader against pyulog: `fixtures/gen_ulog.py` writes the `.ulg` files with
//! struct.pack and `ulog-reference.json` with what pyulog 1.3 reads from them; every dataset,
//! field name and value, parameter, dropout, info value and logged message must be the same.
//! Then the sensor topics as the lab reads them (instances, calibration, the logging rate).
#![allow(clippy::panic)] // a failing test panics with its context

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

mod common;

use common::fixture;
use imucal::experiment::{self, Request};
use imucal::io::input::{self, Format};
use imucal::io::ulog::{self, InfoValue, Scalar, Sensor, TopicChoice, UlogError, UlogWarning};
use imucal::px4::{self, AccCal, Undo};
use imucal::Bilingual;
use serde_json::Value;

const REFERENCE: &str = include_str!("fixtures/ulog-reference.json");

fn reference(file: &str) -> Value {
    let all: Value = serde_json::from_str(REFERENCE).expect("ulog-reference.json is JSON");
    all[file].clone()
}

fn number(v: &Value) -> f64 {
    match v {
        Value::Bool(b) => f64::from(u8::from(*b)),
        Value::Number(n) => n.as_f64().unwrap_or_else(|| panic!("{v}")),
        _ => panic!("not a number: {v}"),
    }
}

fn info_json(v: &InfoValue) -> Value {
    match v {
        InfoValue::Number(x) if x.fract() == 0.0 => Value::from(*x as i64),
        InfoValue::Number(x) => Value::from(*x),
        InfoValue::Text(t) => Value::from(t.as_str()),
        InfoValue::Bytes(b) => Value::from(b.clone()),
    }
}

/// Everything pyulog read from `file`, compared with our reading.
fn same_as_pyulog(file: &str) -> ulog::Ulog<'static> {
    let bytes: &'static [u8] = Box::leak(fixture(file).into_boxed_slice());
    let mut log = ulog::read(bytes).unwrap_or_else(|e| panic!("{file}: {e}"));
    let r = reference(file);
    assert_eq!(Value::from(log.start_us), r["start_timestamp"], "{file}: start");
    same_info(file, &log, &r);
    same_parameters(file, &log, &r);
    same_dropouts_and_logging(file, &log, &r);
    let datasets = r["datasets"].as_array().expect("datasets");
    for d in datasets {
        same_dataset(file, &mut log, d);
    }
    // What pyulog leaves out: sensor_accel instance 1 keeps its trailing padding, which
    // pyulog's size check refuses (the generator's docstring); the lab reads its 30 messages.
    let ours: Vec<(String, u8, usize)> = log
        .subscriptions
        .iter()
        .map(|s| (s.name.clone(), s.multi_id, s.messages.len()))
        .filter(|(_, _, n)| *n > 0)
        .collect();
    let extra: Vec<&(String, u8, usize)> = ours
        .iter()
        .filter(|(n, m, _)| {
            !datasets.iter().any(|d| d["name"] == n.as_str() && d["multi_id"] == u64::from(*m))
        })
        .collect();
    if file == "ulog-default-rate.ulg" {
        assert!(extra.is_empty(), "{extra:?}");
    } else {
        assert_eq!(extra, [&("sensor_accel".to_string(), 1, 30)], "{file}");
    }
    log
}

/// `INFO` and `INFO_MULTIPLE` as pyulog reads them (`r`).
fn same_info(file: &str, log: &ulog::Ulog<'_>, r: &Value) {
    let info: serde_json::Map<String, Value> =
        log.info().expect("info").iter().map(|(k, v)| (k.clone(), info_json(v))).collect();
    assert_eq!(Value::Object(info), r["info"], "{file}: info");
    let multiple: serde_json::Map<String, Value> = log
        .info_multiple()
        .expect("info_multiple")
        .iter()
        .map(|(k, lists)| {
            (
                k.clone(),
                Value::from(
                    lists
                        .iter()
                        .map(|l| Value::from(l.iter().map(info_json).collect::<Vec<_>>()))
                        .collect::<Vec<_>>(),
                ),
            )
        })
        .collect();
    assert_eq!(Value::Object(multiple), r["info_multiple"], "{file}: info_multiple");
}

/// The initial, changed and default parameters as pyulog reads them (`r`).
fn same_parameters(file: &str, log: &ulog::Ulog<'_>, r: &Value) {
    let initial = r["initial_parameters"].as_object().expect("parameters");
    assert_eq!(log.parameters.len(), initial.len(), "{file}: parameter count");
    for (name, value) in initial {
        assert_eq!(log.parameters.get(name).copied(), Some(number(value)), "{file}: {name}");
    }
    let changed: Vec<Value> = log
        .changed_parameters
        .iter()
        .map(|(t, n, v)| Value::from(vec![Value::from(*t), Value::from(n.as_str()), Value::from(*v)]))
        .collect();
    assert_eq!(Value::from(changed), r["changed_parameters"], "{file}: changed parameters");
    // pyulog keeps defaults per type bit: bit k of default_types adds the value to dict k.
    let mut defaults = serde_json::Map::new();
    for (bits, name, value) in &log.default_parameters().expect("defaults") {
        for k in (0..8).filter(|k| bits & (1 << k) != 0) {
            let entry = defaults.entry(k.to_string()).or_insert_with(|| Value::Object(Default::default()));
            entry.as_object_mut().expect("object").insert(name.clone(), Value::from(*value));
        }
    }
    assert_eq!(Value::Object(defaults), r["default_parameters"], "{file}: default parameters");
}

/// The dropouts and the logged messages, plain and tagged, as pyulog reads them (`r`).
fn same_dropouts_and_logging(file: &str, log: &ulog::Ulog<'_>, r: &Value) {
    let dropouts: Vec<Value> =
        log.dropouts.iter().map(|d| Value::from(vec![d.timestamp_us, u64::from(d.duration_ms)])).collect();
    assert_eq!(Value::from(dropouts), r["dropouts"], "{file}: dropouts");
    let lines = log.logging().expect("logging");
    let plain: Vec<Value> = lines
        .iter()
        .filter(|l| l.tag.is_none())
        .map(|l| {
            Value::from(vec![Value::from(l.level), Value::from(l.timestamp_us), Value::from(l.text.as_str())])
        })
        .collect();
    assert_eq!(Value::from(plain), r["logged_messages"], "{file}: logged messages");
    let mut tagged = serde_json::Map::new();
    for l in lines.iter().filter(|l| l.tag.is_some()) {
        let entry =
            tagged.entry(l.tag.unwrap_or(0).to_string()).or_insert_with(|| Value::from(Vec::<Value>::new()));
        if let Value::Array(a) = entry {
            a.push(Value::from(vec![
                Value::from(l.level),
                Value::from(l.timestamp_us),
                Value::from(l.text.as_str()),
            ]));
        }
    }
    assert_eq!(Value::Object(tagged), r["logged_messages_tagged"], "{file}: tagged messages");
}

/// One of pyulog's datasets (`d`: a topic instance): its field names and every value.
fn same_dataset(file: &str, log: &mut ulog::Ulog<'_>, d: &Value) {
    let name = d["name"].as_str().expect("name");
    let multi_id = d["multi_id"].as_u64().expect("multi_id") as u8;
    let leaves = log.leaves(name).unwrap_or_else(|e| panic!("{name}: {e}"));
    let names: Vec<&str> = leaves.iter().map(|l| l.name.as_str()).collect();
    let fields: Vec<&str> =
        d["fields"].as_array().expect("fields").iter().filter_map(Value::as_str).collect();
    assert_eq!(names, fields, "{file}: {name} fields");
    let (_, index, count) = *log.instances(name).iter().find(|i| i.0 == multi_id).expect("instance");
    let messages = log.subscriptions[index].messages.clone();
    for leaf in &leaves {
        let column = d["values"][&leaf.name].as_array().expect("column");
        assert_eq!(column.len(), count, "{file}: {name}.{}", leaf.name);
        for (k, (m, want)) in messages.iter().zip(column).enumerate() {
            if leaf.scalar == Scalar::U64 {
                assert_eq!(
                    Scalar::read_u64(m, leaf.offset),
                    want.as_u64(),
                    "{file}: {name}[{k}].{}",
                    leaf.name
                );
            } else {
                assert_eq!(
                    leaf.scalar.read(m, leaf.offset),
                    Some(number(want)),
                    "{file}: {name}[{k}].{}",
                    leaf.name
                );
            }
        }
    }
}

#[test]
fn every_message_type_reads_as_pyulog_reads_it() {
    let log = same_as_pyulog("ulog-reference.ulg");
    assert!(log.warnings.is_empty(), "{:?}", log.warnings);
    assert_eq!((log.version, log.syncs, log.appended), (1, 1, false));
}

#[test]
fn a_log_cut_inside_its_last_message_keeps_everything_before_it() {
    let log = same_as_pyulog("ulog-cut.ulg");
    let whole = ulog::read(Box::leak(fixture("ulog-reference.ulg").into_boxed_slice())).expect("whole");
    let cut_len = fixture("ulog-cut.ulg").len();
    assert_eq!(log.warnings.len(), 1);
    let UlogWarning::CutOff { offset, bytes } = log.warnings[0] else { panic!("{:?}", log.warnings) };
    assert_eq!(offset + bytes, cut_len);
    assert_eq!(
        whole.subscriptions.iter().map(|s| s.messages.len()).sum::<usize>(),
        log.subscriptions.iter().map(|s| s.messages.len()).sum::<usize>() + 1
    );
}

#[test]
fn the_default_rate_log_reads_as_pyulog_reads_it_and_names_sdlog_profile() {
    same_as_pyulog("ulog-default-rate.ulg");
    let choice = TopicChoice { sensor: Sensor::Mag, ..TopicChoice::default() };
    let loaded = input::load_with(&fixture("ulog-default-rate.ulg"), &choice).expect("load");
    let read = loaded.ulog.as_ref().expect("ulog");
    assert_eq!((read.topic.as_str(), loaded.samples.len()), ("sensor_mag", 12));
    assert!((read.rate_hz.expect("rate") - 1.0).abs() < 1e-9);
    let low = loaded.warnings.iter().find(|n| n.code == "ulog.low_rate").expect("low-rate warning");
    assert!(low.en.contains("SDLOG_PROFILE") && low.zh.contains("SDLOG_PROFILE"), "{}", low.en);
    assert!(low.en.contains("+64, e.g. 65"), "{}", low.en);
}

#[test]
fn the_sensor_topics_come_with_their_instances_and_calibration() {
    let bytes = fixture("ulog-reference.ulg");
    let r = reference("ulog-reference.ulg");
    let column = |name: &str, multi: u64, field: &str| -> Vec<f64> {
        let d = r["datasets"]
            .as_array()
            .expect("datasets")
            .iter()
            .find(|d| d["name"] == name && d["multi_id"] == multi)
            .expect("dataset")
            .clone();
        d["values"][field].as_array().expect("column").iter().map(number).collect()
    };
    // The raw accelerometer is logged at 100 Hz: it is the default, instance 0 first.
    let acc = input::load(&bytes).expect("acc");
    assert_eq!(acc.format, Format::Ulog);
    let read = acc.ulog.as_ref().expect("ulog");
    assert_eq!(
        (read.topic.as_str(), read.instance, read.other_instances.as_slice(), read.calibrated),
        ("sensor_accel", 0, &[1u8][..], false)
    );
    assert_eq!(acc.samples.row(1), column("sensor_accel", 0, "y"));
    let stamps: Vec<f64> =
        acc.samples.timestamps_us.as_ref().expect("stamps").iter().map(|&t| t as f64).collect();
    assert_eq!(stamps, column("sensor_accel", 0, "timestamp"));
    assert!(read.calibration.is_empty());
    assert_eq!(read.parameters.get("CAL_ACC0_XOFF"), Some(&0.12));
    assert!(
        read.note.en.contains("sensor_accel instance 0")
            && read.note.en.contains("other instances with data: 1"),
        "{}",
        read.note.en
    );
    // sensor_combined: accelerometer then gyroscope, and CAL_ACC0_* to undo (with its change noted).
    let choice = TopicChoice { topic: Some("sensor_combined".into()), ..TopicChoice::default() };
    let combined = input::load_with(&bytes, &choice).expect("combined");
    assert_eq!(combined.samples.fields, 6);
    assert_eq!(combined.samples.row(0), column("sensor_combined", 0, "accelerometer_m_s2[0]"));
    assert_eq!(combined.samples.row(5), column("sensor_combined", 0, "gyro_rad[2]"));
    let read = combined.ulog.as_ref().expect("ulog");
    assert_eq!(read.calibration.len(), 6);
    assert_eq!(read.calibration["CAL_ACC0_ZSCALE"], 0.991);
    assert!(combined
        .warnings
        .iter()
        .any(|n| n.code == "ulog.calibration_changed" && n.en.contains("CAL_ACC0_XOFF")));
    // Undone as the experiments undo it, sensor_combined is sensor_accel instance 0 again
    // (to float32 rounding: the generator wrote (raw − OFF) · SCALE as float).
    let (request, notes) = Request::default().with_file(&combined).expect("CAL_ACC0_*");
    let codes: Vec<&str> = notes.iter().map(|n| n.code).collect();
    assert_eq!(codes, ["ulog.topic", "ulog.calibration", "ulog.calibration_changed", "ulog.dropouts"]);
    assert_eq!(request.undo, Undo::Px4);
    // The experiments on the file put the same notes first, in both fits of the g comparison.
    let comparison = experiment::compare_g_file(&combined, &Request::default()).expect("compare-g");
    for outcome in [&comparison.g98, &comparison.g1] {
        assert_eq!(outcome.warnings.get(..notes.len()), Some(&notes[..]));
    }
    let cal = request.cal.acc.expect("CAL_ACC0_*");
    let raw = px4::undo_acc(&combined.samples.vectors(0), &cal, request.undo);
    for (u, a) in raw.iter().zip(acc.samples.vectors(0)) {
        assert!((u - a).norm() < 5e-6, "{u} vs {a}");
    }
    // Values already given (a .params file, typed CAL fields) are kept.
    let mut given = Request::default();
    given.cal.acc = Some(AccCal { off: [0.5, 0.0, 0.0], ..AccCal::default() });
    let (kept, notes) = given.clone().with_file(&combined).expect("kept");
    assert_eq!((kept.cal, kept.undo), (given.cal, Undo::Course));
    assert!(notes.iter().all(|n| n.code != "ulog.calibration"));
    // The log's own values given back (the page fills its fields with them): the log's undo.
    let mut same = Request::default();
    same.cal.acc = request.cal.acc;
    let (as_log, notes) = same.with_file(&combined).expect("the log's");
    assert_eq!((as_log.cal, as_log.undo), (request.cal, Undo::Px4));
    assert!(notes.iter().any(|n| n.code == "ulog.calibration"));
    // vehicle_magnetometer's device id is CAL_MAG1_ID's: CAL_MAG1_* become the undo's CAL_MAG0_*.
    let choice =
        TopicChoice { sensor: Sensor::Mag, topic: Some("vehicle_magnetometer".into()), instance: None };
    let vm = input::load_with(&bytes, &choice).expect("vehicle_magnetometer");
    let read = vm.ulog.as_ref().expect("ulog");
    assert_eq!(read.calibration_instance, Some(1));
    assert_eq!(read.calibration["CAL_MAG0_XOFF"], -0.11);
    assert_eq!(read.calibration["CAL_MAG0_YODIAG"], -0.02);
    // The magnetometer at 10 Hz: raw sensor_mag, instance 1 on request.
    let choice = TopicChoice { sensor: Sensor::Mag, topic: None, instance: Some(1) };
    let mag = input::load_with(&bytes, &choice).expect("mag 1");
    assert_eq!(mag.ulog.as_ref().map(|r| (r.topic.as_str(), r.instance)), Some(("sensor_mag", 1)));
    assert_eq!(mag.samples.row(2), column("sensor_mag", 1, "z"));
    assert!(mag.warnings.iter().any(|n| n.code == "ulog.dropouts"));
}

#[test]
fn missing_topics_and_instances_name_what_is_there() {
    let bytes = fixture("ulog-reference.ulg");
    let choice = TopicChoice { instance: Some(3), ..TopicChoice::default() };
    let e = input::load_with(&bytes, &choice).expect_err("no instance 3");
    assert_eq!(e.code(), "ulog.instance_missing");
    assert!(e.to_string().contains("0 (30), 1 (30)"), "{e}");
    let choice = TopicChoice { topic: Some("vehicle_gps_position".into()), ..TopicChoice::default() };
    assert_eq!(
        input::load_with(&bytes, &choice).expect_err("unknown topic").code(),
        "ulog.unsupported_topic"
    );
    let e = input::load_with(
        &fixture("ulog-default-rate.ulg"),
        &TopicChoice { topic: Some("sensor_combined".into()), ..TopicChoice::default() },
    )
    .expect_err("no sensor_combined data");
    assert_eq!(e.code(), "ulog.topic_missing");
    assert!(e.to_string().contains("sensor_accel (12), sensor_mag (12)"), "{e}");
    assert!(e.zh().contains("sensor_combined"));
}

#[test]
fn damaged_headers_and_definitions_are_errors() {
    let bytes = fixture("ulog-reference.ulg");
    assert_eq!(ulog::read(&bytes[..10]).expect_err("short").code(), "ulog.truncated");
    assert_eq!(ulog::read(b"ULog\x01\x12\x36\x01\0\0\0\0\0\0\0\0").expect_err("magic"), UlogError::BadMagic);
    let mut v2 = bytes.clone();
    v2[7] = 2;
    assert_eq!(ulog::read(&v2).expect_err("version"), UlogError::UnsupportedVersion { version: 2 });
    let mut flags = bytes.clone();
    flags[16 + 3 + 8] = 0b10;
    assert_eq!(ulog::read(&flags).expect_err("flags").code(), "ulog.incompatible_flags");
    // Cut inside the definitions: every cut up to the first subscription is an error, every
    // later one reads.
    let first_add =
        bytes.windows(18).position(|w| w[2] == b'A' && &w[3..] == b"\0\0\0sensor_accel").expect("ADD");
    for cut in (0..first_add).step_by(37) {
        assert!(ulog::read(&bytes[..cut]).is_err(), "cut at {cut}");
    }
    for cut in (first_add + 20..bytes.len()).step_by(53) {
        assert!(ulog::read(&bytes[..cut]).is_ok(), "cut at {cut}");
    }
}
