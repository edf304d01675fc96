//! MAT v5 reader (level 5 headers, compressed and plain numeric matrices).
#![no_main]
use imucal::io::matfile;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(file) = matfile::read(data) {
        for m in &file.matrices {
            let _ = m.to_samples();
        }
    }
});
