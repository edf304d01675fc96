//! The course's published numbers, from its own recordings in `../shared/course-data`,
//! through the same pipeline the page and `calib` use. Two independent references: the
//! README's table (4 decimals) and SciPy's MINPACK results in `minpack-course.json`
//! (written by `fixtures/gen_minpack.py` from the same files; results only, never data).
#![allow(clippy::unwrap_used, clippy::panic, clippy::needless_range_loop)]

// Every #[test] also runs in wasm32, under wasm-bindgen-test in Node (`make test-node`).
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

mod common;

use std::collections::BTreeMap;
use std::ops::ControlFlow;

use imucal::experiment::{self, PointSource, Request};
use imucal::io::input;
use imucal::px4::Calibration;
use serde_json::Value;

fn minpack() -> Value {
    serde_json::from_str(include_str!("fixtures/minpack-course.json")).unwrap()
}

fn params_of(v: &Value) -> Vec<f64> {
    v["params"].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect()
}

fn course_acc_cal() -> Calibration {
    let map: BTreeMap<String, f64> = [
        ("CAL_ACC0_XOFF", -0.006),
        ("CAL_ACC0_YOFF", -0.265),
        ("CAL_ACC0_ZOFF", -0.136),
        ("CAL_ACC0_XSCALE", 0.992),
        ("CAL_ACC0_YSCALE", 0.999),
        ("CAL_ACC0_ZSCALE", 0.994),
    ]
    .into_iter()
    .map(|(k, v)| (k.to_string(), v))
    .collect();
    Calibration::from_params(&map).unwrap()
}

fn course_mag_cal() -> Calibration {
    let map: BTreeMap<String, f64> = [
        ("CAL_MAG0_XOFF", 0.064),
        ("CAL_MAG0_YOFF", 0.014),
        ("CAL_MAG0_ZOFF", -0.053),
        ("CAL_MAG0_XSCALE", 1.0),
        ("CAL_MAG0_YSCALE", 1.0),
        ("CAL_MAG0_ZSCALE", 1.0),
    ]
    .into_iter()
    .map(|(k, v)| (k.to_string(), v))
    .collect();
    Calibration::from_params(&map).unwrap()
}

fn assert_4dp(found: &[f64], published: &[f64], what: &str) {
    for (i, (f, p)) in found.iter().zip(published).enumerate() {
        assert!((f - p).abs() <= 0.5e-4 + 1e-12, "{what}[{i}]: found {f:.6}, the course publishes {p}");
    }
}

fn assert_rel(found: &[f64], reference: &[f64], tol: f64, what: &str) {
    for (i, (f, r)) in found.iter().zip(reference).enumerate() {
        assert!((f - r).abs() <= tol * r.abs().max(1e-3), "{what}[{i}]: found {f:e}, MINPACK {r:e}");
    }
}

fn no_progress() -> impl FnMut(&imucal::fit::lm::Iteration) -> ControlFlow<()> {
    |_| ControlFlow::Continue(())
}

#[test]
fn accelerometer_from_the_log_matches_the_course_at_g_9_8_and_1() {
    let Some(bytes) = common::course_file("e_acc1_A.bin") else { return };
    let loaded = input::load(&bytes).unwrap();
    let request = Request { cal: course_acc_cal(), ..Request::default() };
    let out = experiment::calibrate_acc(&loaded.samples, &request, &mut no_progress()).unwrap();
    assert_eq!(out.source, PointSource::Logged);
    assert_eq!(out.report.points, 10);
    assert_4dp(&out.report.scale, &[0.9912, 0.9974, 0.9947], "K (g = 9.8)");
    assert_4dp(&out.report.bias, &[0.0168, 0.2691, 0.1253], "b (g = 9.8)");
    assert!((out.report.cost_before - 0.3376).abs() < 0.5e-4, "cost before {}", out.report.cost_before);
    assert!((out.report.cost_after - 0.001049).abs() < 0.5e-6, "cost after {}", out.report.cost_after);
    assert_rel(&out.report.params, &params_of(&minpack()["acc_g98"]), 1e-6, "params vs MINPACK");

    let cmp = experiment::compare_g(&loaded.samples, &request).unwrap();
    assert_4dp(&cmp.g1.report.scale, &[0.1011, 0.1018, 0.1015], "K (g = 1)");
    assert_4dp(&cmp.g1.report.bias, &[0.0168, 0.2691, 0.1253], "b (g = 1)");
    assert!((cmp.g1.report.cost_before - 792.4).abs() < 0.05);
    assert!((cmp.g1.report.cost_after - 1.092e-5).abs() < 0.5e-8);
    for i in 0..3 {
        assert!((cmp.scale_ratio[i] - 9.8).abs() < 1e-6, "K ratio {}", cmp.scale_ratio[i]);
        assert!(cmp.bias_difference[i].abs() < 1e-7, "b difference {}", cmp.bias_difference[i]);
    }
}

