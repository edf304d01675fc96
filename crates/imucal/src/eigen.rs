//! Eigen-decomposition of the small symmetric matrices the lab needs (3×3 shapes, the
//! 10×10 scatter of the ellipsoid fit, the unit-diagonal `JᵀJ` of at most 9 parameters)
//! by cyclic Jacobi rotations (Golub & Van Loan, *Matrix Computations*, 4th ed., §8.5).
//!
//! Jacobi is slower than the tridiagonal QR of `nalgebra::SymmetricEigen` for large
//! matrices, but at these sizes it takes microseconds, it computes small eigenvalues to
//! high relative accuracy (Demmel & Veselić 1992), which is what the identifiability test
//! and the ellipsoid fit look at, and it is a few lines instead of nalgebra's solver in the
//! wasm module (3 KB gzipped).

use nalgebra::{DMatrix, DVector, Dyn, SymmetricEigen};

/// Sweeps after which Jacobi stops even if some rotation is still due; a sweep squares the
/// off-diagonal part (quadratic convergence), so 5–10 sweeps suffice in practice.
const MAX_SWEEPS: usize = 64;

/// The eigenvalues (unordered) and orthonormal eigenvectors (as columns) of the symmetric
/// matrix `a`; only its upper triangle is read.
///
/// An off-diagonal entry is rotated away unless it is negligible against its two diagonal
/// entries, `|a_pq| ≤ ε √|a_pp| √|a_qq|`, the test that keeps small eigenvalues accurate to
/// their own size (Demmel & Veselić); it never squares an entry, so it holds for matrices
/// near the ends of the floating-point range too. The sweeps end when one rotates nothing.
pub fn symmetric_eigen(mut a: DMatrix<f64>) -> SymmetricEigen<f64, Dyn> {
    let n = a.nrows();
    for i in 0..n {
        for j in 0..i {
            a[(i, j)] = a[(j, i)];
        }
    }
    // Worked at unit size: far from 1, the rotations would pass through subnormal numbers,
    // which are slow and imprecise. The eigenvectors do not change; the values scale back.
    let size = a.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    if size.is_finite() && size > 0.0 {
        a /= size;
    }
    let mut v = DMatrix::<f64>::identity(n, n);
    for _ in 0..MAX_SWEEPS {
        let mut rotated = false;
        for p in 0..n {
            for q in p + 1..n {
                let negligible = f64::EPSILON * a[(p, p)].abs().sqrt() * a[(q, q)].abs().sqrt();
                // Not `<=`: a NaN entry is not negligible, and is left for the caller to see.
                if a[(p, q)].abs() > negligible {
                    rotate(&mut a, &mut v, p, q);
                    rotated = true;
                }
            }
        }
        if !rotated {
            break;
        }
    }
    let unit = if size.is_finite() && size > 0.0 { size } else { 1.0 };
    SymmetricEigen { eigenvalues: DVector::from_fn(n, |i, _| a[(i, i)] * unit), eigenvectors: v }
}

