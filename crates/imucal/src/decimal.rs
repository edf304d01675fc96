//! Decimal text to `f64`, exactly as `str::parse::<f64>` reads it: the same accepted
//! syntax and the same correctly rounded value (to nearest, ties to even), without the
//! standard parser's table of 128-bit powers of five (10 KB that gzip cannot shrink, most
//! of what reading numbers costs in the page's wasm).
//!
//! Accepted: an optional sign, then `inf`, `infinity` or `nan` in any case, or digits with
//! an optional `.` (a digit on at least one side) and an optional exponent (`e` or `E`, an
//! optional sign, digits). Nothing else, no spaces.
//!
//! The value `w · 10^e` is rounded in integers. Every number a logger or a spreadsheet
//! writes has at most 19 significant digits and a small exponent, and takes a fast path:
//! Clinger's (1990) for `w < 2^53` and `|e| ≤ 22` (one exact floating-point operation),
//! else the exact product `w · 10^e` in 128 bits, or the quotient `w · 2^t / 10^−e` with at
//! least 56 bits and its remainder as a sticky bit, each followed by one correctly rounded
//! conversion. Anything else is divided out in big integers to 53 bits plus a round bit and
//! a sticky bit, the textbook exact method (Clinger 1990, "How to read floating point
//! numbers accurately").

use std::cmp::Ordering;

/// Significant digits kept. A longer mantissa is cut here and a nonzero digit appended,
/// which cannot change the rounding: a point halfway between two doubles has at most 767
/// significant digits.
const MAX_DIGITS: usize = 800;

/// Exponents beyond this give infinity or zero whatever the digits; the cap keeps the
/// arithmetic in range.
const EXPONENT_CAP: i64 = 1 << 40;

/// The number `text` spells, or `None` where `text.parse::<f64>()` is an error.
///
/// ```
/// use imucal::decimal::parse_f64;
/// assert_eq!(parse_f64("-0.006"), Some(-0.006));
/// assert_eq!(parse_f64("9.80665e0"), "9.80665".parse().ok());
/// assert_eq!(parse_f64("1e"), None);
/// ```
pub fn parse_f64(text: &str) -> Option<f64> {
    let (negative, body) = match text.as_bytes().first() {
        Some(b'-') => (true, &text[1..]),
        Some(b'+') => (false, &text[1..]),
        _ => (false, text),
    };
    let magnitude = if let Some(d) = decimal(body.as_bytes()) {
        value(&d)
    } else if body.eq_ignore_ascii_case("inf") || body.eq_ignore_ascii_case("infinity") {
        f64::INFINITY
    } else if body.eq_ignore_ascii_case("nan") {
        f64::NAN
    } else {
        return None;
    };
    Some(if negative { -magnitude } else { magnitude })
}

/// A decimal as read: `(lead · 10^rest.len() + rest) · 10^exponent`, where `lead` holds the
/// first 19 significant digits and `rest` (rarely filled) any further ones.
struct Decimal {
    lead: u64,
    rest: Vec<u8>,
    /// Significant digits in `lead` and `rest`.
    count: usize,
    exponent: i64,
}

fn decimal(s: &[u8]) -> Option<Decimal> {
    let mut d = Decimal { lead: 0, rest: Vec::new(), count: 0, exponent: 0 };
    let (mut any_digit, mut point, mut truncated) = (false, false, false);
    let mut i = 0;
    while let Some(&c) = s.get(i) {
        match c {
            b'0'..=b'9' => {
                any_digit = true;
                if point {
                    d.exponent -= 1;
                }
                if d.count == MAX_DIGITS {
                    d.exponent += 1;
                    truncated |= c != b'0';
                } else if c != b'0' || d.count > 0 {
                    if d.count < 19 {
                        d.lead = d.lead * 10 + u64::from(c - b'0');
                    } else {
                        d.rest.push(c - b'0');
                    }
                    d.count += 1;
                }
            }
            b'.' if !point => point = true,
            _ => break,
        }
        i += 1;
    }
    if !any_digit {
        return None;
    }
    if let Some(&c) = s.get(i) {
        if c != b'e' && c != b'E' {
            return None;
        }
        i += 1;
        let negative = s.get(i) == Some(&b'-');
        if matches!(s.get(i), Some(b'-' | b'+')) {
            i += 1;
        }
        let start = i;
        let mut e: i64 = 0;
        while let Some(&c @ b'0'..=b'9') = s.get(i) {
            e = (e * 10 + i64::from(c - b'0')).min(EXPONENT_CAP);
            i += 1;
        }
        if i == start || i < s.len() {
            return None;
        }
        d.exponent += if negative { -e } else { e };
    }
    if truncated {
        d.rest.push(1);
        d.count += 1;
        d.exponent -= 1;
    }
    Some(d)
}

/// The powers of ten that are exact doubles.
const POW10: [f64; 23] = [
    1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18,
    1e19, 1e20, 1e21, 1e22,
];

/// `2^k` for `-1022 ≤ k ≤ 1023`.
fn pow2(k: i64) -> f64 {
    f64::from_bits(((1023 + k) as u64) << 52)
}

