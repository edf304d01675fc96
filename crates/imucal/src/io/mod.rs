//! Bytes in, [`Samples`](crate::Samples) out: the readers of every file the lab accepts, and
//! the writers of the files it produces.
//!
//! - [`mwlog`]: the course logger's `.bin` (both MWLOG layouts), read and written;
//! - [`matfile`]: MATLAB `.mat` v5 (the course's `AccRaw.mat`, `MagRaw.mat`, `accdata.mat`);
//! - [`csv`]: comma, semicolon, tab or space separated numbers, with or without a header;
//! - [`params`]: QGroundControl `.params` files and PX4's `param show` output;
//! - [`tlog`]: QGroundControl `.tlog` recordings and raw MAVLink dumps, framed by
//!   [`crate::mavlink`];
//! - [`ulog`]: PX4's ULog (`.ulg`): its messages, and the sensor topics the lab fits;
//! - [`dataflash`]: ArduPilot's DataFlash `.bin` (`IMU`, `MAG`, `PARM`);
//! - [`flight`]: a flight log's attitude, GPS fixes, current and throttle, beside its
//!   magnetometer (for the compass calibrated in flight);
//! - [`input`]: which of the log formats some bytes are, and loading them;
//! - [`roles`]: what each field of the samples is (accelerometer, gyroscope, time, logged
//!   points, …), read from its statistics.
//!
//! Every reader parses from `&[u8]` (browser files arrive as bytes) and returns its own
//! small error enum; nothing here panics on input bytes.

pub mod csv;
pub mod dataflash;
pub mod flight;
pub mod input;
pub mod matfile;
pub mod mwlog;
pub mod params;
pub mod roles;
pub mod tlog;
pub mod ulog;
