//! The sensor error model `h = T K (x + b)` and the residual the fit minimises.
//!
//! A raw reading `x` (accelerometer in m/s², magnetometer in gauss or normalised) is
//! corrected by a bias `b`, a 3×3 matrix and, in the seed and tri models, a misalignment
//! `T`. Four models, chosen by name ([`ModelKind`]):
//!
//! | name | `h` | parameters (in this order) |
//! |---|---|---|
//! | `diag` | `K (x + b)`, `K = diag(kx, ky, kz)` | `kx ky kz bx by bz` (6), the course's default |
//! | `seed` | `T K (x + b)` | `kx ky kz bx by bz dphi dtheta dpsi` (9) |
//! | `sym` | `S (x + b)`, `S` symmetric | `sxx syy szz sxy sxz syz bx by bz` (9) |
//! | `tri` | `T K (x + b)`, `T` unit upper-triangular | `kx ky kz bx by bz mis_yz mis_zy mis_zx` (9) |
//!
//! with the seed's small-angle matrix
//!
//! ```text
//!     ⎡  1    Δψ  −Δθ ⎤
//! T = ⎢ −Δψ   1    Δφ ⎥  = I − [ω]×,  ω = (Δφ, Δθ, Δψ)
//!     ⎣  Δθ  −Δφ   1  ⎦
//! ```
//!
//! PX4's symmetric form for `sym` (`XSCALE, YSCALE, ZSCALE` on the diagonal,
//! `XODIAG = S₀₁`, `YODIAG = S₀₂`, `ZODIAG = S₁₂`), and for `tri` imu_tk's "body frame"
//! triad (`CalibratedTriad_` in Tedaldi, Pretto and Menegatti's imu_tk, ICRA 2014), whose
//! `x` axis defines the frame and whose `y` axis lies in its `x–y` plane:
//!
//! ```text
//!     ⎡ 1  −mis_yz   mis_zy ⎤
//! T = ⎢ 0     1     −mis_zx ⎥
//!     ⎣ 0     0        1    ⎦
//! ```
//!
//! imu_tk writes the model `T K (x − B)`: its `B` is `−b` here.
//!
//! # Residual and Jacobian
//! For a target norm `g` (9.8 m/s², or 1 for the normalised magnetometer) the residual of
//! one point is `r = ‖h‖ − g` and the cost is `Σ r²`. With `u = h / ‖h‖` and `y = x + b`:
//!
//! - bias: `∂r/∂b = Mᵀ u`, where `M = T K` (or `S`);
//! - diag scale: `∂r/∂kᵢ = uᵢ yᵢ`; seed scale: `∂r/∂kᵢ = (Tᵀu)ᵢ yᵢ`;
//! - sym: `∂r/∂sᵢᵢ = uᵢ yᵢ`, `∂r/∂sᵢⱼ = uᵢ yⱼ + uⱼ yᵢ` (the entry appears twice);
//! - seed angles, with `z = K y`: `∂r/∂Δφ = u₁z₂ − u₂z₁`, `∂r/∂Δθ = u₂z₀ − u₀z₂`,
//!   `∂r/∂Δψ = u₀z₁ − u₁z₀`;
//! - tri (scale and bias as seed's), with `z = K y`: `∂r/∂mis_yz = −u₀z₁`,
//!   `∂r/∂mis_zy = u₀z₂`, `∂r/∂mis_zx = −u₁z₂`.
//!
//! # Why the seed's angles cannot be fitted
//! To first order `T` is a rotation, and for a skew-symmetric `S`,
//! `‖(I + S)v‖² = ‖v‖² + 2vᵀSv + ‖Sv‖² = ‖v‖² + ‖Sv‖²` because `vᵀSv = 0`. A norm cost
//! therefore sees the angles only at second order: at `ω = 0` the three angle columns of
//! the Jacobian are exactly zero (`u ∥ z`), and the fit reports them as unidentifiable.
//! What a norm cost does see is the non-orthogonality of the axes, i.e. a symmetric
//! matrix: the `sym` model (see Gebre-Egziabher et al., "Calibration of strapdown
//! magnetometers in magnetic field domain", J. Aerosp. Eng. 2006).
//!
//! # Why tri's misalignments can
//! Every invertible matrix is a rotation times an upper-triangular one with a positive
//! diagonal (QR), and that factor is unique: it is the Cholesky factor of `MᵀM`, the
//! ellipsoid the norm cost sees. `T K` with `T` as above is exactly such a factor (`K`
//! positive), so `tri` drops the rotation and keeps the nine numbers the cost determines:
//! the same ellipsoid as `sym`, written as scales and non-orthogonal axes instead of a
//! symmetric matrix.

