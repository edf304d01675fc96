//! The calibration fit: the error model ([`crate::fit::model`]) minimised by Levenberg–Marquardt
//! ([`crate::fit::lm`]), with σ, correlations, identifiability, sphere coverage and a verdict.
//!
//! Cost `F(θ) = Σₖ (‖h(θ, xₖ)‖ − g)²`, `h = T K (x + b)`; `g` is 9.8 m/s² (or any value:
//! scaling `g` by α scales the matrix by α and leaves `b` unchanged) or 1 for a normalised
//! magnetometer. One pass over the points accumulates `F`, `JᵀJ` and `Jᵀr` in fixed-size
//! matrices; the Jacobian is analytic, or forward differences with `lm.m`'s step
//! `dp·p` (`dp` where `p = 0`) on request.
//!
//! # Start and bounds
//! [`Start::Given`] starts from `init` (default the identity: `K = I`, `b = 0`, like the
//! course); [`Start::ClosedForm`] from the algebraic ellipsoid fit ([`crate::fit::ellipsoid`]),
//! falling back to `init` with a warning when the points admit no ellipsoid.
//!
//! Default bounds follow `lm.m`'s `±100·|p_init|`, except that a zero start would pin a
//! parameter at zero, so each bound is `±100·max(|p_initⱼ|, uⱼ)` with the unit `uⱼ` of the
//! parameter: `g / mean‖x‖` for matrix entries (the size of a scale that maps the data onto
//! the sphere), `mean‖x‖` for biases (the data's own scale), 1 rad for angles.
//!
//! # Uncertainty and identifiability
//! With `s² = F/(N − p)`, `σⱼ = √((JᵀJ)⁻¹ⱼⱼ s²)` and the correlation matrix comes from the
//! same inverse (a Gauss–Newton covariance, e.g. Gavin 2020 §4.1). Identifiability is
//! judged on the unit-diagonal form `C = D⁻½ JᵀJ D⁻½`, `D = diag(JᵀJ)`, which does not
//! depend on the parameters' units: an eigenvalue below `1e-10·max` is a direction the data
//! do not determine, and the parameters loading on it (squared component ≥ 0.1) are named.
//! σ and correlations are computed for the remaining parameters only. The seed model's
//! angles are always reported unidentifiable (the norm cost sees them only at second order,
//! see [`crate::fit::model`]); points in one plane or on one face leave scales and biases
//! undetermined, which the coverage of the sphere shows and the report explains, with the
//! poses to add.

use std::ops::ControlFlow;

use nalgebra::{DMatrix, SymmetricEigen, Vector3};
use serde::{Deserialize, Serialize};

pub mod ellipsoid;
pub mod lm;
pub mod model;

use crate::fit::ellipsoid::{fit_ellipsoid, Quadric};
use crate::fit::lm::{Bounds, LeastSquares, LmError, LmOptions, Normal, OptionProblem, Termination};
use crate::fit::model::{ErrorModel, Evaluator, ModelKind, MAX_PARAMS};
use crate::lang::{Bilingual, Note, Params};
use crate::params;

/// How the Jacobian is computed.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum JacobianKind {
    /// The analytic derivatives of [`crate::fit::model`] (default).
    Analytic,
    /// Forward differences with step `dp·p` (`dp` where `p = 0`), as the course's `lm.m`.
    FiniteDifference {
        /// Relative step; negative for a backward difference (`lm.m`'s default is −0.001).
        dp: f64,
    },
}

/// Where LM starts.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Start {
    /// From `init` (the identity unless given), as the course does.
    Given,
    /// From the closed-form ellipsoid fit.
    ClosedForm,
}

/// Options of [`fit`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct FitOptions {
    /// The error model.
    pub model: ModelKind,
    /// The norm the corrected vectors should have (g, or 1 for a normalised magnetometer).
    pub target: f64,
    /// Initial parameters (default: the identity).
    pub init: Option<Vec<f64>>,
    /// Lower bounds (default: see the module docs).
    pub p_min: Option<Vec<f64>>,
    /// Upper bounds (default: see the module docs).
    pub p_max: Option<Vec<f64>>,
    /// Analytic or finite-difference Jacobian.
    pub jacobian: JacobianKind,
    /// Solver options.
    pub lm: LmOptions,
    /// Starting point.
    pub start: Start,
}

impl Default for FitOptions {
    fn default() -> Self {
        FitOptions {
            model: ModelKind::Diag,
            target: 9.8,
            init: None,
            p_min: None,
            p_max: None,
            jacobian: JacobianKind::Analytic,
            lm: LmOptions::default(),
            start: Start::Given,
        }
    }
}

impl FitOptions {
    /// Default options for `model` and `target`.
    pub fn new(model: ModelKind, target: f64) -> Self {
        FitOptions { model, target, ..FitOptions::default() }
    }
}

/// Why a fit could not start. Poor geometry is not an error: it is in the report.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FitError {
    /// Fewer points than parameters.
    #[error("{points} points cannot determine {params} parameters: collect at least {params} points (6 faces, several per face, is better)")]
    TooFewPoints {
        /// Points given.
        points: usize,
        /// Parameters of the model.
        params: usize,
    },
    /// A point has a NaN or infinite coordinate.
    #[error("point {index} is not a finite number: remove it or fix the log")]
    NotFinite {
        /// Index of the first bad point.
        index: usize,
    },
    /// The target norm is not a positive finite number.
    #[error("target norm {target} is not a positive number: use g (e.g. 9.8) or 1 for normalised data")]
    BadTarget {
        /// The value given.
        target: f64,
    },
    /// An option is unusable.
    #[error("option {option} {}", problem.en())]
    BadOptions {
        /// The option's name.
        option: &'static str,
        /// What is wrong.
        problem: OptionProblem,
    },
}

impl From<LmError> for FitError {
    fn from(e: LmError) -> Self {
        match e {
            LmError::BadOption { option, problem } => FitError::BadOptions { option, problem },
        }
    }
}

impl Bilingual for FitError {
    fn zh(&self) -> String {
        match self {
            FitError::TooFewPoints { points, params } => {
                format!("{points} 个点无法确定 {params} 个参数：请至少采集 {params} 个点（最好六个面、每面多个点）")
            }
            FitError::NotFinite { index } => format!("第 {index} 个点不是有限数：请删除该点或修正日志"),
            FitError::BadTarget { target } => {
                format!("目标模长 {target} 不是正数：请使用 g（如 9.8），归一化数据用 1")
            }
            FitError::BadOptions { option, problem } => format!("选项 {option} {}", problem.zh()),
        }
    }

