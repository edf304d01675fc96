//! What the figures share: value ranges, the white background, the mesh's look, legends.

use plotters::chart::{ChartContext, SeriesLabelPosition};
use plotters::coord::cartesian::Cartesian2d;
use plotters::coord::ranged1d::{Ranged, ValueFormatter};
use plotters::prelude::*;

use crate::error::PlotError;
use crate::label::{normal, small, FAINT, TEXT};

/// The range of the finite values, padded by 6 % on both sides; `[-1, 1]` around a single
/// value, `[0, 1]` when there are none.
pub(crate) fn span(values: impl IntoIterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values
        .into_iter()
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| (lo.min(v), hi.max(v)));
    if lo > hi {
        return (0.0, 1.0);
    }
    let pad = if hi > lo { 0.06 * (hi - lo) } else { lo.abs().max(1.0) * 0.5 };
    (lo - pad, hi + pad)
}

/// The range of the positive finite values for a log axis, a factor 2 of room on each side.
pub(crate) fn log_span(values: impl IntoIterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values
        .into_iter()
        .filter(|v| v.is_finite() && *v > 0.0)
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| (lo.min(v), hi.max(v)));
    if lo > hi {
        return (1e-3, 1.0);
    }
    (lo / 2.0, hi * 2.0)
}

/// A tick label: at most 6 significant digits, no trailing zeros, exponent notation for
/// very small and very large numbers (`0.25`, `1500`, `3e-5`).
pub(crate) fn tick(v: &f64) -> String {
    let rounded: f64 = format!("{v:.5e}").parse().unwrap_or(*v);
    let a = rounded.abs();
    if a != 0.0 && !(1e-3..1e5).contains(&a) {
        format!("{rounded:e}")
    } else {
        format!("{rounded}")
    }
}

/// Clears `area` to white.
pub(crate) fn clear<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
) -> Result<(), PlotError> {
    area.fill(&WHITE)?;
    Ok(())
}

/// The mesh with the figures' fonts and faint grid, the two axis descriptions, and at
/// most `x_ticks` labels on x.
pub(crate) fn mesh<DB, X, Y>(
    chart: &mut ChartContext<'_, DB, Cartesian2d<X, Y>>,
    x_desc: &str,
    y_desc: &str,
    x_ticks: usize,
) -> Result<(), PlotError>
where
    DB: DrawingBackend,
    X: Ranged<ValueType = f64> + ValueFormatter<f64>,
    Y: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    chart
        .configure_mesh()
        .x_desc(x_desc)
        .y_desc(y_desc)
        .label_style(small().color(&TEXT))
        .axis_desc_style(normal().color(&TEXT))
        .bold_line_style(FAINT.mix(0.6))
        .light_line_style(FAINT.mix(0.25))
        .max_light_lines(2)
        .x_labels(x_ticks)
        .y_labels(6)
        .x_label_formatter(&tick)
        .y_label_formatter(&tick)
        .draw()?;
    Ok(())
}

/// The legend box of the series that carry a label.
pub(crate) fn legend<'a, DB: DrawingBackend + 'a, CT: plotters::coord::CoordTranslate>(
    chart: &mut ChartContext<'a, DB, CT>,
    position: SeriesLabelPosition,
) -> Result<(), PlotError> {
    chart
        .configure_series_labels()
        .position(position)
        .label_font(small().color(&TEXT))
        .background_style(WHITE.mix(0.85))
        .border_style(FAINT)
        .draw()?;
    Ok(())
}

/// A legend swatch: a small square, filled or outlined, at a legend entry's position.
pub(crate) fn swatch(style: ShapeStyle) -> impl Fn((i32, i32)) -> Rectangle<(i32, i32)> {
    move |(x, y)| Rectangle::new([(x + 4, y - 4), (x + 12, y + 4)], style)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_are_short() {
        let t = |v: f64| tick(&v);
        assert_eq!([t(0.1 * 3.0), t(20.0), t(-0.2), t(1500.0), t(0.0)], ["0.3", "20", "-0.2", "1500", "0"]);
        assert_eq!([t(1e-5), t(2.5e-7), t(3e6)], ["1e-5", "2.5e-7", "3e6"]);
    }
}
