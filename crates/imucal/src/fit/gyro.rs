//! The gyroscope between still poses (imu_tk's multi-position calibration: Tedaldi, Pretto
//! and Menegatti, ICRA 2014). The model is the course's, `ω = T K (x + b)`, with `T` full
//! (unit diagonal, six misalignments), `K` diagonal and `b` the bias. The bias comes first,
//! from the still intervals (`b = −mean x` there, where `ω = 0`); LM then fits `T`, `K` and
//! optionally a correction of `b` (9 or 12 parameters) so that each turn, integrated from
//! the still pose before it to the one after, carries the gravity direction the
//! accelerometer saw before onto the one it saw after:
//!
//! ```text
//! r_i = R_iᵀ u_i − v_i,    R_i = ∏ RK4 steps of q̇ = ½ q ⊗ (0, ω(x_k)),
//! ```
//!
//! `u_i`, `v_i` the unit gravity directions before and after turn `i`, three residuals a
//! turn. The integration is imu_tk's (`quatIntegrationStepRK4`: ω at both ends of a step and
//! their mean in the middle, the quaternion normalised after each step). The Jacobian is by
//! forward differences; `σ` from `JᵀJ` and the residual variance, as for the other fits.
//! LM starts from `T = I` and a scale read off the turns (`start_scale`), so raw counts
//! need no unit given (imu_tk is told `1/6258` for its example's).

use nalgebra::{DMatrix, Matrix3, Quaternion, UnitQuaternion, Vector3, Vector4};
use serde::Serialize;
use ts_rs::TS;

use crate::fit::lm::{self, LeastSquares, LmError, LmOptions, Normal, Termination};
use crate::par;

/// The fewest turns that determine 12 parameters with three residuals each, and some to
/// spare (imu_tk asks for at least 12 poses, so 11 turns).
pub const MIN_TURNS: usize = 11;

/// The parameters in the order fitted.
pub const GYRO_PARAMS: [&str; 12] =
    ["t_xy", "t_xz", "t_yx", "t_yz", "t_zx", "t_zy", "kx", "ky", "kz", "bx", "by", "bz"];

/// One turn between two still poses: the unit gravity directions the accelerometer saw
/// before and after it (sensor frame), and the raw rates of the records from the last still
/// record before to the first still record after.
#[derive(Debug, Clone, PartialEq)]
pub struct GyroTurn {
    pub before: Vector3<f64>,
    pub after: Vector3<f64>,
    pub rates: Vec<Vector3<f64>>,
}

/// `ω = T K (x + b)` for a gyroscope.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, TS)]
pub struct GyroModel {
    /// `T` (`transform[row][col]`), unit diagonal.
    pub transform: [[f64; 3]; 3],
    pub scale: [f64; 3],
    /// `b` in the rates' unit.
    pub bias: [f64; 3],
}

impl GyroModel {
    /// The model of the parameters `p` ([`GYRO_PARAMS`]; a missing bias correction is 0) on
    /// top of the bias `bias`.
    fn of(p: &[f64], bias: Vector3<f64>) -> GyroModel {
        let b = |i: usize| p.get(9 + i).copied().unwrap_or(0.0);
        GyroModel {
            transform: [[1.0, p[0], p[1]], [p[2], 1.0, p[3]], [p[4], p[5], 1.0]],
            scale: [p[6], p[7], p[8]],
            bias: [bias.x + b(0), bias.y + b(1), bias.z + b(2)],
        }
    }

    /// The model's values in [`GYRO_PARAMS`]' order (the bias whole, not a correction).
    pub fn values(&self) -> [f64; 12] {
        let (t, k, b) = (self.transform, self.scale, self.bias);
        [t[0][1], t[0][2], t[1][0], t[1][2], t[2][0], t[2][1], k[0], k[1], k[2], b[0], b[1], b[2]]
    }

    /// `T K`.
    fn matrix(&self) -> Matrix3<f64> {
        Matrix3::from_fn(|r, c| self.transform[r][c] * self.scale[c])
    }

    /// The calibrated rate of a raw one.
    pub fn apply(&self, x: &Vector3<f64>) -> Vector3<f64> {
        self.matrix() * (x + Vector3::from(self.bias))
    }
}

