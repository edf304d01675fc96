//! What each field of a table is ([`classify`]), read from its statistics, with the reason
//! in both languages: the page's file panel and `calib info` show it, and the experiments
//! pick their fields from it (an explicit `--fields` / `--points-fields` choice wins).
//!
//! The fields are walked from the first; at each one, in this order:
//!
//! 1. **time**: a single field that never decreases, rises from its first to its last
//!    record, and increases at least at every other record (≥ [`MIN_RECORDS`] records);
//! 2. a **3-vector** of this field and the next two, judged on the norms `‖x_k‖` of the
//!    finite records (mean `m`, coefficient of variation `cv = std/m`), the mean vector
//!    `μ` and the RMS norm `r`:
//!    - **logged feature points**: zero except at a few records (at least one, at most a
//!      quarter of them: [`is_sparse`]), as the course logger writes rows 4–6;
//!    - **constant**: the same vector in every record;
//!    - **raw counts**: whole numbers, `m > 100` (far from g in m/s² and from the Earth's
//!      field in gauss), `cv < 0.5`: a sensor's ADC counts (imu_tk's data, `≈ 33,000` at
//!      rest);
//!    - **accelerometer**: `5 ≤ m ≤ 15` (≈ g in m/s²), `cv < 0.5`;
//!    - **magnetometer**: `0.15 ≤ m ≤ 0.95` (the Earth's field in gauss, ArduPilot's
//!      accepted radius), `cv < 0.3` (a nearly constant field strength);
//!    - **gyroscope**: `m < 35` rad/s and either `m < 0.15` (small: a board at rest), or
//!      zero-mean (`‖μ‖ < ½ r`) with a norm that varies (`cv ≥ 0.3`, unlike a field);
//! 3. otherwise a single field: **constant** (one value throughout) or **other**.

use serde::Serialize;
use ts_rs::TS;

use crate::lang::{Note, Params};
use crate::par::by_records;
use crate::params;
use crate::samples::Samples;

/// Fewest records for a field to be read as time.
pub const MIN_RECORDS: usize = 10;
/// Logged points: at most this share of the records may be non-zero.
pub const SPARSE_SHARE: f64 = 0.25;
/// Norms above this, in whole numbers, are raw counts.
const COUNTS_MIN_NORM: f64 = 100.0;
/// Accelerometer mean norm range, m/s² (≈ g).
const ACC_NORM: (f64, f64) = (5.0, 15.0);
/// Magnetometer mean norm range, gauss.
const MAG_NORM: (f64, f64) = (0.15, 0.95);
/// Largest mean norm of a gyroscope, rad/s (2000°/s).
const GYRO_MAX_NORM: f64 = 35.0;
/// Below this mean norm a varying vector is small enough to be a gyroscope at rest.
const GYRO_SMALL_NORM: f64 = 0.15;

/// What a field, or a group of three, holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, TS)]
#[serde(rename_all = "snake_case")]
pub enum Role {
    /// A 3-vector of norm ≈ g (m/s²).
    Accelerometer,
    /// A 3-vector of norm 0.15–0.95 (gauss).
    Magnetometer,
    /// A small or zero-mean 3-vector (rad/s).
    Gyroscope,
    /// A 3-vector of whole numbers with a large, nearly constant norm: ADC counts.
    Counts,
    /// A 3-vector that is zero except at a few records: logged feature points.
    LoggedPoints,
    /// A single field that increases: time or a counter.
    Time,
    /// The same value(s) in every record.
    Constant,
    /// None of the above.
    Other,
}

impl Role {
    /// True for the roles that are a 3-axis sensor the fit can use.
    pub fn is_sensor(self) -> bool {
        matches!(self, Role::Accelerometer | Role::Magnetometer | Role::Counts)
    }
}

/// A field or a group of three fields, with its role and why.
#[derive(Debug, Clone, PartialEq, Serialize, TS)]
pub struct FieldRole {
    /// First field, 0-based (the page and `calib` print it 1-based).
    pub first: usize,
    /// 1 or 3 fields.
    pub count: usize,
    pub role: Role,
    /// Why, with the statistics quoted.
    pub reason: Note,
}

