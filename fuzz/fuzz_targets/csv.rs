//! CSV reader; what it reads is written and read again.
#![no_main]
use imucal::io::csv;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(samples) = csv::read(data) {
        let text = csv::write(&samples, None);
        let _ = csv::read(text.as_bytes());
    }
});
