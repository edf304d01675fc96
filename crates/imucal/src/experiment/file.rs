//! The experiments on a loaded file: the request completed by the file ([`Request::with_file`]:
//! a flight log's own calibration to undo) and the file's notes first among the outcome's
//! warnings, so that every surface reports the same notes; a simulated sample's outcome beside
//! its truth.

use std::ops::ControlFlow;

use crate::experiment::acc::calibrate_acc;
use crate::experiment::compare::{compare_g, Comparison};
use crate::experiment::mag::calibrate_mag;
use crate::experiment::outcome::{ExperimentError, Outcome};
use crate::experiment::request::Request;
use crate::fit::lm::Iteration;
use crate::io::input::Loaded;
use crate::lang::Note;
use crate::samples::Samples;

fn noted(mut outcome: Outcome, notes: &[Note]) -> Outcome {
    outcome.warnings.splice(0..0, notes.iter().cloned());
    outcome
}

/// A single-sensor experiment on samples: [`calibrate_acc`] or [`calibrate_mag`].
pub(crate) type Experiment =
    fn(&Samples, &Request, &mut dyn FnMut(&Iteration) -> ControlFlow<()>) -> Result<Outcome, ExperimentError>;

/// `experiment` on a loaded file, its outcome beside the request's truth when it has one.
fn on_file(
    experiment: Experiment,
    loaded: &Loaded,
    request: &Request,
    progress: &mut dyn FnMut(&Iteration) -> ControlFlow<()>,
) -> Result<Outcome, ExperimentError> {
    let (request, notes) = request.clone().with_file(loaded)?;
    let mut outcome = noted(experiment(&loaded.samples, &request, progress)?, &notes);
    outcome.truth = request.truth.as_ref().map(|truth| outcome.against(truth));
    Ok(outcome)
}

/// [`calibrate_acc`] on a loaded file.
pub fn calibrate_acc_file(
    loaded: &Loaded,
    request: &Request,
    progress: &mut dyn FnMut(&Iteration) -> ControlFlow<()>,
) -> Result<Outcome, ExperimentError> {
    on_file(calibrate_acc, loaded, request, progress)
}

/// [`calibrate_mag`] on a loaded file.
pub fn calibrate_mag_file(
    loaded: &Loaded,
    request: &Request,
    progress: &mut dyn FnMut(&Iteration) -> ControlFlow<()>,
) -> Result<Outcome, ExperimentError> {
    on_file(calibrate_mag, loaded, request, progress)
}

/// [`compare_g`] on a loaded file: the file's notes in both fits.
pub fn compare_g_file(loaded: &Loaded, request: &Request) -> Result<Comparison, ExperimentError> {
    let (request, notes) = request.clone().with_file(loaded)?;
    let mut comparison = compare_g(&loaded.samples, &request)?;
    comparison.g98 = noted(comparison.g98, &notes);
    comparison.g1 = noted(comparison.g1, &notes);
    Ok(comparison)
}
