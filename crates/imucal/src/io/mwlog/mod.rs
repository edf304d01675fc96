//! The binary logger of MathWorks' PX4/Pixhawk support package (`*.bin` on the SD card).
//!
//! Two layouts exist, both little-endian. The course files use the first.
//!
//! **`MWLOGV01`** (16-byte header; records back to back, no timestamp, no padding, no footer):
//!
//! | offset | size | field |
//! |---|---|---|
//! | 0 | 8 | ASCII `MWLOGV01` |
//! | 8 | 4 | `u32` wall-clock time of the board, seconds (often year 2000: the clock is unset) |
//! | 12 | 1 | `u8` fields per record |
//! | 13 | 1 | `u8` type code, see [`ValueType`] (10 = fixed point, refused) |
//! | 14 | 2 | `u16` bytes per record = fields × element size |
//!
//! **`MWLOG`** (the 2018 "PX4 SD Card Logger", 13-byte header): ASCII `MWLOG`, then the same
//! time, fields, type and record size at offsets 5, 9, 10, 11; each record is the fields
//! followed by a `u64` timestamp in microseconds since boot, so a record on disk is
//! `record_size + 8` bytes.
//!
//! The two are told apart by bytes 5..8 (`V01`) and confirmed by the file size modulo the
//! record length. MATLAB's `px4_read_binary_file` zero-pads a truncated last record; this
//! reader returns only the complete records and reports the cut as a [`MwlogWarning`].
//! Values are converted to `f64` as they are (a NaN in a float log stays NaN: rejecting
//! bad samples is the fit's job, not the reader's).

use crate::lang::Bilingual;
use crate::samples::Samples;
use serde::Serialize;
use std::fmt;

/// Magic of the old layout.
pub const MAGIC_V01: &[u8; 8] = b"MWLOGV01";
/// Magic shared by both layouts (the new layout has only this).
pub const MAGIC: &[u8; 5] = b"MWLOG";

const V01_HEADER_LEN: usize = 16;
const V01_CLOCK: usize = 8;
const V01_FIELDS: usize = 12;
const V01_TYPE: usize = 13;
const V01_RECORD_SIZE: usize = 14;

const TS_HEADER_LEN: usize = 13;
const TS_CLOCK: usize = 5;
const TS_FIELDS: usize = 9;
const TS_TYPE: usize = 10;
const TS_RECORD_SIZE: usize = 11;
/// The `u64` microsecond timestamp after each record of the new layout.
const TIMESTAMP_LEN: usize = 8;

/// Type code of Simulink fixed-point data: the scaling is not in the file.
const FIXED_POINT_CODE: u8 = 10;

/// Which of the two header layouts a file has.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum Layout {
    /// `MWLOGV01`: 16-byte header, records without timestamps.
    V01,
    /// `MWLOG`: 13-byte header, each record followed by a `u64` µs timestamp.
    Timestamped,
}

impl Layout {
    /// Header length in bytes.
    pub fn header_len(self) -> usize {
        match self {
            Layout::V01 => V01_HEADER_LEN,
            Layout::Timestamped => TS_HEADER_LEN,
        }
    }

    /// Bytes per record on disk for a header record size of `record_size`.
    pub fn record_len(self, record_size: u16) -> usize {
        match self {
            Layout::V01 => usize::from(record_size),
            Layout::Timestamped => usize::from(record_size) + TIMESTAMP_LEN,
        }
    }

    /// The magic the file starts with.
    pub fn magic(self) -> &'static [u8] {
        match self {
            Layout::V01 => MAGIC_V01,
            Layout::Timestamped => MAGIC,
        }
    }
}

/// The element type of every value in a log (header byte "type code").
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum ValueType {
    /// 1: IEEE double.
    Double = 1,
    /// 2: IEEE single (the course logs).
    Single,
    /// 3
    Int32,
    /// 4
    Uint32,
    /// 5
    Int16,
    /// 6
    Uint16,
    /// 7
    Int8,
    /// 8
    Uint8,
    /// 9: MATLAB `logical`, one byte, 0 or 1.
    Logical,
}

