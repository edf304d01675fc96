//! Which IMU stream a capture uses.
//!
//! Stream choice ([`StreamChoice`], the one rule for the page, `calib capture` and
//! `calib info`): the first IMU message seen fixes the stream, except that HIGHRES_IMU,
//! once seen, replaces any other (on PX4 it is fully calibrated and the highest rate).
//! Only instance 0 is used.

use crate::mavlink::{Calibration, ImuSample};

/// What [`StreamChoice::accept`] did with a sample.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StreamStep {
    /// Not the stream in use (another message, or instance ≠ 0): ignore it.
    Skip,
    /// A sample of the stream in use.
    Same,
    /// The first sample of a new stream (the first IMU message, or HIGHRES_IMU replacing
    /// another): use it.
    Switched,
}

/// The IMU stream in use and the rule that picks it (module docs).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct StreamChoice {
    current: Option<(&'static str, Calibration)>,
}

impl StreamChoice {
    /// Decides on the IMU sample `sample` of the message `name`.
    pub fn accept(&mut self, name: &'static str, sample: &ImuSample) -> StreamStep {
        if sample.instance != 0 {
            return StreamStep::Skip;
        }
        match self.current {
            Some((current, _)) if current == name => StreamStep::Same,
            Some(_) if name != "HIGHRES_IMU" => StreamStep::Skip,
            _ => {
                self.current = Some((name, sample.calibrated));
                StreamStep::Switched
            }
        }
    }

    /// The stream in use: its message name and what the autopilot applied to it.
    pub fn current(&self) -> Option<(&'static str, Calibration)> {
        self.current
    }
}
