//! PX4's ULog (`.ulg`): the flight controller's own log, read from `&[u8]`.
//!
//! The format (PX4's `ulog_file_format.md`): a 16-byte header (`ULog` 0x01 0x12 0x35, a
//! version byte, the start time in µs), then messages of `u16 size, u8 type, size bytes`.
//! The definitions section holds `FLAG_BITS` (first, if present; an unknown incompatible
//! flag refuses the file), `INFO` / `INFO_MULTIPLE` (`"type name"` and a value),
//! `FORMAT` (`name:type field;…`, basic types, arrays `type[n]`, other formats nested,
//! `_padding…` fields), `PARAMETER` (the values at the start of the log) and
//! `PARAMETER_DEFAULT`. The data section starts at the first `ADD_LOGGED_MSG` (a topic
//! instance, `multi_id`, subscribed under a `msg_id`) or `LOGGING` message and holds `DATA`
//! (a `msg_id` and the topic's bytes, whose trailing padding may be left out), `LOGGING`,
//! `LOGGING_TAGGED`, `SYNC`, `DROPOUT` and `PARAMETER` changes. Everything is
//! little-endian.
//!
//! - `error.rs`: [`UlogError`] and [`UlogWarning`];
//! - `format.rs`: formats, their sizes and flattened layouts;
//! - `read.rs`: the message stream ([`read`]);
//! - `topic.rs`: the sensor topics the lab fits ([`sensor_samples`]): `sensor_accel` and
//!   `sensor_mag` (raw: before PX4's calibration), `sensor_combined` and
//!   `vehicle_magnetometer` (calibrated: undone with the log's own `CAL_*` parameters);
//! - `imu.rs`: both inertial sensors as one table ([`imu_samples`]), for the whole IMU.
//!
//! Written here rather than taken from a crate: of the ULog crates on crates.io, `yule_log`
//! (the maintained one) reads through `std::io::Read` and pulls in `regex`, `env_logger` and
//! `lazy_static` (`regex` alone is hundreds of KB of wasm), and `ulog-rs` / `px4-ulog`
//! are early or unmaintained and read from files. The lab needs a few topics from bytes,
//! strictly, with bilingual errors; that is ≈ 600 lines.
//!
//! Checked against pyulog on generated files (`tests/fixtures/gen_ulog.py`, `tests/ulog.rs`).

mod error;
mod format;
mod imu;
mod read;
mod topic;

pub use error::{UlogError, UlogWarning};
pub use format::{FieldDef, FormatDef, Formats, Leaf, Scalar, Sizes};
pub use imu::imu_samples;
pub use read::{
    looks_like, read, Dropout, InfoValue, LogLine, Subscription, Ulog, HEADER_SIZE, MAGIC, SYNC_MAGIC,
};
pub(crate) use topic::shown_value;
pub use topic::{sensor_samples, Known, Sensor, TopicChoice, TopicRead, MIN_RATE_HZ, TOPICS};
