//! The readers through the public API: the course recordings against independent readers
//! (checksums from `fixtures/gen_mat_reference.py`: scipy and numpy), tiny fixtures written
//! by `fixtures/gen_mwlog_fixtures.py` (struct.pack), hand-built damaged files, and
//! write → read round trips over many seeds.
#![allow(clippy::panic)] // a failing test panics with its context

// Every #[test] also runs in wasm32, under wasm-bindgen-test in Node (`make test-node`).
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

mod common;

use imucal::io::input::{self, Format, LoadError};
use imucal::io::mwlog::{self, Layout, MwlogError, MwlogWarning, ValueType};
use imucal::io::{csv, matfile, params};
use imucal::simulate::Rng;
use imucal::{Bilingual, Samples};

const REFERENCE: &str = include_str!("fixtures/mat_reference.json");

fn reference() -> serde_json::Value {
    serde_json::from_str(REFERENCE).expect("mat_reference.json is valid JSON")
}

use common::fixture;

/// Test data from the crate's one seeded generator.
trait TestData {
    /// Uniform integer in [lo, hi].
    fn int(&mut self, lo: i64, hi: i64) -> i64;
}

impl TestData for Rng {
    fn int(&mut self, lo: i64, hi: i64) -> i64 {
        lo + (self.next_u64() % ((hi - lo) as u64 + 1)) as i64
    }
}

/// A value exactly representable in `t`, covering the whole range including the ends.
fn value_for(t: ValueType, rng: &mut Rng) -> f64 {
    let (lo, hi): (i64, i64) = match t {
        ValueType::Double => return rng.normal() * 10f64.powi(rng.int(-30, 30) as i32),
        ValueType::Single => return f64::from((rng.normal() * 10f64.powi(rng.int(-20, 20) as i32)) as f32),
        ValueType::Int32 => (i32::MIN.into(), i32::MAX.into()),
        ValueType::Uint32 => (0, u32::MAX.into()),
        ValueType::Int16 => (i16::MIN.into(), i16::MAX.into()),
        ValueType::Uint16 => (0, u16::MAX.into()),
        ValueType::Int8 => (i8::MIN.into(), i8::MAX.into()),
        ValueType::Uint8 => (0, u8::MAX.into()),
        ValueType::Logical => (0, 1),
    };
    match rng.int(0, 9) {
        0 => lo as f64,
        1 => hi as f64,
        _ => rng.int(lo, hi) as f64,
    }
}

fn checksums(s: &Samples) -> (f64, f64) {
    (s.values.iter().sum(), s.values.iter().map(|v| v * v).sum())
}

fn assert_close(found: f64, want: f64, what: &str) {
    let tol = 1e-12 * want.abs().max(1.0);
    assert!((found - want).abs() <= tol, "{what}: {found} vs reference {want}");
}

fn assert_matches_reference(s: &Samples, r: &serde_json::Value, what: &str) {
    let f = |k: &str| r[k].as_f64().unwrap_or_else(|| panic!("{what}: reference lacks {k}"));
    assert_eq!(s.fields as f64, f("rows"), "{what}: fields");
    assert_eq!(s.len() as f64, f("cols"), "{what}: records");
    let (sum, sum_sq) = checksums(s);
    // Sequential sums against math.fsum: the difference is rounding, ≪ 1e-12 relative.
    assert_close(sum, f("sum"), &format!("{what} sum"));
    assert_close(sum_sq, f("sum_sq"), &format!("{what} sum of squares"));
    let col = |k: &str| -> Vec<f64> {
        r[k].as_array().expect("array").iter().map(|v| v.as_f64().expect("number")).collect()
    };
    for (got, want) in s.record(0).expect("first record").iter().zip(col("first_col")) {
        assert_close(*got, want, &format!("{what} first record"));
    }
    for (got, want) in s.record(s.len() - 1).expect("last record").iter().zip(col("last_col")) {
        assert_close(*got, want, &format!("{what} last record"));
    }
}

// ---------------------------------------------------------------- course recordings