use std::fmt;
use std::str::FromStr;
use ts_rs::TS;

use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

/// The most parameters any model has; per-sample work uses arrays of this size.
pub const MAX_PARAMS: usize = 9;

/// Which error model to fit.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, TS)]
#[serde(rename_all = "lowercase")]
pub enum ModelKind {
    /// `K (x + b)`, diagonal `K`: 6 parameters.
    Diag,
    /// `T K (x + b)` with the small-angle misalignment `T`: 9 parameters, angles unidentifiable.
    Seed,
    /// `S (x + b)` with symmetric `S`: 9 parameters, the full ellipsoid.
    Sym,
    /// `T K (x + b)` with imu_tk's unit upper-triangular `T`: 9 parameters, the full
    /// ellipsoid as scales and misalignments.
    Tri,
}

impl ModelKind {
    /// Number of parameters.
    pub const fn param_count(self) -> usize {
        match self {
            ModelKind::Diag => 6,
            ModelKind::Seed | ModelKind::Sym | ModelKind::Tri => 9,
        }
    }

    /// Parameter names in order, for reports.
    pub const fn param_names(self) -> &'static [&'static str] {
        match self {
            ModelKind::Diag => &["kx", "ky", "kz", "bx", "by", "bz"],
            ModelKind::Seed => &["kx", "ky", "kz", "bx", "by", "bz", "dphi", "dtheta", "dpsi"],
            ModelKind::Sym => &["sxx", "syy", "szz", "sxy", "sxz", "syz", "bx", "by", "bz"],
            ModelKind::Tri => &["kx", "ky", "kz", "bx", "by", "bz", "mis_yz", "mis_zy", "mis_zx"],
        }
    }

    /// Index of `bx` (the biases are the three parameters from here on).
    pub const fn bias_index(self) -> usize {
        match self {
            ModelKind::Diag | ModelKind::Seed | ModelKind::Tri => 3,
            ModelKind::Sym => 6,
        }
    }

    /// Whether parameter `j` is one of the seed's misalignment angles (`dphi dtheta dpsi`),
    /// which a norm cost cannot determine.
    pub const fn is_angle(self, j: usize) -> bool {
        matches!(self, ModelKind::Seed) && j >= 6 && j < 9
    }

    /// Whether parameter `j` is a misalignment of `T` (the seed's angles or tri's
    /// `mis_yz mis_zy mis_zx`): dimensionless, about 0.
    pub const fn is_misalignment(self, j: usize) -> bool {
        matches!(self, ModelKind::Seed | ModelKind::Tri) && j >= 6 && j < 9
    }

    /// The model's name as accepted by [`FromStr`].
    pub const fn name(self) -> &'static str {
        match self {
            ModelKind::Diag => "diag",
            ModelKind::Seed => "seed",
            ModelKind::Sym => "sym",
            ModelKind::Tri => "tri",
        }
    }
}

impl fmt::Display for ModelKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for ModelKind {
    type Err = ModelError;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.trim().to_ascii_lowercase().as_str() {
            "diag" => Ok(ModelKind::Diag),
            "seed" => Ok(ModelKind::Seed),
            "sym" => Ok(ModelKind::Sym),
            "tri" => Ok(ModelKind::Tri),
            _ => Err(ModelError::UnknownModel { found: s.chars().take(32).collect() }),
        }
    }
}

