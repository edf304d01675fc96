//! `calib capture`, `calib params` and `calib simulate --board-serve`: MAVLink sessions
//! become course logs that fit to their truth, and the simulated board answers the
//! parameter protocol.
#![allow(clippy::unwrap_used, clippy::panic, clippy::needless_range_loop)]

use std::path::Path;

use serde_json::Value;

mod common;
use common::{cal_flags, calib, json_of, nums, temp, tempfile_dir};

#[test]
fn a_capture_session_tlog_becomes_a_course_log_that_fits_to_the_truth() {
    let (tlog, truth, bin) = (temp("session.tlog"), temp("session.json"), temp("captured.bin"));
    assert!(calib(&[
        "simulate",
        "acc",
        "--tlog",
        "--seed",
        "9",
        "--out",
        tlog.to_str().unwrap(),
        "--truth",
        truth.to_str().unwrap()
    ])
    .status
    .success());
    let info = json_of(&calib(&["info", tlog.to_str().unwrap(), "--json"]));
    assert!(info["stats"]["frames"]["HIGHRES_IMU"].as_u64().unwrap() > 1000);
    assert_eq!(info["stats"]["crc_errors"], 0);
    let summary = json_of(&calib(&[
        "capture",
        "acc",
        tlog.to_str().unwrap(),
        "--out",
        bin.to_str().unwrap(),
        "--json",
    ]));
    assert_eq!(summary["kept"], 10);
    assert_eq!(summary["done"], true);
    // The course logger's layout: MWLOGV01, 6 float32 fields, 24-byte records.
    let bytes = std::fs::read(&bin).unwrap();
    assert_eq!(&bytes[..8], b"MWLOGV01");
    assert_eq!((bytes[12], bytes[13], u16::from_le_bytes([bytes[14], bytes[15]])), (6, 2, 24));
    assert_eq!((bytes.len() - 16) % 24, 0);
    let t: Value = serde_json::from_slice(&std::fs::read(&truth).unwrap()).unwrap();
    let [off, scale] = cal_flags(&t["cal"]);
    let v = json_of(&calib(&["fit", "acc", bin.to_str().unwrap(), &off, &scale, "--json"]));
    let (k, sigma) = (nums(&v["report"]["scale"]), nums(&v["report"]["sigma"]));
    for i in 0..3 {
        let tk = t["scale"][i].as_f64().unwrap();
        assert!((k[i] - tk).abs() < 4.0 * sigma[i] + 1e-4, "K[{i}] {} vs {tk}", k[i]);
    }
}

#[test]
fn a_gyroscope_session_becomes_the_table_fit_gyro_recovers_the_offsets_from() {
    let (tlog, truth, table) = (temp("imu.tlog"), temp("imu.json"), temp("imu.csv"));
    let args = ["simulate", "gyro", "--tlog", "--seed", "7", "--out", tlog.to_str().unwrap()];
    assert!(calib(&[&args[..], &["--truth", truth.to_str().unwrap()]].concat()).status.success());
    let summary = json_of(&calib(&[
        "capture",
        "gyro",
        tlog.to_str().unwrap(),
        "--out",
        table.to_str().unwrap(),
        "--json",
    ]));
    assert_eq!((summary["sensor"].as_str(), summary["kept"].as_u64()), (Some("gyro"), Some(12)));
    assert_eq!(summary["done"], true);
    let text = std::fs::read_to_string(&table).unwrap();
    assert!(text.starts_with("time,ax,ay,az,gx,gy,gz\n0.000000,"), "{}", &text[..80]);
    let v = json_of(&calib(&["fit", "gyro", table.to_str().unwrap(), "--json"]));
    let t: Value = serde_json::from_slice(&std::fs::read(&truth).unwrap()).unwrap();
    for i in 0..3 {
        let (offset, bias) =
            (v["px4_params"][i][1].as_f64().unwrap(), t["gyro"]["bias"][i].as_f64().unwrap());
        assert!((offset + bias).abs() < 1e-3, "CAL_GYRO0 offset {i}: {offset} against −b = {}", -bias);
    }
    // The simulated board serves the accelerometer's and magnetometer's sessions only.
    assert_eq!(calib(&["simulate", "gyro", "--board-serve"]).status.code(), Some(2));
}

