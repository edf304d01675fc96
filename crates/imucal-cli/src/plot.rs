//! `calib fit … --plot DIR`: the fit's figures as SVG files, drawn by the same
//! `imucal_plot::draw_*` functions as the page's canvases.
//!
//! plotters-svg cannot measure text (the viewer lays it out), so the backend is wrapped in
//! `imucal_plot::Measured` with `CharWidths`, an estimate from the characters and the font
//! size that places tick labels and legends well enough; the text itself is written as SVG
//! text.

use std::path::{Path, PathBuf};

use crate::messages::CliMessage;
use imucal::experiment::{FlightFigures, GyroOutcome, ImuSeries, Outcome, PointSource};
use imucal::inflight::FlightCalibration;
use imucal::noise::ImuNoise;
use imucal::noise::{AllanCurve, NoiseFigures};
use imucal::Samples;
use imucal_plot::{
    draw_allan, draw_cloud, draw_field_current, draw_flight_coverage, draw_flight_series, draw_index,
    draw_residuals, draw_series, draw_still_series, draw_turn_angles, AllanAxis, Area, CharWidths, Cloud,
    CostHistory, FieldCurrent, FlightCoverage, FlightQuantity, FlightSeries, Lang, Measured, PlotError,
    Residuals, Series, StillSeries, TurnAngles, Unit, View,
};
use plotters::drawing::IntoDrawingArea;
use plotters_svg::SVGBackend;

use crate::{io_failure, Failure};

/// Every figure's size in pixels.
const SIZE: (u32, u32) = (800, 500);

fn svg(
    path: &Path,
    draw: impl FnOnce(&Area<Measured<SVGBackend<'_>, CharWidths>>) -> Result<(), PlotError>,
) -> Result<(), Failure> {
    let area = Measured::new(SVGBackend::new(path, SIZE), CharWidths).into_drawing_area();
    draw(&area).map_err(|e| {
        let path = path.display().to_string();
        Failure::from(CliMessage::Plot { path, error: e.to_string(), error_zh: e.zh() })
    })
}

/// Writes the figures of `outcome` (fitted from `samples`) into `dir`, creating it, and
/// names each file on stderr.
pub fn write(
    dir: &Path,
    outcome: &Outcome,
    samples: &Samples,
    mag: bool,
    chinese: bool,
) -> Result<(), Failure> {
    std::fs::create_dir_all(dir).map_err(|e| io_failure(dir, e, true))?;
    let lang = if chinese { Lang::Zh } else { Lang::En };
    let r = &outcome.report;
    let unit = match (mag, r.target == 1.0) {
        (true, _) => Unit::GaussNormalised,
        (false, true) => Unit::StandardGravity,
        (false, false) => Unit::MetresPerSecondSquared,
    };
    let mut written: Vec<PathBuf> = Vec::new();
    let mut file = |name: &str| {
        let path = dir.join(name);
        written.push(path.clone());
        path
    };

    let residuals = Residuals {
        before: &r.residuals_before,
        after: &r.residuals_after,
        px4: outcome.residuals_px4.as_deref(),
        unit,
    };
    svg(&file("residuals.svg"), |area| draw_residuals(area, &residuals, lang))?;

    let costs: Vec<f64> = r.history.iter().map(|it| it.cost).collect();
    let history = CostHistory {
        costs: &costs,
        before: r.cost_before,
        after: r.cost_after,
        px4: outcome.cost_px4,
        unit,
    };
    svg(&file("index.svg"), |area| draw_index(area, &history, lang))?;

    if mag {
        let cloud = Cloud {
            before: outcome.points.as_flattened(),
            after: outcome.calibrated.as_flattened(),
            view: View::default(),
        };
        svg(&file("sphere.svg"), |area| draw_cloud(area, &cloud, lang))?;
    }

    // A log with a series: the records the points were taken from (the magnetometer's
    // records are its points, so nothing is marked).
    if (outcome.source != PointSource::AsIs || mag) && samples.fields >= 3 && samples.len() > 1 {
        let rows = [samples.row(0), samples.row(1), samples.row(2)];
        let marks: Vec<f64> =
            if mag { Vec::new() } else { outcome.indices.iter().map(|&i| i as f64).collect() };
        let series = Series {
            index: None,
            rows: [&rows[0], &rows[1], &rows[2]],
            marks: &marks,
            unit: if mag { Unit::Gauss } else { Unit::MetresPerSecondSquared },
        };
        svg(&file("series.svg"), |area| draw_series(area, &series, lang))?;
    }
    for path in &written {
        eprintln!("wrote {}", path.display());
    }
    Ok(())
}

/// Writes the whole IMU's figures (`calib fit gyro --plot`) into `dir`, creating it: the
/// session `series` with the outcome's still intervals, the turns, and the gyroscope's
/// Allan deviation when there is `noise`.
pub fn write_imu(
    dir: &Path,
    outcome: &GyroOutcome,
    series: &ImuSeries,
    noise: Option<&ImuNoise>,
    chinese: bool,
) -> Result<(), Failure> {
    std::fs::create_dir_all(dir).map_err(|e| io_failure(dir, e, true))?;
    let lang = if chinese { Lang::Zh } else { Lang::En };
    let n = series.index.len();
    let rows = |v: &[f64]| -> [Vec<f64>; 3] {
        [0, 1, 2].map(|k| v.get(k * n..(k + 1) * n).unwrap_or_default().to_vec())
    };
    let (acc, gyro) = (rows(&series.acc), rows(&series.gyro));
    let intervals: Vec<f64> = outcome.intervals.iter().flat_map(|i| [i.start as f64, i.end as f64]).collect();
    let fig = StillSeries {
        index: &series.index,
        acc: [&acc[0], &acc[1], &acc[2]],
        gyro: [&gyro[0], &gyro[1], &gyro[2]],
        intervals: &intervals,
    };
    let mut written = vec![dir.join("series.svg"), dir.join("turns.svg")];
    svg(&written[0], |area| draw_still_series(area, &fig, lang))?;
    let g = &outcome.gyro;
    let turns = TurnAngles { before: &g.angles_before_deg, after: &g.angles_after_deg };
    svg(&written[1], |area| draw_turn_angles(area, &turns, lang))?;
    if let Some(noise) = noise {
        let axes: Vec<AllanAxis<'_>> = noise.gyro.iter().map(|a| allan_axis(&a.curve, &a.figures)).collect();
        written.push(dir.join("allan.svg"));
        svg(&written[2], |area| draw_allan(area, &axes, lang))?;
    }
    for path in &written {
        eprintln!("wrote {}", path.display());
    }
    Ok(())
}

fn allan_axis<'a>(curve: &'a AllanCurve, f: &NoiseFigures) -> AllanAxis<'a> {
    AllanAxis {
        tau_s: &curve.tau_s,
        deviation: &curve.deviation,
        figures: [f.white, f.bias_instability, f.random_walk],
    }
}

