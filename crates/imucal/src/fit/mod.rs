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
//! Above [`SUBSAMPLE_ABOVE`] points LM first converges on an evenly spaced subsample of
//! about [`SUBSAMPLE_POINTS`] of them, from that start, and the full fit starts where the
//! subsample's ended: its optimum is within a few σ of the full one, so the full fit needs
//! one or two Gauss–Newton steps instead of the four or more from the identity, and each
//! step is a pass over every point. The full fit's convergence test is unchanged, so the
//! optimum is the same.
//!
//! Default bounds follow `lm.m`'s `±100·|p_init|`, except that a zero start would pin a
//! parameter at zero, so each bound is `±100·max(|p_initⱼ|, uⱼ)` with the unit `uⱼ` of the
//! parameter: `g / mean‖x‖` for matrix entries (the size of a scale that maps the data onto
//! the sphere), `mean‖x‖` for biases (the data's own scale), 1 for misalignments (rad, or dimensionless for tri).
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
//!
//! # Files
//! [`model`] (the error model and its Jacobian), [`lm`] (the solver), [`ellipsoid`] (the
//! closed-form start); `options.rs` ([`FitOptions`], [`FitError`]), `problem.rs` (the one
//! pass over the points), `coverage.rs` ([`Coverage`], the pose hints), `report.rs`
//! ([`FitReport`] and its parts), `identifiability.rs` (null directions of `JᵀJ`, σ),
//! `verdict.rs`; this file holds the default bounds and [`fit`] itself. Each file uses only
//! those listed before it.

use std::ops::ControlFlow;

use nalgebra::{DMatrix, Vector3};

pub mod ellipsoid;
pub mod gyro;
pub mod lm;
pub mod model;

mod coverage;
mod identifiability;
mod options;
mod problem;
mod report;
mod verdict;

pub use coverage::{coverage, Coverage};
pub use options::{FitError, FitOptions, JacobianKind, Start};
pub use problem::residuals;
pub use report::{FitReport, Level, Unidentifiable, Verdict};

use crate::fit::coverage::coverage_warnings;
use crate::fit::ellipsoid::{fit_ellipsoid, Quadric};
use crate::fit::identifiability::{null_directions, one_face, seed_angles, uncertainty, weakly_determined};
use crate::fit::lm::{Bounds, LeastSquares, LmReport, Normal, OptionProblem, Termination};
use crate::fit::model::{ErrorModel, Evaluator, ModelKind};
use crate::fit::problem::Problem;
use crate::fit::verdict::verdict;
use crate::lang::Note;
use crate::par::by_chunks;

/// `√(cost / n)`: the RMS of `n` residuals whose squares sum to `cost`.
fn rms(cost: f64, n: usize) -> f64 {
    if n == 0 {
        return 0.0;
    }
    (cost / n as f64).sqrt()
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
            } else if kind.is_misalignment(j) {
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
    let target = options.target;
    let init = options.init.clone().unwrap_or_else(|| ErrorModel::identity_params(kind));
    let (norm_sum, cost_before) = check_input(points, options, &init)?;
    let mut warnings = Vec::new();
    let unit = units(kind, target, norm_sum / points.len() as f64);
    let bounds = bounds(options, &init, &unit);
    let (start, closed_form_start) = start_params(points, options, &init, &mut warnings);
    let (start, subsample_start) = subsample_start(points, options, start, &bounds, &unit);

    let problem = Problem { points, kind, target, jacobian: options.jacobian, unit: &unit };
    let run = lm::minimize_observed(&problem, &start, Some(&bounds), &options.lm, observer)?;
    let model = ErrorModel::new(kind, run.params.clone()).unwrap_or_else(|_| ErrorModel::identity(kind));
    let cost_after = run.cost;
    let (residuals_before, residuals_after) = if options.per_point {
        let init_model = ErrorModel::new(kind, init.clone()).unwrap_or_else(|_| ErrorModel::identity(kind));
        (residuals(points, &init_model, target), residuals(points, &model, target))
    } else {
        (Vec::new(), Vec::new())
    };

    let coverage = coverage(points, &model.bias());
    let dof = points.len() - kind.param_count();
    let found = identifiability(kind, &exact_normal(&problem, &run).jtj, &unit, &coverage, cost_after, dof);
    outcome_warnings(points.len(), kind.param_count(), &coverage, &run, &mut warnings);
    let misalignment =
        if found.unidentifiable.iter().any(|u| u.indices.iter().any(|&j| kind.is_misalignment(j))) {
            None
        } else {
            model.misalignment()
        };
    let rms_after = rms(cost_after, points.len());
    let verdict =
        verdict(&run, &found.unidentifiable, &coverage, rms_after, target, kind, &start, &run.params);
    let b0 = kind.bias_index();
    let sigma_at = |j: usize| found.sigma.get(j).copied().flatten();
    let m = model.matrix();
    Ok(FitReport {
        model: kind,
        target,
        params: run.params.clone(),
        param_names: kind.param_names().iter().map(|s| s.to_string()).collect(),
        init_params: init,
        start_params: start,
        closed_form_start,
        subsample_start,
        scale: model.scale().into(),
        bias: model.bias().into(),
        matrix: [0, 1, 2].map(|i| [m[(i, 0)], m[(i, 1)], m[(i, 2)]]),
        misalignment,
        scale_sigma: [0, 1, 2].map(sigma_at),
        bias_sigma: [b0, b0 + 1, b0 + 2].map(sigma_at),
        sigma: found.sigma,
        correlation: found.correlation,
        cost_before,
        cost_start: run.initial_cost,
        cost_after,
        iterations: run.iterations,
        termination: run.termination,
        history: run.history,
        points: points.len(),
        rms_before: rms(cost_before, points.len()),
        rms_after,
        residuals_before,
        residuals_after,
        p_min: bounds.min,
        p_max: bounds.max,
        unidentifiable: found.unidentifiable,
        coverage,
        warnings,
        verdict,
    })
}

