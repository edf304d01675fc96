//! The whole IMU's figures: both sensors over the records with the still intervals shaded,
//! the angle left after each turn, and the Allan deviation with its fitted slopes.

use plotters::prelude::*;

use crate::error::{same_length, PlotError};
use crate::frame::{clear, legend, log_span, mesh, span, Corner, Key};
use crate::label::{self, record_index, Lang, AFTER, AXES, BEFORE, FAINT};
use crate::thin::{decimate, MAX_CURVE};
use crate::Area;

/// A session's two sensors over its records.
#[derive(Debug, Clone, Copy, Default)]
pub struct StillSeries<'a> {
    /// The record index of each value (the thinned records').
    pub index: &'a [f64],
    /// The accelerometer's and the gyroscope's x, y and z, each as long as `index`.
    pub acc: [&'a [f64]; 3],
    pub gyro: [&'a [f64]; 3],
    /// The still intervals as `start, end` record pairs.
    pub intervals: &'a [f64],
}

/// The angle between the gravity direction carried through each turn and the one seen
/// after it (degrees), at the fit's start and after it.
#[derive(Debug, Clone, Copy, Default)]
pub struct TurnAngles<'a> {
    pub before: &'a [f64],
    pub after: &'a [f64],
}

/// One axis's Allan deviation and the noise figures fitted to it.
#[derive(Debug, Clone, Copy, Default)]
pub struct AllanAxis<'a> {
    /// Cluster times (s) and `σ(τ)`, of one length.
    pub tau_s: &'a [f64],
    pub deviation: &'a [f64],
    /// The noise figures fitted, in this order: white noise `N` (the −½ line at 1 s), bias
    /// instability `B` (the flat part over 0.664), random walk `K` (the +½ line at 3 s);
    /// `None` where the curve shows none.
    pub figures: [Option<f64>; 3],
}

/// `σ(τ)` of a noise figure's line: `(figure, τ) → σ`.
type Slope = fn(f64, f64) -> f64;

/// `√(2 ln 2 / π)`: the flat part of the curve over the bias instability.
const BIAS_INSTABILITY_FACTOR: f64 = 0.664_282_6;

/// Draws `fig` on `area`: the accelerometer above, the gyroscope below, each x, y, z
/// decimated to at most [`MAX_CURVE`] points, the still intervals shaded.
pub fn draw_still_series<DB: DrawingBackend>(
    area: &Area<DB>,
    fig: &StillSeries<'_>,
    lang: Lang,
) -> Result<(), PlotError> {
    let n = fig.index.len();
    for (what, row) in ["acc x", "acc y", "acc z", "gyro x", "gyro y", "gyro z"]
        .into_iter()
        .zip(fig.acc.iter().chain(&fig.gyro))
    {
        same_length(what, n, row)?;
    }
    let kept = decimate(n, MAX_CURVE);
    let x = |k: usize| fig.index[k];
    let (first, last) = (fig.index.first().copied().unwrap_or(0.0), fig.index.last().copied().unwrap_or(1.0));
    let x_range = first..if last > first { last } else { first + 1.0 };
    clear(area)?;
    let panels = area.split_evenly((2, 1));
    let sensors = [
        (&fig.acc, lang.pick("accelerometer, as logged", "加速度计（原始单位）")),
        (&fig.gyro, lang.pick("gyroscope, as logged", "陀螺仪（原始单位）")),
    ];
    for (panel, (rows, y_desc)) in panels.iter().zip(sensors) {
        let (lo, hi) = span(rows.iter().flat_map(|row| kept.iter().map(|&k| row[k])));
        let mut chart = ChartBuilder::on(panel)
            .margin(10)
            .x_label_area_size(36)
            .y_label_area_size(64)
            .build_cartesian_2d(x_range.clone(), lo..hi)?;
        mesh(&mut chart, record_index(lang), y_desc, 6)?;
        let shade = label::MARK.mix(0.18).filled();
        chart.draw_series(
            fig.intervals.chunks_exact(2).map(|i| Rectangle::new([(i[0], lo), (i[1], hi)], shade)),
        )?;
        let mut keys = vec![(lang.pick("still", "静止"), Key::Square(shade))];
        for (row, (name, color)) in rows.iter().zip(["x", "y", "z"].into_iter().zip(AXES)) {
            chart
                .draw_series(LineSeries::new(kept.iter().map(|&k| (x(k), row[k])), color.stroke_width(1)))?;
            keys.push((name, Key::Line(color.stroke_width(2), false)));
        }
        legend(&chart.plotting_area().strip_coord_spec(), Corner::UpperRight, &keys)?;
    }
    area.present()?;
    Ok(())
}

