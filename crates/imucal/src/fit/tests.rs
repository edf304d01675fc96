use super::*;
use crate::fit::lm::Normal;
use crate::lang::Bilingual;
use crate::par::CHUNK;

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

#[test]
fn a_pass_is_the_ordered_sum_of_its_chunks() {
    let points: Vec<Vector3<f64>> = (0..3 * CHUNK + 5).map(|k| Vector3::new(k as f64, 0.0, 0.0)).collect();
    // A pass over them is the ordered sum of the chunks' sums, bit for bit.
    let problem = Problem {
        points: &points,
        kind: ModelKind::Diag,
        target: 1.0,
        jacobian: JacobianKind::Analytic,
        unit: &[],
    };
    let p = [1e-3, 1e-3, 1e-3, 0.0, 0.0, 0.0];
    let whole = problem.accumulate(&p, true);
    let mut cost = 0.0;
    for chunk in points.chunks(CHUNK) {
        cost += Problem { points: chunk, ..problem }.accumulate(&p, true).cost;
    }
    assert_eq!(whole.cost.to_bits(), cost.to_bits());
}

fn sphere(n: usize, g: f64) -> Vec<Vector3<f64>> {
    (0..n)
        .map(|i| {
            let z = 1.0 - 2.0 * (i as f64 + 0.5) / n as f64;
            let phi = i as f64 * 2.399_963_229_728_653;
            let r = (1.0 - z * z).sqrt();
            g * Vector3::new(r * phi.cos(), r * phi.sin(), z)
        })
        .collect()
}

#[test]
fn one_pass_sums_match_row_by_row_normal_equations() {
    // Reference: the full outer product of every row, summed by Normal::add_row.
    let pts: Vec<Vector3<f64>> = sphere(40, 9.8)
        .iter()
        .enumerate()
        .map(|(i, p)| p.component_mul(&Vector3::new(1.02, 0.97, 1.01)) + Vector3::repeat(0.01 * i as f64))
        .collect();
    for kind in [ModelKind::Diag, ModelKind::Seed, ModelKind::Sym, ModelKind::Tri] {
        let mut p = ErrorModel::identity_params(kind);
        for (i, v) in p.iter_mut().enumerate() {
            *v += 0.01 * (i as f64 + 1.0);
        }
        let model = ErrorModel::new(kind, p.clone()).unwrap();
        let np = kind.param_count();
        let mut want = Normal::zeros(np);
        let mut row = vec![0.0; np];
        for x in &pts {
            let r = model.residual_gradient(x, 9.8, &mut row);
            want.cost += r * r;
            want.add_row(&row, r);
        }
        for jacobian in [JacobianKind::Analytic, JacobianKind::FiniteDifference { dp: 1e-7 }] {
            let got = Problem { points: &pts, kind, target: 9.8, jacobian, unit: &[] }.accumulate(&p, true);
            // Exact up to summation order for the analytic rows; O(dp) for differences.
            let tol = if jacobian == JacobianKind::Analytic { 1e-12 } else { 1e-4 };
            let scale = want.jtj.abs().max();
            assert!((got.jtj.clone() - got.jtj.transpose()).abs().max() == 0.0, "{kind}");
            assert!((got.jtj - &want.jtj).abs().max() <= tol * scale, "{kind} {jacobian:?}");
            assert!((got.jtr - &want.jtr).abs().max() <= tol * scale.sqrt() * want.cost.sqrt());
            assert!((got.cost - want.cost).abs() <= 1e-12 * want.cost);
        }
    }
}

#[test]
fn default_bounds_follow_the_documented_rule() {
    let pts = sphere(30, 9.8);
    let r = fit(&pts, &FitOptions::new(ModelKind::Diag, 9.8)).unwrap();
    // Matrix unit g/mean‖x‖ = 1, bias unit mean‖x‖ = 9.8.
    assert!((r.p_max[0] - 100.0).abs() < 1e-9 && (r.p_max[3] - 980.0).abs() < 1e-9, "{:?}", r.p_max);
    assert_eq!(r.p_min[3], -r.p_max[3]);
}