impl ValueType {
    /// All decodable types, in code order.
    pub const ALL: [ValueType; 9] = [
        ValueType::Double,
        ValueType::Single,
        ValueType::Int32,
        ValueType::Uint32,
        ValueType::Int16,
        ValueType::Uint16,
        ValueType::Int8,
        ValueType::Uint8,
        ValueType::Logical,
    ];

    /// The type for a header type code; 10 (fixed point) and unknown codes are errors.
    pub fn from_code(code: u8) -> Result<ValueType, MwlogError> {
        match code {
            FIXED_POINT_CODE => Err(MwlogError::FixedPoint),
            1..=9 => Ok(ValueType::ALL[usize::from(code - 1)]),
            _ => Err(MwlogError::UnknownType { code }),
        }
    }

    /// The header type code.
    pub fn code(self) -> u8 {
        self as u8
    }

    /// Bytes per value.
    pub fn size(self) -> usize {
        match self {
            ValueType::Double => 8,
            ValueType::Single | ValueType::Int32 | ValueType::Uint32 => 4,
            ValueType::Int16 | ValueType::Uint16 => 2,
            ValueType::Int8 | ValueType::Uint8 | ValueType::Logical => 1,
        }
    }

    /// MATLAB's class name.
    pub fn name(self) -> &'static str {
        match self {
            ValueType::Double => "double",
            ValueType::Single => "single",
            ValueType::Int32 => "int32",
            ValueType::Uint32 => "uint32",
            ValueType::Int16 => "int16",
            ValueType::Uint16 => "uint16",
            ValueType::Int8 => "int8",
            ValueType::Uint8 => "uint8",
            ValueType::Logical => "logical",
        }
    }

    /// Decodes one value; `b` has exactly `self.size()` bytes.
    fn decode(self, b: &[u8]) -> f64 {
        fn arr<const N: usize>(b: &[u8]) -> [u8; N] {
            let mut a = [0u8; N];
            a.copy_from_slice(&b[..N]);
            a
        }
        match self {
            ValueType::Double => f64::from_le_bytes(arr(b)),
            ValueType::Single => f64::from(f32::from_le_bytes(arr(b))),
            ValueType::Int32 => f64::from(i32::from_le_bytes(arr(b))),
            ValueType::Uint32 => f64::from(u32::from_le_bytes(arr(b))),
            ValueType::Int16 => f64::from(i16::from_le_bytes(arr(b))),
            ValueType::Uint16 => f64::from(u16::from_le_bytes(arr(b))),
            ValueType::Int8 => f64::from(i8::from_le_bytes(arr(b))),
            ValueType::Uint8 | ValueType::Logical => f64::from(b[0]),
        }
    }

    /// Encodes one value, or `None` when it is not exactly representable in an integer type
    /// (out of range, fractional, NaN) or overflows single precision.
    fn encode(self, v: f64, out: &mut Vec<u8>) -> Option<()> {
        // Integers must be whole and inside the range; `as` would saturate silently.
        let int = |lo: f64, hi: f64| (v.fract() == 0.0 && v >= lo && v <= hi).then_some(v);
        match self {
            ValueType::Double => out.extend_from_slice(&v.to_le_bytes()),
            ValueType::Single => {
                if v.is_finite() && v.abs() > f64::from(f32::MAX) {
                    return None;
                }
                out.extend_from_slice(&(v as f32).to_le_bytes());
            }
            ValueType::Int32 => {
                out.extend_from_slice(&(int(-2147483648.0, 2147483647.0)? as i32).to_le_bytes())
            }
            ValueType::Uint32 => out.extend_from_slice(&(int(0.0, 4294967295.0)? as u32).to_le_bytes()),
            ValueType::Int16 => out.extend_from_slice(&(int(-32768.0, 32767.0)? as i16).to_le_bytes()),
            ValueType::Uint16 => out.extend_from_slice(&(int(0.0, 65535.0)? as u16).to_le_bytes()),
            ValueType::Int8 => out.extend_from_slice(&(int(-128.0, 127.0)? as i8).to_le_bytes()),
            ValueType::Uint8 => out.push(int(0.0, 255.0)? as u8),
            ValueType::Logical => out.push(int(0.0, 1.0)? as u8),
        }
        Some(())
    }
}

