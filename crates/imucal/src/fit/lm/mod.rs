//! Levenberg–Marquardt for sums of squares that never store the Jacobian.
//!
//! Minimises `F(p) = Σₖ rₖ(p)²` over `p ∈ [p_min, p_max]`. A problem implements
//! [`LeastSquares`]: in one pass over its data it returns the cost `F`, the normal matrix
//! `A = JᵀJ` and the gradient `g = Jᵀr` ([`Normal`]). Memory is that of `A` (p×p), never
//! the N×p Jacobian, so a million samples cost no more than the samples themselves.
//!
//! # Step
//! Each iteration solves the damped normal equations (Levenberg 1944, Marquardt 1963)
//!
//! ```text
//! (A + λ D) h = −g,    D = diag(A)  (Marquardt, default)   or   D = I  (Levenberg)
//! ```
//!
//! by Cholesky (`damped_step`), clamps `p + h` into the bounds (as the course's `lm.m`
//! does; `trial`) and accepts the step when the gain ratio
//! `ρ = (F(p) − F(p + h)) / (−2hᵀg − hᵀAh)` exceeds `epsilon_4` (`gain_ratio`); the
//! denominator is the reduction the linear model predicts. A parameter whose column of `J`
//! vanishes (`Aⱼⱼ ≤ 1e-20·max diag(A)`, e.g. the seed model's angles at zero) is held fixed
//! for that step: the data say nothing about it and its gradient is rounding noise, which
//! any damping relative to `Aⱼⱼ` would turn into a wild step. When Cholesky fails (the
//! damped matrix is not positive definite in floating point) or gives a non-finite `h`, the
//! iteration takes no step and `λ ← λ·lambda_up`, whatever the update rule.
//!
//! Each trial point is evaluated with its Jacobian, so one pass over the data per iteration
//! gives both `F(p + h)` for the test and, when the step is accepted (most are), the next
//! `A` and `g`. A problem whose Jacobian costs many passes of its own (forward differences:
//! one more pass a parameter) says so with [`LeastSquares::cost_first`]; its trial points
//! are then evaluated by their cost alone, and the Jacobian only once the step is accepted,
//! so a rejected step costs one pass. The report's `normal` is always the one at the
//! returned parameters.
//!
//! # Damping update ([`UpdateType`]; `damping_after_accept`, `damping_after_reject`)
//! - `Nielsen` (default; Nielsen 1999, Madsen–Nielsen–Tingleff 2004, §3.2): accept →
//!   `λ ← λ·max(1/3, 1 − (2ρ − 1)³)`, `ν ← 2`; reject → `λ ← λν`, `ν ← 2ν`.
//! - `LevenbergMarquardt` (`lm.m` Update_Type 1): accept → `λ ← max(λ/λ_dn, 1e-7)`;
//!   reject → `λ ← min(λ·λ_up, 1e7)`.
//! - `Quadratic` (`lm.m` Update_Type 2): a line search `α = gᵀh / ((F(p+h) − F(p))/2 + 2gᵀh)`
//!   along `h` (with `g` pointing downhill; `line_search`, used when `F(p+h)` is finite and
//!   both the numerator and the denominator are positive, else `α = 1`); accept →
//!   `λ ← max(λ/(1 + α), 1e-7)`; reject → `λ ← λ + |F(p+αh) − F(p)| / (2α)`, or
//!   `λ ← λ·lambda_up` when `F(p+αh)` is not finite.
//!
//! The initial damping is `λ₀ = lambda_0` with Marquardt's relative damping `D = diag(A)`,
//! and `λ₀ = lambda_0 · max diag(A)` with `D = I`, the `τ·max Aᵢᵢ` rule of
//! Madsen–Nielsen–Tingleff: both damp the largest diagonal entry by the factor `lambda_0`.
//!
//! # Termination ([`Termination`])
//! Tests follow Gavin's `lm.m` (the course's solver), made scale-free where `lm.m`'s are not:
//! - gradient (`epsilon_1`): `maxⱼ |gⱼ| / √(Aⱼⱼ F) ≤ ε₁`, the cosine between the residual
//!   and each Jacobian column (MINPACK's `gtol`, Moré 1978); `lm.m` tests `max |gⱼ|`;
//! - step (`epsilon_2`): `maxⱼ |hⱼ| / (|pⱼ| + 1e-12) ≤ ε₂`, as `lm.m`;
//! - cost (`epsilon_3`): `F / (N − p) ≤ ε₃`, the reduced chi-squared, as `lm.m`;
//! - rounding (after MINPACK's `info = 6`, which also asks the actual reduction to be below
//!   ε, itself rounding noise on a million points): a rejected step whose predicted
//!   reduction is at most `ε F` (ε the machine epsilon) stops with `RoundingLimit`, since
//!   more damping only shrinks the prediction; on a million samples the gradient's own sums
//!   carry more rounding than `ε₁` allows, and without this test LM spent nine passes on
//!   noise;
//! - `max_iterations`; a non-finite cost at the start stops with `NotFinite`, and a λ that
//!   is no longer finite stops with `StepSmall` (no step is left to take).
//!
//! The cost and gradient tests run at the start and after each accepted step (`converged`),
//! the step test on each step before its trial point is evaluated.
//!
//! Non-convergence is an outcome, not an error: the report carries the reason, the cost and
//! λ of every iteration, and the normal matrix at the returned parameters.
//!
//! References: K. Levenberg, Q. Appl. Math. 2 (1944) 164–168; D. W. Marquardt, J. SIAM 11
//! (1963) 431–441; J. J. Moré, "The Levenberg–Marquardt algorithm: implementation and
//! theory", LNM 630 (1978); H. B. Nielsen, "Damping parameter in Marquardt's method",
//! IMM-REP-1999-05; K. Madsen, H. B. Nielsen, O. Tingleff, "Methods for non-linear least
//! squares problems" (2004); H. P. Gavin, "The Levenberg–Marquardt algorithm for nonlinear
//! least squares curve-fitting problems" (Duke University, 2013–2020, with `lm.m`).
//!
//! # Example
//! Recover `a = 2.5, k = 0.7` of `y = a·exp(−k t)` from exact data:
//!
//! ```
//! use imucal::fit::lm::{minimize, LeastSquares, LmOptions, Normal, Termination};
//!
//! struct Decay { t: Vec<f64>, y: Vec<f64> }
//!
//! impl LeastSquares for Decay {
//!     fn params(&self) -> usize { 2 }
//!     fn residual_count(&self) -> usize { self.t.len() }
//!     fn accumulate(&self, p: &[f64], want_jacobian: bool) -> Normal {
//!         let mut n = Normal::zeros(2);
//!         for (t, y) in self.t.iter().zip(&self.y) {
//!             let e = (-p[1] * t).exp();
//!             let r = p[0] * e - y;
//!             n.cost += r * r;
//!             if want_jacobian {
//!                 n.add_row(&[e, -p[0] * t * e], r);
//!             }
//!         }
//!         n
//!     }
//! }
//!
//! let t: Vec<f64> = (0..20).map(|i| i as f64 * 0.25).collect();
//! let y = t.iter().map(|t| 2.5 * (-0.7 * t).exp()).collect();
//! let report = minimize(&Decay { t, y }, &[1.0, 0.1], None, &LmOptions::default()).unwrap();
//! assert!((report.params[0] - 2.5).abs() < 1e-9 && (report.params[1] - 0.7).abs() < 1e-9);
//! assert_ne!(report.termination, Termination::MaxIterations);
//! ```

