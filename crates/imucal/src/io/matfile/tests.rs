use super::*;

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

/// A data element with padding (the writer side of the format, for tests).
pub(crate) fn el(ty: u32, data: &[u8]) -> Vec<u8> {
    let mut b = ty.to_le_bytes().to_vec();
    b.extend_from_slice(&(data.len() as u32).to_le_bytes());
    b.extend_from_slice(data);
    while b.len() % 8 != 0 {
        b.push(0);
    }
    b
}

/// A small data element (≤ 4 bytes).
fn small(ty: u32, data: &[u8]) -> Vec<u8> {
    let mut b = (ty | ((data.len() as u32) << 16)).to_le_bytes().to_vec();
    b.extend_from_slice(data);
    b.resize(8, 0);
    b
}

pub(crate) fn header(endian: &[u8; 2]) -> Vec<u8> {
    let mut h = b"MATLAB 5.0 MAT-file, Platform: test".to_vec();
    h.resize(TEXT_LEN, b' ');
    h.extend_from_slice(&[0; 8]);
    h.extend_from_slice(&0x0100u16.to_le_bytes());
    h.extend_from_slice(endian);
    h
}

pub(crate) fn matrix(name: &str, flags: u32, dims: &[i32], real: Option<(u32, &[u8])>) -> Vec<u8> {
    let mut body = el(MI_UINT32, &[flags.to_le_bytes(), [0; 4]].concat());
    body.extend(el(MI_INT32, &dims.iter().flat_map(|d| d.to_le_bytes()).collect::<Vec<_>>()));
    body.extend(if name.len() <= 4 { small(MI_INT8, name.as_bytes()) } else { el(MI_INT8, name.as_bytes()) });
    if let Some((ty, data)) = real {
        body.extend(el(ty, data));
    }
    el(MI_MATRIX, &body)
}

fn compressed(element: &[u8]) -> Vec<u8> {
    let z = miniz_oxide::deflate::compress_to_vec_zlib(element, 6);
    let mut b = MI_COMPRESSED.to_le_bytes().to_vec();
    b.extend_from_slice(&(z.len() as u32).to_le_bytes());
    b.extend(z);
    b
}

#[test]
fn reads_a_double_stored_as_uint8_and_keeps_column_major_order() {
    let mut f = header(b"IM");
    // [1 2 3; 4 5 6] stored compactly as miUINT8, class double (the spec's own example).
    f.extend(matrix("arr", 6, &[2, 3], Some((MI_UINT8, &[1, 4, 2, 5, 3, 6]))));
    let m = read(&f).expect("valid");
    let a = &m.matrices[0];
    assert_eq!((a.name.as_str(), a.class, a.rows, a.cols), ("arr", NumericClass::Double, 2, 3));
    assert_eq!(a.get(0, 1), Some(2.0));
    assert_eq!(a.get(1, 2), Some(6.0));
    assert_eq!(a.get(2, 0), None);
}

#[test]
fn every_numeric_data_type_converts_to_f64() {
    let cases: [(u32, Vec<u8>); 10] = [
        (MI_INT8, (-3i8).to_le_bytes().to_vec()),
        (MI_UINT8, 250u8.to_le_bytes().to_vec()),
        (MI_INT16, (-300i16).to_le_bytes().to_vec()),
        (MI_UINT16, 60000u16.to_le_bytes().to_vec()),
        (MI_INT32, (-70000i32).to_le_bytes().to_vec()),
        (MI_UINT32, 4_000_000_000u32.to_le_bytes().to_vec()),
        (MI_SINGLE, 0.25f32.to_le_bytes().to_vec()),
        (MI_DOUBLE, (-1.5f64).to_le_bytes().to_vec()),
        (MI_INT64, (-(1i64 << 40)).to_le_bytes().to_vec()),
        (MI_UINT64, (1u64 << 50).to_le_bytes().to_vec()),
    ];
    let want = [-3.0, 250.0, -300.0, 60000.0, -70000.0, 4e9, 0.25, -1.5, -(2f64.powi(40)), 2f64.powi(50)];
    for ((ty, data), want) in cases.iter().zip(want) {
        let mut f = header(b"IM");
        f.extend(compressed(&matrix("x", 6, &[1, 1], Some((*ty, data)))));
        assert_eq!(read(&f).expect("valid").matrices[0].values, vec![want], "type {ty}");
    }
}

#[test]
fn skips_non_numeric_variables_by_name_and_fails_when_nothing_is_left() {
    let mut f = header(b"IM");
    f.extend(matrix("st", 2, &[1, 1], None));
    f.extend(matrix("z", 6 | FLAG_COMPLEX, &[1, 1], None));
    f.extend(matrix("cube", 6, &[2, 2, 2], None));
    let err = read(&f).expect_err("no numeric variable");
    let MatError::NoNumericVariable { skipped } = &err else { panic!("{err:?}") };
    let kinds: Vec<_> = skipped.iter().map(|s| (s.name.as_str(), s.class, s.reason.clone())).collect();
    assert_eq!(
        kinds,
        vec![
            ("st", "struct", SkipReason::NotNumeric),
            ("z", "double", SkipReason::Complex),
            ("cube", "double", SkipReason::NDimensional { dims: vec![2, 2, 2] }),
        ]
    );
    assert!(err.to_string().contains("'st' is struct"));
    f.extend(matrix("ok", 9 | FLAG_LOGICAL, &[1, 2], Some((MI_UINT8, &[1, 0]))));
    let m = read(&f).expect("one numeric");
    assert_eq!(m.matrices[0].class, NumericClass::Logical);
    assert_eq!(m.skipped.len(), 3);
}