impl fmt::Display for ValueType {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// The decoded file header.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct Header {
    /// Which layout the file has.
    pub layout: Layout,
    /// The board's wall-clock time when the log started, seconds (Unix time).
    pub wall_clock_s: u32,
    /// Values per record.
    pub fields: u8,
    /// Element type of every value.
    pub value_type: ValueType,
    /// Bytes of values per record (without the timestamp of the new layout).
    pub record_size: u16,
}

impl Header {
    /// Bytes per record on disk, timestamp included.
    pub fn record_len(&self) -> usize {
        self.layout.record_len(self.record_size)
    }
}

/// A decoded log.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MwLog {
    /// The header.
    pub header: Header,
    /// `fields × N` values; `timestamps_us` is filled for the timestamped layout.
    pub samples: Samples,
    /// What the reader noticed but could work around.
    pub warnings: Vec<MwlogWarning>,
}

/// Something odd in a log that did not stop the reader.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum MwlogWarning {
    /// The last record is incomplete (the logger was stopped mid-write); it was dropped,
    /// not zero-padded as MATLAB's reader does.
    TruncatedRecord {
        /// Offset of the incomplete record in the file.
        offset: usize,
        /// Bytes of it present.
        bytes: usize,
        /// Bytes a complete record has.
        record_len: usize,
    },
    /// The header is valid but no complete record follows it.
    NoRecords,
    /// A timestamp is smaller than the one before it (new layout only); the first such
    /// record is reported.
    TimestampBackwards {
        /// Index of the record (0-based).
        record: usize,
        /// Timestamp of the record before, µs.
        previous_us: u64,
        /// Timestamp of this record, µs.
        found_us: u64,
    },
}

impl fmt::Display for MwlogWarning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            MwlogWarning::TruncatedRecord { offset, bytes, record_len } => write!(
                f,
                "the last record (at byte {offset}) has only {bytes} of its {record_len} bytes; \
                 it was dropped (MATLAB would pad it with zeros). The logger was probably \
                 stopped while writing; the other records are fine"
            ),
            MwlogWarning::NoRecords => {
                write!(f, "the log has a valid header but no records: log for longer before stopping")
            }
            MwlogWarning::TimestampBackwards { record, previous_us, found_us } => write!(
                f,
                "record {record} has timestamp {found_us} µs, earlier than the previous \
                 {previous_us} µs: the board may have rebooted during the log; check the time axis"
            ),
        }
    }
}

impl Bilingual for MwlogWarning {
    fn zh(&self) -> String {
        match self {
            MwlogWarning::TruncatedRecord { offset, bytes, record_len } => format!(
                "最后一条记录（第 {offset} 字节处）只有 {bytes}/{record_len} 字节，已舍弃\
                 （MATLAB 会用零补齐）。记录器可能在写入时被停止；其余记录正常"
            ),
            MwlogWarning::NoRecords => "日志头有效，但没有任何记录：请记录更长时间再停止".to_string(),
            MwlogWarning::TimestampBackwards { record, previous_us, found_us } => format!(
                "第 {record} 条记录的时间戳 {found_us} µs 早于前一条的 {previous_us} µs：\
                 飞控可能在记录期间重启，请检查时间轴"
            ),
        }
    }

    fn params(&self) -> crate::lang::Params {
        match self {
            MwlogWarning::TruncatedRecord { offset, bytes, record_len } => {
                crate::params! {"offset" => *offset, "bytes" => *bytes, "record_len" => *record_len}
            }
            MwlogWarning::NoRecords => crate::params! {},
            MwlogWarning::TimestampBackwards { record, previous_us, found_us } => {
                crate::params! {"record" => *record, "previous_us" => *previous_us, "found_us" => *found_us}
            }
        }
    }

    fn code(&self) -> &'static str {
        match self {
            MwlogWarning::TruncatedRecord { .. } => "mwlog.truncated_record",
            MwlogWarning::NoRecords => "mwlog.no_records",
            MwlogWarning::TimestampBackwards { .. } => "mwlog.timestamp_backwards",
        }
    }
}

