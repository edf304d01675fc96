//! The push-style frame decoder: bytes in, checked frames out.

use serde::Serialize;
use std::collections::BTreeMap;
use ts_rs::TS;

use super::crc::Crc16;
use super::messages::{message_info, Message};

/// Start byte of a MAVLink 1 frame.
pub const MAGIC_V1: u8 = 0xFE;
/// Start byte of a MAVLink 2 frame.
pub const MAGIC_V2: u8 = 0xFD;
/// MAVLink 2 incompatibility flag: a 13-byte signature follows the checksum.
pub const IFLAG_SIGNED: u8 = 0x01;
/// Length of the MAVLink 2 signature (link id, 48-bit timestamp, 48-bit signature).
pub const SIGNATURE_LEN: usize = 13;
/// Checksum length.
pub const CRC_LEN: usize = 2;
/// MAVLink 1 header: magic, len, seq, sysid, compid, msgid.
pub const HEADER_V1: usize = 6;
/// MAVLink 2 header: magic, len, incompat, compat, seq, sysid, compid, msgid (3 bytes).
pub const HEADER_V2: usize = 10;
/// The longest frame: a signed MAVLink 2 frame with a 255-byte payload.
pub const MAX_FRAME: usize = HEADER_V2 + 255 + CRC_LEN + SIGNATURE_LEN;

// Header offsets shared by both versions, then per version.
const OFF_LEN: usize = 1;
const V1_SEQ: usize = 2;
const V1_SYSID: usize = 3;
const V1_COMPID: usize = 4;
const V1_MSGID: usize = 5;
const V2_INCOMPAT: usize = 2;
const V2_COMPAT: usize = 3;
const V2_SEQ: usize = 4;
const V2_SYSID: usize = 5;
const V2_COMPID: usize = 6;
const V2_MSGID: usize = 7;

/// Protocol version of a frame.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, TS)]
#[serde(rename_all = "lowercase")]
pub enum Version {
    /// MAVLink 1 (start byte 0xFE).
    V1,
    /// MAVLink 2 (start byte 0xFD).
    V2,
}

/// One checked frame.
#[derive(Debug, Clone, PartialEq, Serialize, TS)]
pub struct Frame {
    /// Protocol version.
    pub version: Version,
    /// Position of the start byte in everything pushed into the decoder.
    pub offset: u64,
    /// Bytes the frame took on the wire (header, payload, checksum, signature).
    pub len: usize,
    /// Payload length on the wire (after MAVLink 2 truncation of trailing zeros).
    pub payload_len: u8,
    /// Sequence number.
    pub seq: u8,
    /// Sender's system id.
    pub sysid: u8,
    /// Sender's component id.
    pub compid: u8,
    /// Message id.
    pub msgid: u32,
    /// MAVLink 2 incompatibility flags (0 for MAVLink 1).
    pub incompat_flags: u8,
    /// MAVLink 2 compatibility flags (0 for MAVLink 1).
    pub compat_flags: u8,
    /// True when the frame carried a signature (not verified: the lab has no key).
    pub signed: bool,
    /// The decoded message.
    pub message: Message,
}

/// What the decoder saw. Invariant: `bytes_in = frame_bytes + dropped_bytes + pending`
/// (see [`FrameDecoder::pending`]).
#[derive(Debug, Clone, Default, PartialEq, Eq, Serialize, TS)]
pub struct DecoderStats {
    /// Bytes pushed.
    pub bytes_in: u64,
    /// Bytes inside good frames.
    pub frame_bytes: u64,
    /// Bytes discarded: garbage between frames and the start bytes of rejected candidates.
    pub dropped_bytes: u64,
    /// Good frames.
    pub good_frames: u64,
    /// Good frames per message name.
    pub frames: BTreeMap<&'static str, u64>,
    /// Good MAVLink 1 frames.
    pub v1_frames: u64,
    /// Good MAVLink 2 frames.
    pub v2_frames: u64,
    /// Good frames that carried a signature.
    pub signed_frames: u64,
    /// Candidates whose checksum did not match.
    pub crc_errors: u64,
    /// Candidates with a message id the core does not know (no CRC_EXTRA to check them).
    pub unknown_ids: u64,
    /// MAVLink 2 candidates with incompatibility flags other than "signed".
    pub unknown_incompat: u64,
    /// Candidates cut off by the end of the input ([`FrameDecoder::finish`]).
    pub incomplete: u64,
}

