//! Each magnetometer sample beside the field it should have measured ([`align`]): the
//! attitude interpolated to the sample's time (spherical, between the two attitude records
//! around it), the Earth's field turned into the body frame, the current (or throttle)
//! interpolated linearly, and the sample's weight for the attitude coverage.
//!
//! A sample is left out when no attitude record lies within [`MAX_ATTITUDE_GAP_S`] on both
//! sides (before the first, after the last, in a gap of the log), when the interference
//! series does not reach it within [`MAX_SERIES_GAP_S`], or when a value is not finite.
//!
//! **Coverage** (MAGFit's rule): the expected field's direction in the body frame is put in
//! the nearest of 80 near-equal-area bins (a Fibonacci lattice); each sample weighs
//! `mean bin count / its bin's count`, so a long straight leg does not outweigh the turns,
//! and the weights average 1. The coverage is the fraction of bins with a sample.

use nalgebra::{Matrix3, UnitQuaternion, Vector3};

use crate::io::flight::Series;

/// The largest gap between attitude records a sample is interpolated across (s).
pub const MAX_ATTITUDE_GAP_S: f64 = 0.5;
/// The largest gap of the current or throttle series a sample is interpolated across (s).
pub const MAX_SERIES_GAP_S: f64 = 5.0;
/// MAGFit's bins.
pub const BINS: usize = 80;

/// The flight's samples, aligned.
#[derive(Debug, Clone, Default)]
pub struct Aligned {
    /// Seconds from the magnetometer's first sample.
    pub t_s: Vec<f64>,
    /// The magnetometer, sensor frame, gauss.
    pub raw: Vec<Vector3<f64>>,
    /// The Earth's field in the body frame at each sample, gauss.
    pub expected: Vec<Vector3<f64>>,
    /// Body → NED.
    pub attitude: Vec<UnitQuaternion<f64>>,
    /// The interference series at each sample (A, or throttle 0–1); empty without one.
    pub interference: Vec<f64>,
    pub weight: Vec<f64>,
    /// Fraction of the bins holding a sample.
    pub coverage: f64,
    /// Samples left out: no attitude near them, no interference value, not finite.
    pub without_attitude: usize,
    pub without_interference: usize,
    pub not_finite: usize,
}

/// Index pairs sorted by time (a log's series are in order, but a time jump must not break
/// the search).
fn sorted(t: &[u64]) -> Vec<usize> {
    let mut order: Vec<usize> = (0..t.len()).collect();
    if t.windows(2).any(|w| w[1] < w[0]) {
        order.sort_by_key(|&k| t[k]);
    }
    order
}

/// The two records around `t` in `order` (indices into the series) and the fraction
/// between them, when both are within `max_gap_us`.
fn bracket(times: &[u64], order: &[usize], t: u64, max_gap_us: u64) -> Option<(usize, usize, f64)> {
    let at = order.partition_point(|&k| times[k] <= t);
    let (a, b) = (order.get(at.checked_sub(1)?)?, order.get(at).or_else(|| order.get(at - 1))?);
    let (ta, tb) = (times[*a], times[*b]);
    if t.abs_diff(ta) > max_gap_us || tb.abs_diff(t) > max_gap_us {
        return None;
    }
    let f = if tb > ta { (t - ta) as f64 / (tb - ta) as f64 } else { 0.0 };
    Some((*a, *b, f))
}

