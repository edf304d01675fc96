//! Synthetic Pixhawk logs with a known truth, for tests, the page's demo and benchmarks.
//!
//! # Sensor model
//! The truth is the course's error model `h = T K (x + b)`: a true vector `v` (gravity's
//! reaction, `‖v‖ = g`, or the Earth field, `‖v‖ = F`) is seen by the sensor as
//!
//! ```text
//! x = (T K)⁻¹ v − b + n,      n ~ N(0, σ²) per axis,
//! ```
//!
//! and the log holds what PX4 makes of it with its own calibration `cal`
//! ([`crate::px4::apply_acc`] / [`crate::px4::apply_mag`]), as on the real board. Undoing
//! `cal` with [`crate::px4::Undo::Px4`] gives back `x`; fitting `x` gives back `K` and `b`.
//! Logged numbers are rounded to float32, the logger's type, so a log written as single
//! precision holds them exactly.
//!
//! * [`simulate_acc`]: the basic experiment, like `e_acc1_A.bin`: 6 fields at 250 Hz, the
//!   board held still for `hold_seconds` in each of the course's 10 poses and turned
//!   smoothly (smoothstep along the great circle) in between, with a simulated gyro;
//!   rows 4–6 come from [`AccCapture`] run on the stream, as the logger does.
//! * [`simulate_mag`]: the design experiment, like `e3_m_A.bin`: the board lies on each of
//!   its six faces in turn, yawing and rocking, and [`MagCapture`] keeps 40 samples per
//!   face; 3 fields (gauss), one record per accepted sample.
//! * [`simulate_stream`]: `n` sensor vectors `x` in random orientations, for benchmarks.
//!
//! # Determinism
//! Everything is a function of the seed. The generator is SplitMix64 (Steele, Lea & Flood,
//! "Fast splittable pseudorandom number generators", OOPSLA 2014) from `rand_xoshiro`,
//! normals come from Box–Muller, and the few transcendental functions (`ln`, `sin`, `cos`)
//! are the `libm` crate's, never the platform's maths library: pure Rust from `+ − × ÷ √`
//! and bit operations, which IEEE 754 rounds exactly, so the output is bit-identical on
//! wasm32 and native. `tests/simulator_bits.rs` pins it; a `libm` upgrade that moved a
//! last bit would show there.

use nalgebra::{Matrix3, Vector3};
use rand_core::{Rng as _, SeedableRng};
use rand_xoshiro::SplitMix64;
use serde::Serialize;
use thiserror::Error;

use crate::capture::{AccCapture, CaptureError, MagCapture, MagCaptureOptions};
use crate::capture::{DetectorOptions, FeaturePoint};
use crate::lang::Bilingual;
use crate::px4::{apply_acc, apply_mag, AccCal, MagCal};
use crate::samples::Samples;

/// Longest stream the option-driven simulators produce, so a typo cannot exhaust memory.
const MAX_SIMULATED_SAMPLES: f64 = 20_000_000.0;

