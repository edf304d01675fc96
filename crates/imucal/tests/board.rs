//! The board in the loop, through the public API: the PX4 parameters a fit writes to a
//! board, read back from the one `.params` text the core writes and rounded to the float32
//! the board stores, make PX4's own correction of the raw capture reproduce the fitted
//! calibration; and fits PX4 cannot store, or that fail, are not offered for writing.
// Clippy's test allowances (clippy.toml) do not see wasm32's #[wasm_bindgen_test] as a test.
#![allow(clippy::unwrap_used, clippy::panic)]

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use std::collections::BTreeMap;
use std::ops::ControlFlow;

use imucal::experiment::{calibrate_acc, calibrate_mag, sample, Outcome, Request};
use imucal::fit::model::ModelKind;
use imucal::io::{input, params};
use imucal::px4::{apply_acc, apply_mag, AccCal, MagCal, Undo};
use nalgebra::Vector3;

fn fit(mag: bool, seed: u64, model: ModelKind) -> Outcome {
    let s = sample(mag, seed).unwrap();
    let samples = input::load(&s.bytes).unwrap().samples;
    let request = Request { cal: s.truth.cal.calibration(), undo: Undo::Px4, model, ..Request::default() };
    let mut go = |_: &imucal::fit::lm::Iteration| ControlFlow::Continue(());
    if mag {
        calibrate_mag(&samples, &request, &mut go).unwrap()
    } else {
        calibrate_acc(&samples, &request, &mut go).unwrap()
    }
}

/// The values as the board would hold them: through the `.params` text, as float32.
fn written(outcome: &Outcome) -> BTreeMap<String, f64> {
    let text = params::write(&params::ParamSet::from_real32(&outcome.px4_params));
    let set = params::read(text.as_bytes()).unwrap();
    assert_eq!(set.len(), outcome.px4_params.len());
    for (name, value) in &outcome.px4_params {
        let stored = set.get(name).unwrap();
        assert_eq!(stored as f32, *value as f32, "{name}: the text carries the float32 the board stores");
    }
    set.0.iter().map(|(n, p)| (n.clone(), p.value)).collect()
}

fn vectors(flat: &[[f64; 3]]) -> Vec<Vector3<f64>> {
    flat.iter().map(|p| Vector3::from(*p)).collect()
}

#[test]
fn the_accelerometer_values_reproduce_the_fitted_calibration_on_the_raw_points() {
    let outcome = fit(false, 11, ModelKind::Diag);
    assert_eq!(outcome.px4_unwritable, None);
    let cal = AccCal::from_params(&written(&outcome), 0).unwrap();
    let raw = vectors(&outcome.points);
    let px4 = apply_acc(&raw, &cal);
    for (p, h) in px4.iter().zip(vectors(&outcome.calibrated)) {
        // float32 rounding of OFF and SCALE: a few 1e-7 relative.
        assert!((p - h).amax() < 5e-6, "{p} vs {h}");
    }
}

#[test]
fn the_magnetometer_values_reproduce_the_fitted_calibration_in_gauss_with_odiag() {
    for model in [ModelKind::Diag, ModelKind::Sym] {
        let outcome = fit(true, 12, model);
        assert_eq!(outcome.px4_unwritable, None, "{model:?}");
        let values = written(&outcome);
        assert!(values.contains_key("CAL_MAG0_XODIAG"));
        let cal = MagCal::from_params(&values, 0).unwrap();
        if model == ModelKind::Sym {
            assert!(
                cal.odiag.iter().any(|o| o.abs() > 1e-4),
                "a sym fit writes its off-diagonals: {:?}",
                cal.odiag
            );
        }
        // The points are normalised by the mean norm m; PX4 corrects gauss, keeping the field's size.
        let m = outcome.mean_norm.unwrap();
        let raw: Vec<_> = vectors(&outcome.points).iter().map(|p| p * m).collect();
        for (p, h) in apply_mag(&raw, &cal).iter().zip(vectors(&outcome.calibrated)) {
            assert!((p / m - h).amax() < 5e-6, "{model:?}: {p} vs {h}");
        }
    }
}

#[test]
fn fits_that_px4_cannot_store_or_that_fail_are_not_writable() {
    let seed = fit(false, 11, ModelKind::Seed);
    assert_eq!(seed.px4_unwritable.as_ref().map(|n| n.code), Some("board.model"));
    // sym needs more than the course's ten poses: 26 directions around the sphere.
    let mut text = String::new();
    for (x, y, z) in (-1..=1).flat_map(|x| (-1..=1).flat_map(move |y| (-1..=1).map(move |z| (x, y, z)))) {
        let d = Vector3::new(f64::from(x), f64::from(y), f64::from(z));
        if d != Vector3::zeros() {
            let p = d.normalize().component_mul(&Vector3::new(9.9, 9.7, 9.8)) + Vector3::new(0.1, -0.2, 0.05);
            text += &format!("{} {} {}\n", p.x, p.y, p.z);
        }
    }
    let samples = input::load(text.as_bytes()).unwrap().samples;
    let request = Request { model: ModelKind::Sym, ..Request::default() };
    let sym = calibrate_acc(&samples, &request, &mut |_| ControlFlow::Continue(())).unwrap();
    assert_ne!(sym.report.verdict.level, imucal::fit::Level::Fail, "{:?}", sym.report.verdict);
    let note = sym.px4_unwritable.unwrap();
    assert!(note.en.contains("diag") && note.zh.contains("diag"), "{}", note.en);
    assert_eq!(fit(true, 12, ModelKind::Seed).px4_unwritable.map(|n| n.code), Some("board.model"));
    // tri on the course's ten poses: too few for its misalignments, so the verdict fails and
    // the parameters are withdrawn, the failure given as the reason.
    let tri = fit(false, 11, ModelKind::Tri);
    assert_eq!(tri.report.verdict.level, imucal::fit::Level::Fail);
    assert_eq!(tri.px4_unwritable.map(|n| n.code), Some("board.verdict_fail"));
    assert!(tri.px4_params.is_empty());
    // tri, as seed: K's diagonal and the offsets are exported, the misalignments stay in the
    // report, so the board would not apply the fit and nothing is offered for writing.
    let tri = fit(true, 12, ModelKind::Tri);
    assert_ne!(tri.report.verdict.level, imucal::fit::Level::Fail);
    assert_eq!(tri.px4_unwritable.map(|n| n.code), Some("board.model"));
    let odiag: Vec<f64> =
        tri.px4_params.iter().filter(|(n, _)| n.contains("ODIAG")).map(|(_, v)| *v).collect();
    assert_eq!(odiag, [0.0; 3], "{:?}", tri.px4_params);
    // Three points of one face: the verdict fails, and nothing may be written.
    let points =
        "9.8 0 0\n9.79 0.1 0\n9.8 0 0.1\n9.81 0.05 0.05\n9.8 -0.05 0.05\n9.79 0.05 -0.05\n9.8 0.1 0.1\n";
    let samples = input::load(points.as_bytes()).unwrap().samples;
    let mut go = |_: &imucal::fit::lm::Iteration| ControlFlow::Continue(());
    let outcome = calibrate_acc(&samples, &Request::default(), &mut go).unwrap();
    assert_eq!(outcome.report.verdict.level, imucal::fit::Level::Fail);
    assert_eq!(outcome.px4_unwritable.map(|n| n.code), Some("board.verdict_fail"));
    assert!(outcome.px4_params.is_empty(), "a failing fit offers no values: {:?}", outcome.px4_params);
}
