use super::*;
use crate::lang::Bilingual;

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

/// Rosenbrock as least squares: r = (10 (y − x²), 1 − x), minimum at (1, 1).
struct Rosenbrock;
impl LeastSquares for Rosenbrock {
    fn params(&self) -> usize {
        2
    }
    fn residual_count(&self) -> usize {
        2
    }
    fn accumulate(&self, p: &[f64], want: bool) -> Normal {
        let (x, y) = (p[0], p[1]);
        let r = [10.0 * (y - x * x), 1.0 - x];
        let mut n = if want { Normal::zeros(2) } else { Normal::cost_only(0.0) };
        n.cost = r[0] * r[0] + r[1] * r[1];
        if want {
            n.add_row(&[-20.0 * x, 10.0], r[0]);
            n.add_row(&[-1.0, 0.0], r[1]);
        }
        n
    }
}

/// A linear problem r = M p − y with a known solution (solved by normal equations).
struct Linear {
    m: Vec<[f64; 2]>,
    y: Vec<f64>,
}
impl LeastSquares for Linear {
    fn params(&self) -> usize {
        2
    }
    fn residual_count(&self) -> usize {
        self.y.len()
    }
    fn accumulate(&self, p: &[f64], want: bool) -> Normal {
        let mut n = Normal::zeros(2);
        for (row, y) in self.m.iter().zip(&self.y) {
            let r = row[0] * p[0] + row[1] * p[1] - y;
            n.cost += r * r;
            if want {
                n.add_row(row, r);
            }
        }
        n
    }
}

/// F = 100 + (p − 1)², whose gradient carries an error of ±1.2e-7 that flips with the
/// last bit of p, as a sum over a million samples carries rounding: too much for the
/// gradient test (cosine 1.2e-8 > 1e-8), yet its square is below ε·F.
struct Rounded;
impl LeastSquares for Rounded {
    fn params(&self) -> usize {
        1
    }
    fn residual_count(&self) -> usize {
        1_000_000
    }
    fn accumulate(&self, p: &[f64], want: bool) -> Normal {
        let mut n = Normal::zeros(1);
        n.cost = 100.0 + (p[0] - 1.0).powi(2);
        if want {
            let noise = if p[0].to_bits() & 1 == 0 { 1.2e-7 } else { -1.2e-7 };
            n.jtj[(0, 0)] = 1.0;
            n.jtr[0] = p[0] - 1.0 + noise;
        }
        n
    }
}

#[test]
fn a_gradient_lost_in_rounding_stops_at_the_rounding_limit() {
    let r = minimize(&Rounded, &[0.0], None, &LmOptions::default()).unwrap();
    assert_eq!(r.termination, Termination::RoundingLimit, "{:?}", r.history);
    // The rejected steps grow λ until the predicted reduction falls below ε·F; without
    // the test LM damps on until the step test stops it, at iteration 14 here.
    assert!(r.iterations < 20, "{} iterations: {:?}", r.iterations, r.history);
    assert!((r.params[0] - 1.0).abs() < 1e-6);
}

#[test]
fn every_update_rule_solves_rosenbrock() {
    for update in [UpdateType::Nielsen, UpdateType::LevenbergMarquardt, UpdateType::Quadratic] {
        for damping in [Damping::Marquardt, Damping::Levenberg] {
            let options = LmOptions { update, damping, max_iterations: 2000, ..LmOptions::default() };
            let r = minimize(&Rosenbrock, &[-1.2, 1.0], None, &options).unwrap();
            assert!(
                (r.params[0] - 1.0).abs() < 1e-6 && (r.params[1] - 1.0).abs() < 1e-6,
                "{update:?} {damping:?} {r:?}"
            );
            assert_ne!(r.termination, Termination::MaxIterations);
            assert_eq!(r.history.len(), r.iterations + 1);
            assert!(r.history.windows(2).all(|w| w[1].cost <= w[0].cost));
            // The normal equations reported are those at the returned parameters.
            assert_eq!(r.normal, Rosenbrock.accumulate(&r.params, true), "{update:?} {damping:?}");
        }
    }
}

/// Rosenbrock that asks for its trial costs first, counting the Jacobians it is asked for.
struct CostFirst(std::cell::Cell<usize>);
impl LeastSquares for CostFirst {
    fn params(&self) -> usize {
        2
    }
    fn residual_count(&self) -> usize {
        2
    }
    fn accumulate(&self, p: &[f64], want: bool) -> Normal {
        self.0.set(self.0.get() + usize::from(want));
        Rosenbrock.accumulate(p, want)
    }
    fn cost_first(&self) -> bool {
        true
    }
}

