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
use crate::params;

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
        judge(
            outcome,
            Level::Fail,
            Note::new(
                "check.too_few_poses",
                format!("only {k} distinct poses among {n} points, fewer than the {params} parameters: repeating a pose adds no information; record {params} or more different orientations (all six faces)"),
                format!("{n} 个点中只有 {k} 个不同姿态，少于 {params} 个参数：重复同一姿态不增加信息；请记录至少 {params} 个不同朝向（六个面都要有）"),
            )
            .with(params! {"poses" => k, "points" => n, "params" => params}),
        );
    } else {
        judge(
            outcome,
            Level::Warn,
            Note::new(
                "check.duplicate_points",
                format!("only {k} distinct poses among {n} points (within {:.0}% of the mean norm): repeated poses weigh more in the fit without adding information; remove the repeats or add new orientations", 100.0 * SAME_POSE),
                format!("{n} 个点中只有 {k} 个不同姿态（相距小于平均模长的 {:.0}%）：重复姿态在拟合中权重更大却不增加信息；请删除重复点或增加新的朝向", 100.0 * SAME_POSE),
            )
            .with(params! {"poses" => k, "points" => n, "same_pose_percent" => 100.0 * SAME_POSE}),
        );
    }
}

/// The accelerometer's checks; `raw` are the fitted points in m/s² (in counts when
/// `counts`: then the size of the data is expected, and the note says how K reads).
pub(crate) fn acc(outcome: &mut Outcome, raw: &[Vector3<f64>], g: f64, counts: bool) {
    let m = mean_norm(raw);
    let factor = m / g;
    let (lo, hi) = MAG_FIELD_GAUSS;
    if counts {
        let k = outcome.report.scale;
        let b = outcome.report.bias;
        let ks = format!("{:.4e}, {:.4e}, {:.4e}", k[0], k[1], k[2]);
        let bs = format!("{:.1}, {:.1}, {:.1}", b[0], b[1], b[2]);
        outcome.warnings.push(
            Note::new(
                "check.acc_counts",
                format!("the input looks like raw sensor counts (whole numbers, mean norm {m:.0}): the fit works in counts, from the closed-form ellipsoid start; K = {ks} (m/s²)/count and b = {bs} counts"),
                format!("输入看起来是传感器原始计数（整数，平均模长 {m:.0}）：拟合以计数为单位进行，从闭式椭球初值开始；K = {ks} (m/s²)/计数，b = {bs} 计数"),
            )
            .with(params! {"mean_norm" => m, "kx" => k[0], "ky" => k[1], "kz" => k[2], "bx" => b[0], "by" => b[1], "bz" => b[2], "unit" => "(m/s²)/count"}),
        );
    } else if (ACC_G_RANGE.0..=ACC_G_RANGE.1).contains(&g) && (lo..=hi).contains(&m) {
        blame(
            outcome,
            Note::new(
                "check.acc_looks_like_mag",
                format!("these look like magnetometer data (mean norm {m:.3} ≈ the Earth's field in gauss, {lo}–{hi}), not accelerometer data (≈ g = {g} m/s²): use the magnetometer tab / `calib fit mag`"),
                format!("这些数据看起来是磁力计数据（平均模长 {m:.3}，约为以高斯计的地磁场 {lo}–{hi}），而不是加速度计数据（约 g = {g} m/s²）：请使用磁力计标签页 / `calib fit mag`"),
            )
            .with(params! {"mean_norm" => m, "g" => g}),
        );
    } else if factor.is_finite() && factor > ACC_UNITS_FACTOR {
        judge(
            outcome,
            Level::Fail,
            Note::new(
                "check.acc_raw_counts",
                format!("the mean norm of the points is {m:.4e}, {factor:.0} times g = {g}: the values look like raw sensor counts (or mg), not m/s²; convert them to m/s² (counts × 9.80665 / counts-per-g) before fitting"),
                format!("这些点的平均模长为 {m:.4e}，是 g = {g} 的 {factor:.0} 倍：数值看起来是传感器原始计数（或 mg），而不是 m/s²；请先换算成 m/s²（计数 × 9.80665 / 每 g 计数）再拟合"),
            )
            .with(params! {"mean_norm" => m, "g" => g, "factor" => factor}),
        );
    } else if factor.is_finite() && factor > 0.0 && factor < 1.0 / ACC_UNITS_FACTOR {
        judge(
            outcome,
            Level::Fail,
            Note::new(
                "check.acc_too_small",
                format!("the mean norm of the points is {m:.4e}, only 1/{:.0} of g = {g}: the values are not in m/s² (perhaps in units of g, or km/s²); convert them or set g to their unit", 1.0 / factor),
                format!("这些点的平均模长为 {m:.4e}，只有 g = {g} 的 1/{:.0}：数值不是 m/s²（可能以 g 为单位）；请换算，或把 g 设为相应单位", 1.0 / factor),
            )
            .with(params! {"mean_norm" => m, "g" => g, "factor" => factor}),
        );
    }
    duplicates(outcome, raw);
}

