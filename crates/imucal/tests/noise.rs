//! The Allan deviation against allantools' `oadev` (tests/fixtures/gen_allan.py), on inputs
//! both sides draw from the same SplitMix64 bits.
#![allow(clippy::unwrap_used, clippy::panic)]

// Every #[test] also runs in wasm32, under wasm-bindgen-test in Node (`make test-node`).
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use imucal::noise::allan_deviation;
use imucal::simulate::Rng;
use serde::Deserialize;

#[derive(Deserialize)]
struct Case {
    name: String,
    seed: u64,
    samples: usize,
    rate_hz: f64,
    white: f64,
    walk: f64,
    offset: f64,
    tau_s: Vec<f64>,
    deviation: Vec<f64>,
}

#[derive(Deserialize)]
struct Reference {
    cases: Vec<Case>,
}

/// gen_allan.py's `signal`: uniform white noise plus a uniform-step random walk.
fn signal(case: &Case) -> Vec<f64> {
    let mut rng = Rng::new(case.seed);
    let mut bias = 0.0;
    (0..case.samples)
        .map(|_| {
            bias += case.walk * (rng.uniform() - 0.5);
            case.white * (rng.uniform() - 0.5) + bias + case.offset
        })
        .collect()
}

#[test]
fn overlapping_allan_deviation_matches_allantools() {
    let reference: Reference = serde_json::from_str(include_str!("fixtures/allan-oadev.json")).unwrap();
    for case in &reference.cases {
        let curve = allan_deviation(&signal(case), case.rate_hz).unwrap();
        assert_eq!(curve.tau_s.len(), case.tau_s.len(), "{}: cluster times", case.name);
        for (i, (tau, dev)) in curve.tau_s.iter().zip(&curve.deviation).enumerate() {
            assert!(
                (tau / case.tau_s[i] - 1.0).abs() < 1e-12,
                "{}: τ {tau} against {}",
                case.name,
                case.tau_s[i]
            );
            assert!(
                (dev / case.deviation[i] - 1.0).abs() < 1e-10,
                "{}: σ({tau}) {dev} against allantools' {}",
                case.name,
                case.deviation[i]
            );
        }
    }
}
