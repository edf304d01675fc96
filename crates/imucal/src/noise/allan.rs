//! The Allan deviation of one axis and the noise figures fitted to it ([module docs](super)).

use nalgebra::{DMatrix, DVector, Vector3};
use serde::Serialize;
use ts_rs::TS;

/// Cluster sizes `m` per decade, log-spaced (each `m` once).
pub const POINTS_PER_DECADE: usize = 10;
/// The fewest clusters a point of the curve averages (`n / m ≥ 9`).
const MIN_CLUSTERS: usize = 9;

crate::messages! {
    /// Why there is no Allan deviation.
    #[derive(Debug, Clone, PartialEq)]
    pub enum NoiseError about File impl Error {
        /// Too short for the shortest curve (two cluster sizes of at least nine clusters each).
        TooFew { samples: usize, needed: usize } => "noise.too_few",
            en: "{samples} samples are too few for an Allan deviation; record at least {needed} (a still period of several minutes)",
            zh: "{samples} 个样本太少，无法计算 Allan 方差；请至少记录 {needed} 个（静止数分钟）";
        /// A value is NaN or infinite.
        NotFinite { index: usize } => "noise.not_finite",
            en: "sample {index} is not a finite number; the recording is damaged there",
            zh: "第 {index} 个样本不是有限数；记录在此处已损坏";
        /// The sample rate is not a positive number.
        BadRate { rate_hz: f64 } => "noise.bad_rate" about Options,
            en: "the sample rate {rate_hz} Hz is not a positive number",
            zh: "采样率 {rate_hz} Hz 不是正数";
    }
}

/// The overlapping Allan deviation of one axis at log-spaced cluster times.
#[derive(Debug, Clone, PartialEq, Serialize, TS)]
pub struct AllanCurve {
    /// Cluster times `τ = m τ₀` (s), increasing.
    pub tau_s: Vec<f64>,
    /// `σ(τ)`, in the unit of the samples.
    pub deviation: Vec<f64>,
    /// The estimate's relative uncertainty, `1 / √(2 (n/m − 1))`.
    pub uncertainty: Vec<f64>,
}

/// The noise figures of one axis ([module docs](super)); `None` where the curve shows no
/// such noise.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, TS)]
pub struct NoiseFigures {
    /// `N` (unit/√Hz): the −½ line at 1 s.
    pub white: Option<f64>,
    /// `B` (unit): the flat part over 0.664.
    pub bias_instability: Option<f64>,
    /// `K` (unit/s/√Hz): the +½ line at 3 s.
    pub random_walk: Option<f64>,
}

/// `√(2 ln 2 / π)`: the flat part of the curve over the bias instability.
const BIAS_INSTABILITY_FACTOR: f64 = 0.664_282_6;

/// The overlapping Allan deviation of `values` sampled at `rate_hz`, at
/// [`POINTS_PER_DECADE`] cluster sizes a decade from one sample up to `n / 9`.
pub fn allan_deviation(values: &[f64], rate_hz: f64) -> Result<AllanCurve, NoiseError> {
    if !(rate_hz.is_finite() && rate_hz > 0.0) {
        return Err(NoiseError::BadRate { rate_hz });
    }
    if let Some(index) = values.iter().position(|v| !v.is_finite()) {
        return Err(NoiseError::NotFinite { index });
    }
    let n = values.len();
    let sizes = cluster_sizes(n);
    if sizes.len() < 2 {
        return Err(NoiseError::TooFew { samples: n, needed: 2 * MIN_CLUSTERS });
    }
    let tau0 = 1.0 / rate_hz;
    // The mean changes no second difference; without it an accelerometer's 9.8 m/s² would
    // integrate to a θ whose differences lose the noise to rounding.
    let mean = values.iter().sum::<f64>() / n as f64;
    let mut theta = Vec::with_capacity(n + 1);
    theta.push(0.0);
    let mut sum = 0.0;
    for v in values {
        sum += (v - mean) * tau0;
        theta.push(sum);
    }
    let mut curve = AllanCurve { tau_s: Vec::new(), deviation: Vec::new(), uncertainty: Vec::new() };
    for m in sizes {
        let terms = n + 1 - 2 * m;
        let squares: f64 = (0..terms)
            .map(|k| {
                let d = theta[k + 2 * m] - 2.0 * theta[k + m] + theta[k];
                d * d
            })
            .sum();
        let tau = m as f64 * tau0;
        curve.tau_s.push(tau);
        curve.deviation.push((squares / (2.0 * tau * tau * terms as f64)).sqrt());
        curve.uncertainty.push(1.0 / (2.0 * (n as f64 / m as f64 - 1.0)).sqrt());
    }
    Ok(curve)
}