use std::ops::ControlFlow;
use ts_rs::TS;

use nalgebra::{DMatrix, DVector};
use serde::Serialize;

mod options;

pub use options::{Bounds, Damping, LmError, LmOptions, OptionProblem, UpdateType};

/// Cost, `JᵀJ` and `Jᵀr` of one pass over the data.
#[derive(Debug, Clone, PartialEq)]
pub struct Normal {
    /// `Σ rₖ²`.
    pub cost: f64,
    /// `JᵀJ` (p×p; 0×0 when the Jacobian was not wanted).
    pub jtj: DMatrix<f64>,
    /// `Jᵀr` (p; empty when the Jacobian was not wanted).
    pub jtr: DVector<f64>,
}

impl Normal {
    /// Zero cost and zero `p×p` normal equations, ready to accumulate.
    pub fn zeros(params: usize) -> Self {
        Normal { cost: 0.0, jtj: DMatrix::zeros(params, params), jtr: DVector::zeros(params) }
    }

    /// Only a cost.
    pub fn cost_only(cost: f64) -> Self {
        Normal { cost, jtj: DMatrix::zeros(0, 0), jtr: DVector::zeros(0) }
    }

    /// Adds one Jacobian row `j` with residual `r` (the cost is not touched). Entries of
    /// `j` beyond the matrix size are ignored. Convenient, not fast: hot loops accumulate
    /// into fixed-size matrices and convert once.
    pub fn add_row(&mut self, j: &[f64], r: f64) {
        let p = self.jtr.len().min(j.len());
        for a in 0..p {
            self.jtr[a] += j[a] * r;
            for b in 0..p {
                self.jtj[(a, b)] += j[a] * j[b];
            }
        }
    }

