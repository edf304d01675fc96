//! The page's canvases: [`imucal_plot`]'s figures drawn by plotters-canvas.
//!
//! A [`PageCanvas`] is `plotters_canvas::CanvasBackend` inside imucal-plot's [`Measured`]
//! wrapper, which changes two answers:
//! - text is measured with the canvas's own `measureText` ([`CanvasText`]). plotters 0.3.7
//!   would append a `<span>` with a `style` attribute to the page to measure, which the
//!   page's Content-Security-Policy blocks (no `unsafe-inline`), and it unwraps `window()`.
//! - the size is the canvas's CSS size: the canvas holds CSS size × device pixel ratio
//!   pixels and its context is scaled by the ratio, so the figures are laid out in CSS
//!   pixels and drawn sharp on any screen.
//!
//! Each `draw_*` function here is what one export does: the canvas, plain arrays and
//! short option strings in, the figure drawn, a bilingual `Error` out.

use imucal_plot::{
    Angles, Attitude, Cloud, CostHistory, Coverage, Faces, Lang, Measured, PlotError, Residuals, Series,
    TextMeasure, Unit, View,
};
use plotters_canvas::CanvasBackend;
use wasm_bindgen::{JsCast, JsValue};
use web_sys::{CanvasRenderingContext2d, HtmlCanvasElement};

use crate::js_error;

/// A canvas prepared for one figure: see the module docs.
pub type PageCanvas = Measured<CanvasBackend, CanvasText>;

/// Text measured by a canvas's `measureText`, in the font plotters-canvas draws it with.
#[derive(Debug)]
pub struct CanvasText(CanvasRenderingContext2d);

impl TextMeasure for CanvasText {
    fn text_size(&self, text: &str, family: &str, style: &str, size: f64) -> (u32, u32) {
        self.0.set_font(&format!("{style} {size}px {family}"));
        let width = match self.0.measure_text(text) {
            Ok(metrics) => metrics.width(),
            // Not expected from a 2D context; a rough estimate keeps the figure.
            Err(_) => 0.6 * size * text.chars().count() as f64,
        };
        (width.ceil() as u32, size.ceil() as u32)
    }
}

fn no_canvas() -> JsValue {
    js_error("plot.no_canvas", "The figure's canvas has no 2D context.", "图的画布没有 2D 绘图上下文。")
}

/// Sizes `canvas` to its CSS size (its layout size, or its `width` and `height` attributes
/// before layout) × `pixel_ratio`, and scales its context to match.
fn page_canvas(canvas: HtmlCanvasElement, pixel_ratio: f64) -> Result<PageCanvas, JsValue> {
    let ratio = if pixel_ratio.is_finite() && pixel_ratio > 0.0 { pixel_ratio.min(8.0) } else { 1.0 };
    let laid_out = (canvas.client_width(), canvas.client_height());
    let css_size = match laid_out {
        (w, h) if w > 0 && h > 0 => (w as u32, h as u32),
        _ => (canvas.width(), canvas.height()),
    };
    canvas.set_width((css_size.0 as f64 * ratio).round() as u32);
    canvas.set_height((css_size.1 as f64 * ratio).round() as u32);
    let context: CanvasRenderingContext2d =
        canvas.get_context("2d").ok().flatten().and_then(|c| c.dyn_into().ok()).ok_or_else(no_canvas)?;
    context.set_transform(ratio, 0.0, 0.0, ratio, 0.0, 0.0).map_err(|_| no_canvas())?;
    let backend = CanvasBackend::with_canvas_object(canvas).ok_or_else(no_canvas)?;
    Ok(Measured::new(backend, CanvasText(context)).with_size(css_size))
}

fn plot_error(e: PlotError) -> JsValue {
    js_error(e.code(), &e.to_string(), &e.zh())
}

/// `m/s2`, `g`, `normalised` (gauss, normalised) or `gauss`.
pub fn unit(name: &str) -> Result<Unit, JsValue> {
    match name {
        "m/s2" | "m/s²" => Ok(Unit::MetresPerSecondSquared),
        "g" => Ok(Unit::StandardGravity),
        "normalised" => Ok(Unit::GaussNormalised),
        "gauss" => Ok(Unit::Gauss),
        other => Err(js_error(
            "plot.unit",
            &format!("Unknown unit {other:?}: use \"m/s2\", \"g\", \"normalised\" or \"gauss\"."),
            &format!("未知单位 {other:?}：请用 \"m/s2\"、\"g\"、\"normalised\" 或 \"gauss\"。"),
        )),
    }
}

