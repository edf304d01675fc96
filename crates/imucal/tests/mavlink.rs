//! The MAVLink decoder, encoder and tlog reader against pymavlink: the streams, expected
//! frames and encodings come from `tests/fixtures/gen_mavlink.py`.
// A test reports a malformed fixture by failing, with the reason.
#![allow(clippy::panic)]

// Every #[test] also runs in wasm32, under wasm-bindgen-test in Node (`make test-node`).
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

mod common;

use imucal::io::tlog::{self, LogKind, TlogWarning};
use imucal::mavlink::{
    crc::crc16_mcrf4xx, message_info, Calibration, DecoderStats, DownloadOptions, DownloadState, Encoder,
    Frame, FrameDecoder, ImuSample, Message, ParamDownload, ParamEncoding, ParamType, ParamWrite, Version,
    WriteItem, WriteOptions, MESSAGES,
};
use imucal::Bilingual;
use serde_json::Value;

use common::fixture;

fn expected() -> Value {
    serde_json::from_slice(&fixture("mavlink-expected.json")).expect("valid JSON")
}

fn stream<'a>(exp: &'a Value, name: &str) -> &'a Value {
    &exp["streams"][name]
}

fn unhex(s: &str) -> Vec<u8> {
    (0..s.len()).step_by(2).map(|i| u8::from_str_radix(&s[i..i + 2], 16).expect("hex")).collect()
}

fn u(v: &Value) -> u64 {
    v.as_u64().unwrap_or_else(|| panic!("not an unsigned integer: {v}"))
}

