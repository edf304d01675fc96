//! An exercise on the student's own recording (`data: {source: "recording"}`): the `.bin`
//! the course logger wrote and the board's `.params` are first checked against the logger's
//! rules and the experiment's needs ([`check_recording`]: numbered [`Finding`]s, each with
//! what was measured and the rule's limit), then the answers against the lab's fit of that
//! file ([`recording_data`], graded as any other data). The [`RecordingCheck`] carries the
//! file's SHA-256, so a teacher can match the graded file to the upload.
//!
//! # The rules, and why these limits
//! Accelerometer (`acc-basic`, `acc-g`; the layout of `e_acc1_A.bin`):
//! 1. **layout**: the course logger's MWLOG log with exactly 6 fields (rows 1–3 the
//!    accelerometer, 4–6 the feature points). A file that is no MWLOG log, or ends inside a
//!    record, is an error, not a finding: it is not the file the logger wrote.
//! 2. **points**: exactly 10 feature points (the records whose rows 4–6 are not
//!    zero): the logger keeps one per pose and stops at ten.
//! 3. **point_means**: each point is the mean of the 100 records of rows 1–3 ending
//!    at it, within [`POINT_MEAN_TOLERANCE`] (the logger writes that mean: in the course's
//!    file they agree to float32 rounding, 3·10⁻⁶ m/s² at most); a point that is not was
//!    written by hand.
//! 4. **distinct**: every two points' gravity directions at least [`SAME_POSE_DEG`] apart.
//!    3° is about half the logger's own separation (a new point at least 0.1·g from every
//!    earlier one: 5.7° on the sphere of radius g) and below the course file's closest pair
//!    (points 2 and 7, 5.4° apart: both have −y down, the second tilted), far above the
//!    direction's noise (σ 0.02 m/s² over 100 samples: 0.001°). A board set down twice on
//!    the same face lands within a degree or so.
//! 5. **stillness**: around each point the standard deviation (n − 1) of the norms of its
//!    window's records at most 0.049 m/s², the logger's own capture rule
//!    (0.005·g, g = 9.8; [`DetectorOptions`]); the course file's least still pose (point 10) has 0.0476.
//! 6. **faces**: each of ±x, ±y, ±z has a point within [`FACE_DEG`]° of it: the face rule of
//!    the course's magnetometer logger (the face is the axis with |a| > 0.8·g, acos 0.8 =
//!    36.9°); the course file's farthest face is 7.1° from its point.
//! 7. **params**: the `.params` holds the six CAL_ACC0_* the undo needs.
//!
//! Magnetometer (`mag-design`; the layout of `e3_m_A.bin`):
//! 1. **layout**: a MWLOG log with exactly 3 fields;
//! 2. **samples**: exactly [`MAG_SAMPLES`], the logger's 40 per face over six faces;
//! 3. **spacing**: every two samples at least [`SAME_SAMPLE_GAUSS`] gauss apart, half the
//!    logger's 0.04 gauss (which it applies to the raw readings; the course file's closest
//!    two are 0.035 apart);
//! 4. **coverage**: samples on all six faces, as the lab's magnetometer fit counts them
//!    ([`crate::fit::Coverage`], the face of the direction of `x + b`);
//! 5. **params**: the nine CAL_MAG0_* the undo needs.
//!
//! The recording is accepted when every finding passes; a failing one names its reason, in
//! both languages, and the first is the check's `reason`.

use nalgebra::Vector3;
use serde::Serialize;
use sha2::{Digest, Sha256};
use std::ops::ControlFlow;
use ts_rs::TS;

use crate::capture::{logged_points, DetectorOptions, FeaturePoint};
use crate::exercise::data::{ExerciseRunError, StudentData};
use crate::exercise::spec::{Exercise, Text};
use crate::experiment::{self, Request};
use crate::io::mwlog::{self, Layout, MwLog, MwlogWarning};
use crate::io::{input, params};
use crate::lang::Note;
use crate::px4::{acc_param_names, mag_param_names, Calibration};
use crate::samples::Samples;

