//! Closed-form ellipsoid fit: a starting point for Levenberg–Marquardt and a cross-check.
//!
//! Points of a sensor with the error model `h = S (x + b)` and `‖h‖ = g` lie on the
//! ellipsoid `(x + b)ᵀ S² (x + b) = g²`, a quadric `xᵀAx + βᵀx + c = 0`. Its ten
//! coefficients `v = (a₀₀, a₁₁, a₂₂, a₀₁, a₀₂, a₁₂, β₀, β₁, β₂, c)` are linear in the data:
//! each point gives a row `d = (x₀², x₁², x₂², 2x₀x₁, 2x₀x₂, 2x₁x₂, x₀, x₁, x₂, 1)`, and the
//! algebraic least-squares fit is the unit vector minimising `‖Dv‖`, i.e. the eigenvector of
//! `DᵀD` with the smallest eigenvalue (Gander, Golub & Strebel, BIT 34 (1994) 558–578, for
//! conics). `DᵀD` (10×10) is accumulated in one pass. The points are first centred and
//! scaled to unit RMS radius so the ten columns have comparable size.
//!
//! The axis-aligned variant (`a₀₁ = a₀₂ = a₁₂ = 0`, seven coefficients) matches the `diag`
//! model and needs fewer points.
//!
//! From the quadric: centre `x₀ = −½A⁻¹β`, `ρ = x₀ᵀAx₀ − c`, and
//! `(x − x₀)ᵀ (A/ρ) (x − x₀) = 1`. It is an ellipsoid when `A/ρ` is positive definite;
//! then `b = −x₀` and `S = g·(A/ρ)^{1/2}` (the symmetric square root), so `‖S(x + b)‖ = g`
//! on the surface. Otherwise (points in a plane, on a small cap, or too noisy) there is no
//! ellipsoid and the fit returns `None`.
//!
//! The algebraic fit is biased with noise and uneven coverage; it is a start, and LM then
//! minimises the geometric cost.

use nalgebra::{DMatrix, Matrix3, SMatrix, SVector, SymmetricEigen, Vector3};
use serde::Serialize;
use ts_rs::TS;

use crate::fit::model::{ErrorModel, ModelKind};

/// Which quadric to fit.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, TS)]
#[serde(rename_all = "snake_case")]
pub enum Quadric {
    /// Ten coefficients: any orientation (for the `sym` model).
    General,
    /// Seven coefficients: axes along the sensor's (for `diag` and `seed`).
    AxisAligned,
}

/// An ellipsoid `(x − center)ᵀ shape (x − center) = 1`.
#[derive(Debug, Clone, PartialEq)]
pub struct Ellipsoid {
    /// The centre (`−b`).
    pub center: Vector3<f64>,
    /// The symmetric positive-definite shape matrix.
    pub shape: Matrix3<f64>,
}

const COEFFS: usize = 10;

/// The design row of one (normalised) point.
fn row(z: &Vector3<f64>) -> SVector<f64, COEFFS> {
    SVector::<f64, COEFFS>::from([
        z.x * z.x,
        z.y * z.y,
        z.z * z.z,
        2.0 * z.x * z.y,
        2.0 * z.x * z.z,
        2.0 * z.y * z.z,
        z.x,
        z.y,
        z.z,
        1.0,
    ])
}

