//! Parameter values on the wire (<https://mavlink.io/en/services/parameter.html>).
//!
//! PARAM_VALUE and PARAM_SET carry every value in one `float` field, `param_value`, with
//! its type in `param_type` ([`ParamType`], MAV_PARAM_TYPE). How an integer gets into the
//! float is the autopilot's choice, announced in AUTOPILOT_VERSION's `capabilities`
//! ([`ParamEncoding::from_capabilities`]):
//!
//! - **byte-wise** (MAV_PROTOCOL_CAPABILITY_PARAM_ENCODE_BYTEWISE, 16; PX4): the integer's
//!   little-endian bytes are the float's bytes, as in the C library's
//!   `mavlink_param_union_t`. An INT32 of −1 travels as the bit pattern 0xFFFFFFFF (a NaN);
//!   a 1- or 2-byte type uses the low bytes, the others zero. Every 32-bit value is exact.
//! - **C-cast** (MAV_PROTOCOL_CAPABILITY_PARAM_ENCODE_C_CAST, 131072; ArduPilot): the float
//!   is `(float)value`, exact up to 2²⁴ in magnitude.
//!
//! 64-bit types do not fit in 4 bytes: byte-wise they carry the low 32 bits (sign-extended
//! for INT64, a REAL64 as a float), C-cast the nearest float.
//!
//! A REAL32 value is given as the `f64` of the shortest decimal that reads back to the same
//! float32 (`-0.006`, not `-0.006000000052154064`): what QGroundControl writes to a `.params`
//! file, and what PX4 parses back to the very float it stores.

use serde::Serialize;
use ts_rs::TS;

/// MAV_PROTOCOL_CAPABILITY_PARAM_ENCODE_BYTEWISE.
pub const MAV_PROTOCOL_CAPABILITY_PARAM_ENCODE_BYTEWISE: u64 = 16;
/// MAV_PROTOCOL_CAPABILITY_PARAM_ENCODE_C_CAST.
pub const MAV_PROTOCOL_CAPABILITY_PARAM_ENCODE_C_CAST: u64 = 131_072;

/// MAV_PARAM_TYPE.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, TS)]
#[serde(rename_all = "SCREAMING_SNAKE_CASE")]
pub enum ParamType {
    /// 1.
    Uint8 = 1,
    /// 2.
    Int8 = 2,
    /// 3.
    Uint16 = 3,
    /// 4.
    Int16 = 4,
    /// 5.
    Uint32 = 5,
    /// 6 (PX4's integers).
    Int32 = 6,
    /// 7.
    Uint64 = 7,
    /// 8.
    Int64 = 8,
    /// 9 (PX4's floats).
    Real32 = 9,
    /// 10.
    Real64 = 10,
}

impl ParamType {
    /// All ten, by code.
    pub const ALL: [ParamType; 10] = [
        ParamType::Uint8,
        ParamType::Int8,
        ParamType::Uint16,
        ParamType::Int16,
        ParamType::Uint32,
        ParamType::Int32,
        ParamType::Uint64,
        ParamType::Int64,
        ParamType::Real32,
        ParamType::Real64,
    ];

    /// The type with MAV_PARAM_TYPE `code` (1–10).
    pub fn from_code(code: u8) -> Option<ParamType> {
        Self::ALL.get(usize::from(code).checked_sub(1)?).copied()
    }

    /// MAV_PARAM_TYPE.
    pub const fn code(self) -> u8 {
        self as u8
    }

    /// True for the eight integer types.
    pub const fn is_integer(self) -> bool {
        !matches!(self, ParamType::Real32 | ParamType::Real64)
    }

    /// The range of an integer type (the 64-bit ones as far as an `f64` counts exactly).
    fn range(self) -> (f64, f64) {
        match self {
            ParamType::Uint8 => (0.0, 255.0),
            ParamType::Int8 => (-128.0, 127.0),
            ParamType::Uint16 => (0.0, 65_535.0),
            ParamType::Int16 => (-32_768.0, 32_767.0),
            ParamType::Uint32 => (0.0, 4_294_967_295.0),
            ParamType::Int32 => (-2_147_483_648.0, 2_147_483_647.0),
            ParamType::Uint64 => (0.0, 9_007_199_254_740_992.0),
            ParamType::Int64 => (-9_007_199_254_740_992.0, 9_007_199_254_740_992.0),
            ParamType::Real32 | ParamType::Real64 => (f64::NEG_INFINITY, f64::INFINITY),
        }
    }
}

