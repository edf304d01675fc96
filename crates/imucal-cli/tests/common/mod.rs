//! What the `calib` tests share: running the binary, reading its JSON, and the course's
//! recordings (`$COURSE_DATA` or `../shared/course-data`; loudly absent, a failure under CI).
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use serde_json::Value;

/// `calib ARGS` in English.
pub fn calib(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_calib")).args(args).env_remove("LANG").output().unwrap()
}

/// The course file `name`, or `None` (loudly) when the folder is absent.
pub fn course(name: &str) -> Option<PathBuf> {
    let dir = std::env::var_os("COURSE_DATA")
        .map(PathBuf::from)
        .unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/course-data"));
    let path = dir.join(name);
    if path.exists() {
        return Some(path);
    }
    let msg = format!("COURSE DATA MISSING: {}; this test checked nothing", path.display());
    if std::env::var_os("CI").is_some() {
        panic!("{msg}");
    }
    eprintln!("\n*** {msg} ***\n");
    None
}

/// The JSON `calib` printed, after checking that it succeeded.
pub fn json_of(out: &Output) -> Value {
    assert!(out.status.success(), "calib failed: {}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).unwrap()
}

/// A JSON array of numbers.
pub fn nums(v: &Value) -> Vec<f64> {
    v.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect()
}

pub fn close(found: &[f64], expected: &[f64], tol: f64, what: &str) {
    for (f, e) in found.iter().zip(expected) {
        assert!((f - e).abs() <= tol, "{what}: {found:?} vs {expected:?}");
    }
}

/// `--cal-off=X,Y,Z` and `--cal-scale=X,Y,Z` for a simulation's PX4 calibration.
pub fn cal_flags(cal: &Value) -> [String; 2] {
    // The truth names its values as PX4 does: {"CAL_ACC0_XOFF": …} or CAL_MAG0_*.
    let prefix = if cal.get("CAL_MAG0_XOFF").is_some() { "CAL_MAG0_" } else { "CAL_ACC0_" };
    let triple = |kind: &str| {
        ["X", "Y", "Z"].map(|a| cal[format!("{prefix}{a}{kind}")].as_f64().unwrap().to_string()).join(",")
    };
    [format!("--cal-off={}", triple("OFF")), format!("--cal-scale={}", triple("SCALE"))]
}

pub fn temp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("calib-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

/// The codes of a fit's notes: the experiment's, then the fit's own.
pub fn warning_codes(fit: &serde_json::Value) -> Vec<&str> {
    [&fit["warnings"], &fit["report"]["warnings"]]
        .into_iter()
        .flat_map(|list| list.as_array().unwrap())
        .map(|w| w["code"].as_str().unwrap())
        .collect()
}

pub fn tempfile_dir(tag: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("calib-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}
