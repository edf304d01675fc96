//! The design experiment ([`calibrate_mag`]): undo, normalise by the mean norm, fit to 1;
//! the bias in normalised units and in gauss, and PX4's own calibration for comparison.

use std::collections::BTreeMap;
use std::ops::ControlFlow;

use crate::experiment::board;
use crate::experiment::checks;
use crate::experiment::fields;
use crate::experiment::outcome::{
    calibrated, check_signal, fit_points, norms, triple, ExperimentError, Outcome,
};
use crate::experiment::request::{PointSource, Request};
use crate::fit::lm::Iteration;
use crate::fit::model::ModelKind;
use crate::fit::{self};
use crate::io::roles;
use crate::px4::{self, MagCal, Px4Error};
use crate::samples::Samples;

fn mag_cal(cal: &BTreeMap<String, f64>) -> Result<MagCal, Px4Error> {
    match MagCal::from_params(cal, 0) {
        Err(Px4Error::NoParameters { .. }) => Ok(MagCal::default()),
        other => other,
    }
}

/// The design experiment: undo, normalise by the mean norm, fit to 1.
pub fn calibrate_mag(
    samples: &Samples,
    request: &Request,
    progress: &mut dyn FnMut(&Iteration) -> ControlFlow<()>,
) -> Result<Outcome, ExperimentError> {
    let roles = roles::classify(samples);
    let choice = fields::choose(samples, &roles, request.fields, None, true)?;
    let logged = samples.vectors(choice.fields);
    check_signal(samples)?;
    let cal = mag_cal(&request.cal)?;
    let raw = px4::undo_mag(&logged, &cal, request.undo)?;
    let (sum, count) =
        raw.iter().map(|v| v.norm()).filter(|n| n.is_finite()).fold((0.0, 0), |(s, c), n| (s + n, c + 1));
    let mean_norm = if count == 0 { f64::NAN } else { sum / count as f64 };
    let unit = if mean_norm.is_finite() && mean_norm > 0.0 { mean_norm } else { 1.0 };
    // In place: a 1e6-sample log's vectors are 24 MB, and a new buffer costs its page faults.
    let mut normalised = raw;
    for v in &mut normalised {
        *v /= unit;
    }
    let report = fit_points(&normalised, &request.fit_options(1.0), progress)?;
    let residuals_px4 = fit::map_points(&logged, |v| (v / unit).norm() - 1.0);
    let cost_px4 = residuals_px4.iter().map(|r| r * r).sum();
    let bias_gauss = report.bias.map(|b| b * unit);
    let px4_params = match report.model {
        // h = S (x/m + b) = (S/m)(x + m b): in gauss the matrix is S/m and the offset −m b;
        // PX4 keeps the field's size, so the matrix is exported as S (unit gain on ‖B‖ = m).
        ModelKind::Sym => {
            MagCal::from_fit_symmetric(report.matrix, bias_gauss).map(|c| c.to_params(0)).unwrap_or_default()
        }
        _ => MagCal::from_fit(report.scale, bias_gauss).to_params(0),
    };
    let mut outcome = Outcome {
        calibrated: calibrated(&report, &normalised),
        points: Vec::new(),
        point_norms: norms(&normalised),
        indices: (0..normalised.len()).collect(),
        source: PointSource::AsIs,
        warnings: Vec::new(),
        fields: choice,
        mean_norm: Some(mean_norm),
        bias_gauss: Some(bias_gauss),
        residuals_px4: Some(residuals_px4),
        cost_px4: Some(cost_px4),
        px4_params,
        px4_unwritable: None,
        report,
    };
    checks::mag(&mut outcome, &normalised, mean_norm);
    // The fitted points in the outcome's layout, in their own buffer (collecting a Vec's
    // items into one of the same size reuses it): no copy of a 24 MB vector per 1e6 samples.
    outcome.points = normalised.into_iter().map(|v| triple(&v)).collect();
    outcome.px4_unwritable = board::unwritable(&outcome, true);
    Ok(outcome)
}
