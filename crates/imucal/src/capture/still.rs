//! Still intervals of a continuous recording, found as imu_tk finds them (Tedaldi, Pretto and
//! Menegatti, ICRA 2014; `imu_tk::staticIntervalsDetector`): the sample variance of each
//! axis over a centred window of [`window`](StillRule::window) records, its norm against a
//! threshold, and each run of records below it an interval. The threshold is a multiple of
//! the same norm over the recording's first still period ([`StillRule::initial_s`], 30 s in
//! imu_tk), the multiple chosen by the caller (imu_tk tries 2 to 10 and keeps the one whose
//! calibration costs least).
//!
//! The window's sums are kept running, so the pass is linear in the records whatever the
//! window (imu_tk recomputes each window: records × window).

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};
use ts_rs::TS;

/// Records `start..=end` of a recording, in which the sensor did not move.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, TS)]
pub struct StillInterval {
    pub start: usize,
    pub end: usize,
}

impl StillInterval {
    /// The number of records.
    pub fn len(&self) -> usize {
        self.end + 1 - self.start
    }

    /// Never: an interval holds at least its first record.
    pub fn is_empty(&self) -> bool {
        false
    }
}

/// How still intervals are told apart from motion.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, TS)]
#[serde(default)]
pub struct StillRule {
    /// Records in the variance window (made odd and at least 11, as imu_tk does).
    pub window: usize,
    /// The first still period whose variance sets the scale (s).
    pub initial_s: f64,
}

impl Default for StillRule {
    /// imu_tk's: a window of 101 records, an initial period of 30 s.
    fn default() -> Self {
        StillRule { window: 101, initial_s: 30.0 }
    }
}

impl StillRule {
    /// The window as imu_tk uses it: odd, at least 11.
    fn odd_window(&self) -> usize {
        self.window.max(11) | 1
    }
}

/// `‖(var x, var y, var z)‖` of `values`, the sample variance (over `n − 1`); `NaN` for
/// fewer than two.
pub fn variance_norm(values: &[Vector3<f64>]) -> f64 {
    let mut sums = WindowSums::new(values.first().copied().unwrap_or_else(Vector3::zeros));
    values.iter().for_each(|v| sums.add(v));
    sums.variance_norm()
}

/// The variance norm of the records of the first `rule.initial_s` seconds at `rate_hz`.
pub fn initial_variance_norm(values: &[Vector3<f64>], rate_hz: f64, rule: &StillRule) -> f64 {
    let records = ((rule.initial_s * rate_hz).round() as usize).clamp(2, values.len().max(2));
    variance_norm(&values[..records.min(values.len())])
}

/// The still intervals of `values` under `threshold` (a variance norm, in the values'
/// unit squared), in order; none when the recording is not longer than the window.
pub fn still_intervals(values: &[Vector3<f64>], threshold: f64, rule: &StillRule) -> Vec<StillInterval> {
    let window = rule.odd_window();
    let h = window / 2;
    let mut intervals = Vec::new();
    if window >= values.len() {
        return intervals;
    }
    let mut sums = WindowSums::new(values[0]);
    values[..window].iter().for_each(|v| sums.add(v));
    let mut start = None;
    for i in h..values.len() - h {
        if i > h {
            sums.remove(&values[i - h - 1]);
            sums.add(&values[i + h]);
        }
        let still = sums.variance_norm() < threshold;
        match (start, still) {
            (None, true) => start = Some(i),
            (Some(s), false) => {
                intervals.push(StillInterval { start: s, end: i - 1 });
                start = None;
            }
            _ => {}
        }
    }
    if let Some(s) = start {
        intervals.push(StillInterval { start: s, end: values.len() - h - 1 });
    }
    intervals
}

/// Running sums of a window's values, taken from a reference value so that an
/// accelerometer's 9.8 m/s² does not drown its noise in rounding (also the live gyroscope
/// capture's, [`super::gyro`]).
#[derive(Debug, Clone)]
pub(super) struct WindowSums {
    origin: Vector3<f64>,
    n: usize,
    sum: Vector3<f64>,
    squares: Vector3<f64>,
}

impl WindowSums {
    pub(super) fn new(origin: Vector3<f64>) -> Self {
        WindowSums { origin, n: 0, sum: Vector3::zeros(), squares: Vector3::zeros() }
    }

    pub(super) fn add(&mut self, v: &Vector3<f64>) {
        let d = v - self.origin;
        self.n += 1;
        self.sum += d;
        self.squares += d.component_mul(&d);
    }

