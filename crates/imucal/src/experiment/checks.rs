//! Sensor-level checks of a finished fit, in the sensor's own units, like the autopilots'
//! acceptance tests. They only add notes to [`Outcome::warnings`] and make the verdict
//! stricter, never milder.
//!
//! Magnetometer (gauss; `m` the field's radius: the mean norm of the undone samples divided
//! by the mean fitted scale):
//! - RMS residual in mGauss, `rms_after · m · 1000`: fail above 16 mGauss, ArduPilot's
//!   default compass fitness limit (`COMPASS_CAL_FIT`, `AP_COMPASS_CALIBRATION_FITNESS_DEFAULT`).
//! - Offsets `|m bᵢ|`: warn above 0.6 gauss (more than the Earth's field itself, which is
//!   0.25–0.65 gauss), fail above 1.3 gauss, PX4's `MAG_MAX_OFFSET_LEN`: with a ~1.9 gauss
//!   range such an offset saturates the sensor in some directions.
//! - Field size: `m` outside ArduPilot's accepted radius 150–950 mGauss means the data are
//!   not in gauss (µT, mGauss or raw counts): the normalised fit works, the gauss numbers
//!   (offsets, PX4 parameters) do not.
//!
//! Wrong sensor, named before anything else: magnetometer data whose mean norm is ≈ g
//! (5–15) are accelerometer data; accelerometer data fitted to g ≈ 9.8 whose mean norm is
//! in the Earth's field range in gauss (0.15–0.95) are magnetometer data.
//!
//! Accelerometer: the mean norm against `g`. More than 20 g (or less than g/20) is not a
//! calibration error but the wrong units: raw ADC counts or mg read as m/s². A factor of
//! about 9.8 is the course's analysis experiment (m/s² fitted to g = 1) and passes.
//!
//! MAVLink links: frames that failed their CRC and bytes that were not frames are counted
//! by the decoder; they are named, with the number of intact frames that are used.
//!
//! Both: points that repeat a pose (within 2% of the mean norm) add no information; only
//! the distinct poses count, and fewer distinct poses than parameters cannot determine them.

use nalgebra::Vector3;

use crate::experiment::outcome::Outcome;
use crate::fit::{Level, Verdict};
use crate::lang::Note;
use crate::mavlink::DecoderStats;
use crate::par::by_chunks;

/// ArduPilot's default `COMPASS_CAL_FIT`, mGauss RMS.
pub(crate) const MAG_FIT_MAX_MGAUSS: f64 = 16.0;
/// An offset larger than the Earth's field, gauss.
pub(crate) const MAG_OFFSET_WARN_GAUSS: f64 = 0.6;
/// PX4's `MAG_MAX_OFFSET_LEN`, gauss.
pub(crate) const MAG_OFFSET_MAX_GAUSS: f64 = 1.3;
/// ArduPilot's accepted field radius, gauss (`FIELD_RADIUS_MIN`/`MAX`, 150/950 mGauss).
pub(crate) const MAG_FIELD_GAUSS: (f64, f64) = (0.15, 0.95);
/// Mean norm over target beyond which the accelerometer's units are wrong.
pub(crate) const ACC_UNITS_FACTOR: f64 = 20.0;
/// Mean norms (m/s²) that are an accelerometer at rest, ≈ g: magnetometer data of this
/// size are accelerometer data, and a target g in this range expects m/s².
pub(crate) const ACC_G_RANGE: (f64, f64) = (5.0, 15.0);
/// Points closer than this fraction of the mean norm are one pose.
pub(crate) const SAME_POSE: f64 = 0.02;

fn rank(level: Level) -> u8 {
    match level {
        Level::Pass => 0,
        Level::Warn => 1,
        Level::Fail => 2,
    }
}

/// Adds the note and makes the verdict at least `level` (the first reason of the worst level
/// stays the reason).
fn judge(outcome: &mut Outcome, level: Level, note: Note) {
    if rank(level) > rank(outcome.report.verdict.level) {
        outcome.report.verdict = Verdict { level, reason: note.clone() };
    }
    outcome.warnings.push(note);
}

