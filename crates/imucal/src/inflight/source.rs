//! What a flight log gives the calibration ([module docs](super::calibrate), steps 1–2): the
//! raw field in the sensor frame with the configured mounting and the log's own calibration,
//! the place and date, and the interference series.

use nalgebra::{Matrix3, Vector3};
use world_magnetic_model::time::OffsetDateTime;

use crate::inflight::notes::{FlightError, FlightNote};
use crate::inflight::rotation::Mounting;
use crate::inflight::wmm::Place;
use crate::io::flight::{Autopilot, FlightSeries, Series};
use crate::lang::Note;
use crate::px4::MagCal;

/// How to run [`calibrate_flight`].
#[derive(Debug, Clone, Default, PartialEq)]
pub struct FlightOptions {
    /// Where and when, instead of the log's GPS.
    pub place: Option<Place>,
    /// Keep the configured mounting even when the data say otherwise.
    pub keep_orientation: bool,
    /// Do not fit the current or throttle term.
    pub no_interference: bool,
}

/// ArduPilot's suffix of instance `n` (`""`, `"2"`, `"3"`).
pub(super) fn ardupilot_suffix(n: u8) -> String {
    if n == 0 {
        String::new()
    } else {
        (u16::from(n) + 1).to_string()
    }
}

/// The raw samples (sensor frame), the configured mounting, its id, whether it is an
/// internal magnetometer's, and the log's calibration ([the steps](super::calibrate), step 1).
#[allow(clippy::type_complexity)]
pub(super) fn raw_field(
    series: &FlightSeries,
    notes: &mut Vec<Note>,
) -> Result<(Vec<Vector3<f64>>, Mounting, bool, (Matrix3<f64>, Vector3<f64>)), FlightError> {
    let p = &series.parameters;
    let mag = &series.mag;
    let logged = mag.samples.vectors(0);
    let get = |name: &str| p.get(name).copied();
    match series.autopilot {
        Autopilot::Px4 => {
            let n = mag.calibration_instance.unwrap_or(mag.instance);
            let rot = get(&format!("CAL_MAG{n}_ROT")).unwrap_or(-1.0);
            let internal = rot < 0.0;
            let id = if internal { get("SENS_BOARD_ROT").unwrap_or(0.0) } else { rot };
            let mounting = Mounting::of(Autopilot::Px4, id as u8)
                .unwrap_or(Mounting::of(Autopilot::Px4, 0).expect("id 0"));
            let r0 = mounting.matrix();
            let (cal, raw) = if mag.calibrated {
                let cal = MagCal::from_params(&mag.calibration, 0).unwrap_or_default();
                let s_inv = cal.matrix().try_inverse().ok_or(FlightError::BadCalibration)?;
                let off = Vector3::from(cal.off);
                if get("CAL_MAG_COMP_TYP").is_some_and(|t| t != 0.0) {
                    notes.push(Note::of(&FlightNote::PowerNotUndone));
                }
                (cal, logged.iter().map(|v| s_inv * (r0.transpose() * v) + off).collect())
            } else {
                (MagCal::from_params(p, n).unwrap_or_default(), logged)
            };
            Ok((raw, mounting, internal, (cal.matrix(), Vector3::from(cal.off))))
        }
        Autopilot::ArduPilot => {
            let s = ardupilot_suffix(mag.instance);
            let external_name =
                if s.is_empty() { "COMPASS_EXTERNAL".to_string() } else { format!("COMPASS_EXTERN{s}") };
            let internal = get(&external_name).is_none_or(|v| v == 0.0);
            let id = if internal { 0.0 } else { get(&format!("COMPASS_ORIENT{s}")).unwrap_or(0.0) };
            let mounting = Mounting::of(Autopilot::ArduPilot, id as u8)
                .unwrap_or(Mounting::of(Autopilot::ArduPilot, 0).expect("id 0"));
            let r0 = mounting.matrix();
            let cal = MagCal::from_params(&mag.calibration, 0).unwrap_or_default();
            let m0 = cal.matrix();
            let m_inv = m0.try_inverse().ok_or(FlightError::BadCalibration)?;
            let off = Vector3::from(cal.off);
            let raw = logged.iter().map(|v| r0.transpose() * (m_inv * v + off)).collect();
            // M₀ (R₀ m − OFF) = R₀ (R₀ᵀ M₀ R₀) (m − R₀ᵀ OFF).
            Ok((raw, mounting, internal, (r0.transpose() * m0 * r0, r0.transpose() * off)))
        }
    }
}

/// The place: the given one, else the median fix and the first fix's date.
pub(super) fn place_of(
    series: &FlightSeries,
    options: &FlightOptions,
) -> Result<(Place, &'static str), FlightError> {
    if let Some(p) = options.place {
        return Ok((p, "given"));
    }
    let dated = series.fixes.iter().find_map(|f| f.utc_us).ok_or(FlightError::NoFix)?;
    let median = |f: fn(&crate::io::flight::Fix) -> f64| {
        let mut v: Vec<f64> = series.fixes.iter().map(f).filter(|x| x.is_finite()).collect();
        v.sort_by(f64::total_cmp);
        v.get(v.len() / 2).copied().unwrap_or(f64::NAN)
    };
    let date = i64::try_from(dated / 1_000_000)
        .ok()
        .and_then(|s| OffsetDateTime::from_unix_timestamp(s).ok())
        .ok_or(FlightError::NoFix)?;
    let (year, month, day) = (u16::try_from(date.year()).unwrap_or(0), u8::from(date.month()), date.day());
    let place = Place {
        latitude_deg: median(|f| f.latitude_deg),
        longitude_deg: median(|f| f.longitude_deg),
        height_m: median(|f| f.height_m),
        year,
        month,
        day,
    };
    Ok((place, "gps"))
}

/// The interference series: the current when it is ever non-zero, else the throttle.
pub(super) fn interference_of<'a>(
    series: &'a FlightSeries,
    options: &FlightOptions,
) -> Option<(&'a Series, &'static str)> {
    let used = |s: &Series| s.values.iter().any(|v| v.is_finite() && *v != 0.0);
    if options.no_interference {
        None
    } else if used(&series.current) {
        Some((&series.current, "A"))
    } else if used(&series.throttle) {
        Some((&series.throttle, "throttle"))
    } else {
        None
    }
}