/// The errors of [`fit`] found before LM starts; the sum of the points' norms (the data's
/// scale) and the cost at `init` (the report's `cost_before`), from one pass.
fn check_input(points: &[Vector3<f64>], options: &FitOptions, init: &[f64]) -> Result<(f64, f64), FitError> {
    let kind = options.model;
    let np = kind.param_count();
    let target = options.target;
    if !(target.is_finite() && target > 0.0) {
        return Err(FitError::BadTarget { target });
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
    // A NaN or infinite coordinate makes the sum of norms non-finite.
    let at_init =
        Evaluator::new(&ErrorModel::new(kind, init.to_vec()).unwrap_or_else(|_| ErrorModel::identity(kind)));
    // At the identity (the usual init) the residual is the norm less the target, the same
    // bits as the model's, without a second norm per point.
    let at_identity = init == ErrorModel::identity_params(kind).as_slice();
    let sums = by_chunks(points, |chunk| {
        chunk.iter().fold((0.0, 0.0), |(norms, cost), p| {
            let norm = p.norm();
            let r = if at_identity { norm - target } else { at_init.residual(p, target) };
            (norms + norm, cost + r * r)
        })
    });
    let (norm_sum, cost) =
        sums.iter().fold((0.0, 0.0), |(n, c), (chunk_n, chunk_c)| (n + chunk_n, c + chunk_c));
    if !norm_sum.is_finite() {
        if let Some(index) = points.iter().position(|p| !p.iter().all(|v| v.is_finite())) {
            return Err(FitError::NotFinite { index });
        }
    }
    if points.len() < np {
        return Err(FitError::TooFewPoints { points: points.len(), params: np });
    }
    Ok((norm_sum, cost))
}

/// The bounds given, or the default `±100·max(|initⱼ|, uⱼ)` (module docs).
fn bounds(options: &FitOptions, init: &[f64], unit: &[f64]) -> Bounds {
    let half: Vec<f64> = init.iter().zip(unit).map(|(p, u)| 100.0 * p.abs().max(*u)).collect();
    Bounds {
        min: options.p_min.clone().unwrap_or_else(|| half.iter().map(|h| -h).collect()),
        max: options.p_max.clone().unwrap_or_else(|| half.clone()),
    }
}

/// Where LM starts ([`Start`]), and whether that is the closed-form fit; a warning when
/// the closed form was asked for and the points admit no ellipsoid.
fn start_params(
    points: &[Vector3<f64>],
    options: &FitOptions,
    init: &[f64],
    warnings: &mut Vec<Note>,
) -> (Vec<f64>, bool) {
    if options.start == Start::ClosedForm {
        let kind = options.model;
        let quadric = match kind {
            ModelKind::Sym | ModelKind::Tri => Quadric::General,
            ModelKind::Diag | ModelKind::Seed => Quadric::AxisAligned,
        };
        match fit_ellipsoid(points, quadric) {
            Some(e) => return (e.model(kind, options.target).params().to_vec(), true),
            None => warnings.push(Note::of(&FitNote::NoClosedForm)),
        }
    }
    (init.to_vec(), false)
}

/// Above this many points the fit first runs on a subsample (module docs).
pub const SUBSAMPLE_ABOVE: usize = 200_000;
/// About how many points the subsample holds.
pub const SUBSAMPLE_POINTS: usize = 20_000;

/// The start refined by LM on every k-th point (module docs), and how many points that
/// was; the start as it was when there are too few points or the subsample fit fails.
fn subsample_start(
    points: &[Vector3<f64>],
    options: &FitOptions,
    start: Vec<f64>,
    bounds: &Bounds,
    unit: &[f64],
) -> (Vec<f64>, Option<usize>) {
    if points.len() <= SUBSAMPLE_ABOVE {
        return (start, None);
    }
    let every = points.len() / SUBSAMPLE_POINTS;
    let subsample: Vec<Vector3<f64>> = points.iter().step_by(every).copied().collect();
    let problem = Problem {
        points: &subsample,
        kind: options.model,
        target: options.target,
        jacobian: options.jacobian,
        unit,
    };
    match lm::minimize(&problem, &start, Some(bounds), &options.lm) {
        Ok(run) if converged(run.termination) => (run.params, Some(subsample.len())),
        _ => (start, None),
    }
}

/// Whether LM stopped at an optimum (not cancelled, out of iterations or at a non-finite cost).
fn converged(termination: Termination) -> bool {
    matches!(
        termination,
        Termination::GradientSmall
            | Termination::StepSmall
            | Termination::CostSmall
            | Termination::RoundingLimit
    )
}

/// The normal equations at LM's result from the exact Jacobian, whatever LM used (LM's own
/// are at `run.params` already when it used the exact one): σ and identifiability come
/// from them.
fn exact_normal(problem: &Problem<'_>, run: &LmReport) -> Normal {
    match problem.jacobian {
        JacobianKind::Analytic => run.normal.clone(),
        JacobianKind::FiniteDifference { .. } => {
            Problem { jacobian: JacobianKind::Analytic, ..*problem }.accumulate(&run.params, true)
        }
    }
}

/// What the data leave undetermined, and σ and the correlations of the rest.
struct Identifiability {
    unidentifiable: Vec<Unidentifiable>,
    sigma: Vec<Option<f64>>,
    correlation: Vec<Vec<Option<f64>>>,
}

/// The null directions of `jtj` (the seed model's angles always among them), σ and the
/// correlations of the other parameters, then the weakly determined ones and a one-face
/// coverage (module docs).
fn identifiability(
    kind: ModelKind,
    jtj: &DMatrix<f64>,
    unit: &[f64],
    coverage: &Coverage,
    cost: f64,
    dof: usize,
) -> Identifiability {
    let mut unidentifiable = null_directions(kind, jtj, unit, coverage);
    if kind == ModelKind::Seed {
        unidentifiable.retain(|u| !u.indices.iter().all(|&j| kind.is_angle(j)));
        unidentifiable.push(seed_angles(jtj, unit));
    }
    let undetermined: Vec<bool> =
        (0..kind.param_count()).map(|j| unidentifiable.iter().any(|u| u.indices.contains(&j))).collect();
    let (sigma, correlation) = uncertainty(jtj, &undetermined, cost, dof);
    if let Some(weak) = weakly_determined(kind, &sigma, unit, coverage) {
        unidentifiable.push(weak);
    }
    if let Some(face) = one_face(kind, coverage, &unidentifiable) {
        unidentifiable.push(face);
    }
    Identifiability { unidentifiable, sigma, correlation }
}

crate::messages! {
    /// The fit's own warnings (the coverage's are in [`coverage`]).
    #[derive(Debug, Clone, PartialEq)]
    enum FitNote about Fit {
        /// The closed-form start found no ellipsoid.
        NoClosedForm => "fit.no_closed_form",
            en: "the points admit no ellipsoid (too flat, too few or too noisy): LM started from the initial parameters instead",
            zh: "这些点拟合不出椭球（太扁、太少或噪声太大）：LM 改为从初始参数开始";
        /// As many points as parameters.
        NoDof { points: usize, params: usize } => "fit.no_dof",
            en: "{points} points for {params} parameters: the fit passes through every point and σ is unknown; collect more points",
            zh: "{points} 个点对应 {params} 个参数：拟合穿过每个点，无法估计 σ；请采集更多点";
        /// LM stopped early on data that leave parameters undetermined.
        Undetermined { iterations: usize } => "fit.undetermined",
            en: "LM stopped after {iterations} iterations: the points leave parameters undetermined (see the verdict), and more iterations would only drift along them; the values shown mean nothing",
            zh: "LM 在第 {iterations} 次迭代后停止：这些点无法确定部分参数（见结论），继续迭代只会沿这些方向漂移；显示的数值没有意义";
        /// LM ran out of iterations.
        MaxIterations { iterations: usize } => "fit.max_iterations",
            en: "LM stopped after {iterations} iterations without converging: raise max_iterations or use the closed-form start",
            zh: "LM 迭代 {iterations} 次后仍未收敛：请增大 max_iterations 或使用闭式初值";
    }
}

/// The warnings about the fit's outcome: no degrees of freedom left, the sphere's coverage,
/// LM out of iterations.
fn outcome_warnings(n: usize, np: usize, coverage: &Coverage, run: &LmReport, warnings: &mut Vec<Note>) {
    if n == np {
        warnings.push(Note::of(&FitNote::NoDof { points: n, params: np }));
    }
    coverage_warnings(coverage, warnings);
    match run.termination {
        Termination::MaxIterations => {
            warnings.push(Note::of(&FitNote::MaxIterations { iterations: run.iterations }))
        }
        Termination::Undetermined => {
            warnings.push(Note::of(&FitNote::Undetermined { iterations: run.iterations }))
        }
        _ => {}
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests;
