//! How the points cover the sphere of directions ([`Coverage`]), and which poses to add.

use nalgebra::{SymmetricEigen, Vector3};
use serde::Serialize;
use ts_rs::TS;

use crate::lang::Note;
use crate::par::by_chunks;

/// How the points cover the sphere of directions.
#[derive(Debug, Clone, PartialEq, Serialize, TS)]
pub struct Coverage {
    /// Eigenvalues (ascending) of `mean(d dᵀ)` for the unit directions `d` of `x + b`;
    /// they sum to 1 and are each 1/3 for an even cover.
    pub scatter_eigenvalues: [f64; 3],
    /// Length of the mean direction: 0 for an even cover, near 1 when all point one way.
    pub mean_direction: f64,
    /// `√(λmin/λmax)` of the covariance of the points themselves: 0 when they lie in a plane.
    pub flatness: f64,
    /// Points per face `+x, −x, +y, −y, +z, −z` (the face of a direction is its largest
    /// component).
    pub faces: [usize; 6],
    /// Faces with no point, named `"+x"`, `"-z"`, ….
    pub missing_faces: Vec<String>,
}

pub(super) const FACE_NAMES: [&str; 6] = ["+x", "-x", "+y", "-y", "+z", "-z"];

/// The sums of one chunk of points in [`coverage`]'s pass.
#[derive(Default)]
struct DirectionSums {
    /// `Σ d dᵀ` of the unit directions, upper triangle (xx, xy, xz, yy, yz, zz).
    scatter: [f64; 6],
    mean_dir: Vector3<f64>,
    faces: [usize; 6],
    /// `Σ y` and `Σ y yᵀ` (upper triangle) of `y = x + b`.
    sum: Vector3<f64>,
    squares: [f64; 6],
}

/// The upper triangle of `v vᵀ`, in [`DirectionSums`]' order.
#[inline(always)]
fn outer(v: &Vector3<f64>) -> [f64; 6] {
    [v.x * v.x, v.x * v.y, v.x * v.z, v.y * v.y, v.y * v.z, v.z * v.z]
}

fn add(sum: &mut [f64; 6], v: [f64; 6]) {
    for (s, v) in sum.iter_mut().zip(v) {
        *s += v;
    }
}

fn symmetric(u: &[f64; 6]) -> nalgebra::Matrix3<f64> {
    nalgebra::Matrix3::new(u[0], u[1], u[2], u[1], u[3], u[4], u[2], u[4], u[5])
}

/// Coverage of the sphere by the directions of `x + b`. One pass over the points, summed by
/// chunks like the fit's (every core natively, the same bits everywhere). The points'
/// covariance comes from the sums of `y = x + b`, the data shifted by the fitted centre, so
/// the one-pass formula `Σ y yᵀ / n − ȳ ȳᵀ` loses nothing to cancellation: `ȳ` is small
/// next to `y` for points around the sphere.
pub fn coverage(points: &[Vector3<f64>], bias: &Vector3<f64>) -> Coverage {
    let n = points.len().max(1) as f64;
    let parts = by_chunks(points, |chunk| {
        let mut s = DirectionSums::default();
        for p in chunk {
            let y = p + bias;
            s.sum += y;
            add(&mut s.squares, outer(&y));
            let norm = y.norm();
            if norm == 0.0 {
                continue;
            }
            let d = y / norm;
            add(&mut s.scatter, outer(&d));
            s.mean_dir += d;
            let axis = d.iamax();
            let face = 2 * axis + usize::from(d[axis] < 0.0);
            if let Some(c) = s.faces.get_mut(face) {
                *c += 1;
            }
        }
        s
    });
    let mut total = DirectionSums::default();
    for s in &parts {
        add(&mut total.scatter, s.scatter);
        total.mean_dir += s.mean_dir;
        total.sum += s.sum;
        add(&mut total.squares, s.squares);
        for (f, c) in total.faces.iter_mut().zip(s.faces) {
            *f += c;
        }
    }
    let DirectionSums { scatter, mean_dir, faces, sum, squares } = total;
    let mut ev: Vec<f64> = SymmetricEigen::new(symmetric(&scatter) / n).eigenvalues.iter().copied().collect();
    ev.sort_by(f64::total_cmp);
    let mean = sum / n;
    let cov = symmetric(&squares) / n - mean * mean.transpose();
    let cev = SymmetricEigen::new(cov).eigenvalues;
    let (lo, hi) = (cev.min(), cev.max());
    Coverage {
        scatter_eigenvalues: [ev[0], ev[1], ev[2]],
        mean_direction: (mean_dir / n).norm(),
        flatness: if hi > 0.0 { (lo.max(0.0) / hi).sqrt() } else { 0.0 },
        faces,
        missing_faces: faces
            .iter()
            .zip(FACE_NAMES)
            .filter(|(c, _)| **c == 0)
            .map(|(_, f)| f.to_string())
            .collect(),
    }
}

/// Below this flatness the points count as one plane.
pub(super) const FLAT: f64 = 1e-3;

/// What poses to add, as a note (`fit.planar`, `fit.missing_faces`, `fit.spread_poses`).
pub(super) fn pose_hint(c: &Coverage) -> CoverageNote {
    if c.flatness < FLAT {
        CoverageNote::Planar { flatness: c.flatness }
    } else if !c.missing_faces.is_empty() {
        CoverageNote::MissingFaces { faces: c.missing_faces.join(", ") }
    } else {
        CoverageNote::SpreadPoses
    }
}

pub(super) fn coverage_warnings(c: &Coverage, warnings: &mut Vec<Note>) {
    if c.flatness < FLAT || !c.missing_faces.is_empty() {
        warnings.push(Note::of(&pose_hint(c)));
    }
    if c.mean_direction > 0.8 {
        warnings.push(Note::of(&CoverageNote::OneSided { mean_direction: c.mean_direction }));
    }
}

crate::messages! {
    /// What the spread of the points lacks.
    #[derive(Debug, Clone, PartialEq)]
    pub(super) enum CoverageNote about Fit {
        /// The points lie in one plane.
        Planar { flatness: f64 } => "fit.planar",
            en: "the points lie in one plane; add poses that tilt the board out of that plane (every axis pointing up and down)",
            zh: "这些点位于同一平面内；请增加让板子离开该平面的姿态（各轴分别朝上、朝下）";
        /// Some faces have no point; `faces` lists them.
        MissingFaces { faces: String } => "fit.missing_faces",
            en: "no points on the faces {faces}; add poses with the measured vector along {faces} (for the accelerometer: each of these axes pointing up and down)",
            zh: "{faces} 这些面上没有点；请增加测量向量沿 {faces} 的姿态（加速度计：让这些轴分别朝上、朝下）";
        /// The general advice.
        SpreadPoses => "fit.spread_poses",
            en: "spread the poses over all six faces and the directions in between",
            zh: "请让姿态覆盖全部六个面以及面与面之间的方向";
        /// The directions all point one way.
        OneSided { mean_direction: f64 } => "fit.one_sided",
            en: "the directions all point one way (mean direction length {mean_direction:.2}); scale and bias are then confounded: add the opposite poses",
            zh: "方向几乎都朝同一侧（平均方向长度 {mean_direction:.2}）；此时比例因子与零偏相互混淆：请增加相反的姿态";
    }
}
