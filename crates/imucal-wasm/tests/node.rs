//! The exported API as JavaScript sees it, run in Node by wasm-bindgen-test
//! (`wasm-pack test --node crates/imucal-wasm`, in `make test-node`).
#![cfg(target_arch = "wasm32")]
#![allow(clippy::unwrap_used, clippy::panic)]

use imucal_wasm::{calibration, compare_g, fit_acc, fit_mag, inspect, read_params, simulate};
use js_sys::{Array, Function, Reflect, Uint8Array};
use wasm_bindgen::{JsCast, JsValue};
use wasm_bindgen_test::wasm_bindgen_test;

mod common;
use common::{get, num};

fn bytes_of(sample: &JsValue) -> Vec<u8> {
    get(sample, "bytes").dyn_into::<Uint8Array>().unwrap().to_vec()
}

fn request(pairs: &[(&str, f64)]) -> JsValue {
    let cal = js_sys::Object::new();
    for (k, v) in pairs {
        Reflect::set(&cal, &(*k).into(), &(*v).into()).unwrap();
    }
    let req = js_sys::Object::new();
    Reflect::set(&req, &"cal".into(), &calibration(cal.into()).unwrap()).unwrap();
    req.into()
}

fn truth_cal(sample: &JsValue) -> Vec<(String, f64)> {
    // The truth's CAL values come with PX4's names.
    let cal = get(sample, "truth.cal");
    js_sys::Object::entries(cal.unchecked_ref())
        .iter()
        .map(|pair| {
            (
                Reflect::get_u32(&pair, 0).unwrap().as_string().unwrap(),
                Reflect::get_u32(&pair, 1).unwrap().as_f64().unwrap(),
            )
        })
        .collect()
}

fn with_cal(sample: &JsValue) -> JsValue {
    let pairs = truth_cal(sample);
    let refs: Vec<(&str, f64)> = pairs.iter().map(|(k, v)| (k.as_str(), *v)).collect();
    request(&refs)
}

#[wasm_bindgen_test]
fn simulated_accelerometer_log_is_inspected_and_its_truth_recovered() {
    let sample = simulate("acc", 7).unwrap();
    let bytes = bytes_of(&sample);
    let info = inspect(&bytes, Some(500), None).unwrap();
    assert_eq!(get(&info, "format").as_string().unwrap(), "MWLOGV01");
    assert_eq!(num(&info, "fields"), 6.0);
    assert_eq!(get(&info, "value_type").as_string().unwrap(), "single");
    assert_eq!(Array::from(&get(&info, "series.marks")).length(), 10);
    assert!(Array::from(&get(&info, "series.index")).length() <= 500);

    // Progress is reported per iteration, starting at iteration 1.
    let seen = Array::new();
    let record = Function::new_with_args("seen, it", "seen.push(it.iteration); return true;");
    let record: Function = record.bind1(&JsValue::NULL, &seen).unchecked_into();
    let result = fit_acc(&bytes, with_cal(&sample), Some(record)).unwrap();
    assert!(seen.length() >= 1 && seen.length() as f64 == num(&result, "report.iterations"));
    for i in 0..3 {
        let k = num(&result, &format!("report.scale.{i}"));
        let b = num(&result, &format!("report.bias.{i}"));
        let sigma_k = num(&result, &format!("report.sigma.{i}"));
        let sigma_b = num(&result, &format!("report.sigma.{}", i + 3));
        let (tk, tb) = (num(&sample, &format!("truth.scale.{i}")), num(&sample, &format!("truth.bias.{i}")));
        assert!((k - tk).abs() < 4.0 * sigma_k + 1e-4, "K[{i}] {k} vs {tk} (σ {sigma_k})");
        assert!((b - tb).abs() < 4.0 * sigma_b + 1e-3, "b[{i}] {b} vs {tb} (σ {sigma_b})");
    }
    assert_eq!(get(&result, "source").as_string().unwrap(), "logged");
}

#[wasm_bindgen_test]
fn a_false_from_the_progress_callback_cancels() {
    let bytes = bytes_of(&simulate("acc", 3).unwrap());
    let stop = Function::new_with_args("it", "return false;");
    let err = fit_acc(&bytes, JsValue::UNDEFINED, Some(stop)).unwrap_err();
    assert_eq!(get(&err, "code").as_string().unwrap(), "experiment.cancelled");
}

#[wasm_bindgen_test]
fn g_comparison_scales_k_by_9_8_and_keeps_b() {
    let sample = simulate("acc", 11).unwrap();
    let cmp = compare_g(&bytes_of(&sample), with_cal(&sample), None, JsValue::UNDEFINED).unwrap();
    for i in 0..3 {
        assert!((num(&cmp, &format!("scale_ratio.{i}")) - 9.8).abs() < 1e-6);
        assert!(num(&cmp, &format!("bias_difference.{i}")).abs() < 1e-6);
    }
}

