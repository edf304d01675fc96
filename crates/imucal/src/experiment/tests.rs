use std::ops::ControlFlow;

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use nalgebra::Vector3;

use super::*;
use crate::experiment::checks::distinct_poses;
use crate::experiment::file::Experiment;
use crate::experiment::request::KnownAnswer;
use crate::fit::{Level, Start};
use crate::samples::Samples;

use crate::simulate::Rng;

/// `n` points on a sphere of radius `r` through `K (x + b)` undone, with noise σ.
fn sphere(n: usize, r: f64, k: [f64; 3], b: [f64; 3], sigma: f64, seed: u64) -> Vec<Vector3<f64>> {
    let mut rng = Rng::new(seed);
    (0..n)
        .map(|i| {
            let z = 1.0 - 2.0 * (i as f64 + 0.5) / n as f64;
            let phi = i as f64 * 2.399_963_229_728_653;
            let s = (1.0 - z * z).sqrt();
            let h = r * Vector3::new(s * phi.cos(), s * phi.sin(), z);
            Vector3::from_fn(|a, _| h[a] / k[a] - b[a] + sigma * rng.normal())
        })
        .collect()
}

fn as_points(request: &Request) -> Request {
    Request { points: PointSource::AsIs, ..request.clone() }
}

fn acc_outcome(points: &[Vector3<f64>], g: f64) -> Outcome {
    let req = as_points(&Request { g, ..Request::default() });
    calibrate_acc(&Samples::from_vectors(points), &req, &mut |_| ControlFlow::Continue(())).unwrap()
}

fn mag_outcome(points: &[Vector3<f64>]) -> Outcome {
    // The closed-form start: from the identity, LM can run off to a huge sphere when the
    // offset is larger than the field.
    let req = Request { start: Start::ClosedForm, ..Request::default() };
    calibrate_mag(&Samples::from_vectors(points), &req, &mut |_| ControlFlow::Continue(())).unwrap()
}

fn codes(o: &Outcome) -> Vec<&str> {
    o.warnings.iter().map(|n| n.code).collect()
}

#[test]
fn a_good_magnetometer_passes_and_noise_above_16_mgauss_fails() {
    // 0.5 gauss field; noise σ per axis gives a radial RMS of about σ.
    let b = [0.1, -0.05, 0.2];
    let quiet = mag_outcome(&sphere(120, 0.5, [1.02, 0.98, 1.0], b, 0.002, 1));
    assert_eq!(quiet.report.verdict.level, Level::Pass, "{:?} {:?}", quiet.report.verdict, codes(&quiet));
    // The RMS in mGauss is the radial noise, ≈ 2 mGauss here: well inside 16.
    let rms_mg = quiet.report.rms_after * quiet.mean_norm.unwrap() * 1000.0;
    assert!((1.0..3.0).contains(&rms_mg), "{rms_mg}");
    let noisy = mag_outcome(&sphere(120, 0.5, [1.02, 0.98, 1.0], b, 0.03, 2));
    assert_eq!(noisy.report.verdict.level, Level::Fail);
    assert!(codes(&noisy).contains(&"check.mag_rms"), "{:?}", codes(&noisy));
    let note = noisy.warnings.iter().find(|n| n.code == "check.mag_rms").unwrap();
    assert!(note.en.contains("mGauss") && note.zh.contains("毫高斯"));
}

#[test]
fn magnetometer_offsets_are_bounded_like_px4() {
    let warn = mag_outcome(&sphere(120, 0.5, [1.0; 3], [0.8, 0.0, 0.0], 0.001, 3));
    assert!(
        codes(&warn).contains(&"check.mag_offset_large"),
        "{:?} {:?} {:?}",
        codes(&warn),
        warn.bias_gauss,
        warn.mean_norm
    );
    assert_eq!(warn.report.verdict.level, Level::Warn);
    let fail = mag_outcome(&sphere(120, 0.5, [1.0; 3], [0.0, -1.5, 0.0], 0.001, 4));
    assert!(codes(&fail).contains(&"check.mag_offset_max"), "{:?} {:?}", codes(&fail), fail.bias_gauss);
    assert_eq!(fail.report.verdict.level, Level::Fail);
}

