//! PX4's accelerometer and magnetometer calibration parameters, undoing them, and
//! exporting a fitted model back to them.
//!
//! # What PX4 applies
//! PX4 (`src/lib/sensor_calibration/Accelerometer.cpp`, `Magnetometer.cpp`) corrects a raw
//! sensor vector before the board rotation as
//!
//! ```text
//! accelerometer:  corrected = (raw − OFF) ∘ SCALE            (m/s²)
//! magnetometer:   corrected = S (raw − OFF)                  (gauss)
//!                 S = [ XSCALE  XODIAG  YODIAG ]
//!                     [ XODIAG  YSCALE  ZODIAG ]
//!                     [ YODIAG  ZODIAG  ZSCALE ]
//! ```
//!
//! with `OFF = CAL_ACC0_{X,Y,Z}OFF`, `SCALE = CAL_ACC0_{X,Y,Z}SCALE` (and `CAL_MAG0_*`,
//! plus `CAL_MAG0_{X,Y,Z}ODIAG` for the off-diagonals of the symmetric `S`).
//!
//! # Undoing it: two conventions ([`Undo`])
//! * [`Undo::Px4`], the exact inverse: `raw = corrected ⊘ SCALE + OFF` and
//!   `raw = S⁻¹ corrected + OFF`.
//! * [`Undo::Course`], what the course scripts do: `raw = (corrected + OFF) ⊘ SCALE` for
//!   both sensors; the scripts know no `ODIAG`, so this convention ignores it.
//!
//! The two differ by `OFF ∘ (1 − 1/SCALE)`: with the course's `CAL_ACC_OFF` and
//! `CAL_ACC_SCALE` that is below 1e-3 m/s², the fourth decimal of the fitted bias. The
//! course's `AccRaw.mat` is the course convention applied to the feature points of
//! `e_acc1_A.bin`.
//!
//! # Exporting a fit
//! The fit's model is `h = K (x + b)`; PX4's is `(raw − OFF) ∘ SCALE`, so `OFF = −b` and
//! `SCALE = diag K`; for a symmetric gain `S`, `SCALE = diag S` and `ODIAG` its
//! off-diagonals ([`AccCal::from_fit`], [`MagCal::from_fit`], [`MagCal::from_fit_symmetric`]).
//! [`AccCal::to_params`] and [`MagCal::to_params`] give the parameters by name, and
//! [`crate::io::params::write_entries`] writes them as QGroundControl `.params` lines, each
//! the float32 a board stores: the text of the page's export, of `calib params`, and of the
//! values written to a board (the page's "Write to the board", which refuses the models this
//! export cannot represent exactly: see `experiment::board`).
//!
//! # Files
//! `cal.rs` (the calibration as PX4 names it: [`AccCal`], [`MagCal`], [`Calibration`], the
//! parameter names, [`Px4Error`]) and `undo.rs` (undoing and applying it), which uses it.

mod cal;
mod undo;

pub use cal::*;
pub use undo::*;

#[cfg(test)]
mod tests;
