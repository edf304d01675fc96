//! ArduPilot's DataFlash log (`.bin` from the SD card, or downloaded over MAVLink), read from
//! `&[u8]`: told apart from the course logger's `.bin` by its first bytes (`0xA3 0x95`, then
//! the `FMT` message type 128).
//!
//! Every message is `0xA3 0x95`, a type byte and the fields its `FMT` message describes
//! (`FMT`: type, length, a 4-character name, a format string of one character per field,
//! the comma-separated labels). As pymavlink's `DFReader` does, a byte that does not start a
//! message of a known type is skipped (counted; a warning says how many), and a message cut
//! at the end of the file is dropped. Field types: `b B h H i I q Q f d` (the C types),
//! `n N Z` (char 4, 16, 64), `a` (int16 × 32), `c C e E` (÷ 100), `L` (÷ 1e7, as pymavlink
//! divides), `M` (uint8),
//! `g` (half float).
//!
//! The lab reads (module [`sensor_samples`]) the accelerometer from `IMU` (`AccX, AccY, AccZ`
//! m/s², then `GyrX, GyrY, GyrZ` rad/s; instance `I`, or the older `IMU2`, `IMU3`) and the
//! magnetometer from `MAG` (`MagX, MagY, MagZ` milligauss, read as gauss; `I`, or `MAG2`,
//! `MAG3`), and the parameters from `PARM` (the first value of each name). ArduPilot logs
//! those vectors corrected: `(raw − INS_ACCOFFS) ∘ INS_ACCSCAL` and, as `correct_field` in
//! AP_Compass_Backend.cpp does, `M (raw + COMPASS_OFS)` with `M` from `COMPASS_DIA_*`,
//! `COMPASS_ODI_*` (diagonals of zero taken as 1) times `COMPASS_SCALE`. The
//! samples carry that calibration in PX4's names and convention (`CAL_ACC0_*OFF = OFFS`,
//! `CAL_MAG0_*OFF = −OFS/1000`, `SCALE`/`ODIAG` from `M`), which the experiments undo as
//! they undo a calibrated PX4 topic. Motor compensation (`COMPASS_MOTCT`) is not undone.
//!
//! Checked against pymavlink on a generated log (`tests/fixtures/gen_dataflash.py`,
//! `tests/dataflash.rs`).

use std::collections::BTreeMap;

use crate::io::ulog::{shown_value, Sensor, TopicRead};
use crate::lang::Note;
use crate::samples::Samples;

/// Every message starts with these two bytes.
pub const HEAD: [u8; 2] = [0xa3, 0x95];
/// The `FMT` message's type and its whole length (header included).
const FMT_TYPE: u8 = 128;
const FMT_LENGTH: usize = 89;

/// True when `bytes` start like a DataFlash log (its first message a `FMT`).
pub fn looks_like(bytes: &[u8]) -> bool {
    bytes.len() >= 3 && bytes[..2] == HEAD && bytes[2] == FMT_TYPE
}

/// A message type, as its `FMT` describes it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Format {
    pub name: String,
    /// Bytes of a whole message, header included.
    pub length: usize,
    pub format: Vec<u8>,
    pub labels: Vec<String>,
}

fn field_size(c: u8) -> Option<usize> {
    Some(match c {
        b'b' | b'B' | b'M' => 1,
        b'h' | b'H' | b'c' | b'C' | b'g' => 2,
        b'i' | b'I' | b'e' | b'E' | b'L' | b'f' | b'n' => 4,
        b'q' | b'Q' | b'd' => 8,
        b'N' => 16,
        b'Z' | b'a' => 64,
        _ => return None,
    })
}

fn half(bits: u16) -> f64 {
    let sign = if bits >> 15 == 1 { -1.0 } else { 1.0 };
    let exp = i32::from((bits >> 10) & 0x1f);
    let frac = f64::from(bits & 0x3ff);
    sign * match exp {
        0 => frac * 2f64.powi(-24),
        31 if frac == 0.0 => f64::INFINITY,
        31 => f64::NAN,
        e => (1.0 + frac / 1024.0) * 2f64.powi(e - 15),
    }
}