crate::messages! {
    /// Why the gyroscope cannot be fitted.
    #[derive(Debug, Clone, PartialEq)]
    pub enum GyroError about File impl Error {
        /// Too few turns between still poses for the parameters.
        TooFewTurns { turns: usize, needed: usize } => "gyro.too_few_turns",
            en: "{turns} turns between still poses are too few to calibrate the gyroscope; record at least {needed} (hold, turn, hold, …)",
            zh: "静止姿态之间只有 {turns} 次转动，不足以标定陀螺仪；请至少记录 {needed} 次（静止、转动、静止……）";
        /// A rate or a direction is NaN or infinite.
        NotFinite { turn: usize } => "gyro.not_finite",
            en: "turn {turn} holds a rate or a direction that is not a finite number",
            zh: "第 {turn} 次转动含有非有限数的角速度或方向";
        /// The sample rate is not a positive number.
        BadRate { rate_hz: f64 } => "gyro.bad_rate" about Options,
            en: "the sample rate {rate_hz} Hz is not a positive number",
            zh: "采样率 {rate_hz} Hz 不是正数";
        /// Fields 4–6 of a one-table session hold another sensor, named in both languages.
        NotGyroscope { what: &'static str, what_zh: &'static str } => "gyro.not_gyroscope",
            en: "fields 4–6 hold {what}, not a gyroscope: a whole-IMU table has the accelerometer in fields 1–3 and the gyroscope in 4–6; give the gyroscope's own table",
            zh: "第 4–6 个字段是{what_zh}，不是陀螺仪：完整 IMU 数据表的字段 1–3 为加速度计、4–6 为陀螺仪；请另给陀螺仪的数据表",
            params { "what" => *what };
        /// A table without the gyroscope's three fields.
        NoGyroscope { fields: usize } => "gyro.no_gyroscope",
            en: "the recording has no gyroscope: {fields} fields, where the accelerometer and the gyroscope need 6 (or give the gyroscope's own table)",
            zh: "记录中没有陀螺仪：只有 {fields} 个字段，加速度计和陀螺仪共需 6 个（或另给陀螺仪的数据表）";
        /// No timestamps and no rate given.
        NoRate => "gyro.no_rate" about Options,
            en: "the recording has no timestamps, so its sample rate is unknown; give the rate",
            zh: "记录没有时间戳，采样率未知；请给出采样率";
        Lm(LmError),
    }
}

/// A fitted gyroscope.
#[derive(Debug, Clone, PartialEq, Serialize, TS)]
pub struct GyroFit {
    pub model: GyroModel,
    /// The parameters fitted ([`GYRO_PARAMS`], the bias ones only when fitted), their values
    /// and σ (`None` where `JᵀJ` is singular).
    pub param_names: Vec<&'static str>,
    pub params: Vec<f64>,
    pub sigma: Vec<Option<f64>>,
    /// The angle between the carried and the seen gravity direction after each turn (°),
    /// at LM's start (`T = I`, `K` from the turns' angles, the still bias) and after.
    pub angles_before_deg: Vec<f64>,
    pub angles_after_deg: Vec<f64>,
    pub termination: Termination,
    pub iterations: usize,
}

/// The gyroscope fitted to `turns` at `rate_hz`, from the still bias `bias` (`−mean x` over
/// the still intervals); `fit_bias` also fits a correction of it.
pub fn fit_gyro(
    turns: &[GyroTurn],
    rate_hz: f64,
    bias: Vector3<f64>,
    fit_bias: bool,
    options: &LmOptions,
) -> Result<GyroFit, GyroError> {
    if !(rate_hz.is_finite() && rate_hz > 0.0) {
        return Err(GyroError::BadRate { rate_hz });
    }
    if turns.len() < MIN_TURNS {
        return Err(GyroError::TooFewTurns { turns: turns.len(), needed: MIN_TURNS });
    }
    if let Some(turn) = turns.iter().position(|t| !finite_turn(t)) {
        return Err(GyroError::NotFinite { turn });
    }
    if !bias.iter().all(|v| v.is_finite()) {
        return Err(GyroError::NotFinite { turn: 0 });
    }
    let problem = TurnProblem { turns, dt: 1.0 / rate_hz, bias, params: if fit_bias { 12 } else { 9 } };
    let k0 = start_scale(turns, problem.dt, bias);
    let start: Vec<f64> =
        GYRO_PARAMS[..problem.params].iter().map(|n| if n.starts_with('k') { k0 } else { 0.0 }).collect();
    let report = lm::minimize(&problem, &start, None, options)?;
    let sigma = sigma(&report.normal.jtj, report.cost, 3 * turns.len(), problem.params);
    let angles = |p: &[f64]| turns.iter().map(|t| problem.angle_deg(t, p)).collect();
    Ok(GyroFit {
        model: GyroModel::of(&report.params, bias),
        param_names: GYRO_PARAMS[..problem.params].to_vec(),
        angles_before_deg: angles(&start),
        angles_after_deg: angles(&report.params),
        params: report.params,
        sigma,
        termination: report.termination,
        iterations: report.iterations,
    })
}

