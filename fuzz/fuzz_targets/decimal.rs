//! The decimal reader against the standard one: the same accepted text and the same bits.
#![no_main]
use imucal::decimal::parse_f64;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else { return };
    let ours = parse_f64(text);
    let standard = text.parse::<f64>().ok();
    match (ours, standard) {
        (Some(a), Some(b)) => {
            assert!(a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan()), "{text:?}: {a:e} vs {b:e}")
        }
        (a, b) => assert_eq!(a.is_some(), b.is_some(), "{text:?}: {a:?} vs {b:?}"),
    }
});