/// The statistics of a 3-vector's finite records.
#[derive(Debug, Clone, Copy, PartialEq)]
struct VectorStats {
    records: usize,
    mean_norm: f64,
    cv: f64,
    mean_vector: f64,
    rms: f64,
    nonzero: usize,
    integers: bool,
    constant: bool,
}

/// The sums behind [`VectorStats`] over some records.
#[derive(Default)]
struct VectorSums {
    n: usize,
    sum: f64,
    sum2: f64,
    mean: [f64; 3],
    nonzero: usize,
    integers: bool,
    constant: bool,
}

impl VectorSums {
    /// The sums of the records in `values` (`fields` values each): `start` is the first
    /// record's vector, which a constant log repeats.
    fn of(values: &[f64], fields: usize, first: usize, start: &[f64]) -> VectorSums {
        let mut s = VectorSums { integers: true, constant: true, ..VectorSums::default() };
        for r in values.chunks_exact(fields) {
            let v = &r[first..first + 3];
            if v.iter().any(|x| *x != 0.0) {
                s.nonzero += 1;
            }
            // Once false, neither test is made again (most logs fail both at their first records).
            if s.constant && v != start {
                s.constant = false;
            }
            if !v.iter().all(|x| x.is_finite()) {
                continue;
            }
            // A whole number survives the round trip through i64 (counts are far below 2⁶³);
            // the cast is one instruction where `fract` is a libm call on every value.
            if s.integers {
                s.integers = v.iter().all(|&x| x as i64 as f64 == x);
            }
            let norm2 = v.iter().map(|x| x * x).sum::<f64>();
            s.n += 1;
            s.sum += norm2.sqrt();
            s.sum2 += norm2;
            for (m, x) in s.mean.iter_mut().zip(v) {
                *m += x;
            }
        }
        s
    }

    fn merge(mut self, other: &VectorSums) -> VectorSums {
        self.n += other.n;
        self.sum += other.sum;
        self.sum2 += other.sum2;
        for (m, o) in self.mean.iter_mut().zip(other.mean) {
            *m += o;
        }
        self.nonzero += other.nonzero;
        self.integers &= other.integers;
        self.constant &= other.constant;
        self
    }
}

fn vector_stats(samples: &Samples, first: usize) -> Option<VectorStats> {
    if first + 3 > samples.fields {
        return None;
    }
    let start = samples.record(0)?.get(first..first + 3)?;
    // By chunks of records (every core natively): a 1e6-sample log is read in one pass.
    let parts = by_records(&samples.values, samples.fields, |values| {
        VectorSums::of(values, samples.fields, first, start)
    });
    let empty = VectorSums { integers: true, constant: true, ..VectorSums::default() };
    let VectorSums { n, sum, sum2, mean, nonzero, integers, constant } =
        parts.iter().fold(empty, VectorSums::merge);
    if n == 0 {
        return None;
    }
    let nf = n as f64;
    let mean_norm = sum / nf;
    let var = (sum2 / nf - mean_norm * mean_norm).max(0.0);
    let cv = if mean_norm > 0.0 { var.sqrt() / mean_norm } else { f64::INFINITY };
    let mean_vector = mean.iter().map(|m| (m / nf) * (m / nf)).sum::<f64>().sqrt();
    Some(VectorStats {
        records: samples.len(),
        mean_norm,
        cv,
        mean_vector,
        rms: (sum2 / nf).sqrt(),
        nonzero,
        integers,
        constant,
    })
}

/// True when fields `first..first + 3` are zero except at a few records (at least one,
/// at most [`SPARSE_SHARE`] of them): the course logger's rows 4–6.
pub fn is_sparse(samples: &Samples, first: usize) -> bool {
    if first + 3 > samples.fields || samples.is_empty() {
        return false;
    }
    let nonzero = samples.records().filter(|r| r[first..first + 3].iter().any(|x| *x != 0.0)).count();
    sparse(nonzero, samples.len())
}

/// Whether `nonzero` of `records` is a few: at least one, at most [`SPARSE_SHARE`].
fn sparse(nonzero: usize, records: usize) -> bool {
    nonzero >= 1 && nonzero as f64 <= SPARSE_SHARE * records as f64
}

