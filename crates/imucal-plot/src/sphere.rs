//! Figures on the unit sphere, in plotters' 3-D coordinates: the magnetometer's points
//! before and after the fit, and the live capture's coverage.
//!
//! The sensor's z axis points up on screen: a sensor point (x, y, z) is drawn at plotters'
//! (x, z, −y), so the frame stays right-handed.

use plotters::coord::ranged3d::Cartesian3d;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::error::{triples, PlotError};
use crate::frame::{clear, legend, Corner, Key};
use crate::label::{normal, small, Lang, Unit, AFTER, BEFORE, FAINT, PX4, TEXT};
use crate::thin::{decimate, MAX_CLOUD};
use crate::Area;

/// Where the sphere is seen from, in radians: `yaw` turns it about the vertical axis,
/// `pitch` tilts it towards the viewer. The page changes them on drag, touch and arrow
/// keys and draws again.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct View {
    pub yaw: f64,
    pub pitch: f64,
}

impl Default for View {
    /// plotters' default view: a little from the right and above.
    fn default() -> Self {
        View { yaw: 0.5, pitch: 0.15 }
    }
}

/// The magnetometer's points, normalised by the mean norm: on the unit sphere when
/// calibrated.
#[derive(Debug, Clone, Copy, Default)]
pub struct Cloud<'a> {
    /// x, y, z of each point, flat, before the fit (the outcome's `points`).
    pub before: &'a [f64],
    /// The same points through the fitted model (`calibrated`).
    pub after: &'a [f64],
    pub view: View,
}

/// Accepted samples per face against the target.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Faces {
    /// In the order +x, −x, +y, −y, +z, −z.
    pub counts: [usize; 6],
    /// Samples wanted on each face.
    pub target: usize,
}

/// What the live capture has so far.
#[derive(Debug, Clone, Copy, Default)]
pub struct Coverage<'a> {
    /// x, y, z of each captured pose, flat, of any size: drawn as directions.
    pub poses: &'a [f64],
    /// The samples per face, when the capture counts faces: bars beside the sphere.
    pub faces: Option<Faces>,
    pub view: View,
}

type Chart3d<'a, 'b, DB> = ChartContext<'a, DB, Cartesian3d<RangedCoordf64, RangedCoordf64, RangedCoordf64>>;

/// The screen position of a sensor vector.
fn screen([x, y, z]: [f64; 3]) -> (f64, f64, f64) {
    (x, z, -y)
}

fn point(flat: &[f64], k: usize) -> [f64; 3] {
    [flat[3 * k], flat[3 * k + 1], flat[3 * k + 2]]
}

/// A 3-D chart of `[-r, r]³` seen from `view`, with the unit sphere's wireframe (parallels
/// and meridians every 30°), the three axes through the origin and their names.
fn sphere<'a, DB: DrawingBackend>(
    area: &'a Area<DB>,
    r: f64,
    view: View,
    caption: &str,
) -> Result<Chart3d<'a, 'a, DB>, PlotError> {
    let mut chart = ChartBuilder::on(area)
        .margin(8)
        .caption(caption, normal().color(&TEXT))
        .build_cartesian_3d(-r..r, -r..r, -r..r)?;
    chart.with_projection(|mut p| {
        p.yaw = view.yaw;
        p.pitch = view.pitch;
        p.scale = 0.85;
        p.into_matrix()
    });
    let faint = FAINT.stroke_width(1);
    let steps = 72;
    let circle = |f: &dyn Fn(f64) -> [f64; 3]| {
        (0..=steps).map(|s| screen(f(s as f64 / steps as f64 * std::f64::consts::TAU))).collect::<Vec<_>>()
    };
    for lat in [-60.0f64, -30.0, 0.0, 30.0, 60.0] {
        let (c, z) = (lat.to_radians().cos(), lat.to_radians().sin());
        chart.draw_series(std::iter::once(PathElement::new(
            circle(&|t| [c * t.cos(), c * t.sin(), z]),
            faint,
        )))?;
    }
    for lon in [0.0f64, 30.0, 60.0, 90.0, 120.0, 150.0] {
        let (c, s) = (lon.to_radians().cos(), lon.to_radians().sin());
        let meridian = circle(&|t| [c * t.cos(), s * t.cos(), t.sin()]);
        chart.draw_series(std::iter::once(PathElement::new(meridian, faint)))?;
    }
    let axis_style = TEXT.mix(0.5).stroke_width(1);
    let name_style = small().color(&TEXT).pos(Pos::new(HPos::Center, VPos::Center));
    for (k, name) in ["x", "y", "z"].into_iter().enumerate() {
        let mut end = [0.0; 3];
        end[k] = r;
        let start = end.map(|v| -v);
        chart.draw_series(std::iter::once(PathElement::new(vec![screen(start), screen(end)], axis_style)))?;
        end[k] = r * 1.06;
        chart.draw_series(std::iter::once(Text::new(name, screen(end), name_style.clone())))?;
    }
    Ok(chart)
}