#[test]
fn a_stream_without_logged_points_is_searched_for_still_periods() {
    let (bin, truth) = (temp("stream.bin"), temp("stream.json"));
    assert!(calib(&[
        "simulate",
        "acc",
        "--seed",
        "6",
        "--out",
        bin.to_str().unwrap(),
        "--truth",
        truth.to_str().unwrap()
    ])
    .status
    .success());
    // Rows 1–3 only, as CSV: what a student exports from another logger.
    let log = imucal::io::mwlog::read(&std::fs::read(&bin).unwrap()).unwrap();
    let rows = imucal::Samples {
        fields: 3,
        values: log.samples.vectors(0).iter().flat_map(|v| [v.x, v.y, v.z]).collect(),
        timestamps_us: None,
    };
    let csv = temp("stream.csv");
    std::fs::write(&csv, imucal::io::csv::write(&rows, Some(&["ax", "ay", "az"]))).unwrap();
    let t: Value = serde_json::from_slice(&std::fs::read(&truth).unwrap()).unwrap();
    let [off, scale] = cal_flags(&t["cal"]);
    let v = json_of(&calib(&["fit", "acc", csv.to_str().unwrap(), &off, &scale, "--json"]));
    assert_eq!(v["source"], "detect");
    assert_eq!(v["report"]["points"], 10);
    let (k, sigma) = (nums(&v["report"]["scale"]), nums(&v["report"]["sigma"]));
    for i in 0..3 {
        let tk = t["scale"][i].as_f64().unwrap();
        assert!((k[i] - tk).abs() < 4.0 * sigma[i] + 1e-4, "K[{i}] {} vs {tk}", k[i]);
    }
    // Asking for fewer points stops the detector early.
    let v =
        json_of(&calib(&["fit", "acc", csv.to_str().unwrap(), &off, &scale, "--max-points", "8", "--json"]));
    assert_eq!(v["report"]["points"], 8);
}

#[test]
fn a_magnetometer_session_tlog_becomes_a_six_face_log() {
    let (tlog, bin) = (temp("mag-session.tlog"), temp("mag-captured.bin"));
    assert!(calib(&["simulate", "mag", "--tlog", "--seed", "2", "--out", tlog.to_str().unwrap()])
        .status
        .success());
    let summary = json_of(&calib(&[
        "capture",
        "mag",
        tlog.to_str().unwrap(),
        "--out",
        bin.to_str().unwrap(),
        "--json",
    ]));
    assert_eq!(summary["kept"], 240);
    assert_eq!(summary["faces"], serde_json::json!([40, 40, 40, 40, 40, 40]));
    let bytes = std::fs::read(&bin).unwrap();
    // Like e3_m_A.bin: MWLOGV01, 3 float32 fields, 240 records.
    assert_eq!((bytes[12], bytes[13], bytes.len()), (3, 2, 16 + 240 * 12));
    let v = json_of(&calib(&["fit", "mag", bin.to_str().unwrap(), "--json"]));
    assert!(v["report"]["cost_after"].as_f64().unwrap() < v["report"]["cost_before"].as_f64().unwrap());
}