#[test]
fn course_mwlog_files_match_numpy() {
    for (name, fields, records) in [("e_acc1_A.bin", 6, 18_353), ("e3_m_A.bin", 3, 240)] {
        let Some(bytes) = common::course_file(name) else {
            return;
        };
        let log = mwlog::read(&bytes).unwrap_or_else(|e| panic!("{name}: {e}"));
        let r = &reference()["mwlog"][name];
        assert_eq!(log.header.layout, Layout::V01, "{name}");
        assert_eq!(log.header.value_type, ValueType::Single, "{name}");
        assert_eq!(usize::from(log.header.fields), fields, "{name}");
        assert_eq!(log.samples.len(), records, "{name}");
        assert_eq!(log.samples.timestamps_us, None, "{name}");
        assert_eq!(Some(u64::from(log.header.wall_clock_s)), r["wall_clock_s"].as_u64(), "{name}");
        assert_eq!(Some(u64::from(log.header.record_size)), r["record_size"].as_u64(), "{name}");
        assert!(log.warnings.is_empty(), "{name}: {:?}", log.warnings);
        assert_matches_reference(&log.samples, r, name);

        let loaded = input::load(&bytes).expect("load");
        assert_eq!(loaded.format, Format::MwlogV01);
        assert_eq!(loaded.header, Some(log.header));
        assert_eq!(loaded.samples, log.samples);
    }
}

#[test]
fn course_mat_files_match_scipy() {
    for name in ["AccRaw.mat", "MagRaw.mat", "accdata.mat"] {
        let Some(bytes) = common::course_file(name) else {
            return;
        };
        assert!(matfile::looks_like(&bytes), "{name}");
        let file = matfile::read(&bytes).unwrap_or_else(|e| panic!("{name}: {e}"));
        let r = &reference()["mat"][name];
        assert_eq!(file.matrices.len(), 1, "{name}");
        assert!(file.skipped.is_empty(), "{name}: {:?}", file.skipped);
        let m = &file.matrices[0];
        assert_eq!(Some(m.name.as_str()), r["variable"].as_str(), "{name}");
        assert_eq!(m.class, matfile::NumericClass::Double, "{name}");
        assert_matches_reference(&m.to_samples(), r, name);

        let loaded = input::load(&bytes).expect("load");
        assert_eq!(loaded.format, Format::Mat);
        assert_eq!(loaded.variable.as_deref(), Some(m.name.as_str()));
        assert_eq!(loaded.samples, m.to_samples());
        assert!(loaded.warnings.is_empty());
    }
}

/// The course README says MagRaw.mat holds the same samples as e3_m_A.bin, and AccRaw.mat
/// the feature points of e_acc1_A.bin (rows 4–6 where non-zero) with the course's
/// `(x + CAL_OFF) ./ CAL_SCALE` applied: two readers checked against each other.
#[test]
fn mat_and_bin_files_of_the_course_agree() {
    let (Some(mag_bin), Some(mag_mat)) =
        (common::course_file("e3_m_A.bin"), common::course_file("MagRaw.mat"))
    else {
        return;
    };
    let bin = mwlog::read(&mag_bin).expect("bin").samples;
    let mat = matfile::read(&mag_mat).expect("mat").matrices[0].to_samples();
    assert_eq!(bin.values, mat.values);

    let (Some(acc_bin), Some(acc_mat)) =
        (common::course_file("e_acc1_A.bin"), common::course_file("AccRaw.mat"))
    else {
        return;
    };
    let log = mwlog::read(&acc_bin).expect("bin").samples;
    let points: Vec<[f64; 3]> =
        log.records().filter(|r| r[3..6].iter().any(|&v| v != 0.0)).map(|r| [r[3], r[4], r[5]]).collect();
    assert_eq!(points.len(), 10);
    let (off, scale) = ([-0.006, -0.265, -0.136], [0.992, 0.999, 0.994]);
    let acc = matfile::read(&acc_mat).expect("mat").matrices[0].to_samples();
    for (k, p) in points.iter().enumerate() {
        let rec = acc.record(k).expect("10 records");
        for i in 0..3 {
            assert_close(rec[i], (p[i] + off[i]) / scale[i], &format!("AccRaw point {k} axis {i}"));
        }
    }
}

