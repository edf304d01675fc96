//! From samples to feature points: the points a course log carries, the ones found again
//! in a stream, and the live capture that makes them, fed one sample at a time. The page
//! (from a serial stream), `calib capture` and the tests all drive the same machines.
//!
//! - `still.rs`: the still intervals of a continuous recording ([`still_intervals`], imu_tk's
//!   rule);
//! - `board.rs`: the board's parameters in a MAVLink recording ([`recording_params`],
//!   [`read_param_file`]: a `.params` file or a recording);
//! - `points.rs`: a [`FeaturePoint`], and the ones logged in rows 4–6 ([`logged_points`]);
//! - `acc.rs`: the accelerometer's capture machine [`AccCapture`] and its rule
//!   ([`DetectorOptions`]);
//! - `detect.rs`: the same machine run over a recorded stream ([`detect()`]);
//! - `mag.rs`: the magnetometer's machine [`MagCapture`], samples filed by [`Face`];
//! - `gyro.rs`: the gyroscope's live capture [`GyroCapture`]: the initial still period,
//!   then turns between holds, counted as they are recorded (imu_tk's session);
//! - `stream.rs`: which IMU stream of a MAVLink link is used ([`StreamChoice`]);
//! - `write.rs`: the one writer of a capture's `.bin` ([`write_log`]) and of a gyroscope
//!   capture's table ([`imu_table`]);
//! - `guide.rs`: what the live panel shows, decided ([`LiveCourse`], [`match_poses`],
//!   [`Coverage`], [`link_healthy`]);
//! - `link.rs`: the board's parameters beside a live stream ([`BoardLink`]: read on
//!   connect, the calibration the capture was taken with, old → new, the write);
//! - `live.rs`: [`LiveSession`], MAVLink bytes in, points and the `.bin` out (framer,
//!   stream choice, machine).
//!
//! Inside the folder each file uses only those above it in this list (and `error`, the
//! machines' one error type, which uses none).

mod acc;
mod board;
mod detect;
mod error;
mod guide;
mod gyro;
mod link;
mod live;
mod mag;
mod points;
mod still;
mod stream;
mod write;

pub use acc::{AccCapture, CaptureEvent, CaptureState, DetectorOptions, RejectReason};
pub use board::{read_param_file, recording_params, BoardParamsError, RecordingParams};
pub use detect::{detect, DetectWarning, Detection};
pub use error::CaptureError;
pub use guide::{
    acc_coverage, link_healthy, mag_coverage, match_poses, CourseFace, Coverage, LiveCourse, PoseMatch,
    COURSE_POSES, COVERAGE_DEG, LINK_BAD_SHARE, POSE_MATCH_DEG, TILTED_DEG,
};
pub use gyro::{
    GyroCapture, GyroCaptureOptions, GyroEvent, GyroProgress, GyroState, MAX_STEP_DEG, MOTION_M_S2,
    MOTION_RAD_S, TURNS_WANTED,
};
pub use link::{calibration_names, BoardError, BoardLink, BoardStatus, PlanRow};
pub use live::{LiveEvent, LiveSession, LiveStatus, Sensor};
pub use mag::{Face, MagCapture, MagCaptureOptions, MagEvent, MagSample};
pub use points::{logged_points, nonzero_records, FeaturePoint, LOGGED_POINT_FIELD};
pub use still::{initial_variance_norm, still_intervals, variance_norm, StillInterval, StillRule};
pub use stream::{StreamChoice, StreamStep};
pub use write::{imu_table, write_log};
