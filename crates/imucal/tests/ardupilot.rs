//! ArduPilot's parameters for a fit (`imucal::ardupilot`), applied as ArduPilot applies them
//! (`correct_field` of AP_Compass_Backend.cpp for the compass: `M s (raw + COMPASS_OFS)` in
//! milligauss; `(raw − INS_ACCOFFS) ∘ INS_ACCSCAL` for the accelerometer), reproduce the
//! fit's calibrated vectors; and their signs and units against PX4's.
#![allow(clippy::panic)]

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use std::collections::BTreeMap;
use std::ops::ControlFlow;

use imucal::ardupilot;
use imucal::experiment::{self, Request};
use imucal::fit::model::ModelKind;
use imucal::io::input;
use nalgebra::Vector3;

fn no_progress() -> impl FnMut(&imucal::fit::lm::Iteration) -> ControlFlow<()> {
    |_| ControlFlow::Continue(())
}

fn v(p: &[f64; 3]) -> Vector3<f64> {
    Vector3::new(p[0], p[1], p[2])
}

#[test]
fn compass_parameters_applied_as_correct_field_reproduce_the_fit() {
    let sample = experiment::sample(true, 5).expect("simulated magnetometer log");
    let loaded = input::load(&sample.bytes).expect("load");
    for model in [ModelKind::Diag, ModelKind::Sym] {
        let request = Request { model, cal: sample.truth.cal.calibration(), ..Request::default() };
        let o = experiment::calibrate_mag(&loaded.samples, &request, &mut no_progress()).expect("fit");
        let params = ardupilot::from_px4(&o.px4_params);
        let map: BTreeMap<String, f64> = params.iter().cloned().collect();
        let px4: BTreeMap<String, f64> = o.px4_params.iter().cloned().collect();
        assert_eq!(map["COMPASS_OFS_X"], -1000.0 * px4["CAL_MAG0_XOFF"], "opposite sign, milligauss");
        assert_eq!(map["COMPASS_DIA_Y"], px4["CAL_MAG0_YSCALE"]);
        assert_eq!(map["COMPASS_ODI_Z"], px4["CAL_MAG0_ZODIAG"]);
        assert_eq!(map["COMPASS_SCALE"], 1.0);
        let m = o.mean_norm.expect("mean norm");
        for (x, h) in o.points.iter().zip(&o.calibrated) {
            // The fitted point in milligauss (points are normalised by the mean norm).
            let raw = v(x) * m * 1000.0;
            let corrected = ardupilot::correct_field(&raw, &map) / (1000.0 * m);
            assert!((corrected - v(h)).norm() < 1e-9, "{model:?}: {corrected} vs {h:?}");
        }
    }
}

#[test]
fn accelerometer_parameters_applied_as_ardupilot_does_reproduce_the_fit() {
    let sample = experiment::sample(false, 3).expect("simulated accelerometer log");
    let loaded = input::load(&sample.bytes).expect("load");
    let request = Request { cal: sample.truth.cal.calibration(), ..Request::default() };
    let o = experiment::calibrate_acc(&loaded.samples, &request, &mut no_progress()).expect("fit");
    let map: BTreeMap<String, f64> = ardupilot::from_px4(&o.px4_params).into_iter().collect();
    assert_eq!(map["INS_ACCOFFS_Z"], -o.report.bias[2], "the same sign as PX4's OFF: −b");
    assert_eq!(map["INS_ACCSCAL_X"], o.report.scale[0]);
    assert!(!map.contains_key("COMPASS_SCALE"));
    for (x, h) in o.points.iter().zip(&o.calibrated) {
        let corrected = ardupilot::correct_accel(&v(x), &map);
        assert!((corrected - v(h)).norm() < 1e-12, "{corrected} vs {h:?}");
    }
    let text = ardupilot::param_file(&ardupilot::from_px4(&o.px4_params));
    assert!(text.starts_with("INS_ACCOFFS_X,") && text.lines().count() == 6, "{text}");
}

#[test]
fn correct_field_takes_zero_diagonals_as_one_and_bounds_the_scale_factor() {
    let mut p = BTreeMap::new();
    p.insert("COMPASS_OFS_X".to_string(), 10.0);
    p.insert("COMPASS_ODI_X".to_string(), 0.5);
    p.insert("COMPASS_SCALE".to_string(), 3.0); // outside [1/1.5, 1.5]: not applied
    let c = ardupilot::correct_field(&Vector3::new(90.0, 0.0, 0.0), &p);
    assert_eq!(c, Vector3::new(100.0, 50.0, 0.0));
    p.insert("COMPASS_SCALE".to_string(), 1.25);
    assert_eq!(ardupilot::correct_field(&Vector3::new(90.0, 0.0, 0.0), &p), Vector3::new(125.0, 62.5, 0.0));
}
