//! Telemetry log reader (timestamped records, and raw frame dumps).
#![no_main]
use imucal::io::tlog;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let _ = tlog::looks_like_tlog(data);
    let _ = tlog::read(data);
    let _ = tlog::decode(data);
});
