//! A flight log's compass calibrated against the World Magnetic Model ([`calibrate_flight`]).
//!
//! 1. **The raw field, sensor frame.** PX4's `sensor_mag` is raw; `vehicle_magnetometer` is
//!    `R₀ S (m − OFF)` (`Correct()`), undone as `m = S⁻¹ R₀ᵀ v + OFF` with the log's
//!    `CAL_MAGn_*` and `R₀` = `CAL_MAGn_ROT` (or `SENS_BOARD_ROT` when it is −1, an
//!    internal magnetometer). ArduPilot's `MAG` is `M (R₀ m + OFS)` after its motor offsets
//!    are taken off ([`crate::io::flight`]), undone as `m = R₀ᵀ (M⁻¹ v − OFS)` with `R₀` =
//!    `COMPASS_ORIENTn` for an external compass (I for an internal one, which follows the
//!    board). What the log's own calibration gave, `R₀ S₀ (m − o₀)`, is the "before".
//! 2. **The expected field**: WMM at the median GPS fix and the first fix's UTC date (or the
//!    place given), turned into the body frame by the attitude ([`super::align`]).
//! 3. **The mounting**: the offsets and one scale fitted under every rotation of the
//!    autopilot's table; the best is used when it beats the next by ArduPilot's margins
//!    (4× among all rotations, 2× among the right-angle ones), else the configured one.
//! 4. **The fits**: four stages ([`Stage`]), each without and with the current (or
//!    throttle) term, every one started from the simpler one before it. The proposed fit is
//!    the one with the fewest parameters, among those that determine every parameter, whose
//!    RMS is within 10 % of the best RMS.
//! 5. **Checks**: the field's strength against WMM (ArduPilot's `BAD_RADIUS` limits, ×1.5),
//!    the inclination of the calibrated field against WMM's, the heading against the log's
//!    own yaw before and after, the coverage, and how the field error follows the current.

use nalgebra::Vector3;
use serde::Serialize;
use ts_rs::TS;

use crate::fit::{Level, Verdict};
use crate::inflight::aligned::{align, Aligned};
use crate::inflight::checks::{checks, verdict, FlightChecks, FlightData};
use crate::inflight::notes::{FlightError, FlightNote};
use crate::inflight::orientation::{orientation_note, search, OrientationSearch};
use crate::inflight::outputs::{board_params, FitParams};
use crate::inflight::source::{interference_of, place_of, raw_field, FlightOptions};
use crate::inflight::vector::{self, Moments, Stage, Variant, VectorFit};
use crate::inflight::wmm::{earth_field, EarthField, Place};
use crate::io::flight::{Autopilot, FlightSeries, Series};
use crate::lang::Note;

/// Fewer samples with attitude than this cannot carry the 12 parameters of the largest fit.
pub const MIN_SAMPLES: usize = 50;

/// What the in-flight calibration found.
#[derive(Debug, Clone, PartialEq, Serialize, TS)]
pub struct FlightCalibration {
    pub autopilot: String,
    /// The magnetometer read (topic or message) and its instance.
    pub topic: String,
    pub instance: u8,
    pub attitude_source: String,
    pub place: Place,
    /// `gps` or `given`.
    pub place_source: String,
    pub field: EarthField,
    pub samples_total: usize,
    pub samples_used: usize,
    /// The interference series fitted against (`battery_status.current_a`, …) and its unit.
    pub interference_source: Option<String>,
    pub interference_unit: Option<String>,
    pub orientation: OrientationSearch,
    pub fits: Vec<VectorFit>,
    /// Index into `fits`.
    pub proposed: usize,
    pub checks: FlightChecks,
    pub verdict: Verdict,
    pub notes: Vec<Note>,
    /// The board parameters for the proposed fit (empty on a Fail, `withheld` says why).
    pub px4_params: Vec<(String, f64)>,
    pub ardupilot_params: Vec<(String, f64)>,
    /// Every fit's parameters, in the order of `fits`, for a user who picks another one
    /// (empty on a Fail).
    pub params_by_fit: Vec<FitParams>,
    pub withheld: Option<Note>,
}

