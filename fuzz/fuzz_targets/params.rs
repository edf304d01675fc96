//! PX4 / QGroundControl `.params` reader; what it reads is written and read again.
#![no_main]
use imucal::io::params;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(set) = params::read(data) {
        let text = params::write(&set);
        let _ = params::read(text.as_bytes());
    }
});
