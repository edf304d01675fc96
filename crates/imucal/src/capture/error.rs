//! The capture machines' one error: an option out of its range, and the checks that find it.

use serde::Serialize;
use ts_rs::TS;

/// Upper bound on sample counts derived from options, so a typo cannot allocate gigabytes.
const MAX_WINDOW_SAMPLES: usize = 1_000_000;

crate::messages! {
    /// A capture option that cannot work.
    #[derive(Debug, Clone, PartialEq, Serialize, TS)]
    pub enum CaptureError about Options impl Error {
        /// An option is out of its range.
        InvalidOption { name: &'static str, value: f64, expected: &'static str } => "capture.invalid_option",
            let expected_zh = expected_zh(expected);
            en: "capture option {name} = {value} is invalid; it must be {expected}",
            zh: "采集选项 {name} = {value} 无效；应为 {expected_zh}",
            params { "name" => *name, "value" => *value };
    }
}

fn expected_zh(expected: &str) -> &'static str {
    match expected {
        POSITIVE => "有限的正数",
        NON_NEGATIVE => "有限的非负数",
        _ => "在允许范围内的整数",
    }
}

const POSITIVE: &str = "a finite positive number";
const NON_NEGATIVE: &str = "a finite number ≥ 0";
const COUNT: &str = "a whole number from 1 to 1000000";

pub(super) fn positive(name: &'static str, value: f64) -> Result<f64, CaptureError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(CaptureError::InvalidOption { name, value, expected: POSITIVE })
    }
}

pub(super) fn non_negative(name: &'static str, value: f64) -> Result<f64, CaptureError> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(CaptureError::InvalidOption { name, value, expected: NON_NEGATIVE })
    }
}

pub(super) fn count(name: &'static str, value: f64, min: usize) -> Result<usize, CaptureError> {
    if value.is_finite() && value >= min as f64 && value <= MAX_WINDOW_SAMPLES as f64 {
        Ok(value as usize)
    } else {
        Err(CaptureError::InvalidOption { name, value, expected: COUNT })
    }
}
