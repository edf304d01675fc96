//! ULog reader: the message stream, every subscribed format flattened, every sensor topic
//! the lab reads, and both inertial sensors paired (`imu_samples`). The first byte's low bit puts a valid 16-byte header in front, so
//! the fuzzer spends its time past the magic.
#![no_main]
use imucal::io::input;
use imucal::io::ulog::{self, Sensor, TopicChoice, TOPICS};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Some((&flag, rest)) = data.split_first() else { return };
    let mut bytes = Vec::with_capacity(rest.len() + 16);
    if flag & 1 == 1 {
        bytes.extend_from_slice(b"ULog\x01\x12\x35\x01\0\0\0\0\0\0\0\0");
    }
    bytes.extend_from_slice(rest);
    let _ = input::load(&bytes);
    let Ok(mut log) = ulog::read(&bytes) else { return };
    let messages: usize = log.subscriptions.iter().map(|s| s.messages.len()).sum();
    let names: Vec<String> = log.subscriptions.iter().map(|s| s.name.clone()).collect();
    let _ = (log.info(), log.info_multiple(), log.default_parameters(), log.logging());
    for name in names.iter().take(8) {
        if let Ok(leaves) = log.leaves(name) {
            let full = log.formats.sizes(name).map(|s| s.full).unwrap_or(0);
            assert!(leaves.iter().all(|l| l.offset + l.scalar.size() <= full), "{name}");
        }
    }
    let mut choices: Vec<TopicChoice> = [Sensor::Acc, Sensor::Mag]
        .into_iter()
        .map(|sensor| TopicChoice { sensor, ..TopicChoice::default() })
        .collect();
    choices.extend(TOPICS.iter().map(|k| TopicChoice { sensor: k.sensor, topic: Some(k.name.into()), instance: None }));
    choices.push(TopicChoice { instance: Some(flag >> 1), ..TopicChoice::default() });
    for choice in &choices {
        if let Ok(read) = ulog::sensor_samples(&mut log, choice) {
            let s = &read.samples;
            assert!(s.len() <= messages);
            assert_eq!(s.values.len(), s.len() * s.fields);
            assert_eq!(s.timestamps_us.as_ref().map(Vec::len), Some(s.len()));
        }
    }
    if let Ok(read) = ulog::imu_samples(&mut log, Some(flag >> 1)) {
        let s = &read.samples;
        assert!(s.len() <= messages);
        assert_eq!(s.values.len(), s.len() * s.fields);
        assert_eq!(s.timestamps_us.as_ref().map(Vec::len), Some(s.len()));
    }
});
