//! The sensor topics of a ULog the lab fits, as [`Samples`] ([`sensor_samples`]).
//!
//! | topic | fields | PX4's calibration |
//! |---|---|---|
//! | `sensor_accel` | `x, y, z` (m/s²) | not applied (raw) |
//! | `sensor_combined` | `accelerometer_m_s2[0..3]`, `gyro_rad[0..3]` | applied: `CAL_ACC0_*` |
//! | `sensor_mag` | `x, y, z` (gauss) | not applied (raw) |
//! | `vehicle_magnetometer` | `magnetometer_ga[0..3]` | applied: the `CAL_MAGn_*` whose `CAL_MAGn_ID` is the topic's `device_id` (before PX4 1.12, `CAL_MAG_PRIME`) |
//!
//! Without `--topic`, the raw topic is read when it was logged at 5 Hz or more, else the
//! calibrated one when it has data, else the raw one (PX4's default profile logs the raw
//! topics at 1 Hz and `sensor_combined` at full rate). Of a topic's instances (`multi_id`)
//! the first with data is read unless one is asked for; the others are named. A
//! calibrated topic carries the log's own parameters for that instance, renamed to
//! instance 0 (`CAL_MAG1_XOFF` → `CAL_MAG0_XOFF`), which the experiments undo as they undo
//! a `.params` file's. PX4 rotates a sensor after calibrating it (`SENS_BOARD_ROT`, or
//! `CAL_*n_ROT` for an external one) and may add a thermal offset (`TC_A_ENABLE`,
//! `TC_M_ENABLE`): neither is undone, and a warning says so when the log has them set.
//! Timestamps are the topic's `timestamp` (µs since boot). Parameters are float32 in the
//! log; they are shown and undone by their shortest decimal, as QGroundControl's `.params`
//! files hold them (`0.12`, not `0.119999997`).

use std::collections::BTreeMap;
use ts_rs::TS;

use serde::{Deserialize, Serialize};

use crate::io::ulog::error::UlogError;
use crate::io::ulog::format::Scalar;
use crate::io::ulog::read::Ulog;
use crate::lang::Note;
use crate::samples::Samples;

/// Below this logging rate a raw topic gives way to the calibrated one, and a warning names
/// `SDLOG_PROFILE`.
pub const MIN_RATE_HZ: f64 = 5.0;
/// PX4's `SDLOG_PROFILE` bit "Sensor comparison", which logs the raw sensors at 10 Hz.
const SENSOR_COMPARISON: u32 = 64;

/// Which sensor's topic to read.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, TS)]
#[serde(rename_all = "snake_case")]
pub enum Sensor {
    #[default]
    Acc,
    Mag,
}

/// The topic and instance asked for; `None` chooses as the module docs say.
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize, Deserialize, TS)]
#[serde(default)]
pub struct TopicChoice {
    pub sensor: Sensor,
    pub topic: Option<String>,
    pub instance: Option<u8>,
}

/// A topic the lab can fit.
#[derive(Debug, Clone, Copy)]
pub struct Known {
    pub name: &'static str,
    pub sensor: Sensor,
    pub fields: &'static [&'static str],
    pub calibrated: bool,
}

/// The topics the lab can fit, raw before calibrated for each sensor.
pub const TOPICS: [Known; 4] = [
    Known { name: "sensor_accel", sensor: Sensor::Acc, fields: &["x", "y", "z"], calibrated: false },
    Known {
        name: "sensor_combined",
        sensor: Sensor::Acc,
        fields: &[
            "accelerometer_m_s2[0]",
            "accelerometer_m_s2[1]",
            "accelerometer_m_s2[2]",
            "gyro_rad[0]",
            "gyro_rad[1]",
            "gyro_rad[2]",
        ],
        calibrated: true,
    },
    Known { name: "sensor_mag", sensor: Sensor::Mag, fields: &["x", "y", "z"], calibrated: false },
    Known {
        name: "vehicle_magnetometer",
        sensor: Sensor::Mag,
        fields: &["magnetometer_ga[0]", "magnetometer_ga[1]", "magnetometer_ga[2]"],
        calibrated: true,
    },
];

