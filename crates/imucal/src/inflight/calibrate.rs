//! A flight log's compass calibrated against the World Magnetic Model ([`calibrate_flight`]).
//!
//! 1. **The raw field, sensor frame.** PX4's `sensor_mag` is raw; `vehicle_magnetometer` is
//!    `R₀ S (m − OFF)` (`Correct()`), undone as `m = S⁻¹ R₀ᵀ v + OFF` with the log's
//!    `CAL_MAGn_*` and `R₀` = `CAL_MAGn_ROT` (or `SENS_BOARD_ROT` when it is −1, an
//!    internal magnetometer). ArduPilot's `MAG` is `M (R₀ m + OFS)` after its motor offsets
//!    are taken off ([`crate::io::flight`]), undone as `m = R₀ᵀ (M⁻¹ v − OFS)` with `R₀` =
//!    `COMPASS_ORIENTn` for an external compass (I for an internal one, which follows the
//!    board). What the log's own calibration gave, `R₀ S₀ (m − o₀)`, is the "before".
//! 2. **The expected field**: WMM at the median GPS fix and the first fix's UTC date (or the
//!    place given), turned into the body frame by the attitude ([`super::align`]).
//! 3. **The mounting**: the offsets and one scale fitted under every rotation of the
//!    autopilot's table; the best is used when it beats the next by ArduPilot's margins
//!    (4× among all rotations, 2× among the right-angle ones), else the configured one.
//! 4. **The fits**: four stages ([`Stage`]), each without and with the current (or
//!    throttle) term, every one started from the simpler one before it. The proposed fit is
//!    the one with the fewest parameters, among those that determine every parameter, whose
//!    RMS is within 10 % of the best RMS.
//! 5. **Checks**: the field's strength against WMM (ArduPilot's `BAD_RADIUS` limits, ×1.5),
//!    the inclination of the calibrated field against WMM's, the heading against the log's
//!    own yaw before and after, the coverage, and how the field error follows the current.

use std::collections::BTreeMap;

use nalgebra::{Matrix3, Vector3};
use serde::Serialize;
use ts_rs::TS;

use crate::fit::{Level, Verdict};
use crate::inflight::aligned::{align, angle_difference, magnetic_heading, Aligned};
use crate::inflight::rotation::Mounting;
use crate::inflight::vector::{self, Moments, Stage, Variant, VectorFit};
use crate::inflight::wmm::{earth_field, EarthField, Place, WmmError};
use crate::io::flight::{Autopilot, FlightSeries, Series};
use crate::lang::Note;
use crate::px4::MagCal;

/// Below this coverage (4 of the 80 bins) the flight shows the sensor too few directions to
/// tell its offsets from the field: a log recorded on the ground.
pub const MIN_COVERAGE: f64 = 0.05;

/// Fewer samples with attitude than this cannot carry the 12 parameters of the largest fit.
pub const MIN_SAMPLES: usize = 50;

crate::messages! {
    /// Why a flight cannot be calibrated against the Earth's field.
    #[derive(Debug, Clone, PartialEq)]
    pub enum FlightError about File impl Error {
        NoAttitude { topic: String } => "flight.no_attitude",
            en: "the log has no attitude ({topic}): without it the Earth's field in the body frame is unknown, so only the norm fit can be run",
            zh: "日志中没有姿态（{topic}）：没有姿态就无法知道机体系下的地磁场，只能进行模长拟合";
        NoFix => "flight.no_fix",
            en: "the log has no GPS fix with a date: give the place and date where it was flown",
            zh: "日志中没有带日期的 GPS 定位：请给出飞行的地点和日期";
        TooFewSamples { kept: usize, total: usize, without_attitude: usize, minimum: usize } => "flight.too_few",
            en: "only {kept} of {total} magnetometer samples have an attitude beside them ({without_attitude} fall in attitude gaps); at least {minimum} are needed: log vehicle_attitude (or ATT) for the whole flight",
            zh: "{total} 个磁力计样本中只有 {kept} 个有对应姿态（{without_attitude} 个落在姿态缺口中）；至少需要 {minimum} 个：请在整个飞行中记录 vehicle_attitude（或 ATT）";
        BadCalibration => "flight.bad_calibration",
            en: "the log's magnetometer calibration cannot be undone (its matrix is singular)",
            zh: "日志中的磁力计校准无法撤销（其矩阵奇异）";
        Field(WmmError),
    }
}

