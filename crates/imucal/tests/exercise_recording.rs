//! An exercise on the student's own recording, on the course's real files: `e_acc1_A.bin`
//! with the CAL_* it was recorded with passes every rule; the same file with a pose's point
//! removed, with a pose repeated, with a `.params` lacking CAL_ACC0_*, or cut short, is
//! graded down with the reason (or refused). The modified files are built here from the real
//! one, never committed.
#![allow(clippy::unwrap_used, clippy::panic)]

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

mod common;

use std::collections::BTreeMap;

use imucal::exercise::{
    check_recording, expected, grade, json::Json, recording_data, student_data, Exercise, RecordingCheck,
    Rule,
};
use imucal::lang::Bilingual;

/// The course data README's SHA-256 of `e_acc1_A.bin`.
const ACC_SHA256: &str = "7c46edaf32c1da6d45469d9ebbbeee0d2b3efbe5fb08c823993a5504df69380e";
/// The course's CAL_* of `e_acc1_A.bin` (the course data README), as QGroundControl writes them.
const ACC_PARAMS: &str = "# Onboard parameters\n1\t1\tCAL_ACC0_XOFF\t-0.006\t9\n1\t1\tCAL_ACC0_YOFF\t-0.265\t9\n1\t1\tCAL_ACC0_ZOFF\t-0.136\t9\n1\t1\tCAL_ACC0_XSCALE\t0.992\t9\n1\t1\tCAL_ACC0_YSCALE\t0.999\t9\n1\t1\tCAL_ACC0_ZSCALE\t0.994\t9\n";
const MAG_PARAMS: &str = "1\t1\tCAL_MAG0_XOFF\t0.064\t9\n1\t1\tCAL_MAG0_YOFF\t0.014\t9\n1\t1\tCAL_MAG0_ZOFF\t-0.053\t9\n1\t1\tCAL_MAG0_XSCALE\t1\t9\n1\t1\tCAL_MAG0_YSCALE\t1\t9\n1\t1\tCAL_MAG0_ZSCALE\t1\t9\n1\t1\tCAL_MAG0_XODIAG\t0\t9\n1\t1\tCAL_MAG0_YODIAG\t0\t9\n1\t1\tCAL_MAG0_ZODIAG\t0\t9\n";
const HEADER: usize = 16;
const RECORD: usize = 24;

fn exercise(mag: bool) -> Exercise {
    let text = String::from_utf8(common::fixture("exercise-recording.json")).unwrap();
    let mut tree: serde_json::Value = serde_json::from_str(&text).unwrap();
    if mag {
        tree["experiment"] = "mag-design".into();
        tree["quantities"] = serde_json::json!([{"name": "K_x", "tolerance": 0.002}, {"name": "b_gauss_x", "tolerance": 0.002}]);
    }
    let tree: Json = serde_json::from_value(tree).unwrap();
    Exercise::from_json(&tree).unwrap()
}

fn failing(check: &RecordingCheck) -> Vec<(Rule, &'static str)> {
    check.findings.iter().filter(|f| !f.passed).map(|f| (f.rule, f.note.code)).collect()
}

/// The records (0-based) of the file's feature points: rows 4–6 not zero.
fn point_records(bin: &[u8]) -> Vec<usize> {
    bin[HEADER..]
        .chunks_exact(RECORD)
        .enumerate()
        .filter(|(_, r)| r[12..24].iter().any(|&b| b != 0))
        .map(|(k, _)| k)
        .collect()
}