    fn params(&self) -> crate::lang::Params {
        match self {
            FitError::TooFewPoints { points, params } => params! {"points" => *points, "params" => *params},
            FitError::NotFinite { index } => params! {"index" => *index},
            FitError::BadTarget { target } => params! {"target" => *target},
            FitError::BadOptions { option, .. } => params! {"option" => *option},
        }
    }

    fn code(&self) -> &'static str {
        match self {
            FitError::TooFewPoints { .. } => "fit.too_few_points",
            FitError::NotFinite { .. } => "fit.not_finite",
            FitError::BadTarget { .. } => "fit.bad_target",
            FitError::BadOptions { .. } => "fit.bad_options",
        }
    }
}

/// A group of parameters the data (or the model) cannot determine.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Unidentifiable {
    /// The parameters' names ([`ModelKind::param_names`]), for display.
    pub parameters: Vec<String>,
    /// Their indices in [`FitReport::params`]: what code compares, never the names.
    pub indices: Vec<usize>,
    /// Smallest relative eigenvalue of the unit-diagonal `JᵀJ` in these directions (NaN,
    /// serialised as null, for parameters flagged by their σ instead).
    pub relative_eigenvalue: f64,
    /// Why, and what to do.
    pub reason: Note,
}

impl Unidentifiable {
    /// The group for the parameters `indices` (sorted) of `kind`.
    fn new(kind: ModelKind, mut indices: Vec<usize>, relative_eigenvalue: f64, reason: Note) -> Self {
        indices.sort_unstable();
        let names = kind.param_names();
        let parameters = indices.iter().filter_map(|&j| names.get(j)).map(|n| n.to_string()).collect();
        Unidentifiable { parameters, indices, relative_eigenvalue, reason }
    }
}

/// How the points cover the sphere of directions.
#[derive(Debug, Clone, PartialEq, Serialize)]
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

/// Overall judgement.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Level {
    /// Use the calibration.
    Pass,
    /// Usable, read the warnings.
    Warn,
    /// Do not use it; collect better data.
    Fail,
}

/// The verdict with its reason.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Verdict {
    /// Pass, warn or fail.
    pub level: Level,
    /// Why.
    pub reason: Note,
}

/// Everything a fit found.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FitReport {
    /// The model fitted.
    pub model: ModelKind,
    /// Target norm.
    pub target: f64,
    /// Fitted parameters.
    pub params: Vec<f64>,
    /// Their names.
    pub param_names: Vec<String>,
    /// Parameters before calibration (`init`, default identity): `cost_before` is there.
    pub init_params: Vec<f64>,
    /// Where LM started (`init`, or the closed-form fit).
    pub start_params: Vec<f64>,
    /// Whether the closed-form start was used.
    pub closed_form_start: bool,
    /// Diagonal scale (`K`, or `S`'s diagonal).
    pub scale: [f64; 3],
    /// Bias `b`, added before the matrix.
    pub bias: [f64; 3],
    /// The matrix applied to `x + b`, row by row.
    pub matrix: [[f64; 3]; 3],
    /// Seed angles `(Δφ, Δθ, Δψ)`, only when determined (never for a norm cost, in practice).
    pub misalignment: Option<[f64; 3]>,
    /// Standard deviation per parameter (`None` where undetermined or without degrees of freedom).
    pub sigma: Vec<Option<f64>>,
    /// σ of `scale`'s three entries (K's diagonal, or `S`'s for `sym`), from `sigma`.
    pub scale_sigma: [Option<f64>; 3],
    /// σ of `bias`'s three entries, from `sigma`.
    pub bias_sigma: [Option<f64>; 3],
    /// Correlation matrix (`None` where undetermined).
    pub correlation: Vec<Vec<Option<f64>>>,
    /// Cost at `init_params`.
    pub cost_before: f64,
    /// Cost at `start_params`.
    pub cost_start: f64,
    /// Cost at `params`.
    pub cost_after: f64,
    /// LM iterations.
    pub iterations: usize,
    /// Why LM stopped.
    pub termination: Termination,
    /// Cost and λ per iteration.
    pub history: Vec<lm::Iteration>,
    /// Number of points.
    pub points: usize,
    /// `‖h‖ − g` per point at `init_params`.
    pub residuals_before: Vec<f64>,
    /// `‖h‖ − g` per point at `params`.
    pub residuals_after: Vec<f64>,
    /// RMS of `residuals_before`, in the target's units.
    pub rms_before: f64,
    /// RMS of `residuals_after`.
    pub rms_after: f64,
    /// The bounds used.
    pub p_min: Vec<f64>,
    /// The bounds used.
    pub p_max: Vec<f64>,
    /// What could not be determined.
    pub unidentifiable: Vec<Unidentifiable>,
    /// How the points cover the sphere.
    pub coverage: Coverage,
    /// Remarks.
    pub warnings: Vec<Note>,
    /// Overall judgement.
    pub verdict: Verdict,
}

impl FitReport {
    /// The fitted model.
    pub fn error_model(&self) -> ErrorModel {
        ErrorModel::new(self.model, self.params.clone()).unwrap_or_else(|_| ErrorModel::identity(self.model))
    }
}

/// The fit as a [`LeastSquares`] problem over borrowed points.
#[derive(Debug, Clone, Copy)]
struct Problem<'a> {
    points: &'a [Vector3<f64>],
    kind: ModelKind,
    target: f64,
    jacobian: JacobianKind,
}

impl Problem<'_> {
    fn evaluator(&self, p: &[f64]) -> Evaluator {
        let model =
            ErrorModel::new(self.kind, p.to_vec()).unwrap_or_else(|_| ErrorModel::identity(self.kind));
        Evaluator::new(&model)
    }

    /// The one pass: cost, and `JᵀJ`, `Jᵀr` in fixed-size matrices (no allocation per point),
    /// summed per chunk of points (`by_chunks`).
    fn pass(&self, p: &[f64], want: bool) -> Normal {
        let ev = self.evaluator(p);
        let g = self.target;
        if !want {
            let costs =
                by_chunks(self.points, |chunk| chunk.iter().map(|x| ev.residual(x, g).powi(2)).sum::<f64>());
            return Normal::cost_only(costs.into_iter().sum());
        }
        let partial = by_chunks(self.points, |chunk| {
            let mut sums = Sums::default();
            let mut row = [0.0; MAX_PARAMS];
            for x in chunk {
                let r = ev.residual_gradient(x, g, &mut row);
                sums.add(&row, r);
            }
            sums
        });
        Sums::total(&partial).into_normal(p.len())
    }

    /// A pass with lm.m's forward differences (`p.len() + 1` residuals per point).
    fn pass_differences(&self, p: &[f64], dp: f64) -> Normal {
        let ev = self.evaluator(p);
        let g = self.target;
        let steps: Vec<f64> = p.iter().map(|&v| lm::difference_step(v, dp)).collect();
        let shifted: Vec<Evaluator> = (0..p.len())
            .map(|i| {
                let mut q = p.to_vec();
                q[i] += steps[i];
                self.evaluator(&q)
            })
            .collect();
        let partial = by_chunks(self.points, |chunk| {
            let mut sums = Sums::default();
            let mut row = [0.0; MAX_PARAMS];
            for x in chunk {
                let r = ev.residual(x, g);
                for (j, (shifted, step)) in row.iter_mut().zip(shifted.iter().zip(&steps)) {
                    *j = (shifted.residual(x, g) - r) / step;
                }
                sums.add(&row, r);
            }
            sums
        });
        Sums::total(&partial).into_normal(p.len())
    }
}

