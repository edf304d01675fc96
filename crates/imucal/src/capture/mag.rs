//! The magnetometer's capture state machine ([`MagCapture`]), fed one sample at a time.
//!
//! Each sample is filed under the face the board lies on: the axis whose accelerometer
//! reading exceeds 0.8 g in magnitude, sign included (+x, −x, +y, −y, +z, −z). A sample is
//! accepted while its face has fewer than 40 and it is at least 0.04 gauss from every
//! sample accepted before (any face); done when all six faces are full. The check is a scan
//! over at most 240 accepted samples.
//!
//! The course's `e3_m_A.bin` has many samples only 0.035 gauss from an earlier one: the
//! logger that recorded it evidently used 0.035 gauss, not the 0.04 the course text gives.
//! [`MagCaptureOptions::min_distance`] is adjustable; the default follows the text.

use nalgebra::Vector3;
use serde::Serialize;
use ts_rs::TS;

use crate::capture::error::{count, non_negative, positive, CaptureError};
use crate::samples::Samples;

/// A face of the board: the body axis pointing along gravity's reaction, sign included.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, TS)]
pub enum Face {
    #[serde(rename = "+x")]
    PlusX,
    #[serde(rename = "-x")]
    MinusX,
    #[serde(rename = "+y")]
    PlusY,
    #[serde(rename = "-y")]
    MinusY,
    #[serde(rename = "+z")]
    PlusZ,
    #[serde(rename = "-z")]
    MinusZ,
}

impl Face {
    /// All six, in the order of [`MagCapture::counts`].
    pub const ALL: [Face; 6] =
        [Face::PlusX, Face::MinusX, Face::PlusY, Face::MinusY, Face::PlusZ, Face::MinusZ];

    /// Position in [`Face::ALL`].
    pub fn index(self) -> usize {
        self as usize
    }

    /// The face for accelerometer reading `acc`: the axis of largest magnitude, if that
    /// magnitude exceeds `threshold` (0.8 g in the course).
    pub fn from_acc(acc: Vector3<f64>, threshold: f64) -> Option<Face> {
        let axis = acc.iamax();
        let a = acc[axis];
        if a.is_nan() || a.abs() <= threshold {
            return None;
        }
        Face::ALL.get(2 * axis + usize::from(a < 0.0)).copied()
    }
}

impl std::fmt::Display for Face {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let name = ["+x", "-x", "+y", "-y", "+z", "-z"];
        f.write_str(name.get(self.index()).copied().unwrap_or("?"))
    }
}

/// The magnetometer capture rule; `Default` is the course's.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, TS)]
pub struct MagCaptureOptions {
    /// Gravity in the accelerometer's unit: 9.8.
    pub g: f64,
    /// A face is the axis with `|a| >` this times `g`: 0.8.
    pub face_factor: f64,
    /// Samples per face: 40.
    pub per_face: usize,
    /// Minimum distance from every earlier accepted sample (gauss): 0.04.
    pub min_distance: f64,
}

impl Default for MagCaptureOptions {
    fn default() -> Self {
        MagCaptureOptions { g: 9.8, face_factor: 0.8, per_face: 40, min_distance: 0.04 }
    }
}

/// One accepted magnetometer sample.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, TS)]
pub struct MagSample {
    /// The face the board lay on.
    pub face: Face,
    /// Index of the pushed sample.
    pub sample: usize,
    /// The magnetometer vector (gauss).
    #[ts(as = "[f64; 3]")]
    pub value: Vector3<f64>,
}

/// What one magnetometer sample caused.
#[derive(Debug, Clone, PartialEq, Serialize, TS)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum MagEvent {
    /// Accepted for `face`, which now holds `face_count`; `total` accepted over all faces.
    Accepted {
        face: Face,
        sample: usize,
        #[ts(as = "[f64; 3]")]
        value: Vector3<f64>,
        face_count: usize,
        total: usize,
    },
    /// All faces are full. Reported once, on the sample after the last acceptance.
    Done,
}

/// The magnetometer capture machine (see the module docs).
#[derive(Debug, Clone)]
pub struct MagCapture {
    options: MagCaptureOptions,
    threshold: f64,
    accepted: Vec<MagSample>,
    counts: [usize; 6],
    pushed: usize,
    done_reported: bool,
}