/// The scale LM starts from, in rad/s per unit of the rates, so that raw counts need no
/// guess: a turn's rotation is at least the angle between the gravity directions before and
/// after it and at most `K ∫ ‖x + b‖ dt`, equal for a turn about one axis across gravity, so
/// the largest ratio of the two over the turns (1 when there is none).
fn start_scale(turns: &[GyroTurn], dt: f64, bias: Vector3<f64>) -> f64 {
    let ratio = |t: &GyroTurn| {
        t.before.angle(&t.after) / (t.rates.iter().map(|x| (x + bias).norm()).sum::<f64>() * dt)
    };
    let k = turns.iter().map(ratio).filter(|r| r.is_finite() && *r > 0.0).fold(0.0, f64::max);
    if k > 0.0 {
        k
    } else {
        1.0
    }
}

fn finite_turn(t: &GyroTurn) -> bool {
    t.before.iter().chain(t.after.iter()).chain(t.rates.iter().flatten()).all(|v| v.is_finite())
}

/// `σᵢ = √(s² (JᵀJ)⁻¹ᵢᵢ)`, `s² = cost / (N − p)`.
fn sigma(jtj: &DMatrix<f64>, cost: f64, residuals: usize, params: usize) -> Vec<Option<f64>> {
    let s2 = cost / residuals.saturating_sub(params).max(1) as f64;
    match jtj.clone().try_inverse() {
        Some(inv) => (0..params).map(|i| Some((s2 * inv[(i, i)]).max(0.0).sqrt())).collect(),
        None => vec![None; params],
    }
}

/// The turns as a least-squares problem ([module docs](self)).
struct TurnProblem<'a> {
    turns: &'a [GyroTurn],
    dt: f64,
    bias: Vector3<f64>,
    params: usize,
}

impl TurnProblem<'_> {
    /// `R_iᵀ u_i − v_i` of `turn` under each parameter vector of `sets`, integrated side by
    /// side: one RK4 step depends on the one before, so a single integration waits on its
    /// own latency, while the sets' steps are independent and overlap. Each set's
    /// arithmetic is [`integrate`]'s, to the bit.
    fn residual_sets(&self, turn: &GyroTurn, sets: &[Vec<f64>]) -> Vec<Vector3<f64>> {
        let models: Vec<(Matrix3<f64>, Vector3<f64>)> = sets
            .iter()
            .map(|p| {
                let model = GyroModel::of(p, self.bias);
                (model.matrix(), Vector3::from(model.bias))
            })
            .collect();
        let mut rates = turn.rates.iter();
        let mut q = vec![Vector4::new(1.0, 0.0, 0.0, 0.0); models.len()];
        if let Some(first) = rates.next() {
            let mut w0: Vec<Vector3<f64>> = models.iter().map(|(m, b)| m * (first + b)).collect();
            for x in rates {
                for ((q, w0), (m, b)) in q.iter_mut().zip(&mut w0).zip(&models) {
                    let w1 = m * (x + b);
                    *q = rk4_step(q, w0, &w1, self.dt);
                    *w0 = w1;
                }
            }
        }
        q.iter()
            .map(|q| {
                let rotation = UnitQuaternion::from_quaternion(Quaternion::new(q[0], q[1], q[2], q[3]));
                rotation.inverse_transform_vector(&turn.before) - turn.after
            })
            .collect()
    }

    fn angle_deg(&self, turn: &GyroTurn, p: &[f64]) -> f64 {
        let carried = self.residual_sets(turn, &[p.to_vec()])[0] + turn.after;
        carried.angle(&turn.after).to_degrees()
    }

    /// The residuals of every turn under each of `sets`: `out[s]` holds set `s`'s, three a
    /// turn in order. The turns are spread over the threads; each is independent, so the
    /// result does not depend on how.
    fn residuals(&self, sets: &[Vec<f64>]) -> Vec<Vec<f64>> {
        let per_turn = par::map(self.turns, |t| self.residual_sets(t, sets));
        (0..sets.len()).map(|s| per_turn.iter().flat_map(|r| r[s].iter().copied()).collect()).collect()
    }
}

