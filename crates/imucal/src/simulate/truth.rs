//! What every simulator shares: the known answer ([`Truth`]), the simulated log
//! ([`Simulated`]), the one error, and the geometry helpers; and [`simulate_stream`], sensor
//! vectors for a truth in random directions.

use nalgebra::{Matrix3, Vector3};
use serde::Serialize;
use ts_rs::TS;

use crate::capture::{CaptureError, FeaturePoint};
use crate::px4::{apply_acc, apply_mag, AccCal, MagCal};
use crate::samples::Samples;
use crate::simulate::rng::Rng;

/// Longest stream the option-driven simulators produce, so a typo cannot exhaust memory.
pub(super) const MAX_SIMULATED_SAMPLES: f64 = 20_000_000.0;

crate::messages! {
    /// A simulation that cannot be set up.
    #[derive(Debug, Clone, PartialEq, Serialize, TS)]
    pub enum SimulateError about Options impl Error {
        /// An option is out of range.
        InvalidOption { name: &'static str, value: f64 } => "simulate.invalid_option",
            en: "simulation option {name} = {value} is invalid; it must be a finite positive number and the run at most 20 million samples",
            zh: "仿真选项 {name} = {value} 无效；应为有限正数，且总样本数不超过两千万",
            params {};
        /// The truth's gain `T K` has no inverse.
        SingularGain { determinant: f64 } => "simulate.singular_gain",
            en: "the true gain T·K is singular (determinant {determinant:e}); choose non-zero scales",
            zh: "真实增益 T·K 奇异（行列式 {determinant:e}）；请选择非零的比例系数",
            params {};
        /// The capture options are invalid.
        Capture(CaptureError),
    }
}

/// The PX4 calibration the simulated autopilot applied to the logged data. In JSON (and
/// for the page) it is the parameters by their PX4 names, `{"CAL_ACC0_XOFF": …, …}`, as
/// [`AccCal::to_params`] and [`MagCal::to_params`] give them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Px4Cal {
    /// `CAL_ACC0_*`.
    Acc(AccCal),
    /// `CAL_MAG0_*`.
    Mag(MagCal),
}

impl Px4Cal {
    /// The calibration, as an experiment's request takes it.
    pub fn calibration(&self) -> crate::px4::Calibration {
        match *self {
            Px4Cal::Acc(c) => crate::px4::Calibration { acc: Some(c), mag: None },
            Px4Cal::Mag(c) => crate::px4::Calibration { acc: None, mag: Some(c) },
        }
    }

    /// The parameters of instance 0 by name.
    pub fn to_params(&self) -> Vec<(String, f64)> {
        match self {
            Px4Cal::Acc(c) => c.to_params(0),
            Px4Cal::Mag(c) => c.to_params(0),
        }
    }
}

impl Serialize for Px4Cal {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.collect_map(self.to_params())
    }
}

/// The known answer of a simulation.
#[derive(Debug, Clone, PartialEq, Serialize, TS)]
pub struct Truth {
    /// Diagonal of `K`.
    pub scale: [f64; 3],
    /// `b` in `h = T K (x + b)` (m/s² or gauss).
    pub bias: [f64; 3],
    /// `T` (`transform[row][col]`); `None` is the identity.
    pub transform: Option<[[f64; 3]; 3]>,
    /// What PX4 applied before logging.
    #[ts(as = "std::collections::BTreeMap<String, f64>")]
    pub cal: Px4Cal,
    /// `‖v‖`: g (m/s²) or the field strength (gauss).
    pub magnitude: f64,
    /// σ of the sensor noise per axis, in the unit of `x`.
    pub noise: f64,
}

impl Truth {
    /// An accelerometer like the course's Pixhawk: the course's published fit
    /// (`K = diag(0.9912, 0.9974, 0.9947)`, `b = (0.0168, 0.2691, 0.1253)`) and its
    /// `CAL_ACC0_*`, g = 9.8, σ = 0.02 m/s².
    pub fn course_acc() -> Self {
        Truth {
            scale: [0.9912, 0.9974, 0.9947],
            bias: [0.0168, 0.2691, 0.1253],
            transform: None,
            cal: Px4Cal::Acc(AccCal { off: [-0.006, -0.265, -0.136], scale: [0.992, 0.999, 0.994] }),
            magnitude: 9.8,
            noise: 0.02,
        }
    }

    /// A magnetometer like the course's: its published fit in gauss (normalised `b` times
    /// the mean norm 0.47174), its `CAL_MAG0_OFF`, F = 0.47174 gauss, σ = 0.002 gauss.
    pub fn course_mag() -> Self {
        let f = 0.47174;
        Truth {
            scale: [0.9853, 1.0202, 1.0004],
            bias: [-0.1448 * f, -0.0334 * f, 0.0898 * f],
            transform: None,
            cal: Px4Cal::Mag(MagCal { off: [0.064, 0.014, -0.053], ..MagCal::default() }),
            magnitude: f,
            noise: 0.002,
        }
    }