/// 1-based field range for a sentence: `"4–6"` or `"9"`.
pub fn label(first: usize, count: usize) -> String {
    if count <= 1 {
        format!("{}", first + 1)
    } else {
        format!("{}–{}", first + 1, first + count)
    }
}

/// The role of fields `first..first + 3` as a 3-vector, or `None` when they are none of
/// the vector roles.
pub fn classify_vector(samples: &Samples, first: usize) -> Option<FieldRole> {
    let s = vector_stats(samples, first)?;
    let (m, cv) = (s.mean_norm, s.cv);
    let note = |role: Role, message: fn(String, VectorStats) -> RoleNote| FieldRole {
        first,
        count: 3,
        role,
        reason: Note::of(&message(label(first, 3), s)),
    };
    // The statistics' own count of non-zero records: no second pass over the log.
    if sparse(s.nonzero, s.records) {
        return Some(note(Role::LoggedPoints, |fields, stats| RoleNote::LoggedPoints { fields, stats }));
    }
    if s.constant {
        return Some(note(Role::Constant, |fields, stats| RoleNote::ConstantVector { fields, stats }));
    }
    if s.integers && m > COUNTS_MIN_NORM && cv < 0.5 {
        return Some(note(Role::Counts, |fields, stats| RoleNote::Counts { fields, stats }));
    }
    if (ACC_NORM.0..=ACC_NORM.1).contains(&m) && cv < 0.5 {
        return Some(note(Role::Accelerometer, |fields, stats| RoleNote::Accelerometer { fields, stats }));
    }
    if (MAG_NORM.0..=MAG_NORM.1).contains(&m) && cv < 0.3 {
        return Some(note(Role::Magnetometer, |fields, stats| RoleNote::Magnetometer { fields, stats }));
    }
    let zero_mean = s.mean_vector < 0.5 * s.rms && cv >= 0.3;
    if m < GYRO_MAX_NORM && (m < GYRO_SMALL_NORM || zero_mean) {
        return Some(note(Role::Gyroscope, |fields, stats| RoleNote::Gyroscope { fields, stats }));
    }
    None
}

/// A vector's statistics as the values its role's reason quotes.
fn vector_params(fields: &str, s: &VectorStats) -> Params {
    params! {
        "fields" => fields, "mean_norm" => s.mean_norm, "cv" => s.cv, "records" => s.records, "nonzero" => s.nonzero
    }
}