/// The decimal rounded to nearest, ties to even.
fn value(d: &Decimal) -> f64 {
    let (w, n, exponent) = (d.lead, d.count as i64, d.exponent);
    if n == 0 {
        return 0.0;
    }
    // The value lies in [10^(n−1+exponent), 10^(n+exponent)).
    if n + exponent > 310 {
        return f64::INFINITY;
    }
    if n + exponent < -324 {
        return 0.0;
    }
    if n <= 19 {
        if w < 1 << 53 && (-22..=22).contains(&exponent) {
            // Clinger's fast path: w and 10^|exponent| are exact doubles, one operation rounds.
            let power = POW10[exponent.unsigned_abs() as usize];
            return if exponent < 0 { w as f64 / power } else { w as f64 * power };
        }
        if (0..=19).contains(&exponent) {
            // Exact in 128 bits; the conversion rounds once.
            return (u128::from(w) * 10u128.pow(exponent as u32)) as f64;
        }
        if (-21..0).contains(&exponent) {
            return quotient(w, exponent.unsigned_abs() as u32);
        }
    }
    exact(d)
}

/// `w / 10^k` for `1 ≤ k ≤ 21` in 64-bit integers: `w · 2^t / 5^k` (5^21 < 2^49) by long
/// division 15 bits at a time, with `t` chosen for a quotient of at least 56 bits, so that the
/// remainder can only matter as a sticky bit below the round bit; then one correctly rounded
/// conversion, and the exact scaling by `2^−(t+k)`.
fn quotient(w: u64, k: u32) -> f64 {
    let m = 5u64.pow(k);
    let t = (56 + m.ilog2() as i64 - w.ilog2() as i64).max(0);
    let (mut q, mut r) = (w / m, w % m);
    let mut left = t;
    while left > 0 {
        let step = left.min(15);
        r <<= step;
        q = (q << step) | (r / m);
        r %= m;
        left -= step;
    }
    (q | u64::from(r != 0)) as f64 * pow2(-t - i64::from(k))
}

/// The general case in big integers: `p / q` with `p` the digits times `10^max(e, 0)` and
/// `q = 10^max(−e, 0)`.
fn exact(d: &Decimal) -> f64 {
    let mut p = Big(vec![d.lead as u32, (d.lead >> 32) as u32]);
    p.trim();
    for &digit in &d.rest {
        p.mul_add(10, u32::from(digit));
    }
    let mut q = Big(vec![1]);
    let scaled = if d.exponent > 0 { &mut p } else { &mut q };
    for _ in 0..d.exponent.unsigned_abs() {
        scaled.mul_add(10, 0);
    }
    // floor(log2(p / q)) is `estimate` or `estimate + 1`; 2^u is the unit in the last place
    // (at least 2^−1074, where the subnormals end).
    let estimate = p.bits() - q.bits() - 1;
    let mut u = (estimate - 52).max(-1074);
    // m = floor(p / (q · 2^(u−1))): the mantissa and one round bit, below 2^55.
    let (numerator, denominator) = if u < 1 { (p.shl(1 - u), q) } else { (p, q.shl(u - 1)) };
    let (mut m, rest) = divide(numerator, &denominator);
    let mut sticky = !rest.0.is_empty();
    if m >= 1 << 54 {
        sticky |= m & 1 != 0;
        m >>= 1;
        u += 1;
    }
    let round = m & 1 != 0;
    m >>= 1;
    if round && (sticky || m & 1 != 0) {
        m += 1;
    }
    if m == 1 << 53 {
        m >>= 1;
        u += 1;
    }
    if u > 1023 - 52 {
        return f64::INFINITY;
    }
    if m < 1 << 52 {
        f64::from_bits(m) // subnormal: u = −1074
    } else {
        f64::from_bits((((u + 1075) as u64) << 52) | (m - (1 << 52)))
    }
}

/// `numerator / denominator` for a quotient below 2^55, and the remainder.
fn divide(mut numerator: Big, denominator: &Big) -> (u64, Big) {
    let mut quotient = 0;
    for bit in (0..55).rev() {
        let shifted = denominator.shl(bit);
        if numerator.cmp(&shifted) != Ordering::Less {
            numerator.sub(&shifted);
            quotient |= 1 << bit;
        }
    }
    (quotient, numerator)
}

/// A natural number in base 2^32, least significant limb first, no zero limb on top.
struct Big(Vec<u32>);

impl Big {
    /// `self · m + a`.
    fn mul_add(&mut self, m: u32, a: u32) {
        let mut carry = u64::from(a);
        for limb in &mut self.0 {
            let x = u64::from(*limb) * u64::from(m) + carry;
            *limb = x as u32;
            carry = x >> 32;
        }
        if carry != 0 {
            self.0.push(carry as u32);
        }
    }

    fn bits(&self) -> i64 {
        self.0.last().map_or(0, |top| 32 * self.0.len() as i64 - i64::from(top.leading_zeros()))
    }