#[test]
fn magnetometer_in_microtesla_or_counts_is_named() {
    // 50 µT written as if it were gauss.
    let ut = mag_outcome(&sphere(120, 50.0, [1.0; 3], [1.0, 2.0, -1.0], 0.1, 5));
    assert!(codes(&ut).contains(&"check.mag_units"));
    assert!(ut.report.verdict.reason.en.contains("µT"), "{}", ut.report.verdict.reason.en);
    let counts = mag_outcome(&sphere(120, 600.0, [1.0; 3], [10.0, 0.0, 0.0], 1.0, 6));
    assert!(counts.report.verdict.reason.en.contains("raw counts"));
}

#[test]
fn raw_counts_are_not_m_per_s2() {
    // An MPU6000 at ±8 g: 4096 counts per g.
    let pts = sphere(30, 4096.0, [1.0; 3], [20.0, -10.0, 5.0], 2.0, 7);
    let o = acc_outcome(&pts, 9.8);
    assert_eq!(o.report.verdict.level, Level::Fail);
    assert!(codes(&o).contains(&"check.acc_raw_counts"), "{:?}", codes(&o));
    // The analysis experiment (m/s² fitted to g = 1) is not a units error.
    let g1 = acc_outcome(&sphere(30, 9.8, [1.0; 3], [0.1, 0.0, 0.0], 0.005, 8), 1.0);
    assert!(!codes(&g1).iter().any(|c| c.starts_with("check.acc")), "{:?}", codes(&g1));
}

#[test]
fn repeated_poses_are_counted() {
    let base = sphere(12, 9.8, [1.0; 3], [0.1, 0.2, -0.1], 0.003, 9);
    assert_eq!(distinct_poses(&base), Some(12));
    let mut doubled = base.clone();
    doubled.extend(base.iter().take(4).map(|p| p + Vector3::new(0.01, 0.0, 0.0)));
    assert_eq!(distinct_poses(&doubled), Some(12));
    let o = acc_outcome(&doubled, 9.8);
    assert!(codes(&o).contains(&"check.duplicate_points"), "{:?}", codes(&o));
    assert_ne!(o.report.verdict.level, Level::Pass);
    // Four poses repeated three times: fewer poses than the diag model's 6 parameters.
    let few: Vec<Vector3<f64>> = base.iter().take(4).cycle().take(12).copied().collect();
    assert_eq!(distinct_poses(&few), Some(4));
    let o = acc_outcome(&few, 9.8);
    assert_eq!(o.report.verdict.level, Level::Fail);
    assert!(codes(&o).contains(&"check.too_few_poses"), "{:?}", codes(&o));
    // A dense stream stops the count early instead of comparing every pair.
    assert_eq!(distinct_poses(&sphere(5000, 9.8, [1.0; 3], [0.0; 3], 0.003, 10)), None);
}

/// An outcome and the same fit as a summary (`per_point_max` below its point count).
fn full_and_summary(samples: &Samples, request: &Request, run: Experiment) -> (Outcome, Outcome) {
    let go = |r: &Request| run(samples, r, &mut |_| ControlFlow::Continue(())).unwrap();
    (go(request), go(&Request { per_point_max: Some(samples.len() - 1), ..request.clone() }))
}