#[test]
fn the_courses_own_recording_passes_every_rule() {
    let Some(bin) = common::course_file("e_acc1_A.bin") else { return };
    let ex = exercise(false);
    let check = check_recording(&ex, &bin, Some(ACC_PARAMS.as_bytes())).unwrap();
    assert_eq!(check.sha256, ACC_SHA256);
    assert_eq!((check.bytes, check.records), (440_488, 18_353));
    assert!(check.accepted, "{:#?}", failing(&check));
    assert_eq!((check.passed, check.total), (7, 7));
    let rules: Vec<Rule> = check.findings.iter().map(|f| f.rule).collect();
    use Rule::*;
    assert_eq!(rules, [Layout, Points, PointMeans, Distinct, Stillness, Faces, Params]);
    let measured: BTreeMap<Rule, f64> =
        check.findings.iter().map(|f| (f.rule, f.measured.unwrap())).collect();
    // The numbers the module docs quote for the course's file.
    assert_eq!((measured[&Layout], measured[&Points], measured[&Params]), (6.0, 10.0, 6.0));
    assert!(measured[&PointMeans] < 1e-5, "{}", measured[&PointMeans]);
    assert!((measured[&Distinct] - 5.40).abs() < 0.01, "{}", measured[&Distinct]);
    assert!((measured[&Stillness] - 0.0475).abs() < 0.0005, "{}", measured[&Stillness]);
    assert!((measured[&Faces] - 7.1).abs() < 0.05, "{}", measured[&Faces]);
    assert!(check.findings.iter().all(|f| f.number > 0 && !f.note.en.is_empty() && !f.note.zh.is_empty()));
    assert!(check.reason.is_none());

    // The answers are checked against the lab's fit of that file, with the .params' CAL_*:
    // the course's published K and b (course data README).
    let data = recording_data(&ex, "2024001", &bin, Some(ACC_PARAMS.as_bytes())).unwrap();
    assert_eq!(data.cal.len(), 6);
    let values = expected(&ex, &data).unwrap().values;
    for (name, course) in
        [("K_x", 0.9912), ("K_y", 0.9974), ("K_z", 0.9947), ("b_x", 0.0168), ("b_y", 0.2691)]
    {
        assert!((values[name] - course).abs() < 1e-3, "{name}: {} vs {course}", values[name]);
    }
    let answers: BTreeMap<String, String> =
        values.iter().map(|(k, v)| (k.clone(), format!("{v:.6}"))).collect();
    let g = grade(&ex, &data, &answers).unwrap();
    assert_eq!((g.score, g.total), (7, 7));
}

#[test]
fn a_recording_with_one_pose_missing_is_graded_down_with_the_reason() {
    let Some(mut bin) = common::course_file("e_acc1_A.bin") else { return };
    let records = point_records(&bin);
    assert_eq!(records.len(), 10);
    // The logger's point of the ninth pose (a tilted one: every face keeps a pose) removed:
    // rows 4–6 of its record zeroed.
    let at = HEADER + records[8] * RECORD;
    bin[at + 12..at + 24].fill(0);
    let check = check_recording(&exercise(false), &bin, Some(ACC_PARAMS.as_bytes())).unwrap();
    assert!(!check.accepted);
    assert_eq!(failing(&check), [(Rule::Points, "recording.points_missing")]);
    let reason = check.reason.unwrap();
    assert!(
        reason.en.starts_with("only 9 feature points (rows 4–6) where the logger keeps 10"),
        "{}",
        reason.en
    );
    assert!(reason.zh.starts_with("只有 9 个特征点"), "{}", reason.zh);
    assert_eq!(check.passed, 6);
    // The only pose with −x down removed: that face is named too.
    let Some(mut bin) = common::course_file("e_acc1_A.bin") else { return };
    let at = HEADER + records[4] * RECORD;
    bin[at + 12..at + 24].fill(0);
    let check = check_recording(&exercise(false), &bin, Some(ACC_PARAMS.as_bytes())).unwrap();
    assert_eq!(
        failing(&check),
        [(Rule::Points, "recording.points_missing"), (Rule::Faces, "recording.face_missing")]
    );
    let faces = &check.findings[5].note.en;
    assert!(faces.starts_with("no pose reads gravity along -x"), "{faces}");
}

#[test]
fn a_recording_with_two_poses_the_same_is_graded_down_with_the_reason() {
    let Some(mut bin) = common::course_file("e_acc1_A.bin") else { return };
    let records = point_records(&bin);
    // Pose 8 recorded again as pose 1: the 100 records ending at point 1, and the point,
    // copied over those ending at point 8.
    let (from, to) = (records[0], records[7]);
    let span = 100 * RECORD;
    let src = HEADER + (from + 1) * RECORD - span;
    let dst = HEADER + (to + 1) * RECORD - span;
    let copy = bin[src..src + span].to_vec();
    bin[dst..dst + span].copy_from_slice(&copy);
    let check = check_recording(&exercise(false), &bin, Some(ACC_PARAMS.as_bytes())).unwrap();
    assert_eq!(failing(&check), [(Rule::Distinct, "recording.same_pose")]);
    let reason = check.reason.unwrap();
    let want = format!("points 1 and 8 (records {} and {}) are the same pose", from + 1, to + 1);
    assert!(reason.en.starts_with(&want), "{}", reason.en);
    assert!(reason.zh.starts_with("第 1 和第 8 个特征点"), "{}", reason.zh);
    let distinct = check.findings.iter().find(|f| f.rule == Rule::Distinct).unwrap();
    assert_eq!(distinct.measured, Some(0.0));
}

