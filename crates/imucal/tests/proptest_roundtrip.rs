//! Round trips under random inputs: a log written and read back is the same log, a MAVLink
//! stream decodes to the same frames however it is cut into chunks, and the CSV and
//! `.params` writers produce what their readers read back.
// A failing test panics with its context.
#![allow(clippy::panic)]

// Every #[test] also runs in wasm32, under wasm-bindgen-test in Node (`make test-node`).
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

#[cfg(target_arch = "wasm32")]
mod common;

use imucal::io::csv;
use imucal::io::mwlog::{self, Layout, ValueType};
use imucal::io::params::{self, ParamSet, MAV_PARAM_TYPE_INT32, MAV_PARAM_TYPE_REAL32};
use imucal::mavlink::{decode_all, Encoder, FrameDecoder, HighresImu, Message, ScaledImu};
use imucal::Samples;
use proptest::prelude::*;

/// A value the type stores exactly, so the round trip can be compared bit for bit.
fn value_of(ty: ValueType) -> BoxedStrategy<f64> {
    match ty {
        ValueType::Double => any::<f64>().prop_filter("finite", |v| v.is_finite()).boxed(),
        ValueType::Single => {
            any::<f32>().prop_filter("finite", |v| v.is_finite()).prop_map(f64::from).boxed()
        }
        ValueType::Int32 => any::<i32>().prop_map(f64::from).boxed(),
        ValueType::Uint32 => any::<u32>().prop_map(f64::from).boxed(),
        ValueType::Int16 => any::<i16>().prop_map(f64::from).boxed(),
        ValueType::Uint16 => any::<u16>().prop_map(f64::from).boxed(),
        ValueType::Int8 => any::<i8>().prop_map(f64::from).boxed(),
        ValueType::Uint8 => any::<u8>().prop_map(f64::from).boxed(),
        ValueType::Logical => prop_oneof![Just(0.0), Just(1.0)].boxed(),
    }
}

/// A log: type, layout, clock, fields 1–12, 0–40 records, with timestamps for the new layout.
fn log() -> impl Strategy<Value = (ValueType, Layout, u32, Samples)> {
    (0..ValueType::ALL.len(), any::<bool>(), any::<u32>(), 1usize..=12, 0usize..40).prop_flat_map(
        |(t, ts, clock, fields, n)| {
            let ty = ValueType::ALL[t];
            let layout = if ts { Layout::Timestamped } else { Layout::V01 };
            (
                Just(ty),
                Just(layout),
                Just(clock),
                prop::collection::vec(value_of(ty), fields * n),
                prop::collection::vec(any::<u64>(), n),
            )
                .prop_map(move |(ty, layout, clock, values, stamps)| {
                    let mut stamps = stamps;
                    stamps.sort_unstable(); // a backwards clock is a warning, tested elsewhere
                    let timestamps_us = (layout == Layout::Timestamped).then_some(stamps);
                    (ty, layout, clock, Samples { fields, values, timestamps_us })
                })
        },
    )
}

/// 512 cases. In wasm32 proptest cannot read `PROPTEST_RNG_SEED` (std::env) or the committed
/// regressions (std::fs); both come through the tests' Node bridge instead, so Node runs the
/// same cases as the native gate.
fn config() -> ProptestConfig {
    #[allow(unused_mut)]
    let mut config = ProptestConfig { cases: 512, ..ProptestConfig::default() };
    #[cfg(target_arch = "wasm32")]
    {
        if let Some(seed) = common::env("PROPTEST_RNG_SEED") {
            config.rng_seed =
                seed.parse().unwrap_or_else(|()| panic!("PROPTEST_RNG_SEED={seed} is not a u64"));
        }
        config.failure_persistence = Some(Box::new(wasm::Regressions));
    }
    config
}

#[cfg(target_arch = "wasm32")]
mod wasm {
    use std::any::Any;
    use std::fmt::Debug;
    use std::path::Path;

