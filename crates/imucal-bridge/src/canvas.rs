//! The page's canvases prepared for plotters-canvas, for the modules that draw
//! `imucal_plot`'s figures (the lab's, the exercise module's teacher view).
//!
//! A [`PageCanvas`] is `plotters_canvas::CanvasBackend` inside imucal-plot's [`Measured`]
//! wrapper, which changes two answers:
//! - text is measured with the canvas's own `measureText` ([`CanvasText`]). plotters 0.3.7
//!   would append a `<span>` with a `style` attribute to the page to measure, which the
//!   page's Content-Security-Policy blocks (no `unsafe-inline`), and it unwraps `window()`.
//! - the size is the canvas's CSS size: the canvas holds CSS size × device pixel ratio
//!   pixels and its context is scaled by the ratio, so the figures are laid out in CSS
//!   pixels and drawn sharp on any screen.

use imucal_plot::{Measured, PlotError, TextMeasure};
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

/// Draws `figure` on `canvas` (see the module docs), its error as a bilingual `Error`.
pub fn draw(
    canvas: HtmlCanvasElement,
    pixel_ratio: f64,
    figure: impl FnOnce(&imucal_plot::Area<PageCanvas>) -> Result<(), PlotError>,
) -> Result<(), JsValue> {
    let area = plotters::drawing::IntoDrawingArea::into_drawing_area(page_canvas(canvas, pixel_ratio)?);
    figure(&area).map_err(plot_error)
}