impl Format {
    /// The field `label`'s number in a message body (`None` for text and arrays, or when
    /// the format has no such label), scaled as pymavlink scales it.
    pub fn number(&self, body: &[u8], label: &str) -> Option<f64> {
        let k = self.labels.iter().position(|l| l == label)?;
        let offset: usize = self.format.get(..k)?.iter().map(|&c| field_size(c).unwrap_or(0)).sum();
        let c = *self.format.get(k)?;
        let b = body.get(offset..offset + field_size(c)?)?;
        let u16le = || u16::from_le_bytes([b[0], b[1]]);
        let i32le = || i32::from_le_bytes([b[0], b[1], b[2], b[3]]);
        let u32le = || u32::from_le_bytes([b[0], b[1], b[2], b[3]]);
        Some(match c {
            b'b' => f64::from(b[0] as i8),
            b'B' | b'M' => f64::from(b[0]),
            b'h' => f64::from(u16le() as i16),
            b'H' => f64::from(u16le()),
            b'c' => f64::from(u16le() as i16) / 100.0,
            b'C' => f64::from(u16le()) / 100.0,
            b'g' => half(u16le()),
            b'i' => f64::from(i32le()),
            b'I' => f64::from(u32le()),
            b'e' => f64::from(i32le()) / 100.0,
            b'E' => f64::from(u32le()) / 100.0,
            b'L' => f64::from(i32le()) / 1e7,
            b'f' => f64::from(f32::from_le_bytes([b[0], b[1], b[2], b[3]])),
            b'q' => i64::from_le_bytes(b.try_into().ok()?) as f64,
            b'Q' => u64::from_le_bytes(b.try_into().ok()?) as f64,
            b'd' => f64::from_le_bytes(b.try_into().ok()?),
            _ => return None,
        })
    }

    /// The field `label` is a whole number as logged (`b B h H i I q Q M`, unscaled).
    pub fn is_integer(&self, label: &str) -> bool {
        let k = self.labels.iter().position(|l| l == label);
        k.and_then(|k| self.format.get(k)).is_some_and(|c| b"bBhHiIqQM".contains(c))
    }

    /// The text field `label` (`n`, `N`, `Z`), up to its first NUL.
    pub fn text(&self, body: &[u8], label: &str) -> Option<String> {
        let k = self.labels.iter().position(|l| l == label)?;
        let offset: usize = self.format.get(..k)?.iter().map(|&c| field_size(c).unwrap_or(0)).sum();
        let c = *self.format.get(k)?;
        if !matches!(c, b'n' | b'N' | b'Z') {
            return None;
        }
        let raw = body.get(offset..offset + field_size(c)?)?;
        let end = raw.iter().position(|&x| x == 0).unwrap_or(raw.len());
        Some(String::from_utf8_lossy(&raw[..end]).into_owned())
    }
}

/// A DataFlash log: the formats by type and the messages of the types the lab reads.
#[derive(Debug, Clone)]
pub struct DataFlash<'a> {
    /// Indexed by the type byte (256 entries).
    pub formats: Vec<Option<Format>>,
    /// (type, body) of every message, in order (the body as a slice of the input).
    pub messages: Vec<(u8, &'a [u8])>,
    /// Bytes skipped because they did not start a message of a known type.
    pub skipped: usize,
    /// The last message was cut off by the end of the file.
    pub cut: bool,
}

