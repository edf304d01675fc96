//! What the live panel shows, decided here so the page only lays it out: the course's poses
//! and faces ([`LiveCourse`]), which captured point stands for which pose
//! ([`match_poses`]), how much of the sphere the points reach ([`Coverage`]), and whether
//! the serial link is healthy ([`link_healthy`]).
//!
//! Angles are between directions: a point's direction is its mean reading's, whatever its
//! norm, so a miscalibrated board still lights the right pose.

use nalgebra::Vector3;
use serde::Serialize;
use ts_rs::TS;

use crate::capture::acc::DetectorOptions;
use crate::capture::gyro::GyroCaptureOptions;
use crate::capture::mag::{Face, MagCaptureOptions};
use crate::capture::points::FeaturePoint;
use crate::mavlink::DecoderStats;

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

/// A captured point stands for a course pose when it is within this angle of it (°): under
/// half the 53° between a tilt and its side, so a point near a side never takes the tilt.
pub const POSE_MATCH_DEG: f64 = 25.0;
/// An axis direction is reached by a point within this angle of it (°).
pub const COVERAGE_DEG: f64 = 35.0;
/// A point is tilted when it is at least this far from every axis direction (°).
pub const TILTED_DEG: f64 = 20.0;
/// The link is unhealthy when CRC errors and skipped bytes exceed this share of the bytes.
pub const LINK_BAD_SHARE: f64 = 0.02;

/// One of the six faces and the direction of the accelerometer reading on it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, TS)]
pub struct CourseFace {
    pub face: Face,
    pub direction: [f64; 3],
}

/// What a live capture aims at, before any byte arrives: the guide's pictures and targets.
#[derive(Debug, Clone, PartialEq, Serialize, TS)]
pub struct LiveCourse {
    /// Accelerometer: the course's poses ([`COURSE_POSES`]), as reading directions.
    pub poses: Vec<[f64; 3]>,
    /// The six faces in [`Face::ALL`]'s order (the order of `faces` and `coverage`).
    pub faces: Vec<CourseFace>,
    /// Accelerometer: the points the capture takes.
    pub points: usize,
    /// Magnetometer: the samples wanted on each face.
    pub per_face: usize,
    /// Gyroscope: the initial period, the holds and the turns asked for.
    pub gyro: GyroCaptureOptions,
}

impl Default for LiveCourse {
    fn default() -> Self {
        let direction = |face: Face| {
            let mut d = [0.0; 3];
            let i = face.index();
            d[i / 2] = if i % 2 == 0 { 1.0 } else { -1.0 };
            d
        };
        LiveCourse {
            poses: COURSE_POSES.to_vec(),
            faces: Face::ALL.iter().map(|&face| CourseFace { face, direction: direction(face) }).collect(),
            points: DetectorOptions::default().max_points,
            per_face: MagCaptureOptions::default().per_face,
            gyro: GyroCaptureOptions::default(),
        }
    }
}

/// Which captured point stands for which course pose.
#[derive(Debug, Clone, PartialEq, Default, Serialize, TS)]
pub struct PoseMatch {
    /// For each course pose, the index of the point standing for it.
    pub by_pose: Vec<Option<usize>>,
    /// The points standing for no pose, in capture order.
    pub others: Vec<usize>,
}

/// How much of the sphere a capture reaches.
#[derive(Debug, Clone, PartialEq, Default, Serialize, TS)]
pub struct Coverage {
    /// Each axis direction in [`Face::ALL`]'s order: reached by a point within
    /// [`COVERAGE_DEG`] (accelerometer), or holding a sample (magnetometer).
    pub reached: [bool; 6],
    /// Accelerometer: the points at least [`TILTED_DEG`] from every axis direction.
    pub tilted: usize,
    /// Magnetometer: each face holding all its samples.
    pub full: [bool; 6],
}

/// The angle between two directions (°); 180 when either is zero.
fn angle_deg(a: &Vector3<f64>, b: &Vector3<f64>) -> f64 {
    let n = a.norm() * b.norm();
    if n == 0.0 || !n.is_finite() {
        return 180.0;
    }
    (a.dot(b) / n).clamp(-1.0, 1.0).acos().to_degrees()
}

fn axes() -> impl Iterator<Item = Vector3<f64>> {
    LiveCourse::default().faces.into_iter().map(|f| Vector3::from(f.direction))
}

/// Pairs points with course poses, closest pair first, each at most once and within
/// [`POSE_MATCH_DEG`]: a greedy matching, which for poses 37° or more apart is the best one.
pub fn match_poses(points: &[FeaturePoint]) -> PoseMatch {
    let mut pairs: Vec<(f64, usize, usize)> = Vec::new();
    for (i, p) in points.iter().enumerate() {
        for (j, q) in COURSE_POSES.iter().enumerate() {
            let deg = angle_deg(&p.value, &Vector3::from(*q));
            if deg <= POSE_MATCH_DEG {
                pairs.push((deg, i, j));
            }
        }
    }
    pairs.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut by_pose = vec![None; COURSE_POSES.len()];
    let mut used = vec![false; points.len()];
    for (_, i, j) in pairs {
        if by_pose[j].is_none() && !used[i] {
            by_pose[j] = Some(i);
            used[i] = true;
        }
    }
    let others = (0..points.len()).filter(|&i| !used[i]).collect();
    PoseMatch { by_pose, others }
}

