//! The one seeded generator of the simulator and of every test (see the module docs of
//! [`crate::simulate`] on determinism).

use nalgebra::Vector3;
use rand_core::{Rng as _, SeedableRng};
use rand_xoshiro::SplitMix64;

/// The one seeded generator of the crate and its tests: SplitMix64 (`rand_xoshiro`) with
/// Box–Muller normals. A seed means the same numbers on every target.
#[derive(Debug, Clone)]
pub struct Rng {
    bits: SplitMix64,
    spare: Option<f64>,
}

impl Rng {
    /// A generator from `seed` (SplitMix64's state is the seed itself).
    pub fn new(seed: u64) -> Self {
        Rng { bits: SplitMix64::seed_from_u64(seed), spare: None }
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.bits.next_u64()
    }

    /// Uniform in (0, 1]: 53 random bits, never 0 (so its logarithm is finite).
    pub fn uniform(&mut self) -> f64 {
        ((self.next_u64() >> 11) + 1) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// A standard normal (Box–Muller; the second of each pair is kept for the next call).
    pub fn normal(&mut self) -> f64 {
        if let Some(z) = self.spare.take() {
            return z;
        }
        let r = (-2.0 * libm::log(self.uniform())).sqrt();
        let (s, c) = libm::sincos(std::f64::consts::TAU * self.uniform());
        self.spare = Some(r * s);
        r * c
    }

    /// Three independent standard normals.
    pub fn normal3(&mut self) -> Vector3<f64> {
        Vector3::new(self.normal(), self.normal(), self.normal())
    }

    /// Moves on past `n` normals without computing them: every later draw is the one
    /// `n` calls of [`Rng::normal`] would have left. A whole pair costs two uniforms and
    /// no logarithm.
    pub fn skip_normals(&mut self, mut n: usize) {
        if n > 0 && self.spare.take().is_some() {
            n -= 1;
        }
        for _ in 0..n / 2 {
            self.next_u64();
            self.next_u64();
        }
        if n % 2 == 1 {
            self.normal();
        }
    }
}

/// No normal of [`Rng::normal`] exceeds this in size: its uniforms are at least 2⁻⁵³, so
/// `√(−2 ln u) ≤ √(106 ln 2) = 8.5719…`.
pub const NORMAL_BOUND: f64 = 8.572;

#[cfg(test)]
mod tests {
    use super::*;

    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    #[test]
    fn splitmix64_matches_the_reference_vectors() {
        // The published test vectors for seed 1234567 (reference C implementation).
        let mut rng = Rng::new(1_234_567);
        let got: Vec<u64> = (0..5).map(|_| rng.next_u64()).collect();
        assert_eq!(
            got,
            [
                6457827717110365317,
                3203168211198807973,
                9817491932198370423,
                4593380528125082431,
                16408922859458223821
            ]
        );
    }

    #[test]
    fn skipped_normals_leave_the_stream_as_drawn_ones_do() {
        for start in 0..3 {
            for n in 0..7 {
                let (mut drawn, mut skipped) = (Rng::new(11), Rng::new(11));
                for _ in 0..start {
                    drawn.normal();
                    skipped.normal();
                }
                for _ in 0..n {
                    drawn.normal();
                }
                skipped.skip_normals(n);
                let next = |r: &mut Rng| [r.normal(), r.normal(), r.normal()].map(f64::to_bits);
                assert_eq!(next(&mut drawn), next(&mut skipped), "start {start}, n {n}");
            }
        }
    }

    #[test]
    fn no_normal_exceeds_the_bound() {
        // The largest possible draw: the smallest uniform, with cos = 1.
        let r = (-2.0 * libm::log(1.0 / (1u64 << 53) as f64)).sqrt();
        assert!(r < NORMAL_BOUND && NORMAL_BOUND - r < 1e-3, "{r}");
    }

    #[test]
    fn normals_have_unit_variance() {
        let mut rng = Rng::new(7);
        let n = 200_000;
        let z: Vec<f64> = (0..n).map(|_| rng.normal()).collect();
        let mean = z.iter().sum::<f64>() / n as f64;
        let var = z.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1) as f64;
        // Standard errors: 1/√n = 0.0022 for the mean, √(2/n) = 0.0032 for the variance.
        assert!(mean.abs() < 0.011 && (var - 1.0).abs() < 0.016, "{mean} {var}");
        let beyond_2 = z.iter().filter(|x| x.abs() > 2.0).count() as f64 / n as f64;
        assert!((beyond_2 - 0.0455).abs() < 0.003, "{beyond_2}");
    }
}
