//! The page's canvases: [`imucal_plot`]'s figures drawn by plotters-canvas, on the canvas
//! that `imucal_bridge::canvas` prepares (text measured by the canvas, CSS-pixel layout).
//!
//! Each `draw_*` function here is what one export does: the canvas, plain arrays and
//! short option strings in, the figure drawn, a bilingual `Error` out.

use imucal_plot::{
    Angles, Attitude, Cloud, CostHistory, Coverage, Faces, Lang, Residuals, Series, Unit, View,
};
use wasm_bindgen::JsValue;
use web_sys::HtmlCanvasElement;

use crate::js_error;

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

pub(crate) use imucal_bridge::canvas::draw;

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
