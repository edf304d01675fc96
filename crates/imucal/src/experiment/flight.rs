//! The compass calibrated from a flight log's bytes ([`calibrate_flight_file`]): a ULog or
//! DataFlash log read into its series ([`crate::io::flight`]) and calibrated against the
//! World Magnetic Model ([`crate::inflight::calibrate_flight`]); each sample's calibrated
//! field beside the expected one ([`flight_per_point_csv`]).

use std::fmt::Write;

use crate::inflight::{
    self, angle_difference, magnetic_heading, FlightCalibration, FlightData, FlightError, FlightOptions,
};
use crate::io::dataflash::{self, DataFlashError};
use crate::io::flight::{dataflash_flight, ulog_flight, FlightSeries};
use crate::io::input::LoadError;
use crate::io::ulog::{self, UlogError};

crate::messages! {
    /// Why a file's compass cannot be calibrated in flight.
    #[derive(Debug, Clone, PartialEq)]
    pub enum FlightFileError about File impl Error {
        NotFlightLog => "flight.not_flight_log",
            en: "this is not a flight log (PX4 .ulg or ArduPilot DataFlash .bin): the in-flight calibration needs the attitude a flight log holds; use the norm fit for the course's recordings",
            zh: "这不是飞行日志（PX4 .ulg 或 ArduPilot DataFlash .bin）：在飞校准需要飞行日志中的姿态；课程的记录请使用模长拟合";
        Empty(LoadError),
        Ulog(UlogError),
        DataFlash(DataFlashError),
        Flight(FlightError),
    }
}

/// The flight series of a ULog or DataFlash log's bytes, its magnetometer instance
/// `instance` (default: the first).
pub fn flight_series(bytes: &[u8], instance: Option<u8>) -> Result<FlightSeries, FlightFileError> {
    if bytes.is_empty() {
        return Err(FlightFileError::Empty(LoadError::Empty));
    }
    if ulog::looks_like(bytes) {
        let mut log = ulog::read(bytes)?;
        Ok(ulog_flight(&mut log, instance)?)
    } else if dataflash::looks_like(bytes) {
        let log = dataflash::read(bytes)?;
        Ok(dataflash_flight(&log, instance)?)
    } else {
        Err(FlightFileError::NotFlightLog)
    }
}

/// [`inflight::calibrate_flight`] on a flight log's bytes.
pub fn calibrate_flight_file(
    bytes: &[u8],
    instance: Option<u8>,
    options: &FlightOptions,
) -> Result<(FlightCalibration, FlightData), FlightFileError> {
    let series = flight_series(bytes, instance)?;
    Ok(inflight::calibrate_flight(&series, options)?)
}

/// One row per sample: time (s), the expected field, the proposed fit's calibrated field and
/// the log's own (body frame, gauss), the field error (gauss), the current or throttle, the
/// heading error after and before (degrees).
pub fn flight_per_point_csv(calibration: &FlightCalibration, data: &FlightData) -> String {
    let fit = &calibration.fits[calibration.proposed];
    let after = inflight::calibrated(data, fit);
    let before = inflight::before(data);
    let a = &data.aligned;
    let mut out = String::from(
        "time_s,expected_x,expected_y,expected_z,calibrated_x,calibrated_y,calibrated_z,\
         before_x,before_y,before_z,error_gauss,interference,heading_error_deg,heading_error_before_deg\n",
    );
    let heading = |h: &nalgebra::Vector3<f64>, k: usize| {
        let yaw = a.attitude[k].euler_angles().2;
        angle_difference(magnetic_heading(h, &a.attitude[k], data.declination_rad), yaw).to_degrees()
    };
    for k in 0..a.raw.len() {
        let (e, h, b) = (a.expected[k], after[k], before[k]);
        let u = a.interference.get(k).map_or(String::new(), |u| format!("{u}"));
        let _ = writeln!(
            out,
            "{},{},{},{},{},{},{},{},{},{},{},{},{:.3},{:.3}",
            a.t_s[k],
            e.x,
            e.y,
            e.z,
            h.x,
            h.y,
            h.z,
            b.x,
            b.y,
            b.z,
            (h - e).norm(),
            u,
            heading(&h, k),
            heading(&b, k),
        );
    }
    out
}