// ---------------------------------------------------------------- mwlog

#[test]
fn timestamped_fixture_from_an_independent_writer() {
    let bytes = fixture("mwlog-timestamped-double-2fields.bin");
    let log = mwlog::read(&bytes).expect("valid");
    assert_eq!(
        log.header,
        mwlog::Header {
            layout: Layout::Timestamped,
            wall_clock_s: 1_500_000_000,
            fields: 2,
            value_type: ValueType::Double,
            record_size: 16
        }
    );
    assert_eq!(log.samples.timestamps_us, Some(vec![1_000_000, 1_004_000, 1_008_000]));
    let v = &log.samples.values;
    assert_eq!((v[0], v[1], v[3], v[4]), (1.5, -2.25, 1e300, 0.0));
    // NaN is data for the reader; the fit rejects it later.
    assert!(v[2].is_nan());
    assert!(v[5] == 0.0 && v[5].is_sign_negative());
    assert!(log.warnings.is_empty());
    assert_eq!(input::load(&bytes).expect("load").format, Format::MwlogTimestamped);
}

#[test]
fn cut_last_record_is_a_warning_not_padding() {
    let bytes = fixture("mwlog-v01-int16-3fields-cut.bin");
    let log = mwlog::read(&bytes).expect("valid");
    assert_eq!(log.samples.values, vec![1.0, -2.0, 3.0, -32768.0, 32767.0, 0.0]);
    assert_eq!(log.warnings, vec![MwlogWarning::TruncatedRecord { offset: 28, bytes: 3, record_len: 6 }]);
    let w = &log.warnings[0];
    assert!(w.to_string().contains("3 of its 6 bytes"), "{w}");
    assert_eq!(w.code(), "mwlog.truncated_record");
    let loaded = input::load(&bytes).expect("load");
    assert_eq!(loaded.warnings.len(), 1);
    assert_eq!(loaded.warnings[0].code, "mwlog.truncated_record");

    // The same for the timestamped layout: cut inside the timestamp of the last record.
    let ts = fixture("mwlog-timestamped-double-2fields.bin");
    let log = mwlog::read(&ts[..ts.len() - 5]).expect("valid");
    assert_eq!(log.samples.len(), 2);
    assert_eq!(log.samples.timestamps_us.as_ref().map(Vec::len), Some(2));
    assert_eq!(
        log.warnings,
        vec![MwlogWarning::TruncatedRecord { offset: 13 + 48, bytes: 19, record_len: 24 }]
    );
}

fn header(layout: Layout, fields: u8, code: u8, size: u16) -> Vec<u8> {
    let mut b = layout.magic().to_vec();
    b.extend_from_slice(&0u32.to_le_bytes());
    b.extend_from_slice(&[fields, code]);
    b.extend_from_slice(&size.to_le_bytes());
    b
}

