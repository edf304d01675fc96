//! The whole IMU on arbitrary records: the still intervals, the accelerometer on them, the
//! gyroscope between them, and the Allan deviation and EKF2/Kalibr figures of the same
//! records. At most 4,000 records, so a run is bounded; Ok or Err, never a panic or a hang.
#![no_main]
use imucal::capture::StillRule;
use imucal::experiment::{calibrate_imu, GyroRequest};
use imucal::noise;
use libfuzzer_sys::fuzz_target;
use nalgebra::Vector3;

const MAX_RECORDS: usize = 4000;

fuzz_target!(|data: &[u8]| {
    let Some((&mode, rest)) = data.split_first() else { return };
    let rate_hz = f64::from(mode.max(1));
    // Six i16 a record: the accelerometer in mm/s², the gyroscope in mrad/s.
    let values: Vec<f64> =
        rest.chunks_exact(2).map(|c| f64::from(i16::from_le_bytes([c[0], c[1]])) / 1000.0).collect();
    let records: Vec<[f64; 6]> =
        values.chunks_exact(6).take(MAX_RECORDS).map(|c| [c[0], c[1], c[2], c[3], c[4], c[5]]).collect();
    let acc: Vec<Vector3<f64>> = records.iter().map(|r| Vector3::new(r[0], r[1], r[2]) * 10.0).collect();
    let gyro: Vec<Vector3<f64>> = records.iter().map(|r| Vector3::new(r[3], r[4], r[5])).collect();
    let request = GyroRequest {
        still: StillRule { window: 5, initial_s: 0.5 },
        interval_samples: 5,
        fit_bias: mode & 1 == 1,
        ..GyroRequest::default()
    };
    if let Ok(out) = calibrate_imu(&acc, &gyro, rate_hz, &request) {
        assert!(out.gyro.params.iter().all(|p| p.is_finite()), "{:?}", out.gyro.params);
        assert!(out.px4_params.iter().all(|(_, v)| v.is_finite()), "{:?}", out.px4_params);
        assert!(out.intervals.windows(2).all(|w| w[0].end < w[1].start), "{:?}", out.intervals);
    }
    if let Ok(n) = noise::imu_noise(&acc, &gyro, rate_hz) {
        assert!(n.ekf2.iter().all(|p| p.value.is_none_or(|v| v.is_finite() && v > 0.0)), "{:?}", n.ekf2);
        let _ = n.kalibr.yaml("/imu0");
    }
});