pub(crate) fn draw(
    canvas: HtmlCanvasElement,
    pixel_ratio: f64,
    figure: impl FnOnce(&imucal_plot::Area<PageCanvas>) -> Result<(), PlotError>,
) -> Result<(), JsValue> {
    let area = plotters::drawing::IntoDrawingArea::into_drawing_area(page_canvas(canvas, pixel_ratio)?);
    figure(&area).map_err(plot_error)
}

/// An empty typed array stands for "none" too.
fn given(values: &Option<Vec<f64>>) -> Option<&[f64]> {
    values.as_deref().filter(|v| !v.is_empty())
}

pub fn residuals(
    canvas: HtmlCanvasElement,
    before: &[f64],
    after: &[f64],
    px4: Option<Vec<f64>>,
    unit_name: &str,
    lang: &str,
    pixel_ratio: f64,
) -> Result<(), JsValue> {
    let fig = Residuals { before, after, px4: given(&px4), unit: unit(unit_name)? };
    draw(canvas, pixel_ratio, |area| imucal_plot::draw_residuals(area, &fig, Lang::from_tag(lang)))
}

#[allow(clippy::too_many_arguments)]
pub fn index(
    canvas: HtmlCanvasElement,
    costs: &[f64],
    before: f64,
    after: f64,
    px4: Option<f64>,
    unit_name: &str,
    lang: &str,
    pixel_ratio: f64,
) -> Result<(), JsValue> {
    let fig = CostHistory { costs, before, after, px4, unit: unit(unit_name)? };
    draw(canvas, pixel_ratio, |area| imucal_plot::draw_index(area, &fig, Lang::from_tag(lang)))
}

#[allow(clippy::too_many_arguments)]
pub fn series(
    canvas: HtmlCanvasElement,
    x: &[f64],
    y: &[f64],
    z: &[f64],
    index: Option<Vec<f64>>,
    marks: &[f64],
    unit_name: &str,
    lang: &str,
    pixel_ratio: f64,
) -> Result<(), JsValue> {
    let fig = Series { index: given(&index), rows: [x, y, z], marks, unit: unit(unit_name)? };
    draw(canvas, pixel_ratio, |area| imucal_plot::draw_series(area, &fig, Lang::from_tag(lang)))
}

pub fn cloud(
    canvas: HtmlCanvasElement,
    before: &[f64],
    after: &[f64],
    yaw: f64,
    pitch: f64,
    lang: &str,
    pixel_ratio: f64,
) -> Result<(), JsValue> {
    let fig = Cloud { before, after, view: View { yaw, pitch } };
    draw(canvas, pixel_ratio, |area| imucal_plot::draw_cloud(area, &fig, Lang::from_tag(lang)))
}

#[allow(clippy::too_many_arguments)]
pub fn attitude(
    canvas: HtmlCanvasElement,
    pitch: &[f64],
    roll: &[f64],
    pitch_g1: Option<Vec<f64>>,
    roll_g1: Option<Vec<f64>>,
    index: Option<Vec<f64>>,
    lang: &str,
    pixel_ratio: f64,
) -> Result<(), JsValue> {
    let g1 = match (given(&pitch_g1), given(&roll_g1)) {
        (Some(pitch), Some(roll)) => Some(Angles { pitch, roll }),
        _ => None,
    };
    let fig = Attitude { index: given(&index), g98: Angles { pitch, roll }, g1 };
    draw(canvas, pixel_ratio, |area| imucal_plot::draw_attitude(area, &fig, Lang::from_tag(lang)))
}

#[allow(clippy::too_many_arguments)]
pub fn coverage(
    canvas: HtmlCanvasElement,
    poses: &[f64],
    faces: Option<Vec<u32>>,
    target: u32,
    yaw: f64,
    pitch: f64,
    lang: &str,
    pixel_ratio: f64,
) -> Result<(), JsValue> {
    let faces = match faces.as_deref() {
        None | Some([]) => None,
        Some(&[a, b, c, d, e, f]) => {
            Some(Faces { counts: [a, b, c, d, e, f].map(|n| n as usize), target: target as usize })
        }
        Some(other) => {
            let n = other.len();
            return Err(js_error(
                "plot.faces",
                &format!("faces holds {n} counts; pass six (+x, −x, +y, −y, +z, −z)."),
                &format!("faces 含 {n} 个计数；请传入六个（+x、−x、+y、−y、+z、−z）。"),
            ));
        }
    };
    let fig = Coverage { poses, faces, view: View { yaw, pitch } };
    draw(canvas, pixel_ratio, |area| imucal_plot::draw_coverage(area, &fig, Lang::from_tag(lang)))
}