/// Fits an ellipsoid to the points, or `None` when the best quadric is not an ellipsoid
/// or the points are too few (fewer than the coefficients minus one) or not finite.
pub fn fit_ellipsoid(points: &[Vector3<f64>], quadric: Quadric) -> Option<Ellipsoid> {
    let used: &[usize] = match quadric {
        Quadric::General => &[0, 1, 2, 3, 4, 5, 6, 7, 8, 9],
        Quadric::AxisAligned => &[0, 1, 2, 6, 7, 8, 9],
    };
    if points.len() + 1 < used.len() || points.iter().any(|p| !p.iter().all(|v| v.is_finite())) {
        return None;
    }
    let n = points.len() as f64;
    let mean = points.iter().fold(Vector3::zeros(), |acc, p| acc + p) / n;
    let spread = (points.iter().map(|p| (p - mean).norm_squared()).sum::<f64>() / n).sqrt();
    if spread.is_nan() || spread <= 0.0 {
        return None;
    }

    let mut dtd = SMatrix::<f64, COEFFS, COEFFS>::zeros();
    for p in points {
        let d = row(&((p - mean) / spread));
        dtd += d * d.transpose();
    }
    // Restrict to the coefficients of this quadric.
    let m = used.len();
    let mut sub = DMatrix::<f64>::zeros(m, m);
    for (i, &a) in used.iter().enumerate() {
        for (j, &b) in used.iter().enumerate() {
            sub[(i, j)] = dtd[(a, b)];
        }
    }
    let eig = SymmetricEigen::new(sub);
    let mut order: Vec<usize> = (0..m).collect();
    order.sort_by(|&i, &j| eig.eigenvalues[i].total_cmp(&eig.eigenvalues[j]));
    let (k, second, largest) = (*order.first()?, *order.get(1)?, *order.last()?);
    // A second (near-)null direction means many quadrics pass through the points (all in a
    // plane, on a circle…): no unique ellipsoid.
    let unique = eig.eigenvalues[second] > 1e-9 * eig.eigenvalues[largest];
    if !unique {
        return None;
    }
    let mut v = [0.0; COEFFS];
    for (i, &a) in used.iter().enumerate() {
        v[a] = eig.eigenvectors[(i, k)];
    }

    let a = Matrix3::new(v[0], v[3], v[4], v[3], v[1], v[5], v[4], v[5], v[2]);
    let beta = Vector3::new(v[6], v[7], v[8]);
    let center = -0.5 * a.try_inverse()? * beta;
    let rho = center.dot(&(a * center)) - v[9];
    if !(rho.is_finite() && rho != 0.0) {
        return None;
    }
    let shape_z = a / rho;
    let eig = SymmetricEigen::new(shape_z);
    let max = eig.eigenvalues.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    if !(max.is_finite() && eig.eigenvalues.iter().all(|&l| l > 1e-12 * max)) {
        return None;
    }
    // Undo the normalisation z = (x − mean) / spread.
    Some(Ellipsoid { center: mean + spread * center, shape: shape_z / (spread * spread) })
}

impl Ellipsoid {
    /// The symmetric matrix `S` with `‖S (x − center)‖ = target` on the surface.
    pub fn matrix(&self, target: f64) -> Matrix3<f64> {
        let eig = SymmetricEigen::new(self.shape);
        let root = eig.eigenvalues.map(|l| l.max(0.0).sqrt());
        target * eig.eigenvectors * Matrix3::from_diagonal(&root) * eig.eigenvectors.transpose()
    }

    /// The ellipsoid as starting parameters of `kind`: `sym` takes `S`, `diag` and `seed`
    /// take its diagonal (and zero angles), `tri` the upper-triangular `M` with
    /// `MᵀM = S²` (the transposed Cholesky factor), written as `T K`.
    pub fn model(&self, kind: ModelKind, target: f64) -> ErrorModel {
        let s = self.matrix(target);
        let b = -self.center;
        if kind == ModelKind::Tri {
            if let Some(params) = self.triangular(target).map(|m| tri_params(&m, &b)) {
                return ErrorModel::new(kind, params).unwrap_or_else(|_| ErrorModel::identity(kind));
            }
        }
        let params = match kind {
            ModelKind::Diag => vec![s[(0, 0)], s[(1, 1)], s[(2, 2)], b.x, b.y, b.z],
            ModelKind::Seed | ModelKind::Tri => {
                vec![s[(0, 0)], s[(1, 1)], s[(2, 2)], b.x, b.y, b.z, 0.0, 0.0, 0.0]
            }
            ModelKind::Sym => {
                vec![s[(0, 0)], s[(1, 1)], s[(2, 2)], s[(0, 1)], s[(0, 2)], s[(1, 2)], b.x, b.y, b.z]
            }
        };
        // The lengths match the kinds above by construction.
        ErrorModel::new(kind, params).unwrap_or_else(|_| ErrorModel::identity(kind))
    }

    /// The upper-triangular `M` with a positive diagonal and `‖M (x − center)‖ = target` on
    /// the surface: `target · Lᵀ`, `L` the Cholesky factor of the shape (`None` when the
    /// shape is not positive definite).
    fn triangular(&self, target: f64) -> Option<Matrix3<f64>> {
        Some(target * self.shape.cholesky()?.l().transpose())
    }
}