    fn is_finite(&self) -> bool {
        self.cost.is_finite()
            && self.jtj.iter().all(|v| v.is_finite())
            && self.jtr.iter().all(|v| v.is_finite())
    }

    /// Finite and of the size `params` (a problem returning anything else is not trusted).
    fn is_usable(&self, params: usize) -> bool {
        self.is_finite() && self.jtj.shape() == (params, params) && self.jtr.len() == params
    }
}

/// A sum-of-squares problem that accumulates its normal equations in one pass.
pub trait LeastSquares {
    /// Number of parameters `p`.
    fn params(&self) -> usize;

    /// Number of residuals `N` (for the reduced chi-squared `F / (N − p)`).
    fn residual_count(&self) -> usize;

    /// Cost at `p`, and with `want_jacobian` also `JᵀJ` and `Jᵀr`, in one pass.
    fn accumulate(&self, p: &[f64], want_jacobian: bool) -> Normal;

    /// Whether a trial point's cost is worth evaluating alone before its Jacobian (module
    /// docs): when the Jacobian costs several passes and the cost one. The cost with and
    /// without the Jacobian must then be the same number.
    fn cost_first(&self) -> bool {
        false
    }

    /// Whether normal equations leave a parameter the problem needs undetermined (a null
    /// direction of `JᵀJ`). LM asks at the start and after each accepted step, and stops
    /// when they do ([`Termination::Undetermined`]): no step finds such a parameter, and
    /// the iterations would only drift along the null direction until the iteration limit.
    fn undetermined(&self, _normal: &Normal) -> bool {
        false
    }
}

/// Why the iteration stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, TS)]
#[serde(rename_all = "snake_case")]
pub enum Termination {
    /// The gradient test (`epsilon_1`) holds: a stationary point.
    GradientSmall,
    /// The step test (`epsilon_2`) holds: the parameters stopped moving.
    StepSmall,
    /// The reduced chi-squared test (`epsilon_3`) holds.
    CostSmall,
    /// A rejected step's predicted reduction is below the cost's rounding (`ε · F`): the
    /// cost cannot decrease further in double precision. On large N this comes before the
    /// gradient test, whose sums carry rounding of order `√N · ε`.
    RoundingLimit,
    /// `max_iterations` reached without meeting a test.
    MaxIterations,
    /// The data leave parameters undetermined at the current point
    /// ([`LeastSquares::undetermined`]): further steps would only drift.
    Undetermined,
    /// The cost or its derivatives at the initial parameters are not finite (or the problem
    /// returned normal equations of the wrong size).
    NotFinite,
    /// The caller's observer asked to stop.
    Cancelled,
}

/// One iteration's state after its step was accepted or rejected.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, TS)]
pub struct Iteration {
    /// 0 for the initial point.
    pub iteration: usize,
    /// Cost at the current parameters.
    pub cost: f64,
    /// Damping for the next step.
    pub lambda: f64,
    /// Whether this iteration's step was accepted.
    pub accepted: bool,
}

/// The outcome of [`minimize`].
#[derive(Debug, Clone, PartialEq, Serialize, TS)]
pub struct LmReport {
    /// The best parameters found.
    pub params: Vec<f64>,
    /// Cost at the initial parameters (after clamping into the bounds).
    pub initial_cost: f64,
    /// Cost at `params`.
    pub cost: f64,
    /// Iterations run.
    pub iterations: usize,
    /// Steps accepted.
    pub accepted_steps: usize,
    /// Why it stopped.
    pub termination: Termination,
    /// Cost and λ per iteration, starting with iteration 0.
    pub history: Vec<Iteration>,
    /// `JᵀJ` and `Jᵀr` at `params` (for σ and identifiability).
    #[serde(skip)]
    pub normal: Normal,
}

