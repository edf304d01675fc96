//! What the MAVLink tests share: the fixtures' expected frames (`gen_mavlink.py`), decoding
//! in chunks, and the checks of frames and counters against them.
#![allow(dead_code)]

use imucal::mavlink::{DecoderStats, Frame, FrameDecoder, Message, Version, MESSAGES};
use serde_json::Value;

use super::fixture;

pub fn expected() -> Value {
    serde_json::from_slice(&fixture("mavlink-expected.json")).expect("valid JSON")
}

pub fn stream<'a>(exp: &'a Value, name: &str) -> &'a Value {
    &exp["streams"][name]
}

pub fn unhex(s: &str) -> Vec<u8> {
    (0..s.len()).step_by(2).map(|i| u8::from_str_radix(&s[i..i + 2], 16).expect("hex")).collect()
}

pub fn u(v: &Value) -> u64 {
    v.as_u64().unwrap_or_else(|| panic!("not an unsigned integer: {v}"))
}

/// Decodes `bytes` pushed `chunk` bytes at a time, draining after every push.
pub fn decode_chunked(bytes: &[u8], chunk: usize) -> (Vec<Frame>, DecoderStats) {
    let mut d = FrameDecoder::new();
    let mut frames = Vec::new();
    for c in bytes.chunks(chunk) {
        d.push(c);
        while let Some(f) = d.next_frame() {
            frames.push(f);
        }
    }
    d.finish();
    while let Some(f) = d.next_frame() {
        frames.push(f);
    }
    assert_eq!(d.pending(), 0);
    (frames, d.stats().clone())
}

/// A field of the decoded message equals pymavlink's value: integers exactly, floats as
/// the same f32.
pub fn same_number(got: &Value, want: &Value) -> bool {
    // Names and byte arrays (param_id, AUTOPILOT_VERSION's versions) compare as they are.
    if got == want {
        return true;
    }
    match (got.as_i64(), want.as_i64(), got.as_u64(), want.as_u64()) {
        (Some(a), Some(b), _, _) => a == b,
        (_, _, Some(a), Some(b)) => a == b,
        _ => match (got.as_f64(), want.as_f64()) {
            (Some(a), Some(b)) => (a as f32).to_bits() == (b as f32).to_bits(),
            _ => false,
        },
    }
}

pub fn check_frame(f: &Frame, want: &Value, context: &str) {
    let ctx = format!("{context}, frame at {}", want["offset"]);
    assert_eq!(f.offset, u(&want["offset"]), "{ctx}");
    assert_eq!(f.message.name(), want["name"].as_str().expect("name"), "{ctx}");
    assert_eq!(u64::from(f.msgid), u(&want["msgid"]), "{ctx}");
    let version = if u(&want["version"]) == 1 { Version::V1 } else { Version::V2 };
    assert_eq!(f.version, version, "{ctx}");
    assert_eq!(u64::from(f.seq), u(&want["seq"]), "{ctx}");
    assert_eq!(u64::from(f.sysid), u(&want["sysid"]), "{ctx}");
    assert_eq!(u64::from(f.compid), u(&want["compid"]), "{ctx}");
    assert_eq!(f.signed, want["signed"].as_bool().expect("bool"), "{ctx}");
    assert_eq!(u64::from(f.payload_len), u(&want["payload_len"]), "{ctx}");
    assert_eq!(f.len as u64, u(&want["frame_len"]), "{ctx}");
    let mut got = serde_json::to_value(f.message).expect("serialisable");
    // The generator gives a parameter's float as its bits (a byte-wise integer is often a
    // NaN, which JSON cannot hold).
    if let Message::ParamValue(imucal::mavlink::ParamValue { param_value, .. })
    | Message::ParamSet(imucal::mavlink::ParamSet { param_value, .. }) = f.message
    {
        let fields = got["fields"].as_object_mut().expect("fields");
        fields.remove("param_value");
        fields.insert("param_value_bits".into(), Value::from(param_value.to_bits()));
    }
    assert_eq!(got["name"], want["name"], "{ctx}");
    let (got, want) =
        (got["fields"].as_object().expect("fields"), want["fields"].as_object().expect("fields"));
    let mut gk: Vec<_> = got.keys().collect();
    let mut wk: Vec<_> = want.keys().collect();
    gk.sort();
    wk.sort();
    assert_eq!(gk, wk, "{ctx}: field names");
    for (k, w) in want {
        assert!(same_number(&got[k], w), "{ctx}: {k} = {} but pymavlink says {w}", got[k]);
    }
}

pub fn check_frames(frames: &[Frame], want: &Value, context: &str) {
    let want = want.as_array().expect("frames");
    assert_eq!(frames.len(), want.len(), "{context}: number of frames");
    for (f, w) in frames.iter().zip(want) {
        check_frame(f, w, context);
    }
}

/// Counters implied by the expected frames alone.
pub fn check_byte_counters(stats: &DecoderStats, s: &Value, context: &str) {
    let frames = s["frames"].as_array().expect("frames");
    let frame_bytes: u64 = frames.iter().map(|f| u(&f["frame_len"])).sum();
    assert_eq!(stats.bytes_in, u(&s["length"]), "{context}");
    assert_eq!(stats.frame_bytes, frame_bytes, "{context}");
    assert_eq!(stats.dropped_bytes, stats.bytes_in - frame_bytes, "{context}");
    assert_eq!(stats.good_frames, frames.len() as u64, "{context}");
    for info in MESSAGES {
        let n = frames.iter().filter(|f| f["name"] == info.name).count() as u64;
        assert_eq!(stats.frames.get(info.name).copied().unwrap_or(0), n, "{context}: {}", info.name);
    }
    let v1 = frames.iter().filter(|f| u(&f["version"]) == 1).count() as u64;
    let signed = frames.iter().filter(|f| f["signed"] == true).count() as u64;
    assert_eq!((stats.v1_frames, stats.v2_frames), (v1, frames.len() as u64 - v1), "{context}");
    assert_eq!(stats.signed_frames, signed, "{context}");
}