/// Writes the in-flight calibration's figures (`calib fit flight --plot`) into `dir`,
/// creating it: the field error and the heading error over time, the field's strength
/// against the current (when there is one) and the attitude coverage.
pub fn write_flight(
    dir: &Path,
    figures: &FlightFigures,
    calibration: &FlightCalibration,
    chinese: bool,
) -> Result<(), Failure> {
    std::fs::create_dir_all(dir).map_err(|e| io_failure(dir, e, true))?;
    let lang = if chinese { Lang::Zh } else { Lang::En };
    let f = figures;
    let mut written = Vec::new();
    for (name, before, after, quantity) in [
        ("field-error.svg", &f.error_before_mgauss, &f.error_after_mgauss, FlightQuantity::FieldError),
        ("heading.svg", &f.heading_before_deg, &f.heading_after_deg, FlightQuantity::Heading),
    ] {
        let fig = FlightSeries { t_s: &f.t_s, before, after, quantity };
        written.push(dir.join(name));
        svg(&dir.join(name), |area| draw_flight_series(area, &fig, lang))?;
    }
    if !f.interference.is_empty() {
        let fig = FieldCurrent {
            interference: &f.interference,
            throttle: calibration.interference_unit.as_deref() == Some("throttle"),
            before: &f.strength_before_gauss,
            after: &f.strength_after_gauss,
            expected: calibration.field.intensity_gauss,
        };
        written.push(dir.join("field-current.svg"));
        svg(&dir.join("field-current.svg"), |area| draw_field_current(area, &fig, lang))?;
    }
    let fig = FlightCoverage { azimuth_deg: &f.azimuth_deg, elevation_deg: &f.elevation_deg };
    written.push(dir.join("coverage.svg"));
    svg(&dir.join("coverage.svg"), |area| draw_flight_coverage(area, &fig, lang))?;
    for path in &written {
        eprintln!("wrote {}", path.display());
    }
    Ok(())
}
