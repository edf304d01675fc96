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
//! * **Detected** ([`detect`]): found again in a raw 3-axis stream with the logger's rule,
//!   by feeding the stream sample by sample through the same state machine the page and
//!   `calib capture` use ([`crate::capture::AccCapture`]), so a detected point and a point
//!   captured live are the same computation.
//!
//! # The capture rule ([`DetectorOptions`], course defaults)
//! 1. *Still*: with a gyro, the board is still while `‖ω‖ < gyro_threshold` (0.1 rad/s).
//!    It must stay still for more than `still_seconds` (1 s, i.e. `⌊rate·still_seconds⌋ + 1`
//!    samples).
//! 2. *Averaging*: the next `window` (100) samples, still throughout, are averaged. The
//!    standard deviation of their norms (MATLAB's `std`, `n − 1`) must be below
//!    `norm_std_factor · g` (0.005 g), else the attempt is rejected as not steady and, while
//!    the board stays still, judged again half a window (50 samples) later on a window
//!    slid by half. (The capture records of `e_acc1_A.bin` all fall on one 50-sample grid,
//!    372 + 50 k, which suggests the logger also decides every 50 samples.)
//! 3. *Distance*: the mean must be at least `min_distance_factor · g` (0.1 g) from every
//!    earlier point, else it is rejected as too close.
//! 4. After a capture or a too-close rejection the board must move (one sample not still)
//!    before the next attempt, so a board left lying does not produce a rejection every
//!    second. Capture stops after `max_points` (10).
//!
//! *Without a gyro* the rate is estimated from the accelerometer itself: over the last
//! `tilt_seconds` (0.2 s) of samples, the tilt rate is
//! `‖ā_late − ā_early‖ / (‖ā‖ · tilt_seconds / 2)` (rad/s), where `ā_early`, `ā_late` are the
//! means of the two halves of the window and `ā` of all of it: the angular speed at which
//! the gravity direction turns. It is compared with the same `gyro_threshold`. Rotation
//! about the vertical is invisible to it, which does not matter here: a feature point only
//! needs the gravity direction to be constant. With the course's noise (σ ≈ 0.03 m/s²) the
//! estimate's own noise is about 0.01 rad/s, well below the threshold.
//!
//! # The course file against the rule
//! In `e_acc1_A.bin` points 2 and 7 (1-based) are 0.925 m/s² apart, less than 0.1 g =
//! 0.98 m/s²: the logger that recorded it did not enforce the distance rule against every
//! earlier point as the course describes it. Detection with the defaults still finds all
//! ten poses in that file (without a gyro; the file has none), because its windows fall
//! elsewhere in the same still periods: its points 2 and 7 come out 0.998 m/s² apart.

use nalgebra::Vector3;
use serde::Serialize;
use thiserror::Error;

use crate::capture::{AccCapture, CaptureError, CaptureEvent, RejectReason};
use crate::lang::Bilingual;
use crate::samples::Samples;

/// First field (0-based) of the logged feature point: rows 4–6 of the course log.
pub const LOGGED_POINT_FIELD: usize = 3;

/// One feature point: the record (sample index) where it was captured and its value.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FeaturePoint {
    /// Record of the log (0-based) at which the point was captured: the last sample of its
    /// averaging window.
    pub index: usize,
    /// The mean accelerometer vector over the window (m/s², or whatever unit the stream has).
    pub value: Vector3<f64>,
}

/// The feature points a course log carries in rows 4–6: every record where one of those
/// fields is non-zero. A table narrower than 6 fields has none.
pub fn logged_points(samples: &Samples) -> Vec<FeaturePoint> {
    if samples.fields < LOGGED_POINT_FIELD + 3 {
        return Vec::new();
    }
    samples
        .vectors(LOGGED_POINT_FIELD)
        .into_iter()
        .enumerate()
        .filter(|(_, v)| v.iter().any(|x| *x != 0.0))
        .map(|(index, value)| FeaturePoint { index, value })
        .collect()
}

