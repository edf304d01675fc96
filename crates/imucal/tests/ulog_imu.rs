//! Both inertial sensors of a ULog, as the whole IMU's calibration reads them: a simulated
//! still-and-turn session written as PX4 logs it (`sensor_accel` and `sensor_gyro`, the
//! gyroscope 200 µs after the accelerometer), then read, paired and calibrated.
#![allow(clippy::panic, clippy::unwrap_used)]

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use imucal::experiment::{calibrate_imu_tables, GyroRequest};
use imucal::io::input::{self, Format};
use imucal::simulate::{simulate_imu, ImuSimOptions};
use nalgebra::Vector3;

/// A ULog message: size, type, body.
fn message(out: &mut Vec<u8>, kind: u8, body: &[u8]) {
    out.extend_from_slice(&(body.len() as u16).to_le_bytes());
    out.push(kind);
    out.extend_from_slice(body);
}

/// Records at their µs timestamps.
type Records = [(u64, Vector3<f64>)];

/// A ULog of `topics` (name, records), each `x, y, z` as float.
fn ulog(topics: &[(&str, &Records)]) -> Vec<u8> {
    let mut out = b"ULog\x01\x12\x35\x01".to_vec();
    out.extend_from_slice(&0u64.to_le_bytes());
    for (name, _) in topics {
        message(&mut out, b'F', format!("{name}:uint64_t timestamp;float x;float y;float z;").as_bytes());
    }
    for (id, (name, _)) in topics.iter().enumerate() {
        let mut body = vec![0u8];
        body.extend_from_slice(&(id as u16).to_le_bytes());
        body.extend_from_slice(name.as_bytes());
        message(&mut out, b'A', &body);
    }
    for (id, (_, records)) in topics.iter().enumerate() {
        for (t, v) in *records {
            let mut body = (id as u16).to_le_bytes().to_vec();
            body.extend_from_slice(&t.to_le_bytes());
            for c in v.iter() {
                body.extend_from_slice(&(*c as f32).to_le_bytes());
            }
            message(&mut out, b'D', &body);
        }
    }
    out
}

fn stamped(v: &[Vector3<f64>], rate: f64, late_us: u64) -> Vec<(u64, Vector3<f64>)> {
    v.iter().enumerate().map(|(k, x)| (1_000_000 + (k as f64 * 1e6 / rate) as u64 + late_us, *x)).collect()
}

#[test]
fn a_ulogs_raw_sensors_pair_into_the_whole_imu() {
    let s = simulate_imu(41, &ImuSimOptions::default());
    let (acc, gyro) = (stamped(&s.acc, s.rate_hz, 0), stamped(&s.gyro, s.rate_hz, 200));
    let bytes = ulog(&[("sensor_accel", &acc), ("sensor_gyro", &gyro)]);
    let loaded = input::load_imu(&bytes).unwrap();
    assert_eq!(loaded.format, Format::Ulog);
    assert_eq!(loaded.samples.fields, 6);
    let read = loaded.ulog.as_ref().unwrap();
    assert_eq!(read.topic, "sensor_accel + sensor_gyro");
    let paired = read.notes.iter().find(|n| n.code == "ulog.imu_paired").unwrap();
    assert!(paired.en.contains("at most 200 µs apart"), "{}", paired.en);

    let out = calibrate_imu_tables(&loaded.samples, None, None, &GyroRequest::default()).unwrap();
    // float32 in the log: the same truth within the fit's own σ.
    for (i, name) in out.gyro.param_names.iter().enumerate() {
        let sigma = out.gyro.sigma[i].unwrap();
        let want = s.gyro_truth.values()[i];
        assert!(
            (out.gyro.params[i] - want).abs() < 3.0 * sigma.max(1e-4),
            "{name}: {} ± {sigma} against {want}",
            out.gyro.params[i]
        );
    }
    assert!((out.px4_params[2].1 + s.gyro_truth.bias[2]).abs() < 1e-3, "{:?}", out.px4_params);
}

#[test]
fn a_ulog_without_the_raw_gyroscope_is_named() {
    let s = simulate_imu(42, &ImuSimOptions { turns: 2, ..ImuSimOptions::default() });
    let acc = stamped(&s.acc, s.rate_hz, 0);
    let e = input::load_imu(&ulog(&[("sensor_accel", &acc)])).unwrap_err();
    // No raw gyroscope, so sensor_combined was wanted: the error names what the log has.
    let text = e.to_string();
    assert!(text.contains("sensor_combined") && text.contains("sensor_accel"), "{text}");
}