#[wasm_bindgen_test]
fn simulated_magnetometer_is_normalised_and_reports_gauss() {
    let sample = simulate("mag", 5).unwrap();
    let result = fit_mag(&bytes_of(&sample), with_cal(&sample), None).unwrap();
    let m = num(&result, "mean_norm");
    assert!((0.3..0.7).contains(&m), "mean norm {m} gauss");
    for i in 0..3 {
        let b = num(&result, &format!("report.bias.{i}"));
        assert!((num(&result, &format!("bias_gauss.{i}")) - b * m).abs() < 1e-12);
        let tb = num(&sample, &format!("truth.bias.{i}"));
        assert!((b * m - tb).abs() < 0.01, "b[{i}] {} gauss vs {tb}", b * m);
    }
    assert!(num(&result, "report.cost_after") < num(&result, "report.cost_before"));
    assert_eq!(Array::from(&get(&result, "residuals_px4")).length(), 240);
    // PX4's names for the page's .params download (web/exports.js, tested in tests/js).
    let names: Vec<String> = Array::from(&get(&result, "px4_params"))
        .iter()
        .map(|pair| Reflect::get_u32(&pair, 0).unwrap().as_string().unwrap())
        .collect();
    assert!(
        names.iter().any(|n| n == "CAL_MAG0_XOFF") && names.iter().any(|n| n == "CAL_MAG0_ZSCALE"),
        "{names:?}"
    );
}

#[wasm_bindgen_test]
fn errors_carry_english_chinese_and_a_code() {
    let err = inspect(b"MWLOGV02 this is not a log", None, None).unwrap_err();
    let message = get(&err, "message").as_string().unwrap();
    let zh = get(&err, "zh").as_string().unwrap();
    let code = get(&err, "code").as_string().unwrap();
    assert!(!message.is_empty() && !zh.is_empty() && !code.is_empty());
    assert!(zh.chars().any(|c| ('\u{4e00}'..='\u{9fff}').contains(&c)), "not Chinese: {zh}");
    assert!(err.is_instance_of::<js_sys::Error>());

    let mut cut = bytes_of(&simulate("acc", 1).unwrap());
    cut.truncate(10);
    let err = fit_acc(&cut, JsValue::UNDEFINED, None).unwrap_err();
    assert!(get(&err, "code").as_string().unwrap().starts_with("mwlog."));
    // Which input it is about, so the page puts it next to the file.
    assert_eq!(get(&err, "about").as_string().unwrap(), "file");
    // The Note's fields, with the values the sentence quotes.
    assert_eq!(get(&err, "en").as_string(), get(&err, "message").as_string());
    assert_eq!(num(&err, "params.found"), 10.0);
    // A log given as a parameter file is named, not quoted.
    let err = read_params(&bytes_of(&simulate("acc", 1).unwrap())).unwrap_err();
    assert_eq!(get(&err, "code").as_string().unwrap(), "params.binary_log");
    assert_eq!(get(&err, "params.format").as_string().unwrap(), "MWLOGV01");
}

#[wasm_bindgen_test]
fn sigma_attitude_and_point_norms_come_from_the_core() {
    let sample = simulate("acc", 7).unwrap();
    let bytes = bytes_of(&sample);
    let req = with_cal(&sample);
    Reflect::set(&req, &"model".into(), &"sym".into()).unwrap();
    let result = fit_acc(&bytes, req, None).unwrap();
    for i in 0..3 {
        assert_eq!(
            num(&result, &format!("report.scale_sigma.{i}")),
            num(&result, &format!("report.sigma.{i}"))
        );
        assert_eq!(
            num(&result, &format!("report.bias_sigma.{i}")),
            num(&result, &format!("report.sigma.{}", 6 + i))
        );
    }
    let norms = get(&result, "point_norms").dyn_into::<js_sys::Float64Array>().unwrap().to_vec();
    let points = get(&result, "points").dyn_into::<js_sys::Float64Array>().unwrap().to_vec();
    assert_eq!(points.len(), 3 * norms.len());
    assert_eq!(norms[0], (points[0] * points[0] + points[1] * points[1] + points[2] * points[2]).sqrt());
    assert!(get(&result, "report.verdict.reason.code").as_string().is_some());
    // The attitude of the log under the sym fit, on the record-number axis.
    let calibration = js_sys::Object::new();
    Reflect::set(&calibration, &"model".into(), &get(&result, "report.model")).unwrap();
    Reflect::set(&calibration, &"params".into(), &get(&result, "report.params")).unwrap();
    Reflect::set(&calibration, &"max_points".into(), &100.into()).unwrap();
    let a = imucal_wasm::attitude(&bytes, calibration.into()).unwrap();
    let records = num(&a, "records");
    let index = get(&a, "index").dyn_into::<js_sys::Float64Array>().unwrap().to_vec();
    assert!(index.len() <= 100 && *index.last().unwrap() < records && records > 1000.0);
    assert_eq!(get(&a, "pitch").dyn_into::<js_sys::Float64Array>().unwrap().length() as usize, index.len());
}

#[wasm_bindgen_test]
fn params_files_become_plain_objects() {
    let text = b"# Onboard parameters\n1\t1\tCAL_ACC0_XOFF\t-0.006\t9\n1\t1\tCAL_ACC0_XSCALE\t0.992\t9\n";
    let obj = read_params(text).unwrap();
    assert!((num(&obj, "CAL_ACC0_XOFF") + 0.006).abs() < 1e-12);
    assert!(read_params(b"").is_err());
}