impl LeastSquares for TurnProblem<'_> {
    fn params(&self) -> usize {
        self.params
    }

    fn residual_count(&self) -> usize {
        3 * self.turns.len()
    }

    /// The Jacobian is one more integration a parameter; the cost, the first of them.
    fn cost_first(&self) -> bool {
        true
    }

    fn accumulate(&self, p: &[f64], want: bool) -> Normal {
        if !want {
            let r = self.residuals(&[p.to_vec()]).swap_remove(0);
            return Normal::cost_only(r.iter().map(|v| v * v).sum());
        }
        // Forward differences, one column a parameter: `p`, then `p` moved by `h` along
        // each parameter, all integrated in one pass.
        let steps: Vec<f64> = p.iter().map(|v| 1e-7 * v.abs().max(1e-2)).collect();
        let mut sets = vec![p.to_vec()];
        sets.extend(steps.iter().enumerate().map(|(j, h)| {
            let mut q = p.to_vec();
            q[j] += h;
            q
        }));
        let mut all = self.residuals(&sets).into_iter();
        let r = all.next().unwrap_or_default();
        let cost = r.iter().map(|v| v * v).sum();
        let columns: Vec<Vec<f64>> = all
            .zip(&steps)
            .map(|(moved, h)| moved.iter().zip(&r).map(|(a, b)| (a - b) / h).collect())
            .collect();
        let mut normal = Normal::zeros(self.params);
        normal.cost = cost;
        for (k, rk) in r.iter().enumerate() {
            let row: Vec<f64> = columns.iter().map(|c| c[k]).collect();
            normal.add_row(&row, *rk);
        }
        normal
    }
}

/// The rotation from the frame at the first rate to the frame at the last, by imu_tk's RK4
/// steps between consecutive rates `dt` apart.
pub fn integrate(rates: impl IntoIterator<Item = Vector3<f64>>, dt: f64) -> UnitQuaternion<f64> {
    let mut q = Vector4::new(1.0, 0.0, 0.0, 0.0); // w, x, y, z
    let mut rates = rates.into_iter();
    let Some(mut w0) = rates.next() else { return UnitQuaternion::identity() };
    for w1 in rates {
        q = rk4_step(&q, &w0, &w1, dt);
        w0 = w1;
    }
    UnitQuaternion::from_quaternion(Quaternion::new(q[0], q[1], q[2], q[3]))
}

/// `q̇ = ½ q ⊗ (0, ω)` for `q = (w, x, y, z)` (imu_tk's `½ Ω(ω) q`).
fn rate_of(q: &Vector4<f64>, w: &Vector3<f64>) -> Vector4<f64> {
    0.5 * Vector4::new(
        -q[1] * w.x - q[2] * w.y - q[3] * w.z,
        q[0] * w.x + q[2] * w.z - q[3] * w.y,
        q[0] * w.y - q[1] * w.z + q[3] * w.x,
        q[0] * w.z + q[1] * w.y - q[2] * w.x,
    )
}

