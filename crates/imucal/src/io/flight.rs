//! What a flight log holds besides the magnetometer, for the compass calibrated in flight
//! ([`crate::inflight`]): the attitude, the GPS fixes, the battery current and the throttle,
//! each as timestamped series, read from a PX4 ULog ([`ulog_flight`]) or an ArduPilot
//! DataFlash log ([`dataflash_flight`]).
//!
//! | | ULog | DataFlash |
//! |---|---|---|
//! | magnetometer | `sensor_mag` (raw) or `vehicle_magnetometer` (undone later) | `MAG` (`I` column, or `MAG2`, `MAG3`), its motor offsets `MOX, MOY, MOZ` removed, the int16 casts' half milligauss given back |
//! | attitude | `vehicle_attitude` `q[0..3]` (body → NED) | `XKQ` `Q1..Q4` (the first core), else `ATT` `Roll, Pitch, Yaw` (degrees) |
//! | fix | `vehicle_gps_position` or `sensor_gps`: `latitude_deg`/`lat` (1e-7 °), `altitude_msl_m`/`alt` (mm), `time_utc_usec`, `fix_type` ≥ 3 | `GPS` `Lat, Lng, Alt, Status ≥ 3`, the UTC time from `GWk, GMS` |
//! | current (A) | `battery_status` `current_a` | `BAT` `Curr` (the first instance) |
//! | throttle (0–1) | `vehicle_thrust_setpoint` `−xyz[2]`, else `actuator_controls_0` `control[3]` | `CTUN` `ThO` |
//!
//! A series that is not logged is empty; [`crate::inflight`] says what that means.

use std::collections::BTreeMap;

use crate::io::dataflash::{self, DataFlash, DataFlashError};
use crate::io::ulog::{self, Scalar, Sensor, TopicChoice, TopicRead, Ulog, UlogError};

/// One column over time.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Series {
    /// Where it came from (`battery_status.current_a`, `BAT.Curr`).
    pub source: String,
    pub t_us: Vec<u64>,
    pub values: Vec<f64>,
}

/// A GPS fix.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Fix {
    pub t_us: u64,
    pub latitude_deg: f64,
    pub longitude_deg: f64,
    pub height_m: f64,
    /// UTC (µs since 1970), when the receiver gave it.
    pub utc_us: Option<u64>,
}

/// Which autopilot wrote the log: it decides the rotation table and the outputs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Autopilot {
    Px4,
    ArduPilot,
}

/// A flight log's series ([module docs](self)).
#[derive(Debug, Clone)]
pub struct FlightSeries {
    pub autopilot: Autopilot,
    /// The magnetometer as read (a calibrated topic's calibration in `calibration`).
    pub mag: TopicRead,
    /// Where the attitude came from (`vehicle_attitude`, `XKQ`, `ATT`).
    pub attitude_source: String,
    pub attitude_t_us: Vec<u64>,
    /// Unit quaternions `w, x, y, z`, rotating body vectors into NED.
    pub attitude_q: Vec<[f64; 4]>,
    /// 3D fixes only.
    pub fixes: Vec<Fix>,
    /// Battery current (A).
    pub current: Series,
    /// Throttle (0–1).
    pub throttle: Series,
    /// Every parameter of the log (at its start).
    pub parameters: BTreeMap<String, f64>,
}

/// The first instance of `topic` with data, each message's timestamp and `fields` (a
/// missing field: `None`).
fn ulog_columns(log: &mut Ulog<'_>, topic: &str, fields: &[&str]) -> Option<(Vec<u64>, Vec<Vec<f64>>)> {
    let &(_, index, _) = log.instances(topic).first()?;
    let leaves = log.leaves(topic).ok()?;
    let mut columns = Vec::new();
    for f in fields {
        let leaf = leaves.iter().find(|l| l.name == *f)?;
        columns.push((leaf.scalar, leaf.offset));
    }
    let sub = log.subscriptions.get(index)?;
    let t: Vec<u64> =
        sub.messages.iter().map(|m| Scalar::read_u64(m, sub.sizes.timestamp).unwrap_or(0)).collect();
    let values = columns
        .iter()
        .map(|&(s, o)| sub.messages.iter().map(|m| s.read(m, o).unwrap_or(f64::NAN)).collect())
        .collect();
    Some((t, values))
}