/// Why a log cannot be read or written.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MwlogError {
    /// Fewer bytes than the header needs.
    #[error(
        "the file ends at byte {found}, inside the log header ({needed} bytes needed): \
         it is not a complete MWLOG file; copy it from the SD card again"
    )]
    Truncated {
        /// Bytes the header needs.
        needed: usize,
        /// Bytes present.
        found: usize,
    },
    /// The file does not start with `MWLOG`.
    #[error(
        "the file starts with {found:?}, not \"MWLOGV01\" or \"MWLOG\": it is not a log of \
         the Pixhawk support package's binary logger; choose the .bin file from the SD card"
    )]
    BadMagic {
        /// The first bytes, printable characters as they are, others escaped.
        found: String,
    },
    /// Type code 0 or ≥ 11.
    #[error("the header's type code is {code}, which is not a known type (1–9): the file is damaged or not a MWLOG log")]
    UnknownType {
        /// The code.
        code: u8,
    },
    /// Type code 10: Simulink fixed point, whose scaling is not stored in the file.
    #[error(
        "the log holds fixed-point values (type code 10); they cannot be decoded without \
         their scaling, which the file does not store. Log the signals as single or double"
    )]
    FixedPoint,
    /// The header claims zero fields per record.
    #[error(
        "the header says each record has 0 fields: the file is damaged or the logger block had no input"
    )]
    ZeroFields,
    /// `record_size ≠ fields × element size`.
    #[error(
        "the header's record size is {record_size} bytes, but {fields} fields of {value_type} \
         need {expected}: the header is damaged or this is another format"
    )]
    RecordSizeMismatch {
        /// Record size in the header.
        record_size: u16,
        /// Fields in the header.
        fields: u8,
        /// Type in the header.
        value_type: ValueType,
        /// `fields × size`.
        expected: usize,
    },
    /// Writing: the samples do not fit in one header (more than 255 fields, or none).
    #[error("a log record holds 1 to 255 fields; these samples have {fields}")]
    FieldCount {
        /// The samples' field count.
        fields: usize,
    },
    /// Writing: the values are not a whole number of records.
    #[error("the samples hold {values} values, not a multiple of {fields} fields")]
    Ragged {
        /// Number of values.
        values: usize,
        /// Fields per record.
        fields: usize,
    },
    /// Writing: a value does not fit the chosen type.
    #[error(
        "record {record}, field {field}: {value} cannot be stored as {value_type} \
         (out of range, not a whole number, or NaN); choose a wider type"
    )]
    NotRepresentable {
        /// Record index (0-based).
        record: usize,
        /// Field index (0-based).
        field: usize,
        /// The value.
        value: f64,
        /// The chosen type.
        value_type: ValueType,
    },
    /// Writing the timestamped layout: timestamps missing or not one per record.
    #[error(
        "the timestamped layout needs one timestamp per record: {records} records, {timestamps} timestamps"
    )]
    MissingTimestamps {
        /// Records.
        records: usize,
        /// Timestamps given.
        timestamps: usize,
    },
}

impl Bilingual for MwlogError {
    fn zh(&self) -> String {
        match self {
            MwlogError::Truncated { needed, found } => format!(
                "文件在第 {found} 字节处结束，位于日志头内部（需要 {needed} 字节）：\
                 这不是完整的 MWLOG 文件，请从 SD 卡重新复制"
            ),
            MwlogError::BadMagic { found } => format!(
                "文件以 {found:?} 开头，而不是 \"MWLOGV01\" 或 \"MWLOG\"：\
                 它不是 Pixhawk 支持包二进制记录器的日志，请选择 SD 卡上的 .bin 文件"
            ),
            MwlogError::UnknownType { code } => {
                format!("日志头的类型码是 {code}，不是已知类型（1–9）：文件已损坏或不是 MWLOG 日志")
            }
            MwlogError::FixedPoint => "日志保存的是定点数（类型码 10）；文件中没有其缩放系数，无法解码。\
                                        请将信号以 single 或 double 类型记录"
                .to_string(),
            MwlogError::ZeroFields => {
                "日志头表明每条记录有 0 个字段：文件已损坏，或记录模块没有输入".to_string()
            }
            MwlogError::RecordSizeMismatch { record_size, fields, value_type, expected } => format!(
                "日志头的记录长度为 {record_size} 字节，但 {fields} 个 {value_type} 字段需要 \
                 {expected} 字节：日志头已损坏，或这是另一种格式"
            ),
            MwlogError::FieldCount { fields } => {
                format!("每条日志记录包含 1 到 255 个字段；这些样本有 {fields} 个")
            }
            MwlogError::Ragged { values, fields } => {
                format!("样本共有 {values} 个数值，不是字段数 {fields} 的整数倍")
            }
            MwlogError::NotRepresentable { record, field, value, value_type } => format!(
                "第 {record} 条记录第 {field} 个字段：{value} 无法存为 {value_type}\
                 （超出范围、不是整数或为 NaN），请选择更宽的类型"
            ),
            MwlogError::MissingTimestamps { records, timestamps } => {
                format!("带时间戳的格式要求每条记录一个时间戳：共 {records} 条记录，{timestamps} 个时间戳")
            }
        }
    }

