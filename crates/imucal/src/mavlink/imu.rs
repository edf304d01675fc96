//! One IMU reading in SI-style units from any of the IMU messages, with a flag saying how
//! much of PX4's calibration it already carries.
//!
//! | message | units on the wire | PX4 source | [`Calibration`] |
//! |---|---|---|---|
//! | HIGHRES_IMU | m/s², rad/s, gauss | `vehicle_imu` / `vehicle_magnetometer` (calibrated, body frame) | `Calibrated` |
//! | SCALED_IMU, 2, 3 | mG, mrad/s, mgauss | acc/gyro `vehicle_imu` (calibrated); mag `sensor_mag` (driver output) | `MagUncalibrated` |
//! | RAW_IMU | raw sensor counts | — | `RawCounts` |
//!
//! PX4's `SCALED_IMU*` streams (`src/modules/mavlink/streams/SCALED_IMU*.hpp`) scale the
//! calibrated accelerometer and gyro but copy the magnetometer from `sensor_mag`, the
//! driver's output before PX4's offsets, scales and board rotation: that is the stream to
//! record for a magnetometer calibration, and the one whose accelerometer needs
//! `px4::undo_*` first. mG is converted with standard gravity, 1 mG = 9.80665 / 1000 m/s²
//! (PX4's `CONSTANTS_ONE_G`). RAW_IMU carries the sensors' raw values; the XML leaves their
//! scale to the sensor, so the numbers are passed through unconverted.

use nalgebra::Vector3;
use serde::Serialize;
use ts_rs::TS;

use super::messages::{HighresImu, Message, RawImu, ScaledImu};

/// Standard gravity, m/s² per G.
pub const STANDARD_GRAVITY: f64 = 9.80665;

/// How far a sample is already calibrated.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, TS)]
#[serde(rename_all = "snake_case")]
pub enum Calibration {
    /// All three sensors calibrated by the autopilot (HIGHRES_IMU on PX4).
    Calibrated,
    /// Accelerometer and gyro calibrated, magnetometer the uncalibrated driver output
    /// (SCALED_IMU* on PX4).
    MagUncalibrated,
    /// Raw sensor counts, no units (RAW_IMU).
    RawCounts,
}

/// One IMU reading.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, TS)]
pub struct ImuSample {
    /// Time from the message, µs (ms × 1000 for SCALED_IMU*).
    pub time_us: u64,
    /// Sensor instance: `id` of HIGHRES_IMU / RAW_IMU, 0/1/2 for SCALED_IMU/2/3.
    pub instance: u8,
    /// Accelerometer, m/s² (raw counts for RAW_IMU).
    #[ts(as = "[f64; 3]")]
    pub acc: Vector3<f64>,
    /// Gyro, rad/s (raw counts for RAW_IMU).
    #[ts(as = "[f64; 3]")]
    pub gyro: Vector3<f64>,
    /// Magnetometer, gauss (raw counts for RAW_IMU).
    #[ts(as = "[f64; 3]")]
    pub mag: Vector3<f64>,
    /// What the autopilot already applied.
    pub calibrated: Calibration,
}

impl ImuSample {
    /// The sample in an IMU message, `None` for other messages.
    pub fn from_message(message: &Message) -> Option<ImuSample> {
        match message {
            Message::HighresImu(m) => Some(Self::from_highres(m)),
            Message::ScaledImu(m) => Some(Self::from_scaled(m, 0)),
            Message::ScaledImu2(m) => Some(Self::from_scaled(m, 1)),
            Message::ScaledImu3(m) => Some(Self::from_scaled(m, 2)),
            Message::RawImu(m) => Some(Self::from_raw(m)),
            _ => None,
        }
    }

    fn from_highres(m: &HighresImu) -> Self {
        let v = |x: f32, y: f32, z: f32| Vector3::new(f64::from(x), f64::from(y), f64::from(z));
        ImuSample {
            time_us: m.time_usec,
            instance: m.id,
            acc: v(m.xacc, m.yacc, m.zacc),
            gyro: v(m.xgyro, m.ygyro, m.zgyro),
            mag: v(m.xmag, m.ymag, m.zmag),
            calibrated: Calibration::Calibrated,
        }
    }

    fn from_scaled(m: &ScaledImu, instance: u8) -> Self {
        let milli = |x: i16, y: i16, z: i16| Vector3::new(f64::from(x), f64::from(y), f64::from(z)) / 1000.0;
        ImuSample {
            time_us: u64::from(m.time_boot_ms) * 1000,
            instance,
            acc: milli(m.xacc, m.yacc, m.zacc) * STANDARD_GRAVITY,
            gyro: milli(m.xgyro, m.ygyro, m.zgyro),
            mag: milli(m.xmag, m.ymag, m.zmag),
            calibrated: Calibration::MagUncalibrated,
        }
    }

    fn from_raw(m: &RawImu) -> Self {
        let v = |x: i16, y: i16, z: i16| Vector3::new(f64::from(x), f64::from(y), f64::from(z));
        ImuSample {
            time_us: m.time_usec,
            instance: m.id,
            acc: v(m.xacc, m.yacc, m.zacc),
            gyro: v(m.xgyro, m.ygyro, m.zgyro),
            mag: v(m.xmag, m.ymag, m.zmag),
            calibrated: Calibration::RawCounts,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mavlink::messages::Heartbeat;

    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    #[test]
    fn one_g_in_milli_g_is_standard_gravity() {
        let m = ScaledImu {
            time_boot_ms: 1234,
            xacc: 0,
            yacc: -1000,
            zacc: 1000,
            xgyro: 500,
            ygyro: 0,
            zgyro: -250,
            xmag: 210,
            ymag: -50,
            zmag: 400,
            temperature: 0,
        };
        let s = ImuSample::from_message(&Message::ScaledImu3(m)).expect("IMU message");
        assert_eq!(s.time_us, 1_234_000);
        assert_eq!(s.instance, 2);
        assert_eq!(s.acc, Vector3::new(0.0, -9.80665, 9.80665));
        assert_eq!(s.gyro, Vector3::new(0.5, 0.0, -0.25));
        assert!((s.mag - Vector3::new(0.21, -0.05, 0.4)).norm() < 1e-15);
        assert_eq!(s.calibrated, Calibration::MagUncalibrated);
        assert!(ImuSample::from_message(&Message::Heartbeat(Heartbeat::ground_station())).is_none());
    }
}
