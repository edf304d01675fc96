//! A simulated capture session: what the autopilot sends while the board is moved through
//! the course's poses, as a QGroundControl `.tlog`, with the parameters it answers a ground
//! station's PARAM_REQUEST_LIST with, so that the recording carries the CAL_* values that
//! were applied to its IMU stream.

use nalgebra::Vector3;

use crate::mavlink::param::{encode_value, MAV_PROTOCOL_CAPABILITY_PARAM_ENCODE_BYTEWISE};
use crate::mavlink::{
    AutopilotVersion, Encoder, Heartbeat, HighresImu, Message, ParamEncoding, ParamId, ParamType, ParamValue,
};
use crate::px4::{AccCal, MagCal};
use crate::simulate::acc::{simulate_acc, AccSimOptions};
use crate::simulate::imu::{simulate_imu, ImuSession, ImuSimOptions};
use crate::simulate::mag::{simulate_mag, MagSimOptions};
use crate::simulate::rng::Rng;
use crate::simulate::truth::Px4Cal;
use crate::simulate::truth::{SimulateError, Truth};

/// The simulated board's parameters, sorted by name as PX4 lists them: the CAL_ACC0_* and
/// CAL_MAG0_* it applied (the truth's `cal` for the simulated sensor, PX4's defaults for the
/// other), their IDs and CAL_MAG0_ROT (−1, the internal magnetometer), SENS_BOARD_ROT (0)
/// and SYS_AUTOSTART; with their MAV_PARAM_TYPE.
pub fn board_params(truth: &Truth) -> Vec<(String, f64, ParamType)> {
    let (acc, mag) = match truth.cal {
        Px4Cal::Acc(c) => (c, MagCal::default()),
        Px4Cal::Mag(c) => (AccCal::default(), c),
    };
    let mut params: Vec<(String, f64, ParamType)> = acc
        .to_params(0)
        .into_iter()
        .chain(mag.to_params(0))
        .map(|(name, value)| (name, value, ParamType::Real32))
        .collect();
    for (name, value) in [
        ("CAL_ACC0_ID", 1_310_988.0),
        ("CAL_MAG0_ID", 396_825.0),
        ("CAL_MAG0_ROT", -1.0),
        ("SENS_BOARD_ROT", 0.0),
        ("SYS_AUTOSTART", 4001.0),
    ] {
        params.push((name.to_string(), value, ParamType::Int32));
    }
    params.sort_by(|a, b| a.0.cmp(&b.0));
    params
}

/// The board's PARAM_VALUE replies to PARAM_REQUEST_LIST, byte-wise as PX4 sends them: in
/// a shuffled order, one of them twice, as a real link delivers them (seeded by `seed`).
pub(super) fn param_replies(truth: &Truth, seed: u64) -> Vec<Message> {
    let params = board_params(truth);
    let count = params.len() as u16;
    let mut replies: Vec<Message> = params
        .iter()
        .enumerate()
        .filter_map(|(index, (name, value, t))| {
            Some(Message::ParamValue(ParamValue {
                param_value: encode_value(*value, *t, ParamEncoding::Bytewise).ok()?,
                param_count: count,
                param_index: index as u16,
                param_id: ParamId::new(name)?,
                param_type: t.code(),
            }))
        })
        .collect();
    // Its own generator, so that the IMU stream's noise is the same as without parameters.
    let mut rng = Rng::new(seed ^ 0x5041_5241_4D53);
    for i in (1..replies.len()).rev() {
        replies.swap(i, (rng.next_u64() % (i as u64 + 1)) as usize);
    }
    if let Some(again) = replies.get(replies.len() / 2).copied() {
        replies.push(again);
    }
    replies
}

/// AUTOPILOT_VERSION of a PX4 board (v1.15.4 on a Pixhawk): its capabilities say that
/// parameter values are encoded byte-wise.
pub(super) fn autopilot_version() -> AutopilotVersion {
    AutopilotVersion {
        // MISSION_FLOAT, MISSION_INT, COMMAND_INT, PARAM_ENCODE_BYTEWISE, FTP, …
        capabilities: 1 | 4 | 8 | MAV_PROTOCOL_CAPABILITY_PARAM_ENCODE_BYTEWISE | 32 | 64 | 128 | 256 | 1024,
        uid: 0x3338_3131_3533_5104,
        flight_sw_version: 0x010F_04FF,
        middleware_sw_version: 0x010F_04FF,
        os_sw_version: 0x0B02_00FF,
        board_version: 0x0011_0000,
        vendor_id: 0x26AC,
        product_id: 0x0011,
        flight_custom_version: *b"imucal\0\0",
        middleware_custom_version: [0; 8],
        os_custom_version: [0; 8],
        uid2: [0; 18],
    }
}