    fn params(&self) -> crate::lang::Params {
        match self {
            MwlogError::Truncated { needed, found } => {
                crate::params! {"needed" => *needed, "found" => *found}
            }
            MwlogError::BadMagic { found } => crate::params! {"found" => found.as_str()},
            MwlogError::UnknownType { code } => crate::params! {"code" => *code},
            MwlogError::RecordSizeMismatch { record_size, fields, value_type, expected } => crate::params! {
                "record_size" => u32::from(*record_size), "fields" => *fields,
                "value_type" => value_type.name(), "expected" => *expected
            },
            MwlogError::FieldCount { fields } => crate::params! {"fields" => *fields},
            MwlogError::Ragged { values, fields } => {
                crate::params! {"values" => *values, "fields" => *fields}
            }
            MwlogError::NotRepresentable { record, field, value, value_type } => crate::params! {
                "record" => *record, "field" => *field, "value" => *value, "value_type" => value_type.name()
            },
            MwlogError::MissingTimestamps { records, timestamps } => {
                crate::params! {"records" => *records, "timestamps" => *timestamps}
            }
            MwlogError::FixedPoint | MwlogError::ZeroFields => crate::params! {},
        }
    }

    fn code(&self) -> &'static str {
        match self {
            MwlogError::Truncated { .. } => "mwlog.truncated",
            MwlogError::BadMagic { .. } => "mwlog.bad_magic",
            MwlogError::UnknownType { .. } => "mwlog.unknown_type",
            MwlogError::FixedPoint => "mwlog.fixed_point",
            MwlogError::ZeroFields => "mwlog.zero_fields",
            MwlogError::RecordSizeMismatch { .. } => "mwlog.record_size_mismatch",
            MwlogError::FieldCount { .. } => "mwlog.field_count",
            MwlogError::Ragged { .. } => "mwlog.ragged",
            MwlogError::NotRepresentable { .. } => "mwlog.not_representable",
            MwlogError::MissingTimestamps { .. } => "mwlog.missing_timestamps",
        }
    }
}

/// The board's unset clock, as in the course's files (2000-01-01T04:08:10Z): the wall
/// clock of every `.bin` the lab writes.
pub const UNSET_CLOCK_S: u32 = 946_699_690;

/// True when `bytes` start like a MWLOG file of either layout.
pub fn looks_like(bytes: &[u8]) -> bool {
    bytes.starts_with(MAGIC)
}

/// Reads a log of either layout.
///
/// ```
/// use imucal::io::mwlog::{self, Layout, ValueType};
/// use imucal::Samples;
///
/// let s = Samples { fields: 3, values: vec![0.25, -0.5, 9.75], timestamps_us: Some(vec![4000]) };
/// let bytes = mwlog::write(Layout::Timestamped, 0, ValueType::Single, &s)?;
/// assert_eq!(bytes.len(), 13 + 3 * 4 + 8);
/// let log = mwlog::read(&bytes)?;
/// assert_eq!(log.header.layout, Layout::Timestamped);
/// assert_eq!(log.samples, s);
/// # Ok::<(), mwlog::MwlogError>(())
/// ```
pub fn read(bytes: &[u8]) -> Result<MwLog, MwlogError> {
    if !bytes.starts_with(MAGIC) {
        return Err(MwlogError::BadMagic { found: printable(bytes.get(..8).unwrap_or(bytes)) });
    }
    let header = if bytes.get(MAGIC.len()..MAGIC_V01.len()) == Some(&MAGIC_V01[MAGIC.len()..]) {
        // "V01" could in principle be the first bytes of a new-layout clock; prefer V01
        // unless only the new layout divides the file size evenly.
        match (parse_header(bytes, Layout::V01), parse_header(bytes, Layout::Timestamped)) {
            (Ok(v01), Ok(ts)) if !fits(bytes, &v01) && fits(bytes, &ts) => ts,
            (v01, _) => v01?,
        }
    } else {
        parse_header(bytes, Layout::Timestamped)?
    };
    Ok(decode(bytes, header))
}