/// The course logger's capture rule ([`DetectorOptions`]' defaults): the points it keeps
/// (`max_points`, 10), the records each is the mean of (`window`, 100), and its stillness
/// rule, σ of the norms over a window below `norm_std_factor · g` (0.005 · 9.8 m/s²).
fn logger() -> DetectorOptions {
    DetectorOptions::default()
}
/// Largest |point − mean of its window| per axis, m/s².
pub const POINT_MEAN_TOLERANCE: f64 = 1e-3;
/// Two points closer than this (degrees between their directions) are one pose.
pub const SAME_POSE_DEG: f64 = 3.0;
/// A face is covered by a point within this angle of its axis, degrees (acos 0.8).
pub const FACE_DEG: f64 = 36.869_897_645_844_02;
/// Samples the magnetometer's logger takes: 40 per face over six faces.
pub const MAG_SAMPLES: usize = 240;
/// Two magnetometer samples closer than this (gauss) are one sample.
pub const SAME_SAMPLE_GAUSS: f64 = 0.02;
/// Beyond this many samples the spacing is not measured (the logger writes 240).
const SPACING_MAX_SAMPLES: usize = 4000;

const FACES: [&str; 6] = ["+x", "-x", "+y", "-y", "+z", "-z"];

/// A rule of [`check_recording`] (the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize, TS)]
#[serde(rename_all = "snake_case")]
pub enum Rule {
    Layout,
    Points,
    PointMeans,
    Distinct,
    Stillness,
    Faces,
    Samples,
    Spacing,
    Coverage,
    Params,
}

impl Rule {
    /// The rule's name in both languages.
    fn name(self) -> Text {
        let (en, zh) = match self {
            Rule::Layout => ("the course logger's layout (fields)", "课程记录器的格式（字段数）"),
            Rule::Points => ("feature points, one per pose", "特征点（每个姿态一个）"),
            Rule::PointMeans => ("each point is its 100 records' mean", "特征点等于其前 100 条记录的均值"),
            Rule::Distinct => ("distinct poses (closest two)", "姿态互不相同（最接近的两个）"),
            Rule::Stillness => ("stillness at each point (σ of the norm)", "每个特征点处静止（模长的 σ）"),
            Rule::Faces => ("every face covered (farthest face)", "六个面都有姿态（最远的面）"),
            Rule::Samples => ("samples, 40 per face", "样本数（每面 40 个）"),
            Rule::Spacing => ("distinct samples (closest two)", "样本互不相同（最接近的两个）"),
            Rule::Coverage => ("faces with samples (the lab's fit)", "有样本的面（实验的拟合）"),
            Rule::Params => ("PX4's calibration in the .params", ".params 中的 PX4 标定参数"),
        };
        Text { en: en.to_string(), zh: zh.to_string() }
    }
}

/// How the measured value is held against the limit.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, TS)]
#[serde(rename_all = "snake_case")]
pub enum Bound {
    AtLeast,
    AtMost,
    Exactly,
}

impl Bound {
    fn holds(self, measured: f64, limit: f64) -> bool {
        match self {
            Bound::AtLeast => measured >= limit,
            Bound::AtMost => measured <= limit,
            Bound::Exactly => measured == limit,
        }
    }
}

/// One rule's finding on the recording.
#[derive(Debug, Clone, Serialize, TS)]
pub struct Finding {
    /// 1, 2, … in the order of the module docs.
    pub number: usize,
    pub rule: Rule,
    /// The rule in both languages.
    pub name: Text,
    pub passed: bool,
    /// What was measured, in `unit` (`None`: nothing to measure, e.g. no points).
    pub measured: Option<f64>,
    pub bound: Bound,
    pub limit: f64,
    /// `""` (a count), `"m/s²"`, `"°"` or `"gauss"`.
    pub unit: &'static str,
    /// What the finding says: the measurement, and for a failure what to do.
    pub note: Note,
}

/// The recording's check: the file's hash, each rule's finding, the verdict.
#[derive(Debug, Clone, Serialize, TS)]
pub struct RecordingCheck {
    /// SHA-256 of the `.bin` as loaded, 64 lowercase hexadecimal digits.
    pub sha256: String,
    /// The `.bin`'s length in bytes.
    pub bytes: usize,
    /// Records in the log.
    pub records: usize,
    pub findings: Vec<Finding>,
    /// Findings passed, of `total`.
    pub passed: usize,
    pub total: usize,
    /// Every finding passed.
    pub accepted: bool,
    /// The first failing finding's note.
    pub reason: Option<Note>,
}