/// The forward-difference step of `lm.m`: `dp·p`, or `dp` where `p = 0`. A negative `dp`
/// gives a backward difference.
pub fn difference_step(p: f64, dp: f64) -> f64 {
    if p == 0.0 {
        dp
    } else {
        dp * p
    }
}

fn gradient_small(n: &Normal, eps: f64) -> bool {
    if n.cost == 0.0 {
        return true;
    }
    let mut worst: f64 = 0.0;
    for (j, g) in n.jtr.iter().enumerate() {
        let a = n.jtj[(j, j)];
        if a > 0.0 {
            worst = worst.max(g.abs() / (a * n.cost).sqrt());
        }
    }
    worst <= eps
}

/// Minimises the problem from `p_init` within `bounds` (none: unbounded).
pub fn minimize<P: LeastSquares + ?Sized>(
    problem: &P,
    p_init: &[f64],
    bounds: Option<&Bounds>,
    options: &LmOptions,
) -> Result<LmReport, LmError> {
    minimize_observed(problem, p_init, bounds, options, &mut |_| ControlFlow::Continue(()))
}

/// [`minimize`], showing each iteration to `observer` as it ends (for progress bars); a
/// `Break` stops the iteration with [`Termination::Cancelled`].
pub fn minimize_observed<P: LeastSquares + ?Sized>(
    problem: &P,
    p_init: &[f64],
    bounds: Option<&Bounds>,
    options: &LmOptions,
    observer: &mut dyn FnMut(&Iteration) -> ControlFlow<()>,
) -> Result<LmReport, LmError> {
    let np = problem.params();
    check_inputs(np, p_init, bounds, options)?;
    let mut p = p_init.to_vec();
    clamp(bounds, &mut p);
    let normal = problem.accumulate(&p, true);
    let dof = problem.residual_count().saturating_sub(np).max(1) as f64;
    let lambda = initial_lambda(&normal, options.lambda_0, options.damping);
    let mut state = State {
        history: vec![Iteration { iteration: 0, cost: normal.cost, lambda, accepted: false }],
        initial_cost: normal.cost,
        p,
        normal,
        lambda,
        nu: 2.0,
        accepted_steps: 0,
    };
    if !state.normal.is_usable(np) {
        return Ok(state.report(0, Termination::NotFinite));
    }
    if problem.undetermined(&state.normal) {
        return Ok(state.report(0, Termination::Undetermined));
    }
    if let Some(termination) = converged(&state.normal, options, dof) {
        return Ok(state.report(0, termination));
    }

    for iteration in 1..=options.max_iterations {
        let step = try_step(problem, bounds, options, &mut state);
        let accepted = step == Step::Accepted;
        let latest = Iteration { iteration, cost: state.normal.cost, lambda: state.lambda, accepted };
        state.history.push(latest);
        let shown = observer(&latest);
        if let Step::Stop(termination) = step {
            // The last iteration is shown too; stopping is what it does anyway.
            return Ok(state.report(iteration, termination));
        }
        if shown.is_break() {
            return Ok(state.report(iteration, Termination::Cancelled));
        }
        if accepted {
            if let Some(termination) = converged(&state.normal, options, dof) {
                return Ok(state.report(iteration, termination));
            }
            if problem.undetermined(&state.normal) {
                return Ok(state.report(iteration, Termination::Undetermined));
            }
        }
        if !state.lambda.is_finite() {
            return Ok(state.report(iteration, Termination::StepSmall));
        }
    }
    Ok(state.report(options.max_iterations, Termination::MaxIterations))
}

/// The search between iterations: the current point and the damping.
struct State {
    p: Vec<f64>,
    /// Cost, `JᵀJ` and `Jᵀr` at `p`.
    normal: Normal,
    lambda: f64,
    /// Nielsen's factor for λ after the next rejected step.
    nu: f64,
    accepted_steps: usize,
    initial_cost: f64,
    history: Vec<Iteration>,
}

impl State {
    fn report(self, iterations: usize, termination: Termination) -> LmReport {
        LmReport {
            cost: self.normal.cost,
            params: self.p,
            initial_cost: self.initial_cost,
            iterations,
            accepted_steps: self.accepted_steps,
            termination,
            history: self.history,
            normal: self.normal,
        }
    }
}

/// What one iteration's step did.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Step {
    Accepted,
    Rejected,
    /// A test holds before the step is taken or after it is rejected: stop.
    Stop(Termination),
}

