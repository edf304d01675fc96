//! The simulator's output pinned bit for bit, so that a native and a wasm32 build (and a
//! dependency upgrade) are seen to give the same recordings for the same seed: the
//! generator's first normals, the page's built-in samples (seed 1, as its first visit
//! shows them) and a benchmark stream.
//!
//! The same tests run natively and in wasm32 (`make test-node`), so the two builds are held
//! to the same pinned values.
#![allow(clippy::unwrap_used, clippy::panic)]

// Every #[test] also runs in wasm32, under wasm-bindgen-test in Node (`make test-node`).
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use imucal::experiment::sample;
use imucal::simulate::{simulate_mag, simulate_stream, MagSimOptions, Rng, Truth};

/// FNV-1a (64 bits) over bytes: a fixed, documented hash (std's `DefaultHasher` may change).
fn fnv1a(bytes: impl IntoIterator<Item = u8>) -> u64 {
    bytes
        .into_iter()
        .fold(0xcbf2_9ce4_8422_2325, |h, b| (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3))
}

fn fnv1a_f64(values: impl IntoIterator<Item = f64>) -> u64 {
    fnv1a(values.into_iter().flat_map(|v| v.to_bits().to_le_bytes()))
}

#[test]
fn normals_have_pinned_bits() {
    let mut rng = Rng::new(1);
    let got: Vec<u64> = (0..6).map(|_| rng.normal().to_bits()).collect();
    let want = [
        0xbf9c_ed80_5e68_7295,
        0xbff1_0cc5_175f_ade7,
        0xbfcd_2c77_886b_0faa,
        0x3fb5_45a8_d012_cafc,
        0x3fba_642b_2a00_f745,
        0xbff4_5089_24e7_5a31,
    ];
    assert_eq!(got, want, "{got:#018x?}");
}

#[test]
fn the_built_in_accelerometer_sample_has_pinned_bits() {
    let s = sample(false, 1).unwrap();
    let h = fnv1a(s.bytes.iter().copied());
    assert_eq!((s.bytes.len(), h), (240_016, 0xba07_7c9e_71ac_419f), "{h:#018x}");
}

#[test]
fn the_built_in_magnetometer_sample_has_pinned_bits() {
    let s = sample(true, 1).unwrap();
    let h = fnv1a(s.bytes.iter().copied());
    assert_eq!((s.bytes.len(), h), (2_896, 0xafca_2fde_dd26_ebc1), "{h:#018x}");
}

#[test]
fn the_magnetometer_simulation_before_float32_has_pinned_bits() {
    // The true field vectors and the accelerometer stream are not rounded to float32 on
    // the way out: every bit of the turns (sin, cos) and of the noise (ln, sin, cos) shows.
    let sim = simulate_mag(1, &MagSimOptions::default()).unwrap();
    let truth = fnv1a_f64(sim.truth_vectors.iter().flat_map(|v| [v.x, v.y, v.z]));
    let acc = fnv1a_f64(sim.stream.iter().flat_map(|(a, _)| [a.x, a.y, a.z]));
    assert_eq!(
        (sim.stream.len(), truth, acc),
        (11_106, 0x7972_24c3_5c4b_170b, 0x9255_1258_0ea1_e1e0),
        "{truth:#018x} {acc:#018x}"
    );
}

#[test]
fn a_benchmark_stream_has_pinned_bits() {
    let stream = simulate_stream(3, 1000, &Truth::course_mag());
    let h = fnv1a_f64(stream.iter().flat_map(|v| [v.x, v.y, v.z]));
    assert_eq!(h, 0x4d8a_dbe6_cad8_dcd5, "{h:#018x}");
}
