//! The MAVLink decoder, encoder and tlog reader against pymavlink (the parameter protocol is
//! in `mavlink_params.rs`): the streams, expected
//! frames and encodings come from `tests/fixtures/gen_mavlink.py`.
// A test reports a malformed fixture by failing, with the reason.
#![allow(clippy::panic)]

// Every #[test] also runs in wasm32, under wasm-bindgen-test in Node (`make test-node`).
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

mod common;

use imucal::io::tlog::{self, LogKind, TlogWarning};
use imucal::mavlink::{
    crc::crc16_mcrf4xx, message_info, Calibration, Encoder, FrameDecoder, ImuSample, Message, MESSAGES,
};
use imucal::Bilingual;
use serde_json::Value;

use common::fixture;
use common::mavlink::*;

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
