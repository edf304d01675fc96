//! Capture.

mod acc;
mod detect;
mod live;

pub use acc::*;
pub use detect::*;
pub use live::*;