/// The errors of [`minimize`]: `p_init` of the wrong length or not finite, bad options or bounds.
fn check_inputs(
    np: usize,
    p_init: &[f64],
    bounds: Option<&Bounds>,
    options: &LmOptions,
) -> Result<(), LmError> {
    if p_init.len() != np {
        let problem = OptionProblem::WrongLength { expected: np, found: p_init.len() };
        return Err(LmError::BadOption { option: "p_init", problem });
    }
    if p_init.iter().any(|v| !v.is_finite()) {
        return Err(LmError::BadOption { option: "p_init", problem: OptionProblem::NotFinite });
    }
    options.check()?;
    if let Some(b) = bounds {
        b.check(np)?;
    }
    Ok(())
}

fn clamp(bounds: Option<&Bounds>, p: &mut [f64]) {
    if let Some(b) = bounds {
        b.clamp(p);
    }
}

/// `λ₀` (module docs): `lambda_0` with Marquardt's `D = diag(A)`, `lambda_0 · max diag(A)`
/// with `D = I`. It reads only the diagonal the normal matrix has: a problem that returns
/// one of the wrong size stops with `NotFinite` after this, not with a panic here.
fn initial_lambda(normal: &Normal, lambda_0: f64, damping: Damping) -> f64 {
    let max_diag = normal.jtj.diagonal().iter().copied().fold(0.0, f64::max);
    match damping {
        Damping::Marquardt => lambda_0,
        Damping::Levenberg => lambda_0 * max_diag.max(f64::MIN_POSITIVE),
    }
}

/// The cost test (`epsilon_3`), then the gradient test (`epsilon_1`).
fn converged(normal: &Normal, options: &LmOptions, dof: f64) -> Option<Termination> {
    if normal.cost <= options.epsilon_3 * dof {
        Some(Termination::CostSmall)
    } else if gradient_small(normal, options.epsilon_1) {
        Some(Termination::GradientSmall)
    } else {
        None
    }
}

/// One iteration: the damped step, tried (and line-searched for the `Quadratic` update),
/// then accepted or rejected, with λ updated either way.
fn try_step<P: LeastSquares + ?Sized>(
    problem: &P,
    bounds: Option<&Bounds>,
    options: &LmOptions,
    state: &mut State,
) -> Step {
    let Some(h0) = damped_step(&state.normal, state.lambda, options.damping) else {
        // Not positive definite in floating point: damp harder.
        state.lambda *= options.lambda_up;
        return Step::Rejected;
    };
    let (mut p_try, mut h) = trial(&state.p, &h0, 1.0, bounds);
    if h.iter().zip(&state.p).all(|(h, p)| h.abs() / (p.abs() + 1e-12) <= options.epsilon_2) {
        return Step::Stop(Termination::StepSmall);
    }
    // One pass gives the trial's cost and the normal equations it needs if accepted:
    // most steps are, and a rejected one costs a Jacobian pass instead of a cost pass,
    // unless the Jacobian is the costly part (module docs).
    let with_jacobian = !problem.cost_first();
    let mut next = problem.accumulate(&p_try, with_jacobian);
    let mut alpha = 1.0;
    if options.update == UpdateType::Quadratic && next.cost.is_finite() {
        if let Some(a) = line_search(&state.normal, &h, next.cost) {
            alpha = a;
            (p_try, h) = trial(&state.p, &h0, alpha, bounds);
            next = problem.accumulate(&p_try, with_jacobian);
        }
    }
    let predicted = predicted_reduction(&state.normal, &h);
    let rho = gain_ratio(state.normal.cost, next.cost, predicted);
    if rho > options.epsilon_4 && !with_jacobian {
        next = problem.accumulate(&p_try, true);
    }
    if rho > options.epsilon_4 && next.is_usable(state.p.len()) {
        state.lambda = damping_after_accept(options, state.lambda, &mut state.nu, rho, alpha);
        state.accepted_steps += 1;
        state.p = p_try;
        state.normal = next;
        return Step::Accepted;
    }
    if predicted.abs() <= f64::EPSILON * state.normal.cost {
        // A rejected step whose predicted reduction is below the cost's rounding: more
        // damping only shrinks the prediction, so nothing is left to gain.
        return Step::Stop(Termination::RoundingLimit);
    }
    state.lambda =
        damping_after_reject(options, state.lambda, &mut state.nu, next.cost, state.normal.cost, alpha);
    Step::Rejected
}