crate::messages! {
    /// What each rule found (the module docs).
    #[derive(Debug, Clone, PartialEq)]
    enum RecordingNote about Exercise {
        LayoutOk { layout: String, fields: usize, records: usize } => "recording.layout",
            en: "a {layout} log of {fields} fields, {records} records: the course logger's layout",
            zh: "{layout} 日志，{fields} 个字段，{records} 条记录：符合课程记录器的格式";
        LayoutFields { fields: usize, needed: usize, what: (&'static str, &'static str) } => "recording.layout_fields",
            let (what_en, what_zh) = what;
            en: "the log has {fields} fields, but the course logger writes {needed} for this experiment ({what_en}): record with the course's logger model",
            zh: "日志有 {fields} 个字段，而课程记录器为本实验写 {needed} 个（{what_zh}）：请用课程的记录器模型记录",
            params { "fields" => *fields, "needed" => *needed };
        PointsOk { points: usize } => "recording.points",
            en: "{points} feature points, one per pose, as the logger keeps them",
            zh: "{points} 个特征点，每个姿态一个，与记录器保存的一致";
        PointsMissing { points: usize, needed: usize, missing: usize } => "recording.points_missing",
            en: "only {points} feature points (rows 4–6) where the logger keeps {needed}, one per pose: {missing} pose(s) missing; hold the board still in each of the {needed} poses until the logger takes its point, and record again",
            zh: "只有 {points} 个特征点（第 4–6 行），而记录器每个姿态保存一个、共 {needed} 个：缺少 {missing} 个姿态；请在 {needed} 个姿态中的每一个保持静止，直到记录器采到特征点，然后重新记录";
        PointsExtra { points: usize, needed: usize } => "recording.points_extra",
            en: "{points} feature points, but the logger stops at {needed}: the file is not as the logger wrote it; load the recording as it came off the SD card",
            zh: "有 {points} 个特征点，而记录器采满 {needed} 个即停止：该文件不是记录器写下的原样；请载入从 SD 卡取出的原始记录";
        PointMeansOk { deviation: f64, window: usize } => "recording.point_means",
            en: "each feature point is the mean of the {window} records ending at it (at most {deviation:.1e} m/s² apart)",
            zh: "每个特征点都等于截至该点的 {window} 条记录的均值（相差最多 {deviation:.1e} m/s²）";
        PointMeanOff { point: usize, record: usize, deviation: f64, limit: f64, window: usize } => "recording.point_mean_off",
            en: "feature point {point} (record {record}) is {deviation:.4} m/s² from the mean of the {window} records ending at it (at most {limit} allowed): the logger writes that mean, so the file was changed after logging; load the recording as the logger wrote it",
            zh: "第 {point} 个特征点（第 {record} 条记录）与截至该点的 {window} 条记录的均值相差 {deviation:.4} m/s²（最多允许 {limit}）：记录器写下的就是该均值，说明文件在记录后被修改过；请载入记录器写下的原始文件";
        DistinctOk { angle: f64, a: usize, b: usize } => "recording.distinct",
            en: "the closest two poses, points {a} and {b}, are {angle:.1}° apart",
            zh: "最接近的两个姿态（第 {a} 和第 {b} 个特征点）相差 {angle:.1}°";
        SamePose { a: usize, b: usize, record_a: usize, record_b: usize, angle: f64, limit: f64 } => "recording.same_pose",
            en: "points {a} and {b} (records {record_a} and {record_b}) are the same pose: their gravity directions are {angle:.1}° apart, less than {limit}°; the fit needs ten different orientations: record again with a new pose in place of one of them",
            zh: "第 {a} 和第 {b} 个特征点（第 {record_a} 和第 {record_b} 条记录）是同一个姿态：重力方向只相差 {angle:.1}°，小于 {limit}°；拟合需要十个不同的朝向：请重新记录，用一个新姿态代替其中之一";
        StillOk { sigma: f64, point: usize } => "recording.stillness",
            en: "the board was still at every point (the least still, point {point}: σ of the norm {sigma:.4} m/s²)",
            zh: "每个特征点处飞控都保持静止（最不稳的第 {point} 个点：模长的 σ 为 {sigma:.4} m/s²）";
        Moved { point: usize, record: usize, sigma: f64, limit: f64, window: usize } => "recording.moved",
            en: "the board moved while point {point} (record {record}) was taken: σ of the norm over its {window} records is {sigma:.4} m/s², more than the logger's {limit:.3} m/s² (0.005·g); hold it still on a firm surface and record again",
            zh: "采集第 {point} 个特征点（第 {record} 条记录）时飞控在动：其 {window} 条记录的模长 σ 为 {sigma:.4} m/s²，超过记录器的 {limit:.3} m/s²（0.005·g）；请放在稳固的平面上保持静止后重新记录";
        FacesOk { angle: f64, face: String } => "recording.faces",
            en: "every face has a pose (the farthest, {face}, is {angle:.1}° from its point)",
            zh: "六个面都有姿态（最远的 {face} 面与其特征点相差 {angle:.1}°）";
        FaceMissing { face: String, angle: f64, limit: f64 } => "recording.face_missing",
            en: "no pose reads gravity along {face}: the nearest point is {angle:.1}° from it, more than {limit:.1}°; add a pose with the {face} axis vertical (each axis pointing up and down)",
            zh: "没有沿 {face} 方向测得重力的姿态：最近的特征点与其相差 {angle:.1}°，超过 {limit:.1}°；请增加 {face} 轴竖直的姿态（各轴分别朝上、朝下）";
        SamplesOk { samples: usize } => "recording.samples",
            en: "{samples} samples, the logger's 40 per face over six faces",
            zh: "{samples} 个样本，与记录器每面 40 个、共六个面一致";
        SamplesCount { samples: usize, needed: usize } => "recording.samples_count",
            en: "{samples} samples where the logger takes {needed} (40 per face over six faces): the recording stopped early or was changed; turn the board through all six faces until the logger stops, and record again",
            zh: "有 {samples} 个样本，而记录器采 {needed} 个（每面 40 个、共六个面）：记录提前停止或被修改过；请把飞控依次转过六个面直到记录器停止，然后重新记录";
        SpacingOk { distance: f64, a: usize, b: usize } => "recording.spacing",
            en: "the closest two samples, {a} and {b}, are {distance:.4} gauss apart",
            zh: "最接近的两个样本（第 {a} 和第 {b} 个）相差 {distance:.4} 高斯";
        SameSample { a: usize, b: usize, distance: f64, limit: f64 } => "recording.same_sample",
            en: "samples {a} and {b} are {distance:.4} gauss apart, less than {limit} gauss: the same sample twice, which the logger never takes; load the recording as the logger wrote it",
            zh: "第 {a} 和第 {b} 个样本只相差 {distance:.4} 高斯，小于 {limit} 高斯：同一个样本出现两次，记录器不会这样采样；请载入记录器写下的原始文件";
        NoPoints { points: usize } => "recording.no_points",
            en: "not measured: {points} feature point(s), too few to measure this on; the rule on the feature points says what to record",
            zh: "未测量：只有 {points} 个特征点，不足以测量此项；请按特征点那条规则的说明重新记录";
        TooManySamples { samples: usize, limit: usize } => "recording.too_many_samples",
            en: "{samples} samples are more than {limit}: not the logger's recording, whose spacing is not measured",
            zh: "{samples} 个样本多于 {limit} 个：不是记录器的记录，不测量其间距";
        CoverageOk { faces: usize } => "recording.coverage",
            en: "samples on all {faces} faces, as the lab's fit counts them",
            zh: "按实验拟合的统计，{faces} 个面上都有样本";
        CoverageMissing { faces: usize, missing: String } => "recording.coverage_missing",
            en: "samples on only {faces} of the six faces (none on {missing}): turn the board so that each axis points up and down in turn, and record again",
            zh: "只有六个面中的 {faces} 个面上有样本（{missing} 面没有）：请让各轴依次朝上、朝下，然后重新记录";
        ParamsOk { count: usize, prefix: String } => "recording.params",
            en: "the .params holds the {count} {prefix}* parameters the undo needs",
            zh: ".params 中有撤销标定所需的 {count} 个 {prefix}* 参数";
        ParamsMissing { missing: String, count: usize, needed: usize } => "recording.params_missing",
            en: "the .params lacks {missing} ({count} of the {needed} parameters present): without PX4's calibration the lab cannot undo it; load the .params QGroundControl saved from the board the recording was made on",
            zh: ".params 中缺少 {missing}（{needed} 个参数中只有 {count} 个）：没有 PX4 的标定参数就无法撤销标定；请载入 QGroundControl 从记录所用飞控保存的 .params";
        NoParams { prefix: String } => "recording.no_params",
            en: "no .params file: PX4's calibration ({prefix}*) is needed to undo it; load the .params QGroundControl saved from the board the recording was made on",
            zh: "没有 .params 文件：撤销 PX4 标定需要其参数（{prefix}*）；请载入 QGroundControl 从记录所用飞控保存的 .params";
    }
}