#[test]
fn refuses_big_endian_v73_and_damaged_files_without_panicking() {
    assert_eq!(read(&header(b"MI")), Err(MatError::BigEndian));
    let mut v73 = b"MATLAB 7.3 MAT-file, Platform: GLNXA64, HDF5 schema 1.00".to_vec();
    v73.resize(128, b' ');
    assert_eq!(read(&v73), Err(MatError::Hdf5));
    assert!(matches!(read(b"MATLAB 5.0 MAT-file"), Err(MatError::Truncated { offset: 0, .. })));
    assert_eq!(read(&header(b"IM")), Err(MatError::NoVariables));

    let mut f = header(b"IM");
    f.extend(matrix("x", 6, &[3, 1], Some((MI_DOUBLE, &[0; 24]))));
    for cut in HEADER_LEN + 1..f.len() {
        assert!(read(&f[..cut]).is_err(), "cut at {cut}");
    }
    // A claim of 2^31 × 2^31 values with 24 bytes present is refused before allocating.
    let mut huge = header(b"IM");
    huge.extend(matrix("x", 6, &[i32::MAX, i32::MAX], Some((MI_DOUBLE, &[0; 24]))));
    assert!(matches!(read(&huge), Err(MatError::DataLength { found: 24, .. })));
    // An element claiming 4 GiB in a short file.
    let mut claim = header(b"IM");
    claim.extend_from_slice(&MI_MATRIX.to_le_bytes());
    claim.extend_from_slice(&u32::MAX.to_le_bytes());
    assert!(matches!(read(&claim), Err(MatError::Truncated { offset: 128, .. })));
    // A compressed variable that inflates beyond the limit, and one with a bad checksum.
    let mut bomb = header(b"IM");
    bomb.extend(compressed(&el(MI_MATRIX, &[0; 4096])));
    let failure = |r| match r {
        Err(MatError::Inflate { offset: 128, failure }) => Some(failure),
        _ => None,
    };
    assert_eq!(failure(read_limited(&bomb, 1000)), Some(InflateFailure::TooLarge));
    let n = bomb.len();
    bomb[n - 1] ^= 0xff;
    assert_eq!(failure(read(&bomb)), Some(InflateFailure::Corrupt));
    let mut z = miniz_oxide::deflate::compress_to_vec_zlib(&el(MI_MATRIX, &[7; 4096]), 6);
    z.truncate(z.len() / 2);
    let mut cut = header(b"IM");
    cut.extend_from_slice(&MI_COMPRESSED.to_le_bytes());
    cut.extend_from_slice(&(z.len() as u32).to_le_bytes());
    cut.extend(z);
    assert_eq!(failure(read(&cut)), Some(InflateFailure::Truncated));
}

#[test]
fn mutated_uncompressed_files_never_panic() {
    // Inside a compressed stream the checksum catches mutations; here they reach the parser.
    let mut f = header(b"IM");
    f.extend(matrix("acc", 6, &[3, 2], Some((MI_DOUBLE, &[0x40; 48]))));
    f.extend(matrix("st", 2, &[1, 1], None));
    f.extend(matrix("i", 12, &[1, 3], Some((MI_INT16, &[1, 0, 2, 0, 3, 0]))));
    let mut rng = crate::simulate::Rng::new(0x1234_5678);
    let mut next = || rng.next_u64();
    for _ in 0..20_000 {
        let mut g = f.clone();
        let at = HEADER_LEN + (next() as usize) % (g.len() - HEADER_LEN);
        g[at] = next() as u8;
        let _ = read(&g);
        let cut = (next() as usize) % g.len();
        let _ = read(&g[..cut]);
    }
}

#[test]
fn to_samples_takes_columns_of_3xn_and_rows_of_nx3() {
    let m = |rows, cols| Matrix {
        name: "m".into(),
        class: NumericClass::Double,
        rows,
        cols,
        values: (0..rows * cols).map(|v| v as f64).collect(),
    };
    let s = m(3, 4).to_samples();
    assert_eq!((s.fields, s.len()), (3, 4));
    assert_eq!(s.record(1), Some(&[3.0, 4.0, 5.0][..]));
    let t = m(10, 3).to_samples();
    assert_eq!((t.fields, t.len()), (3, 10));
    // Row 1 of a column-major 10×3 matrix: elements 1, 11, 21.
    assert_eq!(t.record(1), Some(&[1.0, 11.0, 21.0][..]));
    let sq = m(6, 3).to_samples();
    assert_eq!((sq.fields, sq.len()), (6, 3));
    assert!(!m(2, 5).is_vector_table());
}
