//! Accelerometer feature points: the static poses the fit works on.
//!
//! A feature point is the mean of the accelerometer over a short still period; at rest the
//! accelerometer measures only gravity, so the calibrated points should all have norm `g`.
//! Two sources:
//!
//! * **Logged** ([`logged_points`]): the course logger writes them into the log itself. In
//!   `e_acc1_A.bin` rows 4–6 (fields 3..6) are zero except at the 10 records where a point
//!   was captured; there they hold the mean of the last 100 samples of rows 1–3, that record
//!   included.
//! * **Detected** ([`detect`](super::detect())): found again in a raw 3-axis stream with
//!   the logger's rule, by feeding the stream sample by sample through the same state
//!   machine the page and `calib capture` use ([`AccCapture`](super::AccCapture)), so a
//!   detected point and a point captured live are the same computation.

use nalgebra::Vector3;
use serde::Serialize;
use ts_rs::TS;

use crate::io::roles;
use crate::samples::Samples;

/// First field (0-based) of the logged feature point: rows 4–6 of the course log.
pub const LOGGED_POINT_FIELD: usize = 3;

/// One feature point: the record (sample index) where it was captured and its value.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, TS)]
pub struct FeaturePoint {
    /// Record of the log (0-based) at which the point was captured: the last sample of its
    /// averaging window.
    pub index: usize,
    /// The mean accelerometer vector over the window (m/s², or whatever unit the stream has).
    #[ts(as = "[f64; 3]")]
    pub value: Vector3<f64>,
}

/// The feature points a course log carries in rows 4–6: every record where one of those
/// fields is non-zero, provided they are zero except at a few records
/// ([`roles::is_sparse`]): rows 4–6 that are non-zero throughout are another sensor (a
/// gyroscope), not points. A table narrower than 6 fields has none.
pub fn logged_points(samples: &Samples) -> Vec<FeaturePoint> {
    if !roles::is_sparse(samples, LOGGED_POINT_FIELD) {
        return Vec::new();
    }
    nonzero_records(samples, LOGGED_POINT_FIELD)
}

/// Every record where one of fields `first..first + 3` is non-zero, as a point: the
/// points of an explicit choice of fields (`--points-fields`), without the sparsity rule.
pub fn nonzero_records(samples: &Samples, first: usize) -> Vec<FeaturePoint> {
    samples
        .vectors(first)
        .into_iter()
        .enumerate()
        .filter(|(_, v)| v.iter().any(|x| *x != 0.0))
        .map(|(index, value)| FeaturePoint { index, value })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    #[test]
    fn logged_points_are_the_nonzero_records_of_rows_4_to_6() {
        let mut s = Samples::new(6);
        for k in 0..5 {
            let p = if k == 3 { [1.0, 0.0, -2.0] } else { [0.0; 3] };
            s.values.extend_from_slice(&[k as f64, 0.5, 9.8]);
            s.values.extend_from_slice(&p);
        }
        assert_eq!(logged_points(&s), vec![FeaturePoint { index: 3, value: Vector3::new(1.0, 0.0, -2.0) }]);
        assert!(logged_points(&Samples::from_vectors(&[Vector3::new(1.0, 2.0, 3.0)])).is_empty());
        // Non-zero at every record: a gyroscope, not points (but an explicit choice takes them).
        let gyro =
            Samples { fields: 6, values: [0.0, 0.0, 9.8, 0.01, -0.02, 0.003].repeat(8), timestamps_us: None };
        assert!(logged_points(&gyro).is_empty());
        assert_eq!(nonzero_records(&gyro, 3).len(), 8);
    }
}