#[test]
fn a_params_file_without_the_accelerometers_calibration_is_named() {
    let Some(bin) = common::course_file("e_acc1_A.bin") else { return };
    let ex = exercise(false);
    let other = "1\t1\tCAL_MAG0_XOFF\t0.064\t9\n1\t1\tCAL_ACC0_XOFF\t-0.006\t9\n";
    let check = check_recording(&ex, &bin, Some(other.as_bytes())).unwrap();
    assert_eq!(failing(&check), [(Rule::Params, "recording.params_missing")]);
    let reason = check.reason.unwrap();
    assert!(
        reason.en.starts_with("the .params lacks CAL_ACC0_YOFF, CAL_ACC0_ZOFF, CAL_ACC0_XSCALE"),
        "{}",
        reason.en
    );
    // Half a calibration is never undone: the fit is of the data as logged.
    assert!(recording_data(&ex, "s", &bin, Some(other.as_bytes())).unwrap().cal.is_empty());
    let none = check_recording(&ex, &bin, None).unwrap();
    assert_eq!(failing(&none), [(Rule::Params, "recording.no_params")]);
}

#[test]
fn a_cut_or_foreign_file_is_refused_with_a_clear_error() {
    let Some(bin) = common::course_file("e_acc1_A.bin") else { return };
    let ex = exercise(false);
    let cut = check_recording(&ex, &bin[..bin.len() - 7], Some(ACC_PARAMS.as_bytes())).unwrap_err();
    assert_eq!(cut.code(), "exercise.truncated_recording");
    assert!(
        cut.to_string()
            .starts_with("the recording ends inside a record (at byte 440464, 17 of its 24 bytes)"),
        "{cut}"
    );
    // The accelerometer's fields without points: each rule on the points says it measured nothing.
    let mut bare = bin.clone();
    for r in bare[HEADER..].chunks_exact_mut(RECORD) {
        r[12..].fill(0);
    }
    let none = check_recording(&ex, &bare, None).unwrap();
    let codes: Vec<&str> = none.findings.iter().map(|f| f.note.code).collect();
    assert_eq!(
        codes[1..6],
        [
            "recording.points_missing",
            "recording.no_points",
            "recording.no_points",
            "recording.no_points",
            "recording.no_points"
        ]
    );
    assert!(none.findings[2..6].iter().all(|f| f.measured.is_none() && !f.passed));
    let header = check_recording(&ex, &bin[..11], None).unwrap_err();
    assert_eq!(header.code(), "mwlog.truncated");
    let csv = check_recording(&ex, b"ax,ay,az\n0,0,9.8\n", None).unwrap_err();
    assert_eq!(csv.code(), "exercise.not_logger_file");
    assert_eq!(check_recording(&ex, b"", None).unwrap_err().code(), "input.empty");
    assert!(recording_data(&ex, "s", &bin[..bin.len() - 7], None).is_err());
    // The simulator's data do not exist for such an exercise: the student's file is needed.
    assert_eq!(student_data(&ex, "s").unwrap_err().code(), "exercise.recording_needed");
}

#[test]
fn the_courses_magnetometer_recording_passes_its_rules() {
    let Some(bin) = common::course_file("e3_m_A.bin") else { return };
    let ex = exercise(true);
    let check = check_recording(&ex, &bin, Some(MAG_PARAMS.as_bytes())).unwrap();
    assert!(check.accepted, "{:#?}", failing(&check));
    let rules: Vec<Rule> = check.findings.iter().map(|f| f.rule).collect();
    assert_eq!(rules, [Rule::Layout, Rule::Samples, Rule::Spacing, Rule::Coverage, Rule::Params]);
    let spacing = check.findings[2].measured.unwrap();
    assert!((spacing - 0.035).abs() < 0.001, "{spacing}");
    // The accelerometer's recording is not the magnetometer's layout.
    let Some(acc) = common::course_file("e_acc1_A.bin") else { return };
    let wrong = check_recording(&ex, &acc, Some(MAG_PARAMS.as_bytes())).unwrap();
    assert_eq!(failing(&wrong)[0], (Rule::Layout, "recording.layout_fields"));
}