    use proptest::test_runner::{FailurePersistence, PersistedSeed};

    /// This file's committed regressions, read through the tests' file helper. Nothing is
    /// saved: a failing case aborts the wasm instance (panics abort on wasm32), so a new
    /// regression is found and saved by the native run.
    #[derive(Debug, Clone, Copy, PartialEq)]
    pub struct Regressions;

    impl FailurePersistence for Regressions {
        fn load_persisted_failures2(&self, _source_file: Option<&'static str>) -> Vec<PersistedSeed> {
            let path =
                Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/proptest_roundtrip.proptest-regressions");
            let bytes = super::common::read(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
            String::from_utf8_lossy(&bytes)
                .lines()
                .filter_map(|line| line.split('#').next().map(str::trim).filter(|l| !l.is_empty()))
                .map(|line| {
                    line.parse().unwrap_or_else(|()| panic!("{}: bad seed line {line}", path.display()))
                })
                .collect()
        }

        fn save_persisted_failure2(&mut self, _: Option<&'static str>, _: PersistedSeed, _: &dyn Debug) {}

        fn box_clone(&self) -> Box<dyn FailurePersistence> {
            Box::new(*self)
        }

        fn eq(&self, other: &dyn FailurePersistence) -> bool {
            other.as_any().is::<Self>()
        }

        fn as_any(&self) -> &dyn Any {
            self
        }
    }
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn mwlog_write_then_read_gives_the_log_back((ty, layout, clock, samples) in log()) {
        // A new-layout clock whose low bytes spell "V01" is the one ambiguous header (the
        // reader then goes by the file size); it is tested by the unit tests, not here.
        prop_assume!(!(layout == Layout::Timestamped && clock.to_le_bytes()[..3] == *b"V01"));
        let bytes = mwlog::write(layout, clock, ty, &samples).expect("writable");
        let record = samples.fields * ty.size() + if layout == Layout::Timestamped { 8 } else { 0 };
        prop_assert_eq!(bytes.len(), layout.header_len() + samples.len() * record);
        let back = mwlog::read(&bytes).expect("readable");
        prop_assert_eq!(back.header.layout, layout);
        prop_assert_eq!(back.header.value_type, ty);
        prop_assert_eq!(back.header.wall_clock_s, clock);
        prop_assert_eq!(usize::from(back.header.fields), samples.fields);
        prop_assert_eq!(&back.samples.timestamps_us, &samples.timestamps_us);
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        prop_assert_eq!(bits(&back.samples.values), bits(&samples.values));
        prop_assert_eq!(back.warnings.is_empty(), !samples.is_empty());
    }

    #[test]
    fn mwlog_cut_anywhere_keeps_every_whole_record((ty, layout, clock, samples) in log(), cut in any::<prop::sample::Index>()) {
        prop_assume!(!(layout == Layout::Timestamped && clock.to_le_bytes()[..3] == *b"V01"));
        let bytes = mwlog::write(layout, clock, ty, &samples).expect("writable");
        let at = cut.index(bytes.len() + 1);
        match mwlog::read(&bytes[..at]) {
            Ok(back) => {
                let record = samples.fields * ty.size() + if layout == Layout::Timestamped { 8 } else { 0 };
                let whole = (at - layout.header_len()) / record;
                prop_assert_eq!(back.samples.len(), whole);
                prop_assert_eq!(&back.samples.values[..], &samples.values[..whole * samples.fields]);
            }
            // Only a cut inside the header may fail.
            Err(e) => prop_assert!(at < layout.header_len(), "cut at {} of {}: {}", at, bytes.len(), e),
        }
    }

    #[test]
    fn mavlink_frames_survive_any_chunking(
        imus in prop::collection::vec((any::<u64>(), prop::array::uniform9(-1.0e4f32..1.0e4f32), any::<i16>()), 1..12),
        noise in prop::collection::vec(prop::collection::vec(any::<u8>(), 0..24), 12),
        chunks in prop::collection::vec(1usize..80, 1..16),
    ) {
        let mut enc = Encoder::ground_station();
        let mut stream = Vec::new();
        let mut sent = Vec::new();
        for (k, (t, v, m)) in imus.iter().enumerate() {
            // Garbage without start bytes between frames: every frame must still be found.
            stream.extend(noise[k].iter().map(|b| if *b == 0xFD || *b == 0xFE { 0x55 } else { *b }));
            let message = if k % 2 == 0 {
                Message::HighresImu(HighresImu {
                    time_usec: *t, xacc: v[0], yacc: v[1], zacc: v[2], xgyro: v[3], ygyro: v[4],
                    zgyro: v[5], xmag: v[6], ymag: v[7], zmag: v[8], ..HighresImu::default()
                })
            } else {
                Message::ScaledImu(ScaledImu {
                    time_boot_ms: *t as u32, xacc: *m, yacc: m.wrapping_neg(), zacc: 1000, xgyro: 0,
                    ygyro: 0, zgyro: 0, xmag: *m / 2, ymag: 0, zmag: -(*m / 3), temperature: 0,
                })
            };
            stream.extend(enc.encode(&message));
            sent.push(message);
        }
        let mut decoder = FrameDecoder::new();
        let mut got = Vec::new();
        let mut at = 0;
        let mut k = 0;
        while at < stream.len() {
            let end = (at + chunks[k % chunks.len()]).min(stream.len());
            decoder.push(&stream[at..end]);
            while let Some(f) = decoder.next_frame() {
                got.push(f);
            }
            at = end;
            k += 1;
        }
        decoder.finish();
        while let Some(f) = decoder.next_frame() {
            got.push(f);
        }
        let messages: Vec<Message> = got.iter().map(|f| f.message).collect();
        prop_assert_eq!(&messages, &sent);
        let seqs: Vec<u8> = got.iter().map(|f| f.seq).collect();
        prop_assert_eq!(seqs, (0..sent.len() as u8).collect::<Vec<_>>());
        let (whole, _) = decode_all(&stream);
        prop_assert_eq!(whole.len(), got.len());
    }

    #[test]
    fn csv_write_then_read_gives_the_numbers_back(
        six in any::<bool>(),
        rows in prop::collection::vec(prop::array::uniform6(any::<f64>().prop_filter("finite", |v| v.is_finite())), 1..30),
        header in any::<bool>(),
    ) {
        let fields = if six { 6 } else { 3 };
        let values: Vec<f64> = rows.iter().flat_map(|r| r[..fields].to_vec()).collect();
        let samples = Samples { fields, values, timestamps_us: None };
        let names = ["ax", "ay", "az", "px", "py", "pz"];
        let text = csv::write(&samples, header.then_some(&names[..fields]));
        let back = csv::read(text.as_bytes()).expect("readable");
        prop_assert_eq!(back.fields, fields);
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        prop_assert_eq!(bits(&back.values), bits(&samples.values));
    }

    #[test]
    fn params_write_then_read_gives_the_set_back(
        entries in prop::collection::btree_map(
            "[A-Z][A-Z0-9_]{0,15}",
            prop_oneof![
                any::<i32>().prop_map(|v| (f64::from(v), MAV_PARAM_TYPE_INT32)),
                // A REAL32 is the value of the float32's shortest decimal, as read from a board.
                any::<f32>().prop_filter("finite", |v| v.is_finite()).prop_map(|v| (v.to_string().parse::<f64>().unwrap_or(0.0), MAV_PARAM_TYPE_REAL32)),
            ],
            1..20,
        ),
    ) {
        let mut set = ParamSet::new();
        for (name, (value, ty)) in &entries {
            set.insert_typed(name, *value, *ty);
        }
        let back = params::read(params::write(&set).as_bytes()).expect("readable");
        prop_assert_eq!(back, set);
    }
}
