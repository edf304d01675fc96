//! What a fit is asked to do ([`FitOptions`]) and why it may refuse to start ([`FitError`]).

use serde::{Deserialize, Serialize};
use ts_rs::TS;

use crate::fit::lm::{LmError, LmOptions, OptionProblem};
use crate::fit::model::ModelKind;

/// How the Jacobian is computed.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, TS)]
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
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, TS)]
#[serde(rename_all = "snake_case")]
pub enum Start {
    /// From `init` (the identity unless given), as the course does.
    Given,
    /// From the closed-form ellipsoid fit.
    ClosedForm,
}

/// Options of [`fit`](super::fit()).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, TS)]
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
    /// Keep the per-point residuals in the report (`residuals_before`, `residuals_after`);
    /// without them a summary of a 1e6-sample fit skips two 8 MB vectors.
    pub per_point: bool,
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
            per_point: true,
        }
    }
}

impl FitOptions {
    /// Default options for `model` and `target`.
    pub fn new(model: ModelKind, target: f64) -> Self {
        FitOptions { model, target, ..FitOptions::default() }
    }
}

crate::messages! {
    /// Why a fit could not start. Poor geometry is not an error: it is in the report.
    #[derive(Debug, Clone, PartialEq)]
    pub enum FitError about Fit impl Error {
        /// Fewer points than parameters.
        TooFewPoints {
            /// Points given.
            points: usize,
            /// Parameters of the model.
            params: usize,
        } => "fit.too_few_points",
            en: "{points} points cannot determine {params} parameters: collect at least {params} points (6 faces, several per face, is better)",
            zh: "{points} 个点无法确定 {params} 个参数：请至少采集 {params} 个点（最好六个面、每面多个点）";
        /// A point has a NaN or infinite coordinate.
        NotFinite {
            /// Index of the first bad point.
            index: usize,
        } => "fit.not_finite" about File,
            en: "point {index} is not a finite number: remove it or fix the log",
            zh: "第 {index} 个点不是有限数：请删除该点或修正日志";
        /// The target norm is not a positive finite number.
        BadTarget {
            /// The value given.
            target: f64,
        } => "fit.bad_target",
            en: "target norm {target} is not a positive number: use g (e.g. 9.8) or 1 for normalised data",
            zh: "目标模长 {target} 不是正数：请使用 g（如 9.8），归一化数据用 1";
        /// An option is unusable.
        BadOptions {
            /// The option's name.
            option: &'static str,
            /// What is wrong.
            problem: OptionProblem,
        } => "fit.bad_options" about Options,
            let problem_en = problem.en();
            let problem_zh = problem.zh();
            en: "option {option} {problem_en}",
            zh: "选项 {option} {problem_zh}",
            params { "option" => *option };
    }
}

impl From<LmError> for FitError {
    fn from(e: LmError) -> Self {
        match e {
            LmError::BadOption { option, problem } => FitError::BadOptions { option, problem },
        }
    }
}