/// One Jacobi rotation in the (p, q) plane that zeroes `a[(p, q)]`: `A ← JᵀAJ`, `V ← VJ`.
fn rotate(a: &mut DMatrix<f64>, v: &mut DMatrix<f64>, p: usize, q: usize) {
    let apq = a[(p, q)];
    // tan of the rotation angle, the smaller root of t² + 2θt − 1 = 0 (so |angle| ≤ π/4).
    let theta = (a[(q, q)] - a[(p, p)]) / (2.0 * apq);
    let t = theta.signum() / (theta.abs() + theta.hypot(1.0));
    let c = 1.0 / t.hypot(1.0);
    let s = t * c;
    let n = a.nrows();
    for k in 0..n {
        let (akp, akq) = (a[(k, p)], a[(k, q)]);
        a[(k, p)] = c * akp - s * akq;
        a[(k, q)] = s * akp + c * akq;
    }
    for k in 0..n {
        let (apk, aqk) = (a[(p, k)], a[(q, k)]);
        a[(p, k)] = c * apk - s * aqk;
        a[(q, k)] = s * apk + c * aqk;
    }
    // Exactly zero, as the rotation was chosen to make it.
    a[(p, q)] = 0.0;
    a[(q, p)] = 0.0;
    for k in 0..n {
        let (vkp, vkq) = (v[(k, p)], v[(k, q)]);
        v[(k, p)] = c * vkp - s * vkq;
        v[(k, q)] = s * vkp + c * vkq;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn random_symmetric(n: usize, state: &mut u64) -> DMatrix<f64> {
        let mut next = || {
            *state = state.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
            (*state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        let a = DMatrix::from_fn(n, n, |_, _| next());
        &a + a.transpose()
    }

    fn sorted(v: &DVector<f64>) -> Vec<f64> {
        let mut s: Vec<f64> = v.iter().copied().collect();
        s.sort_by(f64::total_cmp);
        s
    }

    #[test]
    fn decomposes_and_agrees_with_nalgebra() {
        let mut state = 3;
        for n in 1..=12 {
            for _ in 0..50 {
                let a = random_symmetric(n, &mut state);
                let eig = symmetric_eigen(a.clone());
                let v = &eig.eigenvectors;
                let lambda = DMatrix::from_diagonal(&eig.eigenvalues);
                let norm = a.norm();
                assert!((v * &lambda * v.transpose() - &a).norm() <= 1e-14 * norm, "A = VΛVᵀ, n = {n}");
                assert!((v.transpose() * v - DMatrix::identity(n, n)).norm() <= 1e-14, "VᵀV = I, n = {n}");
                let want = sorted(&SymmetricEigen::new(a.clone()).eigenvalues);
                for (g, w) in sorted(&eig.eigenvalues).iter().zip(&want) {
                    assert!((g - w).abs() <= 1e-14 * norm, "eigenvalues {g} vs {w}");
                }
            }
        }
    }

    #[test]
    fn small_eigenvalues_of_a_graded_matrix_keep_their_digits() {
        // D H D with a well-conditioned H and grading 1…1e-12: its eigenvalues are known to
        // high relative accuracy; the smallest is ~1e-24 of the largest.
        let d = DVector::from_fn(6, |i, _| 10f64.powi(-2 * i as i32 - 2 * (i == 5) as i32));
        let h = DMatrix::from_fn(6, 6, |i, j| if i == j { 2.0 } else { 0.3 });
        let a = DMatrix::from_diagonal(&d) * &h * DMatrix::from_diagonal(&d);
        let got = sorted(&symmetric_eigen(a.clone()).eigenvalues);
        // The smallest: the Schur complement of the last coordinate, computed directly.
        let inv = h.view((0, 0), (5, 5)).into_owned().try_inverse().expect("H₅ is diagonally dominant");
        let coupling = h.view((5, 0), (1, 5)) * inv * h.view((0, 5), (5, 1));
        let want = (h[(5, 5)] - coupling[(0, 0)]) * d[5] * d[5];
        assert!(((got[0] - want) / want).abs() < 1e-3, "{} vs {want}", got[0]);
        assert!(got[0] > 0.0);
    }

    #[test]
    fn matrices_near_the_ends_of_the_range_are_decomposed_too() {
        // Their squared entries under- or overflow, and rotations at their size would pass
        // through subnormal numbers.
        let mut state = 11;
        for scale in [1e-300, 1e-310, 1e300] {
            let a = random_symmetric(6, &mut state);
            let eig = symmetric_eigen(&a * scale);
            let want = sorted(&symmetric_eigen(a.clone()).eigenvalues);
            for (g, w) in sorted(&eig.eigenvalues).iter().zip(&want) {
                let tol = if scale < 1e-305 { 1e-6 } else { 1e-13 };
                assert!((g / scale - w).abs() <= tol * a.norm(), "scale {scale:e}: {g:e} vs {w}");
            }
        }
    }

    #[test]
    fn a_diagonal_matrix_is_returned_unchanged() {
        let a = DMatrix::from_diagonal(&DVector::from_vec(vec![3.0, -1.0, 0.0, 2.5]));
        let eig = symmetric_eigen(a);
        assert_eq!(eig.eigenvalues.as_slice(), &[3.0, -1.0, 0.0, 2.5]);
        assert_eq!(eig.eigenvectors, DMatrix::identity(4, 4));
    }
}
