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