/// The accelerometer's coverage: the axis directions its points reach, and the tilted ones.
pub fn acc_coverage(points: &[FeaturePoint]) -> Coverage {
    let mut reached = [false; 6];
    for (r, u) in reached.iter_mut().zip(axes()) {
        *r = points.iter().any(|p| angle_deg(&p.value, &u) < COVERAGE_DEG);
    }
    let tilted = points.iter().filter(|p| axes().all(|u| angle_deg(&p.value, &u) >= TILTED_DEG)).count();
    Coverage { reached, tilted, full: [false; 6] }
}

/// The magnetometer's coverage from its samples per face.
pub fn mag_coverage(counts: &[usize; 6], per_face: usize) -> Coverage {
    Coverage { reached: counts.map(|n| n > 0), tilted: 0, full: counts.map(|n| n >= per_face) }
}

/// The link is healthy while CRC errors and skipped bytes stay within [`LINK_BAD_SHARE`] of
/// the bytes received (a byte or two of garbage at the start is not a bad cable).
pub fn link_healthy(stats: &DecoderStats) -> bool {
    let bad = (stats.crc_errors + stats.dropped_bytes) as f64;
    bad <= LINK_BAD_SHARE * stats.bytes_in.max(1) as f64
}

#[cfg(test)]
mod tests {
    use super::*;

    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    fn point(index: usize, v: [f64; 3]) -> FeaturePoint {
        FeaturePoint { index, value: Vector3::from(v) * 9.8 }
    }

    #[test]
    fn points_stand_for_the_nearest_pose_within_the_limit() {
        let points = [
            point(0, [0.05, 0.0, -1.0]), // level
            point(1, [0.0, -0.6, -0.8]), // the first tilt, not level (37° away)
            point(2, [0.7, 0.7, 0.0]),   // 45° from two sides: no pose
            point(3, [0.02, 0.0, -1.0]), // level again, closer: takes the pose
        ];
        let m = match_poses(&points);
        assert_eq!(m.by_pose.len(), COURSE_POSES.len());
        assert_eq!(m.by_pose[0], Some(3));
        assert_eq!(m.by_pose[6], Some(1));
        assert_eq!(m.by_pose.iter().flatten().count(), 2);
        assert_eq!(m.others, vec![0, 2]);
        assert_eq!(match_poses(&[]).by_pose, vec![None; 10]);
    }

    #[test]
    fn a_point_just_beyond_the_match_angle_stands_for_no_pose() {
        let inside = (POSE_MATCH_DEG - 0.5).to_radians();
        let outside = (POSE_MATCH_DEG + 0.5).to_radians();
        // Turned from upside down (pose 6), the one pose with no tilt beside it.
        let at = |a: f64| point(0, [a.sin(), 0.0, a.cos()]);
        assert_eq!(match_poses(&[at(inside)]).by_pose[5], Some(0));
        assert_eq!(match_poses(&[at(outside)]).others, vec![0]);
    }

    #[test]
    fn coverage_counts_the_directions_reached_and_the_tilted_points() {
        let points = [point(0, [0.0, 0.0, -1.0]), point(1, [1.0, 0.0, 0.0]), point(2, [0.0, -0.6, -0.8])];
        let c = acc_coverage(&points);
        // +x and −z; the tilt is 37° from −z, beyond the coverage angle.
        assert_eq!(c.reached, [true, false, false, false, false, true]);
        assert_eq!(c.tilted, 1);
        let m = mag_coverage(&[40, 3, 0, 0, 0, 41], 40);
        assert_eq!(m.reached, [true, true, false, false, false, true]);
        assert_eq!(m.full, [true, false, false, false, false, true]);
    }

    #[test]
    fn the_link_is_unhealthy_beyond_two_percent_of_bad_bytes() {
        let stats = |bytes_in, crc_errors, dropped_bytes| DecoderStats {
            bytes_in,
            crc_errors,
            dropped_bytes,
            ..DecoderStats::default()
        };
        assert!(link_healthy(&stats(0, 0, 0)));
        assert!(link_healthy(&stats(1000, 10, 10)));
        assert!(!link_healthy(&stats(1000, 10, 11)));
        assert!(!link_healthy(&stats(0, 1, 1)));
    }

    #[test]
    fn the_course_names_the_faces_in_the_order_of_the_counts() {
        let c = LiveCourse::default();
        assert_eq!((c.points, c.per_face, c.poses.len()), (10, 40, 10));
        let names: Vec<String> = c.faces.iter().map(|f| f.face.to_string()).collect();
        assert_eq!(names, ["+x", "-x", "+y", "-y", "+z", "-z"]);
        assert_eq!(c.faces[3].direction, [0.0, -1.0, 0.0]);
    }
}