/// Points per partial sum in a pass.
const CHUNK: usize = 1 << 15;

/// `f` of every chunk of `CHUNK` points, in order. Native builds spread the chunks over the
/// cores (a 1e6-sample pass is 31 chunks); the wasm module runs them one after another. The
/// chunks and the order their sums are added in do not depend on the number of threads, so
/// the page and `calib` get the same bits.
fn by_chunks<T: Send>(points: &[Vector3<f64>], f: impl Fn(&[Vector3<f64>]) -> T + Sync) -> Vec<T> {
    #[cfg(not(target_arch = "wasm32"))]
    {
        let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
        let chunks: Vec<&[Vector3<f64>]> = points.chunks(CHUNK).collect();
        if threads > 1 && chunks.len() > 1 {
            let per_thread = chunks.len().div_ceil(threads);
            let f = &f;
            return std::thread::scope(|scope| {
                let workers: Vec<_> = chunks
                    .chunks(per_thread)
                    .map(|group| scope.spawn(move || group.iter().map(|c| f(c)).collect::<Vec<T>>()))
                    .collect();
                workers
                    .into_iter()
                    .flat_map(|w| match w.join() {
                        Ok(parts) => parts,
                        Err(panic) => std::panic::resume_unwind(panic),
                    })
                    .collect()
            });
        }
    }
    points.chunks(CHUNK).map(f).collect()
}

/// `f` of every point, in order. Native builds fill the output on every core, in one
/// contiguous run of points per thread; each value depends on its point alone, so the
/// result does not depend on the number of threads. The per-point vectors of a fit
/// (residuals, calibrated points) are most of its time after LM on a large log.
pub(crate) fn map_points<T: Clone + Default + Send>(
    points: &[Vector3<f64>],
    f: impl Fn(&Vector3<f64>) -> T + Sync,
) -> Vec<T> {
    #[cfg(not(target_arch = "wasm32"))]
    {
        let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
        if threads > 1 && points.len() > CHUNK {
            // Zero-filled numbers come from the allocator as untouched pages, so their page
            // faults happen in the threads that write them.
            let mut out = vec![T::default(); points.len()];
            let per_thread = points.len().div_ceil(threads);
            let f = &f;
            std::thread::scope(|scope| {
                for (out, points) in out.chunks_mut(per_thread).zip(points.chunks(per_thread)) {
                    scope.spawn(move || out.iter_mut().zip(points).for_each(|(o, p)| *o = f(p)));
                }
            });
            return out;
        }
    }
    points.iter().map(f).collect()
}

/// `Σ r²`, `Jᵀr` and the upper triangle of `JᵀJ` in fixed-size storage: the per-point work
/// is `P(P + 3)/2` multiply-adds for `P = MAX_PARAMS` and no allocation.
///
/// Every model is summed at that size, a smaller one (the 6 parameters of `diag`) with its
/// missing columns zero, and the normal equations are cut to its size: the same bits as
/// sums of its own size, since the real entries see the same operations in the same
/// order. One copy of the hot loop instead of one per parameter count is 1.4 KB less of
/// the wasm module gzipped; it costs a 1e6-sample `diag` fit about a fifth more time.
struct Sums {
    cost: f64,
    jtr: [f64; MAX_PARAMS],
    /// Row `a`, columns `a..` are summed; the lower triangle is mirrored once at the end.
    jtj: [[f64; MAX_PARAMS]; MAX_PARAMS],
}

impl Default for Sums {
    fn default() -> Self {
        Sums { cost: 0.0, jtr: [0.0; MAX_PARAMS], jtj: [[0.0; MAX_PARAMS]; MAX_PARAMS] }
    }
}

impl Sums {
    /// Adds one point: its Jacobian row `j` and residual `r`.
    #[inline(always)]
    fn add(&mut self, j: &[f64; MAX_PARAMS], r: f64) {
        self.cost += r * r;
        for a in 0..MAX_PARAMS {
            self.jtr[a] += j[a] * r;
            for b in a..MAX_PARAMS {
                self.jtj[a][b] += j[a] * j[b];
            }
        }
    }

    fn merge(&mut self, other: &Sums) {
        self.cost += other.cost;
        for a in 0..MAX_PARAMS {
            self.jtr[a] += other.jtr[a];
            for b in a..MAX_PARAMS {
                self.jtj[a][b] += other.jtj[a][b];
            }
        }
    }

    /// The partial sums added in order.
    fn total(partial: &[Sums]) -> Sums {
        let mut total = Sums::default();
        for part in partial {
            total.merge(part);
        }
        total
    }

    /// The normal equations of the first `n` parameters.
    fn into_normal(self, n: usize) -> Normal {
        let upper = |a: usize, b: usize| if a <= b { self.jtj[a][b] } else { self.jtj[b][a] };
        Normal {
            cost: self.cost,
            jtj: DMatrix::from_fn(n, n, upper),
            jtr: nalgebra::DVector::from_fn(n, |a, _| self.jtr[a]),
        }
    }
}

impl LeastSquares for Problem<'_> {
    fn params(&self) -> usize {
        self.kind.param_count()
    }

    fn residual_count(&self) -> usize {
        self.points.len()
    }

    fn accumulate(&self, p: &[f64], want_jacobian: bool) -> Normal {
        match self.jacobian {
            JacobianKind::FiniteDifference { dp } if want_jacobian => self.pass_differences(p, dp),
            _ => self.pass(p, want_jacobian),
        }
    }
}

