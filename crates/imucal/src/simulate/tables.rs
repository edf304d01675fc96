//! Logs in other layouts than the course logger's two, for the field roles:
//!
//! * [`nine_field_log`]: the course's log of the next experiment, 9 fields (MWLOGV01,
//!   single): accelerometer, gyroscope (rad/s), pitch and roll (rad), a time counter (ms),
//!   from the basic experiment's simulation ([`simulate_acc`]) at 250 Hz;
//! * [`counts_table`]: an imu_tk-like text table `time ax ay az` of raw ADC counts at
//!   100 Hz, 51,000 rows: a 30 s still start, 36 poses held 10 s each (the course's 10
//!   first, then directions drawn uniformly on the sphere), 3 s turns with a little
//!   dynamic acceleration, a 12 s still end. imu_tk's own data are not redistributable
//!   here; this has their shape and size.

use nalgebra::Vector3;
use serde::Serialize;
use ts_rs::TS;

use crate::samples::Samples;
use crate::simulate::acc::{simulate_acc, AccSimOptions, COURSE_POSES};
use crate::simulate::rng::Rng;
use crate::simulate::truth::{to_f32, SimulateError};

/// The course's 9-field log (module docs); the truth is [`AccSimOptions::default`]'s.
pub fn nine_field_log(seed: u64) -> Result<Samples, SimulateError> {
    let options = AccSimOptions::default();
    let sim = simulate_acc(seed, &options)?;
    let step_ms = 1000.0 / options.detector.rate_hz;
    let mut out = Samples::new(9);
    for (k, record) in sim.samples.records().enumerate() {
        let w = sim.gyro.get(k).copied().unwrap_or_else(Vector3::zeros);
        let d = sim.truth_vectors.get(k).copied().unwrap_or_else(Vector3::z).normalize();
        let pitch = libm::asin(d.x.clamp(-1.0, 1.0));
        let roll = libm::atan2(-d.y, -d.z);
        let angles = to_f32(Vector3::new(pitch, roll, (k as f64 * step_ms).round()));
        out.values.extend_from_slice(&record[..3]);
        out.values.extend_from_slice(w.as_slice());
        out.values.extend_from_slice(angles.as_slice());
    }
    Ok(out)
}

/// An imu_tk-like table of raw counts, and its truth.
#[derive(Debug, Clone, PartialEq, Serialize, TS)]
pub struct CountsTable {
    /// `time ax ay az`, space-separated, no header; time in s, counts as whole numbers.
    #[serde(skip)]
    pub text: String,
    /// K of `h = K (x + b)`, (m/s²)/count.
    pub scale: [f64; 3],
    /// b, counts.
    pub bias: [f64; 3],
    /// Gravity, m/s².
    pub g: f64,
    /// Samples per second.
    pub rate_hz: f64,
    /// σ of the noise per axis, counts (before rounding to whole counts).
    pub noise: f64,
}

/// Rows of [`counts_table`].
pub const COUNTS_ROWS: usize = 51_000;

/// The imu_tk-like table (module docs) for `seed`.
pub fn counts_table(seed: u64) -> CountsTable {
    let scale = [2.40e-3, 2.43e-3, 2.38e-3];
    let bias = [-33_012.0, -32_871.0, -33_240.0];
    let (g, rate, noise) = (9.80665, 100.0, 3.0);
    let mut rng = Rng::new(seed);
    let mut poses: Vec<Vector3<f64>> = COURSE_POSES.iter().map(|p| Vector3::from(*p).normalize()).collect();
    while poses.len() < 37 {
        let z = 2.0 * rng.uniform() - 1.0;
        let phi = 2.0 * std::f64::consts::PI * rng.uniform();
        let s = (1.0 - z * z).sqrt();
        poses.push(Vector3::new(s * libm::cos(phi), s * libm::sin(phi), z));
    }
    let mut text = String::with_capacity(COUNTS_ROWS * 26);
    let mut k = 0usize;
    let emit = |h: Vector3<f64>, rng: &mut Rng, text: &mut String, k: &mut usize| {
        let x: Vec<f64> =
            (0..3).map(|a| (h[a] / scale[a] - bias[a] + noise * rng.normal()).round()).collect();
        text.push_str(&format!("{:.2} {} {} {}\n", *k as f64 / rate, x[0], x[1], x[2]));
        *k += 1;
    };
    for _ in 0..3000 {
        emit(poses[0] * g, &mut rng, &mut text, &mut k);
    }
    for i in 1..poses.len() {
        let (from, to) = (poses[i - 1], poses[i]);
        for j in 0..300 {
            let s = (j as f64 + 0.5) / 300.0;
            let w = s * s * (3.0 - 2.0 * s);
            let d = (from * (1.0 - w) + to * w).normalize();
            let shake = 0.5 * libm::sin(std::f64::consts::PI * s);
            emit(d * g + Vector3::new(shake, -shake, 0.5 * shake), &mut rng, &mut text, &mut k);
        }
        for _ in 0..1000 {
            emit(to * g, &mut rng, &mut text, &mut k);
        }
    }
    let last = poses[poses.len() - 1];
    while k < COUNTS_ROWS {
        emit(last * g, &mut rng, &mut text, &mut k);
    }
    CountsTable { text, scale, bias, g, rate_hz: rate, noise }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    #[test]
    fn the_tables_have_their_documented_shapes() {
        let t = counts_table(1);
        assert_eq!(t.text.lines().count(), COUNTS_ROWS);
        let first: Vec<&str> = t.text.lines().next().unwrap_or("").split(' ').collect();
        assert_eq!(first.len(), 4);
        assert_eq!(first[0], "0.00");
        let log = nine_field_log(1).expect("default options");
        assert_eq!(log.fields, 9);
        assert!(log.len() > 5000);
    }
}
