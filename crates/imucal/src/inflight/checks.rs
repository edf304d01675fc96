//! The verdict's checks with their numbers ([module docs](super::calibrate), step 5): the
//! field error, the heading and the inclination before (the log's own calibration) and after,
//! the field's strength, the coverage and the error's correlation with the current.

use nalgebra::Vector3;
use serde::Serialize;
use ts_rs::TS;

use crate::fit::{Level, Verdict};
use crate::inflight::aligned::Aligned;
use crate::inflight::aligned::{angle_difference, magnetic_heading};
use crate::inflight::notes::FlightNote;
use crate::inflight::vector::{Stage, Variant, VectorFit};
use crate::inflight::wmm::EarthField;
use crate::lang::Note;
use nalgebra::Matrix3;

/// Below this coverage (4 of the 80 bins) the flight shows the sensor too few directions to
/// tell its offsets from the field: a log recorded on the ground.
pub const MIN_COVERAGE: f64 = 0.05;

/// The flight's samples prepared for the fits, kept for the per-point output and figures.
#[derive(Debug, Clone)]
pub struct FlightData {
    pub aligned: Aligned,
    /// The mounting the fits use (sensor → body).
    pub mounting: Matrix3<f64>,
    /// The log's own calibration, as `R₀ S₀ (m − o₀)`.
    pub before: (Matrix3<f64>, Matrix3<f64>, Vector3<f64>),
    pub declination_rad: f64,
}

/// The checks of the verdict, with their numbers.
#[derive(Debug, Clone, PartialEq, Serialize, TS)]
pub struct FlightChecks {
    /// The measured field's strength over WMM's (the one-scale fit's `1/k`), when that fit
    /// determines it.
    pub field_ratio: Option<f64>,
    /// The calibrated field's mean inclination minus WMM's (degrees), before and after.
    pub inclination_error_before_deg: f64,
    pub inclination_error_after_deg: f64,
    /// RMS of the compass heading minus the log's yaw (degrees), before and after.
    pub heading_rms_before_deg: f64,
    pub heading_rms_after_deg: f64,
    /// Fraction of the 80 attitude bins with samples.
    pub coverage: f64,
    /// The largest correlation of a field error component (offsets fitted, no
    /// interference term) with the current or throttle.
    pub interference_correlation: Option<f64>,
    /// Weighted RMS field error (gauss) with the log's calibration and with the proposed fit.
    pub rms_before_gauss: f64,
    pub rms_after_gauss: f64,
}

/// Weighted RMS of `‖h − e‖`, the inclination error's mean and the heading error's RMS
/// (degrees) of the body-frame fields `h`.
fn errors(data: &FlightData, field: &EarthField, h: &[Vector3<f64>]) -> (f64, f64, f64) {
    let a = &data.aligned;
    let (mut sq, mut w_sum, mut incl, mut heading) = (0.0, 0.0, 0.0, 0.0);
    for (k, h_k) in h.iter().enumerate() {
        let w = a.weight[k];
        sq += w * (h_k - a.expected[k]).norm_squared();
        w_sum += w;
        let ned = a.attitude[k].transform_vector(h_k);
        incl += ned.z.atan2(ned.xy().norm()).to_degrees() - field.inclination_deg;
        let yaw = a.attitude[k].euler_angles().2;
        let d = angle_difference(magnetic_heading(h_k, &a.attitude[k], data.declination_rad), yaw);
        heading += d * d;
    }
    let n = h.len().max(1) as f64;
    ((sq / w_sum.max(f64::MIN_POSITIVE)).sqrt(), incl / n, (heading / n).sqrt().to_degrees())
}

/// The proposed fit's calibrated body-frame field at every sample.
pub fn calibrated(data: &FlightData, fit: &VectorFit) -> Vec<Vector3<f64>> {
    let (b, m, c) = fit.variant.unpack(&fit.params);
    let a = &data.aligned;
    (0..a.raw.len())
        .map(|k| {
            let u = a.interference.get(k).copied().unwrap_or(0.0);
            data.mounting * (m * (a.raw[k] + b - c * u))
        })
        .collect()
}

