//! `calib` as teachers script it: the real binary, real files, its JSON contract and exit
//! codes. The course recordings come from `../shared/course-data` (loudly skipped when
//! absent; a failure under CI).
#![allow(clippy::unwrap_used, clippy::panic, clippy::needless_range_loop)]

use std::path::{Path, PathBuf};
use std::process::Command;

use serde_json::Value;

mod common;
use common::{calib, course, json_of, nums};

fn close(found: &[f64], expected: &[f64], tol: f64, what: &str) {
    for (f, e) in found.iter().zip(expected) {
        assert!((f - e).abs() <= tol, "{what}: {found:?} vs {expected:?}");
    }
}

/// `--cal-off=X,Y,Z` and `--cal-scale=X,Y,Z` for a simulation's PX4 calibration.
fn cal_flags(cal: &Value) -> [String; 2] {
    // The truth names its values as PX4 does: {"CAL_ACC0_XOFF": …} or CAL_MAG0_*.
    let prefix = if cal.get("CAL_MAG0_XOFF").is_some() { "CAL_MAG0_" } else { "CAL_ACC0_" };
    let triple = |kind: &str| {
        ["X", "Y", "Z"].map(|a| cal[format!("{prefix}{a}{kind}")].as_f64().unwrap().to_string()).join(",")
    };
    [format!("--cal-off={}", triple("OFF")), format!("--cal-scale={}", triple("SCALE"))]
}

