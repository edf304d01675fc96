//! The compass calibrated from a flight : the field a magnetometer should
//! have measured at each sample, from where and when the log was recorded.
//!
//! - `wmm.rs`: the Earth's field at a place and date ([`earth_field`]), NOAA's World
//!   Magnetic Model (WMM2025, and WMM2020 before 2025) through the `world_magnetic_model`
//!   crate, in gauss, north-east-down, with the model's own uncertainty.
//! - `rotation.rs`: the mounting rotations of PX4 and ArduPilot ([`Mounting`]).
//! - `aligned.rs`: each sample beside the expected field, the attitude coverage's weights
//!   ([`align`]).
//! - `vector.rs`: the vector fit's model, cost and stages ([`vector::fit`]).
//! - `calibrate.rs`: a flight log's compass calibrated: the fits side by side and the
//!   proposal ([`calibrate_flight`]), from `source.rs` (the raw field, the place, the
//!   interference series, the options), `notes.rs` (its messages), `orientation.rs` (the mounting search), `checks.rs` (the verdict's
//!   numbers) and `outputs.rs` (PX4's and ArduPilot's parameters).

mod aligned;
mod calibrate;
mod checks;
mod notes;
mod orientation;
mod outputs;
mod rotation;
mod source;
pub mod vector;
mod wmm;

pub use aligned::{align, angle_difference, coverage_weights, magnetic_heading, Aligned};
pub use calibrate::{calibrate_flight, FlightCalibration, MIN_SAMPLES};
pub use checks::{before, calibrated, FlightChecks, FlightData, MIN_COVERAGE};
pub use notes::{FlightError, FlightNote};
pub use orientation::OrientationSearch;
pub use outputs::{param_map, FitParams};
pub use rotation::Mounting;
pub use source::FlightOptions;
pub use wmm::{earth_field, EarthField, Place, WmmError};