crate::messages! {
    /// What the in-flight calibration noticed and decided.
    #[derive(Debug, Clone, PartialEq)]
    pub enum FlightNote about Fit {
        LeftOut { without_attitude: usize, without_interference: usize, not_finite: usize } => "flight.left_out",
            let (a, i, n) = (without_attitude, without_interference, not_finite);
            en: "samples left out: {a} without an attitude within 0.5 s, {i} without a current or throttle value within 5 s, {n} not finite",
            zh: "被排除的样本：{a} 个在 0.5 s 内没有姿态，{i} 个在 5 s 内没有电流或油门值，{n} 个不是有限数";
        NoInterference => "flight.no_interference",
            en: "the log has no battery current nor throttle: the motors' interference is not fitted",
            zh: "日志中没有电池电流或油门：未拟合电机干扰";
        Throttle { source: String } => "flight.throttle",
            en: "no battery current was logged, so the interference is fitted against the throttle ({source})",
            zh: "日志未记录电池电流，因此按油门（{source}）拟合干扰";
        OrientationKept { configured: String, best: String, ratio: f64 } => "flight.orientation_kept",
            en: "the data fit the mounting {best} best, but only {ratio:.2}× better than the next: the configured {configured} is kept",
            zh: "数据与安装方向 {best} 最吻合，但仅比次优好 {ratio:.2} 倍：保留已配置的 {configured}";
        OrientationWrong { configured: String, best: String, ratio: f64 } => "flight.orientation_wrong",
            en: "the magnetometer is mounted {best}, not {configured} as configured ({ratio:.1}× better than the next rotation): the fits use {best}",
            zh: "磁力计的安装方向是 {best}，而非配置的 {configured}（比次优旋转好 {ratio:.1} 倍）：拟合使用 {best}";
        InternalRotation { best: String } => "flight.internal_rotation",
            en: "the internal magnetometer fits the rotation {best} best: it follows the board's rotation (SENS_BOARD_ROT or AHRS_ORIENTATION), which also turns the IMU, so no rotation is proposed; check how the board is mounted",
            zh: "内置磁力计与旋转 {best} 最吻合：它随飞控板旋转（SENS_BOARD_ROT 或 AHRS_ORIENTATION），该参数也会旋转 IMU，因此不建议旋转；请检查飞控板的安装方向";
        PowerNotUndone => "flight.power_not_undone",
            en: "PX4 had compensated this magnetometer for power (CAL_MAG_COMP_TYP): that is not undone, so the interference found is a correction to it",
            zh: "PX4 已对该磁力计做了功率补偿（CAL_MAG_COMP_TYP）：这部分未被撤销，因此求得的干扰是对其的修正";
        FieldStrength { ratio: f64 } => "flight.field_strength",
            en: "the magnetometer reads {ratio:.3}× the World Magnetic Model's field, outside 1/1.5 … 1.5: wrong units, a strong disturbance near the sensor, or the wrong place or date",
            zh: "磁力计读数为世界地磁模型场强的 {ratio:.3} 倍，超出 1/1.5 … 1.5：单位错误、传感器附近有强干扰，或地点、日期有误";
        Undetermined { parameters: String } => "flight.undetermined",
            en: "no fit determines all its parameters ({parameters} are left undetermined): fly turns, climbs and banks so the vehicle faces more directions",
            zh: "没有一个拟合能确定其全部参数（{parameters} 无法确定）：请飞转弯、爬升和倾斜，使飞行器朝向更多方向";
        PoorFit { rms_percent: f64 } => "flight.poor_fit",
            en: "the calibrated field still differs from the model's by {rms_percent:.1}% RMS: the attitude, the place, or a disturbance does not match",
            zh: "校准后的磁场与模型仍相差 {rms_percent:.1}%（均方根）：姿态、地点或干扰与之不符";
        NoCoverage { percent: f64 } => "flight.no_coverage",
            en: "the flight covers only {percent:.0}% of the attitudes (5% at least, 30% or more is good): the vehicle hardly turned, so the offsets cannot be told from the field; fly turns, climbs and banks, or calibrate on the ground",
            zh: "飞行只覆盖了 {percent:.0}% 的姿态（至少 5%，30% 以上为好）：飞行器几乎没有转动，无法区分偏置与地磁场；请飞转弯、爬升和倾斜，或在地面校准";
        LowCoverage { percent: f64 } => "flight.low_coverage",
            en: "the flight covers {percent:.0}% of the attitudes (30% or more is good): the scales and soft iron are weakly determined",
            zh: "飞行只覆盖了 {percent:.0}% 的姿态（30% 以上为好）：比例因子和软磁参数的约束较弱";
        HeadingError { after_deg: f64 } => "flight.heading_error",
            en: "the heading from the calibrated compass differs from the log's yaw by {after_deg:.1}° RMS (more than 10°)",
            zh: "校准后罗盘航向与日志偏航角相差 {after_deg:.1}°（均方根，超过 10°）";
        Pass { rms_mgauss: f64, heading_deg: f64 } => "flight.pass",
            en: "the compass is calibrated: the field error is {rms_mgauss:.1} mG RMS and the heading agrees with the log's yaw to {heading_deg:.1}° RMS",
            zh: "罗盘已校准：磁场误差均方根为 {rms_mgauss:.1} mG，航向与日志偏航角的均方根差为 {heading_deg:.1}°";
    }
}

