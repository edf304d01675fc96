//! The course's experiments as whole pipelines: bytes in, plain data out. The page
//! (through the wasm adapter) and `calib` both call these, so a number on the page and a
//! number from `calib` for the same input are the same number.
//!
//! - [`calibrate_acc`]: the basic experiment. Feature points (logged rows 4–6, detected in
//!   a stream, or the input as it is), PX4's calibration undone, the model fitted to `g`.
//! - [`compare_g`]: the analysis experiment. The same points with `g = 9.8` and `g = 1`:
//!   K scales by 9.8, b does not change.
//! - [`calibrate_mag`]: the design experiment. Undo, normalise by the mean norm, fit to 1;
//!   the bias in normalised units and in gauss, and PX4's own calibration for comparison.
//! - [`attitude`]: pitch and roll of a slow-rotation recording under a fitted model;
//!   [`compare_attitude`]: the g = 9.8 and g = 1 fits applied to it, and how far apart.
//! - [`calibrate_imu`]: the whole IMU from a recording of still poses and turns: the still
//!   intervals, the accelerometer on them, the gyroscope between them (imu_tk's procedure).
//! - `calibrate_flight_file` (with `logs`): the compass of a flight log calibrated against
//!   the World Magnetic Model ([`crate::inflight`]).
//! - [`capture_recording`]: the live capture ([`crate::capture::LiveSession`]) run over a
//!   recorded `.tlog`, so `calib capture` and the page capture the same points.
//!
//! A log whose samples are all zero, or one repeated vector, is refused before anything is
//! fitted ([`signal_problem`]); [`inspect_loaded`] reports the same as a warning.
//!
//! # Files
//! `request.rs` ([`Request`]), `fields.rs` ([`FieldChoice`]: which fields are fitted, from
//! their roles or the request), `outcome.rs` ([`Outcome`], [`ExperimentError`], the steps
//! every experiment shares), `checks.rs` (the sanity checks behind the verdicts: units,
//! noise, offsets, repeated poses, the link), `acc.rs`, `mag.rs`, `compare.rs` (g
//! comparison and attitude), `inspect.rs`, `recording.rs` (built-in samples, MAVLink
//! recordings, capture over one), `file.rs` (the experiments on a loaded file, with its
//! notes), `gyro_checks.rs` (the rates' unit, saturation, turns too fast), `gyro.rs` (the whole
//! IMU), `imu.rs` (its noise, series and built-in session for the page), `flight.rs` (the
//! compass in flight). Each file uses only
//! those listed before it.

mod acc;
mod board;
mod checks;
mod compare;
mod fields;
mod file;
#[cfg(feature = "logs")]
mod flight;
mod gyro;
mod gyro_checks;
mod imu;
mod inspect;
mod mag;
mod outcome;
mod recording;
mod request;

pub use acc::calibrate_acc;
pub use compare::{
    attitude, attitude_of_record, compare_attitude, compare_g, AttitudeComparison, AttitudeSeries, Comparison,
};
pub use fields::FieldChoice;
pub use file::{calibrate_acc_file, calibrate_mag_file, compare_g_file};
#[cfg(feature = "logs")]
pub use flight::{
    calibrate_flight_file, flight_figures, flight_per_point_csv, flight_series, FlightFigures,
    FlightFileError,
};
pub use gyro::{calibrate_imu, calibrate_imu_tables, GyroOutcome, GyroRequest};
pub(crate) use gyro::{calibrate_imu_tables_with, Directions};
pub use gyro_checks::ImuNote;
pub use imu::{imu_noise, imu_sample, imu_series, ImuError, ImuSample, ImuSeries, ImuTruth};
pub use inspect::{decimate, inspect_loaded, inspect_with, Decimated, Inspection};
pub use mag::calibrate_mag;
pub use outcome::{per_point_csv, signal_problem, ExperimentError, Outcome, PerPoint, TruthComparison};
pub use recording::{
    capture_bytes, capture_recording, capture_session, read_recording, sample, CaptureSummary, Recording,
    Sample,
};
pub use request::{JacobianChoice, KnownAnswer, PointSource, Request};

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests;