crate::messages! {
    /// Why fields have the role they are given; a vector's reasons quote its statistics.
    #[derive(Debug, Clone, PartialEq)]
    enum RoleNote about File {
        /// Zero but at a few records.
        LoggedPoints { fields: String, stats: VectorStats } => "roles.logged_points",
            let (k, n) = (stats.nonzero, stats.records);
            en: "zero except at {k} of {n} records: feature points logged by the capture",
            zh: "除 {n} 条记录中的 {k} 条外均为零：采集时记录的特征点",
            params = vector_params(fields, stats);
        /// One vector throughout.
        ConstantVector { fields: String, stats: VectorStats } => "roles.constant_vector",
            let (m, n) = (stats.mean_norm, stats.records);
            en: "the same vector in all {n} records (norm {m:.4}): nothing measured",
            zh: "全部 {n} 条记录都是同一个向量（模长 {m:.4}）：没有测量内容",
            params = vector_params(fields, stats);
        /// Whole numbers of a nearly constant, large norm.
        Counts { fields: String, stats: VectorStats } => "roles.counts",
            let (m, percent) = (stats.mean_norm, 100.0 * stats.cv);
            en: "whole numbers with a nearly constant norm of {m:.0} (varies by {percent:.1}%), far from g in m/s² and from the Earth's field in gauss: a sensor's raw counts",
            zh: "整数，模长约为 {m:.0} 且几乎不变（变化 {percent:.1}%），远离以 m/s² 计的 g 和以高斯计的地磁场：传感器的原始计数",
            params = vector_params(fields, stats);
        /// A norm near g.
        Accelerometer { fields: String, stats: VectorStats } => "roles.accelerometer",
            let (m, percent) = (stats.mean_norm, 100.0 * stats.cv);
            en: "mean norm {m:.3} ≈ g in m/s² (varies by {percent:.1}%): an accelerometer",
            zh: "平均模长 {m:.3}，约等于以 m/s² 计的 g（变化 {percent:.1}%）：加速度计",
            params = vector_params(fields, stats);
        /// A nearly constant norm of the Earth's field in gauss.
        Magnetometer { fields: String, stats: VectorStats } => "roles.magnetometer",
            let (m, percent) = (stats.mean_norm, 100.0 * stats.cv);
            en: "mean norm {m:.3}, the Earth's field in gauss (0.15–0.95), nearly constant (varies by {percent:.1}%): a magnetometer",
            zh: "平均模长 {m:.3}，为以高斯计的地磁场（0.15–0.95），且几乎不变（变化 {percent:.1}%）：磁力计",
            params = vector_params(fields, stats);
        /// Small values centred on zero.
        Gyroscope { fields: String, stats: VectorStats } => "roles.gyroscope",
            let (m, mu) = (stats.mean_norm, stats.mean_vector);
            en: "small and centred on zero (mean norm {m:.3}, mean vector {mu:.3}): a gyroscope in rad/s",
            zh: "数值小且以零为中心（平均模长 {m:.3}，平均向量 {mu:.3}）：以 rad/s 计的陀螺仪",
            params = vector_params(fields, stats);
        /// A single field that rises monotonically.
        Time { fields: String, first: f64, last: f64, min: f64, max: f64 } => "roles.time",
            let (a, b) = (first, last);
            en: "rises monotonically from {a} to {b}: time or a record counter",
            zh: "从 {a} 单调增加到 {b}：时间或记录计数器";
        /// A single field that never changes.
        Constant { fields: String, first: f64, last: f64, min: f64, max: f64 } => "roles.constant",
            let lo = min;
            en: "always {lo}: nothing measured",
            zh: "始终为 {lo}：没有测量内容";
        /// Any other single field.
        Other { fields: String, first: f64, last: f64, min: f64, max: f64 } => "roles.other",
            let (lo, hi) = (min, max);
            en: "varies from {lo:.4} to {hi:.4}, not part of a recognised 3-axis sensor (an angle, a setting, …)",
            zh: "在 {lo:.4} 到 {hi:.4} 之间变化，不属于可识别的三轴传感器（角度、设置等）";
    }
}

/// Whether a single field rises like time: see the module docs.
/// Whether `values` are a time or a counter (module docs). Streamed, and stopped at the
/// first decrease or non-finite value, so most fields are decided from their first records
/// and no column is copied.
fn is_time(values: impl IntoIterator<Item = f64>) -> bool {
    let mut values = values.into_iter();
    let Some(first) = values.next() else { return false };
    if !first.is_finite() {
        return false;
    }
    let (mut previous, mut len, mut strict) = (first, 1usize, 0usize);
    for v in values {
        if !v.is_finite() || v < previous {
            return false;
        }
        strict += usize::from(v > previous);
        previous = v;
        len += 1;
    }
    len >= MIN_RECORDS && 2 * strict >= len - 1 && previous > first
}

fn single(samples: &Samples, field: usize) -> FieldRole {
    let values = samples.row(field);
    let f = label(field, 1);
    let (lo, hi) = values
        .iter()
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(*v), b.max(*v)));
    let (first, last) =
        (values.first().copied().unwrap_or(f64::NAN), values.last().copied().unwrap_or(f64::NAN));
    let (role, reason) = if is_time(values.iter().copied()) {
        (Role::Time, RoleNote::Time { fields: f, first, last, min: lo, max: hi })
    } else if lo == hi {
        (Role::Constant, RoleNote::Constant { fields: f, first, last, min: lo, max: hi })
    } else {
        (Role::Other, RoleNote::Other { fields: f, first, last, min: lo, max: hi })
    };
    FieldRole { first: field, count: 1, role, reason: Note::of(&reason) }
}

