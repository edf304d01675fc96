//! A still-and-turn session of a whole IMU with a known truth: an initial still period, then
//! turns of 60–150° about random axes (each with zero rate at both ends), each followed by a
//! still pose; the accelerometer and the gyroscope sampled together.

use std::fmt::Write as _;

use nalgebra::{Matrix3, Rotation3, Unit, Vector3};
use serde::Serialize;
use ts_rs::TS;

use crate::fit::gyro::GyroModel;
use crate::fit::model::{ErrorModel, ModelKind};
use crate::simulate::Rng;

/// The session's shape and noise.
#[derive(Debug, Clone, PartialEq)]
pub struct ImuSimOptions {
    pub rate_hz: f64,
    /// The first still period (s).
    pub initial_s: f64,
    /// Each later still pose (s).
    pub still_s: f64,
    /// Each turn (s).
    pub turn_s: f64,
    pub turns: usize,
    /// σ of each sensor's noise per axis (m/s², rad/s).
    pub acc_noise: f64,
    pub gyro_noise: f64,
    pub g: f64,
    /// Both sensors' truth.
    pub truth: ImuSimTruth,
}

/// What a session is simulated with: the accelerometer's `h = T K (x + b)` (the `tri`
/// model: `K` diagonal, `b` in m/s², imu_tk's misalignments `(mis_yz, mis_zy, mis_zx)`) and
/// the gyroscope's `ω = T K (x + b)` (rad/s).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, TS)]
pub struct ImuSimTruth {
    pub acc_scale: [f64; 3],
    pub acc_bias: [f64; 3],
    pub acc_misalignment: [f64; 3],
    pub gyro: GyroModel,
}

impl Default for ImuSimTruth {
    /// The lab's built-in session: an accelerometer within half a percent, and
    /// [`gyro_truth`].
    fn default() -> Self {
        ImuSimTruth {
            acc_scale: [0.995, 1.004, 0.998],
            acc_bias: [0.08, -0.05, 0.12],
            acc_misalignment: [0.004, -0.006, 0.009],
            gyro: gyro_truth(),
        }
    }
}

impl Default for ImuSimOptions {
    fn default() -> Self {
        ImuSimOptions {
            rate_hz: 100.0,
            initial_s: 30.0,
            still_s: 3.0,
            turn_s: 1.0,
            turns: 14,
            acc_noise: 0.01,
            gyro_noise: 0.003,
            g: 9.80665,
            truth: ImuSimTruth::default(),
        }
    }
}

/// A simulated session and its truth.
#[derive(Debug, Clone, PartialEq)]
pub struct ImuSession {
    /// Raw readings, one record each at `rate_hz`.
    pub acc: Vec<Vector3<f64>>,
    pub gyro: Vec<Vector3<f64>>,
    pub rate_hz: f64,
    /// Records `start..=end` of each still period, as simulated.
    pub still: Vec<(usize, usize)>,
    /// The accelerometer's `K` (diagonal), `b` and imu_tk's misalignments
    /// `(mis_yz, mis_zy, mis_zx)`: `h = T K (x + b)`, the `tri` model.
    pub acc_scale: [f64; 3],
    pub acc_bias: [f64; 3],
    pub acc_misalignment: [f64; 3],
    pub gyro_truth: GyroModel,
}

/// A gyroscope with a few percent of scale error, misalignments of a degree or less and a
/// bias of about 1°/s.
pub fn gyro_truth() -> GyroModel {
    GyroModel {
        transform: [[1.0, 0.012, -0.008], [0.005, 1.0, 0.01], [-0.015, 0.007, 1.0]],
        scale: [1.02, 0.985, 1.01],
        bias: [0.011, -0.023, 0.006],
    }
}

/// The session of `seed` with the options' truth.
pub fn simulate_imu(seed: u64, options: &ImuSimOptions) -> ImuSession {
    let mut rng = Rng::new(seed);
    let ImuSimTruth { acc_scale, acc_bias, acc_misalignment, gyro } = options.truth;
    let acc_params = [acc_scale, acc_bias, acc_misalignment].concat();
    let acc_inverse = ErrorModel::new(ModelKind::Tri, acc_params)
        .map(|m| m.matrix().try_inverse().unwrap_or_default())
        .unwrap_or_default();
    let gyro_inverse =
        Matrix3::from_fn(|r, c| gyro.transform[r][c] * gyro.scale[c]).try_inverse().unwrap_or_default();
    let (gyro_bias, acc_bias_v) = (Vector3::from(gyro.bias), Vector3::from(acc_bias));
    let mut session = ImuSession {
        acc: Vec::new(),
        gyro: Vec::new(),
        rate_hz: options.rate_hz,
        still: Vec::new(),
        acc_scale,
        acc_bias,
        acc_misalignment,
        gyro_truth: gyro,
    };
    // Specific force in the sensor frame, and the raw readings of a true force and rate.
    let mut force = Vector3::new(0.0, 0.0, -options.g);
    let push = |session: &mut ImuSession, rng: &mut Rng, f: Vector3<f64>, w: Vector3<f64>| {
        let acc = acc_inverse * f - acc_bias_v + options.acc_noise * rng.normal3();
        session.acc.push(acc);
        session.gyro.push(gyro_inverse * w - gyro_bias + options.gyro_noise * rng.normal3());
    };
    let records = |s: f64| (s * options.rate_hz).round() as usize;
    for k in 0..=options.turns {
        let start = session.acc.len();
        for _ in 0..records(if k == 0 { options.initial_s } else { options.still_s }) {
            push(&mut session, &mut rng, force, Vector3::zeros());
        }
        session.still.push((start, session.acc.len() - 1));
        if k == options.turns {
            break;
        }
        let axis = Unit::new_normalize(rng.normal3());
        let angle = (60.0 + 90.0 * rng.uniform()).to_radians();
        let (steps, period) = (records(options.turn_s), options.turn_s);
        let start_force = force;
        for j in 1..steps {
            // θ(t) = angle (t/T − sin(2πt/T)/2π): zero rate at both ends.
            let t = j as f64 / options.rate_hz;
            let phase = std::f64::consts::TAU * t / period;
            let theta = angle * (t / period - phase.sin() / std::f64::consts::TAU);
            let speed = angle / period * (1.0 - phase.cos());
            let f = Rotation3::from_axis_angle(&axis, theta).inverse() * start_force;
            push(&mut session, &mut rng, f, axis.into_inner() * speed);
        }
        force = Rotation3::from_axis_angle(&axis, angle).inverse() * start_force;
    }
    session
}

/// A session as the table `calib fit gyro` and tab 5 read: `time,ax,ay,az,gx,gy,gz` (s,
/// m/s² to 5 decimals, rad/s to 6), one record a line after the header.
pub fn imu_table(session: &ImuSession) -> Vec<u8> {
    let mut text = String::with_capacity(session.acc.len() * 80);
    text.push_str("time,ax,ay,az,gx,gy,gz\n");
    let v = |x: &Vector3<f64>, d: usize| format!("{:.d$},{:.d$},{:.d$}", x.x, x.y, x.z);
    for (k, (a, g)) in session.acc.iter().zip(&session.gyro).enumerate() {
        let _ = writeln!(text, "{:.2},{},{}", k as f64 / session.rate_hz, v(a, 5), v(g, 6));
    }
    text.into_bytes()
}