/// Reads a DataFlash log.
pub fn read(bytes: &[u8]) -> Result<DataFlash<'_>, DataFlashError> {
    if !looks_like(bytes) {
        return Err(DataFlashError::NotDataFlash);
    }
    let mut formats = vec![None; 256];
    formats[usize::from(FMT_TYPE)] = Some(Format {
        name: "FMT".into(),
        length: FMT_LENGTH,
        format: b"BBnNZ".to_vec(),
        labels: ["Type", "Length", "Name", "Format", "Columns"].map(String::from).to_vec(),
    });
    let mut log = DataFlash { formats, messages: Vec::new(), skipped: 0, cut: false };
    let mut at = 0;
    while bytes.len() - at >= 3 {
        let kind = bytes[at + 2];
        let Some(length) = log.format(kind).filter(|_| bytes[at..at + 2] == HEAD).map(|f| f.length) else {
            log.skipped += 1;
            at += 1;
            continue;
        };
        let Some(body) = bytes.get(at + 3..at + length) else {
            log.cut = true;
            break;
        };
        if kind == FMT_TYPE {
            let text = |r: std::ops::Range<usize>| {
                let raw = &body[r];
                let end = raw.iter().position(|&x| x == 0).unwrap_or(raw.len());
                String::from_utf8_lossy(&raw[..end]).into_owned()
            };
            let (type_id, length) = (body[0], usize::from(body[1]));
            let format = text(6..22).into_bytes();
            let size = format.iter().map(|&c| field_size(c)).sum::<Option<usize>>();
            // A format whose length disagrees with its fields (or has a field type this
            // reader does not know) cannot be decoded: its messages are skipped by length.
            let fits = size.is_some_and(|s| s + 3 == length) && length >= 3;
            if length >= 3 && type_id != FMT_TYPE {
                let labels =
                    if fits { text(22..86).split(',').map(String::from).collect() } else { Vec::new() };
                let format = if fits { format } else { Vec::new() };
                log.formats[usize::from(type_id)] = Some(Format { name: text(2..6), length, format, labels });
            }
        }
        log.messages.push((kind, body));
        at += length;
    }
    Ok(log)
}

impl DataFlash<'_> {
    /// The format of type `kind`.
    pub fn format(&self, kind: u8) -> Option<&Format> {
        self.formats.get(usize::from(kind))?.as_ref()
    }

    /// Messages per type name, by name.
    pub fn counts(&self) -> Vec<(String, usize)> {
        let mut by_type = [0usize; 256];
        for (k, _) in &self.messages {
            by_type[usize::from(*k)] += 1;
        }
        let mut out: Vec<(String, usize)> = Vec::new();
        for (n, f) in by_type.iter().zip(&self.formats).filter_map(|(n, f)| Some((*n, f.as_ref()?))) {
            if n > 0 {
                let at = out.iter().position(|(t, _)| *t > f.name).unwrap_or(out.len());
                out.insert(at, (f.name.clone(), n));
            }
        }
        out
    }

    /// Every message named `name`, with its format.
    pub fn named<'s>(&'s self, name: &'s str) -> impl Iterator<Item = (&'s Format, &'s [u8])> + 's {
        self.messages.iter().filter_map(move |(k, body)| {
            let f = self.format(*k)?;
            (f.name == name).then_some((f, *body))
        })
    }

    /// The `PARM` values, the first of each name (the values when logging started), each
    /// float32 by its shortest decimal (`0.12`, not `0.119999997`).
    pub fn parameters(&self) -> BTreeMap<String, f64> {
        let mut out = BTreeMap::new();
        for (f, body) in self.named("PARM") {
            if let (Some(name), Some(v)) = (f.text(body, "Name"), f.number(body, "Value")) {
                // float32 values by their shortest decimal, as Mission Planner shows them.
                out.entry(name).or_insert(shown_value(v));
            }
        }
        out
    }
}

crate::messages! {
    /// Why a DataFlash log cannot be used.
    #[derive(Debug, Clone, PartialEq)]
    pub enum DataFlashError about File impl Error {
        NotDataFlash => "dataflash.not_dataflash",
            en: "the file does not start with a DataFlash FMT message (A3 95 80): it is not an ArduPilot log",
            zh: "文件开头不是 DataFlash 的 FMT 消息（A3 95 80）：它不是 ArduPilot 日志";
        Missing { wanted: String, present: String } => "dataflash.missing",
            en: "the ArduPilot log has no {wanted} messages with data (messages: {present}); log them (LOG_BITMASK: IMU, or the compass) and record again",
            zh: "ArduPilot 日志中没有带数据的 {wanted} 消息（现有消息：{present}）；请记录它们（LOG_BITMASK：IMU 或罗盘）后重新录制";
        InstanceMissing { wanted: String, instance: u8, present: String } => "dataflash.instance_missing",
            en: "the ArduPilot log has no instance {instance} of {wanted} (instances: {present}); choose one of those",
            zh: "ArduPilot 日志中没有 {wanted} 的实例 {instance}（现有实例：{present}）；请选择其中之一";
    }
}