/// The roles of every field of `samples`, in field order (module docs).
///
/// ```
/// use imucal::io::roles::{classify, Role};
/// use imucal::Samples;
///
/// // time, an accelerometer lying still with a little noise
/// let mut s = Samples::new(4);
/// for k in 0..20 {
///     s.values.extend_from_slice(&[k as f64 * 0.01, 0.01 * (k % 3) as f64, -0.02, 9.8]);
/// }
/// let roles: Vec<Role> = classify(&s).iter().map(|r| r.role).collect();
/// assert_eq!(roles, [Role::Time, Role::Accelerometer]);
/// ```
pub fn classify(samples: &Samples) -> Vec<FieldRole> {
    let mut out = Vec::new();
    if samples.is_empty() {
        return out;
    }
    let mut i = 0;
    while i < samples.fields {
        if is_time(samples.records().filter_map(|r| r.get(i).copied())) {
            out.push(single(samples, i));
            i += 1;
        } else if let Some(v) = classify_vector(samples, i) {
            i += 3;
            out.push(v);
        } else {
            out.push(single(samples, i));
            i += 1;
        }
    }
    out
}

/// The first field of the first group with `role`.
pub fn find(roles: &[FieldRole], role: Role) -> Option<usize> {
    roles.iter().find(|r| r.role == role).map(|r| r.first)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    /// A record of `acc` (on a turning direction), gyro, two angles and a counter.
    fn nine_fields(n: usize, points: bool) -> Samples {
        let mut s = Samples::new(if points { 6 } else { 9 });
        for k in 0..n {
            let a = k as f64 * 0.01;
            let acc = [9.8 * a.sin() * 0.3, 0.1, -9.8 * (1.0 - 0.09 * a.sin() * a.sin()).sqrt()];
            s.values.extend_from_slice(&acc);
            if points {
                let p = if k % 50 == 49 { acc } else { [0.0; 3] };
                s.values.extend_from_slice(&p);
            } else {
                let w = [0.02 * (k as f64 * 0.7).sin(), -0.3 * a.cos(), 0.01 * ((k % 7) as f64 - 3.0)];
                s.values.extend_from_slice(&w);
                s.values.extend_from_slice(&[0.3 * a.sin(), 0.05, 4.0 * k as f64]);
            }
        }
        s
    }

    #[test]
    fn a_nine_field_log_has_its_gyro_read_as_a_gyro() {
        let roles = classify(&nine_fields(400, false));
        let got: Vec<(usize, Role)> = roles.iter().map(|r| (r.first, r.role)).collect();
        assert_eq!(
            got,
            [
                (0, Role::Accelerometer),
                (3, Role::Gyroscope),
                (6, Role::Other),
                (7, Role::Constant),
                (8, Role::Time)
            ]
        );
        assert!(roles[1].reason.en.contains("gyroscope"), "{}", roles[1].reason.en);
        assert!(roles[1].reason.zh.contains("陀螺仪"));
        assert!(!is_sparse(&nine_fields(400, false), 3));
    }

    #[test]
    fn rows_4_to_6_are_points_only_when_zero_but_at_a_few_records() {
        let s = nine_fields(400, true);
        let roles = classify(&s);
        assert_eq!(roles[1].role, Role::LoggedPoints);
        assert_eq!(roles[1].reason.params["nonzero"], crate::lang::Value::Number(8.0));
        assert!(is_sparse(&s, 3));
    }

    #[test]
    fn magnetometers_counts_and_constants() {
        let mag: Vec<f64> = (0..200)
            .flat_map(|k| {
                let a = k as f64 * 0.1;
                [0.47 * a.cos() + 0.05, 0.47 * a.sin(), 0.1]
            })
            .collect();
        let s = Samples { fields: 3, values: mag, timestamps_us: None };
        assert_eq!(classify(&s)[0].role, Role::Magnetometer);
        let counts: Vec<f64> =
            (0..200).flat_map(|k| [33_000.0 + (k % 5) as f64, 32_900.0, 37_100.0 - (k % 3) as f64]).collect();
        let s = Samples { fields: 3, values: counts, timestamps_us: None };
        assert_eq!(classify(&s)[0].role, Role::Counts);
        let zero = Samples { fields: 3, values: vec![0.0; 60], timestamps_us: None };
        assert_eq!(classify(&zero)[0].role, Role::Constant);
        assert_eq!(label(3, 3), "4–6");
        assert!(classify(&Samples::new(3)).is_empty());
    }
}
