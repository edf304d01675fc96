//! The basic experiment ([`calibrate_acc`]): feature points (logged rows 4–6, detected in
//! a stream, or the input as it is), PX4's calibration undone, the model fitted to `g`.

use std::collections::BTreeMap;
use std::ops::ControlFlow;

use nalgebra::Vector3;

use crate::capture::{self, DetectorOptions, FeaturePoint};
use crate::experiment::checks;
use crate::experiment::outcome::{
    calibrated, check_signal, fit_points, norms, triple, vectors, ExperimentError, Outcome, SHORTEST_STREAM,
};
use crate::experiment::request::{PointSource, Request};
use crate::fit::lm::Iteration;
use crate::fit::model::ModelKind;
use crate::lang::Note;
use crate::px4::{self, AccCal, MagCal, Px4Error};
use crate::samples::Samples;

/// `Ok(None)` when no parameter of this sensor was given: the log was not calibrated.
fn acc_cal(cal: &BTreeMap<String, f64>) -> Result<AccCal, Px4Error> {
    match AccCal::from_params(cal, 0) {
        Err(Px4Error::NoParameters { .. }) => Ok(AccCal::default()),
        other => other,
    }
}

/// The accelerometer's points and where they came from.
fn acc_points(
    samples: &Samples,
    source: PointSource,
    detector: &DetectorOptions,
    warnings: &mut Vec<Note>,
) -> Result<(Vec<FeaturePoint>, PointSource), ExperimentError> {
    let as_is = |samples: &Samples| -> Result<Vec<FeaturePoint>, ExperimentError> {
        Ok(vectors(samples)?
            .into_iter()
            .enumerate()
            .map(|(index, value)| FeaturePoint { index, value })
            .collect())
    };
    match source {
        PointSource::AsIs => Ok((as_is(samples)?, PointSource::AsIs)),
        PointSource::Logged => {
            let points = capture::logged_points(samples);
            if points.is_empty() {
                return Err(ExperimentError::NoLoggedPoints);
            }
            Ok((points, PointSource::Logged))
        }
        PointSource::Detect => {
            let detection = capture::detect(&vectors(samples)?, None, detector)?;
            warnings.extend(detection.warnings.iter().map(|w| Note::of(w)));
            Ok((detection.points, PointSource::Detect))
        }
        PointSource::Auto => {
            let logged = capture::logged_points(samples);
            if !logged.is_empty() {
                Ok((logged, PointSource::Logged))
            } else if samples.len() < SHORTEST_STREAM {
                warnings.push(Note::new(
                    "experiment.points_as_is",
                    format!(
                        "{} records are too few to hold a still period, so each record is taken as a feature point",
                        samples.len()
                    ),
                    format!("{} 条记录不足以包含静止时段，因此每条记录都作为一个特征点", samples.len()),
                ));
                Ok((as_is(samples)?, PointSource::AsIs))
            } else {
                acc_points(samples, PointSource::Detect, detector, warnings)
            }
        }
    }
}

/// The basic experiment on loaded samples. `progress` sees every LM iteration and may
/// stop the fit.
pub fn calibrate_acc(
    samples: &Samples,
    request: &Request,
    progress: &mut dyn FnMut(&Iteration) -> ControlFlow<()>,
) -> Result<Outcome, ExperimentError> {
    check_signal(samples)?;
    let mut warnings = Vec::new();
    let cal = acc_cal(&request.cal)?;
    let (found, source) = acc_points(samples, request.points, &request.detector, &mut warnings)?;
    let logged: Vec<Vector3<f64>> = found.iter().map(|p| p.value).collect();
    let raw = px4::try_undo_acc(&logged, &cal, request.undo)?;
    let report = fit_points(&raw, &request.fit_options(request.g), progress)?;
    let px4_params = match report.model {
        // PX4's accelerometer has no ODIAG parameters: a symmetric fit exports its diagonal
        // and offsets only (the off-diagonals are in the report's matrix).
        ModelKind::Sym => MagCal::from_fit_symmetric(report.matrix, report.bias)
            .map(|c| AccCal { off: c.off, scale: c.scale }.to_params(0))
            .unwrap_or_default(),
        _ => AccCal::from_fit(report.scale, report.bias).to_params(0),
    };
    let mut outcome = Outcome {
        calibrated: calibrated(&report, &raw),
        points: raw.iter().map(triple).collect(),
        point_norms: norms(&raw),
        indices: found.iter().map(|p| p.index).collect(),
        source,
        warnings,
        mean_norm: None,
        bias_gauss: None,
        residuals_px4: None,
        cost_px4: None,
        px4_params,
        report,
    };
    checks::acc(&mut outcome, &raw, request.g);
    Ok(outcome)
}