fn finding(
    rule: Rule,
    measured: Option<f64>,
    bound: Bound,
    limit: f64,
    unit: &'static str,
    pass: RecordingNote,
    fail: RecordingNote,
) -> Finding {
    let passed = measured.is_some_and(|m| bound.holds(m, limit));
    let note = Note::of(if passed { &pass } else { &fail });
    Finding { number: 0, rule, name: rule.name(), passed, measured, bound, limit, unit, note }
}

/// A finding with nothing measured: it fails with `note`.
fn unmeasured(rule: Rule, bound: Bound, limit: f64, unit: &'static str, note: Note) -> Finding {
    Finding { number: 0, rule, name: rule.name(), passed: false, measured: None, bound, limit, unit, note }
}

/// The bytes as hexadecimal pairs, for a file that is not a log.
fn hex_start(bytes: &[u8]) -> String {
    bytes.iter().take(8).map(|b| format!("{b:02x}")).collect::<Vec<_>>().join(" ")
}

/// The SHA-256 of `bytes`, 64 lowercase hexadecimal digits.
pub fn sha256_hex(bytes: &[u8]) -> String {
    Sha256::digest(bytes).iter().map(|b| format!("{b:02x}")).collect()
}

/// The course logger's log, or why the file is not one: another format, a damaged header,
/// a file cut inside a record.
fn read_log(bin: &[u8]) -> Result<MwLog, ExerciseRunError> {
    if !mwlog::looks_like(bin) {
        // An empty or unreadable file gets the reader's own sentence.
        input::load(bin)?;
        return Err(ExerciseRunError::NotLoggerFile { found: hex_start(bin) });
    }
    let log = mwlog::read(bin)?;
    for w in &log.warnings {
        if let MwlogWarning::TruncatedRecord { offset, bytes, record_len } = *w {
            return Err(ExerciseRunError::TruncatedRecording { offset, bytes, record_len });
        }
    }
    Ok(log)
}