/// Aligns the magnetometer's samples (`raw` at `t_us`, sensor frame) with the attitude and
/// the interference series (empty: none) ([module docs](self)).
pub fn align(
    t_us: &[u64],
    raw: &[Vector3<f64>],
    attitude_t_us: &[u64],
    attitude_q: &[[f64; 4]],
    earth_ned: Vector3<f64>,
    interference: &Series,
) -> Aligned {
    let mut out = Aligned::default();
    let attitude_order = sorted(attitude_t_us);
    let series_order = sorted(&interference.t_us);
    let att_gap = (MAX_ATTITUDE_GAP_S * 1e6) as u64;
    let series_gap = (MAX_SERIES_GAP_S * 1e6) as u64;
    let first = t_us.iter().min().copied().unwrap_or(0);
    for (&t, m) in t_us.iter().zip(raw) {
        let Some((a, b, f)) = bracket(attitude_t_us, &attitude_order, t, att_gap) else {
            out.without_attitude += 1;
            continue;
        };
        let quaternion = |k: usize| {
            let [w, x, y, z] = attitude_q[k];
            nalgebra::Quaternion::new(w, x, y, z)
        };
        let (qa, qb) = (quaternion(a), quaternion(b));
        let finite = |q: &nalgebra::Quaternion<f64>| q.coords.iter().all(|v| v.is_finite()) && q.norm() > 0.5;
        if !finite(&qa) || !finite(&qb) || !m.iter().all(|v| v.is_finite()) {
            out.not_finite += 1;
            continue;
        }
        let (qa, qb) = (UnitQuaternion::from_quaternion(qa), UnitQuaternion::from_quaternion(qb));
        // Opposite quaternions are one attitude: slerp the short way.
        let qb = if qa.coords.dot(&qb.coords) < 0.0 {
            UnitQuaternion::new_unchecked(-qb.into_inner())
        } else {
            qb
        };
        let q = qa.try_slerp(&qb, f, 1e-9).unwrap_or(qa);
        let u = if interference.t_us.is_empty() {
            None
        } else {
            match bracket(&interference.t_us, &series_order, t, series_gap) {
                Some((a, b, f)) => {
                    let v = interference.values[a] + f * (interference.values[b] - interference.values[a]);
                    if !v.is_finite() {
                        out.not_finite += 1;
                        continue;
                    }
                    Some(v)
                }
                None => {
                    out.without_interference += 1;
                    continue;
                }
            }
        };
        out.t_s.push((t - first) as f64 / 1e6);
        out.raw.push(*m);
        out.expected.push(q.inverse_transform_vector(&earth_ned));
        out.attitude.push(q);
        out.interference.extend(u);
    }
    let (weight, coverage) = coverage_weights(&out.expected);
    out.weight = weight;
    out.coverage = coverage;
    out
}

/// MAGFit's Fibonacci lattice of [`BINS`] unit vectors.
fn bins() -> Vec<Vector3<f64>> {
    (0..BINS)
        .map(|i| {
            let k = i as f64 + 0.5;
            let phi = (1.0 - 2.0 * k / BINS as f64).acos();
            let theta = std::f64::consts::PI * (1.0 + 5f64.sqrt()) * k;
            Vector3::new(theta.cos() * phi.sin(), theta.sin() * phi.sin(), phi.cos())
        })
        .collect()
}

/// Each direction's weight and the fraction of bins used ([module docs](self)).
pub fn coverage_weights(directions: &[Vector3<f64>]) -> (Vec<f64>, f64) {
    let lattice = bins();
    let bin_of: Vec<usize> = directions
        .iter()
        .map(|d| {
            let u = d.normalize();
            let mut best = (0, f64::INFINITY);
            for (k, b) in lattice.iter().enumerate() {
                let dist = (u - b).norm_squared();
                if dist < best.1 {
                    best = (k, dist);
                }
            }
            best.0
        })
        .collect();
    let mut count = [0usize; BINS];
    for &k in &bin_of {
        count[k] += 1;
    }
    let used = count.iter().filter(|&&c| c > 0).count();
    if used == 0 {
        return (Vec::new(), 0.0);
    }
    let mean = directions.len() as f64 / used as f64;
    (bin_of.iter().map(|&k| mean / count[k] as f64).collect(), used as f64 / BINS as f64)
}