/// How to run [`calibrate_flight`].
#[derive(Debug, Clone, Default, PartialEq)]
pub struct FlightOptions {
    /// Where and when, instead of the log's GPS.
    pub place: Option<Place>,
    /// Keep the configured mounting even when the data say otherwise.
    pub keep_orientation: bool,
    /// Do not fit the current or throttle term.
    pub no_interference: bool,
}

/// The mounting search ([module docs](self)).
#[derive(Debug, Clone, PartialEq, Serialize, TS)]
pub struct OrientationSearch {
    pub configured: u8,
    pub configured_name: String,
    pub best: u8,
    pub best_name: String,
    pub second: u8,
    pub second_name: String,
    /// The next rotation's cost over the best's.
    pub ratio: f64,
    /// The best right-angle rotation's margin over the next right-angle one.
    pub right_angle_ratio: f64,
    /// The best beats the others by ArduPilot's margins.
    pub confident: bool,
    /// The rotation the fits use.
    pub used: u8,
    pub used_name: String,
    /// Each rotation tried and the RMS of its fit (gauss), best first.
    pub tried: Vec<(u8, f64)>,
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

/// What the in-flight calibration found.
#[derive(Debug, Clone, PartialEq, Serialize, TS)]
pub struct FlightCalibration {
    pub autopilot: String,
    /// The magnetometer read (topic or message) and its instance.
    pub topic: String,
    pub instance: u8,
    pub attitude_source: String,
    pub place: Place,
    /// `gps` or `given`.
    pub place_source: String,
    pub field: EarthField,
    pub samples_total: usize,
    pub samples_used: usize,
    /// The interference series fitted against (`battery_status.current_a`, …) and its unit.
    pub interference_source: Option<String>,
    pub interference_unit: Option<String>,
    pub orientation: OrientationSearch,
    pub fits: Vec<VectorFit>,
    /// Index into `fits`.
    pub proposed: usize,
    pub checks: FlightChecks,
    pub verdict: Verdict,
    pub notes: Vec<Note>,
    /// The board parameters for the proposed fit (empty on a Fail, `withheld` says why).
    pub px4_params: Vec<(String, f64)>,
    pub ardupilot_params: Vec<(String, f64)>,
    /// Every fit's parameters, in the order of `fits`, for a user who picks another one
    /// (empty on a Fail).
    pub params_by_fit: Vec<FitParams>,
    pub withheld: Option<Note>,
}

/// One fit's parameters for both autopilots.
#[derive(Debug, Clone, PartialEq, Serialize, TS)]
pub struct FitParams {
    pub px4: Vec<(String, f64)>,
    pub ardupilot: Vec<(String, f64)>,
}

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

/// ArduPilot's suffix of instance `n` (`""`, `"2"`, `"3"`).
fn ardupilot_suffix(n: u8) -> String {
    if n == 0 {
        String::new()
    } else {
        (u16::from(n) + 1).to_string()
    }
}

/// The raw samples (sensor frame), the configured mounting, its id, whether it is an
/// internal magnetometer's, and the log's calibration ([module docs](self), step 1).
#[allow(clippy::type_complexity)]
fn raw_field(
    series: &FlightSeries,
    notes: &mut Vec<Note>,
) -> Result<(Vec<Vector3<f64>>, Mounting, bool, (Matrix3<f64>, Vector3<f64>)), FlightError> {
    let p = &series.parameters;
    let mag = &series.mag;
    let logged = mag.samples.vectors(0);
    let get = |name: &str| p.get(name).copied();
    match series.autopilot {
        Autopilot::Px4 => {
            let n = mag.calibration_instance.unwrap_or(mag.instance);
            let rot = get(&format!("CAL_MAG{n}_ROT")).unwrap_or(-1.0);
            let internal = rot < 0.0;
            let id = if internal { get("SENS_BOARD_ROT").unwrap_or(0.0) } else { rot };
            let mounting = Mounting::of(Autopilot::Px4, id as u8)
                .unwrap_or(Mounting::of(Autopilot::Px4, 0).expect("id 0"));
            let r0 = mounting.matrix();
            let (cal, raw) = if mag.calibrated {
                let cal = MagCal::from_params(&mag.calibration, 0).unwrap_or_default();
                let s_inv = cal.matrix().try_inverse().ok_or(FlightError::BadCalibration)?;
                let off = Vector3::from(cal.off);
                if get("CAL_MAG_COMP_TYP").is_some_and(|t| t != 0.0) {
                    notes.push(Note::of(&FlightNote::PowerNotUndone));
                }
                (cal, logged.iter().map(|v| s_inv * (r0.transpose() * v) + off).collect())
            } else {
                (MagCal::from_params(p, n).unwrap_or_default(), logged)
            };
            Ok((raw, mounting, internal, (cal.matrix(), Vector3::from(cal.off))))
        }
        Autopilot::ArduPilot => {
            let s = ardupilot_suffix(mag.instance);
            let external_name =
                if s.is_empty() { "COMPASS_EXTERNAL".to_string() } else { format!("COMPASS_EXTERN{s}") };
            let internal = get(&external_name).is_none_or(|v| v == 0.0);
            let id = if internal { 0.0 } else { get(&format!("COMPASS_ORIENT{s}")).unwrap_or(0.0) };
            let mounting = Mounting::of(Autopilot::ArduPilot, id as u8)
                .unwrap_or(Mounting::of(Autopilot::ArduPilot, 0).expect("id 0"));
            let r0 = mounting.matrix();
            let cal = MagCal::from_params(&mag.calibration, 0).unwrap_or_default();
            let m0 = cal.matrix();
            let m_inv = m0.try_inverse().ok_or(FlightError::BadCalibration)?;
            let off = Vector3::from(cal.off);
            let raw = logged.iter().map(|v| r0.transpose() * (m_inv * v + off)).collect();
            // M₀ (R₀ m − OFF) = R₀ (R₀ᵀ M₀ R₀) (m − R₀ᵀ OFF).
            Ok((raw, mounting, internal, (r0.transpose() * m0 * r0, r0.transpose() * off)))
        }
    }
}

/// The place: the given one, else the median fix and the first fix's date.
fn place_of(series: &FlightSeries, options: &FlightOptions) -> Result<(Place, &'static str), FlightError> {
    if let Some(p) = options.place {
        return Ok((p, "given"));
    }
    let dated = series.fixes.iter().find_map(|f| f.utc_us).ok_or(FlightError::NoFix)?;
    let median = |f: fn(&crate::io::flight::Fix) -> f64| {
        let mut v: Vec<f64> = series.fixes.iter().map(f).filter(|x| x.is_finite()).collect();
        v.sort_by(f64::total_cmp);
        v.get(v.len() / 2).copied().unwrap_or(f64::NAN)
    };
    let days = (dated / 86_400_000_000) as i64;
    let (year, month, day) = civil_from_days(days);
    let place = Place {
        latitude_deg: median(|f| f.latitude_deg),
        longitude_deg: median(|f| f.longitude_deg),
        height_m: median(|f| f.height_m),
        year,
        month,
        day,
    };
    Ok((place, "gps"))
}

/// The proleptic Gregorian date of a day count from 1970-01-01 (Hinnant's algorithm).
fn civil_from_days(z: i64) -> (u16, u8, u8) {
    let z = z + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let day = doy - (153 * mp + 2) / 5 + 1;
    let month = if mp < 10 { mp + 3 } else { mp - 9 };
    let year = yoe + era * 400 + i64::from(month <= 2);
    (year.clamp(0, i64::from(u16::MAX)) as u16, month as u8, day as u8)
}

/// The interference series: the current when it is ever non-zero, else the throttle.
fn interference_of<'a>(
    series: &'a FlightSeries,
    options: &FlightOptions,
) -> Option<(&'a Series, &'static str)> {
    let used = |s: &Series| s.values.iter().any(|v| v.is_finite() && *v != 0.0);
    if options.no_interference {
        None
    } else if used(&series.current) {
        Some((&series.current, "A"))
    } else if used(&series.throttle) {
        Some((&series.throttle, "throttle"))
    } else {
        None
    }
}

