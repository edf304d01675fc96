//! Figures over the record index: the raw x, y, z rows with the feature points marked, and
//! pitch and roll.

use plotters::prelude::*;

use crate::error::{same_length, PlotError};
use crate::frame::{clear, legend, mesh, span, Corner, Key};
use crate::label::{record_index, Lang, Unit, AXES, MARK};
use crate::thin::{decimate, MAX_CURVE};
use crate::Area;

/// A log's first three rows over its records.
#[derive(Debug, Clone, Copy, Default)]
pub struct Series<'a> {
    /// The record index of each value; `None` for 0, 1, 2, …
    pub index: Option<&'a [f64]>,
    /// The x, y and z rows, of one length.
    pub rows: [&'a [f64]; 3],
    /// Record indices of the feature points (the fitted points' `indices`).
    pub marks: &'a [f64],
    /// The rows' unit.
    pub unit: Unit,
}

/// Pitch and roll in radians, one of each per record.
#[derive(Debug, Clone, Copy, Default)]
pub struct Angles<'a> {
    pub pitch: &'a [f64],
    pub roll: &'a [f64],
}

/// Pitch and roll under the calibrations of the analysis experiment.
#[derive(Debug, Clone, Copy, Default)]
pub struct Attitude<'a> {
    /// The record index of each value; `None` for 0, 1, 2, …
    pub index: Option<&'a [f64]>,
    /// With the g = 9.8 calibration: solid lines.
    pub g98: Angles<'a>,
    /// With the g = 1 calibration, the same length: dashed lines.
    pub g1: Option<Angles<'a>>,
}

/// The record index of position `k`.
fn record(index: Option<&[f64]>, k: usize) -> f64 {
    index.and_then(|ix| ix.get(k).copied()).unwrap_or(k as f64)
}

fn x_range(index: Option<&[f64]>, n: usize) -> std::ops::Range<f64> {
    let first = record(index, 0);
    let last = if n == 0 { 1.0 } else { record(index, n - 1) };
    let last = if last > first { last } else { first + 1.0 };
    first..last
}

/// Draws `fig` on `area`: a line per row (decimated to at most [`MAX_CURVE`] points) and
/// an amber vertical line at each feature point's record.
pub fn draw_series<DB: DrawingBackend>(
    area: &Area<DB>,
    fig: &Series<'_>,
    lang: Lang,
) -> Result<(), PlotError> {
    let n = fig.rows[0].len();
    same_length("y", n, fig.rows[1])?;
    same_length("z", n, fig.rows[2])?;
    if let Some(index) = fig.index {
        same_length("index", n, index)?;
    }
    let kept = decimate(n, MAX_CURVE);
    let (lo, hi) = span(fig.rows.iter().flat_map(|row| kept.iter().map(|&k| row[k])));

    clear(area)?;
    let mut chart = ChartBuilder::on(area)
        .margin(12)
        .x_label_area_size(42)
        .y_label_area_size(64)
        .build_cartesian_2d(x_range(fig.index, n), lo..hi)?;
    mesh(&mut chart, record_index(lang), fig.unit.text(lang), 6)?;
    let mark_style = MARK.mix(0.8).stroke_width(2);
    let marks = decimate(fig.marks.len(), MAX_CURVE);
    chart.draw_series(marks.iter().map(|&m| {
        let x = fig.marks[m];
        PathElement::new(vec![(x, lo), (x, hi)], mark_style)
    }))?;
    let mut keys = vec![(lang.pick("feature point", "特征点"), Key::Vertical(mark_style))];
    for (row, (name, color)) in fig.rows.iter().zip(["x", "y", "z"].into_iter().zip(AXES)) {
        let line = kept.iter().map(|&k| (record(fig.index, k), row[k]));
        chart.draw_series(LineSeries::new(line, color.stroke_width(1)))?;
        keys.push((name, Key::Line(color.stroke_width(2), false)));
    }
    legend(&chart.plotting_area().strip_coord_spec(), Corner::UpperRight, &keys)?;
    area.present()?;
    Ok(())
}

/// Draws `fig` on `area`: pitch and roll in degrees, solid for g = 9.8 and dashed for
/// g = 1, each decimated to at most [`MAX_CURVE`] points.
pub fn draw_attitude<DB: DrawingBackend>(
    area: &Area<DB>,
    fig: &Attitude<'_>,
    lang: Lang,
) -> Result<(), PlotError> {
    let n = fig.g98.pitch.len();
    same_length("roll", n, fig.g98.roll)?;
    if let Some(g1) = &fig.g1 {
        same_length("pitch (g = 1)", n, g1.pitch)?;
        same_length("roll (g = 1)", n, g1.roll)?;
    }
    if let Some(index) = fig.index {
        same_length("index", n, index)?;
    }
    let kept = decimate(n, MAX_CURVE);
    let curves: Vec<(&[f64], RGBColor, String, bool)> = {
        let (pitch, roll) = (lang.pick("pitch", "俯仰角"), lang.pick("roll", "横滚角"));
        let mut c = vec![
            (fig.g98.pitch, AXES[0], format!("{pitch} (g = 9.8)"), false),
            (fig.g98.roll, AXES[2], format!("{roll} (g = 9.8)"), false),
        ];
        if let Some(g1) = &fig.g1 {
            c.push((g1.pitch, AXES[0], format!("{pitch} (g = 1)"), true));
            c.push((g1.roll, AXES[2], format!("{roll} (g = 1)"), true));
        }
        c
    };
    let degrees = |v: f64| v.to_degrees();
    let (lo, hi) = span(curves.iter().flat_map(|c| kept.iter().map(|&k| degrees(c.0[k]))));

    clear(area)?;
    let mut chart = ChartBuilder::on(area)
        .margin(12)
        .x_label_area_size(42)
        .y_label_area_size(64)
        .build_cartesian_2d(x_range(fig.index, n), lo..hi)?;
    mesh(&mut chart, record_index(lang), lang.pick("angle (degrees)", "角度（度）"), 6)?;
    let mut keys = Vec::new();
    for (values, color, name, dashed) in &curves {
        let line = kept.iter().map(|&k| (record(fig.index, k), degrees(values[k])));
        let style = color.stroke_width(if *dashed { 2 } else { 1 });
        if *dashed {
            chart.draw_series(DashedLineSeries::new(line, 6, 5, style))?;
        } else {
            chart.draw_series(LineSeries::new(line, style))?;
        }
        keys.push((name.as_str(), Key::Line(color.stroke_width(2), *dashed)));
    }
    legend(&chart.plotting_area().strip_coord_spec(), Corner::UpperRight, &keys)?;
    area.present()?;
    Ok(())
}
