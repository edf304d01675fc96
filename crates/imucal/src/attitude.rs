//! Pitch and roll from a calibrated accelerometer: the course's analysis experiment.
//!
//! At rest the accelerometer measures the reaction to gravity, in PX4's body frame
//! (x forward, y right, z down) `a = g (sin θ, −cos θ sin φ, −cos θ cos φ)` for pitch `θ`
//! and roll `φ`. The course script inverts it as
//!
//! ```text
//! θ = asin(a_x / ‖a‖),     φ = −asin(a_y / (‖a‖ cos θ))
//! ```
//!
//! (radians). Both use only the direction of `a`, so scaling the calibration by any factor
//! (the g = 9.8 and g = 1 fits, `K` and `K/9.8` with the same `b`) leaves the angles
//! unchanged. The roll formula covers ±90° only: a board upside down (`a_z > 0`) gets the
//! roll of its mirror pose, as in the course script.
//!
//! # Which calibration
//! [`attitude`] applies the fitted [`ErrorModel`] whole: its matrix (`K`, `T K` or the
//! symmetric `S`) and its bias, so a `sym` or `seed` fit is drawn with what was fitted.
//!
//! # Which bias sign ([`BiasSign`])
//! The fit's model is `a = M (x + b)`; the course's attitude script applies
//! `Ka * (acc − ba)`, the opposite sign, a known inconsistency of the course scripts.
//! [`BiasSign::Fit`] applies what was fitted; [`BiasSign::CourseScript`] reproduces the
//! script's numbers.

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};
use ts_rs::TS;

use crate::fit::model::ErrorModel;

/// How far past ±1 an `asin` argument may be from rounding alone before it is marked.
const ROUNDING_SLACK: f64 = 1e-9;

/// The sign with which the bias is applied.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, TS)]
#[serde(rename_all = "snake_case")]
pub enum BiasSign {
    /// `a = K (x + b)`: the model the fit uses.
    #[default]
    Fit,
    /// `a = K (x − b)`: what the course's attitude script computes.
    CourseScript,
}

/// Whether an angle pair could be computed as is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, TS)]
#[serde(rename_all = "snake_case")]
pub enum AttitudeStatus {
    /// Computed from the formula.
    Ok,
    /// An `asin` argument was beyond ±1 by more than rounding (roll at pitch ±90°, where
    /// it is undefined) and was clamped.
    Clamped,
    /// The calibrated vector is zero or not finite: no gravity direction. Angles are 0.
    NoGravity,
}

/// Pitch and roll of one sample (radians).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, TS)]
pub struct Attitude {
    /// θ = asin(a_x/‖a‖).
    pub pitch: f64,
    /// φ = −asin(a_y/(‖a‖ cos θ)).
    pub roll: f64,
    /// Whether the formula applied cleanly.
    pub status: AttitudeStatus,
}

/// Calibrates every sample with the model's matrix `M` and bias `b`, `M (x ± b)` with the
/// sign `sign`, and returns its pitch and roll.
pub fn attitude(samples: &[Vector3<f64>], model: &ErrorModel, sign: BiasSign) -> Vec<Attitude> {
    let m = model.matrix();
    let b = match sign {
        BiasSign::Fit => model.bias(),
        BiasSign::CourseScript => -model.bias(),
    };
    samples.iter().map(|x| angles(m * (x + b))).collect()
}

/// Pitch and roll of one calibrated vector.
pub fn angles(a: Vector3<f64>) -> Attitude {
    let norm = a.norm();
    if !(norm.is_finite() && norm > 0.0) {
        return Attitude { pitch: 0.0, roll: 0.0, status: AttitudeStatus::NoGravity };
    }
    let (sin_pitch, clamped_pitch) = clamp(a.x / norm);
    let pitch = sin_pitch.asin();
    // At the pole the roll is undefined; cos(asin(±1)) rounds to 6e-17, not to 0.
    let denominator = if sin_pitch.abs() < 1.0 { norm * pitch.cos() } else { 0.0 };
    let (sin_roll, clamped_roll) = if denominator > 0.0 { clamp(a.y / denominator) } else { (0.0, true) };
    let status = if clamped_pitch || clamped_roll { AttitudeStatus::Clamped } else { AttitudeStatus::Ok };
    Attitude { pitch, roll: -sin_roll.asin(), status }
}