#[test]
fn a_serial_session_is_the_tlog_without_its_stamps_and_captures_the_same_log() {
    let (tlog, serial) = (temp("same-session.tlog"), temp("same-session.serial"));
    let (from_tlog, from_serial) = (temp("from-tlog.bin"), temp("from-serial.bin"));
    for (flag, out) in [("--tlog", &tlog), ("--serial", &serial)] {
        assert!(calib(&["simulate", "acc", flag, "--seed", "4", "--out", out.to_str().unwrap()])
            .status
            .success());
    }
    let (stamped, raw) = (std::fs::read(&tlog).unwrap(), std::fs::read(&serial).unwrap());
    // Each tlog packet is an 8-byte stamp and a frame; the serial bytes are the frames alone.
    assert!(raw.len() < stamped.len() && raw.starts_with(&[0xFD]) && (stamped.len() - raw.len()) % 8 == 0);
    for (recording, out) in [(&tlog, &from_tlog), (&serial, &from_serial)] {
        let summary = json_of(&calib(&[
            "capture",
            "acc",
            recording.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--json",
        ]));
        assert_eq!(summary["kept"], 10);
    }
    assert_eq!(std::fs::read(&from_tlog).unwrap(), std::fs::read(&from_serial).unwrap());
    assert!(!calib(&["simulate", "acc", "--tlog", "--serial", "--out", serial.to_str().unwrap()])
        .status
        .success());
}

#[test]
fn calib_params_prints_the_recordings_parameters_and_fit_takes_the_recording_as_params() {
    let (tlog, serial, truth, bin) =
        (temp("params-session.tlog"), temp("params-session.serial"), temp("params.json"), temp("params.bin"));
    for (flag, out) in [("--tlog", &tlog), ("--serial", &serial)] {
        let mut args = vec!["simulate", "acc", flag, "--seed", "5", "--out", out.to_str().unwrap()];
        args.extend(["--truth", truth.to_str().unwrap()]);
        assert!(calib(&args).status.success());
    }
    let t: Value = serde_json::from_slice(&std::fs::read(&truth).unwrap()).unwrap();
    let mut texts = Vec::new();
    for recording in [&tlog, &serial] {
        let out = calib(&["params", recording.to_str().unwrap()]);
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        assert!(out.stderr.is_empty(), "{}", String::from_utf8_lossy(&out.stderr));
        let text = String::from_utf8(out.stdout).unwrap();
        assert!(text.starts_with("# Onboard parameters"), "{text}");
        assert!(
            text.contains("1\t1\tCAL_MAG0_ROT\t-1\t6\n") && text.contains("1\t1\tSENS_BOARD_ROT\t0\t6\n"),
            "{text}"
        );
        // The format `--params` reads, with the values the simulated board applied.
        let set = imucal::io::params::read(text.as_bytes()).unwrap();
        for (name, value) in t["cal"].as_object().unwrap() {
            assert_eq!(set.get(name), value.as_f64(), "{name}");
        }
        texts.push(text);
    }
    assert_eq!(texts[0], texts[1], "the tlog and the serial bytes hold the same parameters");

    // The recording gives fit the same CAL values as the flags.
    assert!(calib(&["capture", "acc", tlog.to_str().unwrap(), "--out", bin.to_str().unwrap()])
        .status
        .success());
    let [off, scale] = cal_flags(&t["cal"]);
    let by_flags = json_of(&calib(&["fit", "acc", bin.to_str().unwrap(), &off, &scale, "--json"]));
    for recording in [&tlog, &serial] {
        let by_recording = json_of(&calib(&[
            "fit",
            "acc",
            bin.to_str().unwrap(),
            "--params",
            recording.to_str().unwrap(),
            "--json",
        ]));
        assert_eq!(by_recording["report"]["params"], by_flags["report"]["params"]);
        assert_eq!(by_recording["report"]["cost_after"], by_flags["report"]["cost_after"]);
    }

    // A recording without PARAM_VALUE says so.
    let fixtures = Path::new(env!("CARGO_MANIFEST_DIR")).join("../imucal/tests/fixtures");
    let none = fixtures.join("mavlink-v1.bin");
    for args in [
        vec!["params", none.to_str().unwrap()],
        vec!["fit", "acc", bin.to_str().unwrap(), "--params", none.to_str().unwrap()],
    ] {
        let out = calib(&args);
        assert_eq!(out.status.code(), Some(1), "{args:?}");
        assert!(String::from_utf8_lossy(&out.stderr).contains("no PARAM_VALUE"), "{args:?}");
    }
}

