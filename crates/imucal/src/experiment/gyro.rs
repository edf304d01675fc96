//! The whole IMU from one continuous recording of still poses and turns between them:
//! imu_tk's procedure ([`crate::capture::still_intervals`], [`crate::fit::gyro`]).
//!
//! 1. For each threshold multiple 2, 3, …, 10 of the initial still period's variance, the
//!    still intervals; of those with at least [`GyroRequest::interval_samples`] records, the
//!    first that many are the accelerometer's points, fitted to `g` (the course's
//!    `‖T K (x + b)‖ = g`, by default with imu_tk's triangular `T`, the `tri` model). The multiple whose fit costs least is kept (imu_tk's rule), among
//!    those with at least [`MIN_TURNS`] + 1 intervals.
//! 2. The gravity direction of each kept interval is the mean of its calibrated samples.
//! 3. The gyroscope's bias is `−mean x` over all still records; the turns between
//!    consecutive intervals are fitted ([`fit_gyro`]).

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};
use ts_rs::TS;

use crate::capture::{initial_variance_norm, still_intervals, StillInterval, StillRule};
use crate::experiment::gyro_checks;
use crate::fit::gyro::{fit_gyro, GyroError, GyroFit, GyroTurn, MIN_TURNS};
use crate::fit::lm::LmOptions;
use crate::fit::model::ModelKind;
use crate::fit::{fit, FitOptions, FitReport, Start};
use crate::io::roles::{self, Role};
use crate::lang::Note;
use crate::samples::Samples;

/// How the whole IMU is calibrated.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, TS)]
#[serde(default)]
pub struct GyroRequest {
    /// Target norm of the accelerometer (m/s²).
    pub g: f64,
    /// The accelerometer's model: tri by default, imu_tk's, whose misalignments also turn
    /// the gravity directions the gyroscope is fitted to.
    pub model: ModelKind,
    pub still: StillRule,
    /// Threshold multiples tried (imu_tk: 2 to 10).
    pub multiples: Vec<f64>,
    /// Records of each interval fitted as the accelerometer's points (imu_tk: 100); shorter
    /// intervals are left out.
    pub interval_samples: usize,
    /// Also fit a correction of the still bias.
    pub fit_bias: bool,
}

impl Default for GyroRequest {
    fn default() -> Self {
        GyroRequest {
            g: 9.80665,
            model: ModelKind::Tri,
            still: StillRule::default(),
            multiples: (2..=10).map(f64::from).collect(),
            interval_samples: 100,
            fit_bias: false,
        }
    }
}

/// The whole IMU's calibration.
#[derive(Debug, Clone, PartialEq, Serialize, TS)]
pub struct GyroOutcome {
    /// The threshold multiple kept, and the still intervals it gave (those used: long enough).
    pub multiple: f64,
    pub intervals: Vec<StillInterval>,
    /// The accelerometer's fit on the intervals' first records.
    pub acc: FitReport,
    pub gyro: GyroFit,
    /// PX4 stores the gyroscope's offsets only (`CAL_GYRO0_{X,Y,Z}OFF`, rad/s, subtracted):
    /// `−b` in rad/s ([`gyro_checks`](super::gyro_checks)). Its scale and misalignment are
    /// for the report.
    pub px4_params: Vec<(String, f64)>,
    /// ArduPilot's `INS_GYROFFS_{X,Y,Z}` (rad/s, subtracted): the same offsets.
    pub ardupilot_params: Vec<(String, f64)>,
    /// The rates' unit when not rad/s, saturated turns, turns too fast for the rate.
    pub notes: Vec<Note>,
}

/// [`calibrate_imu`] on tables: the accelerometer's and the gyroscope's (one record each at
/// the same times), or one table whose fields 1–3 are the accelerometer and 4–6 the
/// gyroscope (the course's 9-field log, a HIGHRES_IMU capture); the rate is `rate_hz`, else
/// the timestamps'.
pub fn calibrate_imu_tables(
    acc: &Samples,
    gyro: Option<&Samples>,
    rate_hz: Option<f64>,
    request: &GyroRequest,
) -> Result<GyroOutcome, GyroError> {
    calibrate_imu_tables_with(acc, gyro, rate_hz, request, Directions::Calibrated)
}

/// How the gravity direction of each still interval is read.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Directions {
    /// Through the accelerometer's fit, `T K (x + b)`: the procedure.
    Calibrated,
    /// From the raw readings, the accelerometer's fit skipped for them (still used to choose
    /// the intervals): the mistake an exercise names.
    Raw,
}

/// [`calibrate_imu_tables`] with the gravity directions read as `directions` says.
pub(crate) fn calibrate_imu_tables_with(
    acc: &Samples,
    gyro: Option<&Samples>,
    rate_hz: Option<f64>,
    request: &GyroRequest,
    directions: Directions,
) -> Result<GyroOutcome, GyroError> {
    let v = imu_vectors(acc, gyro, rate_hz)?;
    calibrate_imu_with(&v.acc, &v.gyro, v.rate_hz, request, directions)
}