/// One axis of a recording: its curve and the figures fitted to it.
#[derive(Debug, Clone, PartialEq, Serialize, TS)]
pub struct AxisNoise {
    /// `"x"`, `"y"` or `"z"`.
    pub axis: &'static str,
    pub curve: AllanCurve,
    pub figures: NoiseFigures,
}

/// The Allan deviation and the noise figures of each axis of `vectors` sampled at `rate_hz`.
pub fn vector_noise(vectors: &[Vector3<f64>], rate_hz: f64) -> Result<Vec<AxisNoise>, NoiseError> {
    ["x", "y", "z"]
        .iter()
        .enumerate()
        .map(|(i, &axis)| {
            let values: Vec<f64> = vectors.iter().map(|v| v[i]).collect();
            let curve = allan_deviation(&values, rate_hz)?;
            let figures = noise_figures(&curve);
            Ok(AxisNoise { axis, curve, figures })
        })
        .collect()
}

/// Log-spaced cluster sizes from 1 to `n / MIN_CLUSTERS`, each once.
fn cluster_sizes(n: usize) -> Vec<usize> {
    let largest = n / MIN_CLUSTERS;
    let mut sizes: Vec<usize> = Vec::new();
    let mut i = 0;
    loop {
        let m = 10f64.powf(i as f64 / POINTS_PER_DECADE as f64).round() as usize;
        if m > largest {
            break;
        }
        if sizes.last() != Some(&m) {
            sizes.push(m);
        }
        i += 1;
    }
    sizes
}

/// The noise figures fitted to `curve` ([module docs](super)).
pub fn noise_figures(curve: &AllanCurve) -> NoiseFigures {
    let none = NoiseFigures { white: None, bias_instability: None, random_walk: None };
    let points: Vec<([f64; 3], f64, f64)> = (0..curve.tau_s.len())
        .filter(|&i| curve.deviation[i] > 0.0)
        .map(|i| {
            let tau = curve.tau_s[i];
            ([1.0 / tau, 1.0, tau], curve.deviation[i].powi(2), curve.uncertainty[i])
        })
        .collect();
    let mut fitted: Vec<f64> = points.iter().map(|p| p.1).collect();
    let mut best = None;
    for _ in 0..4 {
        let rows: Vec<Row> =
            points.iter().zip(&fitted).map(|(p, v)| (p.0, p.1, (2.0 * p.2 * v).powi(-2))).collect();
        let Some(fit) = best_fit(&rows) else { return none };
        fitted = points
            .iter()
            .map(|p| (0..3).map(|j| fit.0[j] * p.0[j]).sum::<f64>().max(f64::MIN_POSITIVE))
            .collect();
        best = Some(fit);
    }
    let Some((coefficients, variances)) = best else { return none };
    // σ² terms N²/τ, (2 ln 2/π) B², K²τ/3: each figure is √(its coefficient × factor), given
    // when the coefficient is at least three times its standard error.
    let factors = [1.0, 1.0 / (BIAS_INSTABILITY_FACTOR * BIAS_INSTABILITY_FACTOR), 3.0];
    let figure = |j: usize| {
        let c: f64 = coefficients[j];
        (c > 0.0 && c >= 3.0 * variances[j].sqrt()).then(|| (c * factors[j]).sqrt())
    };
    NoiseFigures { white: figure(0), bias_instability: figure(1), random_walk: figure(2) }
}

/// A point of the fit: the terms' values `[1/τ, 1, τ]`, `σ²` and its weight.
type Row = ([f64; 3], f64, f64);

/// The weighted least-squares fit of `σ² = a/τ + c + dτ` with `a, c, d ≥ 0`: the coefficients
/// and their variances (zero for a term left out), or `None` when no subset can be fitted.
fn best_fit(rows: &[Row]) -> Option<([f64; 3], [f64; 3])> {
    (1..8u8)
        .filter_map(|terms| fit_terms(rows, terms))
        .filter(|(c, _, _)| c.iter().all(|v| *v >= 0.0))
        .min_by(|a, b| a.2.total_cmp(&b.2))
        .map(|(c, v, _)| (c, v))
}