/// The solution `h` of `(A + λD) h = −g` with the vanishing columns held fixed (module
/// docs); `None` when Cholesky fails or `h` is not finite.
fn damped_step(normal: &Normal, lambda: f64, damping: Damping) -> Option<DVector<f64>> {
    let (a, g) = (&normal.jtj, &normal.jtr);
    let np = g.len();
    let max_diag = (0..np).map(|j| a[(j, j)]).fold(0.0, f64::max);
    let frozen: Vec<bool> = (0..np).map(|j| a[(j, j)] <= 1e-20 * max_diag).collect();
    let mut damped = a.clone();
    let mut rhs = -g;
    for j in 0..np {
        if frozen[j] {
            // Decouple it: row and column of the identity, zero right-hand side.
            damped.row_mut(j).fill(0.0);
            damped.column_mut(j).fill(0.0);
            damped[(j, j)] = 1.0;
            rhs[j] = 0.0;
            continue;
        }
        damped[(j, j)] += lambda
            * match damping {
                Damping::Marquardt => a[(j, j)],
                Damping::Levenberg => 1.0,
            };
    }
    damped.cholesky().map(|c| c.solve(&rhs)).filter(|h| h.iter().all(|v| v.is_finite()))
}

/// The point `p + scale·h0` clamped into the bounds, and the step `h` that reaches it.
fn trial(p: &[f64], h0: &DVector<f64>, scale: f64, bounds: Option<&Bounds>) -> (Vec<f64>, DVector<f64>) {
    let mut t: Vec<f64> = p.iter().zip(h0.iter()).map(|(p, h)| p + scale * h).collect();
    clamp(bounds, &mut t);
    let h = DVector::from_iterator(p.len(), t.iter().zip(p).map(|(t, p)| t - p));
    (t, h)
}

/// `lm.m`'s line search along `h` (the `Quadratic` update's `α`, module docs), given the
/// cost `cost_try` at `p + h`; `None` when its parabola has no minimum ahead.
fn line_search(normal: &Normal, h: &DVector<f64>, cost_try: f64) -> Option<f64> {
    // `down` is the slope's magnitude along h.
    let down = -normal.jtr.dot(h);
    let denom = (cost_try - normal.cost) / 2.0 + 2.0 * down;
    (denom > 0.0 && down > 0.0).then(|| down / denom)
}

/// The reduction of the cost the linear model predicts for the step `h`: `−2hᵀg − hᵀAh`.
fn predicted_reduction(normal: &Normal, h: &DVector<f64>) -> f64 {
    -2.0 * normal.jtr.dot(h) - h.dot(&(&normal.jtj * h))
}

/// The gain ratio `ρ` (module docs); −∞ when the trial's cost is not finite or no reduction
/// is predicted.
fn gain_ratio(cost: f64, cost_try: f64, predicted: f64) -> f64 {
    if cost_try.is_finite() && predicted > 0.0 {
        (cost - cost_try) / predicted
    } else {
        f64::NEG_INFINITY
    }
}

/// λ after an accepted step ([`UpdateType`], module docs); Nielsen's `ν` restarts at 2.
fn damping_after_accept(options: &LmOptions, lambda: f64, nu: &mut f64, rho: f64, alpha: f64) -> f64 {
    match options.update {
        UpdateType::LevenbergMarquardt => (lambda / options.lambda_dn).max(1e-7),
        UpdateType::Quadratic => (lambda / (1.0 + alpha)).max(1e-7),
        UpdateType::Nielsen => {
            *nu = 2.0;
            lambda * (1.0 / 3.0f64).max(1.0 - (2.0 * rho - 1.0).powi(3))
        }
    }
}

/// λ after a rejected step ([`UpdateType`], module docs), given the trial's cost `cost_try`
/// and the current `cost`; Nielsen's `ν` doubles.
fn damping_after_reject(
    options: &LmOptions,
    lambda: f64,
    nu: &mut f64,
    cost_try: f64,
    cost: f64,
    alpha: f64,
) -> f64 {
    match options.update {
        UpdateType::LevenbergMarquardt => (lambda * options.lambda_up).min(1e7),
        UpdateType::Quadratic if cost_try.is_finite() => lambda + ((cost_try - cost) / (2.0 * alpha)).abs(),
        UpdateType::Quadratic => lambda * options.lambda_up,
        UpdateType::Nielsen => {
            let l = lambda * *nu;
            *nu *= 2.0;
            l
        }
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests;
