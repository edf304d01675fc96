//! ArduPilot DataFlash reader: the message stream, every field of every message decoded,
//! and the IMU and MAG samples the lab reads (no property on a message's length: a later
//! FMT may redefine its type, as pymavlink allows). The first byte's low bit puts an FMT message
//! (of FMT itself) in front, so the fuzzer spends its time past the first bytes.
#![no_main]
use imucal::io::dataflash;
use imucal::io::input;
use imucal::io::ulog::Sensor;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Some((&flag, rest)) = data.split_first() else { return };
    let mut bytes = Vec::with_capacity(rest.len() + 89);
    if flag & 1 == 1 {
        bytes.extend_from_slice(&[0xa3, 0x95, 0x80, 0x80, 89]);
        bytes.extend_from_slice(b"FMT\0BBnNZ\0\0\0\0\0\0\0\0\0\0\0");
        let mut labels = b"Type,Length,Name,Format,Columns".to_vec();
        labels.resize(64, 0);
        bytes.extend_from_slice(&labels);
    }
    bytes.extend_from_slice(rest);
    let _ = input::load(&bytes);
    let Ok(log) = dataflash::read(&bytes) else { return };
    let total: usize = log.counts().iter().map(|(_, n)| n).sum();
    assert_eq!(total, log.messages.iter().filter(|(k, _)| log.format(*k).is_some()).count());
    for (k, body) in log.messages.iter().take(64) {
        // (A later FMT may redefine the type: its fields are then read from the older body,
        // within its bounds.)
        if let Some(f) = log.format(*k) {
            for label in &f.labels {
                let _ = (f.number(body, label), f.text(body, label));
            }
        }
    }
    let _ = log.parameters();
    for sensor in [Sensor::Acc, Sensor::Mag] {
        for instance in [None, Some(flag >> 1)] {
            if let Ok(read) = dataflash::sensor_samples(&log, sensor, instance) {
                let s = &read.samples;
                assert_eq!(s.values.len(), s.len() * s.fields);
                assert_eq!(s.timestamps_us.as_ref().map(Vec::len), Some(s.len()));
            }
        }
    }
});
