//! The design experiment simulated ([`simulate_mag`]): the board on each of its six faces,
//! yawing and rocking, and the magnetometer's capture machine keeping 40 samples per face.

use nalgebra::{Matrix3, Vector3};
use serde::Serialize;
use ts_rs::TS;

use crate::capture::{Face, MagCapture, MagCaptureOptions, MagEvent};
use crate::simulate::rng::Rng;
use crate::simulate::truth::{
    perpendicular, positive, rot_axis, rot_z, steps, to_f32, SimulateError, Simulated, Truth,
    MAX_SIMULATED_SAMPLES,
};

/// Options of [`simulate_mag`].
#[derive(Debug, Clone, PartialEq, Serialize, TS)]
pub struct MagSimOptions {
    /// The truth (field strength in `magnitude`); its `cal` should be [`Px4Cal::Mag`](super::Px4Cal::Mag).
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

    for (f, face) in Face::ALL.iter().enumerate() {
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
            if let Some(MagEvent::Accepted { .. }) = capture.push(mag, acc) {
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
