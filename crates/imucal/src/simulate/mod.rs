//! Synthetic Pixhawk logs with a known truth, for tests, the page's demo and benchmarks.
//!
//! # Sensor model
//! The truth is the course's error model `h = T K (x + b)`: a true vector `v` (gravity's
//! reaction, `‖v‖ = g`, or the Earth field, `‖v‖ = F`) is seen by the sensor as
//!
//! ```text
//! x = (T K)⁻¹ v − b + n,      n ~ N(0, σ²) per axis,
//! ```
//!
//! and the log holds what PX4 makes of it with its own calibration `cal`
//! ([`crate::px4::apply_acc`] / [`crate::px4::apply_mag`]), as on the real board. Undoing
//! `cal` with [`crate::px4::Undo::Px4`] gives back `x`; fitting `x` gives back `K` and `b`.
//! Logged numbers are rounded to float32, the logger's type, so a log written as single
//! precision holds them exactly.
//!
//! * [`simulate_acc`]: the basic experiment, like `e_acc1_A.bin`: 6 fields at 250 Hz, the
//!   board held still for `hold_seconds` in each of the course's 10 poses and turned
//!   smoothly (smoothstep along the great circle) in between, with a simulated gyro;
//!   rows 4–6 come from [`AccCapture`](crate::capture::AccCapture) run on the stream, as
//!   the logger does. [`simulate_acc_to_grade`] is that log as grading reads it: the same
//!   feature points, bit for bit, with only the noise they depend on drawn.
//! * [`simulate_mag`]: the design experiment, like `e3_m_A.bin`: the board lies on each of
//!   its six faces in turn, yawing and rocking, and
//!   [`MagCapture`](crate::capture::MagCapture) keeps 40 samples per face; 3 fields
//!   (gauss), one record per accepted sample.
//! * [`simulate_stream`]: `n` sensor vectors `x` in random orientations, for benchmarks.
//!
//! # Determinism
//! Everything is a function of the seed. The generator is SplitMix64 (Steele, Lea & Flood,
//! "Fast splittable pseudorandom number generators", OOPSLA 2014) from `rand_xoshiro`,
//! normals come from Box–Muller, and the few transcendental functions (`ln`, `sin`, `cos`)
//! are the `libm` crate's, never the platform's maths library: pure Rust from `+ − × ÷ √`
//! and bit operations, which IEEE 754 rounds exactly, so the output is bit-identical on
//! wasm32 and native. `tests/simulator_bits.rs` pins it; a `libm` upgrade that moved a
//! last bit would show there.
//!
//! A simulated capture session, the autopilot's side as a `.tlog` with the board's parameters
//! ([`board_params`]), is [`session_tlog`]; the same board answering a ground station
//! interactively (the parameter protocol, its CAL_* applied to the stream, lost and
//! reordered replies, a pulled cable) is [`SimBoard`]; the whole IMU's session as a `.tlog`
//! is [`imu_session_tlog`]; a flight over a known place with a known compass, as a PX4 ULog,
//! is `simulate_flight` (with `logs`). Logs in other layouts, for the field roles:
//! [`nine_field_log`] (the course's 9-field log: accelerometer, gyroscope, two angles, a time
//! counter) and [`counts_table`] (an imu_tk-like table of raw ADC counts with a time column).

mod acc;
mod board;
#[cfg(feature = "logs")]
mod flight;
mod imu;
mod mag;
mod rng;
mod session;
mod tables;
mod truth;

pub use acc::{simulate_acc, simulate_acc_to_grade, AccSimOptions, COURSE_POSES};
pub use board::{BoardOptions, SimBoard};
#[cfg(feature = "logs")]
pub use flight::{simulate_flight, FlightTruth, FLIGHT_PLACE};
pub use imu::{gyro_truth, imu_table, simulate_imu, ImuSession, ImuSimOptions, ImuSimTruth};
pub use mag::{simulate_mag, MagSimOptions};
pub use rng::Rng;
pub use session::{board_params, imu_session_tlog, session_tlog};
pub use tables::{counts_table, nine_field_log, CountsTable, COUNTS_ROWS};
pub use truth::{simulate_stream, Px4Cal, SimulateError, Simulated, Truth};