/// At most [`MAX_CLOUD`] points of `flat` as filled circles, scaled by `scale(point)`;
/// the legend's key.
fn cloud<DB: DrawingBackend>(
    chart: &mut Chart3d<'_, '_, DB>,
    flat: &[f64],
    color: RGBColor,
    scale: &dyn Fn([f64; 3]) -> f64,
) -> Result<Key, PlotError> {
    let n = flat.len() / 3;
    let radius = if n > 500 { 1 } else { 2 };
    let style = color.mix(0.8).filled();
    let kept = decimate(n, MAX_CLOUD);
    chart.draw_series(kept.iter().map(|&k| {
        let p = point(flat, k);
        let s = scale(p);
        Circle::new(screen(p.map(|v| v * s)), radius, style)
    }))?;
    Ok(Key::Square(style))
}

/// The largest coordinate, at least 1, with room.
fn extent(flats: &[&[f64]]) -> f64 {
    let max =
        flats.iter().flat_map(|f| f.iter()).filter(|v| v.is_finite()).fold(1.0f64, |m, v| m.max(v.abs()));
    max * 1.08
}

/// Draws `fig` on `area`: the points before (orange) and after (blue) the fit, each
/// decimated to at most [`MAX_CLOUD`], on the unit sphere's wireframe, seen from
/// `fig.view`.
pub fn draw_cloud<DB: DrawingBackend>(area: &Area<DB>, fig: &Cloud<'_>, lang: Lang) -> Result<(), PlotError> {
    let before = triples("before", fig.before)?;
    let after = triples("after", fig.after)?;
    clear(area)?;
    let caption = format!("{} ({})", lang.pick("unit sphere", "单位球"), Unit::GaussNormalised.text(lang));
    let mut chart = sphere(area, extent(&[before, after]), fig.view, &caption)?;
    let keys = [
        (crate::label::before(lang), cloud(&mut chart, before, BEFORE, &|_| 1.0)?),
        (crate::label::after(lang), cloud(&mut chart, after, AFTER, &|_| 1.0)?),
    ];
    legend(area, Corner::UpperLeft, &keys)?;
    area.present()?;
    Ok(())
}

/// Draws `fig` on `area`: each captured pose's direction on the unit sphere, and, when
/// the capture counts faces, a bar per face (green once it holds the target, orange
/// before) against a line at the target.
pub fn draw_coverage<DB: DrawingBackend>(
    area: &Area<DB>,
    fig: &Coverage<'_>,
    lang: Lang,
) -> Result<(), PlotError> {
    let poses = triples("poses", fig.poses)?;
    clear(area)?;
    let (width, _) = area.dim_in_pixel();
    let (left, right) = match fig.faces {
        Some(_) => {
            let (l, r) = area.split_horizontally((width as f64 * 0.55) as i32);
            (l, Some(r))
        }
        None => (area.clone(), None),
    };
    let direction = |p: [f64; 3]| {
        let norm = (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt();
        if norm > 0.0 && norm.is_finite() {
            1.0 / norm
        } else {
            0.0
        }
    };
    let mut chart = sphere(&left, 1.08, fig.view, lang.pick("poses captured", "已采集的姿态"))?;
    cloud(&mut chart, poses, AFTER, &direction)?;
    if let (Some(faces), Some(right)) = (fig.faces, right) {
        draw_faces(&right, &faces, lang)?;
    }
    area.present()?;
    Ok(())
}

fn draw_faces<DB: DrawingBackend>(area: &Area<DB>, faces: &Faces, lang: Lang) -> Result<(), PlotError> {
    const NAMES: [&str; 6] = ["+x", "−x", "+y", "−y", "+z", "−z"];
    let top = faces.counts.iter().copied().max().unwrap_or(0).max(faces.target).max(1) as f64 * 1.15;
    let mut chart = ChartBuilder::on(area)
        .margin(12)
        .x_label_area_size(42)
        .y_label_area_size(52)
        .build_cartesian_2d((0..6usize).into_segmented(), 0.0..top)?;
    chart
        .configure_mesh()
        .disable_x_mesh()
        .x_desc(lang.pick("face", "朝向"))
        .y_desc(lang.pick("samples", "样本数"))
        .x_label_formatter(&|v| match v {
            SegmentValue::CenterOf(i) => NAMES.get(*i).copied().unwrap_or_default().to_string(),
            _ => String::new(),
        })
        .y_label_formatter(&|v| if v.fract() == 0.0 { format!("{v}") } else { String::new() })
        .label_style(small().color(&TEXT))
        .axis_desc_style(normal().color(&TEXT))
        .light_line_style(FAINT.mix(0.25))
        .bold_line_style(FAINT.mix(0.6))
        .draw()?;
    chart.draw_series(faces.counts.iter().enumerate().map(|(i, &count)| {
        let color = if count >= faces.target { PX4 } else { BEFORE };
        let mut bar = Rectangle::new(
            [(SegmentValue::Exact(i), 0.0), (SegmentValue::Exact(i + 1), count as f64)],
            color.filled(),
        );
        bar.set_margin(0, 0, 4, 4);
        bar
    }))?;
    let target = faces.target as f64;
    chart.draw_series(std::iter::once(PathElement::new(
        vec![(SegmentValue::Exact(0), target), (SegmentValue::Last, target)],
        TEXT.stroke_width(1),
    )))?;
    Ok(())
}
