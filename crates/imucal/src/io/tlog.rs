//! QGroundControl telemetry logs (`.tlog`) and raw MAVLink byte dumps.
//!
//! A tlog is a sequence of records, each one MAVLink frame preceded by the time it was
//! received: a big-endian `uint64` of microseconds since the Unix epoch (QGroundControl's
//! `MAVLinkProtocol::_logTimestamp`, the format pymavlink's `mavutil.mavlogfile` reads).
//!
//! ```text
//! [u64 BE µs][FE/FD frame] [u64 BE µs][FE/FD frame] …
//! ```
//!
//! [`read`] walks the records, hands each frame to the [`FrameDecoder`] (which checks it
//! exactly as on a live link) and stamps the frames with the record's time. A record cut
//! off by the end of the file, or bytes that are not a record, give a [`TlogWarning`]; the
//! frames before are kept. [`decode`] takes either a tlog or a raw dump (what a serial port
//! delivers), telling them apart with [`looks_like_tlog`].

use serde::Serialize;
use ts_rs::TS;

use crate::mavlink::{
    decode_all, DecoderStats, Frame, FrameDecoder, CRC_LEN, HEADER_V1, HEADER_V2, IFLAG_SIGNED, MAGIC_V1,
    MAGIC_V2, SIGNATURE_LEN,
};

/// Length of a record's timestamp.
pub const TIMESTAMP_LEN: usize = 8;
/// Earliest plausible timestamp: 2000-01-01T00:00:00Z in µs.
pub const MIN_PLAUSIBLE_US: u64 = 946_684_800_000_000;
/// Latest plausible timestamp: 2100-01-01T00:00:00Z in µs.
pub const MAX_PLAUSIBLE_US: u64 = 4_102_444_800_000_000;
/// How far a timestamp may be from the last good one when re-finding the record
/// boundary after damage (one hour).
const RESYNC_WINDOW_US: u64 = 3_600_000_000;

/// A frame with the time it was logged (`None` in a raw dump).
#[derive(Debug, Clone, PartialEq, Serialize, TS)]
pub struct TimedFrame {
    /// µs since the Unix epoch, from the tlog record.
    pub timestamp_us: Option<u64>,
    /// The frame.
    pub frame: Frame,
}

/// Which kind of input [`decode`] found.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, TS)]
#[serde(rename_all = "snake_case")]
pub enum LogKind {
    /// Timestamped records.
    Tlog,
    /// A plain MAVLink byte stream.
    Raw,
}

crate::messages! {
    /// Something about the file the student should know; the frames read are still valid.
    #[derive(Debug, Clone, PartialEq, Eq, Serialize, TS)]
    #[serde(tag = "kind", rename_all = "snake_case")]
    pub enum TlogWarning about File impl Error {
        /// The last record is cut off.
        Truncated {
            /// Start of the cut record.
            offset: usize,
            /// Bytes the record needs.
            needed: usize,
            /// Bytes left in the file.
            available: usize,
        } => "tlog.truncated",
            en: "the log ends inside a record at byte {offset} ({needed} bytes needed, {available} present): it was probably cut off while recording; the frames before it are kept",
            zh: "日志在第 {offset} 字节处的记录中途结束（需要 {needed} 字节，只有 {available} 字节）：可能是记录时被截断；之前的帧已保留";
        /// Bytes that are not a record; reading resumed at the next plausible record.
        Skipped {
            /// First skipped byte.
            offset: usize,
            /// Number of bytes skipped.
            skipped: usize,
        } => "tlog.skipped",
            let end = offset + skipped;
            en: "bytes {offset}..{end} are not a tlog record and were skipped: the file is damaged there",
            zh: "第 {offset}..{end} 字节不是 tlog 记录，已跳过：文件在此处损坏";
    }
}

/// Everything read from a log.
#[derive(Debug, Clone, PartialEq, Serialize, TS)]
pub struct TlogRead {
    /// Tlog or raw dump.
    pub kind: LogKind,
    /// Good frames in file order.
    pub frames: Vec<TimedFrame>,
    /// The frame decoder's counters (over the frame bytes; timestamps are not counted).
    pub stats: DecoderStats,
    /// Damage found in the record structure.
    pub warnings: Vec<TlogWarning>,
}

fn timestamp_at(bytes: &[u8], at: usize) -> Option<u64> {
    let b: [u8; TIMESTAMP_LEN] = bytes.get(at..at + TIMESTAMP_LEN)?.try_into().ok()?;
    Some(u64::from_be_bytes(b))
}

fn plausible(t: u64) -> bool {
    (MIN_PLAUSIBLE_US..=MAX_PLAUSIBLE_US).contains(&t)
}

/// Length of the frame starting at `at` as its header declares it, or `None` if there is
/// no start byte or too few bytes to tell.
fn declared_frame_len(bytes: &[u8], at: usize) -> Option<usize> {
    let magic = *bytes.get(at)?;
    let len = usize::from(*bytes.get(at + 1)?);
    match magic {
        MAGIC_V1 => Some(HEADER_V1 + len + CRC_LEN),
        MAGIC_V2 => {
            let signed = bytes.get(at + 2)? & IFLAG_SIGNED != 0;
            Some(HEADER_V2 + len + CRC_LEN + if signed { SIGNATURE_LEN } else { 0 })
        }
        _ => None,
    }
}

/// A plausible record starts at `at`: a timestamp in 2000–2100 followed by a start byte.
fn record_start(bytes: &[u8], at: usize) -> bool {
    timestamp_at(bytes, at).is_some_and(plausible)
        && matches!(bytes.get(at + TIMESTAMP_LEN), Some(&MAGIC_V1) | Some(&MAGIC_V2))
}