/// A sensor topic read from a ULog (or the `IMU` or `MAG` messages of an ArduPilot
/// DataFlash log, [`crate::io::dataflash`]).
#[derive(Debug, Clone, PartialEq, Serialize, TS)]
pub struct TopicRead {
    /// The topic (ULog) or message (DataFlash: `IMU`, `MAG`) read.
    pub topic: String,
    pub sensor: Sensor,
    pub instance: u8,
    /// The topic's other instances with data.
    pub other_instances: Vec<u8>,
    /// Every topic with data and its message count, by name.
    pub topics: Vec<(String, usize)>,
    /// Whether PX4 had calibrated these samples.
    pub calibrated: bool,
    /// The fields read, in order.
    pub fields: Vec<String>,
    /// Messages per second, from the timestamps.
    pub rate_hz: Option<f64>,
    /// The log's parameters that bear on the sensor (`CAL_ACC*` or `CAL_MAG*`,
    /// `SENS_BOARD_ROT`, `SDLOG_PROFILE`, thermal compensation), as logged.
    pub parameters: BTreeMap<String, f64>,
    /// A calibrated topic's calibration, named for instance 0 (`CAL_ACC0_XOFF`, …): what
    /// the experiments undo. Empty for a raw topic.
    pub calibration: BTreeMap<String, f64>,
    /// The `CAL_*n_` instance the calibration came from.
    pub calibration_instance: Option<u8>,
    pub dropouts: usize,
    /// Which topic and instance were read, at what rate, and the other instances.
    pub note: Note,
    /// What the reader noticed (warnings).
    pub notes: Vec<Note>,
    #[serde(skip)]
    pub samples: Samples,
}

/// `a, b, c`, or `none`; one function for every list (the module's size).
fn join(v: Vec<String>) -> String {
    if v.is_empty() {
        "none".to_string()
    } else {
        v.join(", ")
    }
}

/// A parameter as QGroundControl shows it: a float32 value by its shortest decimal (the
/// log's `0.119999997…` is `0.12`), any other value as it is.
pub(crate) fn shown_value(v: f64) -> f64 {
    let single = v as f32;
    if f64::from(single) != v || !v.is_finite() || v == 0.0 {
        return v;
    }
    // The fewest significant digits that round to the same float32: the decimal divided or
    // multiplied by an exact power of ten, so it is the double nearest that decimal.
    let magnitude = v.abs().log10().floor() as i32;
    for digits in 1..=9 {
        let shift = digits - 1 - magnitude;
        let p = 10f64.powi(shift.abs());
        let r = if shift >= 0 { (v * p).round() / p } else { (v / p).round() * p };
        if r as f32 == single {
            return r;
        }
    }
    v
}

/// Messages per second of `n` messages from `first` to `last` (µs).
fn rate_between(first: u64, last: u64, n: usize) -> Option<f64> {
    let span = last.checked_sub(first).filter(|&s| s > 0)?;
    Some(n.saturating_sub(1) as f64 * 1e6 / span as f64)
}

fn rate(stamps: &[u64]) -> Option<f64> {
    rate_between(*stamps.first()?, *stamps.last()?, stamps.len())
}

/// The calibration parameter names of instance `n`: OFF, SCALE (and ODIAG for the mag).
fn cal_names(sensor: Sensor, n: u8) -> Vec<(String, String)> {
    let (prefix, kinds): (&str, &[&str]) = match sensor {
        Sensor::Acc => ("ACC", &["OFF", "SCALE"]),
        Sensor::Mag => ("MAG", &["OFF", "SCALE", "ODIAG"]),
    };
    kinds
        .iter()
        .flat_map(|k| {
            ["X", "Y", "Z"].map(|a| (format!("CAL_{prefix}{n}_{a}{k}"), format!("CAL_{prefix}0_{a}{k}")))
        })
        .collect()
}

