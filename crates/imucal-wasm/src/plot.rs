//! The lab's figures, drawn with plotters on any backend: a canvas in the page, SVG in the
//! native tests. Every function draws the whole area and returns a `Result`; the exported
//! wrappers in `lib.rs` only make the canvas backend. Sizes are in CSS pixels times `dpr`,
//! so the figures stay crisp on high-DPI screens and projectors.

use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters::style::RelativeSize;
use serde::Deserialize;

/// Drawing failures (the canvas vanished, a backend error): not the user's input.
pub type PlotResult = Result<(), Box<dyn std::error::Error>>;

/// Text for one figure, passed from the page so both languages work.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(default)]
pub struct Labels {
    pub title: String,
    pub x: String,
    pub y: String,
    /// One legend entry per series, in drawing order.
    pub series: Vec<String>,
}

/// Series colours, chosen to stay apart for colour-blind readers (Okabe–Ito).
const PALETTE: [RGBColor; 6] = [
    RGBColor(230, 159, 0),
    RGBColor(0, 114, 178),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(86, 180, 233),
    RGBColor(213, 94, 0),
];

fn colour(i: usize) -> RGBColor {
    PALETTE[i % PALETTE.len()]
}

fn px(dpr: f64, css: f64) -> u32 {
    (css * dpr.clamp(0.5, 4.0)).round() as u32
}

/// The finite range of `values`, widened a little; a flat or empty series gets a unit range.
fn range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| (lo.min(v), hi.max(v)));
    if !lo.is_finite() {
        return (-1.0, 1.0);
    }
    let pad = if hi > lo { 0.05 * (hi - lo) } else { lo.abs().max(1.0) * 0.05 };
    (lo - pad, hi + pad)
}

/// Axis labels for counts (record, point, iteration): whole numbers only.
fn whole(v: &f64) -> String {
    if v.fract().abs() < 1e-9 {
        format!("{v:.0}")
    } else {
        String::new()
    }
}

fn legend_entry(c: RGBColor, dpr: f64) -> impl Fn((i32, i32)) -> PathElement<(i32, i32)> {
    let w = px(dpr, 16.0) as i32;
    let stroke = px(dpr, 2.0);
    move |(x, y)| PathElement::new(vec![(x, y), (x + w, y)], c.stroke_width(stroke))
}

type Chart<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// A white area with the title, axes, their labels and light grid lines: every 2D figure's frame.
fn chart<'a, DB: DrawingBackend>(
    root: &'a DrawingArea<DB, Shift>,
    x: std::ops::Range<f64>,
    y: std::ops::Range<f64>,
    labels: &Labels,
    dpr: f64,
) -> Result<Chart<'a, DB>, Box<dyn std::error::Error>>
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE)?;
    let mut chart = ChartBuilder::on(root)
        .caption(&labels.title, ("sans-serif", px(dpr, 15.0)))
        .margin(px(dpr, 8.0))
        .x_label_area_size(px(dpr, 36.0))
        .y_label_area_size(px(dpr, 64.0))
        .build_cartesian_2d(x, y)?;
    chart
        .configure_mesh()
        .x_desc(&labels.x)
        .x_label_formatter(&whole)
        .y_desc(&labels.y)
        .label_style(("sans-serif", px(dpr, 11.0)))
        .axis_desc_style(("sans-serif", px(dpr, 12.0)))
        .light_line_style(WHITE.mix(0.0))
        .draw()?;
    Ok(chart)
}

/// The legend box, when any series has a name.
fn legend<'a, DB: DrawingBackend + 'a>(chart: &mut Chart<'a, DB>, labels: &Labels, dpr: f64) -> PlotResult
where
    DB::ErrorType: 'static,
{
    if !labels.series.is_empty() {
        chart
            .configure_series_labels()
            .label_font(("sans-serif", px(dpr, 11.0)))
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK.mix(0.3))
            .position(SeriesLabelPosition::UpperRight)
            .draw()?;
    }
    Ok(())
}