/// The variants fitted, in the order the proposal reads them (fewest parameters first).
fn variants(interference: bool) -> Vec<Variant> {
    let mut v: Vec<Variant> =
        Stage::ALL.iter().map(|&stage| Variant { stage, interference: false }).collect();
    if interference {
        v.extend(Stage::ALL.iter().map(|&stage| Variant { stage, interference: true }));
    }
    v.sort_by_key(|v| (v.params(), v.interference));
    v
}

/// Fits every variant, each from the simplest fit before it with the same or fewer terms.
fn fit_all(moments: &Moments, interference: bool) -> Vec<VectorFit> {
    let mut fits: Vec<VectorFit> = Vec::new();
    for variant in variants(interference) {
        // The best fit nested in this one: its optimum is a point of this one's space.
        let previous = fits
            .iter()
            .filter(|f| f.variant.interference <= variant.interference && f.variant.stage <= variant.stage)
            .min_by(|a, b| a.rms_gauss.total_cmp(&b.rms_gauss));
        let start = previous.map(|f| vector::start_from(f, variant));
        fits.push(vector::fit(moments, variant, start.as_deref()));
    }
    fits
}

/// The fit the module docs propose (step 4), if any determines all its parameters.
fn propose(fits: &[VectorFit]) -> Option<usize> {
    let usable: Vec<usize> = (0..fits.len())
        .filter(|&k| fits[k].undetermined.is_empty() && fits[k].rms_gauss.is_finite())
        .collect();
    let best = usable.iter().map(|&k| fits[k].rms_gauss).fold(f64::INFINITY, f64::min);
    usable.into_iter().find(|&k| fits[k].rms_gauss <= 1.1 * best)
}

/// What the alignment left out, and which interference series is fitted.
fn alignment_notes(
    aligned: &Aligned,
    unit: Option<&str>,
    options: &FlightOptions,
    source: &str,
) -> Vec<Note> {
    let mut notes = Vec::new();
    if aligned.without_attitude + aligned.without_interference + aligned.not_finite > 0 {
        notes.push(Note::of(&FlightNote::LeftOut {
            without_attitude: aligned.without_attitude,
            without_interference: aligned.without_interference,
            not_finite: aligned.not_finite,
        }));
    }
    match unit {
        None if !options.no_interference => notes.push(Note::of(&FlightNote::NoInterference)),
        Some("throttle") => notes.push(Note::of(&FlightNote::Throttle { source: source.to_string() })),
        _ => {}
    }
    notes
}