/// ArduPilot's name suffix of instance `n`: `""`, `"2"`, `"3"` (a logged `I` may be any byte).
fn suffix(n: u8) -> String {
    if n == 0 {
        String::new()
    } else {
        (u16::from(n) + 1).to_string()
    }
}

/// The calibration ArduPilot applied to instance `n`, in PX4's names (instance 0) and
/// convention; the parameters shown.
fn calibration(
    p: &BTreeMap<String, f64>,
    sensor: Sensor,
    n: u8,
) -> (BTreeMap<String, f64>, BTreeMap<String, f64>) {
    let s = suffix(n);
    let mut cal = BTreeMap::new();
    let get = |name: String| p.get(&name).copied();
    match sensor {
        Sensor::Acc => {
            for a in ["X", "Y", "Z"] {
                if let Some(v) = get(format!("INS_ACC{s}OFFS_{a}")) {
                    cal.insert(format!("CAL_ACC0_{a}OFF"), v);
                }
                if let Some(v) = get(format!("INS_ACC{s}SCAL_{a}")) {
                    cal.insert(format!("CAL_ACC0_{a}SCALE"), if v == 0.0 { 1.0 } else { v });
                }
            }
        }
        Sensor::Mag => {
            // As correct_field: the scale factor only within ArduPilot's limits, diagonals
            // of zero taken as 1 (the off-diagonals still apply).
            let sf =
                get(format!("COMPASS_SCALE{s}")).filter(|v| (1.0 / 1.5..=1.5).contains(v)).unwrap_or(1.0);
            let dia: Vec<f64> =
                ["X", "Y", "Z"].iter().map(|a| get(format!("COMPASS_DIA{s}_{a}")).unwrap_or(0.0)).collect();
            let unit = dia.iter().all(|&d| d == 0.0);
            for (i, a) in ["X", "Y", "Z"].into_iter().enumerate() {
                if let Some(v) = get(format!("COMPASS_OFS{s}_{a}")) {
                    cal.insert(format!("CAL_MAG0_{a}OFF"), -v / 1000.0);
                }
                let odi = get(format!("COMPASS_ODI{s}_{a}")).unwrap_or(0.0);
                cal.insert(format!("CAL_MAG0_{a}SCALE"), if unit { sf } else { dia[i] * sf });
                cal.insert(format!("CAL_MAG0_{a}ODIAG"), odi * sf);
            }
        }
    }
    let shown_prefixes: &[&str] = match sensor {
        Sensor::Acc => &["INS_ACC"],
        Sensor::Mag => &["COMPASS_OFS", "COMPASS_DIA", "COMPASS_ODI", "COMPASS_SCALE", "COMPASS_MOT"],
    };
    let mut shown = BTreeMap::new();
    for (k, v) in p.iter().filter(|(k, _)| shown_prefixes.iter().any(|x| k.starts_with(x))) {
        shown.insert(k.clone(), *v);
    }
    (cal, shown)
}

