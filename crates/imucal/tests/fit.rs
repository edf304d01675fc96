//! The fit through the public API: MINPACK agreement, recovery of known parameters within
//! the reported σ, identifiability, g scaling, starts, errors and size.
#![allow(clippy::unwrap_used, clippy::panic)]

// Every #[test] also runs in wasm32, under wasm-bindgen-test in Node (`make test-node`).
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

mod common;

use imucal::fit::ellipsoid::{fit_ellipsoid, Quadric};
use imucal::fit::lm::{LmOptions, Termination};
use imucal::fit::model::{ErrorModel, ModelKind};
use imucal::fit::{fit, FitError, FitOptions, FitReport, JacobianKind, Level, Start};
use imucal::simulate::Rng;
use imucal::Bilingual;
use nalgebra::{Matrix3, Rotation3, Vector3};
use serde_json::Value;

/// A random direction, uniform on the sphere.
fn direction(rng: &mut Rng) -> Vector3<f64> {
    rng.normal3().normalize()
}

/// Raw readings of a sensor whose true calibration is `truth`: `x = M⁻¹(g d) − b + noise`,
/// for directions `d` accepted by `keep`.
fn readings(
    truth: &ErrorModel,
    g: f64,
    n: usize,
    noise: f64,
    rng: &mut Rng,
    keep: impl Fn(&Vector3<f64>) -> bool,
) -> Vec<Vector3<f64>> {
    let inv = truth.matrix().try_inverse().unwrap();
    let mut out = Vec::with_capacity(n);
    while out.len() < n {
        let d = direction(rng);
        if keep(&d) {
            let e = Vector3::new(rng.normal(), rng.normal(), rng.normal());
            out.push(inv * (g * d) - truth.bias() + noise * e);
        }
    }
    out
}

fn tight() -> LmOptions {
    LmOptions { epsilon_1: 1e-14, epsilon_2: 1e-14, max_iterations: 1000, ..LmOptions::default() }
}

fn fixture(name: &str) -> Value {
    serde_json::from_slice(&common::fixture(&format!("minpack-{name}.json"))).unwrap()
}

fn floats(v: &Value) -> Vec<f64> {
    v.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect()
}

#[test]
fn agrees_with_scipy_minpack() {
    for name in ["diag-10", "diag-200", "sym-50", "sym-2000", "g1-100"] {
        let f = fixture(name);
        let kind: ModelKind = f["model"].as_str().unwrap().parse().unwrap();
        let target = f["target"].as_f64().unwrap();
        let points: Vec<Vector3<f64>> = f["points"]
            .as_array()
            .unwrap()
            .iter()
            .map(|p| {
                let p = floats(p);
                Vector3::new(p[0], p[1], p[2])
            })
            .collect();
        let want = floats(&f["minpack"]["params"]);
        let want_cost = f["minpack"]["cost"].as_f64().unwrap();
        let options = FitOptions { lm: tight(), ..FitOptions::new(kind, target) };
        let r = fit(&points, &options).unwrap();
        assert!((r.cost_before - f["minpack"]["cost_init"].as_f64().unwrap()).abs() < 1e-12 * r.cost_before);
        assert!(
            (r.cost_after - want_cost).abs() <= 1e-10 * want_cost,
            "{name}: cost {} vs {want_cost}",
            r.cost_after
        );
        // Normwise: an entry far smaller than the others (an off-diagonal of S ≈ I) is set by
        // the rounding of the whole vector, not of its own size.
        let largest = want.iter().fold(0.0f64, |m, w| m.max(w.abs()));
        for (j, (got, want)) in r.params.iter().zip(&want).enumerate() {
            assert!(
                (got - want).abs() <= 1e-8 * largest,
                "{name} {}: {got} vs MINPACK {want} ({:?})",
                r.param_names[j],
                r.termination
            );
        }
        assert_ne!(r.termination, Termination::MaxIterations, "{name}");
    }
}

/// Asserts every parameter within 3σ of the truth and σ itself sensible.
fn assert_within_3_sigma(r: &FitReport, truth: &ErrorModel) {
    for (j, (got, want)) in r.params.iter().zip(truth.params()).enumerate() {
        let s = r.sigma[j].unwrap();
        assert!(s > 0.0 && (got - want).abs() <= 3.0 * s, "{}: {got} vs {want}, σ {s}", r.param_names[j]);
    }
}

