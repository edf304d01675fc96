//! What a still recording of both sensors gives a navigation filter: PX4 EKF2's four IMU
//! noise parameters and Kalibr's `imu.yaml`.
//!
//! EKF2 takes its IMU noises as rates over its prediction period `dt` (`EKF2_PREDICT_US`,
//! 10 ms by default): a delta angle's variance is `(dt · EKF2_GYR_NOISE)²`, and the change of
//! its bias per step `(dt² · EKF2_GYR_B_NOISE)²` (`EKF/covariance.cpp`). A white-noise density
//! `N` gives a delta angle the variance `N² dt`, and a rate random walk `K` changes the rate
//! bias by `K √dt` per step, so
//!
//! ```text
//! EKF2_GYR_NOISE = N / √dt,   EKF2_GYR_B_NOISE = K / √dt
//! ```
//!
//! and the same for the accelerometer (`EKF2_ACC_NOISE`, `EKF2_ACC_B_NOISE`). Kalibr takes
//! the densities themselves (its IMU noise model: `*_noise_density` is `N`, `*_random_walk`
//! is `K`). Each figure is the largest of the three axes.
//!
//! These are the sensor's own noise, a floor: PX4's defaults (0.015 rad/s, 0.35 m/s²,
//! 0.001 rad/s², 0.003 m/s³) are far larger on purpose, to cover vibration and what the
//! filter's model leaves out. A value below the sensor's own makes the filter overconfident.

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};
use ts_rs::TS;

use crate::noise::allan::{vector_noise, AxisNoise, NoiseError, NoiseFigures};

/// EKF2's prediction period, `EKF2_PREDICT_US`'s default (s).
pub const EKF2_PREDICT_S: f64 = 0.01;

/// The ROS topic `imu.yaml` names when none is given (Kalibr's examples' `/imu0`).
pub const KALIBR_TOPIC: &str = "/imu0";

/// One EKF2 parameter suggested from the recording.
#[derive(Debug, Clone, PartialEq, Serialize, TS)]
pub struct Ekf2Param {
    /// `EKF2_GYR_NOISE`, …
    pub name: &'static str,
    /// The sensor's own value, `None` when the recording does not show that noise (a random
    /// walk needs a still recording long enough for the curve to turn up).
    pub value: Option<f64>,
    /// `rad/s`, `m/s²`, `rad/s²` or `m/s³`.
    pub unit: &'static str,
    /// PX4's default, for comparison.
    pub px4_default: f64,
}

/// Kalibr's `imu.yaml` figures (continuous-time densities); `None` where not shown. The page
/// hands them back for the file ([`KalibrImu::yaml`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, TS)]
pub struct KalibrImu {
    /// m/s²/√Hz.
    pub accelerometer_noise_density: Option<f64>,
    /// m/s³/√Hz.
    pub accelerometer_random_walk: Option<f64>,
    /// rad/s/√Hz.
    pub gyroscope_noise_density: Option<f64>,
    /// rad/s²/√Hz.
    pub gyroscope_random_walk: Option<f64>,
    /// Hz.
    pub update_rate: f64,
}

/// Both sensors' noise from one still recording, and what it suggests for EKF2 and Kalibr.
#[derive(Debug, Clone, PartialEq, Serialize, TS)]
pub struct ImuNoise {
    /// The records of each sensor used.
    pub records: usize,
    pub rate_hz: f64,
    /// The accelerometer's axes, in m/s².
    pub acc: Vec<AxisNoise>,
    /// The gyroscope's axes, in rad/s.
    pub gyro: Vec<AxisNoise>,
    pub ekf2: Vec<Ekf2Param>,
    pub kalibr: KalibrImu,
}

/// The noise of a still recording of the accelerometer (m/s²) and the gyroscope (rad/s) at
/// `rate_hz`, and the suggestions drawn from it ([module docs](self)).
pub fn imu_noise(acc: &[Vector3<f64>], gyro: &[Vector3<f64>], rate_hz: f64) -> Result<ImuNoise, NoiseError> {
    let records = acc.len().min(gyro.len());
    let acc = vector_noise(&acc[..records], rate_hz)?;
    let gyro = vector_noise(&gyro[..records], rate_hz)?;
    let worst = |axes: &[AxisNoise], figure: fn(&NoiseFigures) -> Option<f64>| {
        axes.iter().map(|a| figure(&a.figures)).try_fold(0.0, |m: f64, v| v.map(|v| m.max(v)))
    };
    let white = |f: &NoiseFigures| f.white;
    let walk = |f: &NoiseFigures| f.random_walk;
    let kalibr = KalibrImu {
        accelerometer_noise_density: worst(&acc, white),
        accelerometer_random_walk: worst(&acc, walk),
        gyroscope_noise_density: worst(&gyro, white),
        gyroscope_random_walk: worst(&gyro, walk),
        update_rate: rate_hz,
    };
    let per_step = |density: Option<f64>| density.map(|d| d / EKF2_PREDICT_S.sqrt());
    let param =
        |name, density, unit, px4_default| Ekf2Param { name, value: per_step(density), unit, px4_default };
    let ekf2 = vec![
        param("EKF2_GYR_NOISE", kalibr.gyroscope_noise_density, "rad/s", 0.015),
        param("EKF2_ACC_NOISE", kalibr.accelerometer_noise_density, "m/s²", 0.35),
        param("EKF2_GYR_B_NOISE", kalibr.gyroscope_random_walk, "rad/s²", 0.001),
        param("EKF2_ACC_B_NOISE", kalibr.accelerometer_random_walk, "m/s³", 0.003),
    ];
    Ok(ImuNoise { records, rate_hz, acc, gyro, ekf2, kalibr })
}

