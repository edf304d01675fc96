//! What an experiment returns ([`Outcome`]) or why it refuses ([`ExperimentError`]), and
//! the steps every experiment shares: the signal check, the fit with progress and
//! cancelling, the calibrated points.

use std::ops::ControlFlow;
use ts_rs::TS;

use nalgebra::Vector3;
use serde::Serialize;

use crate::capture::CaptureError;
use crate::experiment::fields::{FieldChoice, FieldsError};
use crate::experiment::request::KnownAnswer;
use crate::experiment::request::PointSource;
use crate::fit::lm::Iteration;
use crate::fit::model::ErrorModel;
use crate::fit::{self, FitError, FitOptions, FitReport};
use crate::io::input::LoadError;
use crate::io::mwlog::MwlogError;
use crate::lang::Note;
use crate::par;
use crate::px4::Px4Error;
use crate::samples::Samples;
use crate::simulate::SimulateError;

crate::messages! {
    /// Why an experiment could not run. Poor data that can still be fitted is in the report.
    #[derive(Debug, Clone, PartialEq)]
    pub enum ExperimentError about Fit impl Error {
        Load(LoadError),
        Px4(Px4Error),
        Fit(FitError),
        Capture(CaptureError),
        Mwlog(MwlogError),
        Simulate(SimulateError),
        /// Fewer than three numbers per record.
        TooFewFields { fields: usize } => "experiment.too_few_fields" about File,
            en: "the file has {fields} field(s) per record, but a 3-axis sensor needs at least 3: load a log with x, y, z columns",
            zh: "文件每条记录只有 {fields} 个字段，三轴传感器至少需要 3 个：请载入含 x、y、z 三列的日志";
        /// `--fields` or `--points-fields` beyond the last field.
        FieldsOutOfRange { first: usize, fields: usize } => "experiment.fields_out_of_range",
            let first = first + 1;
            let last = first + 2;
            en: "fields {first} – {last} do not exist: the file has {fields} field(s) per record; choose a group of three within them (e.g. fields 1-3)",
            zh: "第 {first} – {last} 个字段不存在：文件每条记录只有 {fields} 个字段；请在其中选择三个一组（例如第 1-3 个字段）",
            params { "first" => first, "last" => last, "fields" => *fields };
        /// `--points logged` on a log without rows 4–6 points.
        NoLoggedPoints => "experiment.no_logged_points" about File,
            en: "the log has no feature points in rows 4–6: choose detection, or load the logger's 6-field file",
            zh: "日志第 4–6 行没有特征点：请改用自动检测，或载入记录器的 6 字段文件";
        /// A MAVLink recording held no usable IMU message.
        NoImuMessages { frames: u64 } => "experiment.no_imu_messages" about File,
            en: "the recording holds no IMU messages (HIGHRES_IMU, SCALED_IMU, RAW_IMU): {frames} intact frame(s) of other kinds; ask the autopilot for an IMU stream",
            zh: "记录中没有 IMU 消息（HIGHRES_IMU、SCALED_IMU、RAW_IMU），只有 {frames} 个其他类型的完整帧：请让飞控发送 IMU 数据流";
        /// Every value of the log is zero: a sensor that was not logging.
        AllZero { records: usize } => "experiment.all_zero" about File,
            en: "every sample is zero: the sensor recorded nothing ({records} records of 0, 0, 0); check that the sensor is connected and logging, then record again",
            zh: "所有样本都是零：传感器什么也没有记录（{records} 条记录均为 0, 0, 0）；请检查传感器是否连接并在记录，然后重新记录";
        /// Every record holds the same vector: a frozen or disconnected sensor.
        Constant { records: usize, value: [f64; 3] } => "experiment.constant" about File,
            let [x, y, z] = *value;
            en: "every sample is the same vector ({x}, {y}, {z}) in all {records} records: the sensor's reading never changed (frozen or disconnected); check the sensor and record again",
            zh: "全部 {records} 条记录都是同一个向量（{x}, {y}, {z}）：传感器读数从未变化（冻结或断开）；请检查传感器后重新记录",
            params { "records" => *records, "x" => x, "y" => y, "z" => z };
        /// The computation was cancelled by its caller.
        Cancelled => "experiment.cancelled",
            en: "the fit was cancelled",
            zh: "拟合已取消";
    }
}