/// What the log's own calibration gave at every sample.
pub fn before(data: &FlightData) -> Vec<Vector3<f64>> {
    let (r0, s0, o0) = data.before;
    data.aligned.raw.iter().map(|m| r0 * (s0 * (m - o0))).collect()
}

/// Pearson's correlation of `a` and `b`.
fn correlation(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len().min(b.len()) as f64;
    let (ma, mb) = (a.iter().sum::<f64>() / n, b.iter().sum::<f64>() / n);
    let (mut sab, mut saa, mut sbb) = (0.0, 0.0, 0.0);
    for (x, y) in a.iter().zip(b) {
        sab += (x - ma) * (y - mb);
        saa += (x - ma) * (x - ma);
        sbb += (y - mb) * (y - mb);
    }
    sab / (saa * sbb).sqrt().max(f64::MIN_POSITIVE)
}

/// The verdict's numbers for the fit `shown` ([the steps](super::calibrate), step 5).
pub(super) fn checks(
    data: &FlightData,
    field: &EarthField,
    fits: &[VectorFit],
    shown: usize,
) -> FlightChecks {
    let (rms_before, incl_before, heading_before) = errors(data, field, &before(data));
    let (rms_after, incl_after, heading_after) = errors(data, field, &calibrated(data, &fits[shown]));
    let scale_fit = fits.iter().find(|f| f.variant == Variant { stage: Stage::Scale, interference: false });
    let field_ratio = scale_fit.filter(|f| f.undetermined.is_empty()).map(|f| 1.0 / f.params[3]);
    let interference_correlation = (!data.aligned.interference.is_empty()).then(|| {
        let offsets = &fits[0];
        let h = calibrated(data, offsets);
        (0..3)
            .map(|i| {
                let error: Vec<f64> = (0..h.len()).map(|k| h[k][i] - data.aligned.expected[k][i]).collect();
                correlation(&error, &data.aligned.interference).abs()
            })
            .fold(0.0, f64::max)
    });
    FlightChecks {
        field_ratio,
        inclination_error_before_deg: incl_before,
        inclination_error_after_deg: incl_after,
        heading_rms_before_deg: heading_before,
        heading_rms_after_deg: heading_after,
        coverage: data.aligned.coverage,
        interference_correlation,
        rms_before_gauss: rms_before,
        rms_after_gauss: rms_after,
    }
}

/// Pass, warn or fail, the first reason that applies.
pub(super) fn verdict(
    checks: &FlightChecks,
    fits: &[VectorFit],
    proposed: Option<usize>,
    intensity: f64,
) -> Verdict {
    let fail = |n: FlightNote| Verdict { level: Level::Fail, reason: Note::of(&n) };
    let warn = |n: FlightNote| Verdict { level: Level::Warn, reason: Note::of(&n) };
    if proposed.is_none() {
        let mut names: Vec<String> = fits.iter().flat_map(|f| f.undetermined.clone()).collect();
        names.sort();
        names.dedup();
        return fail(FlightNote::Undetermined { parameters: names.join(", ") });
    }
    if checks.coverage < MIN_COVERAGE {
        return fail(FlightNote::NoCoverage { percent: 100.0 * checks.coverage });
    }
    if let Some(ratio) = checks.field_ratio.filter(|r| !(1.0 / 1.5..=1.5).contains(r)) {
        return fail(FlightNote::FieldStrength { ratio });
    }
    let rms_percent = 100.0 * checks.rms_after_gauss / intensity;
    if rms_percent > 15.0 {
        return fail(FlightNote::PoorFit { rms_percent });
    }
    if checks.coverage < 0.3 {
        return warn(FlightNote::LowCoverage { percent: 100.0 * checks.coverage });
    }
    if checks.heading_rms_after_deg > 10.0 {
        return warn(FlightNote::HeadingError { after_deg: checks.heading_rms_after_deg });
    }
    if rms_percent > 5.0 {
        return warn(FlightNote::PoorFit { rms_percent });
    }
    Verdict {
        level: Level::Pass,
        reason: Note::of(&FlightNote::Pass {
            rms_mgauss: 1000.0 * checks.rms_after_gauss,
            heading_deg: checks.heading_rms_after_deg,
        }),
    }
}