/// Calibrates the flight's compass against the World Magnetic Model ([module docs](self)).
pub fn calibrate_flight(
    series: &FlightSeries,
    options: &FlightOptions,
) -> Result<(FlightCalibration, FlightData), FlightError> {
    if series.attitude_t_us.is_empty() {
        let topic = match series.autopilot {
            Autopilot::Px4 => "vehicle_attitude",
            Autopilot::ArduPilot => "ATT / XKQ",
        };
        return Err(FlightError::NoAttitude { topic: topic.into() });
    }
    let (place, place_source) = place_of(series, options)?;
    let field = earth_field(&place)?;
    let mut notes = Vec::new();
    let (raw, configured, internal, (s0, o0)) = raw_field(series, &mut notes)?;
    let interference = interference_of(series, options);
    let empty = Series::default();
    let (u_series, unit) = interference.map_or((&empty, None), |(s, unit)| (s, Some(unit)));
    let t_us = series.mag.samples.timestamps_us.clone().unwrap_or_default();
    let ned = Vector3::from(field.ned_gauss);
    let aligned = align(&t_us, &raw, &series.attitude_t_us, &series.attitude_q, ned, u_series);
    let total = raw.len();
    if aligned.raw.len() < MIN_SAMPLES {
        return Err(FlightError::TooFewSamples {
            kept: aligned.raw.len(),
            total,
            without_attitude: aligned.without_attitude,
            minimum: MIN_SAMPLES,
        });
    }
    notes.extend(alignment_notes(&aligned, unit, options, &u_series.source));
    let moments = Moments::gather(&aligned.raw, &aligned.expected, &aligned.interference, &aligned.weight);
    let (mut orientation, mut mounting) = search(series.autopilot, &moments, configured);
    if options.keep_orientation || (internal && orientation.used != configured.id) {
        mounting = configured;
        orientation.used = configured.id;
        orientation.used_name = orientation.configured_name.clone();
    }
    notes.extend(orientation_note(&orientation, configured.id, internal));
    let sensor_moments = moments.in_sensor_frame(&mounting.matrix());
    let fits = fit_all(&sensor_moments, unit.is_some());
    let data = FlightData {
        aligned,
        mounting: mounting.matrix(),
        before: (configured.matrix(), s0, o0),
        declination_rad: field.declination_deg.to_radians(),
    };
    let proposed = propose(&fits);
    let shown = proposed.unwrap_or(0);
    let checks = checks(&data, &field, &fits, shown);
    let verdict = verdict(&checks, &fits, proposed, field.intensity_gauss);
    let (params_by_fit, withheld) = if verdict.level == Level::Fail {
        (Vec::new(), Some(verdict.reason.clone()))
    } else {
        (fits.iter().map(|f| board_params(series, f, &mounting, internal, unit)).collect(), None)
    };
    let (px4_params, ardupilot_params) =
        params_by_fit.get(shown).map_or((Vec::new(), Vec::new()), |p| (p.px4.clone(), p.ardupilot.clone()));
    let calibration = FlightCalibration {
        autopilot: if series.autopilot == Autopilot::Px4 { "px4" } else { "ardupilot" }.into(),
        topic: series.mag.topic.clone(),
        instance: series.mag.instance,
        attitude_source: series.attitude_source.clone(),
        place,
        place_source: place_source.into(),
        field,
        samples_total: total,
        samples_used: data.aligned.raw.len(),
        interference_source: interference.map(|(s, _)| s.source.clone()),
        interference_unit: unit.map(String::from),
        orientation,
        fits,
        proposed: shown,
        checks,
        verdict,
        notes,
        px4_params,
        ardupilot_params,
        params_by_fit,
        withheld,
    };
    Ok((calibration, data))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::inflight::checks::calibrated;
    use crate::inflight::outputs::param_map;
    use crate::inflight::rotation::Mounting;
    use crate::inflight::wmm::earth_field;
    use crate::io::flight::Fix;
    use crate::io::ulog::{Sensor, TopicRead};
    use crate::samples::Samples;
    use nalgebra::Matrix3;
    use nalgebra::UnitQuaternion;
    use std::collections::BTreeMap;

    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    const PLACE: Place =
        Place { latitude_deg: 47.4, longitude_deg: 8.5, height_m: 500.0, year: 2025, month: 6, day: 1 };

    /// A truth: offsets, soft iron, interference per ampere, the mounting's id.
    struct Truth {
        b: Vector3<f64>,
        m: Matrix3<f64>,
        c: Vector3<f64>,
        mounting: u8,
    }

    /// Two minutes at 50 Hz of turns, banks and climbs, the raw `sensor_mag` of a sensor
    /// with `truth` (no noise), the attitude at 100 Hz, a 3D fix with a date, the current.
    fn flight(autopilot: Autopilot, truth: &Truth, parameters: &[(&str, f64)]) -> FlightSeries {
        let field = earth_field(&PLACE).unwrap();
        let ned = Vector3::from(field.ned_gauss);
        let r = Mounting::of(autopilot, truth.mounting).unwrap().matrix();
        let inverse = truth.m.try_inverse().unwrap();
        let attitude = |t: f64| {
            UnitQuaternion::from_euler_angles(1.0 * (0.31 * t).sin(), 0.7 * (0.17 * t).cos(), 0.4 * t)
        };
        let current = |t: f64| 12.0 + 10.0 * (0.23 * t).sin();
        let (mut values, mut stamps) = (Vec::new(), Vec::new());
        for k in 0..6000 {
            let t = k as f64 / 50.0;
            let e = attitude(t).inverse_transform_vector(&ned);
            let m = inverse * (r.transpose() * e) - truth.b + truth.c * current(t);
            values.extend(m.iter());
            stamps.push((t * 1e6) as u64 + 5);
        }
        let (mut att_t, mut att_q, mut cur_t, mut cur_v) = (vec![], vec![], vec![], vec![]);
        for k in 0..12_001 {
            let t = k as f64 / 100.0;
            let q = attitude(t);
            att_t.push((t * 1e6) as u64);
            att_q.push([q.w, q.i, q.j, q.k]);
            cur_t.push((t * 1e6) as u64);
            cur_v.push(current(t));
        }
        let mag = TopicRead {
            topic: "sensor_mag".into(),
            sensor: Sensor::Mag,
            instance: 0,
            other_instances: vec![],
            topics: vec![],
            calibrated: false,
            fields: vec![],
            rate_hz: Some(50.0),
            parameters: BTreeMap::new(),
            calibration: BTreeMap::new(),
            calibration_instance: None,
            dropouts: 0,
            note: Note::new("test", "", ""),
            notes: vec![],
            samples: Samples { fields: 3, values, timestamps_us: Some(stamps) },
        };
        FlightSeries {
            autopilot,
            mag,
            attitude_source: "vehicle_attitude".into(),
            attitude_t_us: att_t,
            attitude_q: att_q,
            fixes: vec![Fix {
                t_us: 0,
                latitude_deg: PLACE.latitude_deg,
                longitude_deg: PLACE.longitude_deg,
                height_m: PLACE.height_m,
                utc_us: Some(1_748_736_000_000_000 + 3_600_000_000),
            }],
            current: Series { source: "battery_status.current_a".into(), t_us: cur_t, values: cur_v },
            throttle: Series::default(),
            parameters: parameters.iter().map(|(n, v)| (n.to_string(), *v)).collect(),
        }
    }

    fn truth() -> Truth {
        Truth {
            b: Vector3::new(0.08, -0.05, 0.12),
            m: Matrix3::new(1.06, 0.03, -0.02, 0.03, 0.95, 0.01, -0.02, 0.01, 1.02),
            c: Vector3::new(2e-3, -1e-3, 3e-3),
            mounting: 2,
        }
    }

    #[test]
    fn the_mounting_soft_iron_and_interference_are_found_and_the_date_read() {
        let t = truth();
        let series = flight(Autopilot::Px4, &t, &[("CAL_MAG0_ROT", 0.0)]);
        let (cal, _) = calibrate_flight(&series, &FlightOptions::default()).unwrap();
        assert_eq!((cal.place.year, cal.place.month, cal.place.day), (2025, 6, 1));
        assert_eq!(cal.place_source, "gps");
        let o = &cal.orientation;
        assert_eq!((o.configured, o.best, o.used), (0, 2, 2));
        assert!(o.confident && o.ratio > 4.0, "{o:?}");
        assert!(cal.notes.iter().any(|n| n.code == "flight.orientation_wrong"));
        let f = &cal.fits[cal.proposed];
        assert_eq!(f.variant, Variant { stage: Stage::SoftIron, interference: true });
        assert!((Vector3::from(f.offsets) - t.b).norm() < 1e-6, "{:?}", f.offsets);
        assert!((Matrix3::from(f.matrix).transpose() - t.m).norm() < 1e-6);
        assert!((Vector3::from(f.interference) - t.c).norm() < 1e-8);
        assert_eq!(cal.verdict.level, Level::Pass, "{:?}", cal.verdict);
        assert!(cal.checks.heading_rms_after_deg < 0.01 && cal.checks.heading_rms_before_deg > 30.0);
        assert!((cal.checks.field_ratio.unwrap() - 1.0).abs() < 0.1);
        assert!(cal.checks.interference_correlation.unwrap() > 0.3);
        assert_eq!(cal.fits.len(), 8);
    }

    /// PX4's `Magnetometer::Correct()`: `R (S ((m + p·COMP) − OFF))`, p in kA.
    fn px4_correct(p: &BTreeMap<String, f64>, m: Vector3<f64>, current_a: f64) -> Vector3<f64> {
        let v = |n: &str| p[&format!("CAL_MAG0_{n}")];
        let s = Matrix3::new(
            v("XSCALE"),
            v("XODIAG"),
            v("YODIAG"),
            v("XODIAG"),
            v("YSCALE"),
            v("ZODIAG"),
            v("YODIAG"),
            v("ZODIAG"),
            v("ZSCALE"),
        );
        let off = Vector3::new(v("XOFF"), v("YOFF"), v("ZOFF"));
        let comp = Vector3::new(v("XCOMP"), v("YCOMP"), v("ZCOMP"));
        assert_eq!(p["CAL_MAG_COMP_TYP"], 2.0);
        let r = Mounting::of(Autopilot::Px4, p["CAL_MAG0_ROT"] as u8).unwrap().matrix();
        r * (s * ((m + comp * (current_a * 1e-3)) - off))
    }

    /// ArduPilot's `rotate_field` then `correct_field` (milligauss): `mag += OFS; mag *=
    /// SCALE; mag = mat · mag; mag += MOT · current`.
    fn ardupilot_correct(p: &BTreeMap<String, f64>, m: Vector3<f64>, current_a: f64) -> Vector3<f64> {
        let v = |n: &str| p[&format!("COMPASS_{n}")];
        let r = Mounting::of(Autopilot::ArduPilot, v("ORIENT") as u8).unwrap().matrix();
        let mut mag = r * (m * 1000.0);
        mag += Vector3::new(v("OFS_X"), v("OFS_Y"), v("OFS_Z"));
        mag *= v("SCALE");
        let mat = Matrix3::new(
            v("DIA_X"),
            v("ODI_X"),
            v("ODI_Y"),
            v("ODI_X"),
            v("DIA_Y"),
            v("ODI_Z"),
            v("ODI_Y"),
            v("ODI_Z"),
            v("DIA_Z"),
        );
        mag = mat * mag;
        assert_eq!(v("MOTCT"), 2.0);
        mag += Vector3::new(v("MOT_X"), v("MOT_Y"), v("MOT_Z")) * current_a;
        mag / 1000.0
    }

    #[test]
    fn px4_and_ardupilot_applying_the_parameters_reproduce_the_fit() {
        for autopilot in [Autopilot::Px4, Autopilot::ArduPilot] {
            let external = [("CAL_MAG0_ROT", 0.0), ("COMPASS_EXTERNAL", 1.0), ("COMPASS_ORIENT", 0.0)];
            let series = flight(autopilot, &truth(), &external);
            let (cal, data) = calibrate_flight(&series, &FlightOptions::default()).unwrap();
            let expected = calibrated(&data, &cal.fits[cal.proposed]);
            let a = &data.aligned;
            let (px4, ap) = (param_map(&cal.px4_params), param_map(&cal.ardupilot_params));
            for k in (0..a.raw.len()).step_by(97) {
                let u = a.interference[k];
                assert!((px4_correct(&px4, a.raw[k], u) - expected[k]).norm() < 1e-12);
                assert!((ardupilot_correct(&ap, a.raw[k], u) - expected[k]).norm() < 1e-12);
                // The moments' rounding floor, 1e-6 G, is 0.1 nT.
                assert!((expected[k] - a.expected[k]).norm() < 1e-5, "{autopilot:?}");
            }
        }
    }

    #[test]
    fn without_attitude_or_fix_the_reason_is_given() {
        let mut series = flight(Autopilot::Px4, &truth(), &[]);
        series.fixes.clear();
        assert_eq!(calibrate_flight(&series, &FlightOptions::default()).unwrap_err(), FlightError::NoFix);
        let options = FlightOptions { place: Some(PLACE), ..FlightOptions::default() };
        assert_eq!(calibrate_flight(&series, &options).unwrap().0.place_source, "given");
        series.attitude_t_us.clear();
        series.attitude_q.clear();
        let err = calibrate_flight(&series, &options).unwrap_err();
        assert_eq!(err, FlightError::NoAttitude { topic: "vehicle_attitude".into() });
    }
}