/// Whether the body after the header is a whole number of records.
fn fits(bytes: &[u8], h: &Header) -> bool {
    (bytes.len() - h.layout.header_len()) % h.record_len() == 0
}

fn parse_header(bytes: &[u8], layout: Layout) -> Result<Header, MwlogError> {
    let (len, clock, fields, ty, size) = match layout {
        Layout::V01 => (V01_HEADER_LEN, V01_CLOCK, V01_FIELDS, V01_TYPE, V01_RECORD_SIZE),
        Layout::Timestamped => (TS_HEADER_LEN, TS_CLOCK, TS_FIELDS, TS_TYPE, TS_RECORD_SIZE),
    };
    let h = bytes.get(..len).ok_or(MwlogError::Truncated { needed: len, found: bytes.len() })?;
    let wall_clock_s = u32::from_le_bytes([h[clock], h[clock + 1], h[clock + 2], h[clock + 3]]);
    let fields = h[fields];
    let value_type = ValueType::from_code(h[ty])?;
    let record_size = u16::from_le_bytes([h[size], h[size + 1]]);
    if fields == 0 {
        return Err(MwlogError::ZeroFields);
    }
    let expected = usize::from(fields) * value_type.size();
    if usize::from(record_size) != expected {
        return Err(MwlogError::RecordSizeMismatch { record_size, fields, value_type, expected });
    }
    Ok(Header { layout, wall_clock_s, fields, value_type, record_size })
}

fn decode(bytes: &[u8], header: Header) -> MwLog {
    let start = header.layout.header_len();
    let record_len = header.record_len();
    let body = bytes.get(start..).unwrap_or(&[]);
    let records = body.chunks_exact(record_len);
    let rest = records.remainder().len();
    let n = records.len();
    let size = header.value_type.size();
    let mut values = Vec::with_capacity(n * usize::from(header.fields));
    let mut timestamps = (header.layout == Layout::Timestamped).then(|| Vec::with_capacity(n));
    let mut warnings = Vec::new();
    for (k, rec) in records.enumerate() {
        let (data, stamp) = rec.split_at(usize::from(header.record_size));
        values.extend(data.chunks_exact(size).map(|b| header.value_type.decode(b)));
        if let Some(ts) = timestamps.as_mut() {
            let mut a = [0u8; TIMESTAMP_LEN];
            a.copy_from_slice(stamp);
            let t = u64::from_le_bytes(a);
            if let Some(&prev) = ts.last() {
                if t < prev && !warnings.iter().any(|w| matches!(w, MwlogWarning::TimestampBackwards { .. }))
                {
                    warnings.push(MwlogWarning::TimestampBackwards {
                        record: k,
                        previous_us: prev,
                        found_us: t,
                    });
                }
            }
            ts.push(t);
        }
    }
    if n == 0 {
        warnings.push(MwlogWarning::NoRecords);
    }
    if rest != 0 {
        warnings.push(MwlogWarning::TruncatedRecord {
            offset: start + n * record_len,
            bytes: rest,
            record_len,
        });
    }
    MwLog {
        header,
        samples: Samples { fields: usize::from(header.fields), values, timestamps_us: timestamps },
        warnings,
    }
}