/// The `.params` as a parameter set (none: no file).
fn read_params(params: Option<&[u8]>) -> Result<Option<params::ParamSet>, ExerciseRunError> {
    params.map(params::read).transpose().map_err(ExerciseRunError::Params)
}

/// The names of the sensor's calibration that the undo needs, and their common prefix.
fn cal_names(mag: bool) -> (Vec<String>, &'static str) {
    if mag {
        (mag_param_names(0).to_vec(), "CAL_MAG0_")
    } else {
        (acc_param_names(0).to_vec(), "CAL_ACC0_")
    }
}

/// The sensor's CAL_* from the `.params`: all of them, or none when any is missing (the
/// params finding names those).
fn cal_of(set: Option<&params::ParamSet>, mag: bool) -> Vec<(String, f64)> {
    let (names, _) = cal_names(mag);
    let Some(set) = set else { return Vec::new() };
    let found: Vec<(String, f64)> = names.iter().filter_map(|n| Some((n.clone(), set.get(n)?))).collect();
    if found.len() == names.len() {
        found
    } else {
        Vec::new()
    }
}

fn layout(log: &MwLog, mag: bool) -> Finding {
    let (needed, what) = if mag {
        (3, ("the magnetometer in rows 1–3", "第 1–3 行为磁力计"))
    } else {
        (
            6,
            (
                "the accelerometer in rows 1–3, the feature points in 4–6",
                "第 1–3 行为加速度计，第 4–6 行为特征点",
            ),
        )
    };
    let fields = usize::from(log.header.fields);
    let name = match log.header.layout {
        Layout::V01 => "MWLOGV01",
        Layout::Timestamped => "MWLOG",
    };
    let pass = RecordingNote::LayoutOk { layout: name.to_string(), fields, records: log.samples.len() };
    let fail = RecordingNote::LayoutFields { fields, needed, what };
    finding(Rule::Layout, Some(fields as f64), Bound::Exactly, needed as f64, "", pass, fail)
}

