//! `calib fit gyro` and `calib allan` on tables the simulator writes: the whole IMU of a
//! still-and-turn session, the noise of a still one, and the errors of tables that lack
//! something.
#![allow(clippy::unwrap_used, clippy::panic)]

mod common;

use std::path::PathBuf;

use common::{calib, json_of, nums};
use imucal::simulate::{simulate_imu, ImuSimOptions};
use nalgebra::Vector3;

/// A table `time,x,y,z[,x,y,z]` of the vectors in `columns`, at 100 Hz, in a temp folder.
fn table(name: &str, columns: &[&[Vector3<f64>]]) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("imucal-imu-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut text = String::from("time");
    for (k, _) in columns.iter().enumerate() {
        text += &format!(",x{k},y{k},z{k}");
    }
    text += "\n";
    for i in 0..columns[0].len() {
        text += &format!("{:.3}", i as f64 / 100.0);
        for c in columns {
            text += &format!(",{},{},{}", c[i].x, c[i].y, c[i].z);
        }
        text += "\n";
    }
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn fit_gyro_gives_back_a_simulated_imu_from_one_table_or_two() {
    let s = simulate_imu(21, &ImuSimOptions::default());
    let both = table("both.csv", &[&s.acc, &s.gyro]);
    let out = calib(&["fit", "gyro", both.to_str().unwrap(), "--json"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let j = json_of(&out);
    assert_eq!(j["intervals"].as_array().unwrap().len(), s.still.len());
    let scale = nums(&j["gyro"]["model"]["scale"]);
    for i in 0..3 {
        assert!((scale[i] / s.gyro_truth.scale[i] - 1.0).abs() < 0.01, "K{i}: {scale:?}");
    }
    let px4 = j["px4_params"].as_array().unwrap();
    assert_eq!(px4[0][0], "CAL_GYRO0_XOFF");
    assert!((px4[0][1].as_f64().unwrap() + s.gyro_truth.bias[0]).abs() < 1e-3);
    // The same session as two tables, as imu_tk keeps it: the same numbers.
    let (acc, gyro) = (table("acc.csv", &[&s.acc]), table("gyro.csv", &[&s.gyro]));
    let two = calib(&["fit", "gyro", acc.to_str().unwrap(), gyro.to_str().unwrap(), "--json"]);
    assert_eq!(json_of(&two)["gyro"], j["gyro"]);
    // And as a table a teacher reads.
    let text = calib(&["fit", "gyro", both.to_str().unwrap()]);
    let text = String::from_utf8(text.stdout).unwrap();
    assert!(text.contains("15 still intervals") && text.contains("CAL_GYRO0_ZOFF"), "{text}");
    // The accelerometer as imu_tk fits it unless --model says otherwise.
    assert!(text.contains("model tri") && text.contains("mis_zx"), "{text}");
    assert_eq!(j["acc"]["model"], "tri");
    let diag = json_of(&calib(&["fit", "gyro", both.to_str().unwrap(), "--model", "diag", "--json"]));
    assert_eq!(diag["acc"]["param_names"].as_array().unwrap().len(), 6);
}

#[test]
fn fit_gyro_names_a_table_without_a_gyroscope() {
    let s = simulate_imu(22, &ImuSimOptions { turns: 3, ..ImuSimOptions::default() });
    let acc = table("acc-only.csv", &[&s.acc]);
    refused_for_no_gyroscope(&calib(&["fit", "gyro", acc.to_str().unwrap()]));
}

/// calib stopped with exit code 1 and said the recording has no gyroscope.
fn refused_for_no_gyroscope(out: &std::process::Output) {
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("no gyroscope"), "{stderr}");
}

#[test]
fn allan_reads_the_white_noise_of_a_still_table() {
    let mut rng = imucal::simulate::Rng::new(23);
    // White noise of 0.01 unit/√Hz at 100 Hz: σ = 0.1 per sample.
    let still: Vec<Vector3<f64>> =
        (0..60_000).map(|_| Vector3::new(0.0, 0.0, 9.8) + 0.1 * rng.normal3()).collect();
    let path = table("still.csv", &[&still]);
    let out = calib(&["allan", path.to_str().unwrap(), "--json"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let axes = json_of(&out);
    for a in axes.as_array().unwrap() {
        let n = a["figures"]["white"].as_f64().unwrap();
        assert!((n / 0.01 - 1.0).abs() < 0.05, "{}: N = {n}", a["axis"]);
        assert!(a["figures"]["random_walk"].is_null(), "{a}");
    }
}

#[test]
fn allan_of_both_sensors_suggests_ekf2_noises_and_writes_kalibrs_yaml() {
    let mut rng = imucal::simulate::Rng::new(24);
    // 0.02 m/s²/√Hz and 0.002 rad/s/√Hz at 100 Hz: σ = 0.2 and 0.02 per sample.
    let acc: Vec<Vector3<f64>> =
        (0..60_000).map(|_| Vector3::new(0.0, 0.0, 9.8) + 0.2 * rng.normal3()).collect();
    let gyro: Vec<Vector3<f64>> = (0..60_000).map(|_| 0.02 * rng.normal3()).collect();
    let path = table("still-imu.csv", &[&acc, &gyro]);
    let yaml = path.with_extension("yaml");
    let out = calib(&["allan", path.to_str().unwrap(), "--kalibr", yaml.to_str().unwrap(), "--json"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let j = json_of(&out);
    let density = j["kalibr"]["gyroscope_noise_density"].as_f64().unwrap();
    assert!((density / 0.002 - 1.0).abs() < 0.1, "N = {density}");
    let ekf2 = j["ekf2"].as_array().unwrap();
    assert_eq!((ekf2[1]["name"].as_str(), ekf2[1]["unit"].as_str()), (Some("EKF2_ACC_NOISE"), Some("m/s²")));
    // EKF2 takes the density over its 10 ms step: ×10.
    let acc_noise = ekf2[1]["value"].as_f64().unwrap();
    assert!((acc_noise / 0.2 - 1.0).abs() < 0.1, "EKF2_ACC_NOISE = {acc_noise}");
    let text = std::fs::read_to_string(&yaml).unwrap();
    let line = text.lines().find(|l| l.starts_with("accelerometer_noise_density:")).unwrap();
    let written: f64 = line.split_whitespace().nth(1).unwrap().parse().unwrap();
    assert!((written / 0.02 - 1.0).abs() < 0.1, "{text}");
    assert!(text.contains("update_rate: 100.0"), "{text}");
}

#[test]
fn allan_names_a_kalibr_export_without_a_gyroscope() {
    let mut rng = imucal::simulate::Rng::new(25);
    let acc: Vec<Vector3<f64>> = (0..2_000).map(|_| 0.1 * rng.normal3()).collect();
    let path = table("still-acc.csv", &[&acc]);
    refused_for_no_gyroscope(&calib(&["allan", path.to_str().unwrap(), "--kalibr", "/tmp/never.yaml"]));
}

#[test]
fn fit_gyro_plot_writes_the_session_the_turns_and_the_noise() {
    let s = simulate_imu(22, &ImuSimOptions::default());
    let both = table("plot.csv", &[&s.acc, &s.gyro]);
    let dir = std::env::temp_dir().join(format!("imucal-imu-plot-{}", std::process::id()));
    let out = calib(&["fit", "gyro", both.to_str().unwrap(), "--json", "--plot", dir.to_str().unwrap()]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let turns = json_of(&out)["gyro"]["angles_after_deg"].as_array().unwrap().len();
    let svg = |name: &str| std::fs::read_to_string(dir.join(name)).unwrap();
    assert!(svg("series.svg").contains("gyroscope, as logged"));
    // One filled circle per turn after the fit (the legend's key is a square).
    assert_eq!(svg("turns.svg").matches("<circle").count(), 2 * turns, "a circle per turn, before and after");
    assert!(svg("allan.svg").contains("cluster time τ (s)"));
}

#[test]
fn fit_gyro_reads_the_same_session_from_an_ardupilot_dataflash_log() {
    // A student's session as its table, and as the IMU messages of a DataFlash log written
    // by the generator (float32 values, TimeUS stamps, no calibration applied).
    let dir = std::env::temp_dir().join(format!("imucal-imu-df-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (csv, bin) = (dir.join("session.csv"), dir.join("session.bin"));
    let out = calib(&["exercise", "data", "gyro-basic", "--student", "df-1", "--out", csv.to_str().unwrap()]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let generator = concat!(env!("CARGO_MANIFEST_DIR"), "/../imucal/tests/fixtures/gen_dataflash.py");
    let status = std::process::Command::new("python3")
        .args([generator, "--imu-session", csv.to_str().unwrap(), bin.to_str().unwrap()])
        .status()
        .unwrap();
    assert!(status.success());
    let from_table = json_of(&calib(&["fit", "gyro", csv.to_str().unwrap(), "--json"]));
    let from_log = json_of(&calib(&["fit", "gyro", bin.to_str().unwrap(), "--json"]));
    assert_eq!(
        from_log["intervals"].as_array().unwrap().len(),
        from_table["intervals"].as_array().unwrap().len()
    );
    // The log's float32 values move the fit by rounding only.
    for (a, b) in nums(&from_log["gyro"]["params"]).iter().zip(nums(&from_table["gyro"]["params"])) {
        assert!((a - b).abs() < 1e-6, "{a} against {b}");
    }
    for (a, b) in
        nums(&from_log["gyro"]["model"]["bias"]).iter().zip(nums(&from_table["gyro"]["model"]["bias"]))
    {
        assert!((a - b).abs() < 1e-8, "bias {a} against {b}");
    }
}