impl KalibrImu {
    /// Kalibr's `imu.yaml` for the ROS topic `topic`; a figure the recording does not show is
    /// written as a comment, for the user to fill in.
    pub fn yaml(&self, topic: &str) -> String {
        let line = |key: &str, value: Option<f64>, what: &str| match value {
            Some(v) => format!("{key}: {v:.6e}  # {what}\n"),
            None => {
                format!("# {key}: not shown by this recording (record a longer still period)  # {what}\n")
            }
        };
        let mut out = String::from("# Accelerometers\n");
        out += &line("accelerometer_noise_density", self.accelerometer_noise_density, "m/s^2/sqrt(Hz)");
        out += &line("accelerometer_random_walk", self.accelerometer_random_walk, "m/s^3/sqrt(Hz)");
        out += "\n# Gyroscopes\n";
        out += &line("gyroscope_noise_density", self.gyroscope_noise_density, "rad/s/sqrt(Hz)");
        out += &line("gyroscope_random_walk", self.gyroscope_random_walk, "rad/s^2/sqrt(Hz)");
        out += &format!("\nrostopic: {topic}\nupdate_rate: {:.1}  # Hz\n", self.update_rate);
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::simulate::Rng;

    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    const RATE: f64 = 200.0;

    /// A still IMU: white noise `n` and a rate random walk `k` on every axis of both sensors,
    /// the accelerometer's `n` scaled by `acc_factor`, gravity on z.
    fn still(samples: usize, n: f64, k: f64, acc_factor: f64) -> (Vec<Vector3<f64>>, Vec<Vector3<f64>>) {
        let mut rng = Rng::new(7);
        let step = (1.0 / RATE).sqrt();
        let (mut acc_bias, mut gyro_bias) = (Vector3::zeros(), Vector3::zeros());
        let mut acc = Vec::with_capacity(samples);
        let mut gyro = Vec::with_capacity(samples);
        for _ in 0..samples {
            let mut normal = || Vector3::new(rng.normal(), rng.normal(), rng.normal());
            acc_bias += k * step * normal();
            gyro_bias += k * step * normal();
            acc.push(Vector3::new(0.0, 0.0, 9.8) + acc_factor * n / step * normal() + acc_bias);
            gyro.push(n / step * normal() + gyro_bias);
        }
        (acc, gyro)
    }

    #[test]
    fn the_suggestions_are_the_densities_over_the_prediction_step() {
        let (n, k) = (0.002, 0.0005);
        let (acc, gyro) = still(300_000, n, k, 10.0);
        let out = imu_noise(&acc, &gyro, RATE).unwrap();
        let kalibr = out.kalibr;
        // The largest of three axes, each within 10 % of the truth.
        let near = |v: Option<f64>, truth: f64| (v.unwrap() / truth - 1.0).abs() < 0.10;
        assert!(near(kalibr.gyroscope_noise_density, n), "{kalibr:?}");
        assert!(near(kalibr.accelerometer_noise_density, 10.0 * n), "{kalibr:?}");
        assert!(near(kalibr.gyroscope_random_walk, k), "{kalibr:?}");
        // Ten times the white noise hides the same random walk within 25 minutes.
        assert_eq!(kalibr.accelerometer_random_walk, None, "{kalibr:?}");
        assert_eq!(kalibr.update_rate, RATE);
        let gyr = &out.ekf2[0];
        assert_eq!((gyr.name, gyr.unit), ("EKF2_GYR_NOISE", "rad/s"));
        assert_eq!(gyr.value, kalibr.gyroscope_noise_density.map(|d| d * 10.0));
        let acc_b = &out.ekf2[3];
        assert_eq!((acc_b.name, acc_b.unit), ("EKF2_ACC_B_NOISE", "m/s³"));
        assert_eq!(acc_b.value, kalibr.accelerometer_random_walk.map(|d| d * 10.0));
    }

    #[test]
    fn a_short_recording_leaves_the_random_walk_to_the_user() {
        let (acc, gyro) = still(20_000, 0.002, 0.0, 10.0);
        let out = imu_noise(&acc, &gyro, RATE).unwrap();
        assert_eq!(out.kalibr.gyroscope_random_walk, None);
        assert_eq!(out.ekf2[2].value, None);
        let yaml = out.kalibr.yaml(KALIBR_TOPIC);
        assert!(yaml.contains("# gyroscope_random_walk: not shown"), "{yaml}");
        // The page hands the figures back as JSON for the file: the same figures.
        let back: KalibrImu = serde_json::from_str(&serde_json::to_string(&out.kalibr).unwrap()).unwrap();
        assert_eq!(back, out.kalibr);
        let density = yaml.lines().find(|l| l.starts_with("gyroscope_noise_density: ")).unwrap();
        let value: f64 = density.split_whitespace().nth(1).unwrap().parse().unwrap();
        assert!((value / out.kalibr.gyroscope_noise_density.unwrap() - 1.0).abs() < 1e-6);
        assert!(yaml.contains("rostopic: /imu0\nupdate_rate: 200.0"), "{yaml}");
    }
}