fn rk4_step(q: &Vector4<f64>, w0: &Vector3<f64>, w1: &Vector3<f64>, dt: f64) -> Vector4<f64> {
    let mid = (w0 + w1) * 0.5;
    let k1 = rate_of(q, w0);
    let k2 = rate_of(&(q + k1 * (0.5 * dt)), &mid);
    let k3 = rate_of(&(q + k2 * (0.5 * dt)), &mid);
    let k4 = rate_of(&(q + k3 * dt), w1);
    (q + (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (dt / 6.0)).normalize()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lang::Bilingual;
    use crate::simulate::{gyro_truth as truth, Rng};
    use nalgebra::{Rotation3, Unit};

    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    const RATE: f64 = 100.0;

    /// `count` turns of 60–150° about random axes, 1 s each with a smooth speed profile;
    /// raw rates with noise `sigma` (rad/s) under `truth`, gravity seen exactly.
    fn session(count: usize, sigma: f64, seed: u64) -> Vec<GyroTurn> {
        let mut rng = Rng::new(seed);
        let inverse = truth().matrix().try_inverse().unwrap();
        let b = Vector3::from(truth().bias);
        let mut gravity = Vector3::new(0.0, 0.0, 1.0);
        let steps = RATE as usize;
        (0..count)
            .map(|_| {
                let axis = Unit::new_normalize(rng.normal3());
                let angle = (60.0 + 90.0 * rng.uniform()).to_radians();
                // θ(t) = angle (t − sin(2πt/T) T/2π) / T: zero rate at both ends.
                let period = steps as f64 / RATE;
                let rates = (0..=steps)
                    .map(|k| {
                        let t = k as f64 / RATE;
                        let speed = angle / period * (1.0 - (std::f64::consts::TAU * t / period).cos());
                        inverse * (axis.into_inner() * speed) - b + sigma * rng.normal3()
                    })
                    .collect();
                let after = Rotation3::from_axis_angle(&axis, angle).inverse() * gravity;
                let turn = GyroTurn { before: gravity, after, rates };
                gravity = after;
                turn
            })
            .collect()
    }

    #[test]
    fn rk4_integrates_a_constant_rate_to_its_rotation() {
        let w = Vector3::new(0.3, -0.2, 0.5);
        let q = integrate(std::iter::repeat_n(w, 201), 0.01);
        let exact = UnitQuaternion::from_scaled_axis(w * 2.0);
        assert!(q.angle_to(&exact) < 1e-9, "{}", q.angle_to(&exact));
    }

    #[test]
    fn turns_integrated_side_by_side_are_integrate_to_the_bit() {
        let turns = session(3, 0.003, 5);
        let problem =
            TurnProblem { turns: &turns, dt: 1.0 / RATE, bias: Vector3::new(0.01, -0.02, 0.0), params: 9 };
        let sets: Vec<Vec<f64>> = (0..4)
            .map(|s| {
                GYRO_PARAMS[..9]
                    .iter()
                    .enumerate()
                    .map(|(j, n)| f64::from(u8::from(n.starts_with('k'))) + 1e-3 * (s * j) as f64)
                    .collect()
            })
            .collect();
        for turn in &turns {
            let side_by_side = problem.residual_sets(turn, &sets);
            for (p, got) in sets.iter().zip(side_by_side) {
                let model = GyroModel::of(p, problem.bias);
                let (m, b) = (model.matrix(), Vector3::from(model.bias));
                let alone = integrate(turn.rates.iter().map(|x| m * (x + b)), problem.dt);
                assert_eq!(got, alone.inverse_transform_vector(&turn.before) - turn.after);
            }
        }
    }

    #[test]
    fn a_simulated_session_gives_back_its_gyroscope_within_3_sigma() {
        let turns = session(14, 0.003, 7);
        let fit = fit_gyro(&turns, RATE, Vector3::from(truth().bias), false, &LmOptions::default()).unwrap();
        let want = truth().values();
        for (i, name) in fit.param_names.iter().enumerate() {
            let s = fit.sigma[i].expect("σ");
            assert!(
                (fit.params[i] - want[i]).abs() < 3.0 * s + 1e-6,
                "{name}: {} ± {s} against {}",
                fit.params[i],
                want[i]
            );
            assert!(s < 0.01, "{name}: σ {s}");
        }
        let worst = |a: &[f64]| a.iter().copied().fold(0.0, f64::max);
        assert!(worst(&fit.angles_after_deg) < 0.2 && worst(&fit.angles_before_deg) > 1.0, "{fit:?}");
    }

    #[test]
    fn the_bias_correction_is_fitted_when_asked() {
        let turns = session(14, 0.002, 8);
        let off = Vector3::from(truth().bias) + Vector3::new(0.004, -0.003, 0.002);
        let fit = fit_gyro(&turns, RATE, off, true, &LmOptions::default()).unwrap();
        for i in 0..3 {
            let s = fit.sigma[9 + i].unwrap();
            assert!(
                (fit.model.bias[i] - truth().bias[i]).abs() < 3.0 * s + 1e-6,
                "b{i}: {:?} ± {s}",
                fit.model.bias
            );
        }
    }

    #[test]
    fn too_few_turns_and_bad_numbers_are_named() {
        let turns = session(12, 0.0, 9);
        let b = Vector3::zeros();
        let o = LmOptions::default();
        assert_eq!(
            fit_gyro(&turns[..5], RATE, b, false, &o),
            Err(GyroError::TooFewTurns { turns: 5, needed: 11 })
        );
        let mut bad = turns.clone();
        bad[3].rates[10].y = f64::NAN;
        assert_eq!(fit_gyro(&bad, RATE, b, false, &o), Err(GyroError::NotFinite { turn: 3 }));
        assert_eq!(fit_gyro(&turns, 0.0, b, false, &o).unwrap_err().code(), "gyro.bad_rate");
    }
}