    /// The full gain `T K`.
    pub fn gain(&self) -> Matrix3<f64> {
        let t = self.transform.map_or_else(Matrix3::identity, |t| Matrix3::from_fn(|r, c| t[r][c]));
        t * Matrix3::from_diagonal(&Vector3::from(self.scale))
    }

    /// `h = T K (x + b)`: what the true calibration makes of a sensor vector.
    pub fn calibrate(&self, x: &Vector3<f64>) -> Vector3<f64> {
        self.gain() * (x + Vector3::from(self.bias))
    }

    pub(super) fn inverse_gain(&self) -> Result<Matrix3<f64>, SimulateError> {
        let gain = self.gain();
        let determinant = gain.determinant();
        gain.try_inverse()
            .filter(|_| determinant.is_finite() && determinant.abs() > 1e-12)
            .ok_or(SimulateError::SingularGain { determinant })
    }

    /// The PX4-calibrated reading of sensor vector `x`.
    pub(super) fn px4(&self, x: Vector3<f64>) -> Vector3<f64> {
        let out = match &self.cal {
            Px4Cal::Acc(cal) => apply_acc(&[x], cal),
            Px4Cal::Mag(cal) => apply_mag(&[x], cal),
        };
        out.first().copied().unwrap_or(x)
    }
}

/// A simulated log and what produced it.
#[derive(Debug, Clone, Serialize, TS)]
pub struct Simulated {
    /// The log, in the course logger's layout (6 fields for the accelerometer, 3 for the
    /// magnetometer).
    pub samples: Samples,
    /// The answer.
    pub truth: Truth,
    /// The true vector `v` (‖v‖ = magnitude) behind each record.
    #[ts(as = "Vec<[f64; 3]>")]
    pub truth_vectors: Vec<Vector3<f64>>,
    /// The simulated gyro (rad/s) per record; empty for the magnetometer.
    #[ts(as = "Vec<[f64; 3]>")]
    pub gyro: Vec<Vector3<f64>>,
    /// The feature points the capture kept (accelerometer); empty for the magnetometer.
    pub points: Vec<FeaturePoint>,
    /// Magnetometer: every (accelerometer, magnetometer) pair the capture was fed, as PX4
    /// would stream them (m/s², gauss); empty for the accelerometer.
    #[ts(as = "Vec<([f64; 3], [f64; 3])>")]
    pub stream: Vec<(Vector3<f64>, Vector3<f64>)>,
}

/// `n` sensor vectors `x = (T K)⁻¹ v − b + noise` for uniformly random directions of `v`
/// (`‖v‖ = truth.magnitude`), before any PX4 calibration: input for fit benchmarks.
/// Memory is `24·n` bytes. A singular gain gives an empty stream.
pub fn simulate_stream(seed: u64, n: usize, truth: &Truth) -> Vec<Vector3<f64>> {
    let Ok(inverse) = truth.inverse_gain() else { return Vec::new() };
    let bias = Vector3::from(truth.bias);
    let mut rng = Rng::new(seed);
    (0..n)
        .map(|_| {
            let mut d = rng.normal3();
            while d.norm() < 1e-6 {
                d = rng.normal3();
            }
            inverse * (d.normalize() * truth.magnitude) - bias + rng.normal3() * truth.noise
        })
        .collect()
}

pub(super) fn positive(name: &'static str, value: f64, zero_ok: bool) -> Result<f64, SimulateError> {
    if value.is_finite() && (value > 0.0 || (zero_ok && value == 0.0)) {
        Ok(value)
    } else {
        Err(SimulateError::InvalidOption { name, value })
    }
}

/// `seconds · rate` as a sample count, at least 1 and within the run limit.
pub(super) fn steps(name: &'static str, seconds: f64, rate: f64) -> Result<usize, SimulateError> {
    positive(name, seconds, false)?;
    positive("rate_hz", rate, false)?;
    let n = (seconds * rate).round();
    if (1.0..=MAX_SIMULATED_SAMPLES).contains(&n) {
        Ok(n as usize)
    } else {
        Err(SimulateError::InvalidOption { name, value: seconds })
    }
}

pub(super) fn to_f32(v: Vector3<f64>) -> Vector3<f64> {
    v.map(|x| x as f32 as f64)
}

pub(super) fn rot_z(angle: f64) -> Matrix3<f64> {
    rot_axis(Vector3::z(), angle)
}

/// Rotation by `angle` about unit `axis` (Rodrigues).
pub(super) fn rot_axis(axis: Vector3<f64>, angle: f64) -> Matrix3<f64> {
    let (s, c) = libm::sincos(angle);
    let k = axis.cross_matrix();
    Matrix3::identity() + k * s + k * k * (1.0 - c)
}

/// Some unit vector perpendicular to unit `d`.
pub(super) fn perpendicular(d: Vector3<f64>) -> Vector3<f64> {
    let other = if d.x.abs() < 0.9 { Vector3::x() } else { Vector3::y() };
    d.cross(&other).normalize()
}