#[test]
fn cost_first_takes_the_same_steps_and_a_jacobian_only_for_accepted_ones() {
    for update in [UpdateType::Nielsen, UpdateType::LevenbergMarquardt, UpdateType::Quadratic] {
        let options = LmOptions { update, max_iterations: 2000, ..LmOptions::default() };
        let plain = minimize(&Rosenbrock, &[-1.2, 1.0], None, &options).unwrap();
        let counted = CostFirst(std::cell::Cell::new(0));
        let first = minimize(&counted, &[-1.2, 1.0], None, &options).unwrap();
        assert_eq!(first, plain, "{update:?}");
        assert!(plain.accepted_steps < plain.iterations, "{update:?}: no step was rejected");
        assert_eq!(counted.0.get(), 1 + first.accepted_steps, "{update:?}");
    }
}

#[test]
fn linear_problem_matches_the_normal_equations() {
    let m: Vec<[f64; 2]> = (0..7).map(|i| [1.0, i as f64]).collect();
    let y = vec![0.1, 1.2, 1.9, 3.2, 3.9, 5.1, 6.0];
    // Closed-form simple regression.
    let n = 7.0;
    let (sx, sy) = (21.0, y.iter().sum::<f64>());
    let sxx = 91.0;
    let sxy: f64 = y.iter().enumerate().map(|(i, y)| i as f64 * y).sum();
    let slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);
    let icpt = (sy - slope * sx) / n;
    let r = minimize(&Linear { m, y }, &[0.0, 0.0], None, &LmOptions::default()).unwrap();
    assert!((r.params[0] - icpt).abs() < 1e-10 && (r.params[1] - slope).abs() < 1e-10, "{r:?}");
}

#[test]
fn bounds_are_respected() {
    let bounds = Bounds { min: vec![-2.0, -2.0], max: vec![0.5, 2.0] };
    let r = minimize(&Rosenbrock, &[-1.2, 1.0], Some(&bounds), &LmOptions::default()).unwrap();
    assert!(r.params[0] <= 0.5 && r.params[0] >= -2.0);
    // On the boundary x = 0.5 the best y is x² = 0.25.
    assert!((r.params[0] - 0.5).abs() < 1e-6 && (r.params[1] - 0.25).abs() < 1e-3, "{r:?}");
}

#[test]
fn bad_inputs_are_errors_and_non_finite_is_an_outcome() {
    let o = LmOptions::default();
    let e = minimize(&Rosenbrock, &[1.0], None, &o).unwrap_err();
    assert_eq!(e.code(), "lm.bad_option");
    assert!(e.to_string().contains("p_init"));
    let e = minimize(&Rosenbrock, &[f64::NAN, 1.0], None, &o).unwrap_err();
    assert_eq!(e, LmError::BadOption { option: "p_init", problem: OptionProblem::NotFinite });
    let bad = Bounds { min: vec![1.0, 0.0], max: vec![0.0, 1.0] };
    let e = minimize(&Rosenbrock, &[0.0, 0.0], Some(&bad), &o).unwrap_err();
    assert_eq!(e, LmError::BadOption { option: "p_min", problem: OptionProblem::EmptyRange { index: 0 } });
    let neg = LmOptions { epsilon_2: -1.0, ..o.clone() };
    assert!(minimize(&Rosenbrock, &[0.0, 0.0], None, &neg).is_err());
    let r = minimize(&Rosenbrock, &[1e200, 1.0], None, &o).unwrap();
    assert_eq!(r.termination, Termination::NotFinite);
    assert_eq!(r.iterations, 0);
}

/// A problem whose normal equations have fewer parameters than it declares.
struct WrongSize;
impl LeastSquares for WrongSize {
    fn params(&self) -> usize {
        3
    }
    fn residual_count(&self) -> usize {
        5
    }
    fn accumulate(&self, _p: &[f64], _want: bool) -> Normal {
        let mut n = Normal::zeros(2);
        n.add_row(&[1.0, 2.0], 0.5);
        n.cost = 0.25;
        n
    }
}

#[test]
fn normal_equations_of_the_wrong_size_are_not_finite() {
    for damping in [Damping::Marquardt, Damping::Levenberg] {
        let o = LmOptions { damping, ..LmOptions::default() };
        let r = minimize(&WrongSize, &[0.0; 3], None, &o).unwrap();
        assert_eq!(r.termination, Termination::NotFinite);
        assert_eq!(r.iterations, 0);
    }
}

#[test]
fn iteration_limit_is_an_outcome() {
    let o = LmOptions { max_iterations: 2, ..LmOptions::default() };
    let r = minimize(&Rosenbrock, &[-1.2, 1.0], None, &o).unwrap();
    assert_eq!(r.termination, Termination::MaxIterations);
    assert_eq!(r.iterations, 2);
    assert_eq!(r.history.len(), 3);
    assert!(r.cost <= r.initial_cost);
}

#[test]
fn difference_step_follows_lm_m() {
    assert_eq!(difference_step(2.0, -0.001), -0.002);
    assert_eq!(difference_step(0.0, -0.001), -0.001);
}
