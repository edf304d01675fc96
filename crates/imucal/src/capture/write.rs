//! The capture's `.bin` is written by one function, [`write_log`]: float32 `MWLOGV01` with
//! the board's unset clock of the course's files ([`crate::io::mwlog::UNSET_CLOCK_S`]),
//! so the page's download and `calib capture` of the same bytes are the same file. A
//! gyroscope capture is also a timed table ([`imu_table`]): the `.bin` carries no times.

use std::fmt::Write as _;

use crate::io::mwlog::{self, Layout, MwlogError, ValueType};
use crate::samples::Samples;

/// A capture's log as the course logger writes it: float32 `MWLOGV01` with the board's
/// unset clock. The one writer of the page's live capture and `calib capture`.
pub fn write_log(log: &Samples) -> Result<Vec<u8>, MwlogError> {
    mwlog::write(Layout::V01, mwlog::UNSET_CLOCK_S, ValueType::Single, log)
}

/// A whole-IMU recording (accelerometer in fields 1–3, gyroscope in 4–6, with times) as the
/// table the whole-IMU fit reads: `time,ax,ay,az,gx,gy,gz`, time in seconds from the first
/// record. Readings arrive as float32, so 7 significant digits keep them.
pub fn imu_table(log: &Samples) -> String {
    let mut out = String::with_capacity(log.len() * 80);
    out.push_str("time,ax,ay,az,gx,gy,gz\n");
    let times = log.timestamps_us.as_deref().unwrap_or_default();
    let t0 = times.first().copied().unwrap_or(0);
    for (k, r) in log.records().enumerate().filter(|(_, r)| r.len() >= 6) {
        let t = times.get(k).map_or(k as f64, |t| t.saturating_sub(t0) as f64 * 1e-6);
        let _ =
            writeln!(out, "{t:.6},{:.5},{:.5},{:.5},{:.7},{:.7},{:.7}", r[0], r[1], r[2], r[3], r[4], r[5]);
    }
    out
}
