//! The vector fit: the magnetometer against the field it should have measured.
//!
//! **Model.** A sample `m` (sensor frame), the interference `u` (current or throttle) and
//! the mounting `R` (sensor → body) give the calibrated body-frame field
//! `h = R M (m + b − c u)`, to equal the expected field `e` (the Earth's field turned into
//! the body frame by the attitude). Equivalently the sensor measures
//! `m = M⁻¹ Rᵀ e − b + c u`: `b` the offsets, `M` the soft-iron and scale matrix, `c` the
//! interference per unit of `u`. This is PX4's `Correct()` (`R S (m + p·COMP − OFF)`) and,
//! with `R` moved inside, ArduPilot's `correct_field`.
//!
//! **Stages** ([`Stage`]): the offsets alone (`M = I`), with one scale (`M = k I`: the
//! field's strength against the model's, which WMM gives to about 1 %), with a scale per
//! axis (`M` diagonal), with soft iron (`M` symmetric); each with or without `c`.
//!
//! **Cost** `Σ wₖ ‖R M (mₖ + b − c uₖ) − eₖ‖²`, three residuals a sample, the weights of
//! the attitude coverage ([`super::aligned`]). `R` is orthogonal, so the residual is taken in
//! the sensor frame, `M (m + b − c u) − Rᵀ e`. It is linear in `θ = (A, d, g) = (M, M b,
//! −M c)`: row `i` of the residual is `θᵢ · y − eᵢ` with `y = (m, 1, u)` and
//! `θᵢ = (Aᵢ₀, Aᵢ₁, Aᵢ₂, dᵢ, gᵢ)`. So every cost, gradient and `JᵀJ` needs only the
//! weighted moments `Y = Σ w y yᵀ` (5×5), `Σ w y eᵀ` (5×3) and `Σ w e eᵀ` (3×3), gathered
//! in one pass ([`Moments`]); a mounting turns them (`Σ w y eᵀ R`, `Rᵀ Σ w e eᵀ R`) without
//! another pass. LM ([`crate::fit::lm`]) runs on the physical parameters `p` (offsets,
//! scales, `c`) with the chain rule: `J = Φ G`, `G = ∂θ/∂p`, so `JᵀJ = Gᵀ (I₃ ⊗ Y) G` and
//! `Jᵀr = Gᵀ (θᵢ Y − Σ w y eᵢ)ᵢ`; σ is `(JᵀJ)⁻¹ · F/(3N − p)`.

use nalgebra::{DMatrix, DVector, Matrix3, SMatrix, SVector, Vector3};
use serde::Serialize;
use ts_rs::TS;

use crate::fit::lm::{self, LeastSquares, LmOptions, Normal, Termination};

type Vector5 = SVector<f64, 5>;
type Matrix5 = SMatrix<f64, 5, 5>;
type Matrix5x3 = SMatrix<f64, 5, 3>;

/// The weighted moments of a flight's samples ([module docs](self)), the expected field in
/// the body frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Moments {
    pub y: Matrix5,
    pub ye: Matrix5x3,
    pub ee: Matrix3<f64>,
    pub samples: usize,
}

impl Moments {
    /// One pass over the samples (`u` empty: no interference, taken as 0).
    pub fn gather(raw: &[Vector3<f64>], expected: &[Vector3<f64>], u: &[f64], weight: &[f64]) -> Moments {
        let mut m = Moments { y: Matrix5::zeros(), ye: Matrix5x3::zeros(), ee: Matrix3::zeros(), samples: 0 };
        for (k, (x, e)) in raw.iter().zip(expected).enumerate() {
            let w = weight.get(k).copied().unwrap_or(1.0);
            let y = Vector5::new(x.x, x.y, x.z, 1.0, u.get(k).copied().unwrap_or(0.0));
            m.y += w * y * y.transpose();
            m.ye += w * y * e.transpose();
            m.ee += w * e * e.transpose();
            m.samples += 1;
        }
        m
    }

    /// The moments with the expected field in the sensor frame of mounting `r` (sensor →
    /// body): `Rᵀ e`.
    pub fn in_sensor_frame(&self, r: &Matrix3<f64>) -> Moments {
        Moments { ye: self.ye * r, ee: r.transpose() * self.ee * r, ..*self }
    }
}

