//! The whole IMU's exports (feature `imu`) as JavaScript sees them, in Node
//! (`wasm-pack test --node crates/imucal-wasm --features imu`, in `make test-node`).
#![cfg(all(target_arch = "wasm32", feature = "imu"))]
#![allow(clippy::unwrap_used, clippy::panic)]

use imucal_wasm::{fit_imu, imu_noise, imu_series, kalibr_yaml, simulate_imu};
use js_sys::{Array, Float64Array, Uint8Array};
use wasm_bindgen::{JsCast, JsValue};
use wasm_bindgen_test::wasm_bindgen_test;

mod common;
use common::{get, num};

#[wasm_bindgen_test]
fn the_simulated_session_gives_back_its_gyroscope_within_3_sigma() {
    let sample = simulate_imu(3).unwrap();
    let bytes = get(&sample, "bytes").dyn_into::<Uint8Array>().unwrap().to_vec();
    let out = fit_imu(&bytes, None, JsValue::UNDEFINED, None).unwrap();
    let names = Array::from(&get(&out, "gyro.param_names"));
    assert_eq!(names.length(), 9);
    // The truth in the fit's order: t_xy t_xz t_yx t_yz t_zx t_zy kx ky kz.
    let t = |r: u32, c: u32| num(&sample, &format!("truth.gyro.transform.{r}.{c}"));
    let k = |i: u32| num(&sample, &format!("truth.gyro.scale.{i}"));
    let truth = [t(0, 1), t(0, 2), t(1, 0), t(1, 2), t(2, 0), t(2, 1), k(0), k(1), k(2)];
    for (i, want) in truth.iter().enumerate() {
        let (p, s) = (num(&out, &format!("gyro.params.{i}")), num(&out, &format!("gyro.sigma.{i}")));
        let name = names.get(i as u32).as_string().unwrap();
        assert!((p - want).abs() < 3.0 * s.max(1e-4), "{name}: {p} ± {s} against {want}");
    }
    for i in 0..3u32 {
        let off = num(&out, &format!("px4_params.{i}.1"));
        let b = num(&sample, &format!("truth.gyro.bias.{i}"));
        assert!((off + b).abs() < 1e-3, "CAL_GYRO0 offset {i}: {off} against −b = {}", -b);
        let ka = num(&out, &format!("acc.scale.{i}")) / num(&sample, &format!("truth.acc_scale.{i}"));
        assert!((ka - 1.0).abs() < 2e-3, "accelerometer K{i}: ratio {ka}");
    }
    assert_eq!(get(&out, "px4_params.0.0").as_string().unwrap(), "CAL_GYRO0_XOFF");
    assert!(Array::from(&get(&out, "intervals")).length() >= 12);

    let noise = imu_noise(&bytes, None, JsValue::UNDEFINED, None).unwrap();
    assert_eq!(num(&noise, "records"), 3000.0);
    let white = num(&noise, "gyro.0.figures.white");
    assert!((white / 0.0003 - 1.0).abs() < 0.15, "the gyroscope's white noise {white}");
    // The noise's Kalibr figures, handed back, are `calib allan --kalibr`'s file.
    let yaml = kalibr_yaml(get(&noise, "kalibr"), None).unwrap();
    let density = num(&noise, "kalibr.gyroscope_noise_density");
    assert!(yaml.contains(&format!("gyroscope_noise_density: {density:.6e}")), "{yaml}");
    assert!(yaml.contains("rostopic: /imu0\nupdate_rate: 100.0"), "{yaml}");
    assert!(kalibr_yaml(JsValue::from_str("no"), None).is_err());

    let series = imu_series(&bytes, None, 500).unwrap();
    let index = get(&series, "index").dyn_into::<Float64Array>().unwrap().length();
    assert!(index <= 500 && index > 100);
    assert_eq!(get(&series, "gyro").dyn_into::<Float64Array>().unwrap().length(), 3 * index);
}

#[wasm_bindgen_test]
fn an_accelerometer_table_alone_says_the_gyroscope_is_missing() {
    let text: String = (0..400).map(|k| format!("{:.2},0.1,-0.2,9.8\n", f64::from(k) / 100.0)).collect();
    let e = fit_imu(text.as_bytes(), None, JsValue::UNDEFINED, None).unwrap_err();
    assert_eq!(get(&e, "code").as_string().unwrap(), "gyro.no_gyroscope");
    assert_eq!(get(&e, "about").as_string().unwrap(), "file");
    assert!(get(&e, "zh").as_string().unwrap().contains("陀螺仪"));
    let e = fit_imu(b"0.1,0.2,9.8,0,0,0\n0.1,0.2,9.8,0,0,0\n", None, JsValue::UNDEFINED, None).unwrap_err();
    assert_eq!(get(&e, "code").as_string().unwrap(), "gyro.no_rate");
    assert_eq!(get(&e, "about").as_string().unwrap(), "options");
}