/// A push-style MAVLink 1/2 frame decoder.
///
/// Push bytes in chunks of any size with [`push`](Self::push), take frames with
/// [`next_frame`](Self::next_frame) until it returns `None`. A candidate that fails (bad
/// checksum, unknown id, unknown incompatibility flag) costs only its start byte: scanning
/// resumes at the next byte, so a frame that begins inside a bad candidate is still found.
/// The result does not depend on how the input was split. Memory: the last pushed chunk
/// plus at most one partial frame ([`MAX_FRAME`] bytes); garbage is dropped as it is
/// scanned.
#[derive(Debug, Clone, Default)]
pub struct FrameDecoder {
    buf: Vec<u8>,
    /// Scan position in `buf`; bytes before it are consumed.
    pos: usize,
    /// Stream offset of `buf[0]`.
    base: u64,
    at_end: bool,
    stats: DecoderStats,
}

/// The outcome of looking at the bytes from a start byte on.
enum Candidate {
    NeedMore,
    Reject,
    Good(Box<Frame>),
}

impl FrameDecoder {
    /// An empty decoder.
    pub fn new() -> Self {
        Self::default()
    }

    /// Appends bytes. Frames become available through [`next_frame`](Self::next_frame).
    pub fn push(&mut self, bytes: &[u8]) {
        self.compact();
        self.at_end = false;
        self.buf.extend_from_slice(bytes);
        self.stats.bytes_in += bytes.len() as u64;
    }

    /// Declares the end of the input (end of a file, or of one tlog record): a candidate
    /// still waiting for bytes is rejected and the bytes after its start rescanned. Pushing
    /// again starts a new section.
    pub fn finish(&mut self) {
        self.at_end = true;
    }

    /// The next good frame, or `None` when the buffered bytes hold no complete frame.
    pub fn next_frame(&mut self) -> Option<Frame> {
        loop {
            let rest = self.buf.get(self.pos..).unwrap_or_default();
            let Some(skip) = rest.iter().position(|&b| b == MAGIC_V1 || b == MAGIC_V2) else {
                self.drop_bytes(rest.len());
                self.compact();
                return None;
            };
            self.drop_bytes(skip);
            let offset = self.base + self.pos as u64;
            match self.candidate(offset) {
                Candidate::Good(frame) => {
                    self.pos += frame.len;
                    self.count(&frame);
                    return Some(*frame);
                }
                Candidate::Reject => self.drop_bytes(1),
                Candidate::NeedMore if self.at_end => {
                    self.stats.incomplete += 1;
                    self.drop_bytes(1);
                }
                Candidate::NeedMore => {
                    self.compact();
                    return None;
                }
            }
        }
    }

    /// Counters so far.
    pub fn stats(&self) -> &DecoderStats {
        &self.stats
    }

    /// Bytes held that are neither a frame yet nor dropped (a partial candidate, or bytes
    /// not scanned yet).
    pub fn pending(&self) -> usize {
        self.buf.len().saturating_sub(self.pos)
    }

    fn drop_bytes(&mut self, n: usize) {
        self.pos += n;
        self.stats.dropped_bytes += n as u64;
    }

    fn compact(&mut self) {
        if self.pos > 0 {
            let n = self.pos.min(self.buf.len());
            self.buf.drain(..n);
            self.base += n as u64;
            self.pos = 0;
        }
    }

    fn count(&mut self, f: &Frame) {
        let s = &mut self.stats;
        s.frame_bytes += f.len as u64;
        s.good_frames += 1;
        *s.frames.entry(f.message.name()).or_insert(0) += 1;
        match f.version {
            Version::V1 => s.v1_frames += 1,
            Version::V2 => s.v2_frames += 1,
        }
        s.signed_frames += u64::from(f.signed);
    }

    /// Looks at the bytes from `self.pos` (a start byte) on.
    fn candidate(&mut self, offset: u64) -> Candidate {
        let b = self.buf.get(self.pos..).unwrap_or_default();
        let at = |i: usize| b.get(i).copied().unwrap_or(0);
        let v2 = at(0) == MAGIC_V2;
        let header = if v2 { HEADER_V2 } else { HEADER_V1 };
        if b.len() < header {
            return Candidate::NeedMore;
        }
        let (incompat, compat, seq, sysid, compid, msgid) = if v2 {
            let id = u32::from_le_bytes([at(V2_MSGID), at(V2_MSGID + 1), at(V2_MSGID + 2), 0]);
            (at(V2_INCOMPAT), at(V2_COMPAT), at(V2_SEQ), at(V2_SYSID), at(V2_COMPID), id)
        } else {
            (0, 0, at(V1_SEQ), at(V1_SYSID), at(V1_COMPID), u32::from(at(V1_MSGID)))
        };
        if incompat & !IFLAG_SIGNED != 0 {
            self.stats.unknown_incompat += 1;
            return Candidate::Reject;
        }
        let Some(info) = message_info(msgid) else {
            self.stats.unknown_ids += 1;
            return Candidate::Reject;
        };
        let payload_len = at(OFF_LEN);
        let signed = incompat & IFLAG_SIGNED != 0;
        let body = header + usize::from(payload_len);
        let len = body + CRC_LEN + if signed { SIGNATURE_LEN } else { 0 };
        let (Some(crc_input), Some(crc_bytes)) = (b.get(1..body), b.get(body..body + CRC_LEN)) else {
            return Candidate::NeedMore;
        };
        if b.len() < len {
            return Candidate::NeedMore;
        }
        let mut crc = Crc16::new();
        crc.extend(crc_input);
        crc.push(info.crc_extra);
        if crc.value() != u16::from_le_bytes([crc_bytes[0], crc_bytes[1]]) {
            self.stats.crc_errors += 1;
            return Candidate::Reject;
        }
        let payload = b.get(header..body).unwrap_or_default();
        let Some(message) = Message::decode(msgid, payload) else {
            return Candidate::Reject;
        };
        Candidate::Good(Box::new(Frame {
            version: if v2 { Version::V2 } else { Version::V1 },
            offset,
            len,
            payload_len,
            seq,
            sysid,
            compid,
            msgid,
            incompat_flags: incompat,
            compat_flags: compat,
            signed,
            message,
        }))
    }
}