/// Line series over a common x axis, with a legend; `marks` draws vertical rules.
fn lines<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    xs: &[f64],
    series: &[&[f64]],
    marks: &[f64],
    labels: &Labels,
    dpr: f64,
) -> PlotResult
where
    DB::ErrorType: 'static,
{
    let (x0, x1) = range(xs.iter().copied());
    let (y0, y1) = range(series.iter().flat_map(|s| s.iter().copied()));
    let mut chart = chart(root, x0..x1, y0..y1, labels, dpr)?;
    for &m in marks {
        chart.draw_series(LineSeries::new([(m, y0), (m, y1)], BLACK.mix(0.25).stroke_width(px(dpr, 1.0))))?;
    }
    for (i, s) in series.iter().enumerate() {
        let c = colour(i);
        let points = xs.iter().zip(s.iter()).filter(|(_, y)| y.is_finite()).map(|(&x, &y)| (x, y));
        let drawn = chart.draw_series(LineSeries::new(points, c.stroke_width(px(dpr, 1.5))))?;
        if let Some(name) = labels.series.get(i) {
            drawn.label(name).legend(legend_entry(c, dpr));
        }
    }
    legend(&mut chart, labels, dpr)?;
    root.present()?;
    Ok(())
}

/// The course's residual figure: `‖h‖ − g` per point, before and after calibration
/// (any number of series, e.g. raw, LM and PX4 for the magnetometer).
pub fn residuals<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    series: &[&[f64]],
    labels: &Labels,
    dpr: f64,
) -> PlotResult
where
    DB::ErrorType: 'static,
{
    let n = series.iter().map(|s| s.len()).max().unwrap_or(0);
    let (y0, y1) = range(series.iter().flat_map(|s| s.iter().copied()).chain([0.0]));
    let mut chart = chart(root, 0.5..(n as f64 + 0.5), y0..y1, labels, dpr)?;
    chart.draw_series(LineSeries::new([(0.5, 0.0), (n as f64 + 0.5, 0.0)], BLACK.mix(0.4)))?;
    let radius = px(dpr, if n > 400 { 1.5 } else { 3.0 });
    for (i, s) in series.iter().enumerate() {
        let c = colour(i);
        let points = s.iter().enumerate().filter(|(_, r)| r.is_finite()).map(|(k, &r)| (k as f64 + 1.0, r));
        if n <= 60 {
            chart.draw_series(LineSeries::new(points.clone(), c.mix(0.6).stroke_width(px(dpr, 1.0))))?;
        }
        let drawn = chart.draw_series(points.map(|p| Circle::new(p, radius, c.filled())))?;
        if let Some(name) = labels.series.get(i) {
            drawn.label(name).legend(legend_entry(c, dpr));
        }
    }
    legend(&mut chart, labels, dpr)?;
    root.present()?;
    Ok(())
}