#[test]
fn diag_truth_is_recovered_within_three_sigma() {
    let mut rng = Rng::new(11);
    let truth = ErrorModel::new(ModelKind::Diag, vec![1.03, 0.96, 1.01, 0.25, -0.15, 0.4]).unwrap();
    let noise = 0.02;
    let pts = readings(&truth, 9.8, 500, noise, &mut rng, |_| true);
    let r = fit(&pts, &FitOptions::new(ModelKind::Diag, 9.8)).unwrap();
    assert_within_3_sigma(&r, &truth);
    // Residuals are the noise along the direction, scaled by K ≈ 1: RMS ≈ noise.
    assert!((r.rms_after / noise - 1.0).abs() < 0.15, "rms {}", r.rms_after);
    assert!(r.rms_before > 10.0 * r.rms_after);
    assert_eq!(r.verdict.level, Level::Pass, "{:?}", r.verdict);
    assert!(r.unidentifiable.is_empty());
    assert_eq!(r.history.first().unwrap().cost, r.cost_start);
    assert_eq!(r.history.last().unwrap().cost, r.cost_after);
    // Correlations are a proper correlation matrix.
    for j in 0..6 {
        assert!((r.correlation[j][j].unwrap() - 1.0).abs() < 1e-12);
    }
}

#[test]
fn sym_truth_is_recovered_within_three_sigma() {
    let mut rng = Rng::new(12);
    let truth =
        ErrorModel::new(ModelKind::Sym, vec![1.02, 0.97, 1.04, 0.015, -0.02, 0.01, -0.1, 0.3, 0.2]).unwrap();
    let pts = readings(&truth, 9.8, 800, 0.02, &mut rng, |_| true);
    let r = fit(&pts, &FitOptions::new(ModelKind::Sym, 9.8)).unwrap();
    assert_within_3_sigma(&r, &truth);
    assert_eq!(r.verdict.level, Level::Pass, "{:?}", r.verdict);
    let m = Matrix3::from_fn(|i, j| r.matrix[i][j]);
    assert_eq!(m, m.transpose());
}

#[test]
fn tri_truth_is_recovered_within_three_sigma_whatever_the_sensors_rotation() {
    let mut rng = Rng::new(14);
    // imu_tk's triad, then the whole sensor turned by a few degrees: the rotation changes no
    // norm, so the fit finds T K b themselves.
    let truth =
        ErrorModel::new(ModelKind::Tri, vec![1.03, 0.96, 1.01, 0.25, -0.15, 0.4, 0.012, -0.02, 0.008])
            .unwrap();
    let turned = Rotation3::from_euler_angles(0.03, -0.05, 0.04) * truth.matrix();
    let inv = turned.try_inverse().unwrap();
    let noise = 0.02;
    let pts: Vec<_> =
        (0..800).map(|_| inv * (9.8 * direction(&mut rng)) - truth.bias() + noise * rng.normal3()).collect();
    let r = fit(&pts, &FitOptions::new(ModelKind::Tri, 9.8)).unwrap();
    assert_within_3_sigma(&r, &truth);
    assert!(r.unidentifiable.is_empty(), "{:?}", r.unidentifiable);
    assert_eq!(r.verdict.level, Level::Pass, "{:?}", r.verdict);
    assert_eq!(r.misalignment, Some([r.params[6], r.params[7], r.params[8]]));
    let m = Matrix3::from_fn(|i, j| r.matrix[i][j]);
    assert!(m[(1, 0)] == 0.0 && m[(2, 0)] == 0.0 && m[(2, 1)] == 0.0, "{m}");
    // The same ellipsoid as sym's: the same optimum, and MᵀM = S².
    let sym = fit(&pts, &FitOptions { lm: tight(), ..FitOptions::new(ModelKind::Sym, 9.8) }).unwrap();
    let tri = fit(&pts, &FitOptions { lm: tight(), ..FitOptions::new(ModelKind::Tri, 9.8) }).unwrap();
    assert!(
        (tri.cost_after - sym.cost_after).abs() < 1e-9 * sym.cost_after,
        "{} {}",
        tri.cost_after,
        sym.cost_after
    );
    let (mt, s) = (Matrix3::from_fn(|i, j| tri.matrix[i][j]), Matrix3::from_fn(|i, j| sym.matrix[i][j]));
    assert!((mt.transpose() * mt - s * s).abs().max() < 1e-6, "{mt} {s}");
    // The closed-form start lands on the optimum's neighbourhood: one or two iterations.
    let closed =
        fit(&pts, &FitOptions { start: Start::ClosedForm, ..FitOptions::new(ModelKind::Tri, 9.8) }).unwrap();
    assert!(
        closed.iterations <= 3 && closed.iterations < r.iterations,
        "{} {}",
        closed.iterations,
        r.iterations
    );
}

