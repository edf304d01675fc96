//! The two MWLOG layouts on disk: magics, header offsets, element types, and what the
//! reader and the writer report, in both languages.

use std::fmt;
use ts_rs::TS;

use serde::Serialize;

/// Magic of the old layout.
pub const MAGIC_V01: &[u8; 8] = b"MWLOGV01";
/// Magic shared by both layouts (the new layout has only this).
pub const MAGIC: &[u8; 5] = b"MWLOG";

pub(super) const V01_HEADER_LEN: usize = 16;
pub(super) const V01_CLOCK: usize = 8;
pub(super) const V01_FIELDS: usize = 12;
pub(super) const V01_TYPE: usize = 13;
pub(super) const V01_RECORD_SIZE: usize = 14;

pub(super) const TS_HEADER_LEN: usize = 13;
pub(super) const TS_CLOCK: usize = 5;
pub(super) const TS_FIELDS: usize = 9;
pub(super) const TS_TYPE: usize = 10;
pub(super) const TS_RECORD_SIZE: usize = 11;
/// The `u64` microsecond timestamp after each record of the new layout.
pub(super) const TIMESTAMP_LEN: usize = 8;

/// Type code of Simulink fixed-point data: the scaling is not in the file.
pub(super) const FIXED_POINT_CODE: u8 = 10;

/// Which of the two header layouts a file has.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, TS)]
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
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, TS)]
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

    /// Appends the values in `bytes` (a whole number of them) to `out`, choosing the decoder
    /// once for all of them rather than once per value.
    pub(super) fn decode_into(self, bytes: &[u8], out: &mut Vec<f64>) {
        struct Append<'a>(&'a [u8], &'a mut Vec<f64>);
        impl Decode for Append<'_> {
            type Out = ();
            fn each<const N: usize>(self, f: impl Fn([u8; N]) -> f64 + Sync) {
                self.1.extend(self.0.chunks_exact(N).map(|b| value(b, &f)));
            }
        }
        self.decode_with(Append(bytes, out));
    }

    /// The values in `bytes` (a whole number of them), decoded on every core natively: a
    /// 1e6-record log is 3e6 values, and each thread writes (and faults in) its own part.
    pub(super) fn decode(self, bytes: &[u8]) -> Vec<f64> {
        struct Map<'a>(&'a [u8]);
        impl Decode for Map<'_> {
            type Out = Vec<f64>;
            fn each<const N: usize>(self, f: impl Fn([u8; N]) -> f64 + Sync) -> Vec<f64> {
                crate::par::map_runs(self.0, N, |b| value(b, &f))
            }
        }
        self.decode_with(Map(bytes))
    }

    /// `sink` run with this type's decoder, chosen once.
    fn decode_with<D: Decode>(self, sink: D) -> D::Out {
        match self {
            ValueType::Double => sink.each(f64::from_le_bytes),
            ValueType::Single => sink.each(|a| f64::from(f32::from_le_bytes(a))),
            ValueType::Int32 => sink.each(|a| f64::from(i32::from_le_bytes(a))),
            ValueType::Uint32 => sink.each(|a| f64::from(u32::from_le_bytes(a))),
            ValueType::Int16 => sink.each(|a| f64::from(i16::from_le_bytes(a))),
            ValueType::Uint16 => sink.each(|a| f64::from(u16::from_le_bytes(a))),
            ValueType::Int8 => sink.each(|a| f64::from(i8::from_le_bytes(a))),
            ValueType::Uint8 | ValueType::Logical => sink.each(|[b]: [u8; 1]| f64::from(b)),
        }
    }

    /// Encodes one value, or `None` when it is not exactly representable in an integer type
    /// (out of range, fractional, NaN) or overflows single precision.
    pub(super) fn encode(self, v: f64, out: &mut Vec<u8>) -> Option<()> {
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
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, TS)]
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

crate::messages! {
    /// Something odd in a log that did not stop the reader.
    #[derive(Debug, Clone, PartialEq, Eq, Serialize, TS)]
    #[serde(tag = "kind", rename_all = "snake_case")]
    pub enum MwlogWarning about File {
        /// The last record is incomplete (the logger was stopped mid-write); it was dropped,
        /// not zero-padded as MATLAB's reader does.
        TruncatedRecord {
            /// Offset of the incomplete record in the file.
            offset: usize,
            /// Bytes of it present.
            bytes: usize,
            /// Bytes a complete record has.
            record_len: usize,
        } => "mwlog.truncated_record",
            en: "the last record (at byte {offset}) has only {bytes} of its {record_len} bytes; \
                it was dropped (MATLAB would pad it with zeros). The logger was probably \
                stopped while writing; the other records are fine",
            zh: "最后一条记录（第 {offset} 字节处）只有 {bytes}/{record_len} 字节，已舍弃\
                （MATLAB 会用零补齐）。记录器可能在写入时被停止；其余记录正常";
        /// The header is valid but no complete record follows it.
        NoRecords => "mwlog.no_records",
            en: "the log has a valid header but no records: log for longer before stopping",
            zh: "日志头有效，但没有任何记录：请记录更长时间再停止";
        /// A timestamp is smaller than the one before it (new layout only); the first such
        /// record is reported.
        TimestampBackwards {
            /// Index of the record (0-based).
            record: usize,
            /// Timestamp of the record before, µs.
            previous_us: u64,
            /// Timestamp of this record, µs.
            found_us: u64,
        } => "mwlog.timestamp_backwards",
            en: "record {record} has timestamp {found_us} µs, earlier than the previous \
                {previous_us} µs: the board may have rebooted during the log; check the time axis",
            zh: "第 {record} 条记录的时间戳 {found_us} µs 早于前一条的 {previous_us} µs：\
                飞控可能在记录期间重启，请检查时间轴";
    }
}

