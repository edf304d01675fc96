//! ArduPilot's calibration parameters for a fit, beside PX4's ([`crate::px4`]), and
//! ArduPilot's own corrections, to check them.
//!
//! ArduPilot corrects (AP_InertialSensor_Backend, AP_Compass_Backend.cpp `correct_field`):
//!
//! ```text
//! accelerometer:  corrected = (raw − INS_ACCOFFS) ∘ INS_ACCSCAL                 (m/s²)
//! gyroscope:      corrected = raw − INS_GYROFFS                                (rad/s)
//! compass:        corrected = M · s · (raw + COMPASS_OFS)                      (milligauss)
//!                 M = [ DIA_X  ODI_X  ODI_Y ]
//!                     [ ODI_X  DIA_Y  ODI_Z ]     (DIA all zero: taken as 1, 1, 1)
//!                     [ ODI_Y  ODI_Z  DIA_Z ]
//!                 s = COMPASS_SCALE when within [1/1.5, 1.5], else 1
//! ```
//!
//! (motor compensation, `COMPASS_MOT*`, comes after and is not part of a calibration). So
//! from PX4's parameters of the same fit: `INS_ACCOFFS = CAL_ACC0_*OFF` (the same sign, m/s²),
//! `INS_ACCSCAL = CAL_ACC0_*SCALE`; `INS_GYROFFS = CAL_GYRO0_*OFF` (both subtracted, rad/s,
//! `_rotate_and_correct_gyro`); `COMPASS_OFS = −1000 · CAL_MAG0_*OFF` (the opposite sign,
//! milligauss), `COMPASS_DIA = CAL_MAG0_*SCALE`, `COMPASS_ODI = CAL_MAG0_*ODIAG`, with
//! `COMPASS_SCALE` 1. Instance 0's names (`INS_ACC2OFFS_X`, `COMPASS_OFS2_X` are the second's).

use std::collections::BTreeMap;

use nalgebra::{Matrix3, Vector3};

/// ArduPilot's scale-factor limit (`COMPASS_MAX_SCALE_FACTOR`; the lower is its inverse).
const MAX_SCALE_FACTOR: f64 = 1.5;

/// ArduPilot's parameters for a fit whose PX4 parameters are `px4` (`CAL_ACC0_*` or
/// `CAL_MAG0_*`, as the experiments give them), in the order of PX4's.
pub fn from_px4(px4: &[(String, f64)]) -> Vec<(String, f64)> {
    let mut out = Vec::new();
    for (name, v) in px4 {
        if let Some(axis) = name.strip_prefix("CAL_GYRO0_").and_then(|rest| rest.strip_suffix("OFF")) {
            out.push((format!("INS_GYROFFS_{axis}"), *v));
            continue;
        }
        let (axis, kind) = match name.strip_prefix("CAL_ACC0_").or_else(|| name.strip_prefix("CAL_MAG0_")) {
            Some(rest) if !rest.is_empty() => rest.split_at(1),
            _ => continue,
        };
        let acc = name.starts_with("CAL_ACC0_");
        let mapped = match (acc, kind) {
            (true, "OFF") => (format!("INS_ACCOFFS_{axis}"), *v),
            (true, "SCALE") => (format!("INS_ACCSCAL_{axis}"), *v),
            (false, "OFF") => (format!("COMPASS_OFS_{axis}"), -1000.0 * v),
            (false, "SCALE") => (format!("COMPASS_DIA_{axis}"), *v),
            (false, "ODIAG") => (format!("COMPASS_ODI_{axis}"), *v),
            _ => continue,
        };
        out.push(mapped);
    }
    if out.iter().any(|(n, _)| n.starts_with("COMPASS_")) {
        out.push(("COMPASS_SCALE".to_string(), 1.0));
    }
    out
}

fn triple(p: &BTreeMap<String, f64>, prefix: &str, default: f64) -> Vector3<f64> {
    let get = |a: &str| p.get(&format!("{prefix}{a}")).copied().unwrap_or(default);
    Vector3::new(get("X"), get("Y"), get("Z"))
}

/// ArduPilot's accelerometer correction of `raw` (m/s²) with `INS_ACCOFFS_*`, `INS_ACCSCAL_*`.
pub fn correct_accel(raw: &Vector3<f64>, p: &BTreeMap<String, f64>) -> Vector3<f64> {
    (raw - triple(p, "INS_ACCOFFS_", 0.0)).component_mul(&triple(p, "INS_ACCSCAL_", 1.0))
}

/// ArduPilot's `correct_field` of `raw` (milligauss) with `COMPASS_OFS_*`, `COMPASS_DIA_*`,
/// `COMPASS_ODI_*` and `COMPASS_SCALE`, without motor compensation.
pub fn correct_field(raw: &Vector3<f64>, p: &BTreeMap<String, f64>) -> Vector3<f64> {
    let mut dia = triple(p, "COMPASS_DIA_", 0.0);
    if dia == Vector3::zeros() {
        dia = Vector3::new(1.0, 1.0, 1.0);
    }
    let odi = triple(p, "COMPASS_ODI_", 0.0);
    let mut mag = raw + triple(p, "COMPASS_OFS_", 0.0);
    let s = p.get("COMPASS_SCALE").copied().unwrap_or(0.0);
    if (1.0 / MAX_SCALE_FACTOR..=MAX_SCALE_FACTOR).contains(&s) {
        mag *= s;
    }
    let m = Matrix3::new(dia.x, odi.x, odi.y, odi.x, dia.y, odi.z, odi.y, odi.z, dia.z);
    m * mag
}

/// The parameters as a Mission Planner / MAVProxy parameter file: `NAME,VALUE` lines.
pub fn param_file(params: &[(String, f64)]) -> String {
    params.iter().map(|(n, v)| format!("{n},{v}\n")).collect()
}
