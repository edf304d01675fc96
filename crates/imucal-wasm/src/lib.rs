//! The lab's WebAssembly adapter: each export is one delegation to `imucal` plus error
//! conversion, and the page's figures on a canvas. Errors reach JavaScript as `Error`
//! objects whose `message` is English, with `zh` (Chinese) and `code` properties.

pub mod plot;

use js_sys::{Array, Float64Array, Reflect};
use plotters::prelude::IntoDrawingArea;
use plotters_canvas::CanvasBackend;
use wasm_bindgen::prelude::*;
use web_sys::HtmlCanvasElement;

use plot::Labels;

/// A JavaScript `Error` carrying both languages and a stable code.
fn js_error(code: &str, en: &str, zh: &str) -> JsValue {
    let error = js_sys::Error::new(en);
    // Setting a property on a fresh Error cannot fail; ignore the impossible case.
    let _ = Reflect::set(&error, &"zh".into(), &zh.into());
    let _ = Reflect::set(&error, &"code".into(), &code.into());
    error.into()
}

fn labels(value: JsValue) -> Result<Labels, JsValue> {
    if value.is_undefined() || value.is_null() {
        return Ok(Labels::default());
    }
    serde_wasm_bindgen::from_value(value)
        .map_err(|e| js_error("plot.labels", &format!("Bad plot labels: {e}"), &format!("绘图标签有误：{e}")))
}

fn draw(
    canvas: HtmlCanvasElement,
    f: impl FnOnce(&plotters::drawing::DrawingArea<CanvasBackend, plotters::coord::Shift>) -> plot::PlotResult,
) -> Result<(), JsValue> {
    let backend = CanvasBackend::with_canvas_object(canvas).ok_or_else(|| {
        js_error("plot.canvas", "This canvas has no 2D context.", "该画布没有 2D 绘图上下文。")
    })?;
    let root = backend.into_drawing_area();
    f(&root).map_err(|e| js_error("plot.draw", &format!("Drawing failed: {e}"), &format!("绘图失败：{e}")))
}

fn rows(value: &Array) -> Vec<Vec<f64>> {
    value.iter().map(|row| Float64Array::new(&row).to_vec()).collect()
}

/// The residual figure: one series per array (before, after, and PX4 for the magnetometer).
#[wasm_bindgen(js_name = plotResiduals)]
pub fn plot_residuals(
    canvas: HtmlCanvasElement,
    series: Array,
    dpr: f64,
    labels_js: JsValue,
) -> Result<(), JsValue> {
    let labels = labels(labels_js)?;
    let series = rows(&series);
    let refs: Vec<&[f64]> = series.iter().map(Vec::as_slice).collect();
    draw(canvas, |root| plot::residuals(root, &refs, &labels, dpr))
}

/// The index figure: cost per iteration on a log scale, and the before/after bar.
#[wasm_bindgen(js_name = plotIndex)]
pub fn plot_index(
    canvas: HtmlCanvasElement,
    costs: Float64Array,
    dpr: f64,
    labels_js: JsValue,
) -> Result<(), JsValue> {
    let labels = labels(labels_js)?;
    draw(canvas, |root| plot::index(root, &costs.to_vec(), &labels, dpr))
}

/// The raw time series with the feature points marked.
#[wasm_bindgen(js_name = plotSeries)]
pub fn plot_series(
    canvas: HtmlCanvasElement,
    series: Array,
    index: Float64Array,
    marks: Float64Array,
    dpr: f64,
    labels_js: JsValue,
) -> Result<(), JsValue> {
    let labels = labels(labels_js)?;
    let series = rows(&series);
    let refs: Vec<&[f64]> = series.iter().map(Vec::as_slice).collect();
    draw(canvas, |root| plot::series(root, &refs, &index.to_vec(), &marks.to_vec(), &labels, dpr))
}

/// Pitch and roll curves (degrees) for several calibrations.
#[wasm_bindgen(js_name = plotAttitude)]
pub fn plot_attitude(
    canvas: HtmlCanvasElement,
    series: Array,
    dpr: f64,
    labels_js: JsValue,
) -> Result<(), JsValue> {
    let labels = labels(labels_js)?;
    let series = rows(&series);
    let refs: Vec<&[f64]> = series.iter().map(Vec::as_slice).collect();
    draw(canvas, |root| plot::attitude(root, &refs, &labels, dpr))
}

/// Samples before and after calibration in 3D (flat xyz), seen from `yaw`, `pitch`.
#[wasm_bindgen(js_name = plotSphere)]
pub fn plot_sphere(
    canvas: HtmlCanvasElement,
    before: Float64Array,
    after: Float64Array,
    yaw: f64,
    pitch: f64,
    dpr: f64,
    labels_js: JsValue,
) -> Result<(), JsValue> {
    let labels = labels(labels_js)?;
    draw(canvas, |root| plot::sphere(root, &before.to_vec(), &after.to_vec(), yaw, pitch, &labels, dpr))
}