/// Mounting search ([module docs](self), step 3).
fn search(autopilot: Autopilot, moments: &Moments, configured: Mounting) -> (OrientationSearch, Mounting) {
    let scale = Variant { stage: Stage::Scale, interference: false };
    let mut tried: Vec<(Mounting, f64)> = Mounting::searched(autopilot)
        .into_iter()
        .map(|m| {
            let f = vector::fit(&moments.in_sensor_frame(&m.matrix()), scale, None);
            // A negative scale is a reflection, not a mounting.
            let k = f.params[3];
            (m, if k > 0.0 { f.rms_gauss } else { f64::INFINITY })
        })
        .collect();
    tried.sort_by(|a, b| a.1.total_cmp(&b.1));
    let (best, second) = (tried[0], tried[1]);
    let cost = |rms: f64| rms * rms;
    let ratio = cost(second.1) / cost(best.1).max(f64::MIN_POSITIVE);
    let right: Vec<&(Mounting, f64)> = tried.iter().filter(|t| t.0.is_right_angle()).collect();
    let right_angle_ratio = match (right.first(), right.get(1)) {
        (Some(a), Some(b)) => cost(b.1) / cost(a.1).max(f64::MIN_POSITIVE),
        _ => f64::NAN,
    };
    let confident = ratio > 4.0 || (best.0.is_right_angle() && right_angle_ratio > 2.0);
    let used = if confident { best.0 } else { configured };
    let name = |m: &Mounting| format!("{} ({})", m.id, m.describe());
    let search = OrientationSearch {
        configured: configured.id,
        configured_name: name(&configured),
        best: best.0.id,
        best_name: name(&best.0),
        second: second.0.id,
        second_name: name(&second.0),
        ratio,
        right_angle_ratio,
        confident,
        used: used.id,
        used_name: name(&used),
        tried: tried.iter().map(|(m, rms)| (m.id, *rms)).collect(),
    };
    (search, used)
}

