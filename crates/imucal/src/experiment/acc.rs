//! The basic experiment ([`calibrate_acc`]): feature points (logged rows 4–6, detected in
//! a stream, or the input as it is), PX4's calibration undone, the model fitted to `g`.
//!
//! The fields come from their roles ([`FieldChoice`]): the accelerometer's, the logged
//! points', and a gyroscope's for the detector. Raw counts are fitted in counts from the
//! closed-form ellipsoid start (K then in (m/s²)/count, b in counts), and their still
//! periods are found on the stream brought near m/s² by that ellipsoid ([`detect_counts`]).

use std::ops::ControlFlow;

use nalgebra::Vector3;

use crate::capture::{self, DetectorOptions, FeaturePoint, LOGGED_POINT_FIELD};
use crate::experiment::board;
use crate::experiment::checks;
use crate::experiment::fields::{self, FieldChoice};
use crate::experiment::outcome::{
    check_signal, fit_points, point_vectors, triple, ExperimentError, Outcome, SHORTEST_STREAM,
};
use crate::experiment::request::{PointSource, Request};
use crate::fit::ellipsoid::{fit_ellipsoid, Quadric};
use crate::fit::lm::Iteration;
use crate::fit::model::ModelKind;
use crate::fit::Start;
use crate::io::roles;
use crate::lang::Note;
use crate::px4::{self, AccCal, MagCal};
use crate::samples::Samples;

/// The detector's sample rate: the request's, else the timestamps' (median step), else
/// the detector's own.
fn detection_rate(samples: &Samples, request: &Request) -> f64 {
    request.rate_hz.or_else(|| samples.rate_hz()).unwrap_or(request.detector.rate_hz)
}

/// Detection on a stream of raw counts: the stream is first brought near m/s² by the
/// closed-form ellipsoid fitted to all of it (the detector's thresholds are in m/s² and
/// rad/s), the still periods are found there, and their means are mapped back to counts
/// (the map is affine, so a mean maps to a mean).
fn detect_counts(
    acc: &[Vector3<f64>],
    gyro: Option<&[Vector3<f64>]>,
    detector: &DetectorOptions,
) -> Result<capture::Detection, ExperimentError> {
    let Some(e) = fit_ellipsoid(acc, Quadric::General) else {
        return Ok(capture::detect(acc, gyro, detector)?);
    };
    let model = e.model(ModelKind::Sym, detector.g);
    let m = model.matrix();
    let Some(inverse) = m.try_inverse() else {
        return Ok(capture::detect(acc, gyro, detector)?);
    };
    let b = model.bias();
    let mapped: Vec<Vector3<f64>> = acc.iter().map(|x| m * (x + b)).collect();
    let mut d = capture::detect(&mapped, gyro, detector)?;
    for p in &mut d.points {
        p.value = inverse * p.value - b;
    }
    Ok(d)
}

/// The accelerometer's points and where they came from.
fn acc_points(
    samples: &Samples,
    source: PointSource,
    choice: &FieldChoice,
    detector: &DetectorOptions,
    warnings: &mut Vec<Note>,
) -> Result<(Vec<FeaturePoint>, PointSource), ExperimentError> {
    let acc = || samples.vectors(choice.fields);
    let as_is = || -> Vec<FeaturePoint> {
        acc().into_iter().enumerate().map(|(index, value)| FeaturePoint { index, value }).collect()
    };
    let logged = || match choice.points_fields {
        Some(f) if f == LOGGED_POINT_FIELD && !choice.chosen => capture::logged_points(samples),
        Some(f) => capture::nonzero_records(samples, f),
        None => capture::logged_points(samples),
    };
    match source {
        PointSource::AsIs => Ok((as_is(), PointSource::AsIs)),
        PointSource::Logged => {
            let points = logged();
            if points.is_empty() {
                return Err(ExperimentError::NoLoggedPoints);
            }
            Ok((points, PointSource::Logged))
        }
        PointSource::Detect => {
            let gyro = choice.gyro_fields.map(|g| samples.vectors(g));
            let detection = if choice.raw_counts {
                detect_counts(&acc(), gyro.as_deref(), detector)?
            } else {
                capture::detect(&acc(), gyro.as_deref(), detector)?
            };
            warnings.extend(detection.warnings.iter().map(|w| Note::of(w)));
            Ok((detection.points, PointSource::Detect))
        }
        PointSource::Auto => {
            let logged = if choice.points_fields.is_some() { logged() } else { Vec::new() };
            if !logged.is_empty() {
                Ok((logged, PointSource::Logged))
            } else if samples.len() < SHORTEST_STREAM {
                warnings.push(Note::of(&AccNote::PointsAsIs { records: samples.len() }));
                Ok((as_is(), PointSource::AsIs))
            } else {
                acc_points(samples, PointSource::Detect, choice, detector, warnings)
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
    let roles = roles::classify(samples);
    let choice = fields::choose(samples, &roles, request.fields, request.points_fields, false)?;
    let mut warnings = Vec::new();
    let cal = request.cal.acc.unwrap_or_default();
    cal.check_finite()?;
    let detector = DetectorOptions { rate_hz: detection_rate(samples, request), ..request.detector };
    let (found, source) = acc_points(samples, request.points, &choice, &detector, &mut warnings)?;
    let mut raw: Vec<Vector3<f64>> = found.iter().map(|p| p.value).collect();
    px4::try_undo_acc_in_place(&mut raw, &cal, request.undo)?;
    let keep = request.per_point(raw.len());
    let mut options = request.fit_options(request.g, raw.len());
    // Counts are far from the identity's sphere: start from the closed-form ellipsoid.
    if choice.raw_counts && options.init.is_none() {
        options.start = Start::ClosedForm;
    }
    let report = fit_points(&raw, &options, progress)?;
    let px4_params = match report.model {
        // PX4's accelerometer has no ODIAG parameters: a symmetric fit exports its diagonal
        // and offsets only (the off-diagonals are in the report's matrix).
        ModelKind::Sym => MagCal::from_fit_symmetric(report.matrix, report.bias)
            .map(|c| AccCal { off: c.off, scale: c.scale }.to_params(0))
            .unwrap_or_default(),
        _ => AccCal::from_fit(report.scale, report.bias).to_params(0),
    };
    let (calibrated, point_norms) = point_vectors(&report, &raw, keep);
    let mut outcome = Outcome {
        calibrated,
        points: Vec::new(),
        point_norms,
        indices: if keep { found.iter().map(|p| p.index).collect() } else { Vec::new() },
        source,
        fields: choice.clone(),
        warnings,
        mean_norm: None,
        bias_gauss: None,
        residuals_px4: None,
        cost_px4: None,
        px4_params,
        px4_unwritable: None,
        truth: None,
        report,
    };
    checks::acc(&mut outcome, &raw, request.g, choice.raw_counts);
    // In the outcome's layout in the same buffer, as for the magnetometer.
    outcome.points = raw.into_iter().map(|v| triple(&v)).collect();
    board::settle(&mut outcome, false);
    Ok(outcome)
}

crate::messages! {
    /// What the accelerometer's experiment did with the points.
    #[derive(Debug, Clone, PartialEq)]
    enum AccNote about Fit {
        /// A stream too short to detect stillness in: every record is a point.
        PointsAsIs { records: usize } => "experiment.points_as_is",
            en: "{records} records are too few to hold a still period, so each record is taken as a feature point",
            zh: "{records} 条记录不足以包含静止时段，因此每条记录都作为一个特征点",
            params {};
    }
}