/// The index plot: cost per LM iteration on a log scale (iteration 0 is the start), and
/// beside it a bar of the cost before and after.
pub fn index<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    costs: &[f64],
    labels: &Labels,
    dpr: f64,
) -> PlotResult
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE)?;
    let (left, right) = root.split_horizontally(RelativeSize::Width(0.72));
    let positive: Vec<f64> = costs.iter().copied().filter(|c| c.is_finite() && *c > 0.0).collect();
    let lo = positive.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = positive.iter().copied().fold(0.0, f64::max);
    let (lo, hi) = if lo.is_finite() && hi > 0.0 { (lo / 2.0, hi * 2.0) } else { (1e-6, 1.0) };
    let n = costs.len().max(2) as f64 - 1.0;
    let mut chart = ChartBuilder::on(&left)
        .caption(&labels.title, ("sans-serif", px(dpr, 15.0)))
        .margin(px(dpr, 8.0))
        .x_label_area_size(px(dpr, 36.0))
        .y_label_area_size(px(dpr, 64.0))
        .build_cartesian_2d(0f64..n, (lo..hi).log_scale())?;
    chart
        .configure_mesh()
        .x_desc(&labels.x)
        .x_label_formatter(&whole)
        .y_desc(&labels.y)
        .y_label_formatter(&|v| format!("{v:.0e}"))
        .label_style(("sans-serif", px(dpr, 11.0)))
        .axis_desc_style(("sans-serif", px(dpr, 12.0)))
        .light_line_style(WHITE.mix(0.0))
        .draw()?;
    let line =
        costs.iter().enumerate().filter(|(_, c)| **c > 0.0 && c.is_finite()).map(|(k, &c)| (k as f64, c));
    chart.draw_series(LineSeries::new(line.clone(), colour(1).stroke_width(px(dpr, 2.0))))?;
    chart.draw_series(line.map(|p| Circle::new(p, px(dpr, 3.0), colour(1).filled())))?;

    // Before/after bars on the same log scale.
    let mut bars = ChartBuilder::on(&right)
        .margin(px(dpr, 8.0))
        .margin_top(px(dpr, 30.0))
        .x_label_area_size(px(dpr, 36.0))
        .y_label_area_size(px(dpr, 8.0))
        .build_cartesian_2d(0f64..2.0, (lo..hi).log_scale())?;
    let before = positive.first().copied().unwrap_or(lo);
    let after = positive.last().copied().unwrap_or(lo);
    let names = [
        labels.series.first().cloned().unwrap_or_default(),
        labels.series.get(1).cloned().unwrap_or_default(),
    ];
    bars.configure_mesh().disable_mesh().disable_y_axis().x_labels(0).draw()?;
    let font = ("sans-serif", px(dpr, 11.0)).into_font();
    for (i, v) in [before, after].into_iter().enumerate() {
        let x = i as f64;
        bars.draw_series([Rectangle::new([(x + 0.15, lo), (x + 0.85, v)], colour(i * 2).filled())])?;
        // The name and value above each bar, centred on it.
        let style = TextStyle::from(font.clone()).pos(Pos::new(HPos::Center, VPos::Bottom));
        bars.draw_series([Text::new(format!("{}: {v:.2e}", names[i]), (x + 0.5, v * 1.15), style)])?;
    }
    root.present()?;
    Ok(())
}

/// The raw time series (up to three rows) with the feature points marked.
pub fn series<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    rows: &[&[f64]],
    index: &[f64],
    marks: &[f64],
    labels: &Labels,
    dpr: f64,
) -> PlotResult
where
    DB::ErrorType: 'static,
{
    lines(root, index, rows, marks, labels, dpr)
}

/// Pitch and roll curves over time (degrees), one line per calibration.
pub fn attitude<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    curves: &[&[f64]],
    labels: &Labels,
    dpr: f64,
) -> PlotResult
where
    DB::ErrorType: 'static,
{
    let n = curves.iter().map(|c| c.len()).max().unwrap_or(0);
    let xs: Vec<f64> = (0..n).map(|k| k as f64).collect();
    lines(root, &xs, curves, &[], labels, dpr)
}