/// The magnetometer's checks; `normalised` are the fitted points, `m` the mean norm (gauss).
pub(crate) fn mag(outcome: &mut Outcome, normalised: &[Vector3<f64>], mean_norm: f64) {
    // The field's size in gauss: the fit maps ‖x/m + b‖ ≈ 1/k onto 1, so the sphere of the raw
    // samples has radius m/k (k the mean scale). With a large offset the mean norm m itself
    // is not the field.
    let k = outcome.report.scale.iter().map(|s| s.abs()).sum::<f64>() / 3.0;
    let m = if k > 0.0 { mean_norm / k } else { f64::NAN };
    let (g_lo, g_hi) = ACC_G_RANGE;
    if (g_lo..=g_hi).contains(&mean_norm) {
        // Named before anything else: µT is a possible reading of a norm near 10 too, but
        // a magnitude of g is the likelier cause on a course bench.
        blame(
            outcome,
            Note::new(
                "check.mag_looks_like_acc",
                format!("these look like accelerometer data (mean norm {mean_norm:.2} m/s² ≈ g), not magnetometer data (0.15–0.95 gauss): use the accelerometer tab / `calib fit acc`"),
                format!("这些数据看起来是加速度计数据（平均模长 {mean_norm:.2} m/s²，约等于 g），而不是磁力计数据（0.15–0.95 高斯）：请使用加速度计标签页 / `calib fit acc`"),
            )
            .with(params! {"mean_norm" => mean_norm}),
        );
    } else if m.is_finite() && m > 0.0 {
        let (lo, hi) = MAG_FIELD_GAUSS;
        if m < lo || m > hi {
            mag_units(outcome, m);
        } else {
            mag_rms(outcome, m);
            mag_offset(outcome);
        }
    }
    duplicates(outcome, normalised);
}

/// A mean field `m` outside the Earth's range: the unit the data look like they are in.
fn mag_units(outcome: &mut Outcome, m: f64) {
    let (lo, hi) = MAG_FIELD_GAUSS;
    let hint_en = if m > 100.0 {
        "mGauss or raw counts"
    } else if m > hi {
        "µT (1 µT = 0.01 gauss)"
    } else {
        "tesla, or a disturbed sensor"
    };
    let hint_zh = if m > 100.0 {
        "毫高斯或原始计数"
    } else if m > hi {
        "微特斯拉（1 µT = 0.01 高斯）"
    } else {
        "特斯拉，或传感器受到干扰"
    };
    judge(
        outcome,
        Level::Fail,
        Note::new(
            "check.mag_units",
            format!("the mean field is {m:.4} \"gauss\", outside the Earth's range accepted by ArduPilot ({lo}–{hi} gauss): the data look like {hint_en}; the normalised fit is valid but its offsets in gauss and the PX4 parameters are not; convert the log to gauss"),
            format!("平均磁场为 {m:.4} “高斯”，超出 ArduPilot 接受的地磁范围（{lo}–{hi} 高斯）：数据看起来是{hint_zh}；归一化拟合有效，但以高斯为单位的零偏和 PX4 参数无效；请把日志换算成高斯"),
        )
        .with(params! {"field_gauss" => m, "min_gauss" => lo, "max_gauss" => hi}),
    );
}