#[test]
fn accelerometer_from_accraw_mat_equals_minpack_to_1e_8() {
    let Some(bytes) = common::course_file("AccRaw.mat") else { return };
    let loaded = input::load(&bytes).unwrap();
    assert_eq!(loaded.variable.as_deref(), Some("AccRaw"));
    // Already undone: no CAL parameters; 10 records are taken as the points.
    let out = experiment::calibrate_acc(&loaded.samples, &Request::default(), &mut no_progress()).unwrap();
    assert_eq!(out.source, PointSource::AsIs);
    let reference = &minpack()["acc_g98"];
    assert_rel(&out.report.params, &params_of(reference), 1e-8, "params");
    assert_rel(&[out.report.cost_after], &[reference["cost"].as_f64().unwrap()], 1e-8, "cost");
    let g1 = experiment::calibrate_acc(
        &loaded.samples,
        &Request { g: 1.0, ..Request::default() },
        &mut no_progress(),
    )
    .unwrap();
    assert_rel(&g1.report.params, &params_of(&minpack()["acc_g1"]), 1e-8, "params g = 1");
}

#[test]
fn accelerometer_points_undone_from_the_log_equal_accraw_mat() {
    let (Some(bin), Some(mat)) = (common::course_file("e_acc1_A.bin"), common::course_file("AccRaw.mat"))
    else {
        return;
    };
    let log = input::load(&bin).unwrap();
    let raw = input::load(&mat).unwrap();
    let request = Request { cal: course_acc_cal(), ..Request::default() };
    let out = experiment::calibrate_acc(&log.samples, &request, &mut no_progress()).unwrap();
    let expected = raw.samples.vectors(0);
    assert_eq!(out.points.len(), expected.len());
    for (p, e) in out.points.iter().zip(&expected) {
        for i in 0..3 {
            assert!((p[i] - e[i]).abs() < 1e-12, "{p:?} vs {e:?}");
        }
    }
}

#[test]
fn magnetometer_matches_the_course_and_minpack() {
    let Some(bytes) = common::course_file("e3_m_A.bin") else { return };
    let loaded = input::load(&bytes).unwrap();
    let request = Request { cal: course_mag_cal(), ..Request::default() };
    let out = experiment::calibrate_mag(&loaded.samples, &request, &mut no_progress()).unwrap();
    let reference = &minpack()["mag"];
    assert!((out.mean_norm.unwrap() - 0.47174).abs() < 0.5e-5);
    assert_4dp(&out.report.scale, &[0.9853, 1.0202, 1.0004], "K");
    assert_4dp(&out.report.bias, &[-0.1448, -0.0334, 0.0898], "b (normalised)");
    assert!((out.report.cost_before - 2.7905).abs() < 0.5e-4);
    assert!((out.report.cost_after - 0.4698).abs() < 0.5e-4);
    assert!((out.cost_px4.unwrap() - 0.5521).abs() < 0.5e-4, "PX4's own cost {}", out.cost_px4.unwrap());
    assert_rel(&out.report.params, &params_of(reference), 1e-8, "params vs MINPACK");
    let gauss = out.bias_gauss.unwrap();
    for i in 0..3 {
        assert!((gauss[i] - out.report.bias[i] * out.mean_norm.unwrap()).abs() < 1e-15);
    }
}

#[test]
fn magraw_mat_holds_the_same_samples_as_the_log() {
    let (Some(bin), Some(mat)) = (common::course_file("e3_m_A.bin"), common::course_file("MagRaw.mat"))
    else {
        return;
    };
    let a = input::load(&bin).unwrap();
    let b = input::load(&mat).unwrap();
    assert_eq!(a.samples.values, b.samples.values);
}

#[test]
fn attitude_is_the_same_with_the_g_9_8_and_g_1_calibrations() {
    let (Some(bin), Some(acc)) = (common::course_file("e_acc1_A.bin"), common::course_file("accdata.mat"))
    else {
        return;
    };
    let log = input::load(&bin).unwrap();
    let request = Request { cal: course_acc_cal(), ..Request::default() };
    let cmp = experiment::compare_g(&log.samples, &request).unwrap();
    let rotation = input::load(&acc).unwrap();
    assert_eq!(rotation.samples.len(), 1501);
    let sign = imucal::attitude::BiasSign::Fit;
    let a = experiment::attitude(&rotation.samples, &cmp.g98.report.error_model(), sign, None).unwrap();
    let b = experiment::attitude(&rotation.samples, &cmp.g1.report.error_model(), sign, None).unwrap();
    assert_eq!((a.records, a.index.len(), a.index[1500]), (1501, 1501, 1500));
    let worst = a
        .pitch
        .iter()
        .zip(&b.pitch)
        .chain(a.roll.iter().zip(&b.roll))
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max);
    // The fits agree to ~1e-9 relative, so the angles do too.
    assert!(worst < 1e-7, "pitch/roll differ by {worst} rad");
    // The core's comparison says the same, in degrees, and thins by record number.
    let both = experiment::compare_attitude(&cmp, &rotation.samples, sign, Some(400)).unwrap();
    assert!(
        (both.max_pitch_difference_deg.max(both.max_roll_difference_deg) - worst.to_degrees()).abs() < 1e-12
    );
    assert_eq!(both.g98.records, 1501);
    assert!(both.g98.index.len() <= 400 && both.g98.index.len() == both.g1.pitch.len());
    assert_eq!(both.g98.index[1] - both.g98.index[0], 1501usize.div_ceil(400));
    assert!((cmp.scale_ratio[0] - 9.8).abs() < 1e-6, "{:?}", cmp.scale_ratio);
    let span = a.pitch.iter().fold(0.0f64, |m, p| m.max(p.abs()));
    assert!(span > 0.2, "the recording rotates the board: max |pitch| {span}");
}