/// What the mounting search says when its best is not the configured rotation.
fn orientation_note(orientation: &OrientationSearch, configured: u8, internal: bool) -> Option<Note> {
    if orientation.best == configured {
        return None;
    }
    let (configured, best, ratio) =
        (orientation.configured_name.clone(), orientation.best_name.clone(), orientation.ratio);
    Some(if internal && orientation.confident {
        Note::of(&FlightNote::InternalRotation { best })
    } else if orientation.used == orientation.best {
        Note::of(&FlightNote::OrientationWrong { configured, best, ratio })
    } else {
        Note::of(&FlightNote::OrientationKept { configured, best, ratio })
    })
}

/// The variants fitted, in the order the proposal reads them (fewest parameters first).
fn variants(interference: bool) -> Vec<Variant> {
    let mut v: Vec<Variant> =
        Stage::ALL.iter().map(|&stage| Variant { stage, interference: false }).collect();
    if interference {
        v.extend(Stage::ALL.iter().map(|&stage| Variant { stage, interference: true }));
    }
    v.sort_by_key(|v| (v.params(), v.interference));
    v
}

/// Fits every variant, each from the simplest fit before it with the same or fewer terms.
fn fit_all(moments: &Moments, interference: bool) -> Vec<VectorFit> {
    let mut fits: Vec<VectorFit> = Vec::new();
    for variant in variants(interference) {
        // The best fit nested in this one: its optimum is a point of this one's space.
        let previous = fits
            .iter()
            .filter(|f| f.variant.interference <= variant.interference && f.variant.stage <= variant.stage)
            .min_by(|a, b| a.rms_gauss.total_cmp(&b.rms_gauss));
        let start = previous.map(|f| vector::start_from(f, variant));
        fits.push(vector::fit(moments, variant, start.as_deref()));
    }
    fits
}

