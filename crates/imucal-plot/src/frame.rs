//! What the figures share: value ranges, the white background, the mesh's look, legends.

use plotters::chart::ChartContext;
use plotters::coord::cartesian::Cartesian2d;
use plotters::coord::ranged1d::{Ranged, ValueFormatter};
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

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
/// very small and very large numbers (`0.25`, `1500`, `3e-5`), and values closer to zero
/// than `zero` written as 0: plotters steps its ticks in floating point, so the tick at
/// zero of an axis from −0.25 to 0.32 is 2.7e-17.
fn tick_near_zero(v: &f64, zero: f64) -> String {
    if v.abs() < zero {
        return "0".to_string();
    }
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
    // Only an axis that crosses zero can have a tick at zero (a log axis never does).
    let zero =
        |r: std::ops::Range<f64>| if r.start < 0.0 && r.end > 0.0 { (r.end - r.start) * 1e-9 } else { 0.0 };
    let (x_zero, y_zero) = (zero(chart.x_range()), zero(chart.y_range()));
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
        .x_label_formatter(&|v| tick_near_zero(v, x_zero))
        .y_label_formatter(&|v| tick_near_zero(v, y_zero))
        .draw()?;
    Ok(())
}

/// How a legend entry shows its series.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Key {
    /// A small square, filled or outlined as the style says (markers, bars).
    Square(ShapeStyle),
    /// A short horizontal line (curves); `dashed` draws it as two dashes.
    Line(ShapeStyle, bool),
    /// A short vertical line (marks across the plot).
    Vertical(ShapeStyle),
}

/// Where the legend box sits in the plotting area.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Corner {
    UpperLeft,
    UpperRight,
}

/// Draws a legend box of `entries` in a corner of `area` (a chart's plotting area).
///
/// plotters' own legend (`configure_series_labels`) measures its text with the font
/// backend directly, not through the drawing backend: in the browser that is the styled
/// `<span>` the page's CSP blocks. This one measures through the backend.
pub(crate) fn legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    corner: Corner,
    entries: &[(&str, Key)],
) -> Result<(), PlotError> {
    if entries.is_empty() {
        return Ok(());
    }
    let font = small().color(&TEXT);
    let (pad, key_w, line_h) = (8, 22, 18);
    let mut text_w = 0;
    for (text, _) in entries {
        text_w = text_w.max(area.estimate_text_size(text, &font)?.0 as i32);
    }
    let (w, h) = (pad * 2 + key_w + text_w, pad * 2 + line_h * entries.len() as i32 - 4);
    let (area_w, _) = area.dim_in_pixel();
    let x0 = match corner {
        Corner::UpperLeft => pad,
        Corner::UpperRight => area_w as i32 - w - pad,
    };
    let y0 = pad;
    area.draw(&Rectangle::new([(x0, y0), (x0 + w, y0 + h)], WHITE.mix(0.85).filled()))?;
    area.draw(&Rectangle::new([(x0, y0), (x0 + w, y0 + h)], FAINT.stroke_width(1)))?;
    let text_style = font.pos(Pos::new(HPos::Left, VPos::Center));
    for (k, (text, key)) in entries.iter().enumerate() {
        let (x, y) = (x0 + pad, y0 + pad + 7 + line_h * k as i32);
        match *key {
            Key::Square(style) => area.draw(&Rectangle::new([(x + 5, y - 4), (x + 13, y + 4)], style))?,
            Key::Line(style, false) => area.draw(&PathElement::new(vec![(x, y), (x + 18, y)], style))?,
            Key::Line(style, true) => {
                area.draw(&PathElement::new(vec![(x, y), (x + 7, y)], style))?;
                area.draw(&PathElement::new(vec![(x + 11, y), (x + 18, y)], style))?;
            }
            Key::Vertical(style) => {
                area.draw(&PathElement::new(vec![(x + 9, y - 6), (x + 9, y + 6)], style))?
            }
        }
        area.draw(&Text::new(*text, (x + key_w, y), text_style.clone()))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_are_short() {
        let t = |v: f64| tick_near_zero(&v, 0.0);
        assert_eq!([t(0.1 * 3.0), t(20.0), t(-0.2), t(1500.0), t(0.0)], ["0.3", "20", "-0.2", "1500", "0"]);
        assert_eq!([t(1e-5), t(2.5e-7), t(3e6)], ["1e-5", "2.5e-7", "3e6"]);
    }

    #[test]
    fn a_tick_at_zero_is_zero() {
        assert_eq!(tick_near_zero(&2.7e-17, 0.57e-9), "0");
        assert_eq!(tick_near_zero(&1e-20, 0.0), "1e-20");
    }
}