    pub(super) fn remove(&mut self, v: &Vector3<f64>) {
        let d = v - self.origin;
        self.n -= 1;
        self.sum -= d;
        self.squares -= d.component_mul(&d);
    }

    pub(super) fn variance_norm(&self) -> f64 {
        if self.n < 2 {
            return f64::NAN;
        }
        let n = self.n as f64;
        let variance = (self.squares - self.sum.component_mul(&self.sum) / n) / (n - 1.0);
        variance.map(|v| v.max(0.0)).norm()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::simulate::Rng;

    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    /// imu_tk's detector as written there: each window's variance computed afresh.
    fn imu_tk_intervals(values: &[Vector3<f64>], threshold: f64, window: usize) -> Vec<(usize, usize)> {
        let h = window / 2;
        let variance = |a: usize, b: usize| {
            let n = (b - a + 1) as f64;
            let mean = values[a..=b].iter().sum::<Vector3<f64>>() / n;
            (values[a..=b].iter().map(|v| (v - mean).component_mul(&(v - mean))).sum::<Vector3<f64>>()
                / (n - 1.0))
                .norm()
        };
        let (mut out, mut start) = (Vec::new(), None);
        for i in h..values.len() - h {
            let norm = variance(i - h, i + h);
            match start {
                None if norm < threshold => start = Some(i),
                Some(s) if norm >= threshold => {
                    out.push((s, i - 1));
                    start = None;
                }
                _ => {}
            }
        }
        if let Some(s) = start {
            out.push((s, values.len() - h - 1));
        }
        out
    }

    /// Still for `still` records, then turning for `turn`, `times` times; noise σ = 0.02.
    fn session(
        still: usize,
        turn: usize,
        times: usize,
        seed: u64,
    ) -> (Vec<Vector3<f64>>, Vec<(usize, usize)>) {
        let mut rng = Rng::new(seed);
        let (mut values, mut truth) = (Vec::new(), Vec::new());
        let mut direction = Vector3::new(0.0, 0.0, -9.81);
        for k in 0..times {
            truth.push((values.len(), values.len() + still - 1));
            for _ in 0..still {
                values.push(direction + 0.02 * rng.normal3());
            }
            if k + 1 == times {
                break;
            }
            let next = Vector3::new(rng.normal(), rng.normal(), rng.normal()).normalize() * 9.81;
            for j in 0..turn {
                let t = (j + 1) as f64 / turn as f64;
                values.push((direction * (1.0 - t) + next * t).normalize() * 9.81 + 0.02 * rng.normal3());
            }
            direction = next;
        }
        (values, truth)
    }

    #[test]
    fn running_sums_find_what_imu_tk_finds() {
        let (values, _) = session(400, 150, 8, 1);
        let rule = StillRule::default();
        let threshold = 4.0 * initial_variance_norm(&values, 100.0, &StillRule { initial_s: 3.0, ..rule });
        let ours: Vec<(usize, usize)> =
            still_intervals(&values, threshold, &rule).iter().map(|i| (i.start, i.end)).collect();
        assert_eq!(ours, imu_tk_intervals(&values, threshold, 101));
        assert_eq!(ours.len(), 8);
    }

    #[test]
    fn each_still_period_is_found_within_half_a_window() {
        let (values, truth) = session(500, 200, 12, 2);
        let rule = StillRule { window: 51, initial_s: 5.0 };
        let threshold = 3.0 * initial_variance_norm(&values, 100.0, &rule);
        let found = still_intervals(&values, threshold, &rule);
        assert_eq!(found.len(), truth.len(), "{found:?}");
        for (f, (start, end)) in found.iter().zip(&truth) {
            // A window that reaches well into a turn is not still; the turn's first slow
            // records may pass for still: within a window of the true bounds either way.
            assert!(
                f.start.abs_diff(*start) <= 51 && f.end.abs_diff(*end) <= 51,
                "{f:?} against {start}..{end}"
            );
        }
    }

    #[test]
    fn short_or_flat_recordings_are_not_a_problem() {
        let rule = StillRule::default();
        assert!(still_intervals(&[Vector3::zeros(); 50], 1.0, &rule).is_empty());
        let flat = vec![Vector3::new(0.0, 0.0, 9.81); 500];
        assert_eq!(still_intervals(&flat, 1e-9, &rule), vec![StillInterval { start: 50, end: 449 }]);
        assert!(variance_norm(&flat[..1]).is_nan());
        assert_eq!(variance_norm(&flat), 0.0);
        // The window is made odd and at least 11.
        assert_eq!(StillRule { window: 4, ..rule }.odd_window(), 11);
        assert_eq!(StillRule { window: 100, ..rule }.odd_window(), 101);
    }
}