impl MagCapture {
    /// A machine with the given rule.
    pub fn new(options: MagCaptureOptions) -> Result<Self, CaptureError> {
        let g = positive("g", options.g)?;
        let factor = positive("face_factor", options.face_factor)?;
        non_negative("min_distance", options.min_distance)?;
        // Six faces of at most this many: keeps the scan and the buffer small.
        count("per_face", options.per_face as f64, 1)?;
        Ok(MagCapture {
            options,
            threshold: factor * g,
            accepted: Vec::new(),
            counts: [0; 6],
            pushed: 0,
            done_reported: false,
        })
    }

    /// Feeds one magnetometer sample (gauss) and the accelerometer at the same instant.
    /// Samples off every face, on a full face, or too close to an accepted one give `None`.
    pub fn push(&mut self, mag: Vector3<f64>, acc: Vector3<f64>) -> Option<MagEvent> {
        let sample = self.pushed;
        self.pushed += 1;
        if self.is_done() {
            if self.done_reported {
                return None;
            }
            self.done_reported = true;
            return Some(MagEvent::Done);
        }
        if !mag.iter().all(|x| x.is_finite()) {
            return None;
        }
        let face = Face::from_acc(acc, self.threshold)?;
        let slot = self.counts.get_mut(face.index())?;
        if *slot >= self.options.per_face {
            return None;
        }
        let limit = self.options.min_distance;
        // The newest first: a board turning slowly is nearest the last sample kept.
        if self.accepted.iter().rev().any(|s| (s.value - mag).norm() < limit) {
            return None;
        }
        *slot += 1;
        let face_count = *slot;
        self.accepted.push(MagSample { face, sample, value: mag });
        Some(MagEvent::Accepted { face, sample, value: mag, face_count, total: self.accepted.len() })
    }

    /// Samples wanted on each face.
    pub fn per_face(&self) -> usize {
        self.options.per_face
    }

    /// Accepted samples per face, in the order of [`Face::ALL`].
    pub fn counts(&self) -> [usize; 6] {
        self.counts
    }

    /// The accepted samples, in order of acceptance.
    pub fn samples(&self) -> &[MagSample] {
        &self.accepted
    }

    /// True when every face holds `per_face` samples.
    pub fn is_done(&self) -> bool {
        self.counts.iter().all(|&c| c >= self.options.per_face)
    }

    /// The course logger's layout: 3 fields, one record per accepted sample (gauss).
    pub fn log(&self) -> Samples {
        let values: Vec<Vector3<f64>> = self.accepted.iter().map(|s| s.value).collect();
        Samples::from_vectors(&values)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    #[test]
    fn faces_follow_the_dominant_axis_with_its_sign() {
        let t = 0.8 * 9.8;
        assert_eq!(Face::from_acc(Vector3::new(0.3, -9.7, 1.0), t), Some(Face::MinusY));
        assert_eq!(Face::from_acc(Vector3::new(0.0, 0.0, 9.8), t), Some(Face::PlusZ));
        // 45° between two axes: neither exceeds 0.8 g.
        assert_eq!(Face::from_acc(Vector3::new(6.93, 0.0, -6.93), t), None);
        assert_eq!(Face::from_acc(Vector3::new(f64::NAN, 0.0, 0.0), t), None);
        assert_eq!(Face::MinusZ.to_string(), "-z");
    }

    #[test]
    fn mag_capture_spaces_samples_and_fills_faces() {
        let options = MagCaptureOptions { per_face: 2, ..MagCaptureOptions::default() };
        let mut c = MagCapture::new(options).expect("valid options");
        let down = Vector3::new(0.0, 0.0, -9.75);
        let m = Vector3::new(0.2, 0.0, 0.4);
        assert!(c.push(m, down).is_some());
        // 0.03 gauss away: too close.
        assert_eq!(c.push(m + Vector3::new(0.03, 0.0, 0.0), down), None);
        assert!(c.push(m + Vector3::new(0.05, 0.0, 0.0), down).is_some());
        // The face is full.
        assert_eq!(c.push(m + Vector3::new(0.2, 0.0, 0.0), down), None);
        assert_eq!(c.counts(), [0, 0, 0, 0, 0, 2]);
        let mut k = 0.0;
        for face in 0..5 {
            let mut a = Vector3::zeros();
            a[face / 2] = if face % 2 == 0 { 9.8 } else { -9.8 };
            for _ in 0..2 {
                k += 1.0;
                c.push(Vector3::new(-0.5, 0.1 * k, 0.0), a);
            }
        }
        assert!(c.is_done());
        assert_eq!(c.counts(), [2; 6]);
        assert_eq!(c.push(m, down), Some(MagEvent::Done));
        assert_eq!(c.push(m, down), None);
        assert_eq!(c.log().len(), 12);
    }
}