/// How much of `M` is fitted ([module docs](self)).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize, TS)]
#[serde(rename_all = "snake_case")]
pub enum Stage {
    Offsets,
    Scale,
    Diagonal,
    SoftIron,
}

impl Stage {
    pub const ALL: [Stage; 4] = [Stage::Offsets, Stage::Scale, Stage::Diagonal, Stage::SoftIron];

    /// The parameters of `M`'s part, named.
    fn matrix_names(self) -> &'static [&'static str] {
        match self {
            Stage::Offsets => &[],
            Stage::Scale => &["k"],
            Stage::Diagonal => &["k_x", "k_y", "k_z"],
            Stage::SoftIron => &["s_xx", "s_yy", "s_zz", "s_xy", "s_xz", "s_yz"],
        }
    }

    /// `∂M/∂kⱼ`, one matrix per parameter of `M`'s part.
    fn basis(self) -> Vec<Matrix3<f64>> {
        let unit = |i: usize, j: usize| {
            let mut e = Matrix3::zeros();
            e[(i, j)] = 1.0;
            e[(j, i)] = 1.0;
            e
        };
        match self {
            Stage::Offsets => Vec::new(),
            Stage::Scale => vec![Matrix3::identity()],
            Stage::Diagonal => vec![unit(0, 0), unit(1, 1), unit(2, 2)],
            Stage::SoftIron => vec![unit(0, 0), unit(1, 1), unit(2, 2), unit(0, 1), unit(0, 2), unit(1, 2)],
        }
    }

    /// The identity's parameters for `M`'s part.
    fn identity(self) -> Vec<f64> {
        match self {
            Stage::Offsets => vec![],
            Stage::Scale => vec![1.0],
            Stage::Diagonal => vec![1.0; 3],
            Stage::SoftIron => vec![1.0, 1.0, 1.0, 0.0, 0.0, 0.0],
        }
    }
}

/// A stage with or without the interference term: the parameter layout
/// `b_x b_y b_z, M's part, [c_x c_y c_z]`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, TS)]
pub struct Variant {
    pub stage: Stage,
    pub interference: bool,
}

impl Variant {
    pub fn params(&self) -> usize {
        3 + self.stage.matrix_names().len() + if self.interference { 3 } else { 0 }
    }

    pub fn param_names(&self) -> Vec<String> {
        let mut names: Vec<String> = ["b_x", "b_y", "b_z"].map(String::from).to_vec();
        names.extend(self.stage.matrix_names().iter().map(|n| n.to_string()));
        if self.interference {
            names.extend(["c_x", "c_y", "c_z"].map(String::from));
        }
        names
    }

    /// `(b, M, c)` of parameters `p`.
    pub fn unpack(&self, p: &[f64]) -> (Vector3<f64>, Matrix3<f64>, Vector3<f64>) {
        let b = Vector3::new(p[0], p[1], p[2]);
        let k = self.stage.matrix_names().len();
        let mut m = if self.stage == Stage::Offsets { Matrix3::identity() } else { Matrix3::zeros() };
        for (j, e) in self.stage.basis().iter().enumerate() {
            m += e * p[3 + j];
        }
        let c = if self.interference { Vector3::new(p[3 + k], p[4 + k], p[5 + k]) } else { Vector3::zeros() };
        (b, m, c)
    }
}

/// The vector fit of one variant on moments already in the sensor frame.
struct VectorProblem<'a> {
    moments: &'a Moments,
    variant: Variant,
}

impl VectorProblem<'_> {
    /// `θᵢ` of parameters `p`, row by row.
    fn theta(&self, p: &[f64]) -> [Vector5; 3] {
        let (b, m, c) = self.variant.unpack(p);
        let (d, g) = (m * b, -(m * c));
        [0, 1, 2].map(|i| Vector5::new(m[(i, 0)], m[(i, 1)], m[(i, 2)], d[i], g[i]))
    }

    /// `∂θ/∂pⱼ` for every parameter, row by row.
    fn g(&self, p: &[f64]) -> Vec<[Vector5; 3]> {
        let (b, m, c) = self.variant.unpack(p);
        let rows = |a: Matrix3<f64>, d: Vector3<f64>, g: Vector3<f64>| {
            [0, 1, 2].map(|i| Vector5::new(a[(i, 0)], a[(i, 1)], a[(i, 2)], d[i], g[i]))
        };
        let mut out = Vec::with_capacity(self.variant.params());
        for i in 0..3 {
            out.push(rows(Matrix3::zeros(), m.column(i).into(), Vector3::zeros()));
        }
        for e in self.variant.stage.basis() {
            out.push(rows(e, e * b, -(e * c)));
        }
        if self.variant.interference {
            for i in 0..3 {
                out.push(rows(Matrix3::zeros(), Vector3::zeros(), -Vector3::from(m.column(i))));
            }
        }
        out
    }
}