crate::messages! {
    /// Why a model could not be built.
    #[derive(Debug, Clone, PartialEq)]
    pub enum ModelError about Options impl Error {
        /// The model name is not one of `diag`, `seed`, `sym`, `tri`.
        UnknownModel {
            /// The name given (at most 32 characters of it).
            found: String,
        } => "model.unknown",
            en: "unknown model \"{found}\": choose diag, seed, sym or tri",
            zh: "未知的误差模型“{found}”：请选择 diag、seed、sym 或 tri";
        /// The parameter vector has the wrong length for the model.
        WrongLength {
            /// The model.
            kind: ModelKind,
            /// Its number of parameters.
            expected: usize,
            /// The number given.
            found: usize,
        } => "model.wrong_length",
            en: "model {kind} takes {expected} parameters but {found} were given: give one value per parameter",
            zh: "模型 {kind} 需要 {expected} 个参数，但给出了 {found} 个：请为每个参数给一个值",
            params { "model" => kind.name(), "expected" => *expected, "found" => *found };
    }
}

/// One error model with its parameters (layout in the module docs).
#[derive(Debug, Clone, PartialEq, Serialize, TS)]
pub struct ErrorModel {
    kind: ModelKind,
    params: Vec<f64>,
}

impl ErrorModel {
    /// A model from its parameters; the length must match the kind.
    pub fn new(kind: ModelKind, params: Vec<f64>) -> Result<Self, ModelError> {
        if params.len() != kind.param_count() {
            return Err(ModelError::WrongLength { kind, expected: kind.param_count(), found: params.len() });
        }
        Ok(ErrorModel { kind, params })
    }

    /// The model that changes nothing: unit scale, zero bias, zero angles.
    pub fn identity(kind: ModelKind) -> Self {
        ErrorModel { kind, params: Self::identity_params(kind) }
    }

    /// The identity parameters of `kind` (the course's initial values K = I, b = 0).
    pub fn identity_params(kind: ModelKind) -> Vec<f64> {
        let mut p = vec![0.0; kind.param_count()];
        for v in p.iter_mut().take(3) {
            *v = 1.0;
        }
        p
    }

    /// The model kind.
    pub fn kind(&self) -> ModelKind {
        self.kind
    }

    /// The parameters, in the order of [`ModelKind::param_names`].
    pub fn params(&self) -> &[f64] {
        &self.params
    }

    fn p(&self, i: usize) -> f64 {
        self.params.get(i).copied().unwrap_or(0.0)
    }

    /// The course script's form of the model, `K{suffix} = diag([...]);` and
    /// `b{suffix} = [...];` (`b` a column; the course names them `Ka`, `ba` for the
    /// accelerometer and `Km`, `bm` for the magnetometer), with the full matrix instead of
    /// `diag(...)` for the models that have one. Six decimals, as the course prints them.
    pub fn matlab_text(&self, suffix: &str) -> String {
        let list = |v: &mut dyn Iterator<Item = f64>| v.map(|x| format!("{x:.6}")).collect::<Vec<_>>();
        let k = if self.kind() == ModelKind::Diag {
            format!("diag([{}])", list(&mut self.scale().iter().copied()).join(" "))
        } else {
            let m = self.matrix();
            let rows: Vec<String> = (0..3).map(|r| list(&mut m.row(r).iter().copied()).join(" ")).collect();
            format!("[{}]", rows.join("; "))
        };
        let b = list(&mut self.bias().iter().copied()).join("; ");
        format!("K{suffix} = {k};\nb{suffix} = [{b}];\n")
    }

    /// The bias `b` (added before the matrix).
    pub fn bias(&self) -> Vector3<f64> {
        let i = self.kind.bias_index();
        Vector3::new(self.p(i), self.p(i + 1), self.p(i + 2))
    }

    /// The diagonal scale: `K`'s diagonal, or `S`'s diagonal for `sym`.
    pub fn scale(&self) -> Vector3<f64> {
        Vector3::new(self.p(0), self.p(1), self.p(2))
    }

    /// The misalignments of `T`: the seed's angles `(Δφ, Δθ, Δψ)` in rad, or tri's
    /// `(mis_yz, mis_zy, mis_zx)`; `None` for the models without a `T`.
    pub fn misalignment(&self) -> Option<[f64; 3]> {
        match self.kind {
            ModelKind::Seed | ModelKind::Tri => Some([self.p(6), self.p(7), self.p(8)]),
            ModelKind::Diag | ModelKind::Sym => None,
        }
    }