/// The weighted fit of the terms in the bit set `terms` (1: a/τ, 2: c, 4: dτ): coefficients,
/// their variances (scaled by the reduced χ²) and the weighted cost.
fn fit_terms(rows: &[Row], terms: u8) -> Option<([f64; 3], [f64; 3], f64)> {
    let used: Vec<usize> = (0..3).filter(|j| terms & (1 << j) != 0).collect();
    let p = used.len();
    if rows.len() <= p {
        return None;
    }
    let mut a = DMatrix::<f64>::zeros(p, p);
    let mut g = DVector::<f64>::zeros(p);
    for (x, y, w) in rows {
        for (r, &jr) in used.iter().enumerate() {
            g[r] += w * x[jr] * y;
            for (c, &jc) in used.iter().enumerate() {
                a[(r, c)] += w * x[jr] * x[jc];
            }
        }
    }
    let inverse = a.try_inverse()?;
    let solution = &inverse * g;
    let cost: f64 = rows
        .iter()
        .map(|(x, y, w)| {
            w * (y - used.iter().enumerate().map(|(r, &j)| solution[r] * x[j]).sum::<f64>()).powi(2)
        })
        .sum();
    let chi2 = cost / (rows.len() - p) as f64;
    let (mut coefficients, mut variances) = ([0.0; 3], [0.0; 3]);
    for (r, &j) in used.iter().enumerate() {
        coefficients[j] = solution[r];
        variances[j] = inverse[(r, r)] * chi2;
    }
    Some((coefficients, variances, cost))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lang::Bilingual;
    use crate::simulate::Rng;

    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    const RATE: f64 = 100.0;

    /// White noise of density `n` (unit/√Hz) plus a rate random walk of density `k`.
    fn still(samples: usize, n: f64, k: f64, seed: u64) -> Vec<f64> {
        let mut rng = Rng::new(seed);
        let tau0 = 1.0 / RATE;
        let mut bias = 0.0;
        (0..samples)
            .map(|_| {
                bias += k * tau0.sqrt() * rng.normal();
                n / tau0.sqrt() * rng.normal() + bias
            })
            .collect()
    }

    fn within(found: Option<f64>, truth: f64, tolerance: f64, what: &str) {
        let f = found.unwrap_or_else(|| panic!("no {what}"));
        assert!((f / truth - 1.0).abs() < tolerance, "{what}: {f} against {truth}");
    }

    #[test]
    fn white_noise_alone_gives_its_density_and_no_random_walk() {
        let curve = allan_deviation(&still(200_000, 0.002, 0.0, 1), RATE).unwrap();
        let figures = noise_figures(&curve);
        within(figures.white, 0.002, 0.10, "white noise");
        assert_eq!(figures.random_walk, None, "white noise has no +½ region: {figures:?}");
        assert_eq!(figures.bias_instability, None, "nor a flat one: {figures:?}");
    }

    #[test]
    fn white_noise_and_a_random_walk_are_read_apart() {
        let curve = allan_deviation(&still(400_000, 0.002, 0.0005, 2), RATE).unwrap();
        let figures = noise_figures(&curve);
        within(figures.white, 0.002, 0.10, "white noise");
        within(figures.random_walk, 0.0005, 0.10, "random walk");
    }

    #[test]
    fn the_curve_spans_one_sample_to_a_ninth_of_the_recording() {
        let curve = allan_deviation(&still(10_000, 0.01, 0.0, 3), RATE).unwrap();
        assert_eq!(curve.tau_s[0], 1.0 / RATE);
        assert!(*curve.tau_s.last().unwrap() <= 10_000.0 / 9.0 / RATE);
        assert!(curve.tau_s.windows(2).all(|w| w[1] > w[0]));
        assert_eq!(curve.tau_s.len(), curve.deviation.len());
        assert!(curve.uncertainty.iter().all(|u| *u > 0.0 && *u < 0.4));
    }

    #[test]
    fn bad_input_is_named() {
        assert_eq!(allan_deviation(&[0.0; 17], RATE), Err(NoiseError::TooFew { samples: 17, needed: 18 }));
        assert!(allan_deviation(&[0.0; 18], RATE).is_ok());
        let mut v = vec![0.0; 100];
        v[40] = f64::NAN;
        assert_eq!(allan_deviation(&v, RATE), Err(NoiseError::NotFinite { index: 40 }));
        assert_eq!(allan_deviation(&[0.0; 100], 0.0).unwrap_err().code(), "noise.bad_rate");
        assert_eq!(allan_deviation(&[0.0; 100], f64::NAN).unwrap_err().code(), "noise.bad_rate");
        assert!(NoiseError::TooFew { samples: 3, needed: 18 }.zh().contains('3'));
    }

    #[test]
    fn a_constant_signal_has_no_figures() {
        let curve = allan_deviation(&[1.5; 1000], RATE).unwrap();
        assert!(curve.deviation.iter().all(|d| *d < 1e-12));
        assert_eq!(
            noise_figures(&curve),
            NoiseFigures { white: None, bias_instability: None, random_walk: None }
        );
    }
}