/// The accelerometer's and the gyroscope's vectors of tables (as [`calibrate_imu_tables`]
/// takes them) and their rate.
pub(crate) fn imu_vectors(
    acc: &Samples,
    gyro: Option<&Samples>,
    rate_hz: Option<f64>,
) -> Result<ImuVectors, GyroError> {
    let (acc_v, gyro_v) = match gyro {
        Some(g) => (acc.vectors(0), g.vectors(0)),
        None if acc.fields >= 6 => {
            other_sensor(acc)?;
            (acc.vectors(0), acc.vectors(3))
        }
        None => return Err(GyroError::NoGyroscope { fields: acc.fields }),
    };
    if gyro_v.is_empty() {
        return Err(GyroError::NoGyroscope { fields: gyro.map_or(acc.fields, |g| g.fields) });
    }
    let rate = rate_hz.or_else(|| acc.rate_hz()).ok_or(GyroError::NoRate)?;
    Ok(ImuVectors { acc: acc_v, gyro: gyro_v, rate_hz: rate })
}

/// Refuses a one-table session whose fields 4–6 are, by their statistics
/// ([`roles::classify_vector`]), another sensor: the course's accelerometer log keeps its
/// feature points there.
fn other_sensor(table: &Samples) -> Result<(), GyroError> {
    let names = match roles::classify_vector(table, 3).map(|r| r.role) {
        Some(Role::LoggedPoints) => ("logged feature points", "记录的特征点"),
        Some(Role::Accelerometer) => ("an accelerometer (norm ≈ g)", "加速度计（模长约为 g）"),
        Some(Role::Magnetometer) => ("a magnetometer (norm 0.15–0.95)", "磁力计（模长 0.15–0.95）"),
        _ => return Ok(()),
    };
    Err(GyroError::NotGyroscope { what: names.0, what_zh: names.1 })
}

/// A session's vectors, one record each, and their rate.
pub(crate) struct ImuVectors {
    pub acc: Vec<Vector3<f64>>,
    pub gyro: Vec<Vector3<f64>>,
    pub rate_hz: f64,
}

/// The whole IMU from synchronous accelerometer and gyroscope records at `rate_hz`.
pub fn calibrate_imu(
    acc: &[Vector3<f64>],
    gyro: &[Vector3<f64>],
    rate_hz: f64,
    request: &GyroRequest,
) -> Result<GyroOutcome, GyroError> {
    calibrate_imu_with(acc, gyro, rate_hz, request, Directions::Calibrated)
}