    /// The misalignment matrix `T` (module docs; the identity for diag and sym).
    pub fn misalignment_matrix(&self) -> Matrix3<f64> {
        match (self.kind, self.misalignment()) {
            (ModelKind::Seed, Some([phi, theta, psi])) => {
                Matrix3::new(1.0, psi, -theta, -psi, 1.0, phi, theta, -phi, 1.0)
            }
            (ModelKind::Tri, Some([yz, zy, zx])) => Matrix3::new(1.0, -yz, zy, 0.0, 1.0, -zx, 0.0, 0.0, 1.0),
            _ => Matrix3::identity(),
        }
    }

    /// The whole matrix applied to `x + b`: `K`, `T K` or `S`.
    pub fn matrix(&self) -> Matrix3<f64> {
        match self.kind {
            ModelKind::Diag => Matrix3::from_diagonal(&self.scale()),
            ModelKind::Seed | ModelKind::Tri => {
                self.misalignment_matrix() * Matrix3::from_diagonal(&self.scale())
            }
            ModelKind::Sym => {
                let (xx, yy, zz, xy, xz, yz) =
                    (self.p(0), self.p(1), self.p(2), self.p(3), self.p(4), self.p(5));
                Matrix3::new(xx, xy, xz, xy, yy, yz, xz, yz, zz)
            }
        }
    }

    /// The corrected vector `h = T K (x + b)`.
    pub fn apply(&self, x: &Vector3<f64>) -> Vector3<f64> {
        self.matrix() * (x + self.bias())
    }

    /// The residual `‖h(x)‖ − target`.
    pub fn residual(&self, x: &Vector3<f64>, target: f64) -> f64 {
        self.apply(x).norm() - target
    }

    /// The residual and its gradient with respect to the parameters, written to the first
    /// [`ModelKind::param_count`] entries of `row` (as many as fit).
    pub fn residual_gradient(&self, x: &Vector3<f64>, target: f64, row: &mut [f64]) -> f64 {
        let mut full = [0.0; MAX_PARAMS];
        let r = Evaluator::new(self).residual_gradient(x, target, &mut full);
        for (dst, src) in row.iter_mut().zip(full.iter().take(self.kind.param_count())) {
            *dst = *src;
        }
        r
    }
}

/// The model with its matrices precomputed, for the per-sample inner loop.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Evaluator {
    kind: ModelKind,
    m: Matrix3<f64>,
    t: Matrix3<f64>,
    k: Vector3<f64>,
    b: Vector3<f64>,
}

impl Evaluator {
    pub(crate) fn new(model: &ErrorModel) -> Self {
        Evaluator {
            kind: model.kind,
            m: model.matrix(),
            t: model.misalignment_matrix(),
            k: model.scale(),
            b: model.bias(),
        }
    }

    #[inline]
    pub(crate) fn residual(&self, x: &Vector3<f64>, target: f64) -> f64 {
        (self.m * (x + self.b)).norm() - target
    }