/// The series of a ULog, its magnetometer instance `instance` (default: the first).
pub fn ulog_flight(log: &mut Ulog<'_>, instance: Option<u8>) -> Result<FlightSeries, UlogError> {
    let choice = TopicChoice { sensor: Sensor::Mag, topic: None, instance };
    let mag = ulog::sensor_samples(log, &choice)?;
    let (attitude_t_us, attitude_q) =
        match ulog_columns(log, "vehicle_attitude", &["q[0]", "q[1]", "q[2]", "q[3]"]) {
            Some((t, q)) => (t, (0..q[0].len()).map(|k| [q[0][k], q[1][k], q[2][k], q[3][k]]).collect()),
            None => (Vec::new(), Vec::new()),
        };
    let mut fixes = Vec::new();
    for topic in ["vehicle_gps_position", "sensor_gps"] {
        let modern = ["latitude_deg", "longitude_deg", "altitude_msl_m", "time_utc_usec", "fix_type"];
        let older = ["lat", "lon", "alt", "time_utc_usec", "fix_type"];
        let (columns, scale) = match ulog_columns(log, topic, &modern) {
            Some(c) => (c, [1.0, 1.0, 1.0]),
            None => match ulog_columns(log, topic, &older) {
                Some(c) => (c, [1e-7, 1e-7, 1e-3]),
                None => continue,
            },
        };
        let (t, c) = columns;
        for k in 0..t.len() {
            if c[4][k] >= 3.0 {
                let utc = c[3][k];
                fixes.push(Fix {
                    t_us: t[k],
                    latitude_deg: c[0][k] * scale[0],
                    longitude_deg: c[1][k] * scale[1],
                    height_m: c[2][k] * scale[2],
                    utc_us: (utc > 0.0 && utc.is_finite()).then_some(utc as u64),
                });
            }
        }
        break;
    }
    let mut series = |topic: &str, field: &str, sign: f64| {
        ulog_columns(log, topic, &[field]).map(|(t, mut c)| Series {
            source: format!("{topic}.{field}"),
            t_us: t,
            values: c.remove(0).into_iter().map(|v| sign * v).collect(),
        })
    };
    let current = series("battery_status", "current_a", 1.0).unwrap_or_default();
    let throttle = series("vehicle_thrust_setpoint", "xyz[2]", -1.0)
        .or_else(|| series("actuator_controls_0", "control[3]", 1.0))
        .unwrap_or_default();
    Ok(FlightSeries {
        autopilot: Autopilot::Px4,
        mag,
        attitude_source: "vehicle_attitude".into(),
        attitude_t_us,
        attitude_q,
        fixes,
        current,
        throttle,
        parameters: log.parameters.clone(),
    })
}

/// Seconds from the Unix epoch to the GPS epoch (1980-01-06), and GPS − UTC since 2017.
const GPS_EPOCH_UNIX_S: u64 = 315_964_800;
const GPS_LEAP_SECONDS: u64 = 18;

/// UTC (µs since 1970) of a GPS week and time of week (ms); `None` for week 0 (no time yet)
/// and for a week or time of week no receiver gives (ArduPilot logs `GWk` as uint16 and `GMS`
/// as uint32 ms below a week's 604,800,000; a log that types them otherwise is taken at its
/// word only within those ranges, so the sum cannot overflow).
fn gps_utc_us(week: f64, ms: f64) -> Option<u64> {
    let week_ok = (1.0..=f64::from(u16::MAX)).contains(&week);
    if !week_ok || !(0.0..604_800_000.0).contains(&ms) {
        return None;
    }
    let seconds = GPS_EPOCH_UNIX_S + week as u64 * 604_800 - GPS_LEAP_SECONDS;
    Some(seconds * 1_000_000 + (ms * 1000.0) as u64)
}

