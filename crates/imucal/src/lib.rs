//! IMU sensor calibration, as taught in the multicopter course's sensor-calibration
//! experiment: read a Pixhawk log, undo PX4's own calibration, find the static feature
//! points, and fit the error model `h = T K (x + b)` with Levenberg–Marquardt.
//!
//! Data flows one way; every step is a function of plain data:
//!
//! ```text
//! bytes → input::load (mwlog | matfile | csv)   → Samples
//!       → px4::undo_*                           → raw vectors
//!       → features / capture                    → points
//!       → fit::fit (model + lm)                 → FitReport
//!       → attitude, exports                     → plain data
//! ```
//!
//! The crate is pure: no I/O, no clock, no JavaScript. The wasm adapter and the `calib`
//! command are thin layers over the same functions, so the page and the command print the
//! same numbers for the same input.

pub mod attitude;
pub mod capture;
pub mod experiment;
pub mod fit;
pub mod io;
pub mod lang;
pub mod mavlink;
pub mod px4;
pub mod samples;
pub mod simulate;

pub use lang::Bilingual;
pub use lang::Note;
pub use samples::Samples;