fn params_finding(set: Option<&params::ParamSet>, mag: bool) -> Finding {
    let (names, prefix) = cal_names(mag);
    let present: Vec<&String> = names.iter().filter(|n| set.is_some_and(|s| s.get(n).is_some())).collect();
    let missing: Vec<&str> = names.iter().filter(|n| !present.contains(n)).map(String::as_str).collect();
    let (count, needed) = (present.len(), names.len());
    let pass = RecordingNote::ParamsOk { count, prefix: prefix.to_string() };
    let fail = if set.is_none() {
        RecordingNote::NoParams { prefix: prefix.to_string() }
    } else {
        RecordingNote::ParamsMissing { missing: missing.join(", "), count, needed }
    };
    finding(Rule::Params, Some(count as f64), Bound::Exactly, needed as f64, "", pass, fail)
}

/// The records of rows 1–3 in the logger's window ending at `index` (fewer at the start).
fn window(acc: &[Vector3<f64>], index: usize) -> &[Vector3<f64>] {
    let end = (index + 1).min(acc.len());
    &acc[end.saturating_sub(logger().window)..end]
}

/// The closest two of `items` by `distance` (their indices, and it); none for fewer than two.
fn closest_pair<T>(items: &[T], distance: impl Fn(&T, &T) -> f64) -> Option<(usize, usize, f64)> {
    let mut closest: Option<(usize, usize, f64)> = None;
    for (i, p) in items.iter().enumerate() {
        for (j, q) in items.iter().enumerate().skip(i + 1) {
            let d = distance(p, q);
            if closest.is_none_or(|c| d < c.2) {
                closest = Some((i, j, d));
            }
        }
    }
    closest
}

fn angle_deg(a: &Vector3<f64>, b: &Vector3<f64>) -> f64 {
    let c = a.dot(b) / (a.norm() * b.norm());
    c.clamp(-1.0, 1.0).acos().to_degrees()
}

fn points_finding(points: &[FeaturePoint]) -> Finding {
    let (n, needed) = (points.len(), logger().max_points);
    let pass = RecordingNote::PointsOk { points: n };
    let fail = if n < needed {
        RecordingNote::PointsMissing { points: n, needed, missing: needed - n }
    } else {
        RecordingNote::PointsExtra { points: n, needed }
    };
    finding(Rule::Points, Some(n as f64), Bound::Exactly, needed as f64, "", pass, fail)
}

fn point_means(acc: &[Vector3<f64>], points: &[FeaturePoint]) -> Finding {
    // (point number, record, largest deviation of an axis)
    let worst = points
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let w = window(acc, p.index);
            let mean = w.iter().sum::<Vector3<f64>>() / w.len().max(1) as f64;
            (i + 1, p.index + 1, (p.value - mean).amax())
        })
        .max_by(|a, b| a.2.total_cmp(&b.2));
    let (point, record, deviation) = worst.unwrap_or((0, 0, f64::NAN));
    let window = logger().window;
    let pass = RecordingNote::PointMeansOk { deviation, window };
    let limit = POINT_MEAN_TOLERANCE;
    let fail = RecordingNote::PointMeanOff { point, record, deviation, limit, window };
    finding(Rule::PointMeans, worst.map(|w| w.2), Bound::AtMost, limit, "m/s²", pass, fail)
}