/// The fit the module docs propose (step 4), if any determines all its parameters.
fn propose(fits: &[VectorFit]) -> Option<usize> {
    let usable: Vec<usize> = (0..fits.len())
        .filter(|&k| fits[k].undetermined.is_empty() && fits[k].rms_gauss.is_finite())
        .collect();
    let best = usable.iter().map(|&k| fits[k].rms_gauss).fold(f64::INFINITY, f64::min);
    usable.into_iter().find(|&k| fits[k].rms_gauss <= 1.1 * best)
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

/// PX4's and ArduPilot's parameters for `fit` under `mounting`; no rotation for an
/// internal magnetometer, which follows the board's.
fn board_params(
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

/// What the alignment left out, and which interference series is fitted.
fn alignment_notes(
    aligned: &Aligned,
    unit: Option<&str>,
    options: &FlightOptions,
    source: &str,
) -> Vec<Note> {
    let mut notes = Vec::new();
    if aligned.without_attitude + aligned.without_interference + aligned.not_finite > 0 {
        notes.push(Note::of(&FlightNote::LeftOut {
            without_attitude: aligned.without_attitude,
            without_interference: aligned.without_interference,
            not_finite: aligned.not_finite,
        }));
    }
    match unit {
        None if !options.no_interference => notes.push(Note::of(&FlightNote::NoInterference)),
        Some("throttle") => notes.push(Note::of(&FlightNote::Throttle { source: source.to_string() })),
        _ => {}
    }
    notes
}

/// Calibrates the flight's compass against the World Magnetic Model ([module docs](self)).
pub fn calibrate_flight(
    series: &FlightSeries,
    options: &FlightOptions,
) -> Result<(FlightCalibration, FlightData), FlightError> {
    if series.attitude_t_us.is_empty() {
        let topic = match series.autopilot {
            Autopilot::Px4 => "vehicle_attitude",
            Autopilot::ArduPilot => "ATT / XKQ",
        };
        return Err(FlightError::NoAttitude { topic: topic.into() });
    }
    let (place, place_source) = place_of(series, options)?;
    let field = earth_field(&place)?;
    let mut notes = Vec::new();
    let (raw, configured, internal, (s0, o0)) = raw_field(series, &mut notes)?;
    let interference = interference_of(series, options);
    let empty = Series::default();
    let (u_series, unit) = interference.map_or((&empty, None), |(s, unit)| (s, Some(unit)));
    let t_us = series.mag.samples.timestamps_us.clone().unwrap_or_default();
    let ned = Vector3::from(field.ned_gauss);
    let aligned = align(&t_us, &raw, &series.attitude_t_us, &series.attitude_q, ned, u_series);
    let total = raw.len();
    if aligned.raw.len() < MIN_SAMPLES {
        return Err(FlightError::TooFewSamples {
            kept: aligned.raw.len(),
            total,
            without_attitude: aligned.without_attitude,
            minimum: MIN_SAMPLES,
        });
    }
    notes.extend(alignment_notes(&aligned, unit, options, &u_series.source));
    let moments = Moments::gather(&aligned.raw, &aligned.expected, &aligned.interference, &aligned.weight);
    let (mut orientation, mut mounting) = search(series.autopilot, &moments, configured);
    if options.keep_orientation || (internal && orientation.used != configured.id) {
        mounting = configured;
        orientation.used = configured.id;
        orientation.used_name = orientation.configured_name.clone();
    }
    notes.extend(orientation_note(&orientation, configured.id, internal));
    let sensor_moments = moments.in_sensor_frame(&mounting.matrix());
    let fits = fit_all(&sensor_moments, unit.is_some());
    let data = FlightData {
        aligned,
        mounting: mounting.matrix(),
        before: (configured.matrix(), s0, o0),
        declination_rad: field.declination_deg.to_radians(),
    };
    let proposed = propose(&fits);
    let shown = proposed.unwrap_or(0);
    let checks = checks(&data, &field, &fits, shown);
    let verdict = verdict(&checks, &fits, proposed, field.intensity_gauss);
    let (params_by_fit, withheld) = if verdict.level == Level::Fail {
        (Vec::new(), Some(verdict.reason.clone()))
    } else {
        (fits.iter().map(|f| board_params(series, f, &mounting, internal, unit)).collect(), None)
    };
    let (px4_params, ardupilot_params) =
        params_by_fit.get(shown).map_or((Vec::new(), Vec::new()), |p| (p.px4.clone(), p.ardupilot.clone()));
    let calibration = FlightCalibration {
        autopilot: if series.autopilot == Autopilot::Px4 { "px4" } else { "ardupilot" }.into(),
        topic: series.mag.topic.clone(),
        instance: series.mag.instance,
        attitude_source: series.attitude_source.clone(),
        place,
        place_source: place_source.into(),
        field,
        samples_total: total,
        samples_used: data.aligned.raw.len(),
        interference_source: interference.map(|(s, _)| s.source.clone()),
        interference_unit: unit.map(String::from),
        orientation,
        fits,
        proposed: shown,
        checks,
        verdict,
        notes,
        px4_params,
        ardupilot_params,
        params_by_fit,
        withheld,
    };
    Ok((calibration, data))
}

/// The verdict's numbers for the fit `shown` ([module docs](self), step 5).
fn checks(data: &FlightData, field: &EarthField, fits: &[VectorFit], shown: usize) -> FlightChecks {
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
fn verdict(checks: &FlightChecks, fits: &[VectorFit], proposed: Option<usize>, intensity: f64) -> Verdict {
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

/// The parameters of `names` in `params`, for a test or a caller that applies them.
pub fn param_map(params: &[(String, f64)]) -> BTreeMap<String, f64> {
    params.iter().cloned().collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::io::flight::Fix;
    use crate::io::ulog::{Sensor, TopicRead};
    use crate::samples::Samples;
    use nalgebra::UnitQuaternion;

    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    const PLACE: Place =
        Place { latitude_deg: 47.4, longitude_deg: 8.5, height_m: 500.0, year: 2025, month: 6, day: 1 };

    /// A truth: offsets, soft iron, interference per ampere, the mounting's id.
    struct Truth {
        b: Vector3<f64>,
        m: Matrix3<f64>,
        c: Vector3<f64>,
        mounting: u8,
    }

    /// Two minutes at 50 Hz of turns, banks and climbs, the raw `sensor_mag` of a sensor
    /// with `truth` (no noise), the attitude at 100 Hz, a 3D fix with a date, the current.
    fn flight(autopilot: Autopilot, truth: &Truth, parameters: &[(&str, f64)]) -> FlightSeries {
        let field = earth_field(&PLACE).unwrap();
        let ned = Vector3::from(field.ned_gauss);
        let r = Mounting::of(autopilot, truth.mounting).unwrap().matrix();
        let inverse = truth.m.try_inverse().unwrap();
        let attitude = |t: f64| {
            UnitQuaternion::from_euler_angles(1.0 * (0.31 * t).sin(), 0.7 * (0.17 * t).cos(), 0.4 * t)
        };
        let current = |t: f64| 12.0 + 10.0 * (0.23 * t).sin();
        let (mut values, mut stamps) = (Vec::new(), Vec::new());
        for k in 0..6000 {
            let t = k as f64 / 50.0;
            let e = attitude(t).inverse_transform_vector(&ned);
            let m = inverse * (r.transpose() * e) - truth.b + truth.c * current(t);
            values.extend(m.iter());
            stamps.push((t * 1e6) as u64 + 5);
        }
        let (mut att_t, mut att_q, mut cur_t, mut cur_v) = (vec![], vec![], vec![], vec![]);
        for k in 0..12_001 {
            let t = k as f64 / 100.0;
            let q = attitude(t);
            att_t.push((t * 1e6) as u64);
            att_q.push([q.w, q.i, q.j, q.k]);
            cur_t.push((t * 1e6) as u64);
            cur_v.push(current(t));
        }
        let mag = TopicRead {
            topic: "sensor_mag".into(),
            sensor: Sensor::Mag,
            instance: 0,
            other_instances: vec![],
            topics: vec![],
            calibrated: false,
            fields: vec![],
            rate_hz: Some(50.0),
            parameters: BTreeMap::new(),
            calibration: BTreeMap::new(),
            calibration_instance: None,
            dropouts: 0,
            note: Note::new("test", "", ""),
            notes: vec![],
            samples: Samples { fields: 3, values, timestamps_us: Some(stamps) },
        };
        FlightSeries {
            autopilot,
            mag,
            attitude_source: "vehicle_attitude".into(),
            attitude_t_us: att_t,
            attitude_q: att_q,
            fixes: vec![Fix {
                t_us: 0,
                latitude_deg: PLACE.latitude_deg,
                longitude_deg: PLACE.longitude_deg,
                height_m: PLACE.height_m,
                utc_us: Some(1_748_736_000_000_000 + 3_600_000_000),
            }],
            current: Series { source: "battery_status.current_a".into(), t_us: cur_t, values: cur_v },
            throttle: Series::default(),
            parameters: parameters.iter().map(|(n, v)| (n.to_string(), *v)).collect(),
        }
    }

    fn truth() -> Truth {
        Truth {
            b: Vector3::new(0.08, -0.05, 0.12),
            m: Matrix3::new(1.06, 0.03, -0.02, 0.03, 0.95, 0.01, -0.02, 0.01, 1.02),
            c: Vector3::new(2e-3, -1e-3, 3e-3),
            mounting: 2,
        }
    }

    #[test]
    fn the_mounting_soft_iron_and_interference_are_found_and_the_date_read() {
        let t = truth();
        let series = flight(Autopilot::Px4, &t, &[("CAL_MAG0_ROT", 0.0)]);
        let (cal, _) = calibrate_flight(&series, &FlightOptions::default()).unwrap();
        assert_eq!((cal.place.year, cal.place.month, cal.place.day), (2025, 6, 1));
        assert_eq!(cal.place_source, "gps");
        let o = &cal.orientation;
        assert_eq!((o.configured, o.best, o.used), (0, 2, 2));
        assert!(o.confident && o.ratio > 4.0, "{o:?}");
        assert!(cal.notes.iter().any(|n| n.code == "flight.orientation_wrong"));
        let f = &cal.fits[cal.proposed];
        assert_eq!(f.variant, Variant { stage: Stage::SoftIron, interference: true });
        assert!((Vector3::from(f.offsets) - t.b).norm() < 1e-6, "{:?}", f.offsets);
        assert!((Matrix3::from(f.matrix).transpose() - t.m).norm() < 1e-6);
        assert!((Vector3::from(f.interference) - t.c).norm() < 1e-8);
        assert_eq!(cal.verdict.level, Level::Pass, "{:?}", cal.verdict);
        assert!(cal.checks.heading_rms_after_deg < 0.01 && cal.checks.heading_rms_before_deg > 30.0);
        assert!((cal.checks.field_ratio.unwrap() - 1.0).abs() < 0.1);
        assert!(cal.checks.interference_correlation.unwrap() > 0.3);
        assert_eq!(cal.fits.len(), 8);
    }

    /// PX4's `Magnetometer::Correct()`: `R (S ((m + p·COMP) − OFF))`, p in kA.
    fn px4_correct(p: &BTreeMap<String, f64>, m: Vector3<f64>, current_a: f64) -> Vector3<f64> {
        let v = |n: &str| p[&format!("CAL_MAG0_{n}")];
        let s = Matrix3::new(
            v("XSCALE"),
            v("XODIAG"),
            v("YODIAG"),
            v("XODIAG"),
            v("YSCALE"),
            v("ZODIAG"),
            v("YODIAG"),
            v("ZODIAG"),
            v("ZSCALE"),
        );
        let off = Vector3::new(v("XOFF"), v("YOFF"), v("ZOFF"));
        let comp = Vector3::new(v("XCOMP"), v("YCOMP"), v("ZCOMP"));
        assert_eq!(p["CAL_MAG_COMP_TYP"], 2.0);
        let r = Mounting::of(Autopilot::Px4, p["CAL_MAG0_ROT"] as u8).unwrap().matrix();
        r * (s * ((m + comp * (current_a * 1e-3)) - off))
    }

    /// ArduPilot's `rotate_field` then `correct_field` (milligauss): `mag += OFS; mag *=
    /// SCALE; mag = mat · mag; mag += MOT · current`.
    fn ardupilot_correct(p: &BTreeMap<String, f64>, m: Vector3<f64>, current_a: f64) -> Vector3<f64> {
        let v = |n: &str| p[&format!("COMPASS_{n}")];
        let r = Mounting::of(Autopilot::ArduPilot, v("ORIENT") as u8).unwrap().matrix();
        let mut mag = r * (m * 1000.0);
        mag += Vector3::new(v("OFS_X"), v("OFS_Y"), v("OFS_Z"));
        mag *= v("SCALE");
        let mat = Matrix3::new(
            v("DIA_X"),
            v("ODI_X"),
            v("ODI_Y"),
            v("ODI_X"),
            v("DIA_Y"),
            v("ODI_Z"),
            v("ODI_Y"),
            v("ODI_Z"),
            v("DIA_Z"),
        );
        mag = mat * mag;
        assert_eq!(v("MOTCT"), 2.0);
        mag += Vector3::new(v("MOT_X"), v("MOT_Y"), v("MOT_Z")) * current_a;
        mag / 1000.0
    }

    #[test]
    fn px4_and_ardupilot_applying_the_parameters_reproduce_the_fit() {
        for autopilot in [Autopilot::Px4, Autopilot::ArduPilot] {
            let external = [("CAL_MAG0_ROT", 0.0), ("COMPASS_EXTERNAL", 1.0), ("COMPASS_ORIENT", 0.0)];
            let series = flight(autopilot, &truth(), &external);
            let (cal, data) = calibrate_flight(&series, &FlightOptions::default()).unwrap();
            let expected = calibrated(&data, &cal.fits[cal.proposed]);
            let a = &data.aligned;
            let (px4, ap) = (param_map(&cal.px4_params), param_map(&cal.ardupilot_params));
            for k in (0..a.raw.len()).step_by(97) {
                let u = a.interference[k];
                assert!((px4_correct(&px4, a.raw[k], u) - expected[k]).norm() < 1e-12);
                assert!((ardupilot_correct(&ap, a.raw[k], u) - expected[k]).norm() < 1e-12);
                // The moments' rounding floor, 1e-6 G, is 0.1 nT.
                assert!((expected[k] - a.expected[k]).norm() < 1e-5, "{autopilot:?}");
            }
        }
    }

    #[test]
    fn without_attitude_or_fix_the_reason_is_given() {
        let mut series = flight(Autopilot::Px4, &truth(), &[]);
        series.fixes.clear();
        assert_eq!(calibrate_flight(&series, &FlightOptions::default()).unwrap_err(), FlightError::NoFix);
        let options = FlightOptions { place: Some(PLACE), ..FlightOptions::default() };
        assert_eq!(calibrate_flight(&series, &options).unwrap().0.place_source, "given");
        series.attitude_t_us.clear();
        series.attitude_q.clear();
        let err = calibrate_flight(&series, &options).unwrap_err();
        assert_eq!(err, FlightError::NoAttitude { topic: "vehicle_attitude".into() });
    }

    #[test]
    fn the_calendar_date_of_a_day_count() {
        assert_eq!(civil_from_days(0), (1970, 1, 1));
        assert_eq!(civil_from_days(20_240), (2025, 6, 1));
        assert_eq!(civil_from_days(19_782), (2024, 2, 29));
    }
}