/// Decodes a whole byte dump: pushes it, finishes, and returns every frame with the counters.
pub fn decode_all(bytes: &[u8]) -> (Vec<Frame>, DecoderStats) {
    let mut d = FrameDecoder::new();
    let mut frames = Vec::new();
    // Chunks keep the decoder's buffer small however large the dump.
    for chunk in bytes.chunks(4096) {
        d.push(chunk);
        frames.extend(std::iter::from_fn(|| d.next_frame()));
    }
    d.finish();
    frames.extend(std::iter::from_fn(|| d.next_frame()));
    (frames, d.stats)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mavlink::encoder::Encoder;
    use crate::mavlink::messages::Heartbeat;

    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    fn heartbeat_frame(seq: u8) -> Vec<u8> {
        let mut e = Encoder { seq, sysid: 1, compid: 1 };
        e.encode(&Message::Heartbeat(Heartbeat::ground_station()))
    }

    #[test]
    fn a_frame_inside_a_bad_candidate_is_found() {
        let good = heartbeat_frame(9);
        // A v2 candidate for HEARTBEAT claiming 20 payload bytes: the good frame starts
        // inside its payload; its checksum bytes are the good frame's, so it fails.
        let mut s = vec![MAGIC_V2, 20, 0, 0, 0, 1, 1, 0, 0, 0];
        s.extend(&good);
        s.extend([0x55; 12]);
        let (frames, stats) = decode_all(&s);
        assert_eq!(frames.len(), 1);
        assert_eq!(frames[0].offset, 10);
        assert_eq!(frames[0].seq, 9);
        assert_eq!(stats.crc_errors, 1);
        assert_eq!(stats.frame_bytes, good.len() as u64);
        assert_eq!(stats.dropped_bytes, s.len() as u64 - good.len() as u64);
    }

    #[test]
    fn a_partial_candidate_waits_then_finish_rescans_it() {
        let good = heartbeat_frame(3);
        // A candidate claiming 200 bytes swallows the good frame until the input ends.
        let mut s = vec![MAGIC_V1, 200, 0, 1, 1, 0];
        s.extend(&good);
        let mut d = FrameDecoder::new();
        d.push(&s);
        assert!(d.next_frame().is_none());
        assert_eq!(d.pending(), s.len());
        d.finish();
        let f = d.next_frame().expect("frame after the cut candidate");
        assert_eq!(f.offset, 6);
        assert!(d.next_frame().is_none());
        assert_eq!(d.stats().incomplete, 1);
        assert_eq!(d.pending(), 0);
    }

    #[test]
    fn memory_stays_bounded_on_garbage() {
        let mut d = FrameDecoder::new();
        for i in 0..1000u32 {
            let chunk: Vec<u8> = (0..64).map(|k| ((i * 64 + k) % 251) as u8 | 0x01).collect();
            d.push(&chunk);
            while d.next_frame().is_some() {}
            assert!(d.pending() <= MAX_FRAME, "pending {}", d.pending());
            assert!(d.buf.len() <= MAX_FRAME + 64);
        }
        let s = d.stats();
        assert_eq!(s.bytes_in, s.dropped_bytes + d.pending() as u64);
    }

    #[test]
    fn unknown_flags_and_ids_are_counted_not_returned() {
        let mut f = heartbeat_frame(0);
        f[V2_INCOMPAT] = 0x04;
        let mut g = heartbeat_frame(1);
        g[V2_MSGID] = 30;
        let (frames, stats) = decode_all(&[f, g].concat());
        assert!(frames.is_empty());
        assert_eq!((stats.unknown_incompat, stats.unknown_ids), (1, 1));
    }
}
