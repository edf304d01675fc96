//! `calib` on PX4 ULog files: the committed fixtures (`crates/imucal/tests/fixtures/gen_ulog.py`,
//! checked against pyulog by the core's `tests/ulog.rs`) and a calibration session the same
//! generator writes here (`--flight`: sensor_accel held still in poses with K and b known,
//! sensor_mag over a sphere with S and b known, and PX4's calibrated topics of both).
#![allow(clippy::unwrap_used, clippy::panic)]

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;

use common::{calib, json_of, nums};

fn fixture(name: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../imucal/tests/fixtures").join(name).display().to_string()
}

/// The generator's calibration session of 8,000 accelerometer samples, in a temp folder,
/// written once (the tests run in parallel).
fn flight(n: usize) -> PathBuf {
    static FLIGHT: std::sync::OnceLock<PathBuf> = std::sync::OnceLock::new();
    FLIGHT
        .get_or_init(|| {
            let dir = std::env::temp_dir().join(format!("imucal-ulog-{}", std::process::id()));
            std::fs::create_dir_all(&dir).unwrap();
            let path = dir.join(format!("flight-{n}.ulg"));
            let status = Command::new("python3")
                .arg(fixture("gen_ulog.py"))
                .args(["--flight", path.to_str().unwrap(), &n.to_string()])
                .status()
                .expect("python3 runs the ULog generator (it needs no package)");
            assert!(status.success());
            path
        })
        .clone()
}

fn near(a: &[f64], b: &[f64], tol: f64) {
    assert_eq!(a.len(), b.len());
    for (x, y) in a.iter().zip(b) {
        assert!((x - y).abs() < tol, "{a:?} vs {b:?} (tolerance {tol})");
    }
}

#[test]
fn info_names_the_topic_its_instances_and_the_logs_parameters() {
    let v = json_of(&calib(&["info", &fixture("ulog-reference.ulg"), "--json"]));
    assert_eq!(v["format"], "ULOG");
    assert_eq!(v["ulog"]["topic"], "sensor_accel");
    assert_eq!(v["ulog"]["other_instances"], serde_json::json!([1]));
    assert_eq!(v["ulog"]["parameters"]["CAL_ACC0_XOFF"], 0.12);
    assert_eq!(v["records"], 30);
    assert_eq!(v["has_timestamps"], true);
    let v = json_of(&calib(&["info", &fixture("ulog-reference.ulg"), "--json", "--instance", "1"]));
    assert_eq!(
        (v["ulog"]["instance"].as_u64(), v["ulog"]["other_instances"][0].as_u64()),
        (Some(1), Some(0))
    );
    let text = calib(&["info", &fixture("ulog-reference.ulg"), "--topic", "vehicle_magnetometer"]);
    let text = String::from_utf8_lossy(&text.stdout);
    assert!(text.contains("read vehicle_magnetometer instance 0 (10 samples"), "{text}");
    assert!(text.contains("CAL_MAG1_XOFF=-0.11"), "{text}");
    assert!(text.contains("the log's CAL_MAG1_*"), "{text}");
}

#[test]
fn the_raw_and_the_calibrated_topics_fit_to_the_same_truth() {
    let f = flight(8000);
    let f = f.to_str().unwrap();
    let raw = json_of(&calib(&["fit", "acc", f, "--json"]));
    // The generator's truth: raw = h / K − b at ‖h‖ = 9.8, noise 0.004 m/s² per axis.
    near(&nums(&raw["report"]["scale"]), &[1.012, 0.987, 1.004], 3e-4);
    near(&nums(&raw["report"]["bias"]), &[0.31, -0.22, 0.17], 3e-3);
    assert_eq!(raw["warnings"][0]["code"], "ulog.topic");
    let combined = json_of(&calib(&["fit", "acc", f, "--topic", "sensor_combined", "--json"]));
    near(&nums(&combined["report"]["scale"]), &nums(&raw["report"]["scale"]), 1e-4);
    near(&nums(&combined["report"]["bias"]), &nums(&raw["report"]["bias"]), 1e-3);
    let codes: Vec<&str> =
        combined["warnings"].as_array().unwrap().iter().filter_map(|w| w["code"].as_str()).collect();
    assert_eq!(&codes[..2], ["ulog.topic", "ulog.calibration"]);
    // The magnetometer: h = S (raw + b), b in gauss.
    let mag = json_of(&calib(&["fit", "mag", f, "--model", "sym", "--json"]));
    near(&nums(&mag["bias_gauss"]), &[-0.09, 0.14, -0.06], 1e-3);
    let vm =
        json_of(&calib(&["fit", "mag", f, "--model", "sym", "--topic", "vehicle_magnetometer", "--json"]));
    near(&nums(&vm["bias_gauss"]), &nums(&mag["bias_gauss"]), 1e-5);
    near(&nums(&vm["report"]["scale"]), &nums(&mag["report"]["scale"]), 1e-5);
}