/// True when `bytes` look like a tlog: a record starts at 0 and, if the file goes on past
/// the first record, another starts right after it.
pub fn looks_like_tlog(bytes: &[u8]) -> bool {
    if !record_start(bytes, 0) {
        return false;
    }
    match declared_frame_len(bytes, TIMESTAMP_LEN) {
        Some(n) if bytes.len() > TIMESTAMP_LEN + n => record_start(bytes, TIMESTAMP_LEN + n),
        _ => true,
    }
}

/// Reads a tlog.
pub fn read(bytes: &[u8]) -> TlogRead {
    let mut decoder = FrameDecoder::new();
    let mut frames = Vec::new();
    let mut warnings = Vec::new();
    let mut at = 0usize;
    let mut last_time: Option<u64> = None;
    while at < bytes.len() {
        let time = timestamp_at(bytes, at).filter(|&t| plausible(t));
        let frame_at = at + TIMESTAMP_LEN;
        let Some(time) = time.filter(|_| matches!(bytes.get(frame_at), Some(&MAGIC_V1) | Some(&MAGIC_V2)))
        else {
            if bytes.len() - at < TIMESTAMP_LEN + 1 {
                warnings.push(TlogWarning::Truncated {
                    offset: at,
                    needed: TIMESTAMP_LEN + 1,
                    available: bytes.len() - at,
                });
                break;
            }
            // Damage: look for the next place where a record plausibly starts.
            let next = (at + 1..bytes.len()).find(|&p| {
                record_start(bytes, p)
                    && timestamp_at(bytes, p)
                        .is_some_and(|t| last_time.is_none_or(|l| t.abs_diff(l) <= RESYNC_WINDOW_US))
            });
            let end = next.unwrap_or(bytes.len());
            warnings.push(TlogWarning::Skipped { offset: at, skipped: end - at });
            at = end;
            continue;
        };
        let needed =
            declared_frame_len(bytes, frame_at).map_or(TIMESTAMP_LEN + HEADER_V2, |n| TIMESTAMP_LEN + n);
        let Some(record) = bytes.get(frame_at..at + needed) else {
            warnings.push(TlogWarning::Truncated { offset: at, needed, available: bytes.len() - at });
            break;
        };
        // Each record is its own section: a damaged frame cannot swallow the next record's
        // timestamp.
        decoder.push(record);
        decoder.finish();
        while let Some(frame) = decoder.next_frame() {
            frames.push(TimedFrame { timestamp_us: Some(time), frame });
        }
        last_time = Some(time);
        at += needed;
    }
    TlogRead { kind: LogKind::Tlog, frames, stats: decoder.stats().clone(), warnings }
}

/// Reads a tlog or a raw MAVLink dump, whichever `bytes` is ([`looks_like_tlog`]).
pub fn decode(bytes: &[u8]) -> TlogRead {
    if looks_like_tlog(bytes) {
        return read(bytes);
    }
    let (frames, stats) = decode_all(bytes);
    TlogRead {
        kind: LogKind::Raw,
        frames: frames.into_iter().map(|frame| TimedFrame { timestamp_us: None, frame }).collect(),
        stats,
        warnings: Vec::new(),
    }
}

/// A recording's messages as the bytes a serial port would have carried: re-encoded back to
/// back as MAVLink 2 from system 1, component 1, without tlog stamps. Replaying a recording
/// into a live session (tests, demonstrations) starts here.
pub fn serial_bytes(read: &TlogRead) -> Vec<u8> {
    let mut autopilot = crate::mavlink::Encoder { seq: 0, sysid: 1, compid: 1 };
    read.frames.iter().flat_map(|f| autopilot.encode(&f.frame.message)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mavlink::Encoder;

    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    fn tlog(times: &[u64]) -> (Vec<u8>, Vec<usize>) {
        let mut e = Encoder::ground_station();
        let mut out = Vec::new();
        let mut starts = Vec::new();
        for &t in times {
            starts.push(out.len());
            out.extend(t.to_be_bytes());
            out.extend(e.heartbeat());
        }
        (out, starts)
    }

    #[test]
    fn reads_records_with_their_times() {
        let times = [1_700_000_000_000_000, 1_700_000_000_020_000, 1_700_000_000_040_000];
        let (bytes, _) = tlog(&times);
        assert!(looks_like_tlog(&bytes));
        let r = decode(&bytes);
        assert_eq!(r.kind, LogKind::Tlog);
        assert!(r.warnings.is_empty());
        let got: Vec<_> = r.frames.iter().map(|f| (f.timestamp_us, f.frame.seq)).collect();
        assert_eq!(got, [(Some(times[0]), 0), (Some(times[1]), 1), (Some(times[2]), 2)]);
    }

    #[test]
    fn damage_is_skipped_and_reported() {
        let times = [1_700_000_000_000_000, 1_700_000_000_020_000, 1_700_000_000_040_000];
        let (mut bytes, starts) = tlog(&times);
        // Garbage inserted before the second record.
        let junk = [0x11u8; 5];
        bytes.splice(starts[1]..starts[1], junk);
        let r = read(&bytes);
        assert_eq!(r.frames.len(), 3);
        assert_eq!(r.warnings, [TlogWarning::Skipped { offset: starts[1], skipped: 5 }]);
    }

    #[test]
    fn a_raw_dump_is_not_a_tlog() {
        let mut e = Encoder::ground_station();
        let raw = [e.heartbeat(), e.heartbeat()].concat();
        assert!(!looks_like_tlog(&raw));
        let r = decode(&raw);
        assert_eq!(r.kind, LogKind::Raw);
        assert_eq!(r.frames.len(), 2);
        assert!(r.frames.iter().all(|f| f.timestamp_us.is_none()));
        assert!(!looks_like_tlog(&[]));
    }
}