#[test]
fn damaged_headers_are_structured_errors() {
    for layout in [Layout::V01, Layout::Timestamped] {
        let h = header(layout, 3, 2, 12);
        assert_eq!(h.len(), layout.header_len());
        for cut in mwlog::MAGIC.len()..h.len() {
            let e = mwlog::read(&h[..cut]).expect_err("cut header");
            assert!(
                matches!(e, MwlogError::Truncated { found, .. } if found == cut),
                "{layout:?} {cut}: {e:?}"
            );
        }
        assert_eq!(mwlog::read(&header(layout, 3, 0, 12)), Err(MwlogError::UnknownType { code: 0 }));
        assert_eq!(mwlog::read(&header(layout, 3, 10, 12)), Err(MwlogError::FixedPoint));
        assert_eq!(mwlog::read(&header(layout, 3, 11, 12)), Err(MwlogError::UnknownType { code: 11 }));
        assert_eq!(mwlog::read(&header(layout, 0, 2, 0)), Err(MwlogError::ZeroFields));
        assert_eq!(
            mwlog::read(&header(layout, 3, 2, 13)),
            Err(MwlogError::RecordSizeMismatch {
                record_size: 13,
                fields: 3,
                value_type: ValueType::Single,
                expected: 12
            })
        );
        // A huge claimed record size is a mismatch, not an allocation.
        assert!(matches!(
            mwlog::read(&header(layout, 255, 1, u16::MAX)),
            Err(MwlogError::RecordSizeMismatch { .. })
        ));
        let log = mwlog::read(&header(layout, 3, 2, 12)).expect("header only");
        assert_eq!(log.warnings, vec![MwlogWarning::NoRecords]);
    }
    let e = mwlog::read(b"ULog\x01\x12\x35\x01").expect_err("ULog");
    assert_eq!(e, MwlogError::BadMagic { found: "ULog\\x01\\x125\\x01".into() });
    assert!(e.to_string().contains("MWLOGV01"));
    assert!(!mwlog::looks_like(b"ULog"));
    assert_eq!(mwlog::read(b""), Err(MwlogError::BadMagic { found: String::new() }));
    for e in [MwlogError::FixedPoint, MwlogError::ZeroFields, MwlogError::UnknownType { code: 0 }] {
        assert!(!e.zh().is_empty() && e.code().starts_with("mwlog."));
    }
}

#[test]
fn every_type_and_layout_round_trips_over_many_seeds() {
    for seed in 0..300u64 {
        let mut rng = Rng::new(seed);
        let layout = if seed % 2 == 0 { Layout::V01 } else { Layout::Timestamped };
        let t = ValueType::ALL[(seed / 2) as usize % ValueType::ALL.len()];
        let fields = rng.int(1, 9) as usize;
        let records = rng.int(0, 40) as usize;
        let values = (0..fields * records).map(|_| value_for(t, &mut rng)).collect();
        let mut now = rng.next_u64() >> 20;
        let timestamps = (layout == Layout::Timestamped).then(|| {
            (0..records)
                .map(|_| {
                    now += rng.int(1, 10_000) as u64;
                    now
                })
                .collect()
        });
        let samples = Samples { fields, values, timestamps_us: timestamps };
        let clock = rng.next_u64() as u32;
        let bytes = mwlog::write(layout, clock, t, &samples).expect("representable values");
        assert_eq!(
            bytes.len(),
            layout.header_len() + records * layout.record_len((fields * t.size()) as u16)
        );
        let log = mwlog::read(&bytes).unwrap_or_else(|e| panic!("seed {seed}: {e}"));
        assert_eq!(log.header.layout, layout, "seed {seed}");
        assert_eq!(log.header.value_type, t, "seed {seed}");
        assert_eq!(log.header.wall_clock_s, clock, "seed {seed}");
        assert_eq!(log.samples, samples, "seed {seed} ({t}, {layout:?})");
        let want_warnings = if records == 0 { vec![MwlogWarning::NoRecords] } else { vec![] };
        assert_eq!(log.warnings, want_warnings, "seed {seed}");
    }
}

#[test]
fn write_refuses_values_the_type_cannot_hold() {
    let one = |v: f64| Samples { fields: 1, values: vec![0.0, v], timestamps_us: None };
    for (t, bad) in [
        (ValueType::Int8, [128.0, -129.0]),
        (ValueType::Uint8, [256.0, -1.0]),
        (ValueType::Int16, [32768.0, -32769.0]),
        (ValueType::Uint16, [65536.0, -1.0]),
        (ValueType::Int32, [2147483648.0, -2147483649.0]),
        (ValueType::Uint32, [4294967296.0, -1.0]),
        (ValueType::Logical, [2.0, -1.0]),
        (ValueType::Int16, [0.5, f64::NAN]),
        (ValueType::Single, [1e39, -1e39]),
    ] {
        for v in bad {
            let e = mwlog::write(Layout::V01, 0, t, &one(v)).expect_err("out of range");
            assert!(matches!(e, MwlogError::NotRepresentable { record: 1, field: 0, .. }), "{t} {v}: {e:?}");
        }
    }
    let ragged = Samples { fields: 3, values: vec![1.0; 4], timestamps_us: None };
    assert_eq!(
        mwlog::write(Layout::V01, 0, ValueType::Double, &ragged),
        Err(MwlogError::Ragged { values: 4, fields: 3 })
    );
    let no_ts = Samples { fields: 1, values: vec![1.0; 2], timestamps_us: None };
    assert_eq!(
        mwlog::write(Layout::Timestamped, 0, ValueType::Double, &no_ts),
        Err(MwlogError::MissingTimestamps { records: 2, timestamps: 0 })
    );
    let wide = Samples { fields: 256, values: vec![], timestamps_us: None };
    assert_eq!(
        mwlog::write(Layout::V01, 0, ValueType::Uint8, &wide),
        Err(MwlogError::FieldCount { fields: 256 })
    );
}