#[test]
fn seed_angles_are_reported_unidentifiable() {
    let mut rng = Rng::new(13);
    // A sensor really misaligned by a few degrees: h = R K (x + b), R a rotation, so the
    // raw readings are x = K⁻¹ Rᵀ (g d) − b.
    let rot = Rotation3::from_euler_angles(0.03, -0.05, 0.04);
    let k = Vector3::new(1.03, 0.96, 1.01);
    let b = Vector3::new(0.25, -0.15, 0.4);
    let kinv = Matrix3::from_diagonal(&k).try_inverse().unwrap();
    let pts: Vec<_> = (0..400)
        .map(|_| {
            let e = Vector3::new(rng.normal(), rng.normal(), rng.normal());
            kinv * (rot.inverse() * (9.8 * direction(&mut rng))) - b + 0.01 * e
        })
        .collect();

    let r = fit(&pts, &FitOptions::new(ModelKind::Seed, 9.8)).unwrap();
    let angles = r.unidentifiable.iter().find(|u| u.parameters.contains(&"dphi".to_string())).unwrap();
    assert_eq!(angles.parameters, ["dphi", "dtheta", "dpsi"]);
    assert!(angles.reason.en.contains("misalignment Δφ/Δθ/Δψ") && angles.reason.en.contains("second order"));
    assert!(angles.relative_eigenvalue < 1e-10, "{}", angles.relative_eigenvalue);
    assert_eq!(r.unidentifiable.len(), 1, "{:?}", r.unidentifiable);
    assert!(r.misalignment.is_none());
    assert!(r.sigma[6..].iter().all(Option::is_none));
    assert_eq!(r.verdict.level, Level::Warn);

    // The rotation is invisible: K and b come out as if there were none, within 3σ…
    let truth = ErrorModel::new(ModelKind::Seed, vec![k.x, k.y, k.z, b.x, b.y, b.z, 0.0, 0.0, 0.0]).unwrap();
    for j in 0..6 {
        let s = r.sigma[j].unwrap();
        assert!((r.params[j] - truth.params()[j]).abs() < 3.0 * s, "{j}");
    }
    // …the angles never move, and the cost is exactly the diagonal model's.
    assert!(r.params[6..].iter().all(|a| *a == 0.0), "{:?}", r.params);
    let diag = fit(&pts, &FitOptions::new(ModelKind::Diag, 9.8)).unwrap();
    assert!((r.cost_after - diag.cost_after).abs() < 1e-9 * diag.cost_after);
    // A nonzero start does not help: the cost barely depends on the angles.
    let mut init = ErrorModel::identity_params(ModelKind::Seed);
    init[6..].copy_from_slice(&[0.03, -0.05, 0.04]);
    let moved = fit(&pts, &FitOptions { init: Some(init), ..FitOptions::new(ModelKind::Seed, 9.8) }).unwrap();
    assert!(moved.unidentifiable.iter().any(|u| u.parameters.contains(&"dpsi".to_string())));
    assert!(moved.misalignment.is_none());
}

#[test]
fn scaling_g_scales_k_and_keeps_b() {
    let mut rng = Rng::new(14);
    let truth = ErrorModel::new(ModelKind::Diag, vec![0.99, 1.0, 0.995, 0.02, 0.27, 0.12]).unwrap();
    let pts = readings(&truth, 9.8, 10, 0.01, &mut rng, |_| true);
    let a = fit(&pts, &FitOptions { lm: tight(), ..FitOptions::new(ModelKind::Diag, 9.8) }).unwrap();
    let b = fit(&pts, &FitOptions { lm: tight(), ..FitOptions::new(ModelKind::Diag, 1.0) }).unwrap();
    for i in 0..3 {
        assert!((a.scale[i] / b.scale[i] - 9.8).abs() < 1e-8, "{:?} {:?}", a.scale, b.scale);
        assert!((a.bias[i] - b.bias[i]).abs() < 1e-8);
    }
    // The cost scales with g².
    assert!((a.cost_after / b.cost_after - 9.8 * 9.8).abs() < 1e-6 * 96.04);
}

