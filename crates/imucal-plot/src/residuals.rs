//! The residual figure: `‖h‖ − target` per point, before and after the fit.

use plotters::prelude::*;

use crate::error::{same_length, PlotError};
use crate::frame::{clear, legend, mesh, span, Corner, Key};
use crate::label::{self, Lang, Unit, AFTER, BEFORE, FAINT, PX4};
use crate::thin::{envelope, MAX_CURVE};
use crate::Area;

/// `‖h‖ − target` per feature point.
#[derive(Debug, Clone, Copy, Default)]
pub struct Residuals<'a> {
    /// With the parameters before calibration (the report's `residuals_before`).
    pub before: &'a [f64],
    /// With the fitted parameters (`residuals_after`), as many as `before`.
    pub after: &'a [f64],
    /// Magnetometer: with PX4's own calibration (`residuals_px4`), as many as `before`.
    pub px4: Option<&'a [f64]>,
    /// The residuals' unit (the target's).
    pub unit: Unit,
}

/// Draws `fig` on `area`: one marker per point (hollow circles before, triangles PX4,
/// filled circles after) over the point number 1…N, a zero line, a legend. Beyond
/// [`MAX_CURVE`] points each series is thinned to its envelope.
pub fn draw_residuals<DB: DrawingBackend>(
    area: &Area<DB>,
    fig: &Residuals<'_>,
    lang: Lang,
) -> Result<(), PlotError> {
    let n = fig.before.len();
    same_length("after", n, fig.after)?;
    if let Some(px4) = fig.px4 {
        same_length("px4", n, px4)?;
    }
    let before = envelope(fig.before, MAX_CURVE);
    let after = envelope(fig.after, MAX_CURVE);
    let px4 = fig.px4.map(|p| envelope(p, MAX_CURVE));
    let all = before.iter().chain(&after).chain(px4.iter().flatten());
    let (lo, hi) = span(all.map(|&(_, v)| v).chain([0.0]));
    let radius = if n > 200 { 2 } else { 3 };

    clear(area)?;
    let mut chart = ChartBuilder::on(area)
        .margin(12)
        .x_label_area_size(42)
        .y_label_area_size(64)
        .build_cartesian_2d(0.5..n.max(1) as f64 + 0.5, lo..hi)?;
    let y_desc = format!("{} ({})", fig.unit.residual(), fig.unit.text(lang));
    mesh(&mut chart, lang.pick("point", "特征点"), &y_desc, if n <= 12 { n.max(1) } else { 6 })?;
    chart.draw_series(LineSeries::new([(0.5, 0.0), (n as f64 + 0.5, 0.0)], FAINT.stroke_width(1)))?;

    let at = |i: usize| i as f64 + 1.0;
    let hollow = BEFORE.stroke_width(1);
    chart.draw_series(before.iter().map(|&(i, v)| Circle::new((at(i), v), radius, hollow)))?;
    let mut keys = vec![(label::before(lang), Key::Square(hollow))];
    if let Some(px4) = &px4 {
        let style = PX4.filled();
        chart.draw_series(px4.iter().map(|&(i, v)| TriangleMarker::new((at(i), v), radius + 1, style)))?;
        keys.push((label::px4(lang), Key::Square(style)));
    }
    let filled = AFTER.filled();
    chart.draw_series(after.iter().map(|&(i, v)| Circle::new((at(i), v), radius, filled)))?;
    keys.push((label::after(lang), Key::Square(filled)));
    legend(&chart.plotting_area().strip_coord_spec(), Corner::UpperRight, &keys)?;
    area.present()?;
    Ok(())
}