/// Reads `choice.sensor`'s topic from a ULog.
pub fn sensor_samples(log: &mut Ulog<'_>, choice: &TopicChoice) -> Result<TopicRead, UlogError> {
    let topics = log.topics();
    let topic = choose_topic(log, choice, &topics)?;
    let instances = log.instances(topic.name);
    let (instance, msg_id) = choose_instance(&instances, topic.name, choice.instance, &topics)?;
    let (samples, device_id) = read_fields(log, topic, msg_id)?;
    let rate_hz = samples.timestamps_us.as_deref().and_then(rate);
    let others: Vec<u8> = instances.iter().map(|i| i.0).filter(|&m| m != instance).collect();
    let sensor = topic.sensor;
    let parameters = sensor_parameters(log, sensor);

    let n = samples.len();
    let rate_text = rate_hz.map_or("?".to_string(), |r| format!("{r:.3}"));
    let note = read_note(topic, instance, n, &rate_text, &others);
    let mut notes = Vec::new();
    let (calibration, calibration_instance) = if topic.calibrated {
        let cal_instance = calibration_instance(log, sensor, device_id, instance);
        let cal = calibration(log, sensor, cal_instance);
        let p = format!("{}{cal_instance}_", cal_prefix(sensor));
        notes.push(calibration_note(topic.name, &p, &cal));
        notes.extend(not_undone_note(log, topic, &p));
        notes.extend(calibration_changed_note(log, &p));
        (cal, Some(cal_instance))
    } else {
        (BTreeMap::new(), None)
    };
    notes.extend(low_rate_note(log, topic.name, rate_hz, &rate_text, n));
    notes.extend(dropouts_note(log));
    notes.extend(log.warnings.iter().map(|w| Note::of(w)));
    Ok(TopicRead {
        topic: topic.name.to_string(),
        sensor: topic.sensor,
        instance,
        other_instances: others,
        topics,
        calibrated: topic.calibrated,
        fields: topic.fields.iter().map(|f| (*f).to_string()).collect(),
        rate_hz,
        parameters,
        calibration,
        calibration_instance,
        dropouts: log.dropouts.len(),
        note,
        notes,
        samples,
    })
}

/// The topics with data and their message counts, for an error that names them.
fn present(topics: &[(String, usize)]) -> String {
    join(topics.iter().map(|(t, n)| format!("{t} ({n})")).collect())
}

/// The prefix of the sensor's calibration parameters.
fn cal_prefix(sensor: Sensor) -> &'static str {
    if sensor == Sensor::Acc {
        "CAL_ACC"
    } else {
        "CAL_MAG"
    }
}

/// The parameter that enables PX4's thermal compensation of the sensor.
fn thermal_parameter(sensor: Sensor) -> &'static str {
    if sensor == Sensor::Acc {
        "TC_A_ENABLE"
    } else {
        "TC_M_ENABLE"
    }
}

/// The topic asked for, or the one the module docs choose for the sensor.
fn choose_topic(
    log: &Ulog<'_>,
    choice: &TopicChoice,
    topics: &[(String, usize)],
) -> Result<Known, UlogError> {
    if let Some(t) = &choice.topic {
        return TOPICS.iter().find(|k| k.name == t).copied().ok_or_else(|| UlogError::UnsupportedTopic {
            topic: t.clone(),
            known: join(TOPICS.iter().map(|k| k.name.to_string()).collect()),
        });
    }
    let has = |name: &str| topics.iter().any(|(t, _)| t == name);
    let candidates: Vec<Known> = TOPICS.iter().filter(|k| k.sensor == choice.sensor).copied().collect();
    let with_data: Vec<Known> = candidates.iter().filter(|k| has(k.name)).copied().collect();
    let fast_raw = with_data
        .iter()
        .find(|k| !k.calibrated && first_instance_rate(log, k.name).is_some_and(|r| r >= MIN_RATE_HZ));
    let chosen = fast_raw.or_else(|| with_data.iter().find(|k| k.calibrated)).or_else(|| with_data.first());
    chosen.copied().ok_or_else(|| UlogError::TopicMissing {
        wanted: candidates.iter().map(|k| k.name).collect::<Vec<_>>().join(" or "),
        present: present(topics),
    })
}

/// The instance asked for, or the first with data, of `instances` ([`Ulog::instances`]):
/// its multi_id and its index in `subscriptions`.
pub(super) fn choose_instance(
    instances: &[(u8, usize, usize)],
    topic: &str,
    asked: Option<u8>,
    topics: &[(String, usize)],
) -> Result<(u8, usize), UlogError> {
    let Some(&first) = instances.first() else {
        return Err(UlogError::TopicMissing { wanted: topic.to_string(), present: present(topics) });
    };
    let (instance, msg_id, _) = match asked {
        Some(i) => *instances.iter().find(|(m, _, _)| *m == i).ok_or_else(|| UlogError::InstanceMissing {
            topic: topic.to_string(),
            instance: i,
            present: join(instances.iter().map(|(m, _, n)| format!("{m} ({n})")).collect()),
        })?,
        None => first,
    };
    Ok((instance, msg_id))
}

