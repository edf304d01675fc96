//! The course's experiments as whole pipelines: bytes in, plain data out. The page
//! (through the wasm adapter) and `calib` both call these, so a number on the page and a
//! number from `calib` for the same input are the same number.
//!
//! - [`calibrate_acc`]: the basic experiment. Feature points (logged rows 4–6, detected in
//!   a stream, or the input as it is), PX4's calibration undone, the model fitted to `g`.
//! - [`compare_g`]: the analysis experiment. The same points with `g = 9.8` and `g = 1`:
//!   K scales by 9.8, b does not change.
//! - [`calibrate_mag`]: the design experiment. Undo, normalise by the mean norm, fit to 1;
//!   the bias in normalised units and in gauss, and PX4's own calibration for comparison.
//! - [`attitude`]: pitch and roll of a slow-rotation recording under a fitted model;
//!   [`compare_attitude`]: the g = 9.8 and g = 1 fits applied to it, and how far apart.
//! - [`capture_recording`]: the live capture ([`crate::capture::LiveSession`]) run over a
//!   recorded `.tlog`, so `calib capture` and the page capture the same points.
//!
//! A log whose samples are all zero, or one repeated vector, is refused before anything is
//! fitted ([`signal_problem`]); [`inspect_loaded`] reports the same as a warning.

use std::collections::BTreeMap;
use std::ops::ControlFlow;

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use crate::attitude::{self as att, BiasSign};
use crate::capture::CaptureError;
use crate::capture::{self, DetectorOptions, FeaturePoint};
use crate::capture::{LiveSession, Sensor, StreamChoice, StreamStep};
use crate::fit::lm::{Iteration, LmOptions};
use crate::fit::model::{ErrorModel, ModelKind};
use crate::fit::{self, FitError, FitOptions, FitReport, JacobianKind, Start};
use crate::io::input::{self, Format, LoadError};
use crate::io::mwlog::{self, Layout, MwlogError, ValueType};
use crate::io::tlog;
use crate::lang::{Bilingual, Note};
use crate::mavlink::{Calibration, ImuSample};
use crate::px4::{self, AccCal, MagCal, Px4Error, Undo};
use crate::samples::Samples;
use crate::simulate::{self, SimulateError, Truth};

mod checks;

/// Where the accelerometer's points come from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PointSource {
    /// Logged rows 4–6 when the log has them; the input itself when it is too short to hold
    /// a still period; otherwise detection.
    #[default]
    Auto,
    /// Rows 4–6 of the log (as in `e_acc1_A.bin`).
    Logged,
    /// The logger's rule run over rows 1–3.
    Detect,
    /// Every record is a point (as in `AccRaw.mat`).
    AsIs,
}

/// How the Jacobian is computed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum JacobianChoice {
    #[default]
    Analytic,
    FiniteDifference,
}

/// What the student set on the page, or the teacher on the command line.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Request {
    /// Target norm for the accelerometer (m/s², or 1). The magnetometer always fits to 1.
    pub g: f64,
    /// PX4's calibration parameters the log was recorded with (`CAL_ACC0_XOFF`, …,
    /// `CAL_MAG0_ZODIAG`); empty means none was applied.
    pub cal: BTreeMap<String, f64>,
    /// How to undo them.
    pub undo: Undo,
    pub model: ModelKind,
    pub start: Start,
    pub init: Option<Vec<f64>>,
    pub p_min: Option<Vec<f64>>,
    pub p_max: Option<Vec<f64>>,
    pub jacobian: JacobianChoice,
    /// Relative finite-difference step (`lm.m`'s `dp`).
    pub dp: f64,
    pub max_iterations: Option<usize>,
    /// Gradient tolerance (`lm.m`'s `epsilon_1`).
    pub tol_gradient: Option<f64>,
    /// Step tolerance (`lm.m`'s `epsilon_2`).
    pub tol_step: Option<f64>,
    pub points: PointSource,
    /// The logger's capture rule, for detection in a stream (the course's by default).
    pub detector: DetectorOptions,
}

