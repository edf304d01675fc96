//! The MAVLink parameter protocol against pymavlink: the list in both integer encodings,
//! the download with a lost reply, PARAM_SET's bytes and a whole write. The streams and
//! encodings come from `tests/fixtures/gen_mavlink.py`.
// A test reports a malformed fixture by failing, with the reason.
#![allow(clippy::panic)]

// Every #[test] also runs in wasm32, under wasm-bindgen-test in Node (`make test-node`).
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

mod common;

use imucal::mavlink::{
    DownloadOptions, DownloadState, Encoder, Message, ParamDownload, ParamEncoding, ParamType, ParamWrite,
    WriteItem, WriteOptions,
};
use imucal::Bilingual;
use serde_json::Value;

use common::fixture;
use common::mavlink::*;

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