/// How integers travel in `param_value` (module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, TS)]
#[serde(rename_all = "snake_case")]
pub enum ParamEncoding {
    /// The integer's bytes are the float's bytes (PX4).
    Bytewise,
    /// The float is the integer's value (ArduPilot).
    CCast,
}

impl ParamEncoding {
    /// The encoding AUTOPILOT_VERSION's `capabilities` announce; `None` when neither bit is
    /// set. Byte-wise wins if a confused autopilot sets both (PX4 sets byte-wise).
    pub fn from_capabilities(capabilities: u64) -> Option<ParamEncoding> {
        if capabilities & MAV_PROTOCOL_CAPABILITY_PARAM_ENCODE_BYTEWISE != 0 {
            Some(ParamEncoding::Bytewise)
        } else if capabilities & MAV_PROTOCOL_CAPABILITY_PARAM_ENCODE_C_CAST != 0 {
            Some(ParamEncoding::CCast)
        } else {
            None
        }
    }

    /// The encoding to assume before (or without) AUTOPILOT_VERSION, from HEARTBEAT's
    /// `autopilot`: byte-wise for PX4 (MAV_AUTOPILOT_PX4, 12), C-cast for the others, as
    /// QGroundControl does.
    pub fn for_autopilot(autopilot: u8) -> ParamEncoding {
        if autopilot == super::messages::MAV_AUTOPILOT_PX4 {
            ParamEncoding::Bytewise
        } else {
            ParamEncoding::CCast
        }
    }
}

/// The value that `param_value` (the float as received) of type `param_type` carries.
/// Never fails: every bit pattern is some value of every type (for REAL32 and for C-cast
/// integers possibly a NaN or an infinity, which the caller may refuse).
pub fn decode_value(param_value: f32, param_type: ParamType, encoding: ParamEncoding) -> f64 {
    let bits = param_value.to_bits();
    match (encoding, param_type) {
        (_, ParamType::Real32 | ParamType::Real64) => shortest(param_value),
        (ParamEncoding::CCast, _) => f64::from(param_value).trunc(),
        (ParamEncoding::Bytewise, t) => {
            let [b0, b1, ..] = bits.to_le_bytes();
            match t {
                ParamType::Uint8 => f64::from(b0),
                ParamType::Int8 => f64::from(b0 as i8),
                ParamType::Uint16 => f64::from(u16::from_le_bytes([b0, b1])),
                ParamType::Int16 => f64::from(i16::from_le_bytes([b0, b1])),
                ParamType::Uint32 | ParamType::Uint64 => f64::from(bits),
                _ => f64::from(bits as i32),
            }
        }
    }
}

/// The `f64` of the shortest decimal that reads back to `x` as a float32.
fn shortest(x: f32) -> f64 {
    if !x.is_finite() {
        return f64::from(x);
    }
    // Rust's float formatting is the shortest round-trip representation.
    x.to_string().parse::<f64>().unwrap_or(f64::from(x))
}

/// `param_value` for `value` of type `param_type`: an integer type needs an integer in its
/// range (exact in a float for C-cast, and within 32 bits byte-wise); a float type needs a
/// finite value within float32's range, which is rounded to the nearest float32.
pub fn encode_value(
    value: f64,
    param_type: ParamType,
    encoding: ParamEncoding,
) -> Result<f32, ParamValueError> {
    let bad = |reason| Err(ParamValueError::Unsendable { value, param_type, encoding, reason });
    if !value.is_finite() {
        return bad(ValueProblem::NotFinite);
    }
    if !param_type.is_integer() {
        let f = value as f32;
        return if f.is_finite() { Ok(f) } else { bad(ValueProblem::OutOfRange) };
    }
    let (lo, hi) = param_type.range();
    if value.fract() != 0.0 {
        return bad(ValueProblem::NotAnInteger);
    }
    if value < lo || value > hi {
        return bad(ValueProblem::OutOfRange);
    }
    match encoding {
        ParamEncoding::CCast => {
            let f = value as f32;
            if f64::from(f) == value {
                Ok(f)
            } else {
                bad(ValueProblem::NotExact)
            }
        }
        ParamEncoding::Bytewise => {
            let bits: u32 = match param_type {
                ParamType::Uint8 | ParamType::Uint16 | ParamType::Uint32 => value as u32,
                ParamType::Int8 => u32::from(value as i8 as u8),
                ParamType::Int16 => u32::from(value as i16 as u16),
                ParamType::Int32 => value as i32 as u32,
                ParamType::Uint64 if value <= f64::from(u32::MAX) => value as u32,
                ParamType::Int64 if (f64::from(i32::MIN)..=f64::from(i32::MAX)).contains(&value) => {
                    value as i32 as u32
                }
                _ => return bad(ValueProblem::NotExact),
            };
            Ok(f32::from_bits(bits))
        }
    }
}