#[test]
fn exact_points_on_one_face_fail_with_the_axis_named() {
    // Noise-free: σ is ~0, so only the geometry can tell.
    let truth = ErrorModel::new(ModelKind::Diag, vec![1.01, 0.99, 1.02, 0.1, -0.2, 0.3]).unwrap();
    let m = truth.matrix().try_inverse().unwrap();
    let pts: Vec<Vector3<f64>> =
        sphere(200, 9.8).into_iter().filter(|d| d.z > 0.8 * 9.8).map(|h| m * h - truth.bias()).collect();
    assert!(pts.len() >= 10);
    let r = fit(&pts, &FitOptions::new(ModelKind::Diag, 9.8)).unwrap();
    assert_eq!(r.verdict.level, Level::Fail, "{:?}", r.verdict);
    assert!(
        r.unidentifiable.iter().any(|u| u.indices == [2, 5] && u.parameters == ["kz", "bz"]),
        "{:?}",
        r.unidentifiable
    );
    assert!(
        r.verdict.reason.en.contains("+z face") || r.verdict.reason.en.contains("kz"),
        "{}",
        r.verdict.reason.en
    );
}

#[test]
fn already_calibrated_data_passes_at_once() {
    let pts = sphere(30, 9.8);
    let r = fit(&pts, &FitOptions::new(ModelKind::Diag, 9.8)).unwrap();
    // Residuals are at rounding level, so the parameters must stay the identity.
    assert!(r.params.iter().zip(&r.init_params).all(|(a, b)| (a - b).abs() < 1e-12), "{:?}", r.params);
    assert!(r.rms_after < 1e-12);
    assert_eq!(r.verdict.level, Level::Pass, "{:?}", r.verdict);
    assert!(r.unidentifiable.is_empty());
    assert_eq!(r.coverage.faces.iter().sum::<usize>(), 30);
    assert!(r.coverage.missing_faces.is_empty());
    assert!(r.coverage.scatter_eigenvalues.iter().all(|l| (l - 1.0 / 3.0).abs() < 0.05));
}

#[test]
fn errors_name_the_problem() {
    let pts = sphere(30, 9.8);
    let mut o = FitOptions::new(ModelKind::Sym, 9.8);
    o.init = Some(vec![1.0; 6]);
    let e = fit(&pts, &o).unwrap_err();
    assert_eq!(
        e,
        FitError::BadOptions {
            option: "init",
            problem: OptionProblem::WrongLength { expected: 9, found: 6 }
        }
    );
    assert!(e.to_string().starts_with("option init has 6 values"), "{e}");
    assert!(e.zh().starts_with("选项 init 有 6 个值"), "{}", e.zh());
    let o = FitOptions { jacobian: JacobianKind::FiniteDifference { dp: 0.0 }, ..FitOptions::default() };
    assert_eq!(fit(&pts, &o).unwrap_err().code(), "fit.bad_options");
    assert_eq!(fit(&pts, &FitOptions::new(ModelKind::Diag, -1.0)).unwrap_err().code(), "fit.bad_target");
}

#[test]
fn a_large_fit_starts_from_its_subsample_and_ends_at_the_same_optimum() {
    // Noise from a fixed sequence, so the optimum is not the truth exactly.
    let n = SUBSAMPLE_ABOVE + 1;
    let points: Vec<Vector3<f64>> = sphere(n, 1.0)
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let noise = 1e-3 * ((i as f64 * 0.618_034).fract() - 0.5);
            (p * (1.0 + noise)).component_mul(&Vector3::new(0.9, 1.1, 1.05)) + Vector3::new(0.1, -0.05, 0.2)
        })
        .collect();
    let options =
        FitOptions { model: ModelKind::Sym, target: 1.0, per_point: false, ..FitOptions::default() };
    let report = fit(&points, &options).unwrap();
    assert_eq!(report.subsample_start, Some(n.div_ceil(n / SUBSAMPLE_POINTS)));
    assert_ne!(report.start_params, report.init_params);
    assert!(report.iterations <= 2, "{} iterations from the subsample's optimum", report.iterations);
    let problem = Problem {
        points: &points,
        kind: ModelKind::Sym,
        target: 1.0,
        jacobian: JacobianKind::Analytic,
        unit: &[],
    };
    assert_eq!(report.cost_before, problem.accumulate(&report.init_params, false).cost);

    // The whole set from the identity, without the subsample: the same optimum.
    let unit = units(ModelKind::Sym, 1.0, 1.0);
    let bounds = bounds(&options, &report.init_params, &unit);
    let direct = lm::minimize(&problem, &report.init_params, Some(&bounds), &options.lm).unwrap();
    assert!(direct.iterations > report.iterations);
    for (j, (a, b)) in report.params.iter().zip(&direct.params).enumerate() {
        let sigma = report.sigma[j].unwrap();
        assert!((a - b).abs() < 1e-6 * sigma, "{}: {a} against {b} (σ {sigma})", report.param_names[j]);
    }
}
