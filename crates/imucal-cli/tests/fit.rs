//! `calib fit` and `calib compare-g` on the course's recordings and simulated logs: the
//! course's numbers, the JSON contract, σ, the models and the summary above 10,000 points.
//! The course recordings come from `../shared/course-data` (loudly skipped when absent; a
//! failure under CI).
#![allow(clippy::unwrap_used, clippy::panic, clippy::needless_range_loop)]

use serde_json::Value;

mod common;
use common::{cal_flags, calib, close, course, json_of, nums, temp, warning_codes};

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

#[test]
fn a_failing_fit_prints_its_reason_instead_of_parameters() {
    // Points of one face: the verdict fails.
    let points = temp("one-face.txt");
    let text =
        "9.8 0 0\n9.79 0.1 0\n9.8 0 0.1\n9.81 0.05 0.05\n9.8 -0.05 0.05\n9.79 0.05 -0.05\n9.8 0.1 0.1\n";
    std::fs::write(&points, text).unwrap();
    let ardupilot = temp("one-face.param");
    let out = calib(&["fit", "acc", points.to_str().unwrap(), "--ardupilot", ardupilot.to_str().unwrap()]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("verdict: Fail"), "{stdout}");
    assert!(
        stdout.contains("PX4 parameters: none, nothing is written to the board after a failing fit"),
        "{stdout}"
    );
    assert!(!stdout.contains("CAL_ACC0_"), "no board value is printed after a Fail: {stdout}");
    assert!(!ardupilot.exists(), "no ArduPilot file is written after a Fail");
    assert!(
        String::from_utf8_lossy(&out.stderr).contains("nothing written to"),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let json = json_of(&calib(&["fit", "acc", points.to_str().unwrap(), "--json"]));
    assert_eq!(json["px4_params"], serde_json::json!([]));
    assert_eq!(json["px4_unwritable"]["code"], "board.verdict_fail");
}

#[test]
fn a_flight_log_cap_stops_lm_early_and_keeps_the_field_from_the_data() {
    // A real log's magnetometer: 18 headings within a few degrees of one direction.
    let cap = concat!(env!("CARGO_MANIFEST_DIR"), "/../imucal/tests/fixtures/flight-mag-cap.txt");
    let json = json_of(&calib(&["fit", "mag", cap, "--json"]));
    let report = &json["report"];
    assert_eq!(report["verdict"]["level"], "fail");
    assert_eq!(report["termination"], "undetermined", "{}", report["termination"]);
    assert!(report["iterations"].as_u64().unwrap() < 100, "{}", report["iterations"]);
    let codes = warning_codes(&json);
    assert!(codes.contains(&"fit.undetermined"), "{codes:?}");
    // The field is the data's own 0.548 gauss, not a radius the undetermined scale made up.
    assert!(!codes.contains(&"check.mag_units"), "{codes:?}");
    assert_eq!(json["px4_params"], serde_json::json!([]));
}
