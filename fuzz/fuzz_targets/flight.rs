//! The in-flight compass calibration on a flight log's bytes: the ULog or DataFlash reader,
//! the flight's series (attitude, fixes, current, throttle), the World Magnetic Model, the
//! alignment, the mounting search and the fits, then the per-point table. The first byte's
//! low bit puts a valid ULog header or the `FMT` of `FMT` in front (its next bit chooses), so
//! the fuzzer spends its time past the magic; bit 2 gives a place and a date (the year from
//! the second byte, inside WMM's years or not) instead of the log's fixes; the rest of the
//! byte is the magnetometer's instance.
#![no_main]
use imucal::experiment::{calibrate_flight_file, flight_per_point_csv};
use imucal::fit::Level;
use imucal::inflight::{FlightOptions, Place};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Some((&flag, rest)) = data.split_first() else { return };
    let Some((&year, rest)) = rest.split_first() else { return };
    let mut bytes = Vec::with_capacity(rest.len() + 89);
    match flag & 3 {
        1 => bytes.extend_from_slice(b"ULog\x01\x12\x35\x01\0\0\0\0\0\0\0\0"),
        3 => {
            bytes.extend_from_slice(&[0xa3, 0x95, 0x80, 0x80, 89]);
            bytes.extend_from_slice(b"FMT\0BBnNZ\0\0\0\0\0\0\0\0\0\0\0");
            let mut labels = b"Type,Length,Name,Format,Columns".to_vec();
            labels.resize(64, 0);
            bytes.extend_from_slice(&labels);
        }
        _ => {}
    }
    bytes.extend_from_slice(rest);
    let place = (flag & 4 == 4).then_some(Place {
        latitude_deg: 63.43,
        longitude_deg: 10.4,
        height_m: 50.0,
        year: 2015 + u16::from(year % 20),
        month: 6,
        day: 1,
    });
    let options = FlightOptions { place, keep_orientation: flag & 8 == 8, no_interference: false };
    let instance = (flag >> 4).checked_sub(1);
    let Ok((cal, data)) = calibrate_flight_file(&bytes, instance, &options) else { return };
    assert!(cal.samples_used <= cal.samples_total);
    assert!(cal.proposed < cal.fits.len());
    assert_eq!(data.aligned.raw.len(), cal.samples_used);
    if cal.verdict.level != Level::Fail {
        let params = cal.px4_params.iter().chain(&cal.ardupilot_params);
        assert!(params.clone().all(|(_, v)| v.is_finite()), "{:?}", cal.px4_params);
    }
    let csv = flight_per_point_csv(&cal, &data);
    assert_eq!(csv.lines().count(), 1 + cal.samples_used);
});