/// Draws `fig` on `area`: per turn a hollow circle at the fit's start and a filled one
/// after it, on a log scale of degrees (angles that are not positive sit on its floor).
pub fn draw_turn_angles<DB: DrawingBackend>(
    area: &Area<DB>,
    fig: &TurnAngles<'_>,
    lang: Lang,
) -> Result<(), PlotError> {
    let n = fig.before.len();
    same_length("after", n, fig.after)?;
    let (lo, hi) = log_span(fig.before.iter().chain(fig.after).copied());
    let floor = |v: f64| if v.is_finite() && v > lo { v } else { lo };
    clear(area)?;
    let mut chart = ChartBuilder::on(area)
        .margin(12)
        .x_label_area_size(42)
        .y_label_area_size(64)
        .build_cartesian_2d(0.5..n.max(1) as f64 + 0.5, (lo..hi).log_scale())?;
    let x_ticks = if n <= 16 { n.max(1) } else { 8 };
    mesh(&mut chart, lang.pick("turn", "转动"), lang.pick("angle left (degrees)", "残余角（度）"), x_ticks)?;
    let at = |i: usize| i as f64 + 1.0;
    let hollow = BEFORE.stroke_width(1);
    chart.draw_series(
        fig.before.iter().enumerate().map(|(i, &v)| Circle::new((at(i), floor(v)), 4, hollow)),
    )?;
    let filled = AFTER.filled();
    chart
        .draw_series(fig.after.iter().enumerate().map(|(i, &v)| Circle::new((at(i), floor(v)), 4, filled)))?;
    let keys = [(label::before(lang), Key::Square(hollow)), (label::after(lang), Key::Square(filled))];
    legend(&chart.plotting_area().strip_coord_spec(), Corner::UpperRight, &keys)?;
    area.present()?;
    Ok(())
}

/// Draws `axes` (x, y, z) on `area`, log-log: each curve with a marker per cluster time,
/// and dashed in its colour the slopes fitted to it (−½ white noise, 0 bias instability,
/// +½ random walk) where the fit found them.
pub fn draw_allan<DB: DrawingBackend>(
    area: &Area<DB>,
    axes: &[AllanAxis<'_>],
    lang: Lang,
) -> Result<(), PlotError> {
    for a in axes {
        same_length("deviation", a.tau_s.len(), a.deviation)?;
    }
    let (t_lo, t_hi) = log_span(axes.iter().flat_map(|a| a.tau_s.iter().copied()));
    let (d_lo, d_hi) = log_span(axes.iter().flat_map(|a| a.deviation.iter().copied()));
    clear(area)?;
    let mut chart = ChartBuilder::on(area)
        .margin(12)
        .x_label_area_size(42)
        .y_label_area_size(72)
        .build_cartesian_2d((t_lo..t_hi).log_scale(), (d_lo..d_hi).log_scale())?;
    let y_desc = lang.pick("Allan deviation σ(τ), as logged", "Allan 标准差 σ(τ)（原始单位）");
    mesh(&mut chart, lang.pick("cluster time τ (s)", "簇时间 τ（秒）"), y_desc, 6)?;
    let mut keys = Vec::new();
    for (a, (name, color)) in axes.iter().zip(["x", "y", "z"].into_iter().zip(AXES)) {
        let points = || a.tau_s.iter().zip(a.deviation).map(|(&t, &d)| (t, d)).filter(|p| p.1 > 0.0);
        chart.draw_series(LineSeries::new(points(), color.stroke_width(1)))?;
        chart.draw_series(points().map(|p| Circle::new(p, 2, color.filled())))?;
        keys.push((name, Key::Line(color.stroke_width(2), false)));
        let slopes: [Slope; 3] =
            [|n, t| n / t.sqrt(), |b, _| BIAS_INSTABILITY_FACTOR * b, |k, t| k * (t / 3.0).sqrt()];
        for (value, line) in a.figures.into_iter().zip(slopes) {
            let Some(v) = value else { continue };
            // Sampled along τ and kept inside the axes: plotters does not clip a path.
            let along = (0..=40).map(|i| t_lo * (t_hi / t_lo).powf(f64::from(i) / 40.0));
            let inside: Vec<(f64, f64)> =
                along.map(|t| (t, line(v, t))).filter(|p| (d_lo..=d_hi).contains(&p.1)).collect();
            chart.draw_series(DashedLineSeries::new(inside, 6, 5, color.mix(0.7).stroke_width(1)))?;
        }
    }
    keys.push((lang.pick("fitted slopes", "拟合斜率"), Key::Line(FAINT.stroke_width(2), true)));
    legend(&chart.plotting_area().strip_coord_spec(), Corner::UpperRight, &keys)?;
    area.present()?;
    Ok(())
}
