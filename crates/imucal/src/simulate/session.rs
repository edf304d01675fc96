//! A simulated capture session: what the autopilot sends while the board is moved through
//! the course's poses, as a QGroundControl `.tlog`.

use nalgebra::Vector3;

use crate::mavlink::{Encoder, Heartbeat, HighresImu, Message};
use crate::simulate::acc::{simulate_acc, AccSimOptions};
use crate::simulate::mag::{simulate_mag, MagSimOptions};
use crate::simulate::truth::{SimulateError, Truth};

/// The autopilot's side of a simulated capture session: a QGroundControl `.tlog` of
/// HIGHRES_IMU at 250 Hz (PX4-calibrated, as PX4 streams it), with a HEARTBEAT each second,
/// while the board is moved through the course's 10 poses (`mag = false`) or turned on each
/// of its 6 faces (`mag = true`). It drives `calib capture` and the page's serial stand-in.
pub fn session_tlog(seed: u64, mag: bool) -> Result<(Vec<u8>, Truth), SimulateError> {
    let zero = Vector3::zeros();
    let (readings, truth): (Vec<[Vector3<f64>; 3]>, Truth) = if mag {
        let simulated = simulate_mag(seed, &MagSimOptions::default())?;
        (simulated.stream.iter().map(|(a, m)| [*a, zero, *m]).collect(), simulated.truth)
    } else {
        let simulated = simulate_acc(seed, &AccSimOptions::default())?;
        let acc = simulated.samples.vectors(0);
        (acc.iter().zip(&simulated.gyro).map(|(a, w)| [*a, *w, zero]).collect(), simulated.truth)
    };
    let mut autopilot = Encoder { seq: 0, sysid: 1, compid: 1 };
    // 2026-01-01T00:00:00Z, in µs: tlog stamps are Unix time.
    let start_us: u64 = 1_767_225_600_000_000;
    let period_us = 4_000;
    let mut out = Vec::with_capacity(readings.len() * 64);
    for (k, [a, w, m]) in readings.iter().enumerate() {
        let t = start_us + k as u64 * period_us;
        if k % 250 == 0 {
            out.extend_from_slice(&t.to_be_bytes());
            out.extend(autopilot.encode(&Message::Heartbeat(Heartbeat::px4_quadrotor())));
        }
        let imu = HighresImu {
            time_usec: k as u64 * period_us,
            xacc: a.x as f32,
            yacc: a.y as f32,
            zacc: a.z as f32,
            xgyro: w.x as f32,
            ygyro: w.y as f32,
            zgyro: w.z as f32,
            xmag: m.x as f32,
            ymag: m.y as f32,
            zmag: m.z as f32,
            fields_updated: if mag { 0x1ff } else { 0x3f },
            ..HighresImu::default()
        };
        out.extend_from_slice(&t.to_be_bytes());
        out.extend(autopilot.encode(&Message::HighresImu(imu)));
    }
    Ok((out, truth))
}