impl Default for Request {
    fn default() -> Self {
        Request {
            g: 9.8,
            cal: BTreeMap::new(),
            undo: Undo::Course,
            model: ModelKind::Diag,
            start: Start::Given,
            init: None,
            p_min: None,
            p_max: None,
            jacobian: JacobianChoice::Analytic,
            dp: -0.001,
            max_iterations: None,
            tol_gradient: None,
            tol_step: None,
            points: PointSource::Auto,
            detector: DetectorOptions::default(),
        }
    }
}

impl Request {
    fn fit_options(&self, target: f64) -> FitOptions {
        let defaults = LmOptions::default();
        let lm = LmOptions {
            max_iterations: self.max_iterations.unwrap_or(defaults.max_iterations),
            epsilon_1: self.tol_gradient.unwrap_or(defaults.epsilon_1),
            epsilon_2: self.tol_step.unwrap_or(defaults.epsilon_2),
            ..defaults
        };
        FitOptions {
            model: self.model,
            target,
            init: self.init.clone(),
            p_min: self.p_min.clone(),
            p_max: self.p_max.clone(),
            jacobian: match self.jacobian {
                JacobianChoice::Analytic => JacobianKind::Analytic,
                JacobianChoice::FiniteDifference => JacobianKind::FiniteDifference { dp: self.dp },
            },
            lm,
            start: self.start,
        }
    }
}