#[test]
fn nan_in_a_float_log_is_read_as_nan() {
    for t in [ValueType::Single, ValueType::Double] {
        let s = Samples { fields: 3, values: vec![1.0, f64::NAN, 3.0], timestamps_us: None };
        let log = mwlog::read(&mwlog::write(Layout::V01, 0, t, &s).expect("write")).expect("read");
        assert!(log.samples.values[1].is_nan(), "{t}");
        assert_eq!((log.samples.values[0], log.samples.values[2]), (1.0, 3.0));
    }
}

// ---------------------------------------------------------------- csv, params, input

#[test]
fn csv_round_trips_over_many_seeds() {
    for seed in 0..100u64 {
        let mut rng = Rng::new(seed ^ 0xc5c5);
        let fields = if seed % 2 == 0 { 3 } else { 6 };
        let records = rng.int(1, 30) as usize;
        let values = (0..fields * records).map(|_| value_for(ValueType::Double, &mut rng)).collect();
        let s = Samples { fields, values, timestamps_us: None };
        let names = ["ax", "ay", "az", "mx", "my", "mz"];
        let header = (seed % 3 == 0).then_some(&names[..fields]);
        let text = csv::write(&s, header);
        assert_eq!(csv::read(text.as_bytes()), Ok(s.clone()), "seed {seed}");
        let loaded = input::load(text.as_bytes()).expect("csv");
        assert_eq!((loaded.format, loaded.samples), (Format::Csv, s));
    }
}

#[test]
fn csv_errors_through_load_keep_their_codes() {
    for (text, code) in [
        ("1,2,3\n4,5\n", "csv.ragged"),
        ("1,2,3\n4,five,6\n", "csv.not_a_number"),
        ("1,2,3\nnan,5,6\n", "csv.not_finite"),
        ("1,2\n", "csv.column_count"),
        ("# nothing\n", "csv.no_data"),
    ] {
        let e = input::load(text.as_bytes()).expect_err(text);
        assert_eq!(e.code(), code, "{text:?}");
        assert!(matches!(e, LoadError::Csv(_)));
        assert_ne!(e.zh(), e.to_string());
    }
}

#[test]
fn params_round_trip_over_many_seeds() {
    for seed in 0..50u64 {
        let mut rng = Rng::new(seed ^ 0x9a9a);
        let mut set = params::ParamSet::new();
        for k in 0..rng.int(1, 20) {
            let name = format!("CAL_ACC{}_{k}", rng.int(0, 3));
            if rng.int(0, 3) == 0 {
                set.insert_typed(
                    &name,
                    rng.int(-1 << 31, (1 << 31) - 1) as f64,
                    params::MAV_PARAM_TYPE_INT32,
                );
            } else {
                // A REAL32 is written as the float32 a board stores: the value of its shortest decimal.
                let f = rng.normal() as f32;
                set.insert(&name, f.to_string().parse().expect("a float's text"));
            }
        }
        assert_eq!(params::read(params::write(&set).as_bytes()), Ok(set), "seed {seed}");
    }
}

#[test]
fn params_error_cases() {
    assert_eq!(params::read(b""), Err(params::ParamsError::Empty));
    let e = params::read(b"1\t1\tCAL_ACC0_XOFF\t0.1\t9\n1\t1\tCAL_ACC0_YOFF\n").expect_err("4 cells");
    assert!(matches!(e, params::ParamsError::Malformed { line: 2, .. }), "{e:?}");
    assert_eq!(e.code(), "params.malformed");
}