#[test]
fn ardupilot_parameters_are_written_beside_px4s() {
    let f = flight(8000);
    let out = std::env::temp_dir().join(format!("imucal-ardupilot-{}.parm", std::process::id()));
    let o = out.to_str().unwrap();
    let v =
        json_of(&calib(&["fit", "mag", f.to_str().unwrap(), "--model", "sym", "--json", "--ardupilot", o]));
    let text = std::fs::read_to_string(&out).unwrap();
    let px4: std::collections::BTreeMap<String, f64> = v["px4_params"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| (p[0].as_str().unwrap().to_string(), p[1].as_f64().unwrap()))
        .collect();
    let value = |name: &str| -> f64 {
        let line = text
            .lines()
            .find(|l| l.starts_with(&format!("{name},")))
            .unwrap_or_else(|| panic!("{name} in {text}"));
        line.split(',').nth(1).unwrap().parse().unwrap()
    };
    // (JSON's last digit may round differently from the file's.)
    let same = |a: f64, b: f64| assert!((a - b).abs() <= 1e-14 * a.abs().max(1.0), "{a} vs {b}");
    same(value("COMPASS_OFS_X"), -1000.0 * px4["CAL_MAG0_XOFF"]);
    same(value("COMPASS_DIA_Z"), px4["CAL_MAG0_ZSCALE"]);
    same(value("COMPASS_ODI_Y"), px4["CAL_MAG0_YODIAG"]);
    // The generator's hard iron is b = (−0.09, 0.14, −0.06) gauss: COMPASS_OFS ≈ 1000 b.
    assert!((value("COMPASS_OFS_Y") - 140.0).abs() < 1.0, "{text}");
    std::fs::remove_file(&out).ok();
}

#[test]
fn the_default_logging_rate_warns_and_names_sdlog_profile() {
    let v = json_of(&calib(&["fit", "mag", &fixture("ulog-default-rate.ulg"), "--json"]));
    let low =
        v["warnings"].as_array().unwrap().iter().find(|w| w["code"] == "ulog.low_rate").expect("low rate");
    assert!(low["en"].as_str().unwrap().contains("SDLOG_PROFILE (now 1)"), "{low}");
}

#[test]
fn a_missing_instance_lists_those_there_in_both_languages() {
    let out = calib(&["fit", "mag", &fixture("ulog-reference.ulg"), "--instance", "5"]);
    assert_eq!(out.status.code(), Some(1));
    assert_eq!(
        String::from_utf8_lossy(&out.stderr),
        "calib: the ULog topic sensor_mag has no instance 5 with data (instances: 0 (10), 1 (10)); choose one of those (--instance N)\n"
    );
    let zh = Command::new(env!("CARGO_BIN_EXE_calib"))
        .args(["fit", "mag", &fixture("ulog-reference.ulg"), "--instance", "5"])
        .env("LANG", "zh_CN.UTF-8")
        .output()
        .unwrap();
    assert_eq!(
        String::from_utf8_lossy(&zh.stderr),
        "calib: ULog 主题 sensor_mag 没有带数据的实例 5（现有实例：0 (10), 1 (10)）；请选择其中之一（--instance N）\n"
    );
}

#[test]
fn an_ardupilot_dataflash_log_is_read_and_its_correction_undone() {
    let f = fixture("dataflash-reference.bin");
    let v = json_of(&calib(&["info", &f, "--json"]));
    assert_eq!(
        (v["format"].as_str(), v["ulog"]["topic"].as_str(), v["fields"].as_u64()),
        (Some("DATAFLASH"), Some("IMU"), Some(6))
    );
    assert_eq!(
        v["ulog"]["parameters"]["INS_ACCSCAL_Y"].as_f64().map(|x| (x - 0.997).abs() < 1e-6),
        Some(true)
    );
    let fit = json_of(&calib(&["fit", "acc", &f, "--json"]));
    // gen_dataflash.py's truth: raw = h / K − b, logged as (raw − INS_ACCOFFS) · INS_ACCSCAL.
    near(&nums(&fit["report"]["scale"]), &[1.012, 0.987, 1.004], 1e-3);
    near(&nums(&fit["report"]["bias"]), &[0.31, -0.22, 0.17], 3e-3);
    let codes: Vec<&str> =
        fit["warnings"].as_array().unwrap().iter().filter_map(|w| w["code"].as_str()).collect();
    assert_eq!(&codes[..2], ["dataflash.topic", "ulog.calibration"]);
    let v = json_of(&calib(&["info", &f, "--json", "--instance", "1"]));
    assert_eq!(v["ulog"]["instance"], 1);
}

#[test]
fn info_describes_a_log_with_a_magnetometer_and_no_accelerometer() {
    let out = calib(&["info", &fixture("ulog-mag-only.ulg"), "--json"]);
    let info = json_of(&out);
    assert_eq!(info["kind"], "mag", "{info}");
    assert_eq!(info["records"], 40);
    // A topic asked for by name is still refused when the log lacks it.
    let out = calib(&["info", &fixture("ulog-mag-only.ulg"), "--topic", "sensor_accel"]);
    assert!(!out.status.success());
    assert!(
        String::from_utf8_lossy(&out.stderr).contains("no sensor_accel data"),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}