/// The accelerometer's (`IMU`) or the magnetometer's (`MAG`) samples of instance `instance`
/// (default: the first with data), with ArduPilot's calibration to undo.
pub fn sensor_samples(
    log: &DataFlash<'_>,
    sensor: Sensor,
    instance: Option<u8>,
) -> Result<TopicRead, DataFlashError> {
    let (base, labels, scale): (&str, &[&str], f64) = match sensor {
        Sensor::Acc => ("IMU", &["AccX", "AccY", "AccZ", "GyrX", "GyrY", "GyrZ"], 1.0),
        Sensor::Mag => ("MAG", &["MagX", "MagY", "MagZ"], 1e-3),
    };
    let rows = sensor_rows(log, base, labels[0]);
    let instances = instance_counts(&rows);
    let chosen = choose_instance(log, base, &instances, instance)?;
    let mut values = Vec::new();
    let mut stamps = Vec::new();
    for (_, f, body) in rows.iter().filter(|(i, _, _)| *i == chosen) {
        let t = f.number(body, "TimeUS").or_else(|| f.number(body, "TimeMS").map(|ms| ms * 1000.0));
        stamps.push(t.unwrap_or(0.0) as u64);
        values.extend(labels.iter().map(|l| f.number(body, l).map_or(f64::NAN, |v| v * scale)));
    }
    let n = stamps.len();
    let rate_hz = match (stamps.first(), stamps.last()) {
        (Some(&a), Some(&b)) if b > a => Some((n - 1) as f64 * 1e6 / (b - a) as f64),
        _ => None,
    };
    let params = log.parameters();
    let (calibration, parameters) = calibration(&params, sensor, chosen);
    let others: Vec<u8> = instances.iter().map(|i| i.0).filter(|&m| m != chosen).collect();
    let note = read_note(base, chosen, n, rate_hz, &others);
    let mut notes = Vec::new();
    if !calibration.is_empty() {
        notes.push(calibration_note(base, sensor));
    }
    if sensor == Sensor::Mag && params.get("COMPASS_MOTCT").is_some_and(|&v| v != 0.0) {
        notes.push(motor_compensation_note());
    }
    notes.extend(skipped_note(log));
    Ok(TopicRead {
        topic: base.to_string(),
        sensor,
        instance: chosen,
        other_instances: others,
        topics: log.counts(),
        calibrated: true,
        fields: labels.iter().map(|l| (*l).to_string()).collect(),
        rate_hz,
        parameters,
        calibration,
        calibration_instance: Some(chosen),
        dropouts: 0,
        note,
        notes,
        samples: Samples { fields: labels.len(), values, timestamps_us: Some(stamps) },
    })
}

/// The `base` messages (`IMU`, `MAG`) that hold `first_label`, each with its instance.
/// Newer logs give the instance in an `I` column of `IMU`/`MAG`; older ones log `IMU2`,
/// `IMU3` (`MAG2`, `MAG3`) for the others. With an `I` column, only that message is read.
pub(crate) fn sensor_rows<'l>(
    log: &'l DataFlash<'_>,
    base: &str,
    first_label: &str,
) -> Vec<(u8, &'l Format, &'l [u8])> {
    let with_column =
        log.formats.iter().flatten().any(|f| f.name == base && f.labels.iter().any(|l| l == "I"));
    let mut rows: Vec<(u8, &Format, &[u8])> = Vec::new();
    for (k, body) in &log.messages {
        let Some(f) = log.format(*k) else { continue };
        let numbered = f.name.strip_prefix(base).and_then(|rest| match rest {
            "" => Some(0u8),
            "2" if !with_column => Some(1),
            "3" if !with_column => Some(2),
            _ => None,
        });
        if let (Some(n), true) = (numbered, f.labels.iter().any(|l| l == first_label)) {
            let i = f.number(body, "I").map_or(n, |v| v as u8);
            rows.push((i, f, body));
        }
    }
    rows
}

/// The instances of `rows` and their message counts, by instance.
fn instance_counts(rows: &[(u8, &Format, &[u8])]) -> Vec<(u8, usize)> {
    let mut instances: Vec<(u8, usize)> = Vec::new();
    for (i, _, _) in rows {
        match instances.iter().position(|(m, _)| m >= i) {
            Some(p) if instances[p].0 == *i => instances[p].1 += 1,
            Some(p) => instances.insert(p, (*i, 1)),
            None => instances.push((*i, 1)),
        }
    }
    instances
}