fn distinct(points: &[FeaturePoint]) -> Finding {
    let closest = closest_pair(points, |p, q| angle_deg(&p.value, &q.value));
    let (a, b, angle) = closest.unwrap_or((0, 0, f64::NAN));
    let (record_a, record_b) =
        (points.get(a).map_or(0, |p| p.index + 1), points.get(b).map_or(0, |p| p.index + 1));
    let pass = RecordingNote::DistinctOk { angle, a: a + 1, b: b + 1 };
    let fail =
        RecordingNote::SamePose { a: a + 1, b: b + 1, record_a, record_b, angle, limit: SAME_POSE_DEG };
    finding(Rule::Distinct, closest.map(|c| c.2), Bound::AtLeast, SAME_POSE_DEG, "°", pass, fail)
}

/// σ (n − 1) of the norms of the window's records.
fn norm_sigma(w: &[Vector3<f64>]) -> f64 {
    let n = w.len() as f64;
    let mean = w.iter().map(|v| v.norm()).sum::<f64>() / n;
    (w.iter().map(|v| (v.norm() - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt()
}

fn stillness(acc: &[Vector3<f64>], points: &[FeaturePoint]) -> Finding {
    let worst = points
        .iter()
        .enumerate()
        .map(|(i, p)| (i + 1, p.index + 1, norm_sigma(window(acc, p.index))))
        .max_by(|a, b| a.2.total_cmp(&b.2));
    let (point, record, sigma) = worst.unwrap_or((0, 0, f64::NAN));
    let rule = logger();
    let limit = rule.norm_std_factor * rule.g;
    let pass = RecordingNote::StillOk { sigma, point };
    let fail = RecordingNote::Moved { point, record, sigma, limit, window: rule.window };
    // A window of one record has no spread to measure.
    let measured = worst.map(|w| w.2).filter(|s| s.is_finite());
    finding(Rule::Stillness, measured, Bound::AtMost, limit, "m/s²", pass, fail)
}

fn faces(points: &[FeaturePoint]) -> Finding {
    // The farthest face from its nearest point.
    let farthest = (!points.is_empty()).then(|| {
        (0..6)
            .map(|f| {
                let mut axis = Vector3::zeros();
                axis[f / 2] = if f % 2 == 0 { 1.0 } else { -1.0 };
                let nearest = points.iter().map(|p| angle_deg(&p.value, &axis)).fold(f64::INFINITY, f64::min);
                (f, nearest)
            })
            .fold((0, f64::NEG_INFINITY), |a, b| if b.1 > a.1 { b } else { a })
    });
    let (f, angle) = farthest.unwrap_or((0, f64::NAN));
    let face = FACES[f].to_string();
    let pass = RecordingNote::FacesOk { angle, face: face.clone() };
    let fail = RecordingNote::FaceMissing { face, angle, limit: FACE_DEG };
    finding(Rule::Faces, farthest.map(|x| x.1), Bound::AtMost, FACE_DEG, "°", pass, fail)
}

fn acc_findings(log: &MwLog) -> Vec<Finding> {
    let acc = log.samples.vectors(0);
    let points = if log.samples.fields >= 6 { logged_points(&log.samples) } else { Vec::new() };
    let mut out = vec![
        points_finding(&points),
        point_means(&acc, &points),
        distinct(&points),
        stillness(&acc, &points),
        faces(&points),
    ];
    // Too few points to measure a rule on: it says so, rather than quote a NaN.
    for f in &mut out[1..] {
        let needed = if f.rule == Rule::Distinct { 2 } else { 1 };
        if points.len() < needed {
            f.note = Note::of(&RecordingNote::NoPoints { points: points.len() });
        }
    }
    out
}

fn samples_finding(n: usize) -> Finding {
    let pass = RecordingNote::SamplesOk { samples: n };
    let fail = RecordingNote::SamplesCount { samples: n, needed: MAG_SAMPLES };
    finding(Rule::Samples, Some(n as f64), Bound::Exactly, MAG_SAMPLES as f64, "", pass, fail)
}

fn spacing(mag: &[Vector3<f64>]) -> Finding {
    if mag.len() > SPACING_MAX_SAMPLES {
        let note =
            Note::of(&RecordingNote::TooManySamples { samples: mag.len(), limit: SPACING_MAX_SAMPLES });
        return unmeasured(Rule::Spacing, Bound::AtLeast, SAME_SAMPLE_GAUSS, "gauss", note);
    }
    let closest = closest_pair(mag, |p, q| (p - q).norm());
    let (a, b, distance) = closest.unwrap_or((0, 0, f64::NAN));
    let pass = RecordingNote::SpacingOk { distance, a: a + 1, b: b + 1 };
    let fail = RecordingNote::SameSample { a: a + 1, b: b + 1, distance, limit: SAME_SAMPLE_GAUSS };
    finding(Rule::Spacing, closest.map(|c| c.2), Bound::AtLeast, SAME_SAMPLE_GAUSS, "gauss", pass, fail)
}

/// The faces with samples as the lab's magnetometer fit counts them (PX4 undone with the
/// `.params`' calibration when it has one).
fn coverage(exercise: &Exercise, samples: &Samples, cal: &[(String, f64)]) -> Finding {
    let fitted = Calibration::from_params(&cal.iter().cloned().collect())
        .map_err(experiment::ExperimentError::from)
        .and_then(|cal| {
            let request = Request { cal, undo: exercise.undo, ..Request::default() };
            experiment::calibrate_mag(samples, &request, &mut |_| ControlFlow::Continue(()))
        });
    match fitted {
        Ok(outcome) => {
            let c = &outcome.report.coverage;
            let faces = c.faces.iter().filter(|&&n| n > 0).count();
            let pass = RecordingNote::CoverageOk { faces };
            let fail = RecordingNote::CoverageMissing { faces, missing: c.missing_faces.join(", ") };
            finding(Rule::Coverage, Some(faces as f64), Bound::AtLeast, 6.0, "", pass, fail)
        }
        Err(e) => unmeasured(Rule::Coverage, Bound::AtLeast, 6.0, "", Note::of(&e)),
    }
}

/// The recording's check against the logger's rules and the experiment's needs (the
/// module docs): `bin` the `.bin` as loaded, `params` the `.params` (none: not given). A
/// file that is not the logger's log, a log cut inside a record and a `.params` that cannot
/// be read are errors; everything else is a finding.
pub fn check_recording(
    exercise: &Exercise,
    bin: &[u8],
    params: Option<&[u8]>,
) -> Result<RecordingCheck, ExerciseRunError> {
    let log = read_log(bin)?;
    let set = read_params(params)?;
    let mag = exercise.experiment.is_mag();
    let mut findings = vec![layout(&log, mag)];
    if mag {
        let cal = cal_of(set.as_ref(), true);
        findings.push(samples_finding(log.samples.len()));
        findings.push(spacing(&log.samples.vectors(0)));
        findings.push(coverage(exercise, &log.samples, &cal));
    } else {
        findings.extend(acc_findings(&log));
    }
    findings.push(params_finding(set.as_ref(), mag));
    for (i, f) in findings.iter_mut().enumerate() {
        f.number = i + 1;
    }
    let passed = findings.iter().filter(|f| f.passed).count();
    let reason = findings.iter().find(|f| !f.passed).map(|f| f.note.clone());
    Ok(RecordingCheck {
        sha256: sha256_hex(bin),
        bytes: bin.len(),
        records: log.samples.len(),
        total: findings.len(),
        accepted: passed == findings.len(),
        passed,
        findings,
        reason,
    })
}

/// The student's data for a recording exercise: the `.bin` as loaded, with the CAL_* of the
/// experiment's sensor from the `.params` (none when the file lacks any of them: the check's
/// params finding says which), graded as any other data ([`super::grade`]).
pub fn recording_data(
    exercise: &Exercise,
    student: &str,
    bin: &[u8],
    params: Option<&[u8]>,
) -> Result<StudentData, ExerciseRunError> {
    let student = student.trim();
    if student.is_empty() {
        return Err(ExerciseRunError::NoStudent);
    }
    let log = read_log(bin)?;
    let set = read_params(params)?;
    let cal = cal_of(set.as_ref(), exercise.experiment.is_mag());
    Ok(StudentData {
        exercise: exercise.id.clone(),
        student: student.to_string(),
        seed: 0,
        extension: "bin",
        params: params.map(|p| String::from_utf8_lossy(p).into_owned()).unwrap_or_default(),
        cal,
        truth: None,
        imu_truth: None,
        samples: log.samples,
        bin: bin.to_vec(),
    })
}
