//! IMU sensor calibration, as taught in the multicopter course's sensor-calibration
//! experiment: read a Pixhawk log, undo PX4's own calibration, find the static feature
//! points, and fit the error model `h = T K (x + b)` with Levenberg–Marquardt.
//!
//! Data flows one way; every step is a function of plain data:
//!
//! ```text
//! bytes → io::input::load (mwlog | matfile | csv)      → Samples
//!       → px4::undo_acc / undo_mag                     → raw vectors
//!       → capture (logged rows 4–6 | detect)           → FeaturePoints
//!       → fit::fit (model + lm, ellipsoid start)       → FitReport
//!       → attitude, px4 export                         → plain data
//! experiment:: runs the whole chain for each of the course's experiments (bytes in,
//! plain data out); the page and `calib` call those.
//!
//! serial bytes → capture::LiveSession (mavlink framer → StreamChoice → AccCapture |
//!                MagCapture)                           → points, the .bin (capture::write_log)
//! ```
//!
//! # Layout
//! One folder per concept. Each uses only the ones listed before it ([`lang`] and
//! [`samples`] are shared by all), and a type two of them need lives in the earlier one:
//!
//! | module | what |
//! |---|---|
//! | [`mavlink`] | the push framer, the messages, the encoder, CRC, IMU samples, the parameter protocol |
//! | [`io`] | bytes → [`Samples`]: `mwlog`, `matfile`, `csv`, `params`, `tlog`, `input` (detection) |
//! | [`capture`] | feature points (logged, detected), the acc and mag capture machines, the live session, the stream choice, the `.bin` writer |
//! | [`fit`] | `model`, `lm`, `ellipsoid` (the closed-form start), the report, identifiability, coverage, verdict, the fit |
//! | [`px4`], [`attitude`], [`noise`] | PX4's calibration (undo, export); pitch and roll under a fitted model; the Allan deviation and the noise figures of a still recording |
//! | `inflight` | the compass from a flight log (with `logs`): the Earth's field at the log's place and date |
//! | [`simulate`] | synthetic logs and sessions with a known truth, and the one seeded [`Rng`](simulate::Rng) |
//! | [`experiment`] | the course's experiments and their checks: bytes in, plain data out |
//! | [`exercise`] | exercises for a course website: the task, each student's data, the answers checked |
//!
//! `mavlink` comes before `io` because the `.tlog` reader frames MAVLink. Inside a folder
//! `mod.rs` holds the docs, declares the files and re-exports the folder's public items;
//! no file uses one that uses it. Unit tests may use [`simulate`]'s generator and
//! synthetic sessions from any folder.
//!
//! The crate is pure: no I/O, no clock, no JavaScript. The wasm adapter and the `calib`
//! command are thin layers over the same functions, so the page and the command print the
//! same numbers for the same input.

pub mod lang;
pub mod samples;
// The threads of a pass: shared like `lang` and `samples`.
mod par;

pub mod mavlink;

pub mod io;

pub mod capture;

pub mod fit;

pub mod ardupilot;
pub mod attitude;
#[cfg(feature = "logs")]
pub mod inflight;
pub mod noise;
pub mod px4;

pub mod simulate;

pub mod experiment;

pub mod exercise;

pub use lang::{Bilingual, Note};
pub use samples::Samples;
