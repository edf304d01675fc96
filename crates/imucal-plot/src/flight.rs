//! The compass calibrated in flight: the field error and the heading error over the flight
//! with the log's calibration and after the fit, the field's strength against the current,
//! and the attitude coverage (where the Earth's field pointed in the body frame).

use plotters::prelude::*;

use crate::error::{same_length, PlotError};
use crate::frame::{clear, legend, mesh, span, Corner, Key};
use crate::label::{self, Lang, AFTER, BEFORE, FAINT};
use crate::thin::{decimate, MAX_CLOUD, MAX_CURVE};
use crate::Area;

/// What a [`FlightSeries`] shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FlightQuantity {
    /// `‖h − e‖`, milligauss.
    FieldError,
    /// The compass heading minus the log's yaw, degrees.
    Heading,
}

/// One quantity over the flight's time, with the log's calibration and after the fit.
#[derive(Debug, Clone, Copy)]
pub struct FlightSeries<'a> {
    pub t_s: &'a [f64],
    pub before: &'a [f64],
    pub after: &'a [f64],
    pub quantity: FlightQuantity,
}

/// The field's strength against the interference series.
#[derive(Debug, Clone, Copy)]
pub struct FieldCurrent<'a> {
    /// Current (A) or throttle (0–1), as `throttle` says.
    pub interference: &'a [f64],
    pub throttle: bool,
    pub before: &'a [f64],
    pub after: &'a [f64],
    /// The World Magnetic Model's intensity (gauss).
    pub expected: f64,
}

/// The expected field's direction in the body frame at each sample (degrees).
#[derive(Debug, Clone, Copy)]
pub struct FlightCoverage<'a> {
    pub azimuth_deg: &'a [f64],
    pub elevation_deg: &'a [f64],
}

/// Draws `fig`: both curves over time, decimated to at most [`MAX_CURVE`] points.
pub fn draw_flight_series<DB: DrawingBackend>(
    area: &Area<DB>,
    fig: &FlightSeries<'_>,
    lang: Lang,
) -> Result<(), PlotError> {
    let n = fig.t_s.len();
    same_length("before", n, fig.before)?;
    same_length("after", n, fig.after)?;
    let kept = decimate(n, MAX_CURVE);
    let (first, last) = (fig.t_s.first().copied().unwrap_or(0.0), fig.t_s.last().copied().unwrap_or(1.0));
    let (lo, hi) = match fig.quantity {
        FlightQuantity::FieldError => (0.0, span(fig.before.iter().chain(fig.after).copied()).1),
        FlightQuantity::Heading => span(fig.before.iter().chain(fig.after).copied()),
    };
    clear(area)?;
    let mut chart = ChartBuilder::on(area)
        .margin(12)
        .x_label_area_size(42)
        .y_label_area_size(64)
        .build_cartesian_2d(first..if last > first { last } else { first + 1.0 }, lo..hi)?;
    let y_desc = match fig.quantity {
        FlightQuantity::FieldError => lang.pick("field error ‖h − e‖ (mG)", "磁场误差 ‖h − e‖（毫高斯）"),
        FlightQuantity::Heading => lang.pick("heading − log's yaw (°)", "航向 − 日志偏航角（度）"),
    };
    mesh(&mut chart, lang.pick("time (s)", "时间（秒）"), y_desc, 8)?;
    for (values, color) in [(fig.before, BEFORE), (fig.after, AFTER)] {
        let points = kept.iter().map(|&k| (fig.t_s[k], values[k])).filter(|p| p.1.is_finite());
        chart.draw_series(LineSeries::new(points, color.stroke_width(1)))?;
    }
    let keys = [
        (lang.pick("the log's calibration", "日志中的校准"), Key::Line(BEFORE.stroke_width(2), false)),
        (label::after(lang), Key::Line(AFTER.stroke_width(2), false)),
    ];
    legend(&chart.plotting_area().strip_coord_spec(), Corner::UpperRight, &keys)?;
    area.present()?;
    Ok(())
}

/// Draws `fig`: `‖h‖` against the interference, before and after, with the model's
/// intensity as a line.
pub fn draw_field_current<DB: DrawingBackend>(
    area: &Area<DB>,
    fig: &FieldCurrent<'_>,
    lang: Lang,
) -> Result<(), PlotError> {
    let n = fig.interference.len();
    same_length("before", n, fig.before)?;
    same_length("after", n, fig.after)?;
    let kept = decimate(n, MAX_CLOUD);
    let (u_lo, u_hi) = span(fig.interference.iter().copied());
    let (b_lo, b_hi) = span(fig.before.iter().chain(fig.after).copied().chain([fig.expected]));
    clear(area)?;
    let mut chart = ChartBuilder::on(area)
        .margin(12)
        .x_label_area_size(42)
        .y_label_area_size(64)
        .build_cartesian_2d(u_lo..u_hi, b_lo..b_hi)?;
    let x_desc = if fig.throttle {
        lang.pick("throttle (0–1)", "油门（0–1）")
    } else {
        lang.pick("battery current (A)", "电池电流（A）")
    };
    mesh(&mut chart, x_desc, lang.pick("field strength ‖h‖ (G)", "磁场强度 ‖h‖（高斯）"), 8)?;
    chart
        .draw_series(LineSeries::new([(u_lo, fig.expected), (u_hi, fig.expected)], FAINT.stroke_width(2)))?;
    for (values, color) in [(fig.before, BEFORE), (fig.after, AFTER)] {
        let style = color.mix(0.5).filled();
        chart.draw_series(kept.iter().map(|&k| Circle::new((fig.interference[k], values[k]), 2, style)))?;
    }
    let keys = [
        (lang.pick("the log's calibration", "日志中的校准"), Key::Square(BEFORE.filled())),
        (label::after(lang), Key::Square(AFTER.filled())),
        (lang.pick("World Magnetic Model", "世界地磁模型"), Key::Line(FAINT.stroke_width(2), false)),
    ];
    legend(&chart.plotting_area().strip_coord_spec(), Corner::UpperRight, &keys)?;
    area.present()?;
    Ok(())
}

/// Draws `fig`: each sample's expected field direction as azimuth against elevation in the
/// body frame; a flight that covers the attitudes fills the map.
pub fn draw_flight_coverage<DB: DrawingBackend>(
    area: &Area<DB>,
    fig: &FlightCoverage<'_>,
    lang: Lang,
) -> Result<(), PlotError> {
    let n = fig.azimuth_deg.len();
    same_length("elevation", n, fig.elevation_deg)?;
    let kept = decimate(n, MAX_CLOUD);
    clear(area)?;
    let mut chart = ChartBuilder::on(area)
        .margin(12)
        .x_label_area_size(42)
        .y_label_area_size(64)
        .build_cartesian_2d(-180.0..180.0, -90.0..90.0)?;
    mesh(
        &mut chart,
        lang.pick("field direction in the body frame: azimuth (°)", "机体系中的磁场方向：方位角（度）"),
        lang.pick("elevation (°)", "仰角（度）"),
        8,
    )?;
    let style = AFTER.mix(0.4).filled();
    chart.draw_series(
        kept.iter().map(|&k| Circle::new((fig.azimuth_deg[k], fig.elevation_deg[k]), 2, style)),
    )?;
    area.present()?;
    Ok(())
}