impl From<FieldsError> for ExperimentError {
    fn from(e: FieldsError) -> Self {
        match e {
            FieldsError::TooFew { fields } => ExperimentError::TooFewFields { fields },
            FieldsError::OutOfRange { first, fields } => ExperimentError::FieldsOutOfRange { first, fields },
        }
    }
}

/// Records shorter than this cannot hold the logger's still period (1 s at 250 Hz plus a
/// 100-sample window), so such an input is taken as a set of points.
pub(super) const SHORTEST_STREAM: usize = 350;

/// What a calibration found, with the data behind it for the plots: the one result of a fit,
/// serialised the same way by `calib --json` and the wasm module (whose per-point arrays are
/// `Float64Array`s of the same layout). Without per-point data ([`Request::per_point_max`],
/// [`Outcome::without_per_point`]) every per-point array is empty; `report.points` still counts
/// the points.
///
/// [`Request::per_point_max`]: crate::experiment::Request::per_point_max
#[derive(Debug, Clone, Serialize, TS)]
pub struct Outcome {
    pub report: FitReport,
    /// The points fitted, after undoing PX4's calibration (normalised for the magnetometer:
    /// already divided by `mean_norm`, never to be normalised again); flat `x0, y0, z0, x1, …`.
    #[serde(with = "flat")]
    #[ts(type = "Float64Array")]
    pub points: Vec<[f64; 3]>,
    /// `‖x‖` of each point of `points` (m/s², or normalised for the magnetometer).
    #[ts(type = "Float64Array")]
    pub point_norms: Vec<f64>,
    /// The same points through the fitted model, flat like `points`.
    #[serde(with = "flat")]
    #[ts(type = "Float64Array")]
    pub calibrated: Vec<[f64; 3]>,
    /// Record index of each point in the input.
    pub indices: Vec<usize>,
    pub source: PointSource,
    /// The fields fitted (and the points' and the gyroscope's), and why.
    pub fields: FieldChoice,
    /// The experiment's notes (the file's first), beside the fit's own in `report.warnings`.
    pub warnings: Vec<Note>,
    /// Magnetometer: the mean norm of the undone samples (gauss) that normalised them.
    pub mean_norm: Option<f64>,
    /// Magnetometer: the bias in gauss (normalised bias × mean norm).
    pub bias_gauss: Option<[f64; 3]>,
    /// Magnetometer: `‖x_PX4 / mean_norm‖ − 1` for the log as PX4 calibrated it.
    #[ts(type = "Float64Array | null")]
    pub residuals_px4: Option<Vec<f64>>,
    pub cost_px4: Option<f64>,
    /// PX4's parameters for this result, in PX4's convention, as `[name, value]` pairs; none
    /// after a failing verdict (`px4_unwritable` says why).
    pub px4_params: Vec<(String, f64)>,
    /// Why `px4_params` must not be written to a board (a failing verdict, a model PX4
    /// cannot store, raw counts); `None` when they may be.
    pub px4_unwritable: Option<Note>,
    /// The fit beside a simulated sample's truth, when the request carried one.
    pub truth: Option<TruthComparison>,
}

/// The fitted `K` and `b` beside a simulated sample's truth, per axis, in the truth's units.
/// The magnetometer is fitted normalised, so its `K` is compared times (field strength /
/// mean norm) and its `b` in gauss; the accelerometer's as fitted, at the request's g.
#[derive(Debug, Clone, PartialEq, Serialize, TS)]
pub struct TruthComparison {
    /// The unit of the biases: `"m/s²"` or `"gauss"`.
    pub bias_unit: &'static str,
    pub scale_true: [f64; 3],
    pub scale_fitted: [f64; 3],
    pub bias_true: [f64; 3],
    pub bias_fitted: [f64; 3],
}

impl Outcome {
    /// This outcome's `K` and `b` beside `truth` ([`TruthComparison`]).
    pub fn against(&self, truth: &KnownAnswer) -> TruthComparison {
        let r = &self.report;
        let (bias_unit, rescale, bias_fitted) = match (self.mean_norm, self.bias_gauss) {
            (Some(mean_norm), Some(bias_gauss)) => {
                let rescale =
                    if mean_norm > 0.0 && truth.magnitude > 0.0 { truth.magnitude / mean_norm } else { 1.0 };
                ("gauss", rescale, bias_gauss)
            }
            _ => ("m/s²", 1.0, r.bias),
        };
        TruthComparison {
            bias_unit,
            scale_true: truth.scale,
            scale_fitted: r.scale.map(|k| k * rescale),
            bias_true: truth.bias,
            bias_fitted,
        }
    }