/// `‖h(xₖ)‖ − target` for every point.
pub fn residuals(points: &[Vector3<f64>], model: &ErrorModel, target: f64) -> Vec<f64> {
    let ev = Evaluator::new(model);
    map_points(points, |x| ev.residual(x, target))
}

fn rms(r: &[f64]) -> f64 {
    if r.is_empty() {
        return 0.0;
    }
    (r.iter().map(|v| v * v).sum::<f64>() / r.len() as f64).sqrt()
}

/// The unit of each parameter, for the default bounds (module docs).
fn units(kind: ModelKind, target: f64, data_scale: f64) -> Vec<f64> {
    let matrix_unit = if data_scale > 0.0 { target / data_scale } else { 1.0 };
    let bias_unit = if data_scale > 0.0 { data_scale } else { 1.0 };
    let b = kind.bias_index();
    (0..kind.param_count())
        .map(|j| {
            if (b..b + 3).contains(&j) {
                bias_unit
            } else if kind == ModelKind::Seed && j >= 6 {
                1.0
            } else {
                matrix_unit
            }
        })
        .collect()
}

fn check_vector(
    option: &'static str,
    v: &Option<Vec<f64>>,
    n: usize,
    allow_inf: bool,
) -> Result<(), FitError> {
    if let Some(v) = v {
        if v.len() != n {
            return Err(FitError::BadOptions {
                option,
                problem: OptionProblem::WrongLength { expected: n, found: v.len() },
            });
        }
        if v.iter().any(|x| x.is_nan() || (!allow_inf && x.is_infinite())) {
            return Err(FitError::BadOptions { option, problem: OptionProblem::NotFinite });
        }
    }
    Ok(())
}

/// Fits the error model to the points.
pub fn fit(points: &[Vector3<f64>], options: &FitOptions) -> Result<FitReport, FitError> {
    fit_observed(points, options, &mut |_| ControlFlow::Continue(()))
}

/// [`fit`], showing each LM iteration to `observer` (progress; `Break` cancels, and the
/// report's termination says so).
pub fn fit_observed(
    points: &[Vector3<f64>],
    options: &FitOptions,
    observer: &mut dyn FnMut(&lm::Iteration) -> ControlFlow<()>,
) -> Result<FitReport, FitError> {
    let kind = options.model;
    let np = kind.param_count();
    let target = options.target;
    if !(target.is_finite() && target > 0.0) {
        return Err(FitError::BadTarget { target });
    }
    if let Some(index) = points.iter().position(|p| !p.iter().all(|v| v.is_finite())) {
        return Err(FitError::NotFinite { index });
    }
    if points.len() < np {
        return Err(FitError::TooFewPoints { points: points.len(), params: np });
    }
    check_vector("init", &options.init, np, false)?;
    check_vector("p_min", &options.p_min, np, true)?;
    check_vector("p_max", &options.p_max, np, true)?;
    if let JacobianKind::FiniteDifference { dp } = options.jacobian {
        if !dp.is_finite() {
            return Err(FitError::BadOptions { option: "dp", problem: OptionProblem::NotFinite });
        }
        if dp == 0.0 {
            return Err(FitError::BadOptions { option: "dp", problem: OptionProblem::Zero });
        }
    }

    let mut warnings = Vec::new();
    let init = options.init.clone().unwrap_or_else(|| ErrorModel::identity_params(kind));
    let data_scale = points.iter().map(|p| p.norm()).sum::<f64>() / points.len() as f64;
    let unit = units(kind, target, data_scale);
    let half: Vec<f64> = init.iter().zip(&unit).map(|(p, u)| 100.0 * p.abs().max(*u)).collect();
    let bounds = Bounds {
        min: options.p_min.clone().unwrap_or_else(|| half.iter().map(|h| -h).collect()),
        max: options.p_max.clone().unwrap_or_else(|| half.clone()),
    };

    let mut start = init.clone();
    let mut closed_form_start = false;
    if options.start == Start::ClosedForm {
        let quadric = if kind == ModelKind::Sym { Quadric::General } else { Quadric::AxisAligned };
        match fit_ellipsoid(points, quadric) {
            Some(e) => {
                start = e.model(kind, target).params().to_vec();
                closed_form_start = true;
            }
            None => warnings.push(Note::new(
                "fit.no_closed_form",
                "the points admit no ellipsoid (too flat, too few or too noisy): LM started from the initial parameters instead",
                "这些点拟合不出椭球（太扁、太少或噪声太大）：LM 改为从初始参数开始",
            )),
        }
    }

    let problem = Problem { points, kind, target, jacobian: options.jacobian };
    let run = lm::minimize_observed(&problem, &start, Some(&bounds), &options.lm, observer)?;
    let model = ErrorModel::new(kind, run.params.clone()).unwrap_or_else(|_| ErrorModel::identity(kind));
    let init_model = ErrorModel::new(kind, init.clone()).unwrap_or_else(|_| ErrorModel::identity(kind));
    let residuals_before = residuals(points, &init_model, target);
    let residuals_after = residuals(points, &model, target);
    let cost_before = residuals_before.iter().map(|r| r * r).sum();
    let cost_after = run.cost;

    // σ and identifiability from the exact Jacobian, whatever LM used (LM's own normal
    // equations are at `run.params` already when it used the exact one).
    let normal = match options.jacobian {
        JacobianKind::Analytic => run.normal.clone(),
        JacobianKind::FiniteDifference { .. } => {
            Problem { jacobian: JacobianKind::Analytic, ..problem }.accumulate(&run.params, true)
        }
    };
    let names: Vec<String> = kind.param_names().iter().map(|s| s.to_string()).collect();
    let coverage = coverage(points, &model.bias());
    let mut unidentifiable = null_directions(kind, &normal.jtj, &unit, &coverage);
    if kind == ModelKind::Seed {
        unidentifiable.retain(|u| !u.indices.iter().all(|&j| kind.is_angle(j)));
        unidentifiable.push(seed_angles(&normal.jtj, &unit));
    }
    let undetermined: Vec<bool> =
        (0..np).map(|j| unidentifiable.iter().any(|u| u.indices.contains(&j))).collect();
    let dof = points.len() - np;
    let (sigma, correlation) = uncertainty(&normal.jtj, &undetermined, cost_after, dof);
    if let Some(weak) = weakly_determined(kind, &sigma, &unit, &coverage) {
        unidentifiable.push(weak);
    }
    if let Some(face) = one_face(kind, &coverage, &unidentifiable) {
        unidentifiable.push(face);
    }
    if dof == 0 {
        let n = points.len();
        warnings.push(Note::new(
            "fit.no_dof",
            format!("{n} points for {np} parameters: the fit passes through every point and σ is unknown; collect more points"),
            format!("{n} 个点对应 {np} 个参数：拟合穿过每个点，无法估计 σ；请采集更多点"),
        ).with(params! {"points" => n, "params" => np}));
    }
    coverage_warnings(&coverage, &mut warnings);
    if run.termination == Termination::MaxIterations {
        let n = run.iterations;
        warnings.push(Note::new(
            "fit.max_iterations",
            format!("LM stopped after {n} iterations without converging: raise max_iterations or use the closed-form start"),
            format!("LM 迭代 {n} 次后仍未收敛：请增大 max_iterations 或使用闭式初值"),
        ).with(params! {"iterations" => n}));
    }
    let misalignment = if unidentifiable.iter().any(|u| u.indices.iter().any(|&j| kind.is_angle(j))) {
        None
    } else {
        model.misalignment()
    };
    let b0 = kind.bias_index();
    let sigma_at = |j: usize| sigma.get(j).copied().flatten();
    let scale_sigma = [0, 1, 2].map(sigma_at);
    let bias_sigma = [b0, b0 + 1, b0 + 2].map(sigma_at);
    let verdict =
        verdict(&run, &unidentifiable, &coverage, rms(&residuals_after), target, kind, &start, &run.params);
    let m = model.matrix();
    Ok(FitReport {
        model: kind,
        target,
        params: run.params.clone(),
        param_names: names,
        init_params: init,
        start_params: start,
        closed_form_start,
        scale: model.scale().into(),
        bias: model.bias().into(),
        matrix: [
            [m[(0, 0)], m[(0, 1)], m[(0, 2)]],
            [m[(1, 0)], m[(1, 1)], m[(1, 2)]],
            [m[(2, 0)], m[(2, 1)], m[(2, 2)]],
        ],
        misalignment,
        sigma,
        scale_sigma,
        bias_sigma,
        correlation,
        cost_before,
        cost_start: run.initial_cost,
        cost_after,
        iterations: run.iterations,
        termination: run.termination,
        history: run.history,
        points: points.len(),
        rms_before: rms(&residuals_before),
        rms_after: rms(&residuals_after),
        residuals_before,
        residuals_after,
        p_min: bounds.min,
        p_max: bounds.max,
        unidentifiable,
        coverage,
        warnings,
        verdict,
    })
}

