//! A sensor's noise from a still recording: the overlapping Allan deviation of one axis and
//! the noise figures read off its slopes (IEEE Std 952-1997, Annex C; El-Sheimy, Hou and
//! Niu, "Analysis and Modeling of Inertial Sensors Using Allan Variance", 2008).
//!
//! For `n` values `ω_k` of a rate (or an acceleration) sampled every `τ₀`, with the
//! integrated signal `θ_0 = 0`, `θ_{k+1} = θ_k + τ₀ ω_k` (`n + 1` values), the overlapping
//! Allan variance at the cluster time `τ = m τ₀` is
//!
//! ```text
//! σ²(τ) = Σ_{k=0}^{n−2m} (θ_{k+2m} − 2 θ_{k+m} + θ_k)² / (2 τ² (n + 1 − 2m))
//! ```
//!
//! (allantools' `oadev` on frequency data, which `tests/noise.rs` checks it against). Its
//! relative uncertainty is about `u = 1 / √(2 (n/m − 1))`, so `m` goes up to `n / 9` at
//! most (four clusters, 35 %). Three noises make the three slopes of a log-log plot, and
//! their variances add:
//!
//! ```text
//! σ²(τ) = N² / τ  +  (2 ln 2 / π) B²  +  K² τ / 3
//! ```
//!
//! - white noise, slope −½: `N` (unit/√Hz, `σ` of the −½ line at `τ = 1 s`): angle random
//!   walk for a gyroscope, velocity random walk for an accelerometer;
//! - bias instability, slope 0: `B` (unit), the flat part over `√(2 ln 2 / π)` ≈ 0.664;
//! - rate random walk, slope +½: `K` (unit/s/√Hz, the +½ line at `τ = 3 s`).
//!
//! The model is linear in `N²`, `B²`, `K²`, so they are fitted by weighted least squares to
//! the whole curve, each point weighted by `1 / (2 u σ²)²` (the variance's own uncertainty),
//! none negative (the lowest cost over the subsets of terms). A single point's local slope is
//! too noisy where clusters are few (the one-point reading of MATLAB's "Inertial Sensor Noise
//! Analysis Using Allan Variance" scatters by ±15 % for a random walk); the fit uses them all.
//! The weights are refitted from the model's own σ² (weights from the curve favour the
//! points that fell low). A figure is reported only when its coefficient is at least three
//! times its standard error: a curve without that region (white noise alone has no +½ part)
//! says nothing of it. The overlapping points are not independent, so that error is a
//! floor: over seeds, a random walk of an hour's still recording scatters by about 5 %.
//!
//! `allan.rs` holds the curve and the fit; `export.rs` turns both sensors' figures into
//! EKF2's noise parameters and Kalibr's `imu.yaml` ([`imu_noise`]).

mod allan;
mod export;

pub use allan::{
    allan_deviation, noise_figures, vector_noise, AllanCurve, AxisNoise, NoiseError, NoiseFigures,
    POINTS_PER_DECADE,
};
pub use export::{imu_noise, Ekf2Param, ImuNoise, KalibrImu, EKF2_PREDICT_S, KALIBR_TOPIC};
