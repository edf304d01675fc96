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

use serde::Serialize;
use ts_rs::TS;

use crate::samples::Samples;

mod format;

pub use format::{Header, Layout, MwlogError, MwlogWarning, ValueType, MAGIC, MAGIC_V01};
use format::{
    TIMESTAMP_LEN, TS_CLOCK, TS_FIELDS, TS_HEADER_LEN, TS_RECORD_SIZE, TS_TYPE, V01_CLOCK, V01_FIELDS,
    V01_HEADER_LEN, V01_RECORD_SIZE, V01_TYPE,
};

/// A decoded log.
#[derive(Debug, Clone, PartialEq, Serialize, TS)]
pub struct MwLog {
    /// The header.
    pub header: Header,
    /// `fields × N` values; `timestamps_us` is filled for the timestamped layout.
    pub samples: Samples,
    /// What the reader noticed but could work around.
    pub warnings: Vec<MwlogWarning>,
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
    let mut values = Vec::with_capacity(n * usize::from(header.fields));
    let mut timestamps = None;
    let mut warnings = Vec::new();
    match header.layout {
        // Records of values alone: the body is one run of values.
        Layout::V01 => values = header.value_type.decode(body.get(..n * record_len).unwrap_or(&[])),
        Layout::Timestamped => {
            let mut ts: Vec<u64> = Vec::with_capacity(n);
            for (k, rec) in records.enumerate() {
                let (data, stamp) = rec.split_at(usize::from(header.record_size));
                header.value_type.decode_into(data, &mut values);
                let mut a = [0u8; TIMESTAMP_LEN];
                a.copy_from_slice(stamp);
                let t = u64::from_le_bytes(a);
                if let Some(&prev) = ts.last() {
                    if t < prev
                        && !warnings.iter().any(|w| matches!(w, MwlogWarning::TimestampBackwards { .. }))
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
            timestamps = Some(ts);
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

    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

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