/// Relative eigenvalue below which a direction counts as undetermined.
const NULL_THRESHOLD: f64 = 1e-10;
/// Squared eigenvector component from which a parameter is named as loading on it.
const LOADING: f64 = 0.1;

/// Unit-diagonal form of `JᵀJ` and its eigen-decomposition. A column that is zero up to
/// rounding (the seed's angle columns at zero angles) stays exactly zero: scaling it to
/// unit length would turn rounding noise into a spurious direction. "Zero" is judged in
/// the parameters' units: `Aⱼⱼ uⱼ² < 1e-20 · maxᵢ Aᵢᵢ uᵢ²`.
fn normalised_eigen(jtj: &DMatrix<f64>, unit: &[f64]) -> SymmetricEigen<f64, nalgebra::Dyn> {
    let n = jtj.nrows();
    let natural = |j: usize| jtj[(j, j)] * unit.get(j).map_or(1.0, |u| u * u);
    let max = (0..n).map(natural).fold(0.0, f64::max);
    let d: Vec<f64> = (0..n)
        .map(|j| if jtj[(j, j)] > 0.0 && natural(j) >= 1e-20 * max { 1.0 / jtj[(j, j)].sqrt() } else { 0.0 })
        .collect();
    SymmetricEigen::new(DMatrix::from_fn(n, n, |a, b| jtj[(a, b)] * d[a] * d[b]))
}

fn null_directions(
    kind: ModelKind,
    jtj: &DMatrix<f64>,
    unit: &[f64],
    coverage: &Coverage,
) -> Vec<Unidentifiable> {
    let eig = normalised_eigen(jtj, unit);
    let max = eig.eigenvalues.iter().fold(0.0f64, |m, v| m.max(*v));
    // Groups of parameter indices with their smallest relative eigenvalue.
    let mut groups: Vec<(Vec<usize>, f64)> = Vec::new();
    for (k, &l) in eig.eigenvalues.iter().enumerate() {
        let rel = if max > 0.0 { l / max } else { 0.0 };
        if rel >= NULL_THRESHOLD {
            continue;
        }
        let v = eig.eigenvectors.column(k);
        let loading: Vec<usize> = (0..jtj.nrows()).filter(|&j| v[j] * v[j] >= LOADING).collect();
        // A zero column gives an exact unit eigenvector; keep one entry per parameter set,
        // and join sets that share a parameter.
        let joins = |g: &Vec<usize>| loading.iter().any(|j| g.contains(j)) || loading.is_empty();
        if let Some((group, r)) = groups.iter_mut().find(|(g, _)| joins(g)) {
            for j in loading {
                if !group.contains(&j) {
                    group.push(j);
                }
            }
            *r = r.min(rel);
            continue;
        }
        groups.push((loading, rel));
    }
    let hint = pose_hint(coverage);
    groups
        .into_iter()
        .map(|(indices, rel)| {
            let u = Unidentifiable::new(kind, indices, rel, hint.clone());
            let list = u.parameters.join(", ");
            let reason = Note::new(
                "fit.undetermined",
                format!(
                    "the points do not determine {list} (relative eigenvalue of JᵀJ {rel:.1e}): {}",
                    hint.en
                ),
                format!("这些点无法确定 {list}（JᵀJ 的相对特征值 {rel:.1e}）：{}", hint.zh),
            )
            .with(hint_params(&hint, params! {"parameters" => list.clone(), "relative_eigenvalue" => rel}));
            Unidentifiable { reason, ..u }
        })
        .collect()
}

/// `extra` with the pose hint's own values.
fn hint_params(hint: &Note, mut extra: Params) -> Params {
    extra.extend(hint.params.iter().map(|(k, v)| (*k, v.clone())));
    extra.insert("hint", hint.code.into());
    extra
}

/// σ above this fraction of a parameter's unit (module docs) counts as undetermined.
const WEAK: f64 = 0.01;