    /// The same outcome without its per-point data (a summary), as a caller that limits the
    /// size of what it prints drops them.
    pub fn without_per_point(mut self) -> Outcome {
        self.points = Vec::new();
        self.point_norms = Vec::new();
        self.calibrated = Vec::new();
        self.indices = Vec::new();
        self.residuals_px4 = self.residuals_px4.map(|_| Vec::new());
        self.report.residuals_before = Vec::new();
        self.report.residuals_after = Vec::new();
        self
    }
}

impl Outcome {
    /// Every fitted point as CSV text (`calib --per-point`, the page's residual download): its
    /// record, the point as fitted (after the undo; normalised for the magnetometer), its
    /// norm, and `‖h‖ − target` before and after the fit (and under PX4's own calibration,
    /// for the magnetometer). Empty per-point data give the header alone.
    pub fn per_point_csv(&self) -> String {
        let flat: Vec<f64> = self.points.iter().flatten().copied().collect();
        per_point_csv(&PerPoint {
            indices: &self.indices,
            points: &flat,
            norms: &self.point_norms,
            before: &self.report.residuals_before,
            after: &self.report.residuals_after,
            px4: self.residuals_px4.as_deref(),
        })
    }
}

/// An outcome's per-point columns, as slices (the module's typed arrays, or the outcome's).
#[derive(Debug, Clone, Copy)]
pub struct PerPoint<'a> {
    pub indices: &'a [usize],
    /// Flat `x0, y0, z0, x1, …`.
    pub points: &'a [f64],
    pub norms: &'a [f64],
    pub before: &'a [f64],
    pub after: &'a [f64],
    pub px4: Option<&'a [f64]>,
}

/// The one per-point CSV format ([`Outcome::per_point_csv`]).
pub fn per_point_csv(columns: &PerPoint) -> String {
    use std::fmt::Write;
    let n = columns.points.len() / 3;
    let mut out = String::with_capacity(n * 96);
    out.push_str("index,x,y,z,norm,residual_before,residual_after");
    out.push_str(if columns.px4.is_some() { ",residual_px4\n" } else { "\n" });
    let at = |v: &[f64], k: usize| v.get(k).copied().unwrap_or(f64::NAN);
    for k in 0..n {
        let p = &columns.points[3 * k..3 * k + 3];
        let index = columns.indices.get(k).copied().unwrap_or(k);
        let (norm, before, after) = (at(columns.norms, k), at(columns.before, k), at(columns.after, k));
        let _ = write!(out, "{index},{},{},{},{norm},{before},{after}", p[0], p[1], p[2]);
        if let Some(px4) = columns.px4 {
            let _ = write!(out, ",{}", at(px4, k));
        }
        out.push('\n');
    }
    out
}

/// Vectors as one flat list of numbers, `x0, y0, z0, x1, …`: the layout of the module's
/// `Float64Array`s, so the JSON and the module agree.
mod flat {
    pub fn serialize<S: serde::Serializer>(vectors: &[[f64; 3]], serializer: S) -> Result<S::Ok, S::Error> {
        serializer.collect_seq(vectors.iter().flatten())
    }
}

pub(super) fn triple(v: &Vector3<f64>) -> [f64; 3] {
    [v.x, v.y, v.z]
}

pub(super) fn vectors(samples: &Samples) -> Result<Vec<Vector3<f64>>, ExperimentError> {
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

pub(super) fn check_signal(samples: &Samples) -> Result<(), ExperimentError> {
    signal_problem(samples).map_or(Ok(()), Err)
}

/// The outcome's `calibrated` and `point_norms` for `points`: each point through the fitted
/// model, and its norm; both empty without per-point data (`keep` false).
pub(super) fn point_vectors(
    report: &FitReport,
    points: &[Vector3<f64>],
    keep: bool,
) -> (Vec<[f64; 3]>, Vec<f64>) {
    if !keep {
        return (Vec::new(), Vec::new());
    }
    let calibrated = match ErrorModel::new(report.model, report.params.clone()) {
        Ok(model) => {
            // `apply` without building the matrix again for every point.
            let (m, b) = (model.matrix(), model.bias());
            par::map(points, |p| triple(&(m * (p + b))))
        }
        Err(_) => Vec::new(),
    };
    (calibrated, par::map(points, |p| p.norm()))
}

pub(super) fn fit_points(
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