#[test]
fn finite_differences_reach_the_analytic_optimum() {
    let mut rng = Rng::new(15);
    let truth =
        ErrorModel::new(ModelKind::Sym, vec![1.02, 0.97, 1.04, 0.015, -0.02, 0.01, -0.1, 0.3, 0.2]).unwrap();
    let pts = readings(&truth, 9.8, 300, 0.02, &mut rng, |_| true);
    let analytic = fit(&pts, &FitOptions::new(ModelKind::Sym, 9.8)).unwrap();
    let options = FitOptions {
        jacobian: JacobianKind::FiniteDifference { dp: -1e-7 },
        lm: LmOptions { epsilon_1: 1e-6, ..LmOptions::default() },
        ..FitOptions::new(ModelKind::Sym, 9.8)
    };
    let fd = fit(&pts, &options).unwrap();
    // A forward difference errs by O(dp·p); far inside the statistical uncertainty.
    for j in 0..9 {
        let s = analytic.sigma[j].unwrap();
        assert!((fd.params[j] - analytic.params[j]).abs() < 0.01 * s, "{j}");
    }
    assert_eq!(fd.sigma.len(), 9);
}

#[test]
fn closed_form_start_agrees_with_lm_and_helps() {
    let mut rng = Rng::new(16);
    let truth =
        ErrorModel::new(ModelKind::Sym, vec![1.02, 0.97, 1.04, 0.015, -0.02, 0.01, -0.1, 0.3, 0.2]).unwrap();
    let pts = readings(&truth, 9.8, 400, 0.005, &mut rng, |_| true);
    let given = fit(&pts, &FitOptions::new(ModelKind::Sym, 9.8)).unwrap();
    let cf =
        fit(&pts, &FitOptions { start: Start::ClosedForm, ..FitOptions::new(ModelKind::Sym, 9.8) }).unwrap();
    assert!(cf.closed_form_start);
    // 400 points are fitted whole, with no subsample first.
    assert_eq!((given.subsample_start, cf.subsample_start), (None, None));
    // The algebraic start is already within a few σ of the geometric optimum…
    for j in 0..9 {
        let s = given.sigma[j].unwrap();
        assert!((cf.start_params[j] - given.params[j]).abs() < 5.0 * s, "start {j}");
        assert!((cf.params[j] - given.params[j]).abs() < 1e-8, "end {j}");
    }
    // …so LM has less to do.
    assert!(cf.iterations <= given.iterations);
    assert!(cf.cost_start < 0.01 * given.cost_start);

    // On exact data the ellipsoid is the answer.
    let exact = readings(&truth, 9.8, 50, 0.0, &mut rng, |_| true);
    let e = fit_ellipsoid(&exact, Quadric::General).unwrap().model(ModelKind::Sym, 9.8);
    for (a, b) in e.params().iter().zip(truth.params()) {
        assert!((a - b).abs() < 1e-9);
    }
}

#[test]
fn poor_starts_converge() {
    let mut rng = Rng::new(17);
    let truth = ErrorModel::new(ModelKind::Diag, vec![1.03, 0.96, 1.01, 0.25, -0.15, 0.4]).unwrap();
    let pts = readings(&truth, 9.8, 200, 0.02, &mut rng, |_| true);
    let reference = fit(&pts, &FitOptions::new(ModelKind::Diag, 9.8)).unwrap();
    for init in [vec![3.0, 0.3, 2.0, 5.0, -5.0, 5.0], vec![0.1, 0.1, 0.1, 0.0, 0.0, 0.0]] {
        for start in [Start::Given, Start::ClosedForm] {
            let options =
                FitOptions { init: Some(init.clone()), start, ..FitOptions::new(ModelKind::Diag, 9.8) };
            let r = fit(&pts, &options).unwrap();
            for j in 0..6 {
                assert!((r.params[j] - reference.params[j]).abs() < 1e-7, "{init:?} {start:?} {j}");
            }
            assert_eq!(r.init_params, init);
        }
    }
}