/// Runs `calib simulate acc --board-serve ARGS`, sends `input`, reads for `ms`, then closes
/// its stdin: the frames it sent and whether it had ended by itself.
fn board_serve(args: &[&str], input: &[u8], ms: u64) -> (Vec<imucal::mavlink::Frame>, bool) {
    use std::io::{Read, Write};
    use std::process::{Command, Stdio};
    let mut child = Command::new(env!("CARGO_BIN_EXE_calib"))
        .args(["simulate", "acc", "--seed", "3", "--board-serve", "--speed", "10"])
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .spawn()
        .unwrap();
    let mut stdin = child.stdin.take().unwrap();
    stdin.write_all(input).unwrap();
    stdin.flush().unwrap();
    let mut stdout = child.stdout.take().unwrap();
    let reader = std::thread::spawn(move || {
        let mut all = Vec::new();
        let _ = stdout.read_to_end(&mut all);
        all
    });
    std::thread::sleep(std::time::Duration::from_millis(ms));
    let ended = child.try_wait().unwrap().is_some();
    drop(stdin);
    let status = child.wait().unwrap();
    assert!(status.success(), "{status}");
    (imucal::mavlink::decode_all(&reader.join().unwrap()).0, ended)
}

#[test]
fn board_serve_answers_the_parameter_protocol_and_a_pulled_cable_ends_it() {
    use imucal::mavlink::{Encoder, Message, ParamEncoding, ParamType};
    let dir = tempfile_dir("board-serve");
    let params_out = dir.join("board.params");
    let mut gcs = Encoder::ground_station();
    let input = [
        gcs.heartbeat(),
        gcs.param_request_list(1, 1),
        gcs.param_set(1, 1, "CAL_ACC0_XOFF", 0.5, ParamType::Real32, ParamEncoding::Bytewise).unwrap(),
    ]
    .concat();
    let (frames, ended) = board_serve(&["--params-out", params_out.to_str().unwrap()], &input, 1500);
    assert!(!ended, "the board runs until stdin closes");
    let values: Vec<_> = frames
        .iter()
        .filter_map(|f| match &f.message {
            Message::ParamValue(v) => Some(v),
            _ => None,
        })
        .collect();
    let count = usize::from(values[0].param_count);
    let indices: std::collections::BTreeSet<u16> = values.iter().map(|v| v.param_index).collect();
    assert_eq!(indices.len(), count, "every parameter of the list came back");
    let echo = values.iter().rev().find(|v| v.param_id.name() == "CAL_ACC0_XOFF").unwrap();
    assert_eq!(echo.param_value, 0.5, "the PARAM_SET is echoed with the stored value");
    // A second of board time at 10× the wall clock: about 3,750 samples of HIGHRES_IMU.
    let imu = frames.iter().filter(|f| matches!(f.message, Message::HighresImu(_))).count();
    assert!(imu > 1000, "{imu} IMU samples");
    let text = std::fs::read_to_string(&params_out).unwrap();
    assert!(text.contains("1\t1\tCAL_ACC0_XOFF\t0.5\t9\n"), "{text}");

    // The cable pulled at the first PARAM_SET: stored, not echoed, and the process ends.
    let mut gcs = Encoder::ground_station();
    let set = gcs.param_set(1, 1, "CAL_ACC0_YOFF", 0.25, ParamType::Real32, ParamEncoding::Bytewise).unwrap();
    let (frames, ended) = board_serve(&["--pull-after-sets", "1"], &set, 1000);
    assert!(ended, "a pulled cable ends the board's output");
    assert!(!frames.iter().any(|f| matches!(f.message, Message::ParamValue(_))));

    // The board's options without --board-serve are a usage error.
    let out = calib(&["simulate", "acc", "--out", dir.join("x.bin").to_str().unwrap(), "--lose", "0.5"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("need --board-serve"));
}