fn weakly_determined(
    kind: ModelKind,
    sigma: &[Option<f64>],
    unit: &[f64],
    coverage: &Coverage,
) -> Option<Unidentifiable> {
    let weak: Vec<usize> = (0..kind.param_count())
        .filter(|&j| matches!((sigma.get(j), unit.get(j)), (Some(Some(s)), Some(u)) if *s > WEAK * u))
        .collect();
    if weak.is_empty() {
        return None;
    }
    let worst = 100.0 * weak.iter().filter_map(|&j| Some(sigma[j]? / unit[j])).fold(0.0, f64::max);
    let hint = pose_hint(coverage);
    let u = Unidentifiable::new(kind, weak, f64::NAN, hint.clone());
    let joined = u.parameters.join(", ");
    let limit = 100.0 * WEAK;
    let reason = Note::new(
        "fit.weakly_determined",
        format!(
            "the points determine {joined} only poorly (σ up to {worst:.1}% of the parameter's scale, more than {limit:.0}%): {}",
            hint.en
        ),
        format!("这些点对 {joined} 的约束很弱（σ 最大为参数量级的 {worst:.1}%，超过 {limit:.0}%）：{}", hint.zh),
    )
    .with(hint_params(&hint, params! {"parameters" => joined.clone(), "sigma_percent" => worst, "limit_percent" => limit}));
    Some(Unidentifiable { reason, ..u })
}

/// All directions on one face: along that axis a longer scale and a shorter bias give the
/// same norms to first order, so the two cannot be separated. With exact data σ is ~0 and
/// `JᵀJ` is merely ill-conditioned, so neither test above sees it; the geometry does.
fn one_face(kind: ModelKind, coverage: &Coverage, found: &[Unidentifiable]) -> Option<Unidentifiable> {
    let occupied: Vec<usize> = (0..6).filter(|&f| coverage.faces[f] > 0).collect();
    let [face] = occupied.as_slice() else { return None };
    let axis = face / 2;
    let pair = vec![axis, kind.bias_index() + axis];
    if found.iter().any(|u| pair.iter().all(|j| u.indices.contains(j))) {
        return None;
    }
    let names = kind.param_names();
    let (k, b) = (*names.get(axis)?, *names.get(kind.bias_index() + axis)?);
    let hint = pose_hint(coverage);
    let f = FACE_NAMES[*face];
    let reason = Note::new(
        "fit.one_face",
        format!("all points are on the {f} face: along that axis a larger {k} with a smaller {b} fits them equally well, so {k} and {b} cannot be separated: {}", hint.en),
        format!("所有点都在 {f} 面上：沿该轴增大 {k} 并减小 {b} 拟合得同样好，因此无法区分 {k} 和 {b}：{}", hint.zh),
    )
    .with(hint_params(&hint, params! {"face" => f, "scale" => k, "bias" => b}));
    Some(Unidentifiable::new(kind, pair, f64::NAN, reason))
}

fn seed_angles(jtj: &DMatrix<f64>, unit: &[f64]) -> Unidentifiable {
    // Evidence: the smallest relative eigenvalue among directions loading on the angles.
    let kind = ModelKind::Seed;
    let angles: Vec<usize> = (0..kind.param_count()).filter(|&j| kind.is_angle(j)).collect();
    let eig = normalised_eigen(jtj, unit);
    let max = eig.eigenvalues.iter().fold(0.0f64, |m, v| m.max(*v));
    let mut rel = f64::INFINITY;
    for (k, &l) in eig.eigenvalues.iter().enumerate() {
        let v = eig.eigenvectors.column(k);
        if angles.iter().map(|&j| v[j] * v[j]).sum::<f64>() >= LOADING {
            rel = rel.min(if max > 0.0 { l / max } else { 0.0 });
        }
    }
    let rel = if rel.is_finite() { rel } else { 0.0 };
    let reason = Note::new(
        "fit.seed_angles",
        format!(
            "misalignment Δφ/Δθ/Δψ: to first order T is a rotation, and a rotation does not change the norm ‖h‖ that the cost compares with g, so the angles enter the cost only at second order (relative eigenvalue of JᵀJ {rel:.1e}); their values mean nothing. Use the sym model to see non-orthogonal axes, or a reference attitude to find the rotation"
        ),
        format!(
            "安装误差角 Δφ/Δθ/Δψ：一阶近似下 T 是旋转，旋转不改变与 g 比较的模长 ‖h‖，所以这些角只以二阶量进入代价函数（JᵀJ 的相对特征值 {rel:.1e}），其数值没有意义。要看轴的非正交性请用 sym 模型，要求旋转需参考姿态"
        ),
    )
    .with(params! {"relative_eigenvalue" => rel});
    Unidentifiable::new(kind, angles, rel, reason)
}

fn uncertainty(
    jtj: &DMatrix<f64>,
    undetermined: &[bool],
    cost: f64,
    dof: usize,
) -> (Vec<Option<f64>>, Vec<Vec<Option<f64>>>) {
    let n = jtj.nrows();
    let keep: Vec<usize> = (0..n).filter(|&j| !undetermined.get(j).copied().unwrap_or(true)).collect();
    let sub = DMatrix::from_fn(keep.len(), keep.len(), |a, b| jtj[(keep[a], keep[b])]);
    let inv = sub.cholesky().map(|c| c.inverse());
    let mut sigma = vec![None; n];
    let mut corr = vec![vec![None; n]; n];
    let Some(inv) = inv else {
        return (sigma, corr);
    };
    let s2 = if dof > 0 { Some(cost / dof as f64) } else { None };
    for (a, &ja) in keep.iter().enumerate() {
        if let Some(s2) = s2 {
            sigma[ja] = Some((inv[(a, a)] * s2).sqrt());
        }
        for (b, &jb) in keep.iter().enumerate() {
            corr[ja][jb] = Some(inv[(a, b)] / (inv[(a, a)] * inv[(b, b)]).sqrt());
        }
    }
    (sigma, corr)
}

const FACE_NAMES: [&str; 6] = ["+x", "-x", "+y", "-y", "+z", "-z"];