    /// Residual and gradient (module docs); a zero `h` has no direction and gives a zero row.
    #[inline(always)]
    pub(crate) fn residual_gradient(
        &self,
        x: &Vector3<f64>,
        target: f64,
        row: &mut [f64; MAX_PARAMS],
    ) -> f64 {
        let y = x + self.b;
        let h = self.m * y;
        let n = h.norm();
        let u = if n > 0.0 { h / n } else { Vector3::zeros() };
        let gb = self.m.transpose() * u;
        match self.kind {
            ModelKind::Diag => {
                *row = [u.x * y.x, u.y * y.y, u.z * y.z, gb.x, gb.y, gb.z, 0.0, 0.0, 0.0];
            }
            ModelKind::Seed => {
                let tu = self.t.transpose() * u;
                let z = self.k.component_mul(&y);
                *row = [
                    tu.x * y.x,
                    tu.y * y.y,
                    tu.z * y.z,
                    gb.x,
                    gb.y,
                    gb.z,
                    u.y * z.z - u.z * z.y,
                    u.z * z.x - u.x * z.z,
                    u.x * z.y - u.y * z.x,
                ];
            }
            ModelKind::Tri => {
                let tu = self.t.transpose() * u;
                let z = self.k.component_mul(&y);
                *row =
                    [tu.x * y.x, tu.y * y.y, tu.z * y.z, gb.x, gb.y, gb.z, -u.x * z.y, u.x * z.z, -u.y * z.z];
            }
            ModelKind::Sym => {
                *row = [
                    u.x * y.x,
                    u.y * y.y,
                    u.z * y.z,
                    u.x * y.y + u.y * y.x,
                    u.x * y.z + u.z * y.x,
                    u.y * y.z + u.z * y.y,
                    gb.x,
                    gb.y,
                    gb.z,
                ];
            }
        }
        n - target
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;
    use crate::lang::Bilingual;

    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use crate::simulate::Rng;

    fn uniform(rng: &mut Rng, a: f64, b: f64) -> f64 {
        a + (b - a) * rng.uniform()
    }

    #[test]
    fn matlab_lines_are_the_course_scripts_diag_or_the_full_matrix_with_six_decimals() {
        let diag =
            ErrorModel::new(ModelKind::Diag, vec![0.9912, 0.9974, 0.9947, 0.0168, 0.2691, 0.1253]).unwrap();
        assert_eq!(
            diag.matlab_text("a"),
            "Ka = diag([0.991200 0.997400 0.994700]);\nba = [0.016800; 0.269100; 0.125300];\n"
        );
        let sym = ErrorModel::new(ModelKind::Sym, vec![1.0, 1.0, 1.0, 0.5, 0.0, 0.0, 0.0168, 0.2691, 0.1253])
            .unwrap();
        assert_eq!(
            sym.matlab_text("m"),
            "Km = [1.000000 0.500000 0.000000; 0.500000 1.000000 0.000000; 0.000000 0.000000 1.000000];\n\
             bm = [0.016800; 0.269100; 0.125300];\n"
        );
    }

    #[test]
    fn names_parse_and_counts_match() {
        for kind in [ModelKind::Diag, ModelKind::Seed, ModelKind::Sym, ModelKind::Tri] {
            assert_eq!(kind.name().parse::<ModelKind>(), Ok(kind));
            assert_eq!(kind.param_names().len(), kind.param_count());
            assert_eq!(ErrorModel::identity(kind).params().len(), kind.param_count());
        }
        assert_eq!(" SYM ".parse::<ModelKind>(), Ok(ModelKind::Sym));
        let err = "ellipse".parse::<ModelKind>().unwrap_err();
        assert_eq!(err.code(), "model.unknown");
        assert!(err.to_string().contains("diag, seed, sym or tri"));
        let err = ErrorModel::new(ModelKind::Diag, vec![1.0; 9]).unwrap_err();
        assert_eq!(err, ModelError::WrongLength { kind: ModelKind::Diag, expected: 6, found: 9 });
    }

    #[test]
    fn matrices_follow_the_documented_layout() {
        let seed =
            ErrorModel::new(ModelKind::Seed, vec![2.0, 3.0, 4.0, 0.1, 0.2, 0.3, 0.01, 0.02, 0.03]).unwrap();
        // Row 1 of T is (−Δψ, 1, Δφ); T K scales column j by k_j.
        let m = seed.matrix();
        assert_eq!(m[(1, 0)], -0.03 * 2.0);
        assert_eq!(m[(1, 2)], 0.01 * 4.0);
        assert_eq!(m[(0, 2)], -0.02 * 4.0);
        assert_eq!(seed.bias(), Vector3::new(0.1, 0.2, 0.3));
        let sym = ErrorModel::new(ModelKind::Sym, vec![1.0, 2.0, 3.0, 0.4, 0.5, 0.6, 7.0, 8.0, 9.0]).unwrap();
        let s = sym.matrix();
        assert_eq!(s, s.transpose());
        assert_eq!((s[(0, 1)], s[(0, 2)], s[(1, 2)]), (0.4, 0.5, 0.6));
        let x = Vector3::new(1.0, -1.0, 0.5);
        assert_eq!(sym.apply(&x), s * Vector3::new(8.0, 7.0, 9.5));
        assert_eq!(ErrorModel::identity(ModelKind::Diag).apply(&x), x);
        // imu_tk's body-frame triad: T = [1 −mis_yz mis_zy; 0 1 −mis_zx; 0 0 1], T K.
        let tri =
            ErrorModel::new(ModelKind::Tri, vec![2.0, 3.0, 4.0, 0.1, 0.2, 0.3, 0.01, 0.02, 0.03]).unwrap();
        let t = tri.misalignment_matrix();
        assert_eq!(t, Matrix3::new(1.0, -0.01, 0.02, 0.0, 1.0, -0.03, 0.0, 0.0, 1.0));
        assert_eq!(tri.matrix(), t * Matrix3::from_diagonal(&Vector3::new(2.0, 3.0, 4.0)));
        assert_eq!(tri.misalignment(), Some([0.01, 0.02, 0.03]));
        assert_eq!(tri.scale(), Vector3::new(2.0, 3.0, 4.0));
        assert_eq!(tri.bias(), Vector3::new(0.1, 0.2, 0.3));
    }

    #[test]
    fn analytic_gradient_matches_central_differences() {
        let mut rng = Rng::new(7);
        for kind in [ModelKind::Diag, ModelKind::Seed, ModelKind::Sym, ModelKind::Tri] {
            for _ in 0..50 {
                let mut p = ErrorModel::identity_params(kind);
                for (i, v) in p.iter_mut().enumerate() {
                    let bias = (kind.bias_index()..kind.bias_index() + 3).contains(&i);
                    *v += if bias { uniform(&mut rng, -2.0, 2.0) } else { uniform(&mut rng, -0.2, 0.2) };
                }
                let x = Vector3::new(
                    uniform(&mut rng, -10.0, 10.0),
                    uniform(&mut rng, -10.0, 10.0),
                    uniform(&mut rng, -10.0, 10.0),
                );
                let model = ErrorModel::new(kind, p.clone()).unwrap();
                let mut row = vec![0.0; kind.param_count()];
                let r = model.residual_gradient(&x, 9.8, &mut row);
                assert!((r - model.residual(&x, 9.8)).abs() < 1e-12);
                for j in 0..p.len() {
                    let step = 1e-6 * p[j].abs().max(1.0);
                    let mut hi = p.clone();
                    hi[j] += step;
                    let mut lo = p.clone();
                    lo[j] -= step;
                    let fd = (ErrorModel::new(kind, hi).unwrap().residual(&x, 9.8)
                        - ErrorModel::new(kind, lo).unwrap().residual(&x, 9.8))
                        / (2.0 * step);
                    // Central differences are accurate to O(step²) ≈ 1e-12 plus rounding ≈ 1e-9.
                    assert!(
                        (fd - row[j]).abs() < 1e-7 * (1.0 + row[j].abs()),
                        "{kind} {j}: {fd} vs {}",
                        row[j]
                    );
                }
            }
        }
    }

    #[test]
    fn seed_angle_columns_vanish_at_zero_angles() {
        let model =
            ErrorModel::new(ModelKind::Seed, vec![1.1, 0.9, 1.05, 0.3, -0.2, 0.1, 0.0, 0.0, 0.0]).unwrap();
        let mut row = [0.0; 9];
        model.residual_gradient(&Vector3::new(3.0, -4.0, 8.0), 9.8, &mut row);
        assert!(row[6..].iter().all(|g| g.abs() < 1e-15), "{row:?}");
        assert!(row[..6].iter().all(|g| g.abs() > 1e-3));
    }

    #[test]
    fn zero_vector_gives_a_finite_row() {
        let model = ErrorModel::new(ModelKind::Diag, vec![1.0, 1.0, 1.0, 1.0, 1.0, 1.0]).unwrap();
        let mut row = [f64::NAN; 6];
        let r = model.residual_gradient(&Vector3::new(-1.0, -1.0, -1.0), 1.0, &mut row);
        assert_eq!(r, -1.0);
        assert!(row.iter().all(|g| *g == 0.0));
    }
}