/// The instance asked for, or the first with data.
fn choose_instance(
    log: &DataFlash<'_>,
    base: &str,
    instances: &[(u8, usize)],
    asked: Option<u8>,
) -> Result<u8, DataFlashError> {
    let Some(&(first, _)) = instances.first() else {
        let present = log.counts().iter().map(|(t, n)| format!("{t} ({n})")).collect::<Vec<_>>().join(", ");
        return Err(DataFlashError::Missing { wanted: base.into(), present });
    };
    let chosen = asked.unwrap_or(first);
    if !instances.iter().any(|(m, _)| *m == chosen) {
        let present = instances.iter().map(|(m, n)| format!("{m} ({n})")).collect::<Vec<_>>().join(", ");
        return Err(DataFlashError::InstanceMissing { wanted: base.into(), instance: chosen, present });
    }
    Ok(chosen)
}

/// Which message and instance were read, at what rate, and the other instances.
fn read_note(base: &str, chosen: u8, n: usize, rate_hz: Option<f64>, others: &[u8]) -> Note {
    let others = if others.is_empty() {
        "none".to_string()
    } else {
        others.iter().map(u8::to_string).collect::<Vec<_>>().join(", ")
    };
    Note::of(&DataFlashNote::Topic { base: base.to_string(), chosen, samples: n, rate_hz, others })
}

/// ArduPilot's correction, which is undone.
fn calibration_note(base: &str, sensor: Sensor) -> Note {
    let parameters = if sensor == Sensor::Acc { "INS_ACC*" } else { "COMPASS_*" };
    Note::of(&DataFlashNote::Calibration { base: base.to_string(), parameters })
}

/// The compass's motor compensation (`COMPASS_MOTCT`), which is not undone.
fn motor_compensation_note() -> Note {
    Note::of(&DataFlashNote::MotorCompensation)
}

/// The bytes skipped and a last message cut off, if any.
fn skipped_note(log: &DataFlash<'_>) -> Option<Note> {
    if log.skipped == 0 && !log.cut {
        return None;
    }
    Some(Note::of(&DataFlashNote::Skipped { bytes: log.skipped, cut: log.cut }))
}

crate::messages! {
    /// What the DataFlash reader read and worked around.
    #[derive(Debug, Clone, PartialEq)]
    enum DataFlashNote about File {
        /// The message (`base`) and instance read; `others` the other instances with data.
        Topic { base: String, chosen: u8, samples: usize, rate_hz: Option<f64>, others: String } => "dataflash.topic",
            let (n, others_text) = (samples, others);
            let rate_text = rate_hz.map_or("?".to_string(), |r| format!("{r:.3}"));
            en: "read {base} instance {chosen} ({n} samples at {rate_text} Hz, corrected by ArduPilot); other instances with data: {others_text}",
            zh: "读取 {base} 实例 {chosen}（{n} 个样本，{rate_text} Hz，已经过 ArduPilot 校正）；其他有数据的实例：{others_text}",
            params {};
        /// ArduPilot's correction with its `parameters`, undone.
        Calibration { base: String, parameters: &'static str } => "ulog.calibration" about Calibration,
            en: "{base} was corrected by ArduPilot with the log's {parameters} parameters; that correction is undone before the fit",
            zh: "{base} 已由 ArduPilot 用日志中的 {parameters} 参数校正；拟合前先撤销该校正",
            params {};
        /// The motor compensation, not undone.
        MotorCompensation => "dataflash.motor_compensation",
            en: "ArduPilot also compensated the compass for the motors (COMPASS_MOTCT ≠ 0): that is not undone; record the calibration with the motors off and COMPASS_MOTCT 0",
            zh: "ArduPilot 还对罗盘做了电机补偿（COMPASS_MOTCT ≠ 0）：该补偿未被撤销；请在电机关闭且 COMPASS_MOTCT 为 0 时录制校准数据";
        /// Bytes that started no known message, and a last message `cut` off.
        Skipped { bytes: usize, cut: bool } => "dataflash.skipped",
            let (cut_en, cut_zh) = if *cut { ("; the last message was cut off", "；最后一条消息被截断") } else { ("", "") };
            en: "{bytes} bytes of the log did not start a known message and were skipped{cut_en}",
            zh: "日志中有 {bytes} 字节不是已知消息的开头，已跳过{cut_zh}",
            params { "bytes" => *bytes };
    }
}
