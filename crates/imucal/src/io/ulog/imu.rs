//! Both inertial sensors of a ULog as one table, the accelerometer's three fields then the
//! gyroscope's ([`imu_samples`]), as [`crate::experiment::calibrate_imu_tables`] reads them.
//!
//! The raw `sensor_accel` and `sensor_gyro` of one instance when both were logged at
//! [`MIN_RATE_HZ`] or more: each accelerometer record is paired with the gyroscope record
//! nearest in time (PX4 samples both on one chip at one rate, so the nearest is usually at
//! the same timestamp, and never more than a record away). Otherwise `sensor_combined`,
//! whose gyroscope PX4 had already calibrated (its `CAL_GYROn_*OFF` subtracted): a note says
//! that the offsets found are then corrections to those.

use crate::io::ulog::error::UlogError;
use crate::io::ulog::read::Ulog;
use crate::io::ulog::topic::{
    choose_instance, first_instance_rate, read_fields, sensor_samples, Known, Sensor, TopicChoice, TopicRead,
    MIN_RATE_HZ,
};
use crate::lang::Note;
use crate::samples::Samples;

/// PX4's raw gyroscope topic (rad/s).
const SENSOR_GYRO: Known =
    Known { name: "sensor_gyro", sensor: Sensor::Acc, fields: &["x", "y", "z"], calibrated: false };

crate::messages! {
    /// What reading both sensors noticed.
    #[derive(Debug, Clone, PartialEq)]
    enum ImuReadNote about File {
        /// The two raw topics paired.
        Paired { records: usize, gyro_records: usize, worst_us: u64 } => "ulog.imu_paired",
            let (n, m, worst) = (records, gyro_records, worst_us);
            en: "paired {n} sensor_accel records with the nearest of {m} sensor_gyro records (at most {worst} µs apart)",
            zh: "将 {n} 条 sensor_accel 记录与 {m} 条 sensor_gyro 记录中时间最近的一条配对（相差最多 {worst} µs）";
        /// The calibrated topic read, its gyroscope already corrected by PX4.
        Combined => "ulog.imu_combined" about Calibration,
            en: "the log has no raw sensor_accel and sensor_gyro at 5 Hz or more, so sensor_combined was read: PX4 had subtracted its CAL_GYRO offsets from these rates, so the offsets found are corrections to the log's",
            zh: "日志中没有 5 Hz 以上的原始 sensor_accel 和 sensor_gyro，因此读取了 sensor_combined：PX4 已从这些角速度中减去其 CAL_GYRO 偏置，所以求得的偏置是对日志中偏置的修正";
    }
}

/// The accelerometer and the gyroscope of instance `instance` (the first with data by
/// default) as six fields a record ([module docs](self)).
pub fn imu_samples(log: &mut Ulog<'_>, instance: Option<u8>) -> Result<TopicRead, UlogError> {
    let fast =
        |log: &Ulog<'_>, topic: &str| first_instance_rate(log, topic).is_some_and(|r| r >= MIN_RATE_HZ);
    if !(fast(log, "sensor_accel") && fast(log, SENSOR_GYRO.name)) {
        let choice = TopicChoice { sensor: Sensor::Acc, topic: Some("sensor_combined".into()), instance };
        let mut read = sensor_samples(log, &choice)?;
        read.notes.push(Note::of(&ImuReadNote::Combined));
        return Ok(read);
    }
    let choice = TopicChoice { sensor: Sensor::Acc, topic: Some("sensor_accel".into()), instance };
    let mut read = sensor_samples(log, &choice)?;
    let topics = log.topics();
    let (_, msg_id) =
        choose_instance(&log.instances(SENSOR_GYRO.name), SENSOR_GYRO.name, Some(read.instance), &topics)?;
    let (gyro, _) = read_fields(log, SENSOR_GYRO, msg_id)?;
    let (samples, worst_us) = paired(&read.samples, &gyro);
    read.notes.push(Note::of(&ImuReadNote::Paired {
        records: samples.len(),
        gyro_records: gyro.len(),
        worst_us,
    }));
    read.topic = "sensor_accel + sensor_gyro".to_string();
    read.fields.extend(["gyro x", "gyro y", "gyro z"].map(String::from));
    read.samples = samples;
    Ok(read)
}

/// Each record of `acc` with the record of `gyro` nearest in time (both timestamped and in
/// time order, as a ULog's messages are), and the largest gap between a pair (µs).
fn paired(acc: &Samples, gyro: &Samples) -> (Samples, u64) {
    let (Some(acc_t), Some(gyro_t)) = (acc.timestamps_us.as_deref(), gyro.timestamps_us.as_deref()) else {
        return (Samples::new(6), 0);
    };
    let mut values = Vec::with_capacity(acc.len() * 6);
    let mut stamps = Vec::with_capacity(acc.len());
    let (mut j, mut worst) = (0, 0);
    for (i, &t) in acc_t.iter().enumerate() {
        if gyro_t.is_empty() {
            break;
        }
        while j + 1 < gyro_t.len() && gyro_t[j + 1].abs_diff(t) <= gyro_t[j].abs_diff(t) {
            j += 1;
        }
        worst = worst.max(gyro_t[j].abs_diff(t));
        values.extend_from_slice(&acc.values[3 * i..3 * i + 3]);
        values.extend_from_slice(&gyro.values[3 * j..3 * j + 3]);
        stamps.push(t);
    }
    (Samples { fields: 6, values, timestamps_us: Some(stamps) }, worst)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    fn table(stamps: &[u64], first: f64) -> Samples {
        let values = (0..stamps.len()).flat_map(|k| [first + k as f64, 0.0, 0.0]).collect();
        Samples { fields: 3, values, timestamps_us: Some(stamps.to_vec()) }
    }

    #[test]
    fn each_accelerometer_record_meets_the_nearest_gyroscope_record() {
        let acc = table(&[1000, 2000, 3000, 4000], 10.0);
        // The gyroscope 300 µs late, one record missing, one extra at the end.
        let gyro = table(&[1300, 3300, 4300, 5300], 20.0);
        let (both, worst) = paired(&acc, &gyro);
        assert_eq!(both.fields, 6);
        let gyro_x: Vec<f64> = both.vectors(3).iter().map(|v| v.x).collect();
        assert_eq!(gyro_x, [20.0, 20.0, 21.0, 22.0]);
        assert_eq!(both.vectors(0).iter().map(|v| v.x).collect::<Vec<_>>(), [10.0, 11.0, 12.0, 13.0]);
        assert_eq!(worst, 700);
        assert_eq!(both.timestamps_us.as_deref(), Some(&[1000, 2000, 3000, 4000][..]));
    }

    #[test]
    fn no_gyroscope_records_pair_nothing() {
        let (both, _) = paired(&table(&[1000, 2000], 0.0), &table(&[], 0.0));
        assert_eq!(both.len(), 0);
    }
}
