//! The compass calibrated from a flight (in progress): the field a magnetometer should
//! have measured at each sample, from where and when the log was recorded.
//!
//! - `wmm.rs`: the Earth's field at a place and date ([`earth_field`]), NOAA's World
//!   Magnetic Model (WMM2025, and WMM2020 before 2025) through the `world_magnetic_model`
//!   crate, in gauss, north-east-down, with the model's own uncertainty.

mod wmm;

pub use wmm::{earth_field, EarthField, Place, WmmError};
