//! The index figure: the cost per LM iteration on a log scale, beside bars of the cost
//! before and after the fit (and with PX4's own calibration).

use plotters::prelude::*;

use crate::error::PlotError;
use crate::frame::{clear, legend, log_span, mesh, Corner, Key};
use crate::label::{normal, small, Lang, Unit, AFTER, BEFORE, FAINT, PX4, TEXT};
use crate::thin::{decimate, MAX_CURVE};
use crate::Area;

/// How the cost went.
#[derive(Debug, Clone, Copy, Default)]
pub struct CostHistory<'a> {
    /// The cost at each LM iteration, the starting point's first (the report's
    /// `history[k].cost`).
    pub costs: &'a [f64],
    /// Cost with the parameters before calibration (`cost_before`).
    pub before: f64,
    /// Cost with the fitted parameters (`cost_after`).
    pub after: f64,
    /// Magnetometer: cost with PX4's own calibration (`cost_px4`).
    pub px4: Option<f64>,
    /// The unit of the residuals; the cost is in its square.
    pub unit: Unit,
}

/// Draws `fig` on `area`: on the left the cost over the iteration number (a line, and a
/// filled circle per iteration; beyond [`MAX_CURVE`] iterations a decimated selection), on
/// the right one bar per cost on the same log scale. Costs that are not positive sit on the
/// axis's floor.
pub fn draw_index<DB: DrawingBackend>(
    area: &Area<DB>,
    fig: &CostHistory<'_>,
    lang: Lang,
) -> Result<(), PlotError> {
    let mut bars = vec![(lang.pick("before", "标定前"), fig.before, BEFORE)];
    if let Some(px4) = fig.px4 {
        bars.push(("PX4", px4, PX4));
    }
    bars.push((lang.pick("after", "标定后"), fig.after, AFTER));
    let (lo, hi) = log_span(fig.costs.iter().copied().chain(bars.iter().map(|b| b.1)));
    let floor = |v: f64| if v.is_finite() && v > lo { v } else { lo };
    let y_desc = format!("{} ({})", lang.pick("cost", "代价"), fig.unit.squared(lang));

    clear(area)?;
    let (width, _) = area.dim_in_pixel();
    let (left, right) = area.split_horizontally((width as f64 * 0.64) as i32);

    let last = fig.costs.len().saturating_sub(1).max(1) as f64;
    let mut chart = ChartBuilder::on(&left)
        .margin(12)
        .x_label_area_size(42)
        .y_label_area_size(72)
        .build_cartesian_2d(-0.03 * last..last * 1.03, (lo..hi).log_scale())?;
    mesh(&mut chart, lang.pick("LM iteration", "LM 迭代次数"), &y_desc, 6)?;
    let kept = decimate(fig.costs.len(), MAX_CURVE);
    let points: Vec<(f64, f64)> = kept.iter().map(|&k| (k as f64, floor(fig.costs[k]))).collect();
    chart.draw_series(LineSeries::new(points.iter().copied(), AFTER.stroke_width(1)))?;
    let radius = if points.len() > 100 { 2 } else { 3 };
    chart.draw_series(points.iter().map(|&p| Circle::new(p, radius, AFTER.filled())))?;
    let keys = [(lang.pick("cost per iteration", "每次迭代的代价"), Key::Square(AFTER.filled()))];
    legend(&chart.plotting_area().strip_coord_spec(), Corner::UpperRight, &keys)?;

    let names: Vec<&str> = bars.iter().map(|b| b.0).collect();
    let mut chart = ChartBuilder::on(&right)
        .margin(12)
        .x_label_area_size(42)
        .y_label_area_size(8)
        .build_cartesian_2d((0..bars.len() - 1).into_segmented(), (lo..hi).log_scale())?;
    chart
        .configure_mesh()
        .disable_x_mesh()
        .y_labels(0)
        .y_label_formatter(&|_| String::new())
        .x_label_formatter(&|v| match v {
            SegmentValue::CenterOf(i) => names.get(*i).copied().unwrap_or_default().to_string(),
            _ => String::new(),
        })
        .label_style(small().color(&TEXT))
        .axis_desc_style(normal().color(&TEXT))
        .light_line_style(FAINT.mix(0.25))
        .bold_line_style(FAINT.mix(0.6))
        .draw()?;
    chart.draw_series(bars.iter().enumerate().map(|(i, &(_, v, color))| {
        let mut bar = Rectangle::new(
            [(SegmentValue::Exact(i), lo), (SegmentValue::Exact(i + 1), floor(v))],
            color.mix(0.85).filled(),
        );
        bar.set_margin(0, 0, 6, 6);
        bar
    }))?;
    area.present()?;
    Ok(())
}