/// Writes `samples` as a log (for the simulator and the capture). The timestamped layout
/// needs `samples.timestamps_us` with one entry per record; V01 ignores them.
pub fn write(
    layout: Layout,
    wall_clock_s: u32,
    value_type: ValueType,
    samples: &Samples,
) -> Result<Vec<u8>, MwlogError> {
    let fields = u8::try_from(samples.fields)
        .ok()
        .filter(|&f| f > 0)
        .ok_or(MwlogError::FieldCount { fields: samples.fields })?;
    if samples.values.len() % samples.fields != 0 {
        return Err(MwlogError::Ragged { values: samples.values.len(), fields: samples.fields });
    }
    let n = samples.len();
    let stamps = match layout {
        Layout::V01 => None,
        Layout::Timestamped => match &samples.timestamps_us {
            Some(t) if t.len() == n => Some(t),
            other => {
                return Err(MwlogError::MissingTimestamps {
                    records: n,
                    timestamps: other.as_ref().map_or(0, |t| t.len()),
                })
            }
        },
    };
    // At most 255 × 8 = 2040 bytes: always fits the u16.
    let record_size = (usize::from(fields) * value_type.size()) as u16;
    let mut out = Vec::with_capacity(layout.header_len() + n * layout.record_len(record_size));
    out.extend_from_slice(layout.magic());
    out.extend_from_slice(&wall_clock_s.to_le_bytes());
    out.push(fields);
    out.push(value_type.code());
    out.extend_from_slice(&record_size.to_le_bytes());
    for (record, values) in samples.records().enumerate() {
        for (field, &value) in values.iter().enumerate() {
            value_type.encode(value, &mut out).ok_or(MwlogError::NotRepresentable {
                record,
                field,
                value,
                value_type,
            })?;
        }
        if let Some(t) = stamps.and_then(|t| t.get(record)) {
            out.extend_from_slice(&t.to_le_bytes());
        }
    }
    Ok(out)
}

/// Printable ASCII as is, other bytes as `\xNN`, for messages about unknown files.
pub(crate) fn printable(bytes: &[u8]) -> String {
    bytes
        .iter()
        .map(|&b| if (0x20..0x7f).contains(&b) { char::from(b).to_string() } else { format!("\\x{b:02x}") })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn v01_header(fields: u8, code: u8, size: u16) -> Vec<u8> {
        let mut b = MAGIC_V01.to_vec();
        b.extend_from_slice(&946_684_800u32.to_le_bytes());
        b.push(fields);
        b.push(code);
        b.extend_from_slice(&size.to_le_bytes());
        b
    }

    #[test]
    fn v01_int16_header_and_values_at_the_documented_offsets() {
        let mut b = v01_header(3, 5, 6);
        for v in [1i16, -2, 300, -32768, 32767, 0] {
            b.extend_from_slice(&v.to_le_bytes());
        }
        let log = read(&b).expect("valid log");
        assert_eq!(log.header.layout, Layout::V01);
        assert_eq!(log.header.wall_clock_s, 946_684_800);
        assert_eq!(log.header.value_type, ValueType::Int16);
        assert_eq!(log.samples.values, vec![1., -2., 300., -32768., 32767., 0.]);
        assert_eq!(log.samples.timestamps_us, None);
        assert!(log.warnings.is_empty());
    }

    #[test]
    fn type_codes_round_trip_and_reject_fixed_point_and_unknown() {
        for t in ValueType::ALL {
            assert_eq!(ValueType::from_code(t.code()), Ok(t));
        }
        assert_eq!(ValueType::from_code(0), Err(MwlogError::UnknownType { code: 0 }));
        assert_eq!(ValueType::from_code(10), Err(MwlogError::FixedPoint));
        assert_eq!(ValueType::from_code(11), Err(MwlogError::UnknownType { code: 11 }));
        assert_eq!(ValueType::from_code(255), Err(MwlogError::UnknownType { code: 255 }));
        assert!(MwlogError::FixedPoint.to_string().contains("scaling"));
    }

    #[test]
    fn encode_refuses_instead_of_wrapping() {
        let mut out = Vec::new();
        assert!(ValueType::Int8.encode(128.0, &mut out).is_none());
        assert!(ValueType::Uint8.encode(-1.0, &mut out).is_none());
        assert!(ValueType::Int16.encode(0.5, &mut out).is_none());
        assert!(ValueType::Uint32.encode(f64::NAN, &mut out).is_none());
        assert!(ValueType::Logical.encode(2.0, &mut out).is_none());
        assert!(ValueType::Single.encode(1e39, &mut out).is_none());
        assert!(out.is_empty());
        assert!(ValueType::Single.encode(f64::INFINITY, &mut out).is_some());
        assert!(ValueType::Int32.encode(-2147483648.0, &mut out).is_some());
    }

    #[test]
    fn printable_escapes_control_bytes() {
        assert_eq!(printable(b"MZ\x90\x00"), "MZ\\x90\\x00");
    }
}
