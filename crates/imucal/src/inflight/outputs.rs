//! The board's parameters for a fit: PX4's `CAL_MAGn_*` as `Correct()` applies them and
//! ArduPilot's `COMPASS_*` as `rotate_field` and `correct_field` do.

use std::collections::BTreeMap;

use serde::Serialize;
use ts_rs::TS;

use crate::inflight::rotation::Mounting;
use crate::inflight::source::ardupilot_suffix;
use crate::inflight::vector::VectorFit;
use crate::io::flight::FlightSeries;

/// One fit's parameters for both autopilots.
#[derive(Debug, Clone, PartialEq, Serialize, TS)]
pub struct FitParams {
    pub px4: Vec<(String, f64)>,
    pub ardupilot: Vec<(String, f64)>,
}

/// PX4's and ArduPilot's parameters for `fit` under `mounting`; no rotation for an
/// internal magnetometer, which follows the board's.
pub(super) fn board_params(
    series: &FlightSeries,
    fit: &VectorFit,
    mounting: &Mounting,
    internal: bool,
    unit: Option<&str>,
) -> FitParams {
    let (b, m, c) = fit.variant.unpack(&fit.params);
    let r = mounting.matrix();
    let mag = &series.mag;
    let n = mag.calibration_instance.unwrap_or(mag.instance);
    let axes = ["X", "Y", "Z"];
    let mut px4 = Vec::new();
    for (i, a) in axes.iter().enumerate() {
        px4.push((format!("CAL_MAG{n}_{a}OFF"), -b[i]));
    }
    for (i, a) in axes.iter().enumerate() {
        px4.push((format!("CAL_MAG{n}_{a}SCALE"), m[(i, i)]));
    }
    for (a, (i, j)) in axes.iter().zip([(0, 1), (0, 2), (1, 2)]) {
        px4.push((format!("CAL_MAG{n}_{a}ODIAG"), m[(i, j)]));
    }
    if !internal {
        px4.push((format!("CAL_MAG{n}_ROT"), f64::from(mounting.id)));
    }
    // PX4 adds COMP × power to the raw field, the power in kA (current) or 0–1 (throttle).
    let (comp_type, per_unit) = match unit {
        Some("A") if fit.variant.interference => (2.0, 1000.0),
        Some(_) if fit.variant.interference => (1.0, 1.0),
        _ => (0.0, 1.0),
    };
    px4.push(("CAL_MAG_COMP_TYP".into(), comp_type));
    for (i, a) in axes.iter().enumerate() {
        px4.push((format!("CAL_MAG{n}_{a}COMP"), -c[i] * per_unit));
    }
    // ArduPilot: M_a (R m + OFS) + MOT u, in milligauss, with M_a = R M Rᵀ.
    let s = ardupilot_suffix(mag.instance);
    let ma = r * m * r.transpose();
    let ofs = r * b * 1000.0;
    let mot = -(r * m * c) * 1000.0;
    let scale = ma.trace() / 3.0;
    let mut ap = Vec::new();
    for (i, a) in axes.iter().enumerate() {
        ap.push((format!("COMPASS_OFS{s}_{a}"), ofs[i]));
    }
    ap.push((format!("COMPASS_SCALE{s}"), scale));
    for (i, a) in axes.iter().enumerate() {
        ap.push((format!("COMPASS_DIA{s}_{a}"), ma[(i, i)] / scale));
    }
    for (a, (i, j)) in axes.iter().zip([(0, 1), (0, 2), (1, 2)]) {
        ap.push((format!("COMPASS_ODI{s}_{a}"), ma[(i, j)] / scale));
    }
    for (i, a) in axes.iter().enumerate() {
        ap.push((format!("COMPASS_MOT{s}_{a}"), mot[i]));
    }
    ap.push(("COMPASS_MOTCT".into(), comp_type));
    if !internal {
        ap.push((format!("COMPASS_ORIENT{s}"), f64::from(mounting.id)));
    }
    FitParams { px4, ardupilot: ap }
}

/// The parameters of `names` in `params`, for a test or a caller that applies them.
pub fn param_map(params: &[(String, f64)]) -> BTreeMap<String, f64> {
    params.iter().cloned().collect()
}