impl LeastSquares for VectorProblem<'_> {
    fn params(&self) -> usize {
        self.variant.params()
    }

    fn residual_count(&self) -> usize {
        3 * self.moments.samples
    }

    fn accumulate(&self, p: &[f64], want_jacobian: bool) -> Normal {
        let mo = self.moments;
        let theta = self.theta(p);
        let mut cost = mo.ee.trace();
        let mut gradient = [Vector5::zeros(); 3];
        for i in 0..3 {
            let yt = mo.y * theta[i];
            cost += theta[i].dot(&yt) - 2.0 * theta[i].dot(&mo.ye.column(i));
            gradient[i] = yt - mo.ye.column(i);
        }
        // Rounding can take a perfect fit's cost a hair below zero.
        let cost = cost.max(0.0);
        if !want_jacobian {
            return Normal::cost_only(cost);
        }
        let g = self.g(p);
        let n = g.len();
        let mut jtj = DMatrix::zeros(n, n);
        let mut jtr = DVector::zeros(n);
        for a in 0..n {
            let ya: [Vector5; 3] = [0, 1, 2].map(|i| mo.y * g[a][i]);
            jtr[a] = (0..3).map(|i| g[a][i].dot(&gradient[i])).sum();
            for b in 0..=a {
                let v: f64 = (0..3).map(|i| g[b][i].dot(&ya[i])).sum();
                jtj[(a, b)] = v;
                jtj[(b, a)] = v;
            }
        }
        Normal { cost, jtj, jtr }
    }

    fn undetermined(&self, normal: &Normal) -> bool {
        !undetermined(normal).is_empty()
    }
}

/// A null direction of the unit-diagonal `JᵀJ` below this relative eigenvalue leaves its
/// parameters undetermined (the norm fit's threshold).
const NULL_THRESHOLD: f64 = 1e-10;

/// σ beyond which a parameter counts as undetermined: a flight that shows the sensor one
/// direction gives an answer for every parameter, but one that moves by more than the
/// parameter itself. Offsets (gauss), the matrix's entries, the interference per unit.
const WEAK_SIGMA: [f64; 3] = [0.05, 0.05, 0.005];

/// The parameters loading on the null directions of the unit-diagonal `JᵀJ`.
fn undetermined(normal: &Normal) -> Vec<usize> {
    let n = normal.jtj.nrows();
    let d: Vec<f64> = (0..n).map(|j| normal.jtj[(j, j)]).collect();
    if d.iter().any(|&v| v <= 0.0 || !v.is_finite()) {
        return (0..n).filter(|&j| d[j].is_nan() || d[j] <= 0.0).collect();
    }
    let scaled = DMatrix::from_fn(n, n, |a, b| normal.jtj[(a, b)] / (d[a] * d[b]).sqrt());
    let eigen = scaled.symmetric_eigen();
    let largest = eigen.eigenvalues.max();
    let mut out = Vec::new();
    for (k, &l) in eigen.eigenvalues.iter().enumerate() {
        if l < NULL_THRESHOLD * largest {
            let v = eigen.eigenvectors.column(k);
            out.extend((0..n).filter(|&j| v[j].abs() > 0.1));
        }
    }
    out.sort_unstable();
    out.dedup();
    out
}