/// Decodes `bytes` pushed `chunk` bytes at a time, draining after every push.
fn decode_chunked(bytes: &[u8], chunk: usize) -> (Vec<Frame>, DecoderStats) {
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
fn same_number(got: &Value, want: &Value) -> bool {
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

fn check_frame(f: &Frame, want: &Value, context: &str) {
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

fn check_frames(frames: &[Frame], want: &Value, context: &str) {
    let want = want.as_array().expect("frames");
    assert_eq!(frames.len(), want.len(), "{context}: number of frames");
    for (f, w) in frames.iter().zip(want) {
        check_frame(f, w, context);
    }
}

/// Counters implied by the expected frames alone.
fn check_byte_counters(stats: &DecoderStats, s: &Value, context: &str) {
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

#[test]
fn crc_check_value() {
    assert_eq!(crc16_mcrf4xx(b"123456789"), 0x6F91);
}

#[test]
fn message_table_matches_pymavlink() {
    let exp = expected();
    let table = exp["messages"].as_object().expect("table");
    assert_eq!(table.len(), MESSAGES.len());
    for (name, m) in table {
        let info = message_info(u(&m["id"]) as u32).unwrap_or_else(|| panic!("{name} missing"));
        assert_eq!(info.name, name);
        assert_eq!(u64::from(info.crc_extra), u(&m["crc_extra"]), "{name}");
        assert_eq!(info.len as u64, u(&m["len"]), "{name}");
        assert_eq!(info.v1_len as u64, u(&m["v1_len"]), "{name}");
    }
}

/// The clean streams: every chunk size, exact frames and exact counters.
fn clean_stream(name: &str) {
    let exp = expected();
    let s = stream(&exp, name);
    let bytes = fixture(name);
    assert_eq!(bytes.len() as u64, u(&s["length"]));
    for chunk in 1..=bytes.len() {
        let ctx = format!("{name}, chunks of {chunk}");
        let (frames, stats) = decode_chunked(&bytes, chunk);
        check_frames(&frames, &s["frames"], &ctx);
        check_byte_counters(&stats, s, &ctx);
        assert_eq!(stats.crc_errors, u(&s["crc_errors"]), "{ctx}");
        assert_eq!(stats.unknown_ids, u(&s["unknown_ids"]), "{ctx}");
        assert_eq!(stats.unknown_incompat, u(&s["unknown_incompat"]), "{ctx}");
        assert_eq!(stats.incomplete, 0, "{ctx}");
    }
}

#[test]
fn v1_stream_at_every_chunk_size() {
    clean_stream("mavlink-v1.bin");
}

#[test]
fn v2_stream_with_truncated_signed_and_rejected_frames_at_every_chunk_size() {
    let exp = expected();
    let frames = stream(&exp, "mavlink-v2.bin")["frames"].as_array().expect("frames").clone();
    // The fixture really holds what this test claims to cover.
    assert!(frames.iter().any(|f| f["signed"] == true));
    assert!(frames.iter().any(|f| {
        let info = message_info(u(&f["msgid"]) as u32).expect("known");
        (u(&f["payload_len"]) as usize) < info.len
    }));
    clean_stream("mavlink-v2.bin");
}

#[test]
fn noisy_stream_at_chunk_sizes_1_to_300_and_whole() {
    let name = "mavlink-noisy.bin";
    let exp = expected();
    let s = stream(&exp, name);
    let bytes = fixture(name);
    let corrupt: Vec<u64> =
        s["corrupt"].as_array().expect("corrupt").iter().map(|c| u(&c["offset"])).collect();
    assert!(!corrupt.is_empty());
    let (_, whole) = decode_chunked(&bytes, bytes.len());
    for chunk in (1..=300).chain([bytes.len()]) {
        let ctx = format!("{name}, chunks of {chunk}");
        let (frames, stats) = decode_chunked(&bytes, chunk);
        check_frames(&frames, &s["frames"], &ctx);
        check_byte_counters(&stats, s, &ctx);
        assert!(frames.iter().all(|f| !corrupt.contains(&f.offset)), "{ctx}: a corrupted frame got through");
        let rejected = stats.crc_errors + stats.unknown_ids + stats.unknown_incompat + stats.incomplete;
        assert!(rejected > corrupt.len() as u64, "{ctx}: {stats:?}");
        // How the input was split changes nothing.
        assert_eq!(stats, whole, "{ctx}");
    }
}

#[test]
fn noisy_stream_in_random_chunks() {
    let name = "mavlink-noisy.bin";
    let exp = expected();
    let bytes = fixture(name);
    let (_, whole) = decode_chunked(&bytes, bytes.len());
    let mut rng = imucal::simulate::Rng::new(0x5EED);
    let mut next = move || rng.next_u64();
    for round in 0..50 {
        let mut d = FrameDecoder::new();
        let mut frames = Vec::new();
        let mut at = 0;
        while at < bytes.len() {
            let n = (1 + next() % 97) as usize;
            let end = (at + n).min(bytes.len());
            d.push(&bytes[at..end]);
            frames.extend(std::iter::from_fn(|| d.next_frame()));
            at = end;
        }
        d.finish();
        frames.extend(std::iter::from_fn(|| d.next_frame()));
        check_frames(&frames, &stream(&exp, name)["frames"], &format!("random split {round}"));
        assert_eq!(d.stats(), &whole);
    }
}

#[test]
fn a_frame_inside_a_bad_candidate_is_still_found() {
    let exp = expected();
    let s = stream(&exp, "mavlink-noisy.bin");
    // The generator put a bad candidate (start byte at 0, length 60) over the first frame.
    let first = &s["frames"][0];
    assert_eq!(u(&first["offset"]), 10);
    let (frames, _) = decode_chunked(&fixture("mavlink-noisy.bin"), 1);
    check_frame(&frames[0], first, "embedded");

    // And for every good frame of the v2 stream: hidden inside a candidate whose declared
    // payload covers all of it and more, with garbage to complete the candidate.
    let bytes = fixture("mavlink-v2.bin");
    for want in s_frames(&exp, "mavlink-v2.bin") {
        let (o, n) = (u(&want["offset"]) as usize, u(&want["frame_len"]) as usize);
        let good = &bytes[o..o + n];
        for (magic, header) in [(0xFDu8, vec![0u8, 0, 0, 1, 1, 26, 0, 0]), (0xFE, vec![0, 1, 1, 26])] {
            let mut s = vec![magic, (n + 5) as u8];
            s.extend(&header);
            s.extend([0x33, 0x44]);
            s.extend(good);
            s.extend([0x55; 8]);
            let (frames, stats) = decode_chunked(&s, 7);
            assert_eq!(frames.len(), 1, "{s:02x?}");
            assert_eq!(frames[0].offset as usize, s.len() - 8 - n);
            assert_eq!(frames[0].len, n);
            assert!(stats.crc_errors >= 1);
        }
    }
}

fn s_frames<'a>(exp: &'a Value, name: &str) -> &'a Vec<Value> {
    stream(exp, name)["frames"].as_array().expect("frames")
}

#[test]
fn imu_samples_in_si_units() {
    let exp = expected();
    let (frames, _) = decode_chunked(&fixture("mavlink-v2.bin"), 64);
    let mut seen = 0;
    for (f, want) in frames.iter().zip(s_frames(&exp, "mavlink-v2.bin")) {
        let w = &want["fields"];
        let num = |k: &str| w[k].as_f64().unwrap_or_else(|| panic!("{k}"));
        let vec3 = |p: &str, scale: f64| {
            [num(&format!("x{p}")) * scale, num(&format!("y{p}")) * scale, num(&format!("z{p}")) * scale]
        };
        let sample = ImuSample::from_message(&f.message);
        let (time, acc, gyro, mag, cal) = match want["name"].as_str().expect("name") {
            "HIGHRES_IMU" => (
                u(&w["time_usec"]),
                vec3("acc", 1.0),
                vec3("gyro", 1.0),
                vec3("mag", 1.0),
                Calibration::Calibrated,
            ),
            "SCALED_IMU" | "SCALED_IMU2" | "SCALED_IMU3" => (
                u(&w["time_boot_ms"]) * 1000,
                vec3("acc", 9.80665e-3),
                vec3("gyro", 1e-3),
                vec3("mag", 1e-3),
                Calibration::MagUncalibrated,
            ),
            "RAW_IMU" => (
                u(&w["time_usec"]),
                vec3("acc", 1.0),
                vec3("gyro", 1.0),
                vec3("mag", 1.0),
                Calibration::RawCounts,
            ),
            _ => {
                assert!(sample.is_none());
                continue;
            }
        };
        let s = sample.expect("IMU message");
        seen += 1;
        assert_eq!(s.time_us, time);
        assert_eq!(s.calibrated, cal);
        for (got, want) in [(s.acc, acc), (s.gyro, gyro), (s.mag, mag)] {
            for i in 0..3 {
                // The test multiplies in another order than the code: allow rounding.
                assert!((got[i] - want[i]).abs() <= 1e-12 * want[i].abs().max(1.0), "{got:?} vs {want:?}");
            }
        }
    }
    assert!(seen >= 10);
}

#[test]
fn encoder_bytes_equal_pymavlink() {
    let exp = expected();
    let cases = exp["encoder"].as_array().expect("cases");
    assert!(cases.len() >= 6);
    for c in cases {
        let seq = u(&c["seq"]) as u8;
        let mut e = Encoder { seq, sysid: u(&c["sysid"]) as u8, compid: u(&c["compid"]) as u8 };
        let bytes = match c["kind"].as_str().expect("kind") {
            "heartbeat" => e.heartbeat(),
            "set_message_interval" => e.set_message_interval(
                u(&c["target_system"]) as u8,
                u(&c["target_component"]) as u8,
                u(&c["message_id"]) as u32,
                c["interval_us"].as_f64().expect("interval") as f32,
            ),
            k => panic!("unknown case {k}"),
        };
        assert_eq!(bytes, unhex(c["bytes"].as_str().expect("hex")), "{c}");
        assert_eq!(e.seq, seq.wrapping_add(1));
    }
    assert_eq!(
        Encoder::ground_station(),
        Encoder { seq: 0, sysid: 255, compid: 190 },
        "the ground station's ids"
    );
}

#[test]
fn encoder_errors_are_bilingual() {
    let err = Encoder::ground_station().encode_payload(0, 50, &[1; 300]).expect_err("too long");
    assert_eq!(err.code(), "mavlink.payload_too_long");
    assert!(err.to_string().contains("300"));
    assert!(err.zh().contains("300"));
}

#[test]
fn tlog_frames_carry_their_timestamps() {
    let exp = expected();
    let bytes = fixture("mavlink-capture.tlog");
    assert!(tlog::looks_like_tlog(&bytes));
    for raw in ["mavlink-v1.bin", "mavlink-v2.bin", "mavlink-noisy.bin"] {
        assert!(!tlog::looks_like_tlog(&fixture(raw)), "{raw}");
    }
    let r = tlog::decode(&bytes);
    assert_eq!(r.kind, LogKind::Tlog);
    assert!(r.warnings.is_empty(), "{:?}", r.warnings);
    let want = s_frames(&exp, "mavlink-capture.tlog");
    assert_eq!(r.frames.len(), want.len());
    let mut frame_offset = 0;
    for (f, w) in r.frames.iter().zip(want) {
        assert_eq!(f.timestamp_us, Some(u(&w["timestamp_us"])));
        // The decoder sees only the frame bytes: its offsets leave out the timestamps.
        let mut w = w.clone();
        w["offset"] = Value::from(frame_offset);
        check_frame(&f.frame, &w, "tlog");
        frame_offset += u(&w["frame_len"]);
    }
    assert_eq!(r.stats.dropped_bytes, 0);
    assert_eq!(r.stats.good_frames, want.len() as u64);
}

#[test]
fn a_tlog_cut_anywhere_keeps_the_whole_records_before_the_cut() {
    let exp = expected();
    let bytes = fixture("mavlink-capture.tlog");
    let want = s_frames(&exp, "mavlink-capture.tlog");
    // Record k spans [offset - 8, offset + frame_len).
    let ends: Vec<usize> = want.iter().map(|w| (u(&w["offset"]) + u(&w["frame_len"])) as usize).collect();
    for cut in 0..=bytes.len() {
        let r = tlog::read(&bytes[..cut]);
        let whole = ends.iter().filter(|&&e| e <= cut).count();
        assert_eq!(r.frames.len(), whole, "cut at {cut}");
        let at_boundary = cut == 0 || ends.contains(&cut);
        if at_boundary {
            assert!(r.warnings.is_empty(), "cut at {cut}: {:?}", r.warnings);
        } else {
            let start = if whole == 0 { 0 } else { ends[whole - 1] };
            assert!(
                matches!(r.warnings.as_slice(), [TlogWarning::Truncated { offset, .. }] if *offset == start),
                "cut at {cut}: {:?}",
                r.warnings
            );
            assert_eq!(r.warnings[0].code(), "tlog.truncated");
        }
        for (f, w) in r.frames.iter().zip(want) {
            assert_eq!(f.timestamp_us, Some(u(&w["timestamp_us"])));
        }
    }
}

#[test]
fn a_tlog_without_timestamps_decodes_as_a_raw_dump() {
    let exp = expected();
    let bytes = fixture("mavlink-capture.tlog");
    let want = s_frames(&exp, "mavlink-capture.tlog");
    let mut raw = Vec::new();
    for w in want {
        let (o, n) = (u(&w["offset"]) as usize, u(&w["frame_len"]) as usize);
        raw.extend(&bytes[o..o + n]);
    }
    let r = tlog::decode(&raw);
    assert_eq!(r.kind, LogKind::Raw);
    assert_eq!(r.frames.len(), want.len());
    assert!(r.frames.iter().all(|f| f.timestamp_us.is_none()));
    for (f, w) in r.frames.iter().zip(want) {
        assert_eq!(f.frame.message.name(), w["name"].as_str().expect("name"));
        assert_eq!(u64::from(f.frame.seq), u(&w["seq"]));
    }
    assert_eq!(r.stats.dropped_bytes, 0);
}

#[test]
fn decoded_messages_serialise_with_xml_names() {
    let hb = Message::Heartbeat(imucal::mavlink::Heartbeat::ground_station());
    let v = serde_json::to_value(hb).expect("serialisable");
    assert_eq!(v["name"], "HEARTBEAT");
    assert_eq!(v["fields"]["type"], 6);
    assert_eq!(v["fields"]["autopilot"], 8);
}

#[test]
fn a_damaged_tlog_record_is_skipped_and_reading_goes_on() {
    let exp = expected();
    let mut bytes = fixture("mavlink-capture.tlog");
    let want = s_frames(&exp, "mavlink-capture.tlog");
    // Shorten the declared payload of record 5: its frame fails, the next "record" starts
    // inside it and is not one, and the reader must find record 6 again.
    let o = u(&want[5]["offset"]) as usize;
    let len = bytes[o + 1];
    let low_bit = len & len.wrapping_neg();
    bytes[o + 1] = len ^ low_bit;
    let r = tlog::read(&bytes);
    let times: Vec<_> = r.frames.iter().map(|f| f.timestamp_us).collect();
    let expected: Vec<_> =
        want.iter().enumerate().filter(|(k, _)| *k != 5).map(|(_, w)| Some(u(&w["timestamp_us"]))).collect();
    assert_eq!(times, expected);
    assert!(!r.warnings.is_empty());
    assert!(r.warnings.iter().all(|w| w.code() == "tlog.skipped"), "{:?}", r.warnings);
    assert_eq!(r.stats.crc_errors, 1);
}

const PARAM_STREAMS: [&str; 2] = ["mavlink-params-bytewise.bin", "mavlink-params-ccast.bin"];

#[test]
fn parameter_streams_in_both_encodings_at_every_chunk_size() {
    let exp = expected();
    for name in PARAM_STREAMS {
        let s = stream(&exp, name);
        let bytes = fixture(name);
        assert_eq!(bytes.len() as u64, u(&s["length"]));
        for chunk in 1..=bytes.len() {
            let ctx = format!("{name}, chunks of {chunk}");
            let (frames, stats) = decode_chunked(&bytes, chunk);
            check_frames(&frames, &s["frames"], &ctx);
            check_byte_counters(&stats, s, &ctx);
            assert_eq!(stats.crc_errors + stats.unknown_ids + stats.incomplete, 0, "{ctx}");
        }
    }
}

/// A parameter's decoded value equals the one the generator meant: integers exactly,
/// floats as the same float32.
fn check_param(got: &imucal::mavlink::BoardParam, want: &Value, ctx: &str) {
    assert_eq!(got.name, want["name"].as_str().expect("name"), "{ctx}");
    assert_eq!(u64::from(got.index), u(&want["index"]), "{ctx}");
    assert_eq!(u64::from(got.param_type), u(&want["type"]), "{ctx}");
    assert_eq!(u64::from(got.raw.to_bits()), u(&want["bits"]), "{ctx}: the float's bits");
    let t = ParamType::from_code(got.param_type).expect("a MAV_PARAM_TYPE");
    let v = want["value"].as_f64().expect("value");
    if t.is_integer() {
        assert_eq!(got.value, v, "{ctx}: {}", got.name);
    } else {
        assert_eq!((got.value as f32).to_bits(), (v as f32).to_bits(), "{ctx}: {}", got.name);
    }
}

#[test]
fn a_download_of_the_pymavlink_streams_decodes_every_type_and_rerequests_the_lost_one() {
    let exp = expected();
    for name in PARAM_STREAMS {
        let s = stream(&exp, name);
        let bytewise = s["encoding"] == "bytewise";
        let want_encoding = if bytewise { ParamEncoding::Bytewise } else { ParamEncoding::CCast };
        // Start with the wrong guess: the board's AUTOPILOT_VERSION must correct it.
        let guess = if bytewise { ParamEncoding::CCast } else { ParamEncoding::Bytewise };
        let options = DownloadOptions { timeout_ms: 1000, max_tries: 2, batch: 10 };
        let mut download = ParamDownload::new(1, 1, guess, options);
        let first = download.start(0);
        assert!(
            matches!(first.as_slice(), [Message::ParamRequestList(r)] if (r.target_system, r.target_component) == (1, 1))
        );
        let (frames, _) = decode_chunked(&fixture(name), 13);
        for (k, f) in frames.iter().enumerate() {
            download.push_frame(f, 10 * k as u64);
        }
        assert_eq!(download.encoding(), want_encoding, "{name}");
        let params: Vec<Value> = s["params"].as_array().expect("params").clone();
        let lost: Vec<u16> = s["lost"].as_array().expect("lost").iter().map(|v| u(v) as u16).collect();
        assert_eq!(download.missing(), lost, "{name}");
        let progress = download.progress();
        assert_eq!((progress.received, progress.count), (params.len() - 1, Some(params.len() as u16)));
        assert_eq!(progress.duplicates, 2, "{name}: two replies came twice");
        // The lost one is asked for by index after a silence, at most max_tries times.
        let t = 10 * (frames.len() as u64 - 1);
        assert!(download.poll(t + 999).is_empty());
        let again = download.poll(t + 1000);
        assert!(
            matches!(again.as_slice(), [Message::ParamRequestRead(r)] if r.param_index == lost[0] as i16),
            "{again:?}"
        );
        assert_eq!(download.poll(t + 2000).len(), 1);
        assert!(download.poll(t + 3000).is_empty());
        assert_eq!(download.state(), DownloadState::Incomplete { missing: lost.clone() });
        let got = download.params();
        let wanted: Vec<&Value> = params.iter().filter(|p| p["lost"] == false).collect();
        assert_eq!(got.len(), wanted.len() + 1, "{name}: the list and the one outside it");
        for (g, w) in got.iter().zip(&wanted) {
            check_param(g, w, name);
        }
        check_param(got.last().expect("the extra one"), &s["extra"][0], name);
    }
}

#[test]
fn parameter_protocol_encodings_equal_pymavlink() {
    let exp = expected();
    let cases = exp["param_encoder"].as_array().expect("cases");
    assert!(cases.len() > 40);
    let kinds: std::collections::BTreeSet<&str> =
        cases.iter().map(|c| c["kind"].as_str().expect("kind")).collect();
    assert_eq!(kinds.len(), 5, "{kinds:?}");
    for c in cases {
        let seq = u(&c["seq"]) as u8;
        let mut e = Encoder { seq, sysid: u(&c["sysid"]) as u8, compid: u(&c["compid"]) as u8 };
        let (ts, tc) = (u(&c["target_system"]) as u8, u(&c["target_component"]) as u8);
        let text = |k: &str| c[k].as_str().unwrap_or_else(|| panic!("{k}")).to_string();
        let bytes = match c["kind"].as_str().expect("kind") {
            "param_request_list" => e.param_request_list(ts, tc),
            "param_request_index" => e.param_request_index(ts, tc, u(&c["index"]) as u16),
            "param_request_name" => e.param_request_name(ts, tc, &text("name")).expect("a valid name"),
            "param_set" => {
                let t = ParamType::from_code(u(&c["type"]) as u8).expect("type");
                let encoding =
                    if c["encoding"] == "bytewise" { ParamEncoding::Bytewise } else { ParamEncoding::CCast };
                let value = c["value"].as_f64().expect("value");
                e.param_set(ts, tc, &text("name"), value, t, encoding)
                    .unwrap_or_else(|err| panic!("{c}: {err}"))
            }
            "request_message" => e.request_message(ts, tc, u(&c["message_id"]) as u32),
            k => panic!("unknown case {k}"),
        };
        assert_eq!(bytes, unhex(c["bytes"].as_str().expect("hex")), "{c}");
        assert_eq!(e.seq, seq.wrapping_add(1));
    }
    // The PARAM_SETs a ParamWrite sends, encoded by the ground station's encoder, are the
    // same bytes: each item's value travels exactly as pymavlink packs it.
    let mut sets = 0;
    for c in cases.iter().filter(|c| c["kind"] == "param_set") {
        let t = ParamType::from_code(u(&c["type"]) as u8).expect("type");
        let encoding =
            if c["encoding"] == "bytewise" { ParamEncoding::Bytewise } else { ParamEncoding::CCast };
        let name = c["name"].as_str().expect("name");
        let (ts, tc) = (u(&c["target_system"]) as u8, u(&c["target_component"]) as u8);
        let item = WriteItem::new(name, c["value"].as_f64().expect("value"), t);
        let mut write =
            ParamWrite::new(ts, tc, encoding, vec![item], WriteOptions::default()).expect("sendable");
        let first = write.start(0);
        let mut e =
            Encoder { seq: u(&c["seq"]) as u8, sysid: u(&c["sysid"]) as u8, compid: u(&c["compid"]) as u8 };
        assert_eq!(e.encode(&first[0]), unhex(c["bytes"].as_str().expect("hex")), "ParamWrite: {c}");
        sets += 1;
    }
    assert!(sets > 20, "{sets} PARAM_SET cases");
    let mut e = Encoder::ground_station();
    let err = e.param_request_name(1, 1, "NAME_LONGER_THAN_16").expect_err("too long");
    assert_eq!(err.code(), "mavlink.bad_param_name");
    assert!(err.zh().contains("16"));
    let err = e
        .param_set(1, 1, "CAL_ACC0_ID", 0.5, ParamType::Int32, ParamEncoding::Bytewise)
        .expect_err("a fraction");
    assert_eq!(err.code(), "mavlink.param_value");
    assert_eq!(e.seq, 0, "refused requests use no sequence number");
}

#[test]
fn a_whole_write_sends_pymavlinks_param_sets_in_order() {
    let exp = expected();
    let cases = exp["param_write"].as_array().expect("cases");
    assert_eq!(cases.len(), 2);
    for c in cases {
        let items: Vec<WriteItem> = c["values"]
            .as_array()
            .expect("values")
            .iter()
            .map(|v| {
                WriteItem::new(v[0].as_str().expect("name"), v[1].as_f64().expect("value"), ParamType::Real32)
            })
            .collect();
        let n = items.len();
        let mut write =
            ParamWrite::new(1, 1, ParamEncoding::Bytewise, items, WriteOptions::default()).expect("sendable");
        let mut gcs = Encoder { seq: u(&c["seq"]) as u8, sysid: 255, compid: 190 };
        let mut sent = Vec::new();
        let mut next = write.start(0);
        let mut t = 0;
        while let Some(Message::ParamSet(set)) = next.first().copied() {
            sent.extend(gcs.encode(&Message::ParamSet(set)));
            t += 20;
            // The board stores the float32 and echoes it.
            let echo = imucal::mavlink::ParamValue {
                param_value: set.param_value,
                param_count: 900,
                param_index: 3,
                param_id: set.param_id,
                param_type: set.param_type,
            };
            next = write.push_value(&echo, t);
        }
        assert_eq!(sent, unhex(c["bytes"].as_str().expect("hex")), "{}", c["name"]);
        let report = write.report();
        assert!(report.complete && report.written.len() == n, "{report:?}");
    }
}