/// `name`'s messages (the first instance, when the format has one of `instance_labels`):
/// each message's time (µs) and `labels`.
fn dataflash_columns(log: &DataFlash<'_>, name: &str, labels: &[&str]) -> Vec<(u64, Vec<f64>)> {
    let mut out = Vec::new();
    let mut first_instance = None;
    for (f, body) in log.named(name) {
        let instance = ["I", "C", "Inst", "Instance"].iter().find_map(|l| f.number(body, l));
        if instance.is_some() && *first_instance.get_or_insert(instance) != instance {
            continue;
        }
        let t = f.number(body, "TimeUS").or_else(|| f.number(body, "TimeMS").map(|ms| ms * 1000.0));
        let values: Vec<f64> = labels.iter().map(|l| f.number(body, l).unwrap_or(f64::NAN)).collect();
        out.push((t.unwrap_or(0.0) as u64, values));
    }
    out
}

/// A unit quaternion from ArduPilot's Euler angles (degrees; yaw, pitch, roll applied in
/// that order, body → NED).
fn quaternion_from_euler(roll_deg: f64, pitch_deg: f64, yaw_deg: f64) -> [f64; 4] {
    let (sr, cr) = (roll_deg.to_radians() / 2.0).sin_cos();
    let (sp, cp) = (pitch_deg.to_radians() / 2.0).sin_cos();
    let (sy, cy) = (yaw_deg.to_radians() / 2.0).sin_cos();
    [
        cr * cp * cy + sr * sp * sy,
        sr * cp * cy - cr * sp * sy,
        cr * sp * cy + sr * cp * sy,
        cr * cp * sy - sr * sp * cy,
    ]
}

/// The series of a DataFlash log, its magnetometer instance `instance` (default: the
/// first).
pub fn dataflash_flight(log: &DataFlash<'_>, instance: Option<u8>) -> Result<FlightSeries, DataFlashError> {
    let mut mag = dataflash::sensor_samples(log, Sensor::Mag, instance)?;
    remove_motor_offsets(log, &mut mag);
    let (attitude_source, rows) = {
        let xkq = dataflash_columns(log, "XKQ", &["Q1", "Q2", "Q3", "Q4"]);
        if xkq.is_empty() {
            let att = dataflash_columns(log, "ATT", &["Roll", "Pitch", "Yaw"]);
            let q = att.into_iter().map(|(t, v)| (t, quaternion_from_euler(v[0], v[1], v[2]))).collect();
            ("ATT", q)
        } else {
            ("XKQ", xkq.into_iter().map(|(t, v)| (t, [v[0], v[1], v[2], v[3]])).collect::<Vec<_>>())
        }
    };
    let (attitude_t_us, attitude_q) = rows.into_iter().unzip();
    let fixes = dataflash_columns(log, "GPS", &["Lat", "Lng", "Alt", "Status", "GWk", "GMS"])
        .into_iter()
        .filter(|(_, v)| v[3] >= 3.0)
        .map(|(t, v)| {
            let utc = gps_utc_us(v[4], v[5]);
            Fix { t_us: t, latitude_deg: v[0], longitude_deg: v[1], height_m: v[2], utc_us: utc }
        })
        .collect();
    let series = |name: &str, label: &str| {
        let rows = dataflash_columns(log, name, &[label]);
        Series {
            source: format!("{name}.{label}"),
            t_us: rows.iter().map(|r| r.0).collect(),
            values: rows.iter().map(|r| r.1[0]).collect(),
        }
    };
    Ok(FlightSeries {
        autopilot: Autopilot::ArduPilot,
        mag,
        attitude_source: attitude_source.into(),
        attitude_t_us,
        attitude_q,
        fixes,
        current: series("BAT", "Curr"),
        throttle: series("CTUN", "ThO"),
        parameters: log.parameters(),
    })
}