/// The likely cause, named first: the verdict fails with this reason whatever it was, and
/// the note leads the warnings.
fn blame(outcome: &mut Outcome, note: Note) {
    outcome.report.verdict = Verdict { level: Level::Fail, reason: note.clone() };
    outcome.warnings.insert(0, note);
}

/// The mean of the points' finite norms; NaN when none is finite.
pub(crate) fn mean_norm(points: &[Vector3<f64>]) -> f64 {
    let finite = |chunk: &[Vector3<f64>]| {
        chunk
            .iter()
            .map(|p| p.norm())
            .filter(|n| n.is_finite())
            .fold((0.0, 0usize), |(s, c), n| (s + n, c + 1))
    };
    let (sum, count) = by_chunks(points, finite).iter().fold((0.0, 0), |(s, c), (cs, cc)| (s + cs, c + cc));
    if count == 0 {
        return f64::NAN;
    }
    sum / count as f64
}

/// Past this many distinct poses repeats do not matter (a stream repeats itself all the
/// time), and counting stops: the count costs O(N · MANY_POSES), not O(N²).
const MANY_POSES: usize = 64;

/// Number of distinct poses: greedy clusters of radius `SAME_POSE · mean‖x‖`; `None` once
/// there are more than [`MANY_POSES`].
pub(crate) fn distinct_poses(points: &[Vector3<f64>]) -> Option<usize> {
    let radius = SAME_POSE * mean_norm(points);
    let mut centres: Vec<Vector3<f64>> = Vec::new();
    for p in points {
        // A zero mean norm (all points at the origin) makes every point the same pose.
        if !centres.iter().any(|c| (p - c).norm() <= radius) {
            if centres.len() == MANY_POSES {
                return None;
            }
            centres.push(*p);
        }
    }
    Some(centres.len())
}

fn duplicates(outcome: &mut Outcome, points: &[Vector3<f64>]) {
    let n = points.len();
    let Some(k) = distinct_poses(points) else { return };
    if k >= n {
        return;
    }
    let params = outcome.report.model.param_count();
    if k < params {
        judge(outcome, Level::Fail, Note::of(&CheckNote::TooFewPoses { poses: k, points: n, params }));
    } else {
        let note = CheckNote::DuplicatePoints { poses: k, points: n, same_pose_percent: 100.0 * SAME_POSE };
        judge(outcome, Level::Warn, Note::of(&note));
    }
}

/// The accelerometer's checks; `raw` are the fitted points in m/s² (in counts when
/// `counts`: then the size of the data is expected, and the note says how K reads).
pub(crate) fn acc(outcome: &mut Outcome, raw: &[Vector3<f64>], g: f64, counts: bool) {
    let mean_norm = mean_norm(raw);
    let factor = mean_norm / g;
    let (lo, hi) = MAG_FIELD_GAUSS;
    if counts {
        let scale = outcome.report.scale;
        let bias = outcome.report.bias;
        outcome.warnings.push(Note::of(&CheckNote::AccCounts { mean_norm, scale, bias }));
    } else if (ACC_G_RANGE.0..=ACC_G_RANGE.1).contains(&g) && (lo..=hi).contains(&mean_norm) {
        blame(outcome, Note::of(&CheckNote::AccLooksLikeMag { mean_norm, g }));
    } else if factor.is_finite() && factor > ACC_UNITS_FACTOR {
        judge(outcome, Level::Fail, Note::of(&CheckNote::AccRawCounts { mean_norm, g, factor }));
    } else if factor.is_finite() && factor > 0.0 && factor < 1.0 / ACC_UNITS_FACTOR {
        judge(outcome, Level::Fail, Note::of(&CheckNote::AccTooSmall { mean_norm, g, factor }));
    }
    duplicates(outcome, raw);
}