/// The topic's fields and timestamps from subscription `msg_id`'s messages, and the
/// `device_id` of its first message.
pub(super) fn read_fields(
    log: &mut Ulog<'_>,
    topic: Known,
    msg_id: usize,
) -> Result<(Samples, Option<f64>), UlogError> {
    let leaves = log.leaves(topic.name)?;
    let find = |name: &str| leaves.iter().find(|l| l.name == name).map(|l| (l.scalar, l.offset));
    let mut columns = Vec::new();
    for f in topic.fields {
        columns.push(
            find(f)
                .ok_or_else(|| UlogError::MissingField { topic: topic.name.into(), field: (*f).into() })?,
        );
    }
    let sub = &log.subscriptions[msg_id];
    let (sizes, messages) = (sub.sizes, sub.messages.as_slice());
    let mut values = Vec::with_capacity(messages.len() * columns.len());
    let mut stamps = Vec::with_capacity(messages.len());
    for m in messages {
        stamps.push(Scalar::read_u64(m, sizes.timestamp).unwrap_or(0));
        values.extend(columns.iter().map(|&(s, o)| s.read(m, o).unwrap_or(f64::NAN)));
    }
    let device_id = find("device_id").and_then(|(s, o)| messages.first().and_then(|m| s.read(m, o)));
    Ok((Samples { fields: columns.len(), values, timestamps_us: Some(stamps) }, device_id))
}

/// The log's parameters that bear on the sensor ([`TopicRead::parameters`]).
fn sensor_parameters(log: &Ulog<'_>, sensor: Sensor) -> BTreeMap<String, f64> {
    let prefix = cal_prefix(sensor);
    let shown = |name: &str| {
        name.starts_with(prefix)
            || matches!(name, "SENS_BOARD_ROT" | "SDLOG_PROFILE")
            || name == thermal_parameter(sensor)
    };
    let mut parameters = BTreeMap::new();
    for (name, v) in log.parameters.iter().filter(|(n, _)| shown(n)) {
        parameters.insert(name.clone(), shown_value(*v));
    }
    parameters
}

/// Which topic and instance were read, at what rate, and the other instances.
fn read_note(topic: Known, instance: u8, n: usize, rate_text: &str, others: &[u8]) -> Note {
    Note::of(&TopicNote::Topic {
        topic: topic.name,
        instance,
        samples: n,
        rate: rate_text.to_string(),
        calibrated: topic.calibrated,
        others: others.iter().map(u8::to_string).collect(),
    })
}

/// The `CAL_*n_` instance a calibrated topic's samples went through: for the magnetometer
/// the one whose `CAL_MAGn_ID` is the topic's `device_id`. Before PX4 1.12 the topic had no
/// `device_id` and one instance, the primary magnetometer's, which `CAL_MAG_PRIME` names
/// (pyulog's `sample_log_small.ulg`: CAL_MAG0 is disabled, the primary is CAL_MAG1). Else
/// the topic's instance. For the accelerometer 0.
fn calibration_instance(log: &Ulog<'_>, sensor: Sensor, device_id: Option<f64>, instance: u8) -> u8 {
    if sensor == Sensor::Acc {
        return 0;
    }
    let primary = || log.parameters.get("CAL_MAG_PRIME").copied().filter(|&id| id != 0.0 && instance == 0);
    let id = device_id.or_else(primary);
    id.and_then(|id| (0..4u8).find(|k| log.parameters.get(&format!("CAL_MAG{k}_ID")) == Some(&id)))
        .unwrap_or(instance)
}

/// The log's calibration of instance `cal_instance`, named for instance 0
/// ([`TopicRead::calibration`]).
fn calibration(log: &Ulog<'_>, sensor: Sensor, cal_instance: u8) -> BTreeMap<String, f64> {
    let mut cal = BTreeMap::new();
    for (from, to) in cal_names(sensor, cal_instance) {
        if let Some(v) = log.parameters.get(&from) {
            cal.insert(to, shown_value(*v));
        }
    }
    cal
}