/// Why a value cannot be sent.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, TS)]
#[serde(rename_all = "snake_case")]
pub enum ValueProblem {
    /// NaN or infinite.
    NotFinite,
    /// A fraction for an integer type.
    NotAnInteger,
    /// Outside the type's range.
    OutOfRange,
    /// The encoding cannot carry it exactly (C-cast beyond 2²⁴, 64 bits byte-wise).
    NotExact,
}

crate::messages! {
    /// A value that cannot be written as a parameter of its type.
    #[derive(Debug, Clone, Copy, PartialEq)]
    pub enum ParamValueError about Link impl Error {
        /// The value does not fit the parameter's type or the autopilot's encoding.
        Unsendable {
            /// The value given.
            value: f64,
            /// Its type.
            param_type: ParamType,
            /// The autopilot's encoding.
            encoding: ParamEncoding,
            /// What is wrong with it.
            reason: ValueProblem,
        } => "mavlink.param_value",
            let type_name = type_name(*param_type);
            let (encoding_en, encoding_zh) = encoding_name(*encoding);
            let (reason_en, reason_zh) = reason_text(*reason);
            en: "{value} cannot be sent as a {type_name} parameter ({encoding_en}): {reason_en}",
            zh: "{value} 无法作为 {type_name} 参数发送（{encoding_zh}）：{reason_zh}",
            params { "value" => *value, "type" => type_name };
    }
}

fn type_name(t: ParamType) -> &'static str {
    match t {
        ParamType::Uint8 => "UINT8",
        ParamType::Int8 => "INT8",
        ParamType::Uint16 => "UINT16",
        ParamType::Int16 => "INT16",
        ParamType::Uint32 => "UINT32",
        ParamType::Int32 => "INT32",
        ParamType::Uint64 => "UINT64",
        ParamType::Int64 => "INT64",
        ParamType::Real32 => "REAL32",
        ParamType::Real64 => "REAL64",
    }
}

fn encoding_name(e: ParamEncoding) -> (&'static str, &'static str) {
    match e {
        ParamEncoding::Bytewise => ("byte-wise", "按字节"),
        ParamEncoding::CCast => ("C-cast", "C 强制转换"),
    }
}

