//! What a fit found ([`FitReport`]): the parameters, σ, the cost history, what could not be
//! identified ([`Unidentifiable`]), the coverage and the verdict ([`Verdict`]).

use serde::Serialize;
use ts_rs::TS;

use crate::fit::coverage::Coverage;
use crate::fit::lm::{self, Termination};
use crate::fit::model::{ErrorModel, ModelKind};
use crate::lang::Note;

/// A group of parameters the data (or the model) cannot determine.
#[derive(Debug, Clone, PartialEq, Serialize, TS)]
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
    pub(super) fn new(
        kind: ModelKind,
        mut indices: Vec<usize>,
        relative_eigenvalue: f64,
        reason: Note,
    ) -> Self {
        indices.sort_unstable();
        let names = kind.param_names();
        let parameters = indices.iter().filter_map(|&j| names.get(j)).map(|n| n.to_string()).collect();
        Unidentifiable { parameters, indices, relative_eigenvalue, reason }
    }
}

/// Overall judgement.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, TS)]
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
#[derive(Debug, Clone, PartialEq, Serialize, TS)]
pub struct Verdict {
    /// Pass, warn or fail.
    pub level: Level,
    /// Why.
    pub reason: Note,
}

/// Everything a fit found.
#[derive(Debug, Clone, PartialEq, Serialize, TS)]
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
    /// The points of the subsample LM converged on first, for a large fit (`start_params`
    /// is where it ended; see [`SUBSAMPLE_ABOVE`](super::SUBSAMPLE_ABOVE)).
    pub subsample_start: Option<usize>,
    /// Diagonal scale (`K`, or `S`'s diagonal).
    pub scale: [f64; 3],
    /// Bias `b`, added before the matrix.
    pub bias: [f64; 3],
    /// The matrix applied to `x + b`, row by row.
    pub matrix: [[f64; 3]; 3],
    /// The misalignments of `T` (the seed's angles, tri's `mis_yz mis_zy mis_zx`), only when
    /// determined: tri's when the poses cover the sphere, the seed's never in practice.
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
    /// `‖h‖ − g` per point at `init_params`; empty unless the options asked for per-point
    /// data ([`FitOptions::per_point`](super::FitOptions::per_point)).
    #[ts(type = "Float64Array")]
    pub residuals_before: Vec<f64>,
    /// `‖h‖ − g` per point at `params`; empty like `residuals_before`.
    #[ts(type = "Float64Array")]
    pub residuals_after: Vec<f64>,
    /// RMS of `‖h‖ − g` at `init_params`, in the target's units (`√(cost_before / points)`).
    pub rms_before: f64,
    /// RMS of `‖h‖ − g` at `params` (`√(cost_after / points)`).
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