/// The thresholds of the capture rule (see the module docs); `Default` is the course's.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, serde::Deserialize)]
#[serde(default)]
pub struct DetectorOptions {
    /// Sample rate (Hz): 250 for the course logger.
    pub rate_hz: f64,
    /// Angular rate below which the board is still (rad/s): 0.1.
    pub gyro_threshold: f64,
    /// The board must be still for more than this long before averaging (s): 1.
    pub still_seconds: f64,
    /// Samples averaged into one point: 100.
    pub window: usize,
    /// The norms in the window must have a standard deviation below this times `g`: 0.005.
    pub norm_std_factor: f64,
    /// A new point must be at least this times `g` from every earlier one: 0.1.
    pub min_distance_factor: f64,
    /// Capture stops after this many points: 10.
    pub max_points: usize,
    /// Gravity in the stream's unit: 9.8 (m/s²), or 1 for a stream in g.
    pub g: f64,
    /// Without a gyro: the window over which the tilt rate is estimated (s): 0.2.
    pub tilt_seconds: f64,
}

impl Default for DetectorOptions {
    fn default() -> Self {
        DetectorOptions {
            rate_hz: 250.0,
            gyro_threshold: 0.1,
            still_seconds: 1.0,
            window: 100,
            norm_std_factor: 0.005,
            min_distance_factor: 0.1,
            max_points: 10,
            g: 9.8,
            tilt_seconds: 0.2,
        }
    }
}

/// Something the student should know about a detection; not an error.
#[derive(Debug, Clone, PartialEq, Serialize, Error)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum DetectWarning {
    /// No gyro: stillness came from the accelerometer's tilt rate.
    #[error("no gyro data: stillness was judged from how fast the accelerometer's direction turns")]
    NoGyro,
    /// The gyro stream is shorter than the accelerometer's.
    #[error("the gyro has {gyro} samples but the accelerometer {acc}; after the gyro ends stillness is judged from the accelerometer alone. Log both at the same rate")]
    GyroShort { acc: usize, gyro: usize },
    /// Fewer points than wanted.
    #[error("found {found} feature points of {wanted}; hold the board still in more distinct poses")]
    FewPoints { found: usize, wanted: usize },
    /// An attempt at a point was rejected.
    #[error("the pose ending at sample {sample} was rejected: {reason}")]
    Rejected { sample: usize, reason: RejectReason },
}

impl Bilingual for DetectWarning {
    fn zh(&self) -> String {
        match self {
            DetectWarning::NoGyro => "没有陀螺仪数据：静止判断依据加速度计方向的变化速度".to_owned(),
            DetectWarning::GyroShort { acc, gyro } => format!(
                "陀螺仪有 {gyro} 个样本而加速度计有 {acc} 个；陀螺仪数据结束后仅依据加速度计判断静止。请以相同频率记录两者"
            ),
            DetectWarning::FewPoints { found, wanted } => {
                format!("只找到 {found} 个特征点（需要 {wanted} 个）；请在更多不同姿态下保持静止")
            }
            DetectWarning::Rejected { sample, reason } => {
                format!("在第 {sample} 个样本结束的姿态被拒绝：{}", reason.zh())
            }
        }
    }

    fn params(&self) -> crate::lang::Params {
        match self {
            DetectWarning::NoGyro => crate::params! {},
            DetectWarning::GyroShort { acc, gyro } => crate::params! {"acc" => *acc, "gyro" => *gyro},
            DetectWarning::FewPoints { found, wanted } => {
                crate::params! {"found" => *found, "wanted" => *wanted}
            }
            DetectWarning::Rejected { sample, reason } => {
                let mut p = reason.params();
                p.insert("sample", (*sample).into());
                p
            }
        }
    }

    fn code(&self) -> &'static str {
        match self {
            DetectWarning::NoGyro => "features.no_gyro",
            DetectWarning::GyroShort { .. } => "features.gyro_short",
            DetectWarning::FewPoints { .. } => "features.few_points",
            DetectWarning::Rejected { .. } => "features.rejected",
        }
    }
}

/// The points found in a stream, and what the student should know about them.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Detection {
    /// The captured points, in capture order.
    pub points: Vec<FeaturePoint>,
    /// Missing gyro, rejections, too few points.
    pub warnings: Vec<DetectWarning>,
}