/// The calibration that is undone, or that none can be (the log lacks the `p*` parameters).
fn calibration_note(topic: &str, p: &str, cal: &BTreeMap<String, f64>) -> Note {
    let (topic, prefix) = (topic.to_string(), p.to_string());
    Note::of(&if cal.is_empty() {
        TopicNote::NoCalibration { topic, prefix }
    } else {
        let values = join(cal.iter().map(|(k, v)| format!("{}={v}", k.get(9..).unwrap_or(k))).collect());
        TopicNote::Calibration { topic, prefix, values }
    })
}

/// A rotation or thermal compensation PX4 applied after the calibration `p*`: not undone.
fn not_undone_note(log: &Ulog<'_>, topic: Known, p: &str) -> Option<Note> {
    let rot = log.parameters.get(&format!("{p}ROT")).copied().unwrap_or(-1.0);
    let board = log.parameters.get("SENS_BOARD_ROT").copied().unwrap_or(0.0);
    let thermal = log.parameters.get(thermal_parameter(topic.sensor)).copied().unwrap_or(0.0);
    if !(rot > 0.0 || (rot < 0.0 && board != 0.0) || thermal != 0.0) {
        return None;
    }
    Some(Note::of(&TopicNote::NotUndone { topic: topic.name, prefix: p.to_string(), board, rot, thermal }))
}

/// The calibration parameters `p*` that changed during the log: their first values are undone.
fn calibration_changed_note(log: &Ulog<'_>, p: &str) -> Option<Note> {
    let changed: Vec<&str> = log
        .changed_parameters
        .iter()
        .filter(|(_, name, _)| name.starts_with(p))
        .map(|(_, name, _)| name.as_str())
        .collect();
    if changed.is_empty() {
        return None;
    }
    let names = join(changed.iter().map(|n| n.to_string()).collect());
    Some(Note::of(&TopicNote::CalibrationChanged { names }))
}

/// Too few samples, or a rate below [`MIN_RATE_HZ`]: the `SDLOG_PROFILE` that logs more.
fn low_rate_note(
    log: &Ulog<'_>,
    topic: &str,
    rate_hz: Option<f64>,
    rate_text: &str,
    n: usize,
) -> Option<Note> {
    if !(rate_hz.is_some_and(|r| r < MIN_RATE_HZ) || n < 2) {
        return None;
    }
    let profile = log.parameters.get("SDLOG_PROFILE").map_or("?".to_string(), |v| format!("{v}"));
    let wanted = log
        .parameters
        .get("SDLOG_PROFILE")
        .map_or(SENSOR_COMPARISON + 1, |&v| (v as u32) | SENSOR_COMPARISON);
    let (topic, rate) = (topic.to_string(), rate_text.to_string());
    Some(Note::of(&TopicNote::LowRate { topic, rate, samples: n, profile, wanted }))
}

/// The logger's dropouts, if any.
fn dropouts_note(log: &Ulog<'_>) -> Option<Note> {
    if log.dropouts.is_empty() {
        return None;
    }
    let total: u64 = log.dropouts.iter().map(|d| u64::from(d.duration_ms)).sum();
    let count = log.dropouts.len();
    Some(Note::of(&TopicNote::Dropouts { dropouts: count, total_ms: total }))
}