    /// `self · 2^k`.
    fn shl(&self, k: i64) -> Big {
        let (limbs, bits) = ((k / 32) as usize, (k % 32) as u32);
        let mut out = vec![0; limbs];
        let mut carry = 0;
        for &limb in &self.0 {
            out.push((limb << bits) | carry);
            carry = if bits == 0 { 0 } else { limb >> (32 - bits) };
        }
        if carry != 0 {
            out.push(carry);
        }
        Big(out)
    }

    fn cmp(&self, other: &Big) -> Ordering {
        self.0.len().cmp(&other.0.len()).then_with(|| self.0.iter().rev().cmp(other.0.iter().rev()))
    }

    /// `self − other`, for `other ≤ self`.
    fn sub(&mut self, other: &Big) {
        let mut borrow = false;
        for (i, limb) in self.0.iter_mut().enumerate() {
            let (x, b1) = limb.overflowing_sub(other.0.get(i).copied().unwrap_or(0));
            let (x, b2) = x.overflowing_sub(u32::from(borrow));
            *limb = x;
            borrow = b1 || b2;
        }
        self.trim();
    }

    fn trim(&mut self) {
        while self.0.last() == Some(&0) {
            self.0.pop();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn same(text: &str) {
        let want = text.parse::<f64>().ok();
        let got = parse_f64(text);
        assert_eq!(got.map(f64::to_bits), want.map(f64::to_bits), "{text:?}: {got:?} vs {want:?}");
    }

    #[test]
    fn syntax_is_the_standard_parsers() {
        for text in [
            "",
            "+",
            "-",
            ".",
            "e",
            "e5",
            ".e5",
            "1e",
            "1e+",
            "1e-",
            "1.e5",
            ".5",
            "5.",
            "+.5",
            "-5.",
            "1.2.3",
            "1e5.0",
            " 1",
            "1 ",
            "1_0",
            "0x10",
            "1f",
            "١",
            "inf",
            "-inf",
            "+inf",
            "INF",
            "Infinity",
            "-infinity",
            "infinit",
            "infx",
            "nan",
            "NaN",
            "-nan",
            "+NAN",
            "nana",
            "00",
            "-0",
            "+0.0e-0",
            "1E5",
            "1e+05",
            "1e-05",
            "0001.2500",
            "--1",
            "+-1",
            "1e--1",
            "∞",
        ] {
            same(text);
        }
    }

    #[test]
    fn hard_values_round_as_the_standard_parser_does() {
        for text in [
            "0.1",
            "0.3",
            "9.81",
            "9007199254740993",
            "9007199254740992.5",
            "9007199254740993.0000000001",
            "18446744073709551615",
            "18446744073709551616",
            "1e23",
            "8.41e21",
            "5e-324",
            "4.9406564584124654e-324",
            "2.4703282292062327e-324",
            "2.4703282292062328e-324",
            "2.4703282292062327208828e-324",
            "2.2250738585072011e-308",
            "2.2250738585072012e-308",
            "2.2250738585072014e-308",
            "1.7976931348623157e308",
            "1.7976931348623158e308",
            "1.7976931348623159e308",
            "1e308",
            "1e309",
            "1e-400",
            "1e400",
            "0e999999999999999999999",
            "1e-99999999999999999999",
            "1e99999999999999999999",
            "123456789012345678901234567890",
            "0.000000000000000000000000000123456789",
            "1.00000000000000011102230246251565404236316680908203125",
            "1.00000000000000011102230246251565404236316680908203124",
            "1.00000000000000011102230246251565404236316680908203126",
            "0.016807123456789012",
            "1.2345678901234567e-5",
            "1.2345678901234567e-6",
            "-0.265",
            "980.665",
        ] {
            same(text);
        }
        let long_half =
            format!("1.00000000000000011102230246251565404236316680908203125{}1", "0".repeat(900));
        same(&long_half);
        same(&format!("1.00000000000000011102230246251565404236316680908203125{}", "0".repeat(900)));
        same(&format!("0.{}1", "0".repeat(400)));
        same(&format!("{}e-700", "9".repeat(1000)));
    }

    #[test]
    fn random_doubles_in_every_notation() {
        // xorshift64*: bit patterns over the whole range, and short decimals as loggers write.
        let mut state = 0x9e37_79b9_7f4a_7c15_u64;
        let mut next = || {
            state ^= state >> 12;
            state ^= state << 25;
            state ^= state >> 27;
            state.wrapping_mul(0x2545_f491_4f6c_dd1d)
        };
        for _ in 0..10_000 {
            let x = f64::from_bits(next());
            let short = (next() % 2_000_000) as f64 / 1e4 - 100.0;
            for v in [x, short, x.abs().sqrt(), 1.0 / x] {
                same(&format!("{v}"));
                same(&format!("{v:?}"));
                same(&format!("{v:e}"));
                same(&format!("{v:.3}"));
                same(&format!("{v:.20e}"));
                same(&format!("{v:.25}"));
            }
            let digits = next() % 10_000_000_000_000_000_000;
            let exponent = (next() % 700) as i64 - 350;
            same(&format!("{digits}e{exponent}"));
            same(&format!("0.{digits}"));
        }
    }
}