/// The magnetometer's checks; `normalised` are the fitted points, `m` the mean norm (gauss).
pub(crate) fn mag(outcome: &mut Outcome, normalised: &[Vector3<f64>], mean_norm: f64) {
    // The field's size in gauss: the fit maps ‖x/m + b‖ ≈ 1/k onto 1, so the sphere of the raw
    // samples has radius m/k (k the mean scale). With a large offset the mean norm m itself
    // is not the field; but a fit that leaves a scale undetermined (no σ) says nothing of the
    // radius (a cap of the sphere fits any), so then the data's own mean norm is the field,
    // and the units are judged from the data whenever a parameter is weakly determined too.
    let r = &outcome.report;
    let k = r.scale.iter().map(|s| s.abs()).sum::<f64>() / 3.0;
    let scale_determined = r.scale_sigma.iter().all(Option::is_some);
    let m = if !scale_determined {
        mean_norm
    } else if k > 0.0 {
        mean_norm / k
    } else {
        f64::NAN
    };
    let geometric = |u: &crate::fit::Unidentifiable| u.indices.iter().any(|&j| !r.model.is_angle(j));
    let units_field = if r.unidentifiable.iter().any(geometric) { mean_norm } else { m };
    let (g_lo, g_hi) = ACC_G_RANGE;
    if (g_lo..=g_hi).contains(&mean_norm) {
        // Named before anything else: µT is a possible reading of a norm near 10 too, but
        // a magnitude of g is the likelier cause on a course bench.
        blame(outcome, Note::of(&CheckNote::MagLooksLikeAcc { mean_norm }));
    } else if units_field.is_finite() && units_field > 0.0 {
        let (lo, hi) = MAG_FIELD_GAUSS;
        if units_field < lo || units_field > hi {
            let note = CheckNote::MagUnits { field_gauss: units_field, min_gauss: lo, max_gauss: hi };
            judge(outcome, Level::Fail, Note::of(&note));
        } else if scale_determined {
            mag_rms(outcome, m);
            mag_offset(outcome);
        }
    }
    duplicates(outcome, normalised);
}

/// What a mean field outside the Earth's range looks like, in English and Chinese.
fn units_hint(m: f64) -> (&'static str, &'static str) {
    if m > 100.0 {
        ("mGauss or raw counts", "毫高斯或原始计数")
    } else if m > MAG_FIELD_GAUSS.1 {
        ("µT (1 µT = 0.01 gauss)", "微特斯拉（1 µT = 0.01 高斯）")
    } else {
        ("tesla, or a disturbed sensor", "特斯拉，或传感器受到干扰")
    }
}

/// The residual RMS in mGauss of a fit in gauss (`m` the mean field), against ArduPilot's
/// limit.
fn mag_rms(outcome: &mut Outcome, m: f64) {
    let rms_mgauss = outcome.report.rms_after * m * 1000.0;
    if rms_mgauss > MAG_FIT_MAX_MGAUSS {
        let note = CheckNote::MagRms { rms_mgauss, limit_mgauss: MAG_FIT_MAX_MGAUSS };
        judge(outcome, Level::Fail, Note::of(&note));
    }
}

/// The largest offset in gauss, against PX4's limit and the Earth's field.
fn mag_offset(outcome: &mut Outcome) {
    let offset = outcome.bias_gauss.map_or(0.0, |b| b.iter().fold(0.0f64, |a, v| a.max(v.abs())));
    if offset > MAG_OFFSET_MAX_GAUSS {
        let note = CheckNote::MagOffsetMax { offset_gauss: offset, limit_gauss: MAG_OFFSET_MAX_GAUSS };
        judge(outcome, Level::Fail, Note::of(&note));
    } else if offset > MAG_OFFSET_WARN_GAUSS {
        let note = CheckNote::MagOffsetLarge { offset_gauss: offset, limit_gauss: MAG_OFFSET_WARN_GAUSS };
        judge(outcome, Level::Warn, Note::of(&note));
    }
}

/// Damage on a MAVLink link: frames that failed their CRC, bytes that were not frames.
pub(crate) fn link(stats: &DecoderStats) -> Vec<Note> {
    let mut out = Vec::new();
    let good_frames = stats.good_frames;
    if stats.crc_errors > 0 {
        out.push(Note::of(&CheckNote::CrcErrors { crc_errors: stats.crc_errors, good_frames }));
    }
    if stats.dropped_bytes > 0 {
        out.push(Note::of(&CheckNote::SkippedBytes { skipped_bytes: stats.dropped_bytes, good_frames }));
    }
    out
}