crate::messages! {
    /// Why a log cannot be read or written.
    #[derive(Debug, Clone, PartialEq)]
    pub enum MwlogError about File impl Error {
        /// Fewer bytes than the header needs.
        Truncated {
            /// Bytes the header needs.
            needed: usize,
            /// Bytes present.
            found: usize,
        } => "mwlog.truncated",
            en: "the file ends at byte {found}, inside the log header ({needed} bytes needed): \
                it is not a complete MWLOG file; copy it from the SD card again",
            zh: "文件在第 {found} 字节处结束，位于日志头内部（需要 {needed} 字节）：\
                这不是完整的 MWLOG 文件，请从 SD 卡重新复制";
        /// The file does not start with `MWLOG`.
        BadMagic {
            /// The first bytes, printable characters as they are, others escaped.
            found: String,
        } => "mwlog.bad_magic",
            en: "the file starts with {found:?}, not \"MWLOGV01\" or \"MWLOG\": it is not a log of \
                the Pixhawk support package's binary logger; choose the .bin file from the SD card",
            zh: "文件以 {found:?} 开头，而不是 \"MWLOGV01\" 或 \"MWLOG\"：\
                它不是 Pixhawk 支持包二进制记录器的日志，请选择 SD 卡上的 .bin 文件";
        /// Type code 0 or ≥ 11.
        UnknownType {
            /// The code.
            code: u8,
        } => "mwlog.unknown_type",
            en: "the header's type code is {code}, which is not a known type (1–9): the file is damaged or not a MWLOG log",
            zh: "日志头的类型码是 {code}，不是已知类型（1–9）：文件已损坏或不是 MWLOG 日志";
        /// Type code 10: Simulink fixed point, whose scaling is not stored in the file.
        FixedPoint => "mwlog.fixed_point",
            en: "the log holds fixed-point values (type code 10); they cannot be decoded without \
                their scaling, which the file does not store. Log the signals as single or double",
            zh: "日志保存的是定点数（类型码 10）；文件中没有其缩放系数，无法解码。\
                请将信号以 single 或 double 类型记录";
        /// The header claims zero fields per record.
        ZeroFields => "mwlog.zero_fields",
            en: "the header says each record has 0 fields: the file is damaged or the logger block had no input",
            zh: "日志头表明每条记录有 0 个字段：文件已损坏，或记录模块没有输入";
        /// `record_size ≠ fields × element size`.
        RecordSizeMismatch {
            /// Record size in the header.
            record_size: u16,
            /// Fields in the header.
            fields: u8,
            /// Type in the header.
            value_type: ValueType,
            /// `fields × size`.
            expected: usize,
        } => "mwlog.record_size_mismatch",
            en: "the header's record size is {record_size} bytes, but {fields} fields of {value_type} \
                need {expected}: the header is damaged or this is another format",
            zh: "日志头的记录长度为 {record_size} 字节，但 {fields} 个 {value_type} 字段需要 \
                {expected} 字节：日志头已损坏，或这是另一种格式",
            params { "record_size" => u32::from(*record_size), "fields" => *fields, "value_type" => value_type.name(), "expected" => *expected };
        /// Writing: the samples do not fit in one header (more than 255 fields, or none).
        FieldCount {
            /// The samples' field count.
            fields: usize,
        } => "mwlog.field_count",
            en: "a log record holds 1 to 255 fields; these samples have {fields}",
            zh: "每条日志记录包含 1 到 255 个字段；这些样本有 {fields} 个";
        /// Writing: the values are not a whole number of records.
        Ragged {
            /// Number of values.
            values: usize,
            /// Fields per record.
            fields: usize,
        } => "mwlog.ragged",
            en: "the samples hold {values} values, not a multiple of {fields} fields",
            zh: "样本共有 {values} 个数值，不是字段数 {fields} 的整数倍";
        /// Writing: a value does not fit the chosen type.
        NotRepresentable {
            /// Record index (0-based).
            record: usize,
            /// Field index (0-based).
            field: usize,
            /// The value.
            value: f64,
            /// The chosen type.
            value_type: ValueType,
        } => "mwlog.not_representable",
            en: "record {record}, field {field}: {value} cannot be stored as {value_type} \
                (out of range, not a whole number, or NaN); choose a wider type",
            zh: "第 {record} 条记录第 {field} 个字段：{value} 无法存为 {value_type}\
                （超出范围、不是整数或为 NaN），请选择更宽的类型",
            params { "record" => *record, "field" => *field, "value" => *value, "value_type" => value_type.name() };
        /// Writing the timestamped layout: timestamps missing or not one per record.
        MissingTimestamps {
            /// Records.
            records: usize,
            /// Timestamps given.
            timestamps: usize,
        } => "mwlog.missing_timestamps",
            en: "the timestamped layout needs one timestamp per record: {records} records, {timestamps} timestamps",
            zh: "带时间戳的格式要求每条记录一个时间戳：共 {records} 条记录，{timestamps} 个时间戳";
    }
}

/// What is done with a run of values once their decoder is known ([`ValueType::decode_with`]):
/// the decoder is a generic argument, so it is inlined into the loop.
trait Decode {
    type Out;
    fn each<const N: usize>(self, f: impl Fn([u8; N]) -> f64 + Sync) -> Self::Out;
}

/// One value of `N` bytes (every chunk handed over has exactly `N`).
#[inline(always)]
fn value<const N: usize>(bytes: &[u8], f: &impl Fn([u8; N]) -> f64) -> f64 {
    bytes.try_into().map_or(f64::NAN, f)
}