/// A simulation that cannot be set up.
#[derive(Debug, Clone, PartialEq, Error, Serialize)]
pub enum SimulateError {
    /// An option is out of range.
    #[error("simulation option {name} = {value} is invalid; it must be a finite positive number and the run at most 20 million samples")]
    InvalidOption { name: &'static str, value: f64 },
    /// The truth's gain `T K` has no inverse.
    #[error("the true gain T·K is singular (determinant {determinant:e}); choose non-zero scales")]
    SingularGain { determinant: f64 },
    /// The capture options are invalid.
    #[error(transparent)]
    Capture(#[from] CaptureError),
}

impl Bilingual for SimulateError {
    fn zh(&self) -> String {
        match self {
            SimulateError::InvalidOption { name, value } => {
                format!("仿真选项 {name} = {value} 无效；应为有限正数，且总样本数不超过两千万")
            }
            SimulateError::SingularGain { determinant } => {
                format!("真实增益 T·K 奇异（行列式 {determinant:e}）；请选择非零的比例系数")
            }
            SimulateError::Capture(e) => e.zh(),
        }
    }

    fn code(&self) -> &'static str {
        match self {
            SimulateError::InvalidOption { .. } => "simulate.invalid_option",
            SimulateError::SingularGain { .. } => "simulate.singular_gain",
            SimulateError::Capture(e) => e.code(),
        }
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
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Truth {
    /// Diagonal of `K`.
    pub scale: [f64; 3],
    /// `b` in `h = T K (x + b)` (m/s² or gauss).
    pub bias: [f64; 3],
    /// `T` (`transform[row][col]`); `None` is the identity.
    pub transform: Option<[[f64; 3]; 3]>,
    /// What PX4 applied before logging.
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

    fn inverse_gain(&self) -> Result<Matrix3<f64>, SimulateError> {
        let gain = self.gain();
        let determinant = gain.determinant();
        gain.try_inverse()
            .filter(|_| determinant.is_finite() && determinant.abs() > 1e-12)
            .ok_or(SimulateError::SingularGain { determinant })
    }

    /// The PX4-calibrated reading of sensor vector `x`.
    fn px4(&self, x: Vector3<f64>) -> Vector3<f64> {
        let out = match &self.cal {
            Px4Cal::Acc(cal) => apply_acc(&[x], cal),
            Px4Cal::Mag(cal) => apply_mag(&[x], cal),
        };
        out.first().copied().unwrap_or(x)
    }
}

/// A simulated log and what produced it.
#[derive(Debug, Clone, Serialize)]
pub struct Simulated {
    /// The log, in the course logger's layout (6 fields for the accelerometer, 3 for the
    /// magnetometer).
    pub samples: Samples,
    /// The answer.
    pub truth: Truth,
    /// The true vector `v` (‖v‖ = magnitude) behind each record.
    pub truth_vectors: Vec<Vector3<f64>>,
    /// The simulated gyro (rad/s) per record; empty for the magnetometer.
    pub gyro: Vec<Vector3<f64>>,
    /// The feature points the capture kept (accelerometer); empty for the magnetometer.
    pub points: Vec<FeaturePoint>,
    /// Magnetometer: every (accelerometer, magnetometer) pair the capture was fed, as PX4
    /// would stream them (m/s², gauss); empty for the accelerometer.
    pub stream: Vec<(Vector3<f64>, Vector3<f64>)>,
}

/// Options of [`simulate_acc`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AccSimOptions {
    /// The truth; its `cal` must be [`Px4Cal::Acc`] (a `Mag` one is applied as given).
    pub truth: Truth,
    /// The logger's capture rule; its `rate_hz` is the simulation's sample rate.
    pub detector: DetectorOptions,
    /// Still time in each pose (s): 2.
    pub hold_seconds: f64,
    /// Time of each turn between poses (s): 2.
    pub turn_seconds: f64,
    /// σ of the gyro noise (rad/s): 0.003.
    pub gyro_noise: f64,
}

impl Default for AccSimOptions {
    fn default() -> Self {
        AccSimOptions {
            truth: Truth::course_acc(),
            detector: DetectorOptions::default(),
            hold_seconds: 2.0,
            turn_seconds: 2.0,
            gyro_noise: 0.003,
        }
    }
}

/// The course's 10 poses as the direction of the accelerometer reading (body frame, PX4
/// x forward, z down): level, the four sides, upside down, and four tilts of 37° (`e_acc1_A`
/// has three such tilts; its seventh pose repeats the second within 0.1 g and is replaced
/// here by the fourth tilt).
pub const COURSE_POSES: [[f64; 3]; 10] = [
    [0.0, 0.0, -1.0],
    [0.0, -1.0, 0.0],
    [1.0, 0.0, 0.0],
    [0.0, 1.0, 0.0],
    [-1.0, 0.0, 0.0],
    [0.0, 0.0, 1.0],
    [0.0, -0.6, -0.8],
    [0.6, 0.0, -0.8],
    [-0.6, 0.0, -0.8],
    [0.0, 0.6, -0.8],
];

/// Simulates the basic accelerometer experiment (see the module docs).
pub fn simulate_acc(seed: u64, options: &AccSimOptions) -> Result<Simulated, SimulateError> {
    let rate = options.detector.rate_hz;
    let hold = steps("hold_seconds", options.hold_seconds, rate)?;
    let turn = steps("turn_seconds", options.turn_seconds, rate)?;
    positive("noise", options.truth.noise, true)?;
    positive("gyro_noise", options.gyro_noise, true)?;
    positive("magnitude", options.truth.magnitude, false)?;
    if (hold + turn) as f64 * COURSE_POSES.len() as f64 > MAX_SIMULATED_SAMPLES {
        return Err(SimulateError::InvalidOption { name: "hold_seconds", value: options.hold_seconds });
    }
    let truth = &options.truth;
    let inverse = truth.inverse_gain()?;
    let bias = Vector3::from(truth.bias);
    let mut capture = AccCapture::new(options.detector)?;
    let mut rng = Rng::new(seed);
    let (mut gyro, mut truth_vectors) = (Vec::new(), Vec::new());
    let mut emit = |d: Vector3<f64>, w: Vector3<f64>, rng: &mut Rng| {
        let v = d * truth.magnitude;
        let x = inverse * v - bias + rng.normal3() * truth.noise;
        let logged = to_f32(truth.px4(x));
        let w = to_f32(w + rng.normal3() * options.gyro_noise);
        capture.push(logged, Some(w));
        gyro.push(w);
        truth_vectors.push(v);
    };

    let poses: Vec<Vector3<f64>> = COURSE_POSES.iter().map(|p| Vector3::from(*p).normalize()).collect();
    for (i, &pose) in poses.iter().enumerate() {
        for _ in 0..hold {
            emit(pose, Vector3::zeros(), &mut rng);
        }
        let Some(&next) = poses.get(i + 1) else { break };
        for k in 0..turn {
            let (d, w) = turn_step(pose, next, (k as f64 + 0.5) / turn as f64, turn as f64 / rate);
            emit(d, w, &mut rng);
        }
    }
    // A last still stretch so the final pose's capture has settled, as a student waits.
    for _ in 0..hold {
        emit(poses.last().copied().unwrap_or_else(Vector3::z), Vector3::zeros(), &mut rng);
    }
    Ok(Simulated {
        samples: capture.log(),
        truth: truth.clone(),
        truth_vectors,
        gyro,
        points: capture.points().to_vec(),
        stream: Vec::new(),
    })
}

/// Direction and body rate at fraction `s` of a smoothstep turn from `from` to `to` lasting
/// `duration` seconds. The path is the normalised chord interpolation (a great circle); a
/// world-fixed vector seen in the body moves as `ḋ = d × ω`, so `ω = −|ḋ| n` about the
/// body-fixed axis `n = from × to / |from × to|`.
fn turn_step(from: Vector3<f64>, to: Vector3<f64>, s: f64, duration: f64) -> (Vector3<f64>, Vector3<f64>) {
    let w = s * s * (3.0 - 2.0 * s);
    let w_dot = 6.0 * s * (1.0 - s) / duration;
    let p = from * (1.0 - w) + to * w;
    let norm = p.norm();
    let d = p / norm;
    let dp = (to - from) * w_dot;
    let d_dot = (dp - d * d.dot(&dp)) / norm;
    let axis = from.cross(&to);
    let n = if axis.norm() > 1e-9 { axis.normalize() } else { perpendicular(from) };
    (d, -n * d_dot.norm())
}

/// Some unit vector perpendicular to unit `d`.
fn perpendicular(d: Vector3<f64>) -> Vector3<f64> {
    let other = if d.x.abs() < 0.9 { Vector3::x() } else { Vector3::y() };
    d.cross(&other).normalize()
}

/// Options of [`simulate_mag`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MagSimOptions {
    /// The truth (field strength in `magnitude`); its `cal` should be [`Px4Cal::Mag`].
    pub truth: Truth,
    /// The logger's rule.
    pub capture: MagCaptureOptions,
    /// Sample rate (Hz): 250.
    pub rate_hz: f64,
    /// Inclination of the Earth field below the horizontal (rad): 0.99 (57°, Beijing).
    pub inclination: f64,
    /// Give up on a face after this long (s): 120.
    pub max_seconds_per_face: f64,
    /// σ of the accelerometer noise (m/s²) used to find the face: 0.02.
    pub acc_noise: f64,
}

impl Default for MagSimOptions {
    fn default() -> Self {
        MagSimOptions {
            truth: Truth::course_mag(),
            capture: MagCaptureOptions::default(),
            rate_hz: 250.0,
            inclination: 0.99,
            max_seconds_per_face: 120.0,
            acc_noise: 0.02,
        }
    }
}

/// Simulates the magnetometer design experiment (see the module docs). A face that does not
/// fill within `max_seconds_per_face` is left short; check [`MagCapture`]'s counts via the
/// record count of `samples`.
pub fn simulate_mag(seed: u64, options: &MagSimOptions) -> Result<Simulated, SimulateError> {
    let per_face = steps("max_seconds_per_face", options.max_seconds_per_face, options.rate_hz)?;
    if per_face as f64 * 6.0 > MAX_SIMULATED_SAMPLES {
        return Err(SimulateError::InvalidOption {
            name: "max_seconds_per_face",
            value: options.max_seconds_per_face,
        });
    }
    positive("magnitude", options.truth.magnitude, false)?;
    positive("noise", options.truth.noise, true)?;
    positive("acc_noise", options.acc_noise, true)?;
    let inclination = options.inclination;
    if !inclination.is_finite() || inclination.abs() > 2.0 {
        return Err(SimulateError::InvalidOption { name: "inclination", value: inclination });
    }
    let truth = &options.truth;
    let inverse = truth.inverse_gain()?;
    let bias = Vector3::from(truth.bias);
    let mut capture = MagCapture::new(options.capture)?;
    let mut rng = Rng::new(seed);
    let (sin_i, cos_i) = libm::sincos(inclination);
    // NED: north and down.
    let field = Vector3::new(cos_i, 0.0, sin_i) * truth.magnitude;
    let up = Vector3::new(0.0, 0.0, -options.capture.g);
    let mut truth_vectors = Vec::new();
    let mut stream = Vec::new();

    for (f, face) in crate::capture::Face::ALL.iter().enumerate() {
        let mut e = Vector3::zeros();
        e[f / 2] = if f % 2 == 0 { 1.0 } else { -1.0 };
        // R0ᵀ (world → body) maps world up (0,0,−1) to the face axis e.
        let u = perpendicular(e);
        let r0t = Matrix3::from_columns(&[u, (-e).cross(&u), -e]);
        // A random start so the faces do not all begin at the same heading.
        let phase = rng.uniform() * 100.0;
        for k in 0..per_face {
            if capture.counts().get(face.index()).is_some_and(|&c| c >= options.capture.per_face) {
                break;
            }
            let t = phase + k as f64 / options.rate_hz;
            // Yaw about the vertical at 0.6 rad/s while rocking up to 23° about a
            // horizontal axis that itself turns slowly: the field sweeps a band.
            let yaw = rot_z(0.6 * t);
            let (sa, ca) = libm::sincos(0.11 * t);
            let rock = rot_axis(Vector3::new(ca, sa, 0.0), 0.4 * libm::sincos(1.7 * t).0);
            let world_to_body = r0t * (yaw * rock).transpose();
            let v = world_to_body * field;
            let x = inverse * v - bias + rng.normal3() * truth.noise;
            let mag = to_f32(truth.px4(x));
            let acc = world_to_body * up + rng.normal3() * options.acc_noise;
            stream.push((acc, mag));
            if let Some(crate::capture::MagEvent::Accepted { .. }) = capture.push(mag, acc) {
                truth_vectors.push(v);
            }
        }
    }
    Ok(Simulated {
        samples: capture.log(),
        truth: truth.clone(),
        truth_vectors,
        gyro: Vec::new(),
        points: Vec::new(),
        stream,
    })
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

fn positive(name: &'static str, value: f64, zero_ok: bool) -> Result<f64, SimulateError> {
    if value.is_finite() && (value > 0.0 || (zero_ok && value == 0.0)) {
        Ok(value)
    } else {
        Err(SimulateError::InvalidOption { name, value })
    }
}

/// `seconds · rate` as a sample count, at least 1 and within the run limit.
fn steps(name: &'static str, seconds: f64, rate: f64) -> Result<usize, SimulateError> {
    positive(name, seconds, false)?;
    positive("rate_hz", rate, false)?;
    let n = (seconds * rate).round();
    if (1.0..=MAX_SIMULATED_SAMPLES).contains(&n) {
        Ok(n as usize)
    } else {
        Err(SimulateError::InvalidOption { name, value: seconds })
    }
}

fn to_f32(v: Vector3<f64>) -> Vector3<f64> {
    v.map(|x| x as f32 as f64)
}

fn rot_z(angle: f64) -> Matrix3<f64> {
    rot_axis(Vector3::z(), angle)
}

/// Rotation by `angle` about unit `axis` (Rodrigues).
fn rot_axis(axis: Vector3<f64>, angle: f64) -> Matrix3<f64> {
    let (s, c) = libm::sincos(angle);
    let k = axis.cross_matrix();
    Matrix3::identity() + k * s + k * k * (1.0 - c)
}

/// The one seeded generator of the crate and its tests: SplitMix64 (`rand_xoshiro`) with
/// Box–Muller normals. A seed means the same numbers on every target.
#[derive(Debug, Clone)]
pub struct Rng {
    bits: SplitMix64,
    spare: Option<f64>,
}

impl Rng {
    /// A generator from `seed` (SplitMix64's state is the seed itself).
    pub fn new(seed: u64) -> Self {
        Rng { bits: SplitMix64::seed_from_u64(seed), spare: None }
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.bits.next_u64()
    }

    /// Uniform in (0, 1]: 53 random bits, never 0 (so its logarithm is finite).
    pub fn uniform(&mut self) -> f64 {
        ((self.next_u64() >> 11) + 1) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// A standard normal (Box–Muller; the second of each pair is kept for the next call).
    pub fn normal(&mut self) -> f64 {
        if let Some(z) = self.spare.take() {
            return z;
        }
        let r = (-2.0 * libm::log(self.uniform())).sqrt();
        let (s, c) = libm::sincos(std::f64::consts::TAU * self.uniform());
        self.spare = Some(r * s);
        r * c
    }

    /// Three independent standard normals.
    pub fn normal3(&mut self) -> Vector3<f64> {
        Vector3::new(self.normal(), self.normal(), self.normal())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn splitmix64_matches_the_reference_vectors() {
        // The published test vectors for seed 1234567 (reference C implementation).
        let mut rng = Rng::new(1_234_567);
        let got: Vec<u64> = (0..5).map(|_| rng.next_u64()).collect();
        assert_eq!(
            got,
            [
                6457827717110365317,
                3203168211198807973,
                9817491932198370423,
                4593380528125082431,
                16408922859458223821
            ]
        );
    }

    #[test]
    fn normals_have_unit_variance() {
        let mut rng = Rng::new(7);
        let n = 200_000;
        let z: Vec<f64> = (0..n).map(|_| rng.normal()).collect();
        let mean = z.iter().sum::<f64>() / n as f64;
        let var = z.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1) as f64;
        // Standard errors: 1/√n = 0.0022 for the mean, √(2/n) = 0.0032 for the variance.
        assert!(mean.abs() < 0.011 && (var - 1.0).abs() < 0.016, "{mean} {var}");
        let beyond_2 = z.iter().filter(|x| x.abs() > 2.0).count() as f64 / n as f64;
        assert!((beyond_2 - 0.0455).abs() < 0.003, "{beyond_2}");
    }

    #[test]
    fn a_turn_moves_the_direction_at_the_reported_rate() {
        let (from, to) = (Vector3::new(0.0, 0.0, -1.0), Vector3::new(0.0, -1.0, 0.0));
        let duration = 2.0;
        let h = 1e-6;
        for s in [0.1, 0.5, 0.9] {
            let (d0, w) = turn_step(from, to, s, duration);
            let (d1, _) = turn_step(from, to, s + h / duration, duration);
            // ḋ = d × ω, checked against a finite difference.
            let numeric = (d1 - d0) / h;
            assert!((numeric - d0.cross(&w)).norm() < 1e-5, "{s}");
        }
        // The whole turn integrates to the angle between the poses (90°).
        let n = 10_000;
        let total: f64 =
            (0..n).map(|k| turn_step(from, to, (k as f64 + 0.5) / n as f64, duration).1.norm()).sum();
        assert!((total * duration / n as f64 - std::f64::consts::FRAC_PI_2).abs() < 1e-6);
    }

    #[test]
    fn invalid_options_are_refused() {
        let bad = AccSimOptions { hold_seconds: -1.0, ..AccSimOptions::default() };
        assert_eq!(simulate_acc(1, &bad).err().map(|e| e.code()), Some("simulate.invalid_option"));
        let huge = AccSimOptions { hold_seconds: 1e9, ..AccSimOptions::default() };
        assert!(simulate_acc(1, &huge).is_err());
        let flat = Truth { scale: [1.0, 0.0, 1.0], ..Truth::course_acc() };
        let singular = AccSimOptions { truth: flat.clone(), ..AccSimOptions::default() };
        assert_eq!(simulate_acc(1, &singular).err().map(|e| e.code()), Some("simulate.singular_gain"));
        assert!(simulate_stream(1, 10, &flat).is_empty());
    }
}
