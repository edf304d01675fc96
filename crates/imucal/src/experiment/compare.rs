//! The analysis experiment: the same points fitted to g = 9.8 and g = 1 ([`compare_g`]), and
//! the attitude of a slow-rotation recording under a fitted model ([`attitude`]), for both
//! fits ([`compare_attitude`]).

use nalgebra::Vector3;
use std::ops::ControlFlow;
use ts_rs::TS;

use serde::Serialize;

use crate::attitude::{self as att, BiasSign};
use crate::experiment::acc::calibrate_acc;
use crate::experiment::outcome::{vectors, ExperimentError, Outcome};
use crate::experiment::request::Request;
use crate::fit::model::ErrorModel;
use crate::samples::Samples;

/// The analysis experiment's two fits side by side.
#[derive(Debug, Clone, Serialize, TS)]
pub struct Comparison {
    pub g98: Outcome,
    pub g1: Outcome,
    /// K(g = 9.8) / K(g = 1), per axis: 9.8 in theory.
    pub scale_ratio: [f64; 3],
    /// b(g = 9.8) − b(g = 1): zero in theory.
    pub bias_difference: [f64; 3],
    /// Both fits applied to an attitude recording, when one was given ([`compare_attitude`]).
    pub attitude: Option<AttitudeComparison>,
}

/// The analysis experiment: the same points with g = 9.8 and g = 1.
pub fn compare_g(samples: &Samples, request: &Request) -> Result<Comparison, ExperimentError> {
    let go = |g: f64| {
        calibrate_acc(samples, &Request { g, ..request.clone() }, &mut |_| ControlFlow::Continue(()))
    };
    let g98 = go(9.8)?;
    let g1 = go(1.0)?;
    let scale_ratio = [0, 1, 2].map(|i| g98.report.scale[i] / g1.report.scale[i]);
    let bias_difference = [0, 1, 2].map(|i| g98.report.bias[i] - g1.report.bias[i]);
    Ok(Comparison { g98, g1, scale_ratio, bias_difference, attitude: None })
}

/// Pitch and roll (radians) of the records of a recording under a fitted model.
#[derive(Debug, Clone, Serialize, TS)]
pub struct AttitudeSeries {
    /// Record number in the input of each value (0-based): the x axis of a figure.
    #[ts(type = "Float64Array")]
    pub index: Vec<usize>,
    /// Records in the input (the last `index` is below it).
    pub records: usize,
    /// θ per value of `index`, radians.
    #[ts(type = "Float64Array")]
    pub pitch: Vec<f64>,
    /// φ per value of `index`, radians.
    #[ts(type = "Float64Array")]
    pub roll: Vec<f64>,
    /// Records (of all, not only those shown) whose vector was zero or whose arcsine
    /// argument had to be clamped.
    pub flagged: usize,
}

/// Every `step`-th record for at most `max` records (all when `None`).
fn thinned(n: usize, max: Option<usize>) -> Vec<usize> {
    let step = max.map_or(1, |m| n.div_ceil(m.max(1)).max(1));
    (0..n).step_by(step).collect()
}

fn series(angles: &[att::Attitude], index: Vec<usize>) -> AttitudeSeries {
    AttitudeSeries {
        pitch: index.iter().map(|&k| angles[k].pitch).collect(),
        roll: index.iter().map(|&k| angles[k].roll).collect(),
        records: angles.len(),
        flagged: angles.iter().filter(|a| a.status != att::AttitudeStatus::Ok).count(),
        index,
    }
}

/// The analysis experiment's attitude curves: `model` (what was fitted, matrix and bias)
/// applied to every record with `sign`; at most `max_points` records are returned (every
/// k-th, with its record number in `index`).
pub fn attitude(
    samples: &Samples,
    model: &ErrorModel,
    sign: BiasSign,
    max_points: Option<usize>,
) -> Result<AttitudeSeries, ExperimentError> {
    let angles = att::attitude(&vectors(samples)?, model, sign);
    Ok(series(&angles, thinned(angles.len(), max_points)))
}

/// The attitude of record `k` (0-based) alone, as [`attitude`] gives it for that record;
/// `None` past the end.
pub fn attitude_of_record(
    samples: &Samples,
    model: &ErrorModel,
    sign: BiasSign,
    k: usize,
) -> Result<Option<att::Attitude>, ExperimentError> {
    if samples.fields < 3 {
        return Err(ExperimentError::TooFewFields { fields: samples.fields });
    }
    let x = samples.record(k).map(|r| Vector3::new(r[0], r[1], r[2]));
    Ok(x.and_then(|x| att::attitude(&[x], model, sign).first().copied()))
}

/// The g = 9.8 and g = 1 fits applied to one attitude recording.
#[derive(Debug, Clone, Serialize, TS)]
pub struct AttitudeComparison {
    /// Under the g = 9.8 fit.
    pub g98: AttitudeSeries,
    /// Under the g = 1 fit (the same `index`).
    pub g1: AttitudeSeries,
    /// max |θ(9.8) − θ(1)| over every record, degrees: ≈ 0, the angles use only directions.
    pub max_pitch_difference_deg: f64,
    /// max |φ(9.8) − φ(1)| over every record, degrees.
    pub max_roll_difference_deg: f64,
}

/// Applies both fits of `comparison` to the recording `samples` (module docs).
pub fn compare_attitude(
    comparison: &Comparison,
    samples: &Samples,
    sign: BiasSign,
    max_points: Option<usize>,
) -> Result<AttitudeComparison, ExperimentError> {
    let x = vectors(samples)?;
    let a = att::attitude(&x, &comparison.g98.report.error_model(), sign);
    let b = att::attitude(&x, &comparison.g1.report.error_model(), sign);
    let worst = |f: fn(&att::Attitude) -> f64| {
        a.iter().zip(&b).map(|(p, q)| (f(p) - f(q)).abs()).fold(0.0, f64::max).to_degrees()
    };
    let index = thinned(a.len(), max_points);
    Ok(AttitudeComparison {
        max_pitch_difference_deg: worst(|v| v.pitch),
        max_roll_difference_deg: worst(|v| v.roll),
        g98: series(&a, index.clone()),
        g1: series(&b, index),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    #[test]
    fn one_records_attitude_is_the_series_value() {
        let simulated = crate::simulate::simulate_acc(3, &crate::simulate::AccSimOptions::default()).unwrap();
        let samples = &simulated.samples;
        let comparison = compare_g(samples, &Request::default()).unwrap();
        let model = comparison.g98.report.error_model();
        let series = compare_attitude(&comparison, samples, BiasSign::Fit, None).unwrap().g98;
        for k in [0, 6250, 7250, samples.len() - 1] {
            let one = attitude_of_record(samples, &model, BiasSign::Fit, k).unwrap().unwrap();
            assert_eq!(
                (one.pitch.to_bits(), one.roll.to_bits()),
                (series.pitch[k].to_bits(), series.roll[k].to_bits())
            );
        }
        assert_eq!(attitude_of_record(samples, &model, BiasSign::Fit, samples.len()).unwrap(), None);
    }
}
