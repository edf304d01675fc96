//! The design experiment ([`calibrate_mag`]): undo, normalise by the mean norm, fit to 1;
//! the bias in normalised units and in gauss, and PX4's own calibration for comparison.

use std::ops::ControlFlow;

use nalgebra::Vector3;

use crate::experiment::board;
use crate::experiment::checks;
use crate::experiment::fields;
use crate::experiment::outcome::{check_signal, fit_points, point_vectors, triple, ExperimentError, Outcome};
use crate::experiment::request::{PointSource, Request};
use crate::fit::lm::Iteration;
use crate::fit::model::ModelKind;
use crate::io::roles;
use crate::par;
use crate::px4::{self, MagCal};
use crate::samples::Samples;

/// The design experiment: undo, normalise by the mean norm, fit to 1.
pub fn calibrate_mag(
    samples: &Samples,
    request: &Request,
    progress: &mut dyn FnMut(&Iteration) -> ControlFlow<()>,
) -> Result<Outcome, ExperimentError> {
    let roles = roles::classify(samples);
    let choice = fields::choose(samples, &roles, request.fields, None, true)?;
    check_signal(samples)?;
    let cal = request.cal.mag.unwrap_or_default();
    cal.check_finite()?;
    // Read out of the table already undone, on every core, then normalised in the same
    // buffer: a 1e6-sample log's vectors are 24 MB, and each new buffer costs its page faults.
    let undo = px4::MagUndo::new(&cal, request.undo)?;
    let f = choice.fields;
    let mut normalised = par::map_records(&samples.values, samples.fields, |r| match r.get(f..f + 3) {
        Some(&[x, y, z]) => undo.apply(&Vector3::new(x, y, z)),
        _ => Vector3::repeat(f64::NAN),
    });
    let mean_norm = checks::mean_norm(&normalised);
    let unit = if mean_norm.is_finite() && mean_norm > 0.0 { mean_norm } else { 1.0 };
    par::update(&mut normalised, |v| v / unit);
    let keep = request.per_point(normalised.len());
    let report = fit_points(&normalised, &request.fit_options(1.0, normalised.len()), progress)?;
    // PX4's own calibration is the log as recorded: its residuals come from the samples.
    let px4_residual = |r: &[f64]| match r.get(f..f + 3) {
        Some(&[x, y, z]) => Vector3::new(x, y, z).norm() / unit - 1.0,
        _ => f64::NAN,
    };
    let cost_px4 = par::by_records(&samples.values, samples.fields, |values| {
        values.chunks_exact(samples.fields.max(1)).map(|r| px4_residual(r).powi(2)).sum::<f64>()
    })
    .iter()
    .sum();
    let residuals_px4 =
        Some(if keep { par::map_records(&samples.values, samples.fields, px4_residual) } else { Vec::new() });
    let bias_gauss = report.bias.map(|b| b * unit);
    let px4_params = match report.model {
        // h = S (x/m + b) = (S/m)(x + m b): in gauss the matrix is S/m and the offset −m b;
        // PX4 keeps the field's size, so the matrix is exported as S (unit gain on ‖B‖ = m).
        ModelKind::Sym => {
            MagCal::from_fit_symmetric(report.matrix, bias_gauss).map(|c| c.to_params(0)).unwrap_or_default()
        }
        _ => MagCal::from_fit(report.scale, bias_gauss).to_params(0),
    };
    let (calibrated, point_norms) = point_vectors(&report, &normalised, keep);
    let mut outcome = Outcome {
        calibrated,
        points: Vec::new(),
        point_norms,
        indices: if keep { (0..normalised.len()).collect() } else { Vec::new() },
        source: PointSource::AsIs,
        warnings: Vec::new(),
        fields: choice,
        mean_norm: Some(mean_norm),
        bias_gauss: Some(bias_gauss),
        residuals_px4,
        cost_px4: Some(cost_px4),
        px4_params,
        px4_unwritable: None,
        truth: None,
        report,
    };
    checks::mag(&mut outcome, &normalised, mean_norm);
    // The fitted points in the outcome's layout, in their own buffer (collecting a Vec's
    // items into one of the same size reuses it): no copy of a 24 MB vector per 1e6 samples.
    outcome.points = normalised.into_iter().map(|v| triple(&v)).collect();
    board::settle(&mut outcome, true);
    Ok(outcome)
}
