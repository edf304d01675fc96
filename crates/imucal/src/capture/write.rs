//! The capture's `.bin` is written by one function, [`write_log`]: float32 `MWLOGV01` with
//! the board's unset clock of the course's files ([`crate::io::mwlog::UNSET_CLOCK_S`]),
//! so the page's download and `calib capture` of the same bytes are the same file.

use crate::io::mwlog::{self, Layout, MwlogError, ValueType};
use crate::samples::Samples;

/// A capture's log as the course logger writes it: float32 `MWLOGV01` with the board's
/// unset clock. The one writer of the page's live capture and `calib capture`.
pub fn write_log(log: &Samples) -> Result<Vec<u8>, MwlogError> {
    mwlog::write(Layout::V01, mwlog::UNSET_CLOCK_S, ValueType::Single, log)
}
