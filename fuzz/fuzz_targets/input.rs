//! Content-based loader: whatever the bytes are, a reader is chosen and it answers.
#![no_main]
use imucal::io::input;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let _ = input::load(data);
});