crate::messages! {
    /// What the ULog reader read, undid and noticed.
    #[derive(Debug, Clone, PartialEq)]
    enum TopicNote about File {
        /// The topic and instance read, at what rate, and the `others` instances with data.
        Topic { topic: &'static str, instance: u8, samples: usize, rate: String, calibrated: bool, others: Vec<String> } => "ulog.topic",
            let (n, rate_text) = (samples, rate);
            let (kind_en, kind_zh) = if *calibrated {
                ("calibrated by PX4", "已经过 PX4 校准")
            } else {
                ("raw: before PX4's calibration, nothing to undo", "原始数据：在 PX4 校准之前，无需撤销")
            };
            let others_text = join(others.clone());
            let others_zh = if others.is_empty() { "无".to_string() } else { others_text.clone() };
            en: "read {topic} instance {instance} ({n} samples at {rate_text} Hz, {kind_en}); other instances with data: {others_text}",
            zh: "读取 {topic} 实例 {instance}（{n} 个样本，{rate_text} Hz，{kind_zh}）；其他有数据的实例：{others_zh}",
            params { "topic" => *topic, "instance" => *instance, "samples" => *samples };
        /// A calibrated topic without its `prefix`* parameters in the log.
        NoCalibration { topic: String, prefix: String } => "ulog.no_calibration" about Calibration,
            let p = prefix;
            en: "{topic} was calibrated by PX4, but the log holds no {p}* parameters: its calibration cannot be undone; fit the raw topic (sensor_accel or sensor_mag) or give the .params file",
            zh: "{topic} 已经过 PX4 校准，但日志中没有 {p}* 参数：无法撤销其校准；请拟合原始主题（sensor_accel 或 sensor_mag）或提供 .params 文件",
            params { "prefix" => prefix.as_str() };
        /// The calibration undone, with its `values`.
        Calibration { topic: String, prefix: String, values: String } => "ulog.calibration" about Calibration,
            let p = prefix;
            en: "{topic} was calibrated by PX4 with the log's {p}* ({values}); that calibration is undone (PX4's exact inverse) before the fit",
            zh: "{topic} 已由 PX4 用日志中的 {p}*（{values}）校准；拟合前先撤销该校准（按 PX4 的精确逆运算）",
            params { "prefix" => prefix.as_str() };
        /// A rotation or thermal compensation after the calibration, not undone.
        NotUndone { topic: &'static str, prefix: String, board: f64, rot: f64, thermal: f64 } => "ulog.not_undone" about Calibration,
            let p = prefix;
            en: "PX4 also rotated (SENS_BOARD_ROT {board}, {p}ROT {rot}) or thermally compensated (enable {thermal}) {topic}: that is not undone, so fit the raw topic instead (sensor_accel or sensor_mag)",
            zh: "PX4 还对 {topic} 做了旋转（SENS_BOARD_ROT {board}，{p}ROT {rot}）或温度补偿（启用 {thermal}）：这些未被撤销，请改为拟合原始主题（sensor_accel 或 sensor_mag）",
            params { "topic" => *topic };
        /// Calibration parameters that changed during the log.
        CalibrationChanged { names: String } => "ulog.calibration_changed" about Calibration,
            en: "{names} changed during the log; the values at its start are undone",
            zh: "{names} 在日志记录期间发生了变化；撤销的是日志开始时的值";
        /// Too few samples for a calibration, and the logging profile that logs more.
        LowRate { topic: String, rate: String, samples: usize, profile: String, wanted: u32 } => "ulog.low_rate",
            let (rate_text, n) = (rate, samples);
            en: "{topic} was logged at only {rate_text} Hz ({n} samples): PX4's default logging profile logs the raw sensors at about 1 Hz, too few for a calibration. Set SDLOG_PROFILE (now {profile}) to include \"Sensor comparison\" (+{SENSOR_COMPARISON}, e.g. {wanted}), which logs sensor_accel and sensor_mag at 10 Hz, and record again",
            zh: "{topic} 的记录频率只有 {rate_text} Hz（{n} 个样本）：PX4 的默认记录配置只以约 1 Hz 记录原始传感器，样本太少，不足以校准。请把 SDLOG_PROFILE（当前为 {profile}）设为包含“Sensor comparison”（+{SENSOR_COMPARISON}，例如 {wanted}），它以 10 Hz 记录 sensor_accel 和 sensor_mag，然后重新录制",
            params { "topic" => topic.as_str(), "samples" => *samples };
        /// The logger's dropouts.
        Dropouts { dropouts: usize, total_ms: u64 } => "ulog.dropouts",
            let (count, total) = (dropouts, total_ms);
            en: "the logger dropped data {count} times ({total} ms in all): the SD card was too slow for the logging rate; the samples around the gaps are kept",
            zh: "记录器丢失数据 {count} 次（共 {total} ms）：SD 卡跟不上记录速率；缺口前后的样本均保留",
            params { "dropouts" => *dropouts };
    }
}

/// The logging rate of a topic's first instance with data.
pub(super) fn first_instance_rate(log: &Ulog<'_>, topic: &str) -> Option<f64> {
    let (_, msg_id, _) = *log.instances(topic).first()?;
    let sub = log.subscriptions.get(msg_id)?;
    let (offset, messages) = (sub.sizes.timestamp, &sub.messages);
    let first = Scalar::read_u64(messages.first()?, offset)?;
    let last = Scalar::read_u64(messages.last()?, offset)?;
    rate_between(first, last, messages.len())
}