/// One variant fitted.
#[derive(Debug, Clone, PartialEq, Serialize, TS)]
pub struct VectorFit {
    pub variant: Variant,
    pub param_names: Vec<String>,
    pub params: Vec<f64>,
    /// 1σ of each parameter (`None`: a null direction of `JᵀJ`).
    pub sigma: Vec<Option<f64>>,
    /// Weighted RMS of `‖h − e‖` (gauss) over the samples.
    pub rms_gauss: f64,
    pub iterations: usize,
    pub termination: Termination,
    /// The parameters the data cannot determine (a null direction, or σ above the limit), by
    /// name.
    pub undetermined: Vec<String>,
    /// The offsets `b`, the matrix `M` (rows) and the interference `c`, from `params`.
    pub offsets: [f64; 3],
    pub matrix: [[f64; 3]; 3],
    pub interference: [f64; 3],
}

/// Fits `variant` on `moments` (sensor frame), LM from `start` (`None`: the identity, the
/// offsets from the means).
pub fn fit(moments: &Moments, variant: Variant, start: Option<&[f64]>) -> VectorFit {
    let problem = VectorProblem { moments, variant };
    let p0 = match start {
        Some(p) if p.len() == variant.params() => p.to_vec(),
        _ => {
            // The offsets' closed form at M = I: the weighted mean of Rᵀe − m.
            let w = moments.y[(3, 3)].max(f64::MIN_POSITIVE);
            let mut p: Vec<f64> = (0..3).map(|i| (moments.ye[(3, i)] - moments.y[(3, i)]) / w).collect();
            p.extend(variant.stage.identity());
            p.extend([0.0; 3].iter().take(if variant.interference { 3 } else { 0 }));
            p
        }
    };
    let options = LmOptions::default();
    let run = lm::minimize(&problem, &p0, None, &options);
    let (params, iterations, termination, normal) = match run {
        Ok(r) => (r.params, r.iterations, r.termination, r.normal),
        Err(_) => (p0.clone(), 0, Termination::NotFinite, problem.accumulate(&p0, true)),
    };
    let weight_sum = moments.y[(3, 3)].max(f64::MIN_POSITIVE);
    let rms_gauss = (normal.cost / weight_sum).sqrt();
    let mut lost = undetermined(&normal);
    let dof = (3 * moments.samples).saturating_sub(params.len()).max(1) as f64;
    let covariance = normal.jtj.clone().cholesky().map(|c| c.inverse() * (normal.cost / dof));
    let sigma: Vec<Option<f64>> = (0..params.len())
        .map(|j| {
            let v = covariance.as_ref()?[(j, j)];
            (!lost.contains(&j) && v >= 0.0 && v.is_finite()).then(|| v.sqrt())
        })
        .collect();
    let matrix_params = 3 + variant.stage.matrix_names().len();
    for (j, s) in sigma.iter().enumerate() {
        let limit = WEAK_SIGMA[usize::from(j >= 3) + usize::from(j >= matrix_params)];
        if s.is_some_and(|s| s > limit) && !lost.contains(&j) {
            lost.push(j);
        }
    }
    lost.sort_unstable();
    let names = variant.param_names();
    let (b, m, c) = variant.unpack(&params);
    VectorFit {
        variant,
        undetermined: lost.iter().map(|&j| names[j].clone()).collect(),
        param_names: names,
        sigma,
        rms_gauss,
        iterations,
        termination,
        offsets: b.into(),
        matrix: m.transpose().into(),
        interference: c.into(),
        params,
    }
}

