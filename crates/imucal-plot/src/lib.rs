//! The IMU calibration lab's figures, described once and drawn by [plotters] on any
//! [`DrawingBackend`]: the page's canvases (through `imucal-wasm`) and `calib fit --plot`'s
//! SVG files (through `plotters-svg`). Same code, same numbers.
//!
//! Each figure is one `draw_*` function taking a drawing area, a plain-data input struct
//! (slices of `f64`, record indices, a [`Unit`]) and the [`Lang`] of its few labels:
//!
//! | function | input | what |
//! |---|---|---|
//! | [`draw_residuals`] | [`Residuals`] | `‖h‖ − target` per point, before and after the fit (and PX4's own) |
//! | [`draw_index`] | [`CostHistory`] | cost per LM iteration on a log scale, with before/after bars |
//! | [`draw_series`] | [`Series`] | the raw x, y, z rows over the record index, feature points marked |
//! | [`draw_cloud`] | [`Cloud`] | the magnetometer's points before and after on the unit sphere, seen from a [`View`] |
//! | [`draw_attitude`] | [`Attitude`] | pitch and roll over the record index (g = 9.8 solid, g = 1 dashed) |
//! | [`draw_coverage`] | [`Coverage`] | live capture: poses on the sphere, accepted samples per face against the target |
//! | [`draw_still_series`] | [`StillSeries`] | the whole IMU: both sensors over the records, the still intervals shaded |
//! | [`draw_turn_angles`] | [`TurnAngles`] | the angle left after each turn, at the fit's start and after it |
//! | [`draw_allan`] | [`AllanAxis`] | the Allan deviation per axis, log-log, with the fitted −½, 0 and +½ slopes |
//! | [`draw_flight_series`] | [`FlightSeries`] | in flight: the field error or the heading error over time, the log's calibration and the fit's |
//! | [`draw_field_current`] | [`FieldCurrent`] | in flight: ‖h‖ against the current or throttle, before and after, the model's intensity |
//! | [`draw_flight_coverage`] | [`FlightCoverage`] | in flight: the expected field's direction in the body frame (the attitude coverage) |
//! | [`draw_scores`] | [`Scores`] | an exercise's class: how many students got each score |
//! | [`draw_mistakes`] | [`Mistakes`] | an exercise's class: per quantity right, each named mistake, other wrong, unanswered |
//!
//! Long inputs are thinned here, before drawing ([`thin`]): residuals by an envelope (the
//! minimum and maximum of each bucket, so every outlier stays visible), series by
//! decimation, to at most [`thin::MAX_CURVE`] points per curve and [`thin::MAX_CLOUD`] per
//! cloud.
//!
//! Text is measured by the backend. plotters' own measurement needs a font backend (system
//! fonts natively, a styled `<span>` in the browser); this crate enables neither. Wrap the
//! backend in [`Measured`] with a [`TextMeasure`]: the page measures with its canvas's
//! `measureText`, SVG output with [`CharWidths`], an estimate from the characters and the
//! font size.
//!
//! Sizes are in the backend's pixels; the figures are laid out for CSS pixels (12–13 px
//! text). The page draws at CSS size and scales the canvas by the device pixel ratio.

mod class;
mod cost;
mod error;
mod flight;
mod frame;
mod imu;
mod label;
mod residuals;
mod series;
mod sphere;
mod text;
pub mod thin;

pub use class::{draw_mistakes, draw_scores, Mistakes, QuantityBar, Scores};
pub use cost::{draw_index, CostHistory};
pub use error::PlotError;
pub use flight::{
    draw_field_current, draw_flight_coverage, draw_flight_series, FieldCurrent, FlightCoverage,
    FlightQuantity, FlightSeries,
};
pub use imu::{draw_allan, draw_still_series, draw_turn_angles, AllanAxis, StillSeries, TurnAngles};
pub use label::{Lang, Unit};
pub use residuals::{draw_residuals, Residuals};
pub use series::{draw_attitude, draw_series, Angles, Attitude, Series};
pub use sphere::{draw_cloud, draw_coverage, Cloud, Coverage, Faces, View};
pub use text::{CharWidths, Measured, TextMeasure};

pub use plotters::coord::Shift;
pub use plotters::drawing::DrawingArea;
pub use plotters::prelude::DrawingBackend;

/// The drawing area every `draw_*` function takes: a whole backend, or a part of one.
pub type Area<DB> = DrawingArea<DB, Shift>;