/// One sample of a session: accelerometer, gyroscope, magnetometer.
pub(super) type Reading = [Vector3<f64>; 3];

/// The session's readings at 250 Hz, `[acc, gyro, mag]` as PX4 streams them (calibrated
/// with the truth's `cal`), and the truth.
pub(super) fn readings(seed: u64, mag: bool) -> Result<(Vec<Reading>, Truth), SimulateError> {
    let zero = Vector3::zeros();
    Ok(if mag {
        let simulated = simulate_mag(seed, &MagSimOptions::default())?;
        (simulated.stream.iter().map(|(a, m)| [*a, zero, *m]).collect(), simulated.truth)
    } else {
        let simulated = simulate_acc(seed, &AccSimOptions::default())?;
        let acc = simulated.samples.vectors(0);
        (acc.iter().zip(&simulated.gyro).map(|(a, w)| [*a, *w, zero]).collect(), simulated.truth)
    })
}

/// One reading as PX4 streams it: HIGHRES_IMU in float32, the magnetometer's fields marked
/// updated only in a magnetometer session.
pub(super) fn highres_imu(
    time_usec: u64,
    a: &Vector3<f64>,
    w: &Vector3<f64>,
    m: &Vector3<f64>,
    mag: bool,
) -> HighresImu {
    HighresImu {
        time_usec,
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
    }
}

/// The autopilot's side of a simulated capture session: a QGroundControl `.tlog` of
/// HIGHRES_IMU at 250 Hz (PX4-calibrated, as PX4 streams it), with a HEARTBEAT each second,
/// while the board is moved through the course's 10 poses (`mag = false`) or turned on each
/// of its 6 faces (`mag = true`). After the first HEARTBEAT come AUTOPILOT_VERSION and the
/// board's parameters ([`board_params`], PARAM_VALUE in a shuffled order, one twice), so
/// the recording carries the CAL_* values PX4 applied. It drives `calib capture` and the
/// page's serial stand-in.
pub fn session_tlog(seed: u64, mag: bool) -> Result<(Vec<u8>, Truth), SimulateError> {
    let (readings, truth) = readings(seed, mag)?;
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
        if k == 0 {
            let board = std::iter::once(Message::AutopilotVersion(autopilot_version()))
                .chain(param_replies(&truth, seed));
            for message in board {
                out.extend_from_slice(&t.to_be_bytes());
                out.extend(autopilot.encode(&message));
            }
        }
        let imu = highres_imu(k as u64 * period_us, a, w, m, mag);
        out.extend_from_slice(&t.to_be_bytes());
        out.extend(autopilot.encode(&Message::HighresImu(imu)));
    }
    Ok((out, truth))
}

/// The autopilot's side of a whole-IMU session ([`simulate_imu`] of `seed`, its defaults): a
/// QGroundControl `.tlog` of HIGHRES_IMU at the session's rate with a HEARTBEAT each second,
/// while the board is held still, then turned between holds. It drives the live capture's
/// gyroscope mode in the tests (`calib simulate gyro`).
pub fn imu_session_tlog(seed: u64) -> (Vec<u8>, ImuSession) {
    let session = simulate_imu(seed, &ImuSimOptions::default());
    let mut autopilot = Encoder { seq: 0, sysid: 1, compid: 1 };
    // 2026-01-01T00:00:00Z, in µs, as session_tlog's.
    let start_us: u64 = 1_767_225_600_000_000;
    let period_us = (1e6 / session.rate_hz).round() as u64;
    let per_second = session.rate_hz.round().max(1.0) as usize;
    let mut out = Vec::with_capacity(session.acc.len() * 90);
    let zero = Vector3::zeros();
    for (k, (a, w)) in session.acc.iter().zip(&session.gyro).enumerate() {
        let t = start_us + k as u64 * period_us;
        if k % per_second == 0 {
            out.extend_from_slice(&t.to_be_bytes());
            out.extend(autopilot.encode(&Message::Heartbeat(Heartbeat::px4_quadrotor())));
        }
        out.extend_from_slice(&t.to_be_bytes());
        out.extend(autopilot.encode(&Message::HighresImu(highres_imu(
            k as u64 * period_us,
            a,
            w,
            &zero,
            false,
        ))));
    }
    (out, session)
}