fn calibrate_imu_with(
    acc: &[Vector3<f64>],
    gyro: &[Vector3<f64>],
    rate_hz: f64,
    request: &GyroRequest,
    directions: Directions,
) -> Result<GyroOutcome, GyroError> {
    let records = acc.len().min(gyro.len());
    let (acc, gyro) = (&acc[..records], &gyro[..records]);
    let scale = initial_variance_norm(acc, rate_hz, &request.still);
    let best = request
        .multiples
        .iter()
        .filter_map(|&multiple| {
            let intervals: Vec<StillInterval> = still_intervals(acc, multiple * scale, &request.still)
                .into_iter()
                .filter(|i| i.len() >= request.interval_samples)
                .collect();
            if intervals.len() < MIN_TURNS + 1 {
                return None;
            }
            let points: Vec<Vector3<f64>> = intervals
                .iter()
                .flat_map(|i| acc[i.start..i.start + request.interval_samples].iter().copied())
                .collect();
            let options = FitOptions {
                model: request.model,
                target: request.g,
                start: Start::ClosedForm,
                per_point: false,
                ..FitOptions::default()
            };
            fit(&points, &options).ok().map(|report| (multiple, intervals, report))
        })
        .min_by(|a, b| a.2.cost_after.total_cmp(&b.2.cost_after));
    let Some((multiple, intervals, acc_fit)) = best else {
        let found =
            request.multiples.iter().map(|m| still_intervals(acc, m * scale, &request.still).len()).max();
        return Err(GyroError::TooFewTurns {
            turns: found.unwrap_or(0).saturating_sub(1),
            needed: MIN_TURNS,
        });
    };
    let (matrix, b) = match directions {
        Directions::Calibrated => {
            (nalgebra::Matrix3::from_fn(|r, c| acc_fit.matrix[r][c]), Vector3::from(acc_fit.bias))
        }
        Directions::Raw => (nalgebra::Matrix3::identity(), Vector3::zeros()),
    };
    let direction = |i: &StillInterval| {
        let sum: Vector3<f64> = acc[i.start..=i.end].iter().map(|x| matrix * (x + b)).sum();
        sum.normalize()
    };
    let still: Vec<&Vector3<f64>> = intervals.iter().flat_map(|i| &gyro[i.start..=i.end]).collect();
    let bias = -still.iter().copied().sum::<Vector3<f64>>() / still.len() as f64;
    let turns: Vec<GyroTurn> = intervals
        .windows(2)
        .map(|w| GyroTurn {
            before: direction(&w[0]),
            after: direction(&w[1]),
            rates: gyro[w[0].end..w[1].start].to_vec(),
        })
        .collect();
    let gyro_fit = fit_gyro(&turns, rate_hz, bias, request.fit_bias, &LmOptions::default())?;
    let (px4_params, unit_note) = gyro_checks::px4_offsets(&gyro_fit);
    let notes = unit_note
        .into_iter()
        .chain(gyro_checks::saturation(gyro, &intervals))
        .chain(gyro_checks::too_fast(gyro, &intervals, &gyro_fit, rate_hz))
        .collect();
    let ardupilot_params = crate::ardupilot::from_px4(&px4_params);
    Ok(GyroOutcome { multiple, intervals, acc: acc_fit, gyro: gyro_fit, px4_params, ardupilot_params, notes })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lang::Bilingual;
    use crate::simulate::{simulate_imu, ImuSimOptions};

    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    #[test]
    fn a_simulated_session_gives_back_both_sensors() {
        let session = simulate_imu(3, &ImuSimOptions::default());
        let out =
            calibrate_imu(&session.acc, &session.gyro, session.rate_hz, &GyroRequest::default()).unwrap();
        assert_eq!(
            out.intervals.len(),
            session.still.len(),
            "{:?} against {:?}",
            out.intervals,
            session.still
        );
        // The accelerometer by default as imu_tk fits it, misalignments and all.
        assert_eq!(out.acc.model, ModelKind::Tri);
        let acc_truth = [session.acc_scale, session.acc_bias, session.acc_misalignment].concat();
        for (i, name) in out.acc.param_names.iter().enumerate() {
            let s = out.acc.sigma[i].expect("σ");
            assert!(
                (out.acc.params[i] - acc_truth[i]).abs() < 3.0 * s,
                "{name}: {} ± {s} against {}",
                out.acc.params[i],
                acc_truth[i]
            );
        }
        let truth = session.gyro_truth;
        let fitted = &out.gyro;
        let want = truth.values();
        for (i, name) in fitted.param_names.iter().enumerate() {
            let s = fitted.sigma[i].expect("σ");
            assert!(
                (fitted.params[i] - want[i]).abs() < 3.0 * s.max(1e-4),
                "{name}: {} ± {s} against {}",
                fitted.params[i],
                want[i]
            );
        }
        for (i, (name, value)) in out.px4_params.iter().enumerate() {
            assert!((value + truth.bias[i]).abs() < 1e-3, "{name} = {value} against −b = {}", -truth.bias[i]);
            assert_eq!(out.ardupilot_params[i], (format!("INS_GYROFFS_{}", ["X", "Y", "Z"][i]), *value));
        }
    }

    #[test]
    fn tables_name_what_they_lack() {
        let session = simulate_imu(5, &ImuSimOptions::default());
        let acc = Samples::from_vectors(&session.acc);
        let e = calibrate_imu_tables(&acc, None, Some(100.0), &GyroRequest::default()).unwrap_err();
        assert_eq!(e, GyroError::NoGyroscope { fields: 3 });
        let gyro = Samples::from_vectors(&session.gyro);
        let e = calibrate_imu_tables(&acc, Some(&gyro), None, &GyroRequest::default()).unwrap_err();
        assert_eq!(e, GyroError::NoRate);
        let both = calibrate_imu_tables(&acc, Some(&gyro), Some(100.0), &GyroRequest::default()).unwrap();
        // The course's accelerometer log: its fields 4–6 are the logged feature points.
        let course = crate::simulate::simulate_acc(5, &crate::simulate::AccSimOptions::default()).unwrap();
        let e =
            calibrate_imu_tables(&course.samples, None, Some(250.0), &GyroRequest::default()).unwrap_err();
        assert_eq!(e.code(), "gyro.not_gyroscope");
        assert!(e.to_string().contains("logged feature points") && e.zh().contains("特征点"), "{e}");
        assert_eq!(both, calibrate_imu(&session.acc, &session.gyro, 100.0, &GyroRequest::default()).unwrap());
    }

    #[test]
    fn a_session_with_too_few_poses_is_named() {
        let session = simulate_imu(4, &ImuSimOptions { turns: 6, ..ImuSimOptions::default() });
        let e =
            calibrate_imu(&session.acc, &session.gyro, session.rate_hz, &GyroRequest::default()).unwrap_err();
        assert_eq!(e, GyroError::TooFewTurns { turns: 6, needed: MIN_TURNS });
    }
}