/// The summary is the same fit to the bit, without the per-point vectors; the full outcome's
/// vectors agree with the summary's RMS and costs.
fn assert_summary_of(full: &Outcome, summary: &Outcome) {
    let n = full.points.len();
    assert!(summary.calibrated.is_empty() && summary.point_norms.is_empty() && summary.indices.is_empty());
    assert!(summary.report.residuals_before.is_empty() && summary.report.residuals_after.is_empty());
    assert_eq!(summary.points, full.points);
    let mut report = full.report.clone();
    let (before, after) =
        (std::mem::take(&mut report.residuals_before), std::mem::take(&mut report.residuals_after));
    assert_eq!(summary.report, report);
    assert_eq!(
        [full.calibrated.len(), full.point_norms.len(), full.indices.len(), before.len(), after.len()],
        [n; 5]
    );
    let rms = |r: &[f64]| (r.iter().map(|v| v * v).sum::<f64>() / r.len() as f64).sqrt();
    assert!(
        (rms(&after) / full.report.rms_after - 1.0).abs() < 1e-12,
        "{} {}",
        rms(&after),
        full.report.rms_after
    );
    assert!((rms(&before) / full.report.rms_before - 1.0).abs() < 1e-12);
    assert_eq!(summary.cost_px4, full.cost_px4);
    assert_eq!(summary.px4_params, full.px4_params);
    assert_eq!(summary.warnings, full.warnings);
}

#[test]
fn a_summary_is_the_same_fit_without_its_per_point_vectors() {
    // Magnetometer, with PX4's symmetric calibration to undo.
    let points = sphere(400, 0.5, [1.02, 0.98, 1.0], [0.1, -0.05, 0.2], 0.002, 11);
    let cal = crate::px4::MagCal {
        off: [0.02, -0.01, 0.03],
        scale: [1.0, 1.01, 0.99],
        odiag: [0.005, 0.0, -0.004],
    };
    let cal = crate::px4::Calibration { mag: Some(cal), acc: None };
    let request = Request {
        model: crate::fit::model::ModelKind::Sym,
        undo: crate::px4::Undo::Px4,
        start: Start::ClosedForm,
        cal,
        ..Request::default()
    };
    let samples = Samples::from_vectors(&points);
    let (full, summary) = full_and_summary(&samples, &request, calibrate_mag);
    assert_summary_of(&full, &summary);
    assert_eq!(summary.residuals_px4, Some(Vec::new()));
    let px4 = full.residuals_px4.as_deref().unwrap();
    assert_eq!(px4.len(), 400);
    assert_eq!(full.cost_px4, Some(px4.iter().map(|r| r * r).sum()));
    // Accelerometer, every record a point.
    let points = sphere(300, 9.8, [1.01, 0.99, 1.0], [0.1, 0.2, -0.1], 0.003, 12);
    let request = as_points(&Request::default());
    let (full, summary) = full_and_summary(&Samples::from_vectors(&points), &request, calibrate_acc);
    assert_summary_of(&full, &summary);
    assert_eq!(full.indices, (0..300).collect::<Vec<_>>());
}

#[test]
fn a_sample_fitted_with_its_truth_is_compared_in_the_truths_units() {
    for mag in [false, true] {
        let sample = crate::experiment::sample(mag, 7).unwrap();
        // The page sends back the whole truth it was given; the request reads its answer.
        let json = serde_json::to_string(&sample.truth).unwrap();
        let truth: KnownAnswer = serde_json::from_str(&json).unwrap();
        assert_eq!(truth, KnownAnswer::from(&sample.truth));
        let loaded = crate::io::input::load(&sample.bytes).unwrap();
        let request =
            Request { cal: sample.truth.cal.calibration(), truth: Some(truth), ..Request::default() };
        let run = |request: &Request| {
            let progress = &mut |_: &crate::fit::lm::Iteration| ControlFlow::Continue(());
            if mag {
                calibrate_mag_file(&loaded, request, progress)
            } else {
                calibrate_acc_file(&loaded, request, progress)
            }
            .unwrap()
        };
        let (unit, tol_b) = if mag { ("gauss", 0.01) } else { ("m/s²", 0.03) };
        let outcome = run(&request);
        let c = outcome.truth.clone().expect("a comparison");
        assert_eq!((c.bias_unit, c.scale_true, c.bias_true), (unit, truth.scale, truth.bias));
        for i in 0..3 {
            assert!((c.scale_fitted[i] / c.scale_true[i] - 1.0).abs() < 0.003, "{mag} {c:?}");
            assert!((c.bias_fitted[i] - c.bias_true[i]).abs() < tol_b, "{mag} {c:?}");
        }
        let without = run(&Request { truth: None, ..request });
        assert_eq!(without.truth, None);
    }
}