/// `x` limited to [−1, 1], and whether that moved it by more than rounding.
fn clamp(x: f64) -> (f64, bool) {
    (x.clamp(-1.0, 1.0), x.abs() > 1.0 + ROUNDING_SLACK)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::FRAC_PI_2;

    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    /// The specific force at rest for pitch θ and roll φ, independent of the inverse formula.
    fn at_rest(pitch: f64, roll: f64, g: f64) -> Vector3<f64> {
        g * Vector3::new(pitch.sin(), -pitch.cos() * roll.sin(), -pitch.cos() * roll.cos())
    }

    #[test]
    fn known_poses_give_known_angles() {
        for (pitch, roll) in [(0.0, 0.0), (0.3, 0.0), (0.0, -0.5), (-0.7, 1.2), (1.0, -1.4), (0.2, 0.9)] {
            let a = angles(at_rest(pitch, roll, 9.8));
            assert!((a.pitch - pitch).abs() < 1e-12 && (a.roll - roll).abs() < 1e-12, "{pitch} {roll} {a:?}");
            assert_eq!(a.status, AttitudeStatus::Ok);
        }
        // Level, PX4 frame: z reads −g.
        let level = angles(Vector3::new(0.0, 0.0, -9.8));
        assert_eq!((level.pitch, level.roll), (0.0, 0.0));
        // Nose straight up: pitch 90°, roll undefined but not NaN.
        let up = angles(Vector3::new(9.8, 0.0, 0.0));
        assert!((up.pitch - FRAC_PI_2).abs() < 1e-12 && up.roll.is_finite());
    }

    fn diag(k: [f64; 3], b: [f64; 3]) -> ErrorModel {
        ErrorModel::new(crate::fit::model::ModelKind::Diag, [k, b].concat())
            .unwrap_or_else(|_| unreachable!())
    }

    #[test]
    fn the_fitted_matrix_is_applied_whole() {
        // A symmetric gain with off-diagonals: the angles follow S (x + b), not its diagonal.
        let p = vec![1.0, 1.0, 1.0, 0.2, 0.0, 0.0, 0.0, 0.0, 0.0];
        let sym = ErrorModel::new(crate::fit::model::ModelKind::Sym, p).unwrap_or_else(|_| unreachable!());
        let x = Vector3::new(0.0, 0.0, -9.8);
        let got = attitude(&[x], &sym, BiasSign::Fit)[0];
        assert_eq!(got, angles(sym.matrix() * x));
        let diagonal_only = attitude(&[x], &diag([1.0; 3], [0.0; 3]), BiasSign::Fit)[0];
        assert_eq!(diagonal_only.pitch, 0.0);
        assert_eq!(got.pitch, 0.0);
        // S maps (0, 0, −9.8) to (0, 0, −9.8) here; a tilted vector shows the off-diagonal.
        let t = Vector3::new(3.0, 0.0, -9.0);
        let (a, b) = (
            attitude(&[t], &sym, BiasSign::Fit)[0],
            attitude(&[t], &diag([1.0; 3], [0.0; 3]), BiasSign::Fit)[0],
        );
        assert!((a.roll - b.roll).abs() > 0.01, "{a:?} {b:?}");
    }

    #[test]
    fn scaling_the_calibration_leaves_the_angles_unchanged() {
        // The course's published g = 9.8 fit, and the same with K/9.8 (the g = 1 fit).
        let (k, b) = ([0.9912, 0.9974, 0.9947], [0.0168, 0.2691, 0.1253]);
        let k1 = k.map(|x| x / 9.8);
        let samples: Vec<_> = (0..50)
            .map(|i| {
                let t = i as f64 * 0.13;
                at_rest(0.8 * t.sin(), 1.3 * (0.7 * t).cos(), 9.8) + Vector3::new(0.01, -0.27, -0.12)
            })
            .collect();
        for sign in [BiasSign::Fit, BiasSign::CourseScript] {
            let a = attitude(&samples, &diag(k, b), sign);
            let a1 = attitude(&samples, &diag(k1, b), sign);
            for (p, q) in a.iter().zip(&a1) {
                assert!((p.pitch - q.pitch).abs() < 1e-12 && (p.roll - q.roll).abs() < 1e-12);
            }
        }
    }

    #[test]
    fn the_bias_sign_is_what_the_option_says() {
        // Raw x chosen so that K (x + b) is level: with the fit's sign the board is level,
        // with the script's sign it is not.
        let (k, b) = ([1.0, 1.0, 1.0], [0.5, -0.3, 0.0]);
        let x = Vector3::new(-0.5, 0.3, -9.8);
        let fit = attitude(&[x], &diag(k, b), BiasSign::Fit)[0];
        assert!(fit.pitch.abs() < 1e-15 && fit.roll.abs() < 1e-15);
        let script = attitude(&[x], &diag(k, b), BiasSign::CourseScript)[0];
        let expected = angles(Vector3::new(-1.0, 0.6, -9.8));
        assert_eq!(script, expected);
        assert!(script.pitch < -0.1);
    }

    #[test]
    fn degenerate_vectors_are_marked() {
        let zero = angles(Vector3::zeros());
        assert_eq!(zero, Attitude { pitch: 0.0, roll: 0.0, status: AttitudeStatus::NoGravity });
        assert_eq!(angles(Vector3::new(f64::NAN, 0.0, 1.0)).status, AttitudeStatus::NoGravity);
        assert_eq!(angles(Vector3::new(f64::INFINITY, 0.0, 1.0)).status, AttitudeStatus::NoGravity);
        // Pitch exactly 90° with some y: the roll denominator vanishes.
        let a = angles(Vector3::new(1e300, 1.0, 0.0));
        assert!(a.pitch.is_finite() && a.roll.is_finite());
    }
}
