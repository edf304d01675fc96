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
//! - `calibrate.rs`: a flight log's compass calibrated: the raw field, the place, the
//!   mounting search, the fits side by side, the checks, PX4's and ArduPilot's parameters
//!   ([`calibrate_flight`]).

mod aligned;
mod calibrate;
mod rotation;
pub mod vector;
mod wmm;

pub use aligned::{align, angle_difference, coverage_weights, magnetic_heading, Aligned};
pub use calibrate::{
    before, calibrate_flight, calibrated, param_map, FitParams, FlightCalibration, FlightChecks, FlightData,
    FlightError, FlightNote, FlightOptions, OrientationSearch, MIN_SAMPLES,
};
pub use rotation::Mounting;
pub use wmm::{earth_field, EarthField, Place, WmmError};