#[test]
fn unrecognised_binary_lists_the_accepted_formats() {
    let e = input::load(&[0x7f, b'E', b'L', b'F', 2, 1, 1, 0]).expect_err("ELF");
    assert_eq!(e, LoadError::Unrecognised { first_bytes: "7f 45 4c 46 02 01 01 00".into() });
    for accepted in ["MWLOGV01", ".mat", ".csv"] {
        assert!(e.to_string().contains(accepted), "{e}");
    }
    assert!(e.zh().contains(".mat"));
    assert_eq!(input::load(&[]), Err(LoadError::Empty));
}

#[test]
fn hand_built_mat_with_huge_dimensions_is_refused() {
    // 128-byte header, then an uncompressed miMATRIX claiming 2^31 × 2^31 doubles with 8.
    let mut f = b"MATLAB 5.0 MAT-file, Platform: test".to_vec();
    f.resize(116, b' ');
    f.extend_from_slice(&[0; 8]);
    f.extend_from_slice(&[0x00, 0x01, b'I', b'M']);
    let mut body = Vec::new();
    for (ty, data) in [
        (6u32, [6u32.to_le_bytes(), [0; 4]].concat()),
        (5, [i32::MAX.to_le_bytes(), i32::MAX.to_le_bytes()].concat()),
        (1, b"huge\0\0\0\0".to_vec()),
        (9, 1.0f64.to_le_bytes().to_vec()),
    ] {
        body.extend_from_slice(&ty.to_le_bytes());
        let n = if ty == 1 { 4u32 } else { data.len() as u32 };
        body.extend_from_slice(&n.to_le_bytes());
        body.extend_from_slice(&data);
    }
    f.extend_from_slice(&14u32.to_le_bytes());
    f.extend_from_slice(&(body.len() as u32).to_le_bytes());
    f.extend_from_slice(&body);
    let e = matfile::read(&f).expect_err("huge");
    assert!(matches!(&e, matfile::MatError::DataLength { name, found: 8, .. } if name == "huge"), "{e:?}");
    assert_eq!(input::load(&f).expect_err("huge").code(), "mat.data_length");
}

// ---------------------------------------------------------------- robustness

/// Every reader on cut and mutated copies of real and synthetic files: any answer is fine,
/// a panic (index out of range, overflow in debug builds) fails the test.
#[test]
fn readers_never_panic_on_damaged_bytes() {
    let mut files = vec![
        fixture("mwlog-timestamped-double-2fields.bin"),
        fixture("mwlog-v01-int16-3fields-cut.bin"),
        csv::write(
            &Samples { fields: 3, values: vec![1.0, -2.5, 1e-300], timestamps_us: None },
            Some(&["x", "y", "z"]),
        )
        .into_bytes(),
        params::write(&params::ParamSet::from(std::collections::BTreeMap::from_iter([(
            "CAL_ACC0_XOFF".to_string(),
            0.1,
        )])))
        .into_bytes(),
    ];
    for name in ["AccRaw.mat", "MagRaw.mat", "e3_m_A.bin"] {
        files.extend(common::course_file(name));
    }
    let all = |b: &[u8]| {
        let _ = mwlog::read(b);
        let _ = matfile::read(b);
        let _ = csv::read(b);
        let _ = params::read(b);
        let _ = input::load(b);
    };
    let mut rng = Rng::new(7);
    for f in &files {
        for cut in 0..f.len().min(4000) {
            all(&f[..cut]);
        }
        for _ in 0..2000 {
            let mut g = f.clone();
            for _ in 0..rng.int(1, 4) {
                let at = rng.int(0, g.len() as i64 - 1) as usize;
                g[at] = rng.next_u64() as u8;
            }
            all(&g);
        }
    }
    for _ in 0..500 {
        let n = rng.int(0, 300) as usize;
        let noise: Vec<u8> = (0..n).map(|_| rng.next_u64() as u8).collect();
        all(&noise);
    }
}
