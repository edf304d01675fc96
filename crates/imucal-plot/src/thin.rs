//! Thinning long data before drawing: a figure never draws more points than a screen shows.
//!
//! - [`envelope`] for residuals: per bucket of consecutive values its minimum and maximum,
//!   so every outlier stays visible however long the series is.
//! - [`decimate`] for series and clouds: every `step`-th value and the last.

/// At most this many points per curve.
pub const MAX_CURVE: usize = 1500;

/// At most this many points per point cloud.
pub const MAX_CLOUD: usize = 3000;

/// The positions a decimated series of `len` values keeps, at most `max` (at least 2) of
/// them: `0, step, 2 step, …` and always the last. All of them when `len <= max`.
pub fn decimate(len: usize, max: usize) -> Vec<usize> {
    let max = max.max(2);
    if len <= max {
        return (0..len).collect();
    }
    // floor((len − 1) / step) + 1 ≤ max, and one more only when the last was not hit, in
    // which case the floor is at most max − 2.
    let step = (len - 1).div_ceil(max - 1);
    let mut kept: Vec<usize> = (0..len).step_by(step).collect();
    if kept.last() != Some(&(len - 1)) {
        kept.push(len - 1);
    }
    kept
}

/// At most `max` (at least 2) `(position, value)` pairs that draw like `values`: all the
/// finite values when they fit; otherwise `values` cut into `max / 2` buckets of
/// consecutive values, each giving its minimum and its maximum (once when they are the
/// same value), in order of position. Non-finite values are left out.
pub fn envelope(values: &[f64], max: usize) -> Vec<(usize, f64)> {
    let max = max.max(2);
    if values.len() <= max {
        return values.iter().copied().enumerate().filter(|(_, v)| v.is_finite()).collect();
    }
    let size = values.len().div_ceil(max / 2);
    let mut out = Vec::with_capacity(max);
    for (b, bucket) in values.chunks(size).enumerate() {
        let start = b * size;
        let mut lo: Option<(usize, f64)> = None;
        let mut hi: Option<(usize, f64)> = None;
        for (i, &v) in bucket.iter().enumerate() {
            if !v.is_finite() {
                continue;
            }
            if lo.is_none_or(|(_, m)| v < m) {
                lo = Some((start + i, v));
            }
            if hi.is_none_or(|(_, m)| v > m) {
                hi = Some((start + i, v));
            }
        }
        match (lo, hi) {
            (Some(a), Some(b)) if a.0 == b.0 => out.push(a),
            (Some(a), Some(b)) if a.0 < b.0 => out.extend([a, b]),
            (Some(a), Some(b)) => out.extend([b, a]),
            _ => {}
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A small seeded generator (SplitMix64) for test data.
    fn values(seed: u64, n: usize) -> Vec<f64> {
        let mut s = seed;
        (0..n)
            .map(|_| {
                s = s.wrapping_add(0x9E37_79B9_7F4A_7C15);
                let mut z = s;
                z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
                z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
                ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64 - 0.5
            })
            .collect()
    }

    #[test]
    fn short_inputs_are_kept_whole() {
        assert_eq!(decimate(10, MAX_CURVE), (0..10).collect::<Vec<_>>());
        let v = values(1, 10);
        let e = envelope(&v, MAX_CURVE);
        assert_eq!(e.len(), 10);
        assert!(e.iter().all(|&(i, x)| v[i] == x));
        assert!(decimate(0, 5).is_empty());
        assert!(envelope(&[], 5).is_empty());
    }

    #[test]
    fn decimation_keeps_ends_and_bound_for_every_length() {
        for max in [2, 3, 7, 100, MAX_CURVE] {
            for len in (max..max * 3 + 5).chain([1_000_003]) {
                let kept = decimate(len, max);
                assert!(kept.len() <= max, "len {len} max {max}: {}", kept.len());
                assert!(kept.len() >= max / 2, "len {len} max {max}: only {}", kept.len());
                assert_eq!(kept.first(), Some(&0));
                assert_eq!(kept.last(), Some(&(len - 1)));
                assert!(kept.windows(2).all(|w| w[0] < w[1]));
            }
        }
    }

    #[test]
    fn the_envelope_keeps_every_outlier_and_the_bound() {
        let n = 1_000_000;
        let mut v = values(7, n);
        // Spikes anywhere, one in the first and one in the last bucket.
        let spikes = [0, 123_457, 500_001, 777_777, n - 1];
        for (k, &i) in spikes.iter().enumerate() {
            v[i] = if k % 2 == 0 { 40.0 + k as f64 } else { -40.0 - k as f64 };
        }
        v[42] = f64::NAN;
        let e = envelope(&v, MAX_CURVE);
        assert!(e.len() <= MAX_CURVE, "{}", e.len());
        for &i in &spikes {
            assert!(e.contains(&(i, v[i])), "spike at {i} lost");
        }
        assert!(e.windows(2).all(|w| w[0].0 < w[1].0), "positions in order");
        assert!(e.iter().all(|&(i, x)| v[i] == x && x.is_finite()));
        // Every value lies within the envelope of its bucket.
        let size = n.div_ceil(MAX_CURVE / 2);
        for (b, bucket) in v.chunks(size).enumerate() {
            let kept: Vec<f64> = e.iter().filter(|(i, _)| i / size == b).map(|&(_, x)| x).collect();
            let lo = kept.iter().copied().fold(f64::INFINITY, f64::min);
            let hi = kept.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            assert!(bucket.iter().filter(|x| x.is_finite()).all(|&x| lo <= x && x <= hi), "bucket {b}");
        }
    }

    #[test]
    fn a_constant_bucket_gives_one_point() {
        let e = envelope(&[1.0; 100], 10);
        assert_eq!(e.len(), 5);
    }
}
