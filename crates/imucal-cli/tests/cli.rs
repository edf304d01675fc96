//! `calib` as teachers script it: the real binary, real files, its exit codes; here `info`,
//! the refusals and the output stream (the fits are in `fit.rs`, the capture and the board
//! in `capture.rs`). The course recordings come from `../shared/course-data` (loudly
//! skipped when absent; a failure under CI).
#![allow(clippy::unwrap_used, clippy::panic, clippy::needless_range_loop)]

use std::path::{Path, PathBuf};
use std::process::Command;

mod common;
use common::{calib, close, course, json_of, nums, temp};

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

#[test]
fn field_gives_the_world_magnetic_model_and_says_why_it_cannot() {
    // NOAA's WMM2025 test value: 2025.0, 65 km, 43° N 93° E: X 24299.85, Y 210.52, Z 50037.92 nT.
    let f = json_of(&calib(&["field", "--location", "43,93,65000", "--date", "2025-01-01", "--json"]));
    let ned = nums(&f["ned_gauss"]);
    for (got, nt) in ned.iter().zip([24299.852822, 210.517066, 50037.923998]) {
        assert!((got * 1e5 - nt).abs() < 0.5, "{} nT against {nt}", got * 1e5);
    }
    let text = calib(&["field", "--location", "30.5,114.4", "--date", "2026-12-24"]);
    assert!(
        String::from_utf8_lossy(&text.stdout).contains("inclination 47."),
        "{}",
        String::from_utf8_lossy(&text.stdout)
    );
    let late = calib(&["field", "--location", "30.5,114.4", "--date", "2035-01-01"]);
    assert_eq!(late.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&late.stderr).contains("covers 2020 to 2029, not 2035"));
    let bad = calib(&["field", "--location", "30.5,114.4", "--date", "2026-02-30"]);
    assert!(String::from_utf8_lossy(&bad.stderr).contains("2026-02-30 is not a date"));
}
