//! The compass calibrated from a flight log's bytes ([`calibrate_flight_file`]): a ULog or
//! DataFlash log read into its series ([`crate::io::flight`]) and calibrated against the
//! World Magnetic Model ([`crate::inflight::calibrate_flight`]); each sample's calibrated
//! field beside the expected one ([`flight_per_point_csv`]).

use std::fmt::Write;

use serde::Serialize;
use ts_rs::TS;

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

/// What the flight's figures show, per sample (at most `max` samples, evenly spaced): the
/// field error's norm (milligauss) and the heading error (degrees) with the log's own
/// calibration and with the proposed fit, the interference series, the field's strength
/// (gauss) before and after, and the expected field's direction in the body frame (azimuth
/// and elevation, degrees: the attitude coverage).
#[derive(Debug, Clone, Default, PartialEq, Serialize, TS)]
pub struct FlightFigures {
    pub t_s: Vec<f64>,
    pub error_before_mgauss: Vec<f64>,
    pub error_after_mgauss: Vec<f64>,
    pub heading_before_deg: Vec<f64>,
    pub heading_after_deg: Vec<f64>,
    /// Empty without an interference series.
    pub interference: Vec<f64>,
    pub strength_before_gauss: Vec<f64>,
    pub strength_after_gauss: Vec<f64>,
    pub azimuth_deg: Vec<f64>,
    pub elevation_deg: Vec<f64>,
}

/// The figures' data ([`FlightFigures`]).
pub fn flight_figures(calibration: &FlightCalibration, data: &FlightData, max: usize) -> FlightFigures {
    let a = &data.aligned;
    let n = a.raw.len();
    let step = n.div_ceil(max.max(1)).max(1);
    let kept: Vec<usize> = (0..n).step_by(step).collect();
    let after = inflight::calibrated(data, &calibration.fits[calibration.proposed]);
    let before = inflight::before(data);
    let heading = |h: &nalgebra::Vector3<f64>, k: usize| {
        let yaw = a.attitude[k].euler_angles().2;
        angle_difference(magnetic_heading(h, &a.attitude[k], data.declination_rad), yaw).to_degrees()
    };
    let mut f = FlightFigures::default();
    for &k in &kept {
        let e = a.expected[k];
        f.t_s.push(a.t_s[k]);
        f.error_before_mgauss.push(1000.0 * (before[k] - e).norm());
        f.error_after_mgauss.push(1000.0 * (after[k] - e).norm());
        f.heading_before_deg.push(heading(&before[k], k));
        f.heading_after_deg.push(heading(&after[k], k));
        f.interference.extend(a.interference.get(k));
        f.strength_before_gauss.push(before[k].norm());
        f.strength_after_gauss.push(after[k].norm());
        f.azimuth_deg.push(e.y.atan2(e.x).to_degrees());
        f.elevation_deg.push((-e.z / e.norm()).asin().to_degrees());
    }
    f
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
