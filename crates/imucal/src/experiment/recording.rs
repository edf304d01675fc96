//! Recordings: the built-in simulated logs ([`sample`]), a MAVLink recording's IMU stream
//! ([`read_recording`]), and the live capture run over one ([`capture_recording`]), so
//! `calib capture` and the page capture the same points.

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
    /// Points (accelerometer) or samples (magnetometer) kept.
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
    let read = tlog::decode(bytes);
    let recording = recording(&read);
    let mut session = LiveSession::new(if mag { Sensor::Mag } else { Sensor::Acc })?;
    for timed in &read.frames {
        session.push_frame(&timed.frame);
    }
    let status = session.status();
    if status.samples == 0 {
        return Err(ExperimentError::NoImuMessages { frames: recording.stats.good_frames });
    }
    let kept = if mag { status.mag_samples.len() } else { status.points.len() };
    Ok(CaptureSummary { recording, kept, done: status.done, faces: status.faces, log: session.log() })
}

/// The capture's log as the course logger writes it, by the live session's writer
/// ([`crate::capture::write_log`]).
pub fn capture_bytes(summary: &CaptureSummary) -> Result<Vec<u8>, ExperimentError> {
    Ok(crate::capture::write_log(&summary.log)?)
}