/// The start of `next` from the fit of `previous` (a simpler variant): the same offsets,
/// `M` as it was, `c` as it was or zero.
pub fn start_from(previous: &VectorFit, next: Variant) -> Vec<f64> {
    let (b, m, c) = previous.variant.unpack(&previous.params);
    let mut p: Vec<f64> = b.iter().copied().collect();
    match next.stage {
        Stage::Offsets => {}
        Stage::Scale => p.push(m.trace() / 3.0),
        Stage::Diagonal => p.extend([m[(0, 0)], m[(1, 1)], m[(2, 2)]]),
        Stage::SoftIron => p.extend([m[(0, 0)], m[(1, 1)], m[(2, 2)], m[(0, 1)], m[(0, 2)], m[(1, 2)]]),
    }
    if next.interference {
        p.extend(c.iter());
    }
    p
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fit::lm::LeastSquares;
    use nalgebra::UnitQuaternion;

    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    /// Attitudes over the sphere, the field of each, and what a sensor with `b`, `M`, `c`
    /// measures (`m = M⁻¹ e − b + c u`, mounting I).
    fn flight(
        b: Vector3<f64>,
        m: Matrix3<f64>,
        c: Vector3<f64>,
    ) -> (Vec<Vector3<f64>>, Vec<Vector3<f64>>, Vec<f64>) {
        let earth = Vector3::new(0.2, 0.02, 0.45);
        let inverse = m.try_inverse().unwrap();
        let (mut raw, mut expected, mut u) = (vec![], vec![], vec![]);
        for k in 0..400 {
            let a = k as f64;
            let q =
                UnitQuaternion::from_euler_angles((a * 0.37).sin() * 1.2, (a * 0.23).cos() * 0.8, a * 0.11);
            let e = q.inverse_transform_vector(&earth);
            let current = 10.0 + 8.0 * (a * 0.05).sin();
            raw.push(inverse * e - b + c * current);
            expected.push(e);
            u.push(current);
        }
        (raw, expected, u)
    }

    #[test]
    fn the_jacobian_matches_differences_of_the_cost() {
        let (raw, expected, u) =
            flight(Vector3::new(0.1, -0.05, 0.02), Matrix3::identity(), Vector3::zeros());
        let moments = Moments::gather(&raw, &expected, &u, &[]);
        let variant = Variant { stage: Stage::SoftIron, interference: true };
        let problem = VectorProblem { moments: &moments, variant };
        let p = [0.05, -0.02, 0.01, 1.02, 0.98, 1.01, 0.01, -0.02, 0.015, 1e-3, -2e-3, 5e-4];
        let n = problem.accumulate(&p, true);
        for j in 0..p.len() {
            let h = 1e-6;
            let (mut up, mut dn) = (p, p);
            up[j] += h;
            dn[j] -= h;
            // ∂F/∂pⱼ = 2 (Jᵀr)ⱼ.
            let numeric =
                (problem.accumulate(&up, false).cost - problem.accumulate(&dn, false).cost) / (2.0 * h);
            assert!(
                (numeric - 2.0 * n.jtr[j]).abs() < 1e-6 * (1.0 + numeric.abs()),
                "{j}: {numeric} {}",
                n.jtr[j]
            );
        }
    }

    #[test]
    fn soft_iron_and_interference_are_recovered() {
        let b = Vector3::new(0.12, -0.07, 0.03);
        let m = Matrix3::new(1.05, 0.02, -0.01, 0.02, 0.97, 0.015, -0.01, 0.015, 1.01);
        let c = Vector3::new(2e-3, -1e-3, 4e-3);
        let (raw, expected, u) = flight(b, m, c);
        let moments = Moments::gather(&raw, &expected, &u, &[]);
        let f = fit(&moments, Variant { stage: Stage::SoftIron, interference: true }, None);
        assert!(f.rms_gauss < 1e-7, "{}", f.rms_gauss);
        assert!((Vector3::from(f.offsets) - b).norm() < 1e-7, "{:?}", f.offsets);
        assert!((Matrix3::from(f.matrix).transpose() - m).norm() < 1e-7);
        assert!((Vector3::from(f.interference) - c).norm() < 1e-8);
        assert!(f.undetermined.is_empty());
    }

    #[test]
    fn a_level_flight_cannot_separate_the_vertical_scale_from_its_offset() {
        // Only yaw: the body's z axis always sees the same field.
        let earth = Vector3::new(0.2, 0.0, 0.45);
        let (mut raw, mut expected) = (vec![], vec![]);
        for k in 0..200 {
            let e =
                UnitQuaternion::from_euler_angles(0.0, 0.0, k as f64 * 0.1).inverse_transform_vector(&earth);
            raw.push(e + Vector3::new(0.1, 0.0, 0.05));
            expected.push(e);
        }
        let moments = Moments::gather(&raw, &expected, &[], &[]);
        let f = fit(&moments, Variant { stage: Stage::Diagonal, interference: false }, None);
        assert_eq!(f.termination, Termination::Undetermined);
        assert_eq!(f.undetermined, ["b_z", "k_z"]);
        // The offsets alone are determined.
        let f = fit(&moments, Variant { stage: Stage::Offsets, interference: false }, None);
        assert!(f.undetermined.is_empty() && f.rms_gauss < 1e-12);
    }
}