fn reason_text(r: ValueProblem) -> (&'static str, &'static str) {
    match r {
        ValueProblem::NotFinite => ("it is not a finite number; give a number", "它不是有限数值；请给出数值"),
        ValueProblem::NotAnInteger => {
            ("the type is an integer; give a whole number", "该类型为整数；请给出整数")
        }
        ValueProblem::OutOfRange => {
            ("it is outside the type's range; check the value", "它超出该类型的范围；请检查数值")
        }
        ValueProblem::NotExact => (
            "the autopilot's encoding cannot carry it exactly; set it on the board's console instead",
            "飞控的编码无法精确表示它；请改在飞控控制台上设置",
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lang::Bilingual;

    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    #[test]
    fn every_type_round_trips_in_both_encodings() {
        let cases: [(ParamType, &[f64]); 10] = [
            (ParamType::Uint8, &[0.0, 1.0, 255.0]),
            (ParamType::Int8, &[-128.0, -1.0, 0.0, 127.0]),
            (ParamType::Uint16, &[0.0, 65_535.0]),
            (ParamType::Int16, &[-32_768.0, -2.0, 32_767.0]),
            (ParamType::Uint32, &[0.0, 16_777_216.0, 4_294_967_295.0]),
            (ParamType::Int32, &[-2_147_483_648.0, -5_000_000.0, -1.0, 1_310_988.0, 2_147_483_647.0]),
            (ParamType::Uint64, &[0.0, 4_294_967_295.0]),
            (ParamType::Int64, &[-2_147_483_648.0, -1.0, 5.0]),
            (ParamType::Real32, &[-0.006, 0.992, 1e-30, -3.0e38]),
            (ParamType::Real64, &[0.25, -1.5]),
        ];
        for (t, values) in cases {
            assert_eq!(ParamType::from_code(t.code()), Some(t));
            for &v in values {
                let b = encode_value(v, t, ParamEncoding::Bytewise).expect("fits byte-wise");
                assert_eq!(decode_value(b, t, ParamEncoding::Bytewise), v, "{t:?} {v} byte-wise");
                if !t.is_integer() || v.abs() <= 16_777_216.0 {
                    let c = encode_value(v, t, ParamEncoding::CCast).expect("fits C-cast");
                    assert_eq!(decode_value(c, t, ParamEncoding::CCast), v, "{t:?} {v} C-cast");
                }
            }
        }
        assert_eq!(ParamType::from_code(0), None);
        assert_eq!(ParamType::from_code(11), None);
    }

    #[test]
    fn bytewise_integers_are_the_floats_bytes() {
        let minus_one = encode_value(-1.0, ParamType::Int32, ParamEncoding::Bytewise).expect("fits");
        assert_eq!(minus_one.to_bits(), 0xFFFF_FFFF);
        assert!(minus_one.is_nan());
        let small = encode_value(-2.0, ParamType::Int8, ParamEncoding::Bytewise).expect("fits");
        assert_eq!(small.to_bits(), 0x0000_00FE);
        // Only the type's own bytes count on the way in.
        assert_eq!(decode_value(f32::from_bits(0xABCD_00FE), ParamType::Int8, ParamEncoding::Bytewise), -2.0);
        assert_eq!(
            decode_value(f32::from_bits(0xABCD_8000), ParamType::Int16, ParamEncoding::Bytewise),
            -32768.0
        );
        // The same bits read C-cast are a tiny float, which truncates to 0.
        assert_eq!(decode_value(f32::from_bits(5), ParamType::Int32, ParamEncoding::CCast), 0.0);
        assert_eq!(decode_value(5.0, ParamType::Int32, ParamEncoding::CCast), 5.0);
    }

    #[test]
    fn floats_read_as_their_shortest_decimal() {
        assert_eq!(decode_value(-0.006, ParamType::Real32, ParamEncoding::Bytewise), -0.006);
        assert_eq!(decode_value(0.992, ParamType::Real32, ParamEncoding::CCast), 0.992);
        assert!(decode_value(f32::NAN, ParamType::Real32, ParamEncoding::CCast).is_nan());
    }

    #[test]
    fn values_that_cannot_travel_are_refused_with_the_reason() {
        let e = |v: f64, t, enc| match encode_value(v, t, enc).expect_err("refused") {
            ParamValueError::Unsendable { reason, .. } => reason,
        };
        assert_eq!(e(1.5, ParamType::Int32, ParamEncoding::Bytewise), ValueProblem::NotAnInteger);
        assert_eq!(e(256.0, ParamType::Uint8, ParamEncoding::Bytewise), ValueProblem::OutOfRange);
        assert_eq!(e(-1.0, ParamType::Uint32, ParamEncoding::CCast), ValueProblem::OutOfRange);
        assert_eq!(e(16_777_217.0, ParamType::Int32, ParamEncoding::CCast), ValueProblem::NotExact);
        assert_eq!(e(5e9, ParamType::Uint64, ParamEncoding::Bytewise), ValueProblem::NotExact);
        assert_eq!(e(f64::NAN, ParamType::Real32, ParamEncoding::Bytewise), ValueProblem::NotFinite);
        assert_eq!(e(1e39, ParamType::Real32, ParamEncoding::Bytewise), ValueProblem::OutOfRange);
        let err = encode_value(1.5, ParamType::Int32, ParamEncoding::Bytewise).expect_err("refused");
        assert!(err.to_string().contains("INT32") && err.zh().contains("整数"), "{err}");
        assert_eq!(err.code(), "mavlink.param_value");
    }

    #[test]
    fn the_capabilities_choose_the_encoding() {
        assert_eq!(
            ParamEncoding::from_capabilities(1 | 4 | 8 | 16 | 32 | 64 | 128 | 1024 | 8192),
            Some(ParamEncoding::Bytewise)
        );
        assert_eq!(ParamEncoding::from_capabilities(131_072 | 4), Some(ParamEncoding::CCast));
        assert_eq!(ParamEncoding::from_capabilities(4), None);
        assert_eq!(ParamEncoding::for_autopilot(12), ParamEncoding::Bytewise);
        assert_eq!(ParamEncoding::for_autopilot(3), ParamEncoding::CCast);
    }
}
