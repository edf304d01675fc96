//! `calib fit flight`: the generated PX4 flight (`fixtures/gen_flight.py`), its JSON, text,
//! per-point file and ArduPilot file, and the norm fit a log without attitude falls back to.
#![allow(clippy::unwrap_used, clippy::panic)]

mod common;

use common::{calib, json_of, nums, temp};

const FLIGHT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../imucal/tests/fixtures/flight-px4.ulg");
const MAG_ONLY: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../imucal/tests/fixtures/ulog-mag-only.ulg");

#[test]
fn a_flight_gives_the_mounting_the_fits_and_both_autopilots_parameters() {
    let out = calib(&["fit", "flight", FLIGHT, "--json"]);
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    let j = json_of(&out);
    assert_eq!(j["orientation"]["used"], 2);
    assert_eq!(j["fits"].as_array().unwrap().len(), 8);
    let fit = &j["fits"][j["proposed"].as_u64().unwrap() as usize];
    assert_eq!(fit["variant"]["stage"], "soft_iron");
    let b = nums(&fit["offsets"]);
    let px4: Vec<(String, f64)> = serde_json::from_value(j["px4_params"].clone()).unwrap();
    let off: Vec<f64> = px4.iter().filter(|(n, _)| n.ends_with("OFF")).map(|p| p.1).collect();
    assert_eq!(off, b.iter().map(|v| -v).collect::<Vec<_>>());

    let csv = temp("flight-per-point.csv");
    let parm = temp("flight.parm");
    let out = calib(&[
        "fit",
        "flight",
        FLIGHT,
        "--per-point",
        csv.to_str().unwrap(),
        "--ardupilot",
        parm.to_str().unwrap(),
    ]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("mounting: configured 0 (none); best 2 (yaw 90°)"), "{text}");
    assert!(text.contains("→ offsets + soft iron + interference"), "{text}");
    assert!(text.contains("verdict: WARN"), "{text}");
    assert!(text.contains("CAL_MAG0_ROT = 2.000000"), "{text}");
    let rows = std::fs::read_to_string(&csv).unwrap();
    assert_eq!(rows.lines().count(), 1201);
    let parm = std::fs::read_to_string(&parm).unwrap();
    assert!(parm.lines().any(|l| l == "COMPASS_ORIENT,2"), "{parm}");
    assert!(parm.lines().any(|l| l == "COMPASS_MOTCT,2"), "{parm}");
}

#[test]
fn a_log_without_attitude_says_why_and_runs_the_norm_fit() {
    let out = calib(&["fit", "flight", MAG_ONLY]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("the log has no attitude (vehicle_attitude)"), "{err}");
    assert!(err.contains("running the norm fit instead"), "{err}");
    assert!(String::from_utf8_lossy(&out.stdout).contains("target ‖h‖ = 1 (normalised)"));
    // A place without a date is refused by the arguments.
    let out = calib(&["fit", "flight", FLIGHT, "--location", "63.4,10.4"]);
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn a_simulated_flight_is_calibrated_back_to_its_mounting() {
    let (log, truth) = (temp("sim-flight.ulg"), temp("sim-flight.json"));
    let out = calib(&[
        "simulate",
        "flight",
        "--seed",
        "2",
        "--out",
        log.to_str().unwrap(),
        "--truth",
        truth.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    let truth: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&truth).unwrap()).unwrap();
    let j = json_of(&calib(&["fit", "flight", log.to_str().unwrap(), "--json"]));
    assert_eq!(j["orientation"]["used"], truth["mounting"]);
    assert_eq!(j["verdict"]["level"], "pass");
    let out = calib(&["simulate", "flight", "--out", log.to_str().unwrap(), "--tlog"]);
    assert_eq!(out.status.code(), Some(2), "a flight is a ULog only");
}