/// Finds feature points in a raw accelerometer stream by feeding it, sample by sample,
/// through [`AccCapture`] (see the module docs for the rule). `gyro`, when given, is the
/// angular rate (rad/s) at the same samples.
pub fn detect(
    acc: &[Vector3<f64>],
    gyro: Option<&[Vector3<f64>]>,
    options: &DetectorOptions,
) -> Result<Detection, CaptureError> {
    let mut capture = AccCapture::without_log(*options)?;
    let mut warnings = Vec::new();
    match gyro {
        None => warnings.push(DetectWarning::NoGyro),
        Some(g) if g.len() < acc.len() => {
            warnings.push(DetectWarning::GyroShort { acc: acc.len(), gyro: g.len() })
        }
        Some(_) => {}
    }
    for (k, a) in acc.iter().enumerate() {
        let w = gyro.and_then(|g| g.get(k)).copied();
        match capture.push(*a, w) {
            Some(CaptureEvent::Rejected { reason, sample, .. }) => {
                warnings.push(DetectWarning::Rejected { sample, reason })
            }
            Some(CaptureEvent::Done) => break,
            _ => {}
        }
    }
    let points = capture.points().to_vec();
    if points.len() < options.max_points {
        warnings.push(DetectWarning::FewPoints { found: points.len(), wanted: options.max_points });
    }
    Ok(Detection { points, warnings })
}

#[cfg(test)]
mod tests {
    use super::*;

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
    }

    /// A still stretch `n` samples long at `a`, noise-free, with a still gyro.
    fn hold(a: Vector3<f64>, n: usize, acc: &mut Vec<Vector3<f64>>, gyro: &mut Vec<Vector3<f64>>) {
        acc.extend(std::iter::repeat_n(a, n));
        gyro.extend(std::iter::repeat_n(Vector3::zeros(), n));
    }

    fn spin(n: usize, acc: &mut Vec<Vector3<f64>>, gyro: &mut Vec<Vector3<f64>>) {
        let last = acc.last().copied().unwrap_or_else(Vector3::zeros);
        acc.extend(std::iter::repeat_n(last, n));
        gyro.extend(std::iter::repeat_n(Vector3::new(0.0, 0.5, 0.0), n));
    }

    #[test]
    fn detect_counts_stillness_then_averages_the_window() {
        let (mut acc, mut gyro) = (Vec::new(), Vec::new());
        let up = Vector3::new(0.0, 0.0, -9.8);
        let side = Vector3::new(9.75, 0.0, 0.0); // exact in binary, so is the mean
        hold(up, 400, &mut acc, &mut gyro);
        spin(50, &mut acc, &mut gyro);
        hold(side, 400, &mut acc, &mut gyro);
        let d = detect(&acc, Some(&gyro), &DetectorOptions::default()).expect("default options are valid");
        // 251 still samples (more than 1 s at 250 Hz), then 100 averaged: the point is at
        // sample 350 of each still stretch.
        let at: Vec<usize> = d.points.iter().map(|p| p.index).collect();
        assert_eq!(at, vec![350, 450 + 350]);
        assert_eq!(d.points[1].value, side);
        assert!(d.warnings.contains(&DetectWarning::FewPoints { found: 2, wanted: 10 }));
    }

    #[test]
    fn a_pose_too_close_to_an_earlier_one_is_rejected() {
        let (mut acc, mut gyro) = (Vec::new(), Vec::new());
        let up = Vector3::new(0.0, 0.0, -9.8);
        hold(up, 400, &mut acc, &mut gyro);
        spin(50, &mut acc, &mut gyro);
        // 0.9 m/s² away: less than 0.1 g.
        hold(up + Vector3::new(0.9, 0.0, 0.0), 400, &mut acc, &mut gyro);
        let options = DetectorOptions { max_points: 2, ..DetectorOptions::default() };
        let d = detect(&acc, Some(&gyro), &options).map(|d| d.warnings).unwrap_or_default();
        assert!(d.iter().any(|w| matches!(
            w,
            DetectWarning::Rejected { sample: 800, reason: RejectReason::TooClose { nearest: 0, .. } }
        )));
    }
}