/// Coverage of the sphere by the directions of `x + b`.
pub fn coverage(points: &[Vector3<f64>], bias: &Vector3<f64>) -> Coverage {
    let n = points.len().max(1) as f64;
    let mut scatter = nalgebra::Matrix3::<f64>::zeros();
    let mut mean_dir = Vector3::zeros();
    let mut faces = [0usize; 6];
    let mut sum = Vector3::zeros();
    for p in points {
        sum += p;
        let y = p + bias;
        let norm = y.norm();
        if norm == 0.0 {
            continue;
        }
        let d = y / norm;
        scatter += d * d.transpose();
        mean_dir += d;
        let axis = d.iamax();
        let face = 2 * axis + usize::from(d[axis] < 0.0);
        if let Some(c) = faces.get_mut(face) {
            *c += 1;
        }
    }
    let mut ev: Vec<f64> = SymmetricEigen::new(scatter / n).eigenvalues.iter().copied().collect();
    ev.sort_by(f64::total_cmp);
    let mean = sum / n;
    let cov =
        points.iter().fold(nalgebra::Matrix3::zeros(), |a, p| a + (p - mean) * (p - mean).transpose()) / n;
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
const FLAT: f64 = 1e-3;

/// What poses to add, as a note (`fit.planar`, `fit.missing_faces`, `fit.spread_poses`).
fn pose_hint(c: &Coverage) -> Note {
    if c.flatness < FLAT {
        return Note::new(
            "fit.planar",
            "the points lie in one plane; add poses that tilt the board out of that plane (every axis pointing up and down)",
            "这些点位于同一平面内；请增加让板子离开该平面的姿态（各轴分别朝上、朝下）",
        )
        .with(params! {"flatness" => c.flatness});
    }
    if !c.missing_faces.is_empty() {
        let f = c.missing_faces.join(", ");
        return Note::new(
            "fit.missing_faces",
            format!("no points on the faces {f}; add poses with the measured vector along {f} (for the accelerometer: each of these axes pointing up and down)"),
            format!("{f} 这些面上没有点；请增加测量向量沿 {f} 的姿态（加速度计：让这些轴分别朝上、朝下）"),
        )
        .with(params! {"faces" => f.clone()});
    }
    Note::new(
        "fit.spread_poses",
        "spread the poses over all six faces and the directions in between",
        "请让姿态覆盖全部六个面以及面与面之间的方向",
    )
}

fn coverage_warnings(c: &Coverage, warnings: &mut Vec<Note>) {
    if c.flatness < FLAT || !c.missing_faces.is_empty() {
        warnings.push(pose_hint(c));
    }
    if c.mean_direction > 0.8 {
        let d = c.mean_direction;
        warnings.push(
            Note::new(
                "fit.one_sided",
                format!("the directions all point one way (mean direction length {d:.2}); scale and bias are then confounded: add the opposite poses"),
                format!("方向几乎都朝同一侧（平均方向长度 {d:.2}）；此时比例因子与零偏相互混淆：请增加相反的姿态"),
            )
            .with(params! {"mean_direction" => d}),
        );
    }
}

#[allow(clippy::too_many_arguments)]
fn verdict(
    run: &lm::LmReport,
    unidentifiable: &[Unidentifiable],
    coverage: &Coverage,
    rms_after: f64,
    target: f64,
    kind: ModelKind,
    start: &[f64],
    params: &[f64],
) -> Verdict {
    let fail = |reason: Note| Verdict { level: Level::Fail, reason };
    let warn = |reason: Note| Verdict { level: Level::Warn, reason };
    let rel = rms_after / target;
    let percent = params! {"rms_percent" => 100.0 * rel};
    if run.termination == Termination::NotFinite {
        return fail(Note::new(
            "verdict.not_finite",
            "the cost is not finite at the start: check the data's units and the initial parameters",
            "初始代价不是有限数：请检查数据单位和初始参数",
        ));
    }
    // The seed's angles are never determined; any other group makes the fit fail.
    let geometric = unidentifiable.iter().find(|u| !u.indices.iter().all(|&j| kind.is_angle(j)));
    if let Some(u) = geometric {
        return fail(u.reason.clone());
    }
    if coverage.flatness < FLAT {
        return fail(pose_hint(coverage));
    }
    // Unchanged parameters are right for data that already fit; otherwise the solver stalled.
    let moved = start.iter().zip(params).any(|(a, b)| a != b);
    if !moved && rel > 0.02 {
        return fail(Note::new(
            "verdict.no_progress",
            "the parameters did not move from their initial values: the solver made no progress; check the data and options",
            "参数没有离开初始值：求解器没有进展；请检查数据和选项",
        ).with(percent));
    }
    if rel > 0.1 {
        let p = 100.0 * rel;
        return fail(Note::new(
            "verdict.poor_fit",
            format!("residual RMS is {p:.1}% of the target: the data do not fit the model (wrong units, moving board, or magnetic disturbance)"),
            format!("残差均方根为目标值的 {p:.1}%：数据与模型不符（单位错误、板子在动或磁干扰）"),
        ).with(percent));
    }
    if run.termination == Termination::MaxIterations {
        return warn(Note::new(
            "verdict.max_iterations",
            "LM did not converge within the iteration limit",
            "LM 在迭代次数上限内没有收敛",
        ));
    }
    if kind == ModelKind::Seed {
        return warn(Note::new(
            "verdict.seed_angles",
            "scale and bias are determined, the misalignment angles are not (see unidentifiable)",
            "比例因子和零偏已确定，安装误差角无法确定（见不可辨识项）",
        ));
    }
    if !coverage.missing_faces.is_empty() {
        return warn(pose_hint(coverage));
    }
    if rel > 0.02 {
        let p = 100.0 * rel;
        return warn(Note::new(
            "verdict.rms_high",
            format!("residual RMS is {p:.1}% of the target: usable, but check for disturbances or try the sym model"),
            format!("残差均方根为目标值的 {p:.1}%：可用，但请检查干扰或尝试 sym 模型"),
        ).with(percent));
    }
    let p = 100.0 * rel;
    Verdict {
        level: Level::Pass,
        reason: Note::new(
            "verdict.pass",
            format!("all parameters determined; residual RMS {p:.3}% of the target"),
            format!("所有参数均已确定；残差均方根为目标值的 {p:.3}%"),
        )
        .with(percent),
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    #[test]
    fn chunks_come_back_in_order_whatever_the_threads() {
        let points: Vec<Vector3<f64>> =
            (0..3 * CHUNK + 5).map(|k| Vector3::new(k as f64, 0.0, 0.0)).collect();
        let firsts = by_chunks(&points, |chunk| (chunk[0].x, chunk.len()));
        let want: Vec<(f64, usize)> = points.chunks(CHUNK).map(|c| (c[0].x, c.len())).collect();
        assert_eq!(firsts, want);
        // A pass over them is the ordered sum of the chunks' sums, bit for bit.
        let problem =
            Problem { points: &points, kind: ModelKind::Diag, target: 1.0, jacobian: JacobianKind::Analytic };
        let p = [1e-3, 1e-3, 1e-3, 0.0, 0.0, 0.0];
        let whole = problem.accumulate(&p, true);
        let mut cost = 0.0;
        for chunk in points.chunks(CHUNK) {
            cost += Problem { points: chunk, ..problem }.accumulate(&p, true).cost;
        }
        assert_eq!(whole.cost.to_bits(), cost.to_bits());
    }

    #[test]
    fn map_points_is_the_sequential_map_whatever_the_threads() {
        let points: Vec<Vector3<f64>> =
            (0..3 * CHUNK + 5).map(|k| Vector3::new(k as f64, 0.5, -(k as f64).sqrt())).collect();
        let f = |x: &Vector3<f64>| x.norm() - 1.0;
        let want: Vec<f64> = points.iter().map(f).collect();
        let got = map_points(&points, f);
        assert_eq!(got.len(), want.len());
        assert!(got.iter().zip(&want).all(|(a, b)| a.to_bits() == b.to_bits()));
        assert!(map_points(&points[..0], f).is_empty());
    }

    fn sphere(n: usize, g: f64) -> Vec<Vector3<f64>> {
        (0..n)
            .map(|i| {
                let z = 1.0 - 2.0 * (i as f64 + 0.5) / n as f64;
                let phi = i as f64 * 2.399_963_229_728_653;
                let r = (1.0 - z * z).sqrt();
                g * Vector3::new(r * phi.cos(), r * phi.sin(), z)
            })
            .collect()
    }

    #[test]
    fn one_pass_sums_match_row_by_row_normal_equations() {
        // Reference: the full outer product of every row, summed by Normal::add_row.
        let pts: Vec<Vector3<f64>> = sphere(40, 9.8)
            .iter()
            .enumerate()
            .map(|(i, p)| p.component_mul(&Vector3::new(1.02, 0.97, 1.01)) + Vector3::repeat(0.01 * i as f64))
            .collect();
        for kind in [ModelKind::Diag, ModelKind::Seed, ModelKind::Sym] {
            let mut p = ErrorModel::identity_params(kind);
            for (i, v) in p.iter_mut().enumerate() {
                *v += 0.01 * (i as f64 + 1.0);
            }
            let model = ErrorModel::new(kind, p.clone()).unwrap();
            let np = kind.param_count();
            let mut want = Normal::zeros(np);
            let mut row = vec![0.0; np];
            for x in &pts {
                let r = model.residual_gradient(x, 9.8, &mut row);
                want.cost += r * r;
                want.add_row(&row, r);
            }
            for jacobian in [JacobianKind::Analytic, JacobianKind::FiniteDifference { dp: 1e-7 }] {
                let got = Problem { points: &pts, kind, target: 9.8, jacobian }.accumulate(&p, true);
                // Exact up to summation order for the analytic rows; O(dp) for differences.
                let tol = if jacobian == JacobianKind::Analytic { 1e-12 } else { 1e-4 };
                let scale = want.jtj.abs().max();
                assert!((got.jtj.clone() - got.jtj.transpose()).abs().max() == 0.0, "{kind}");
                assert!((got.jtj - &want.jtj).abs().max() <= tol * scale, "{kind} {jacobian:?}");
                assert!((got.jtr - &want.jtr).abs().max() <= tol * scale.sqrt() * want.cost.sqrt());
                assert!((got.cost - want.cost).abs() <= 1e-12 * want.cost);
            }
        }
    }

    #[test]
    fn default_bounds_follow_the_documented_rule() {
        let pts = sphere(30, 9.8);
        let r = fit(&pts, &FitOptions::new(ModelKind::Diag, 9.8)).unwrap();
        // Matrix unit g/mean‖x‖ = 1, bias unit mean‖x‖ = 9.8.
        assert!((r.p_max[0] - 100.0).abs() < 1e-9 && (r.p_max[3] - 980.0).abs() < 1e-9, "{:?}", r.p_max);
        assert_eq!(r.p_min[3], -r.p_max[3]);
    }

    #[test]
    fn exact_points_on_one_face_fail_with_the_axis_named() {
        // Noise-free: σ is ~0, so only the geometry can tell.
        let truth = ErrorModel::new(ModelKind::Diag, vec![1.01, 0.99, 1.02, 0.1, -0.2, 0.3]).unwrap();
        let m = truth.matrix().try_inverse().unwrap();
        let pts: Vec<Vector3<f64>> =
            sphere(200, 9.8).into_iter().filter(|d| d.z > 0.8 * 9.8).map(|h| m * h - truth.bias()).collect();
        assert!(pts.len() >= 10);
        let r = fit(&pts, &FitOptions::new(ModelKind::Diag, 9.8)).unwrap();
        assert_eq!(r.verdict.level, Level::Fail, "{:?}", r.verdict);
        assert!(
            r.unidentifiable.iter().any(|u| u.indices == [2, 5] && u.parameters == ["kz", "bz"]),
            "{:?}",
            r.unidentifiable
        );
        assert!(
            r.verdict.reason.en.contains("+z face") || r.verdict.reason.en.contains("kz"),
            "{}",
            r.verdict.reason.en
        );
    }

    #[test]
    fn already_calibrated_data_passes_at_once() {
        let pts = sphere(30, 9.8);
        let r = fit(&pts, &FitOptions::new(ModelKind::Diag, 9.8)).unwrap();
        // Residuals are at rounding level, so the parameters must stay the identity.
        assert!(r.params.iter().zip(&r.init_params).all(|(a, b)| (a - b).abs() < 1e-12), "{:?}", r.params);
        assert!(r.rms_after < 1e-12);
        assert_eq!(r.verdict.level, Level::Pass, "{:?}", r.verdict);
        assert!(r.unidentifiable.is_empty());
        assert_eq!(r.coverage.faces.iter().sum::<usize>(), 30);
        assert!(r.coverage.missing_faces.is_empty());
        assert!(r.coverage.scatter_eigenvalues.iter().all(|l| (l - 1.0 / 3.0).abs() < 0.05));
    }

    #[test]
    fn errors_name_the_problem() {
        let pts = sphere(30, 9.8);
        let mut o = FitOptions::new(ModelKind::Sym, 9.8);
        o.init = Some(vec![1.0; 6]);
        let e = fit(&pts, &o).unwrap_err();
        assert_eq!(
            e,
            FitError::BadOptions {
                option: "init",
                problem: OptionProblem::WrongLength { expected: 9, found: 6 }
            }
        );
        assert!(e.to_string().starts_with("option init has 6 values"), "{e}");
        assert!(e.zh().starts_with("选项 init 有 6 个值"), "{}", e.zh());
        let o = FitOptions { jacobian: JacobianKind::FiniteDifference { dp: 0.0 }, ..FitOptions::default() };
        assert_eq!(fit(&pts, &o).unwrap_err().code(), "fit.bad_options");
        assert_eq!(fit(&pts, &FitOptions::new(ModelKind::Diag, -1.0)).unwrap_err().code(), "fit.bad_target");
    }
}
