//! Recordings: the built-in simulated logs ([`sample`]), a MAVLink recording's IMU stream
//! ([`read_recording`]), and the live capture run over one ([`capture_recording`],
//! [`capture_session`] for any sensor), so `calib capture` and the page capture the same
//! points.

use serde::Serialize;
use ts_rs::TS;

use crate::capture::{LiveSession, Sensor, StreamChoice, StreamStep};
use crate::experiment::checks;
use crate::experiment::outcome::ExperimentError;
use crate::io::mwlog::{self, Layout, ValueType};
use crate::io::tlog;
use crate::lang::Note;
use crate::mavlink::{Calibration, ImuSample};
use crate::samples::Samples;
use crate::simulate::{self, Truth};

/// A built-in recording with its truth, in the course logger's `.bin` layout.
#[derive(Debug, Clone, Serialize, TS)]
pub struct Sample {
    #[serde(skip)]
    pub bytes: Vec<u8>,
    pub truth: Truth,
}

/// Simulates the accelerometer (`mag = false`) or magnetometer log with seed `seed`.
pub fn sample(mag: bool, seed: u64) -> Result<Sample, ExperimentError> {
    let simulated = if mag {
        simulate::simulate_mag(seed, &simulate::MagSimOptions::default())?
    } else {
        simulate::simulate_acc(seed, &simulate::AccSimOptions::default())?
    };
    let bytes = mwlog::write(Layout::V01, mwlog::UNSET_CLOCK_S, ValueType::Single, &simulated.samples)?;
    Ok(Sample { bytes, truth: simulated.truth })
}

/// A MAVLink recording's frames and IMU samples.
#[derive(Debug, Clone, Serialize, TS)]
pub struct Recording {
    pub kind: tlog::LogKind,
    pub stats: crate::mavlink::DecoderStats,
    pub warnings: Vec<Note>,
    /// The IMU stream used: the message name and whether PX4 had calibrated it.
    pub stream: Option<(&'static str, Calibration)>,
    #[serde(skip)]
    pub imu: Vec<ImuSample>,
}

/// Decodes a `.tlog` or raw MAVLink byte dump and picks its IMU stream by the live
/// session's rule ([`StreamChoice`]: the first IMU message, replaced by HIGHRES_IMU once
/// seen; instance 0), keeping the samples of the stream in use as they arrive.
pub fn read_recording(bytes: &[u8]) -> Recording {
    recording(&tlog::decode(bytes))
}

fn recording(read: &tlog::TlogRead) -> Recording {
    let mut choice = StreamChoice::default();
    let mut imu = Vec::new();
    for timed in &read.frames {
        let message = &timed.frame.message;
        if let Some(sample) = ImuSample::from_message(message) {
            if choice.accept(message.name(), &sample) != StreamStep::Skip {
                imu.push(sample);
            }
        }
    }
    let mut warnings: Vec<Note> = read.warnings.iter().map(|w| Note::of(w)).collect();
    warnings.extend(checks::link(&read.stats));
    Recording { kind: read.kind, stats: read.stats.clone(), warnings, stream: choice.current(), imu }
}

/// What a capture over a recording kept.
#[derive(Debug, Clone, Serialize, TS)]
pub struct CaptureSummary {
    pub recording: Recording,
    pub sensor: Sensor,
    /// Points (accelerometer), samples (magnetometer) or turns (gyroscope) kept.
    pub kept: usize,
    pub done: bool,
    /// Magnetometer: samples per face (+x, −x, +y, −y, +z, −z).
    pub faces: Option<[usize; 6]>,
    #[serde(skip)]
    pub log: Samples,
}

/// Runs the page's live session ([`LiveSession`]) over a recording's frames: the same
/// stream choice, capture machine and log as a live capture of the same bytes.
pub fn capture_recording(bytes: &[u8], mag: bool) -> Result<CaptureSummary, ExperimentError> {
    capture_session(bytes, if mag { Sensor::Mag } else { Sensor::Acc })
}

/// [`capture_recording`] for any sensor: the gyroscope's keeps every reading of both sensors.
pub fn capture_session(bytes: &[u8], sensor: Sensor) -> Result<CaptureSummary, ExperimentError> {
    let read = tlog::decode(bytes);
    let recording = recording(&read);
    let mut session = LiveSession::new(sensor)?;
    for timed in &read.frames {
        session.push_frame(&timed.frame);
    }
    let status = session.status();
    if status.samples == 0 {
        return Err(ExperimentError::NoImuMessages { frames: recording.stats.good_frames });
    }
    let kept = if sensor == Sensor::Acc { status.points.len() } else { status.captured };
    Ok(CaptureSummary { recording, sensor, kept, done: status.done, faces: status.faces, log: session.log() })
}

/// The capture's log as the course logger writes it, by the live session's writer
/// ([`crate::capture::write_log`]); a gyroscope capture as its timed table
/// ([`crate::capture::imu_table`]), which the whole-IMU fit reads.
pub fn capture_bytes(summary: &CaptureSummary) -> Result<Vec<u8>, ExperimentError> {
    if summary.sensor == Sensor::Gyro {
        return Ok(crate::capture::imu_table(&summary.log).into_bytes());
    }
    Ok(crate::capture::write_log(&summary.log)?)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::experiment::{calibrate_imu_tables, GyroRequest};
    use crate::io::input;

    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    #[test]
    fn a_live_gyroscope_capture_is_the_table_the_whole_imu_fit_recovers_the_truth_from() {
        let (tlog, session) = simulate::imu_session_tlog(1);
        let summary = capture_session(&tlog, Sensor::Gyro).unwrap();
        assert_eq!((summary.kept, summary.done), (crate::capture::TURNS_WANTED, true));
        let table = capture_bytes(&summary).unwrap();
        let loaded = input::load(&table).unwrap();
        assert_eq!(loaded.samples.fields, 6);
        assert_eq!(loaded.samples.rate_hz(), Some(100.0));
        // The capture ends with the hold after its twelfth turn (the session has 14).
        let n = loaded.samples.len();
        assert!(n < session.acc.len(), "{n}");
        let request = GyroRequest::default();
        let out = calibrate_imu_tables(&loaded.samples, None, None, &request).unwrap();
        assert!(out.intervals.len() > crate::capture::TURNS_WANTED, "{:?}", out.intervals);
        // The same numbers as the simulated readings themselves (float32 and the table's
        // digits apart), and the truth within 3σ.
        let direct =
            crate::experiment::calibrate_imu(&session.acc[..n], &session.gyro[..n], 100.0, &request).unwrap();
        let (fit, truth) = (&out.gyro, session.gyro_truth.values());
        for (i, name) in fit.param_names.iter().enumerate() {
            let s = fit.sigma[i].unwrap();
            assert!(
                (fit.params[i] - direct.gyro.params[i]).abs() < 0.05 * s,
                "{name}: {} vs {}",
                fit.params[i],
                direct.gyro.params[i]
            );
            assert!((fit.params[i] - truth[i]).abs() < 3.0 * s.max(1e-4), "{name}: {} ± {s}", fit.params[i]);
        }
    }
}