/// Heading (yaw, radians) from a body-frame field and the attitude's roll and pitch, plus the
/// declination: the field levelled by roll and pitch points to magnetic north.
pub fn magnetic_heading(
    field_body: &Vector3<f64>,
    attitude: &UnitQuaternion<f64>,
    declination_rad: f64,
) -> f64 {
    let (roll, pitch, _) = attitude.euler_angles();
    let level: Matrix3<f64> = *nalgebra::Rotation3::from_euler_angles(roll, pitch, 0.0).matrix();
    let h = level * field_body;
    (-h.y).atan2(h.x) + declination_rad
}

/// `a − b` wrapped into (−π, π].
pub fn angle_difference(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(std::f64::consts::TAU);
    if d > std::f64::consts::PI {
        d - std::f64::consts::TAU
    } else {
        d
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    fn q(yaw_deg: f64) -> [f64; 4] {
        let u = UnitQuaternion::from_euler_angles(0.0, 0.0, yaw_deg.to_radians());
        [u.w, u.i, u.j, u.k]
    }

    #[test]
    fn the_attitude_is_interpolated_between_its_records_and_gaps_are_left_out() {
        let earth = Vector3::new(0.2, 0.0, 0.4);
        let att_t = [0, 100_000, 200_000, 2_000_000, 2_100_000];
        let att = [q(0.0), q(10.0), q(20.0), q(90.0), q(100.0)];
        let raw = vec![Vector3::zeros(); 4];
        // 50 ms: halfway 0°–10°; 1 s: in the 1.8 s gap; 3 s: after the last record.
        let a =
            align(&[50_000, 150_000, 1_000_000, 3_000_000], &raw, &att_t, &att, earth, &Series::default());
        assert_eq!(a.expected.len(), 2);
        assert_eq!(a.without_attitude, 2);
        let yaw = |k: usize| a.attitude[k].euler_angles().2.to_degrees();
        assert!((yaw(0) - 5.0).abs() < 1e-9 && (yaw(1) - 15.0).abs() < 1e-9);
        // Yawed right by ψ, the body sees north turned left: (H cos ψ, −H sin ψ, Z).
        let psi = 5f64.to_radians();
        assert!((a.expected[0] - Vector3::new(0.2 * psi.cos(), -0.2 * psi.sin(), 0.4)).norm() < 1e-12);
        assert_eq!(a.t_s, [0.0, 0.1]);
    }

    #[test]
    fn the_heading_from_a_level_field_is_the_yaw() {
        let earth = Vector3::new(0.2, 0.05, 0.4);
        let declination = 0.05f64.atan2(0.2);
        for yaw in [-170.0, -30.0, 0.0, 45.0, 135.0] {
            let att = UnitQuaternion::from_euler_angles(0.2, -0.1, f64::to_radians(yaw));
            let h = att.inverse_transform_vector(&earth);
            let heading = magnetic_heading(&h, &att, declination);
            assert!(angle_difference(heading, f64::to_radians(yaw)).abs() < 1e-12, "{yaw}");
        }
    }

    #[test]
    fn weights_even_out_the_bins_and_average_one() {
        // 90 samples in one direction, 10 in another.
        let mut d = vec![Vector3::x(); 90];
        d.extend(vec![Vector3::z(); 10]);
        let (w, coverage) = coverage_weights(&d);
        assert_eq!(coverage, 2.0 / 80.0);
        assert!((w.iter().sum::<f64>() / 100.0 - 1.0).abs() < 1e-12);
        assert!((w[0] * 90.0 - w[95] * 10.0).abs() < 1e-12);
    }

    #[test]
    fn a_series_that_does_not_reach_a_sample_leaves_it_out() {
        let earth = Vector3::new(0.2, 0.0, 0.4);
        let current = Series { source: "c".into(), t_us: vec![0, 1_000_000], values: vec![10.0, 20.0] };
        let raw = vec![Vector3::zeros(); 2];
        let a = align(
            &[500_000, 9_000_000],
            &raw,
            &[0, 400_000, 600_000, 9_000_000],
            &[q(0.0); 4],
            earth,
            &current,
        );
        assert_eq!(a.interference, [15.0]);
        assert_eq!(a.without_interference, 1);
    }
}