crate::messages! {
    /// What the sensor-level checks say (module docs).
    #[derive(Debug, Clone, PartialEq)]
    enum CheckNote about Fit {
        /// Fewer distinct poses than parameters.
        TooFewPoses { poses: usize, points: usize, params: usize } => "check.too_few_poses",
            let (k, n) = (poses, points);
            en: "only {k} distinct poses among {n} points, fewer than the {params} parameters: repeating a pose adds no information; record {params} or more different orientations (all six faces)",
            zh: "{n} 个点中只有 {k} 个不同姿态，少于 {params} 个参数：重复同一姿态不增加信息；请记录至少 {params} 个不同朝向（六个面都要有）";
        /// Points that repeat a pose.
        DuplicatePoints { poses: usize, points: usize, same_pose_percent: f64 } => "check.duplicate_points",
            let (k, n) = (poses, points);
            en: "only {k} distinct poses among {n} points (within {same_pose_percent:.0}% of the mean norm): repeated poses weigh more in the fit without adding information; remove the repeats or add new orientations",
            zh: "{n} 个点中只有 {k} 个不同姿态（相距小于平均模长的 {same_pose_percent:.0}%）：重复姿态在拟合中权重更大却不增加信息；请删除重复点或增加新的朝向";
        /// Accelerometer data in raw counts, fitted in counts.
        AccCounts { mean_norm: f64, scale: [f64; 3], bias: [f64; 3] } => "check.acc_counts",
            let (m, [kx, ky, kz], [bx, by, bz]) = (mean_norm, *scale, *bias);
            let ks = format!("{kx:.4e}, {ky:.4e}, {kz:.4e}");
            let bs = format!("{bx:.1}, {by:.1}, {bz:.1}");
            en: "the input looks like raw sensor counts (whole numbers, mean norm {m:.0}): the fit works in counts, from the closed-form ellipsoid start; K = {ks} (m/s²)/count and b = {bs} counts",
            zh: "输入看起来是传感器原始计数（整数，平均模长 {m:.0}）：拟合以计数为单位进行，从闭式椭球初值开始；K = {ks} (m/s²)/计数，b = {bs} 计数",
            params {
                "mean_norm" => *m, "kx" => kx, "ky" => ky, "kz" => kz,
                "bx" => bx, "by" => by, "bz" => bz, "unit" => "(m/s²)/count",
            };
        /// Magnetometer data fitted as an accelerometer's.
        AccLooksLikeMag { mean_norm: f64, g: f64 } => "check.acc_looks_like_mag",
            let (m, (lo, hi)) = (mean_norm, MAG_FIELD_GAUSS);
            en: "these look like magnetometer data (mean norm {m:.3} ≈ the Earth's field in gauss, {lo}–{hi}), not accelerometer data (≈ g = {g} m/s²): fit them as magnetometer data",
            zh: "这些数据看起来是磁力计数据（平均模长 {m:.3}，约为以高斯计的地磁场 {lo}–{hi}），而不是加速度计数据（约 g = {g} m/s²）：请按磁力计数据拟合";
        /// Accelerometer data far above g.
        AccRawCounts { mean_norm: f64, g: f64, factor: f64 } => "check.acc_raw_counts",
            let m = mean_norm;
            en: "the mean norm of the points is {m:.4e}, {factor:.0} times g = {g}: the values look like raw sensor counts (or mg), not m/s²; convert them to m/s² (counts × 9.80665 / counts-per-g) before fitting",
            zh: "这些点的平均模长为 {m:.4e}，是 g = {g} 的 {factor:.0} 倍：数值看起来是传感器原始计数（或 mg），而不是 m/s²；请先换算成 m/s²（计数 × 9.80665 / 每 g 计数）再拟合";
        /// Accelerometer data far below g.
        AccTooSmall { mean_norm: f64, g: f64, factor: f64 } => "check.acc_too_small",
            let (m, inverse) = (mean_norm, 1.0 / factor);
            en: "the mean norm of the points is {m:.4e}, only 1/{inverse:.0} of g = {g}: the values are not in m/s² (perhaps in units of g, or km/s²); convert them or set g to their unit",
            zh: "这些点的平均模长为 {m:.4e}，只有 g = {g} 的 1/{inverse:.0}：数值不是 m/s²（可能以 g 为单位）；请换算，或把 g 设为相应单位";
        /// Accelerometer data fitted as a magnetometer's.
        MagLooksLikeAcc { mean_norm: f64 } => "check.mag_looks_like_acc",
            en: "these look like accelerometer data (mean norm {mean_norm:.2} m/s² ≈ g), not magnetometer data (0.15–0.95 gauss): fit them as accelerometer data",
            zh: "这些数据看起来是加速度计数据（平均模长 {mean_norm:.2} m/s²，约等于 g），而不是磁力计数据（0.15–0.95 高斯）：请按加速度计数据拟合";
        /// A mean field outside the Earth's range.
        MagUnits { field_gauss: f64, min_gauss: f64, max_gauss: f64 } => "check.mag_units",
            let (m, lo, hi) = (field_gauss, min_gauss, max_gauss);
            let (hint_en, hint_zh) = units_hint(*m);
            en: "the mean field is {m:.4} \"gauss\", outside the Earth's range accepted by ArduPilot ({lo}–{hi} gauss): the data look like {hint_en}; the normalised fit is valid but its offsets in gauss and the PX4 parameters are not; convert the log to gauss",
            zh: "平均磁场为 {m:.4} “高斯”，超出 ArduPilot 接受的地磁范围（{lo}–{hi} 高斯）：数据看起来是{hint_zh}；归一化拟合有效，但以高斯为单位的零偏和 PX4 参数无效；请把日志换算成高斯";
        /// The residual above ArduPilot's limit.
        MagRms { rms_mgauss: f64, limit_mgauss: f64 } => "check.mag_rms",
            en: "residual RMS {rms_mgauss:.1} mGauss is above {limit_mgauss} mGauss, ArduPilot's limit for a compass calibration (COMPASS_CAL_FIT): calibrate again away from steel and cables, rotate slowly through all orientations, or try the sym model",
            zh: "残差均方根 {rms_mgauss:.1} 毫高斯，超过 ArduPilot 罗盘校准的上限 {limit_mgauss} 毫高斯（COMPASS_CAL_FIT）：请远离钢铁和电缆重新校准，缓慢转过所有朝向，或尝试 sym 模型";
        /// An offset above PX4's limit.
        MagOffsetMax { offset_gauss: f64, limit_gauss: f64 } => "check.mag_offset_max",
            let offset = offset_gauss;
            en: "an offset of {offset:.3} gauss is above {limit_gauss} gauss (PX4's MAG_MAX_OFFSET_LEN): the sensor saturates in some directions; move the magnetometer away from magnets, motors and power cables",
            zh: "零偏 {offset:.3} 高斯超过 {limit_gauss} 高斯（PX4 的 MAG_MAX_OFFSET_LEN）：传感器在某些方向会饱和；请让磁力计远离磁铁、电机和电源线";
        /// An offset larger than the Earth's field.
        MagOffsetLarge { offset_gauss: f64, limit_gauss: f64 } => "check.mag_offset_large",
            let offset = offset_gauss;
            en: "an offset of {offset:.3} gauss is larger than the Earth's field ({limit_gauss} gauss at most): usable, but look for a magnet or current near the sensor",
            zh: "零偏 {offset:.3} 高斯大于地磁场本身（最多 {limit_gauss} 高斯）：可以使用，但请检查传感器附近是否有磁铁或电流";
        /// Frames of a MAVLink recording that failed their CRC.
        CrcErrors { crc_errors: u64, good_frames: u64 } => "mavlink.crc_errors" about Link,
            let (n, good) = (crc_errors, good_frames);
            en: "{n} frame(s) failed their CRC check and were skipped (a noisy serial link, a wrong baud rate, or a dialect mismatch); the {good} intact frame(s) are used",
            zh: "{n} 个帧未通过 CRC 校验，已跳过（串口噪声、波特率错误或方言不匹配）；使用其余 {good} 个完整帧";
        /// Bytes of a MAVLink recording that were not frames.
        SkippedBytes { skipped_bytes: u64, good_frames: u64 } => "mavlink.skipped_bytes" about Link,
            let (n, good) = (skipped_bytes, good_frames);
            en: "{n} byte(s) that were not part of an intact frame were skipped (line noise, or other traffic on the port); the {good} intact frame(s) are used",
            zh: "跳过了 {n} 个不属于完整帧的字节（线路噪声或端口上的其他数据）；使用其余 {good} 个完整帧";
    }
}