/// Why an experiment could not run. Poor data that can still be fitted is in the report.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ExperimentError {
    #[error("{0}")]
    Load(#[from] LoadError),
    #[error("{0}")]
    Px4(#[from] Px4Error),
    #[error("{0}")]
    Fit(#[from] FitError),
    #[error("{0}")]
    Capture(#[from] CaptureError),
    #[error("{0}")]
    Mwlog(#[from] MwlogError),
    #[error("{0}")]
    Simulate(#[from] SimulateError),
    /// Fewer than three numbers per record.
    #[error("the file has {fields} field(s) per record, but a 3-axis sensor needs at least 3: load a log with x, y, z columns")]
    TooFewFields { fields: usize },
    /// `--points logged` on a log without rows 4–6 points.
    #[error(
        "the log has no feature points in rows 4–6: choose detection, or load the logger's 6-field file"
    )]
    NoLoggedPoints,
    /// A MAVLink recording held no usable IMU message.
    #[error("the recording holds no IMU messages (HIGHRES_IMU, SCALED_IMU, RAW_IMU): {frames} intact frame(s) of other kinds; ask the autopilot for an IMU stream")]
    NoImuMessages { frames: u64 },
    /// Every value of the log is zero: a sensor that was not logging.
    #[error("every sample is zero: the sensor recorded nothing ({records} records of 0, 0, 0); check that the sensor is connected and logging, then record again")]
    AllZero { records: usize },
    /// Every record holds the same vector: a frozen or disconnected sensor.
    #[error("every sample is the same vector ({}, {}, {}) in all {records} records: the sensor's reading never changed (frozen or disconnected); check the sensor and record again", value[0], value[1], value[2])]
    Constant { records: usize, value: [f64; 3] },
    /// The computation was cancelled by its caller.
    #[error("the fit was cancelled")]
    Cancelled,
}

impl Bilingual for ExperimentError {
    fn zh(&self) -> String {
        match self {
            ExperimentError::Load(e) => e.zh(),
            ExperimentError::Px4(e) => e.zh(),
            ExperimentError::Fit(e) => e.zh(),
            ExperimentError::Capture(e) => e.zh(),
            ExperimentError::Mwlog(e) => e.zh(),
            ExperimentError::Simulate(e) => e.zh(),
            ExperimentError::TooFewFields { fields } => {
                format!("文件每条记录只有 {fields} 个字段，三轴传感器至少需要 3 个：请载入含 x、y、z 三列的日志")
            }
            ExperimentError::NoLoggedPoints => {
                "日志第 4–6 行没有特征点：请改用自动检测，或载入记录器的 6 字段文件".to_string()
            }
            ExperimentError::NoImuMessages { frames } => format!(
                "记录中没有 IMU 消息（HIGHRES_IMU、SCALED_IMU、RAW_IMU），只有 {frames} 个其他类型的完整帧：请让飞控发送 IMU 数据流"
            ),
            ExperimentError::AllZero { records } => format!(
                "所有样本都是零：传感器什么也没有记录（{records} 条记录均为 0, 0, 0）；请检查传感器是否连接并在记录，然后重新记录"
            ),
            ExperimentError::Constant { records, value } => format!(
                "全部 {records} 条记录都是同一个向量（{}, {}, {}）：传感器读数从未变化（冻结或断开）；请检查传感器后重新记录",
                value[0], value[1], value[2]
            ),
            ExperimentError::Cancelled => "拟合已取消".to_string(),
        }
    }

    fn params(&self) -> crate::lang::Params {
        match self {
            ExperimentError::Load(e) => e.params(),
            ExperimentError::Px4(e) => e.params(),
            ExperimentError::Fit(e) => e.params(),
            ExperimentError::Capture(e) => e.params(),
            ExperimentError::Mwlog(e) => e.params(),
            ExperimentError::Simulate(e) => e.params(),
            ExperimentError::TooFewFields { fields } => crate::params! {"fields" => *fields},
            ExperimentError::NoImuMessages { frames } => crate::params! {"frames" => *frames},
            ExperimentError::AllZero { records } => crate::params! {"records" => *records},
            ExperimentError::Constant { records, value } => {
                crate::params! {"records" => *records, "x" => value[0], "y" => value[1], "z" => value[2]}
            }
            ExperimentError::NoLoggedPoints | ExperimentError::Cancelled => crate::params! {},
        }
    }

    fn code(&self) -> &'static str {
        match self {
            ExperimentError::Load(e) => e.code(),
            ExperimentError::Px4(e) => e.code(),
            ExperimentError::Fit(e) => e.code(),
            ExperimentError::Capture(e) => e.code(),
            ExperimentError::Mwlog(e) => e.code(),
            ExperimentError::Simulate(e) => e.code(),
            ExperimentError::TooFewFields { .. } => "experiment.too_few_fields",
            ExperimentError::NoLoggedPoints => "experiment.no_logged_points",
            ExperimentError::NoImuMessages { .. } => "experiment.no_imu_messages",
            ExperimentError::AllZero { .. } => "experiment.all_zero",
            ExperimentError::Constant { .. } => "experiment.constant",
            ExperimentError::Cancelled => "experiment.cancelled",
        }
    }
}

/// Records shorter than this cannot hold the logger's still period (1 s at 250 Hz plus a
/// 100-sample window), so such an input is taken as a set of points.
const SHORTEST_STREAM: usize = 350;

/// What a calibration found, with the data behind it for the plots.
#[derive(Debug, Clone, Serialize)]
pub struct Outcome {
    pub report: FitReport,
    /// The points fitted, after undoing PX4's calibration (normalised for the magnetometer:
    /// already divided by `mean_norm`, never to be normalised again).
    pub points: Vec<[f64; 3]>,
    /// `‖x‖` of each point of `points` (m/s², or normalised for the magnetometer).
    pub point_norms: Vec<f64>,
    /// The same points through the fitted model.
    pub calibrated: Vec<[f64; 3]>,
    /// Record index of each point in the input.
    pub indices: Vec<usize>,
    pub source: PointSource,
    pub warnings: Vec<Note>,
    /// Magnetometer: the mean norm of the undone samples (gauss) that normalised them.
    pub mean_norm: Option<f64>,
    /// Magnetometer: the bias in gauss (normalised bias × mean norm).
    pub bias_gauss: Option<[f64; 3]>,
    /// Magnetometer: `‖x_PX4 / mean_norm‖ − 1` for the log as PX4 calibrated it.
    pub residuals_px4: Option<Vec<f64>>,
    pub cost_px4: Option<f64>,
    /// PX4's parameters for this result, in PX4's convention.
    pub px4_params: Vec<(String, f64)>,
}

/// The analysis experiment's two fits side by side.
#[derive(Debug, Clone, Serialize)]
pub struct Comparison {
    pub g98: Outcome,
    pub g1: Outcome,
    /// K(g = 9.8) / K(g = 1), per axis: 9.8 in theory.
    pub scale_ratio: [f64; 3],
    /// b(g = 9.8) − b(g = 1): zero in theory.
    pub bias_difference: [f64; 3],
}

fn triple(v: &Vector3<f64>) -> [f64; 3] {
    [v.x, v.y, v.z]
}

fn vectors(samples: &Samples) -> Result<Vec<Vector3<f64>>, ExperimentError> {
    if samples.fields < 3 {
        return Err(ExperimentError::TooFewFields { fields: samples.fields });
    }
    Ok(samples.vectors(0))
}

/// A log that holds no measurement: every value zero (a sensor that was not logging), or
/// every record's vector (fields 1–3) the same (a frozen sensor). `None` for anything else,
/// an empty log included (the readers report that).
pub fn signal_problem(samples: &Samples) -> Option<ExperimentError> {
    let records = samples.len();
    if records == 0 {
        return None;
    }
    if samples.values.iter().all(|v| *v == 0.0) {
        return Some(ExperimentError::AllZero { records });
    }
    let first = samples.record(0)?.get(..3)?;
    if records >= 2 && samples.records().all(|r| r.get(..3) == Some(first)) {
        return Some(ExperimentError::Constant { records, value: [first[0], first[1], first[2]] });
    }
    None
}

fn check_signal(samples: &Samples) -> Result<(), ExperimentError> {
    signal_problem(samples).map_or(Ok(()), Err)
}

fn norms(points: &[Vector3<f64>]) -> Vec<f64> {
    fit::map_points(points, |p| p.norm())
}

/// `Ok(None)` when no parameter of this sensor was given: the log was not calibrated.
fn acc_cal(cal: &BTreeMap<String, f64>) -> Result<AccCal, Px4Error> {
    match AccCal::from_params(cal, 0) {
        Err(Px4Error::NoParameters { .. }) => Ok(AccCal::default()),
        other => other,
    }
}

fn mag_cal(cal: &BTreeMap<String, f64>) -> Result<MagCal, Px4Error> {
    match MagCal::from_params(cal, 0) {
        Err(Px4Error::NoParameters { .. }) => Ok(MagCal::default()),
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

fn calibrated(report: &FitReport, points: &[Vector3<f64>]) -> Vec<[f64; 3]> {
    match ErrorModel::new(report.model, report.params.clone()) {
        Ok(model) => fit::map_points(points, |p| triple(&model.apply(p))),
        Err(_) => Vec::new(),
    }
}

fn fit_points(
    points: &[Vector3<f64>],
    options: &FitOptions,
    progress: &mut dyn FnMut(&Iteration) -> ControlFlow<()>,
) -> Result<FitReport, ExperimentError> {
    let mut cancelled = false;
    let report = fit::fit_observed(points, options, &mut |it| {
        let flow = progress(it);
        cancelled |= flow.is_break();
        flow
    })?;
    if cancelled {
        return Err(ExperimentError::Cancelled);
    }
    Ok(report)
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

/// The analysis experiment: the same points with g = 9.8 and g = 1.
pub fn compare_g(samples: &Samples, request: &Request) -> Result<Comparison, ExperimentError> {
    let go = |g: f64| {
        calibrate_acc(samples, &Request { g, ..request.clone() }, &mut |_| ControlFlow::Continue(()))
    };
    let g98 = go(9.8)?;
    let g1 = go(1.0)?;
    let scale_ratio = [0, 1, 2].map(|i| g98.report.scale[i] / g1.report.scale[i]);
    let bias_difference = [0, 1, 2].map(|i| g98.report.bias[i] - g1.report.bias[i]);
    Ok(Comparison { g98, g1, scale_ratio, bias_difference })
}

/// The design experiment: undo, normalise by the mean norm, fit to 1.
pub fn calibrate_mag(
    samples: &Samples,
    request: &Request,
    progress: &mut dyn FnMut(&Iteration) -> ControlFlow<()>,
) -> Result<Outcome, ExperimentError> {
    let logged = vectors(samples)?;
    check_signal(samples)?;
    let cal = mag_cal(&request.cal)?;
    let raw = px4::undo_mag(&logged, &cal, request.undo)?;
    let (sum, count) =
        raw.iter().map(|v| v.norm()).filter(|n| n.is_finite()).fold((0.0, 0), |(s, c), n| (s + n, c + 1));
    let mean_norm = if count == 0 { f64::NAN } else { sum / count as f64 };
    let unit = if mean_norm.is_finite() && mean_norm > 0.0 { mean_norm } else { 1.0 };
    let normalised = fit::map_points(&raw, |v| v / unit);
    drop(raw);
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
        points: fit::map_points(&normalised, triple),
        point_norms: norms(&normalised),
        indices: (0..normalised.len()).collect(),
        source: PointSource::AsIs,
        warnings: Vec::new(),
        mean_norm: Some(mean_norm),
        bias_gauss: Some(bias_gauss),
        residuals_px4: Some(residuals_px4),
        cost_px4: Some(cost_px4),
        px4_params,
        report,
    };
    checks::mag(&mut outcome, &normalised, mean_norm);
    Ok(outcome)
}

/// Pitch and roll (radians) of the records of a recording under a fitted model.
#[derive(Debug, Clone, Serialize)]
pub struct AttitudeSeries {
    /// Record number in the input of each value (0-based): the x axis of a figure.
    pub index: Vec<usize>,
    /// Records in the input (the last `index` is below it).
    pub records: usize,
    /// θ per value of `index`, radians.
    pub pitch: Vec<f64>,
    /// φ per value of `index`, radians.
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

/// The g = 9.8 and g = 1 fits applied to one attitude recording.
#[derive(Debug, Clone, Serialize)]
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

/// What a file holds, for `calib info` and the page's header panel.
#[derive(Debug, Clone, Serialize)]
pub struct Inspection {
    pub format: Format,
    pub fields: usize,
    /// The logger's element type (`single`, …) for `.bin` files.
    pub value_type: Option<String>,
    pub records: usize,
    /// The board's wall clock in the `.bin` header (seconds; often 2000-01-01, unset).
    pub wall_clock_s: Option<u32>,
    pub first_timestamp_us: Option<u64>,
    pub last_timestamp_us: Option<u64>,
    /// The `.mat` variable read.
    pub variable: Option<String>,
    /// Whether the format carries a timestamp per record (the timestamped MWLOG layout).
    pub has_timestamps: bool,
    /// Feature points in rows 4–6.
    pub logged_points: Vec<FeaturePoint>,
    /// A guess of what the file is: `acc` (a log with points), `points`, `mag`, `stream`.
    pub kind: &'static str,
    /// Mean norm of rows 1–3 (m/s² or gauss).
    pub mean_norm: f64,
    pub warnings: Vec<Note>,
}

/// Describes a loaded file.
pub fn inspect_loaded(loaded: &input::Loaded) -> Inspection {
    let samples = &loaded.samples;
    let logged_points = capture::logged_points(samples);
    let norms: Vec<f64> = samples.vectors(0).iter().map(|v| v.norm()).filter(|n| n.is_finite()).collect();
    let mean_norm = if norms.is_empty() { f64::NAN } else { norms.iter().sum::<f64>() / norms.len() as f64 };
    let kind = if !logged_points.is_empty() {
        "acc"
    } else if mean_norm < 3.0 {
        "mag"
    } else if samples.len() < SHORTEST_STREAM {
        "points"
    } else {
        "stream"
    };
    let stamps = samples.timestamps_us.as_deref().unwrap_or(&[]);
    let mut warnings = loaded.warnings.clone();
    // A fit of this log would be refused: say so beside the file already.
    warnings.extend(signal_problem(samples).map(|e| Note::of(&e)));
    Inspection {
        format: loaded.format,
        fields: samples.fields,
        value_type: loaded.header.as_ref().map(|h| h.value_type.name().to_string()),
        records: samples.len(),
        wall_clock_s: loaded.header.as_ref().map(|h| h.wall_clock_s),
        first_timestamp_us: stamps.first().copied(),
        last_timestamp_us: stamps.last().copied(),
        variable: loaded.variable.clone(),
        has_timestamps: samples.timestamps_us.is_some(),
        logged_points,
        kind,
        mean_norm,
        warnings,
    }
}

/// Every `step`-th record's first three rows, at most `max` records, for plotting.
#[derive(Debug, Clone, Serialize)]
pub struct Decimated {
    pub index: Vec<f64>,
    pub rows: Vec<Vec<f64>>,
}

/// Thins a long log to at most `max` records for a time-series plot.
pub fn decimate(samples: &Samples, max: usize) -> Decimated {
    let n = samples.len();
    let step = n.div_ceil(max.max(1)).max(1);
    let rows_shown = samples.fields.min(3);
    let mut out = Decimated { index: Vec::new(), rows: vec![Vec::new(); rows_shown] };
    for k in (0..n).step_by(step) {
        if let Some(record) = samples.record(k) {
            out.index.push(k as f64);
            for (row, value) in out.rows.iter_mut().zip(record) {
                row.push(*value);
            }
        }
    }
    out
}

/// A built-in recording with its truth, in the course logger's `.bin` layout.
#[derive(Debug, Clone, Serialize)]
pub struct Sample {
    #[serde(skip)]
    pub bytes: Vec<u8>,
    pub truth: Truth,
}

/// Simulates the accelerometer (`mag = false`) or magnetometer log with seed `seed`.
pub fn sample(mag: bool, seed: u64) -> Result<Sample, ExperimentError> {
    let simulated = if mag {
        simulate::simulate_mag(seed, &simulate::MagSimOptions::default())?
    } else {
        simulate::simulate_acc(seed, &simulate::AccSimOptions::default())?
    };
    let bytes = mwlog::write(Layout::V01, mwlog::UNSET_CLOCK_S, ValueType::Single, &simulated.samples)?;
    Ok(Sample { bytes, truth: simulated.truth })
}

/// A MAVLink recording's frames and IMU samples.
#[derive(Debug, Clone, Serialize)]
pub struct Recording {
    pub kind: tlog::LogKind,
    pub stats: crate::mavlink::DecoderStats,
    pub warnings: Vec<Note>,
    /// The IMU stream used: the message name and whether PX4 had calibrated it.
    pub stream: Option<(&'static str, Calibration)>,
    #[serde(skip)]
    pub imu: Vec<ImuSample>,
}

/// Decodes a `.tlog` or raw MAVLink byte dump and picks its IMU stream by the live
/// session's rule ([`StreamChoice`]: the first IMU message, replaced by HIGHRES_IMU once
/// seen; instance 0), keeping the samples of the stream in use as they arrive.
pub fn read_recording(bytes: &[u8]) -> Recording {
    recording(&tlog::decode(bytes))
}

fn recording(read: &tlog::TlogRead) -> Recording {
    let mut choice = StreamChoice::default();
    let mut imu = Vec::new();
    for timed in &read.frames {
        let message = &timed.frame.message;
        if let Some(sample) = ImuSample::from_message(message) {
            if choice.accept(message.name(), &sample) != StreamStep::Skip {
                imu.push(sample);
            }
        }
    }
    let mut warnings: Vec<Note> = read.warnings.iter().map(|w| Note::of(w)).collect();
    warnings.extend(checks::link(&read.stats));
    Recording { kind: read.kind, stats: read.stats.clone(), warnings, stream: choice.current(), imu }
}

/// What a capture over a recording kept.
#[derive(Debug, Clone, Serialize)]
pub struct CaptureSummary {
    pub recording: Recording,
    /// Points (accelerometer) or samples (magnetometer) kept.
    pub kept: usize,
    pub done: bool,
    /// Magnetometer: samples per face (+x, −x, +y, −y, +z, −z).
    pub faces: Option<[usize; 6]>,
    #[serde(skip)]
    pub log: Samples,
}

/// Runs the page's live session ([`LiveSession`]) over a recording's frames: the same
/// stream choice, capture machine and log as a live capture of the same bytes.
pub fn capture_recording(bytes: &[u8], mag: bool) -> Result<CaptureSummary, ExperimentError> {
    let read = tlog::decode(bytes);
    let recording = recording(&read);
    let mut session = LiveSession::new(if mag { Sensor::Mag } else { Sensor::Acc })?;
    for timed in &read.frames {
        session.push_frame(&timed.frame);
    }
    let status = session.status();
    if status.samples == 0 {
        return Err(ExperimentError::NoImuMessages { frames: recording.stats.good_frames });
    }
    let kept = if mag { status.mag_samples.len() } else { status.points.len() };
    Ok(CaptureSummary { recording, kept, done: status.done, faces: status.faces, log: session.log() })
}

/// The capture's log as the course logger writes it, by the live session's writer
/// ([`crate::capture::write_log`]).
pub fn capture_bytes(summary: &CaptureSummary) -> Result<Vec<u8>, ExperimentError> {
    Ok(crate::capture::write_log(&summary.log)?)
}
