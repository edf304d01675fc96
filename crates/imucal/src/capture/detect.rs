//! Feature points found again in a raw accelerometer stream ([`detect`]): the stream fed,
//! sample by sample, through the accelerometer's capture machine ([`AccCapture`], whose
//! docs give the rule), so a detected point and a point captured live are the same
//! computation.
//!
//! # The course file against the rule
//! In `e_acc1_A.bin` points 2 and 7 (1-based) are 0.925 m/s² apart, less than 0.1 g =
//! 0.98 m/s²: the logger that recorded it did not enforce the distance rule against every
//! earlier point as the course describes it. Detection with the defaults still finds all
//! ten poses in that file (without a gyro; the file has none), because its windows fall
//! elsewhere in the same still periods: its points 2 and 7 come out 0.998 m/s² apart.

use nalgebra::Vector3;
use serde::Serialize;
use ts_rs::TS;

use crate::capture::acc::{AccCapture, CaptureEvent, DetectorOptions, RejectReason};
use crate::capture::error::CaptureError;
use crate::capture::points::FeaturePoint;
use crate::lang::Bilingual;

crate::messages! {
    /// Something the student should know about a detection; not an error.
    #[derive(Debug, Clone, PartialEq, Serialize, TS)]
    #[serde(tag = "kind", rename_all = "snake_case")]
    pub enum DetectWarning about Fit impl Error {
        /// No gyro: stillness came from the accelerometer's tilt rate.
        NoGyro => "features.no_gyro",
            en: "no gyro data: stillness was judged from how fast the accelerometer's direction turns",
            zh: "没有陀螺仪数据：静止判断依据加速度计方向的变化速度";
        /// The gyro stream is shorter than the accelerometer's.
        GyroShort { acc: usize, gyro: usize } => "features.gyro_short",
            en: "the gyro has {gyro} samples but the accelerometer {acc}; after the gyro ends stillness is judged from the accelerometer alone. Log both at the same rate",
            zh: "陀螺仪有 {gyro} 个样本而加速度计有 {acc} 个；陀螺仪数据结束后仅依据加速度计判断静止。请以相同频率记录两者";
        /// Fewer points than wanted.
        FewPoints { found: usize, wanted: usize } => "features.few_points",
            en: "found {found} feature points of {wanted}; hold the board still in more distinct poses",
            zh: "只找到 {found} 个特征点（需要 {wanted} 个）；请在更多不同姿态下保持静止";
        /// An attempt at a point was rejected.
        Rejected { sample: usize, reason: RejectReason } => "features.rejected",
            let reason_zh = reason.zh();
            en: "the pose ending at sample {sample} was rejected: {reason}",
            zh: "在第 {sample} 个样本结束的姿态被拒绝：{reason_zh}",
            params = {
                let mut params = reason.params();
                params.insert("sample", (*sample).into());
                params
            };
    }
}

/// The points found in a stream, and what the student should know about them.
#[derive(Debug, Clone, PartialEq, Serialize, TS)]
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

    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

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