/// The residual RMS in mGauss of a fit in gauss (`m` the mean field), against ArduPilot's
/// limit.
fn mag_rms(outcome: &mut Outcome, m: f64) {
    let rms_mg = outcome.report.rms_after * m * 1000.0;
    if rms_mg > MAG_FIT_MAX_MGAUSS {
        judge(
            outcome,
            Level::Fail,
            Note::new(
                "check.mag_rms",
                format!("residual RMS {rms_mg:.1} mGauss is above {MAG_FIT_MAX_MGAUSS} mGauss, ArduPilot's limit for a compass calibration (COMPASS_CAL_FIT): calibrate again away from steel and cables, rotate slowly through all orientations, or try the sym model"),
                format!("残差均方根 {rms_mg:.1} 毫高斯，超过 ArduPilot 罗盘校准的上限 {MAG_FIT_MAX_MGAUSS} 毫高斯（COMPASS_CAL_FIT）：请远离钢铁和电缆重新校准，缓慢转过所有朝向，或尝试 sym 模型"),
            )
            .with(params! {"rms_mgauss" => rms_mg, "limit_mgauss" => MAG_FIT_MAX_MGAUSS}),
        );
    }
}

/// The largest offset in gauss, against PX4's limit and the Earth's field.
fn mag_offset(outcome: &mut Outcome) {
    let offset = outcome.bias_gauss.map_or(0.0, |b| b.iter().fold(0.0f64, |a, v| a.max(v.abs())));
    if offset > MAG_OFFSET_MAX_GAUSS {
        judge(
            outcome,
            Level::Fail,
            Note::new(
                "check.mag_offset_max",
                format!("an offset of {offset:.3} gauss is above {MAG_OFFSET_MAX_GAUSS} gauss (PX4's MAG_MAX_OFFSET_LEN): the sensor saturates in some directions; move the magnetometer away from magnets, motors and power cables"),
                format!("零偏 {offset:.3} 高斯超过 {MAG_OFFSET_MAX_GAUSS} 高斯（PX4 的 MAG_MAX_OFFSET_LEN）：传感器在某些方向会饱和；请让磁力计远离磁铁、电机和电源线"),
            )
            .with(params! {"offset_gauss" => offset, "limit_gauss" => MAG_OFFSET_MAX_GAUSS}),
        );
    } else if offset > MAG_OFFSET_WARN_GAUSS {
        judge(
            outcome,
            Level::Warn,
            Note::new(
                "check.mag_offset_large",
                format!("an offset of {offset:.3} gauss is larger than the Earth's field ({MAG_OFFSET_WARN_GAUSS} gauss at most): usable, but look for a magnet or current near the sensor"),
                format!("零偏 {offset:.3} 高斯大于地磁场本身（最多 {MAG_OFFSET_WARN_GAUSS} 高斯）：可以使用，但请检查传感器附近是否有磁铁或电流"),
            )
            .with(params! {"offset_gauss" => offset, "limit_gauss" => MAG_OFFSET_WARN_GAUSS}),
        );
    }
}

/// Damage on a MAVLink link: frames that failed their CRC, bytes that were not frames.
pub(crate) fn link(stats: &DecoderStats) -> Vec<Note> {
    let mut out = Vec::new();
    let good = stats.good_frames;
    if stats.crc_errors > 0 {
        let n = stats.crc_errors;
        out.push(Note::new(
            "mavlink.crc_errors",
            format!("{n} frame(s) failed their CRC check and were skipped (a noisy serial link, a wrong baud rate, or a dialect mismatch); the {good} intact frame(s) are used"),
            format!("{n} 个帧未通过 CRC 校验，已跳过（串口噪声、波特率错误或方言不匹配）；使用其余 {good} 个完整帧"),
        ).with(params! {"crc_errors" => n, "good_frames" => good}));
    }
    if stats.dropped_bytes > 0 {
        let n = stats.dropped_bytes;
        out.push(Note::new(
            "mavlink.skipped_bytes",
            format!("{n} byte(s) that were not part of an intact frame were skipped (line noise, or other traffic on the port); the {good} intact frame(s) are used"),
            format!("跳过了 {n} 个不属于完整帧的字节（线路噪声或端口上的其他数据）；使用其余 {good} 个完整帧"),
        ).with(params! {"skipped_bytes" => n, "good_frames" => good}));
    }
    out
}