/// Samples before and after calibration in 3D (flat `x, y, z` triples), viewed from
/// `yaw`, `pitch` (radians), with the unit sphere's three great circles for reference.
pub fn sphere<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    before: &[f64],
    after: &[f64],
    yaw: f64,
    pitch: f64,
    labels: &Labels,
    dpr: f64,
) -> PlotResult
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE)?;
    let extent =
        before.iter().chain(after).filter(|v| v.is_finite()).fold(1.0f64, |m, v| m.max(v.abs())) * 1.1;
    let mut chart = ChartBuilder::on(root)
        .caption(&labels.title, ("sans-serif", px(dpr, 15.0)))
        .margin(px(dpr, 8.0))
        .build_cartesian_3d(-extent..extent, -extent..extent, -extent..extent)?;
    chart.with_projection(|mut p| {
        p.yaw = yaw;
        p.pitch = pitch;
        p.scale = 0.85;
        p.into_matrix()
    });
    chart
        .configure_axes()
        .label_style(("sans-serif", px(dpr, 10.0)))
        .light_grid_style(BLACK.mix(0.08))
        .max_light_lines(3)
        .draw()?;
    let circle = |axis: usize| {
        (0..=72).map(move |k| {
            let t = k as f64 / 72.0 * std::f64::consts::TAU;
            let (a, b) = (t.cos(), t.sin());
            match axis {
                0 => (0.0, a, b),
                1 => (a, 0.0, b),
                _ => (a, b, 0.0),
            }
        })
    };
    for axis in 0..3 {
        chart.draw_series(LineSeries::new(circle(axis), BLACK.mix(0.25)))?;
    }
    for (i, points) in [before, after].into_iter().enumerate() {
        let c = colour(i * 2 + 1);
        let drawn = chart.draw_series(
            points
                .chunks_exact(3)
                .filter(|p| p.iter().all(|v| v.is_finite()))
                .map(|p| Circle::new((p[0], p[1], p[2]), px(dpr, 2.5), c.filled())),
        )?;
        if let Some(name) = labels.series.get(i) {
            drawn.label(name).legend(move |(x, y)| Circle::new((x + 8, y), 4, c.filled()));
        }
    }
    chart
        .configure_series_labels()
        .label_font(("sans-serif", px(dpr, 11.0)))
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK.mix(0.3))
        .draw()?;
    root.present()?;
    Ok(())
}

// SVG drawing is a native-only dev-dependency; the wasm tests cover the exported API.
#[cfg(all(test, not(target_arch = "wasm32")))]
mod tests {
    use super::*;

    fn svg(draw: impl FnOnce(&DrawingArea<SVGBackend, Shift>) -> PlotResult) -> String {
        let mut out = String::new();
        {
            let root = SVGBackend::with_string(&mut out, (640, 400)).into_drawing_area();
            draw(&root).expect("drawing into a string cannot fail");
        }
        out
    }

    fn labels(series: &[&str]) -> Labels {
        Labels {
            title: "T".into(),
            x: "x".into(),
            y: "y".into(),
            series: series.iter().map(|s| s.to_string()).collect(),
        }
    }

    #[test]
    fn residual_plot_draws_one_marker_per_point_and_series() {
        let before = [0.1, -0.2, 0.3];
        let after = [0.01, -0.02, 0.0];
        let out = svg(|r| residuals(r, &[&before, &after], &labels(&["before", "after"]), 1.0));
        assert_eq!(out.matches("<circle").count(), 6, "{out}");
        assert!(out.contains("before") && out.contains("after"));
    }

    #[test]
    fn index_plot_survives_zero_and_nan_costs() {
        let out =
            svg(|r| index(r, &[0.3376, 0.01, 0.0, f64::NAN, 0.001049], &labels(&["before", "after"]), 2.0));
        assert!(out.contains("<rect"));
        let out = svg(|r| index(r, &[], &labels(&[]), 1.0));
        assert!(out.starts_with("<svg"));
    }

    #[test]
    fn sphere_plots_every_finite_sample() {
        let before = [1.0, 0.0, 0.0, 0.0, 1.1, 0.0, f64::NAN, 0.0, 0.0];
        let after = [0.0, 0.0, 1.0];
        let out = svg(|r| sphere(r, &before, &after, 0.5, 0.3, &labels(&["raw", "calibrated"]), 1.0));
        // 3 plotted samples plus the legend's two markers.
        assert_eq!(out.matches("<circle").count(), 5, "{out}");
    }

    #[test]
    fn series_handles_flat_and_empty_rows() {
        let idx = [0.0, 1.0, 2.0];
        let flat = [9.8, 9.8, 9.8];
        let out = svg(|r| series(r, &[&flat, &[]], &idx, &[1.0], &labels(&["ax"]), 1.0));
        assert!(out.contains("<polyline"));
    }
}