fn temp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("calib-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

/// The codes of a fit's notes: the experiment's, then the fit's own.
fn warning_codes(fit: &serde_json::Value) -> Vec<&str> {
    [&fit["warnings"], &fit["report"]["warnings"]]
        .into_iter()
        .flat_map(|list| list.as_array().unwrap())
        .map(|w| w["code"].as_str().unwrap())
        .collect()
}

#[test]
fn fit_acc_json_gives_the_courses_numbers() {
    let Some(file) = course("e_acc1_A.bin") else { return };
    let file = file.to_str().unwrap();
    let out = calib(&[
        "fit",
        "acc",
        file,
        "--cal-off=-0.006,-0.265,-0.136",
        "--cal-scale",
        "0.992,0.999,0.994",
        "--json",
    ]);
    let v = json_of(&out);
    close(&nums(&v["report"]["scale"]), &[0.9912, 0.9974, 0.9947], 0.5e-4, "K");
    close(&nums(&v["report"]["bias"]), &[0.0168, 0.2691, 0.1253], 0.5e-4, "b");
    assert_eq!(v["report"]["points"], 10);
    assert_eq!(v["source"], "logged");
    for key in [
        "matrix",
        "sigma",
        "cost_before",
        "cost_after",
        "iterations",
        "termination",
        "history",
        "unidentifiable",
        "warnings",
        "verdict",
    ] {
        assert!(!v["report"][key].is_null(), "missing {key}");
    }
    let history = v["report"]["history"].as_array().unwrap();
    assert!(history
        .iter()
        .all(|h| h["cost"].is_number() && h["lambda"].is_number() && h["iteration"].is_number()));
    let xoff = v["px4_params"].as_array().unwrap().iter().find(|p| p[0] == "CAL_ACC0_XOFF").unwrap();
    assert!((xoff[1].as_f64().unwrap() + 0.0168).abs() < 1e-4);

    let g1 = json_of(&calib(&[
        "fit",
        "acc",
        file,
        "--cal-off=-0.006,-0.265,-0.136",
        "--cal-scale",
        "0.992,0.999,0.994",
        "--g",
        "1",
        "--json",
    ]));
    close(&nums(&g1["report"]["scale"]), &[0.1011, 0.1018, 0.1015], 0.5e-4, "K at g = 1");
    close(&nums(&g1["report"]["bias"]), &nums(&v["report"]["bias"]), 1e-7, "b does not change with g");
}

#[test]
fn params_file_gives_the_same_fit_as_the_flags() {
    let Some(file) = course("e_acc1_A.bin") else { return };
    let params = temp("course.params");
    std::fs::write(
        &params,
        "# Onboard parameters for Vehicle 1\n1\t1\tCAL_ACC0_XOFF\t-0.006\t9\n1\t1\tCAL_ACC0_YOFF\t-0.265\t9\n1\t1\tCAL_ACC0_ZOFF\t-0.136\t9\n\
         1\t1\tCAL_ACC0_XSCALE\t0.992\t9\n1\t1\tCAL_ACC0_YSCALE\t0.999\t9\n1\t1\tCAL_ACC0_ZSCALE\t0.994\t9\n",
    )
    .unwrap();
    let v = json_of(&calib(&[
        "fit",
        "acc",
        file.to_str().unwrap(),
        "--params",
        params.to_str().unwrap(),
        "--json",
    ]));
    close(&nums(&v["report"]["scale"]), &[0.9912, 0.9974, 0.9947], 0.5e-4, "K from .params");
}

#[test]
fn fit_mag_json_reports_normalised_and_gauss_bias() {
    let Some(file) = course("e3_m_A.bin") else { return };
    let v =
        json_of(&calib(&["fit", "mag", file.to_str().unwrap(), "--cal-off", "0.064,0.014,-0.053", "--json"]));
    close(&nums(&v["report"]["scale"]), &[0.9853, 1.0202, 1.0004], 0.5e-4, "K");
    close(&nums(&v["report"]["bias"]), &[-0.1448, -0.0334, 0.0898], 0.5e-4, "b");
    let m = v["mean_norm"].as_f64().unwrap();
    assert!((m - 0.47174).abs() < 0.5e-5);
    let gauss = nums(&v["bias_gauss"]);
    close(&gauss, &nums(&v["report"]["bias"]).iter().map(|b| b * m).collect::<Vec<_>>(), 1e-12, "gauss");
}

#[test]
fn seed_model_reports_the_angles_unidentifiable_not_as_results() {
    let Some(file) = course("AccRaw.mat") else { return };
    let v = json_of(&calib(&["fit", "acc", file.to_str().unwrap(), "--model", "seed", "--json"]));
    assert!(
        v["report"]["misalignment"].is_null(),
        "angles printed as a result: {}",
        v["report"]["misalignment"]
    );
    let names: Vec<String> = v["report"]["unidentifiable"]
        .as_array()
        .unwrap()
        .iter()
        .flat_map(|u| u["parameters"].as_array().unwrap().iter().map(|p| p.as_str().unwrap().to_string()))
        .collect();
    for angle in ["dphi", "dtheta", "dpsi"] {
        assert!(names.iter().any(|n| n == angle), "{angle} not flagged: {names:?}");
    }
}

#[test]
fn info_json_describes_the_log() {
    let Some(file) = course("e_acc1_A.bin") else { return };
    let v = json_of(&calib(&["info", file.to_str().unwrap(), "--json"]));
    assert_eq!(v["format"], "MWLOGV01");
    assert_eq!(v["fields"], 6);
    assert_eq!(v["value_type"], "single");
    assert_eq!(v["records"], 18353);
    assert_eq!(v["logged_points"].as_array().unwrap().len(), 10);
}

#[test]
fn simulated_logs_fit_back_to_their_truth() {
    for sensor in ["acc", "mag"] {
        let (bin, truth) = (temp(&format!("{sensor}.bin")), temp(&format!("{sensor}.json")));
        let out = calib(&[
            "simulate",
            sensor,
            "--seed",
            "4",
            "--out",
            bin.to_str().unwrap(),
            "--truth",
            truth.to_str().unwrap(),
        ]);
        assert!(out.status.success());
        let t: Value = serde_json::from_slice(&std::fs::read(&truth).unwrap()).unwrap();
        let cal = &t["cal"];
        let [off, scale] = cal_flags(cal);
        let v = json_of(&calib(&["fit", sensor, bin.to_str().unwrap(), &off, &scale, "--json"]));
        let (k, b, sigma) =
            (nums(&v["report"]["scale"]), nums(&v["report"]["bias"]), nums(&v["report"]["sigma"]));
        let gauss = if sensor == "mag" { nums(&v["bias_gauss"]) } else { b.clone() };
        let unit = if sensor == "mag" { v["mean_norm"].as_f64().unwrap() } else { 1.0 };
        // Normalised by the mean norm m instead of the true field F, the fitted K is K·m/F.
        let k_unit = if sensor == "mag" { unit / t["magnitude"].as_f64().unwrap() } else { 1.0 };
        for i in 0..3 {
            let tk = t["scale"][i].as_f64().unwrap() * k_unit;
            let tb = t["bias"][i].as_f64().unwrap();
            assert!((k[i] - tk).abs() < 4.0 * sigma[i] + 1e-4, "{sensor} K[{i}] {} vs {tk}", k[i]);
            assert!(
                (gauss[i] - tb).abs() < 4.0 * sigma[3 + i] * unit + 1e-3,
                "{sensor} b[{i}] {} vs {tb}",
                gauss[i]
            );
        }
    }
}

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
fn bad_input_is_one_plain_sentence_and_exit_code_1() {
    let bad = temp("bad.bin");
    std::fs::write(&bad, b"MWLOGV01\x00\x00\x00\x00\x03\x0a\x0c\x00").unwrap();
    let missing = temp("does-not-exist.bin");
    for args in [
        vec!["fit", "acc", bad.to_str().unwrap()],
        vec!["info", missing.to_str().unwrap()],
        vec!["fit", "mag", bad.to_str().unwrap(), "--json"],
    ] {
        let out = calib(&args);
        assert_eq!(out.status.code(), Some(1), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(err.trim().lines().count(), 1, "{err}");
        assert!(
            err.starts_with("calib: ") && !err.contains("panicked") && !err.contains("RUST_BACKTRACE"),
            "{err}"
        );
        assert!(out.stdout.is_empty());
    }
    // Fixed-point logs are refused with the reason.
    let err = String::from_utf8_lossy(&calib(&["info", bad.to_str().unwrap()]).stderr).to_string();
    assert!(err.to_lowercase().contains("fixed"), "{err}");
    // In Chinese when LANG says so.
    let out = Command::new(env!("CARGO_BIN_EXE_calib"))
        .args(["info", bad.to_str().unwrap()])
        .env("LANG", "zh_CN.UTF-8")
        .output()
        .unwrap();
    assert!(String::from_utf8_lossy(&out.stderr).chars().any(|c| ('\u{4e00}'..='\u{9fff}').contains(&c)));
    // Usage errors are clap's exit code 2.
    assert_eq!(calib(&["fit", "acc"]).status.code(), Some(2));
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
fn every_stderr_message_ends_with_one_newline() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../imucal/tests/fixtures/catalogue");
    let csv = dir.join("acc-five-columns.csv");
    let csv = csv.to_str().unwrap();
    let out = temp("never-written.bin");
    let out = out.to_str().unwrap();
    for args in [
        vec!["info", csv],
        vec!["fit", "acc", csv, "--json"],
        vec!["fit", "mag", csv],
        vec!["compare-g", csv],
        vec!["attitude", csv, "--scale", "1,1,1", "--bias", "0,0,0"],
        vec!["capture", "acc", csv, "--out", out],
        vec!["fit", "acc", "/nonexistent/file.bin"],
    ] {
        for lang in ["C.UTF-8", "zh_CN.UTF-8"] {
            let o = Command::new(env!("CARGO_BIN_EXE_calib")).args(&args).env("LANG", lang).output().unwrap();
            let stderr = String::from_utf8(o.stderr).unwrap();
            assert_eq!(o.status.code(), Some(1), "{args:?}: {stderr}");
            assert!(
                stderr.ends_with('\n') && stderr.matches('\n').count() == 1,
                "{args:?} ({lang}): {stderr:?}"
            );
        }
    }
}

#[test]
fn compare_g_gives_the_ratio_and_the_attitude_difference() {
    let (Some(file), Some(rotation)) = (course("e_acc1_A.bin"), course("accdata.mat")) else { return };
    let (file, rotation) = (file.to_str().unwrap(), rotation.to_str().unwrap());
    let cal = ["--cal-off=-0.006,-0.265,-0.136", "--cal-scale", "0.992,0.999,0.994"];
    let mut args = vec!["compare-g", file];
    args.extend(cal);
    args.extend(["--attitude", rotation, "--json"]);
    let v = json_of(&calib(&args));
    close(&nums(&v["scale_ratio"]), &[9.8; 3], 1e-6, "K(9.8)/K(1)");
    close(&nums(&v["bias_difference"]), &[0.0; 3], 1e-6, "b(9.8) − b(1)");
    close(&nums(&v["g98"]["report"]["scale"]), &[0.9912, 0.9974, 0.9947], 0.5e-4, "K");
    let a = &v["attitude"];
    assert_eq!(a["g98"]["records"], 1501);
    let index = nums(&a["g98"]["index"]);
    assert_eq!(index.len(), nums(&a["g1"]["pitch"]).len());
    assert!(index[0] == 0.0 && *index.last().unwrap() <= 1500.0);
    for key in ["max_pitch_difference_deg", "max_roll_difference_deg"] {
        let d = a[key].as_f64().unwrap();
        assert!((0.0..1e-5).contains(&d), "{key} = {d}");
    }
    // The table prints the same.
    let mut args = vec!["compare-g", file];
    args.extend(cal);
    args.extend(["--attitude", rotation]);
    let text = String::from_utf8(calib(&args).stdout).unwrap();
    assert!(text.contains("K(9.8)/K(1)") && text.contains("max |pitch(9.8) − pitch(1)|"), "{text}");
}

#[test]
fn fit_prints_sigma_of_k_for_the_sym_model() {
    let Some(file) = course("e_acc1_A.bin") else { return };
    let file = file.to_str().unwrap();
    let args = [
        "fit",
        "acc",
        file,
        "--cal-off=-0.006,-0.265,-0.136",
        "--cal-scale",
        "0.992,0.999,0.994",
        "--model",
        "sym",
    ];
    let v = json_of(&calib(&[&args[..], &["--json"]].concat()));
    assert!(nums(&v["report"]["scale_sigma"]).iter().all(|s| *s > 0.0), "{}", v["report"]["scale_sigma"]);
    assert!(nums(&v["report"]["bias_sigma"]).iter().all(|s| *s > 0.0));
    assert_eq!(nums(&v["point_norms"]).len(), 10);
    let text = String::from_utf8(calib(&args).stdout).unwrap();
    let row = text.lines().find(|l| l.trim_start().starts_with("x ")).unwrap();
    assert!(!row.contains('—'), "σ(K) missing for sym: {row}");
    // The sym fit's parameters drive calib attitude.
    let Some(rotation) = course("accdata.mat") else { return };
    let params: Vec<String> = nums(&v["report"]["params"]).iter().map(|p| p.to_string()).collect();
    let out = calib(&[
        "attitude",
        rotation.to_str().unwrap(),
        "--model",
        "sym",
        "--parameters",
        &params.join(","),
        "--csv",
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert_eq!(String::from_utf8(out.stdout).unwrap().lines().count(), 1502);
}

#[test]
fn the_wrong_sensor_is_named_first() {
    let (Some(acc), Some(mag)) = (course("AccRaw.mat"), course("MagRaw.mat")) else { return };
    let v = json_of(&calib(&["fit", "mag", acc.to_str().unwrap(), "--json"]));
    assert_eq!(v["report"]["verdict"]["level"], "fail");
    assert_eq!(v["report"]["verdict"]["reason"]["code"], "check.mag_looks_like_acc");
    let en = v["report"]["verdict"]["reason"]["en"].as_str().unwrap();
    assert!(en.starts_with("these look like accelerometer data (mean norm 9.90 m/s² ≈ g)"), "{en}");
    let v = json_of(&calib(&["fit", "acc", mag.to_str().unwrap(), "--points", "--json"]));
    assert_eq!(v["report"]["verdict"]["reason"]["code"], "check.acc_looks_like_mag");
    let text = String::from_utf8(calib(&["fit", "acc", mag.to_str().unwrap()]).stdout).unwrap();
    assert!(text.contains("verdict: Fail: these look like magnetometer data"), "{text}");
}

/// The course's 9-field log of the next experiment (accelerometer, gyroscope, two angles,
/// a time counter; MWLOGV01), written by the core's generator
/// (`imucal::simulate::nine_field_log`).
fn nine_field_file() -> PathBuf {
    use imucal::io::mwlog::{self, Layout, ValueType};
    let log = imucal::simulate::nine_field_log(7).unwrap();
    let path = temp("nine-fields.bin");
    std::fs::write(&path, mwlog::write(Layout::V01, mwlog::UNSET_CLOCK_S, ValueType::Single, &log).unwrap())
        .unwrap();
    path
}

#[test]
fn info_names_the_roles_of_a_nine_field_log_and_fit_uses_its_accelerometer() {
    let file = nine_field_file();
    let file = file.to_str().unwrap();
    let out = calib(&["info", file]);
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    for want in [
        "1–3    accelerometer",
        "4–6    gyroscope",
        "9      time",
        "logged feature points: 0",
        "first record",
    ] {
        assert!(text.contains(want), "{want:?} missing in\n{text}");
    }
    // A summary: far fewer lines than records, unless --all.
    assert!(text.lines().count() < 30, "{text}");
    let all = calib(&["info", file, "--all"]);
    assert!(String::from_utf8_lossy(&all.stdout).lines().count() > 5000);
    let v = json_of(&calib(&["info", file, "--json"]));
    let roles: Vec<&str> =
        v["roles"].as_array().unwrap().iter().map(|r| r["role"].as_str().unwrap()).collect();
    assert_eq!(roles, ["accelerometer", "gyroscope", "other", "other", "time"]);
    assert!(v["roles"][1]["reason"]["zh"].as_str().unwrap().contains("陀螺仪"));
    assert_eq!(v["fields_used"]["gyro_fields"], 3);

    let fit = json_of(&calib(&["fit", "acc", file, "--json"]));
    assert_eq!(fit["source"], "detect");
    assert_eq!(fit["report"]["points"], 10);
    assert_eq!(fit["fields"]["fields"], 0);
    assert_eq!(fit["fields"]["gyro_fields"], 3);
    // The log is PX4-calibrated, fitted as it is: K near 1 (the gyro gave K ≈ 0.05).
    close(&nums(&fit["report"]["scale"]), &[1.0; 3], 0.02, "K");
    assert_ne!(fit["report"]["verdict"]["level"], "fail");

    // The choice overrides the roles: the gyroscope's fields as points, or fields that do not exist.
    let forced = json_of(&calib(&["fit", "acc", file, "--points-fields", "4-6", "--json"]));
    assert_eq!(forced["source"], "logged");
    let bad = calib(&["fit", "acc", file, "--fields", "8-10"]);
    assert_eq!(bad.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("fields 8 – 10 do not exist"));
    assert_eq!(calib(&["info", file, "--fields", "2-3"]).status.code(), Some(2));
}

#[test]
fn an_imu_tk_like_table_of_raw_counts_is_fitted_in_counts() {
    let t = imucal::simulate::counts_table(3);
    let path = temp("imu_tk_acc.txt");
    std::fs::write(&path, &t.text).unwrap();
    let file = path.to_str().unwrap();
    let v = json_of(&calib(&["info", file, "--json"]));
    assert_eq!(v["roles"][0]["role"], "counts");
    assert_eq!(v["records"], 51_000);
    let fit = json_of(&calib(&["fit", "acc", file, "--g", "9.80665", "--json"]));
    assert_eq!(fit["fields"]["raw_counts"], true);
    assert_eq!(fit["report"]["closed_form_start"], true);
    // K ≈ 2.4e-3 (m/s²)/count within 0.1 %, b ≈ −33,000 counts within 5 counts (see
    // crates/imucal/tests/roles.rs for the tolerances).
    let k = nums(&fit["report"]["scale"]);
    for a in 0..3 {
        assert!((k[a] / t.scale[a] - 1.0).abs() < 1e-3, "K {k:?}");
    }
    close(&nums(&fit["report"]["bias"]), &t.bias, 5.0, "b");
    let notes = warning_codes(&fit);
    assert!(notes.contains(&"check.acc_counts"), "{notes:?}");
    let text = String::from_utf8(calib(&["fit", "acc", file]).stdout).unwrap();
    assert!(text.contains("K ((m/s²)/count)"), "{text}");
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

#[test]
fn above_ten_thousand_points_the_json_is_a_summary_and_per_point_writes_them() {
    // A magnetometer-like table of 12,000 samples on a distorted sphere (gauss).
    let mut rng = imucal::simulate::Rng::new(3);
    let mut table = String::from("x,y,z\n");
    for _ in 0..12_000 {
        let d = rng.normal3().normalize();
        table.push_str(&format!(
            "{},{},{}\n",
            0.47 * d.x / 0.98 + 0.06,
            0.47 * d.y / 1.02 - 0.02,
            0.47 * d.z + 0.04
        ));
    }
    let file = temp("mag-12000.csv");
    std::fs::write(&file, table).unwrap();
    let csv = temp("mag-12000-points.csv");
    let (file, csv) = (file.to_str().unwrap(), csv.to_str().unwrap());
    let v = json_of(&calib(&["fit", "mag", file, "--per-point", csv, "--json"]));
    assert_eq!(v["report"]["points"], 12_000);
    for key in ["points", "point_norms", "calibrated", "indices", "residuals_px4"] {
        assert_eq!(v[key].as_array().map(Vec::len), Some(0), "{key} is left out of the summary");
    }
    for key in ["residuals_before", "residuals_after"] {
        assert_eq!(v["report"][key].as_array().map(Vec::len), Some(0), "{key} is left out of the summary");
    }
    let codes = warning_codes(&v);
    assert!(codes.contains(&"calib.per_point_omitted"), "{codes:?}");
    let text = std::fs::read_to_string(csv).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("index,x,y,z,norm,residual_before,residual_after,residual_px4"));
    let after: Vec<f64> = lines.map(|l| l.split(',').nth(6).unwrap().parse().unwrap()).collect();
    assert_eq!(after.len(), 12_000);
    // The file's residuals are the fit's: their RMS is the report's.
    let rms = (after.iter().map(|r| r * r).sum::<f64>() / after.len() as f64).sqrt();
    close(&[rms], &[v["report"]["rms_after"].as_f64().unwrap()], 1e-12, "rms_after");
    // Without --per-point the fit keeps no per-point vectors at all; the summary is the same.
    assert_eq!(json_of(&calib(&["fit", "mag", file, "--json"])), v);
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

fn tempfile_dir(tag: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("calib-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn a_reader_that_stops_early_ends_calib_quietly() {
    // `calib info … --all | head -1`: calib goes on writing after the reader has closed the
    // pipe, and ends with status 0 and nothing on stderr instead of a panic.
    let Some(file) = course("accdata.mat") else { return };
    let mut child = Command::new(env!("CARGO_BIN_EXE_calib"))
        .args(["info", file.to_str().unwrap(), "--all"])
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let mut first = [0u8; 16];
    std::io::Read::read_exact(child.stdout.as_mut().unwrap(), &mut first).unwrap();
    drop(child.stdout.take());
    let out = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "status {:?}, stderr: {stderr}", out.status);
    assert!(stderr.is_empty(), "stderr: {stderr}");
}