/// ArduPilot adds its motor compensation to the logged field after the calibration (`MOX`,
/// `MOY`, `MOZ`, milligauss, each message's own): taken off here, so what is undone is the
/// calibration alone.
///
/// Both are logged as `(int16_t)` casts of floats, which cut the fraction off towards zero:
/// each whole milligauss stands for values up to 1 mG further from zero, on average 0.5 mG,
/// a bias of the field's sign on every axis and of the motor offset's sign, as large as the
/// offsets' σ of a minute's flight. Half a milligauss is given back to every non-zero
/// integer value (a zero stands for −1 … 1, on average 0).
fn remove_motor_offsets(log: &DataFlash<'_>, mag: &mut TopicRead) {
    let rows = dataflash::sensor_rows(log, "MAG", "MagX");
    let own = rows.iter().filter(|(i, _, _)| *i == mag.instance);
    let value = |f: &dataflash::Format, body: &[u8], label: &str| {
        let v = f.number(body, label)?;
        let truncated = f.is_integer(label) && v != 0.0;
        Some(if truncated { v + 0.5 * v.signum() } else { v })
    };
    for ((_, f, body), row) in own.zip(mag.samples.values.chunks_exact_mut(3)) {
        for (v, (field, motor)) in row.iter_mut().zip([("MagX", "MOX"), ("MagY", "MOY"), ("MagZ", "MOZ")]) {
            let logged = value(f, body, field).map_or(f64::NAN, |x| x * 1e-3);
            *v = logged - value(f, body, motor).unwrap_or(0.0) * 1e-3;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    /// A `FMT` message of type `kind`.
    fn fmt(kind: u8, name: &str, format: &str, labels: &str, length: u8) -> Vec<u8> {
        let mut out = vec![0xa3, 0x95, 0x80, kind, length];
        for (text, size) in [(name, 4), (format, 16), (labels, 64)] {
            let mut field = text.as_bytes().to_vec();
            field.resize(size, 0);
            out.extend(field);
        }
        out
    }

    #[test]
    fn gps_weeks_and_times_of_week_that_no_receiver_gives_have_no_date() {
        // 2025-06-01 12:00:18 GPS time is week 2369, 12 h into Sunday.
        assert_eq!(gps_utc_us(2369.0, 43_218_000.0), Some(1_748_779_200_000_000));
        for (week, ms) in [(0.0, 1000.0), (4e9, 0.0), (2369.0, 1e300), (2369.0, -1.0), (f64::NAN, 0.0)] {
            assert_eq!(gps_utc_us(week, ms), None, "{week} {ms}");
        }
    }

    #[test]
    fn the_motor_offsets_come_off_and_the_int16_casts_get_their_half_milligauss_back() {
        let labels = "TimeUS,I,MagX,MagY,MagZ,OfsX,OfsY,OfsZ,MOX,MOY,MOZ,Health,S";
        let mut bytes = fmt(65, "MAG", "QBhhhhhhhhhBI", labels, 35);
        // MagX 300 (300.0 … 301.0 before the cast), MagY −41, MagZ 0 (−1 … 1); MOX 12,
        // MOY 0, MOZ −7.
        for t in [1_000u64, 2_000] {
            bytes.extend([0xa3, 0x95, 65]);
            bytes.extend(t.to_le_bytes());
            bytes.push(0);
            for v in [300i16, -41, 0, 0, 0, 0, 12, 0, -7] {
                bytes.extend(v.to_le_bytes());
            }
            bytes.push(1);
            bytes.extend(0u32.to_le_bytes());
        }
        let log = dataflash::read(&bytes).unwrap();
        let series = dataflash_flight(&log, None).unwrap();
        let values = &series.mag.samples.values;
        let expected = [(300.5 - 12.5) * 1e-3, -41.5e-3, 7.5e-3];
        assert_eq!(values.len(), 6);
        for (v, e) in values.iter().zip(expected.iter().cycle()) {
            assert!((v - e).abs() < 1e-15, "{v} {e}");
        }
        assert!(series.attitude_t_us.is_empty() && series.fixes.is_empty());
    }
}
