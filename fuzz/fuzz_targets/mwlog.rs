//! MWLOG reader, both layouts. The first byte picks a header to put in front of the rest, so
//! the fuzzer spends its time behind a valid magic as well as on the magic itself.
#![no_main]
use imucal::io::mwlog;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Some((&mode, rest)) = data.split_first() else { return };
    let mut bytes = Vec::with_capacity(rest.len() + 8);
    match mode % 3 {
        0 => bytes.extend_from_slice(mwlog::MAGIC_V01),
        1 => bytes.extend_from_slice(mwlog::MAGIC),
        _ => {}
    }
    bytes.extend_from_slice(rest);
    if let Ok(log) = mwlog::read(&bytes) {
        // What was read must be self-consistent: whole records only.
        assert_eq!(log.samples.values.len() % log.samples.fields.max(1), 0);
        if let Some(t) = &log.samples.timestamps_us {
            assert_eq!(t.len(), log.samples.len());
        }
    }
});