#[test]
fn points_in_one_plane_are_reported() {
    let mut rng = Rng::new(18);
    let truth = ErrorModel::new(ModelKind::Diag, vec![1.03, 0.96, 1.01, 0.25, -0.15, 0.4]).unwrap();
    // The board turned about its z axis only: the readings lie in the plane x_z = −b_z.
    let inv = truth.matrix().try_inverse().unwrap();
    let pts: Vec<_> = (0..100)
        .map(|_| {
            let a = std::f64::consts::TAU * rng.uniform();
            let e = Vector3::new(rng.normal(), rng.normal(), 0.0);
            inv * Vector3::new(9.8 * a.cos(), 9.8 * a.sin(), 0.0) - truth.bias() + 0.01 * e
        })
        .collect();
    let r = fit(&pts, &FitOptions::new(ModelKind::Diag, 9.8)).unwrap();
    assert_eq!(r.verdict.level, Level::Fail, "{:?}", r.verdict);
    let names: Vec<&String> = r.unidentifiable.iter().flat_map(|u| &u.parameters).collect();
    assert!(names.contains(&&"kz".to_string()) && names.contains(&&"bz".to_string()), "{names:?}");
    assert!(!names.contains(&&"kx".to_string()));
    assert!(r.coverage.flatness < 1e-6);
    assert!(r.warnings.iter().any(|w| w.code == "fit.planar"));
    assert!(r.verdict.reason.en.contains("one plane"));
}

#[test]
fn points_on_one_face_are_reported() {
    let mut rng = Rng::new(19);
    let truth = ErrorModel::new(ModelKind::Diag, vec![1.03, 0.96, 1.01, 0.25, -0.15, 0.4]).unwrap();
    // Only tilts of less than 40° from +z.
    let cap = 40f64.to_radians().cos();
    let pts = readings(&truth, 9.8, 200, 0.01, &mut rng, |d| d.z > cap);
    let r = fit(&pts, &FitOptions::new(ModelKind::Diag, 9.8)).unwrap();
    assert_eq!(r.verdict.level, Level::Fail, "{:?}", r.verdict);
    assert_eq!(r.coverage.missing_faces, ["+x", "-x", "+y", "-y", "-z"]);
    let weak: Vec<&String> = r.unidentifiable.iter().flat_map(|u| &u.parameters).collect();
    assert!(weak.contains(&&"kz".to_string()) && weak.contains(&&"bz".to_string()), "{weak:?}");
    assert!(r.verdict.reason.en.contains("-z"));
    assert!(r.warnings.iter().any(|w| w.code == "fit.one_sided"));
}

#[test]
fn bad_inputs_are_errors() {
    let mut rng = Rng::new(20);
    let pts = readings(&ErrorModel::identity(ModelKind::Sym), 9.8, 8, 0.01, &mut rng, |_| true);
    let e = fit(&pts, &FitOptions::new(ModelKind::Sym, 9.8)).unwrap_err();
    assert_eq!(e, FitError::TooFewPoints { points: 8, params: 9 });
    assert_eq!(e.code(), "fit.too_few_points");
    assert!(!e.zh().is_empty() && e.to_string().contains("at least 9"));
    let mut bad = pts.clone();
    bad[5].z = f64::NAN;
    assert_eq!(
        fit(&bad, &FitOptions::new(ModelKind::Diag, 9.8)).unwrap_err(),
        FitError::NotFinite { index: 5 }
    );
    bad[5].z = f64::INFINITY;
    assert_eq!(fit(&bad, &FitOptions::new(ModelKind::Diag, 9.8)).unwrap_err().code(), "fit.not_finite");
    for target in [f64::NAN, 0.0, -9.8, f64::INFINITY] {
        let e = fit(&pts, &FitOptions::new(ModelKind::Diag, target)).unwrap_err();
        assert!(matches!(e, FitError::BadTarget { .. }), "{e}");
    }
}

#[test]
fn a_hundred_thousand_points_fit() {
    let mut rng = Rng::new(21);
    let truth =
        ErrorModel::new(ModelKind::Sym, vec![1.02, 0.97, 1.04, 0.015, -0.02, 0.01, -0.1, 0.3, 0.2]).unwrap();
    let pts = readings(&truth, 9.8, 100_000, 0.05, &mut rng, |_| true);
    let r = fit(&pts, &FitOptions::new(ModelKind::Sym, 9.8)).unwrap();
    assert_within_3_sigma(&r, &truth);
    assert_eq!(r.residuals_after.len(), 100_000);
    assert!(serde_json::to_string(&r.verdict).unwrap().contains("pass"));
}