/// tri's parameters of an upper-triangular `M = T K` with a positive diagonal (the model's
/// layout: `K` is `M`'s diagonal, and `M₀₁ = −mis_yz k_y`, `M₀₂ = mis_zy k_z`,
/// `M₁₂ = −mis_zx k_z`).
fn tri_params(m: &Matrix3<f64>, b: &Vector3<f64>) -> Vec<f64> {
    let k = m.diagonal();
    vec![k.x, k.y, k.z, b.x, b.y, b.z, -m[(0, 1)] / k.y, m[(0, 2)] / k.z, -m[(1, 2)] / k.z]
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    /// Points on the surface of a known sym model, by inverting it on a spiral of directions.
    fn exact_points(s: &Matrix3<f64>, b: &Vector3<f64>, g: f64, n: usize) -> Vec<Vector3<f64>> {
        let inv = s.try_inverse().unwrap();
        (0..n)
            .map(|i| {
                // Fibonacci sphere: well spread, deterministic.
                let z = 1.0 - 2.0 * (i as f64 + 0.5) / n as f64;
                let phi = i as f64 * 2.399_963_229_728_653;
                let r = (1.0 - z * z).sqrt();
                inv * (g * Vector3::new(r * phi.cos(), r * phi.sin(), z)) - b
            })
            .collect()
    }

    #[test]
    fn recovers_an_exact_general_ellipsoid() {
        let s = Matrix3::new(1.05, 0.02, -0.03, 0.02, 0.97, 0.01, -0.03, 0.01, 1.01);
        let b = Vector3::new(0.3, -0.2, 0.5);
        let pts = exact_points(&s, &b, 9.8, 50);
        let e = fit_ellipsoid(&pts, Quadric::General).unwrap();
        assert!((e.matrix(9.8) - s).abs().max() < 1e-9, "{}", e.matrix(9.8));
        assert!((e.center + b).abs().max() < 1e-9);
        let m = e.model(ModelKind::Sym, 9.8);
        for p in &pts {
            assert!(m.residual(p, 9.8).abs() < 1e-9);
        }
    }

    #[test]
    fn a_general_ellipsoid_gives_tris_triangular_factor() {
        // T K of imu_tk's triad: any rotation R of it has the same ellipsoid, and the start
        // is the one upper-triangular factor with a positive diagonal.
        let truth =
            ErrorModel::new(ModelKind::Tri, vec![1.02, 0.97, 1.01, 0.3, -0.2, 0.5, 0.01, -0.02, 0.015])
                .unwrap();
        let rotation = nalgebra::Rotation3::from_euler_angles(0.3, -0.2, 0.7);
        let seen = rotation * truth.matrix();
        let pts = exact_points(&seen, &truth.bias(), 9.8, 50);
        let m = fit_ellipsoid(&pts, Quadric::General).unwrap().model(ModelKind::Tri, 9.8);
        for (got, want) in m.params().iter().zip(truth.params()) {
            assert!((got - want).abs() < 1e-9, "{:?}", m.params());
        }
    }

    #[test]
    fn axis_aligned_fit_matches_a_diagonal_model() {
        let s = Matrix3::from_diagonal(&Vector3::new(0.1011, 0.1018, 0.1015));
        let b = Vector3::new(0.0168, 0.2691, 0.1253);
        let pts = exact_points(&s, &b, 1.0, 12);
        let m = fit_ellipsoid(&pts, Quadric::AxisAligned).unwrap().model(ModelKind::Diag, 1.0);
        let want = [0.1011, 0.1018, 0.1015, 0.0168, 0.2691, 0.1253];
        for (got, want) in m.params().iter().zip(want) {
            assert!((got - want).abs() < 1e-9, "{:?}", m.params());
        }
    }

    #[test]
    fn planar_or_too_few_points_give_none() {
        let ring: Vec<_> =
            (0..40).map(|i| (i as f64 * 0.3).sin_cos()).map(|(s, c)| Vector3::new(c, s, 0.2)).collect();
        assert!(fit_ellipsoid(&ring, Quadric::General).is_none());
        assert!(fit_ellipsoid(&ring, Quadric::AxisAligned).is_none());
        let few = exact_points(&Matrix3::identity(), &Vector3::zeros(), 1.0, 5);
        assert!(fit_ellipsoid(&few, Quadric::AxisAligned).is_none());
        let mut bad = exact_points(&Matrix3::identity(), &Vector3::zeros(), 1.0, 20);
        bad[3].y = f64::NAN;
        assert!(fit_ellipsoid(&bad, Quadric::General).is_none());
    }
}
