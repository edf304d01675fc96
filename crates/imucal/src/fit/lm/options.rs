//! The solver's options (named after `lm.m`'s), box bounds, and what can be wrong with them.

use serde::{Deserialize, Serialize};
use ts_rs::TS;

/// How λ changes after a step (`lm.m`'s `Update_Type`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, TS)]
#[serde(rename_all = "snake_case")]
pub enum UpdateType {
    /// 1: divide by `lambda_dn` on success, multiply by `lambda_up` on failure.
    LevenbergMarquardt,
    /// 2: quadratic line search along the step.
    Quadratic,
    /// 3: Nielsen's smooth update (default).
    Nielsen,
}

/// The damping matrix `D` in `(A + λD) h = −g`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, TS)]
#[serde(rename_all = "snake_case")]
pub enum Damping {
    /// `D = diag(JᵀJ)`: invariant to the parameters' units (default).
    Marquardt,
    /// `D = I`.
    Levenberg,
}

/// Options, named after `lm.m`'s.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, TS)]
pub struct LmOptions {
    /// Iteration limit (`lm.m`: 10·Npar).
    pub max_iterations: usize,
    /// Gradient tolerance, scale-free (see the module docs; `lm.m`: 1e-3, absolute).
    pub epsilon_1: f64,
    /// Relative step tolerance (`lm.m`: 1e-3).
    pub epsilon_2: f64,
    /// Reduced chi-squared tolerance `F/(N − p)` (`lm.m`: 1e-1 on its weighted χ²; here 0,
    /// so only an exact fit stops this way, since the cost has the data's units).
    pub epsilon_3: f64,
    /// Minimum gain ratio ρ to accept a step (`lm.m`: 1e-1).
    pub epsilon_4: f64,
    /// Initial damping, relative to the largest diagonal of `JᵀJ` (`lm.m`: 1e-2).
    pub lambda_0: f64,
    /// λ factor after a rejected step, `LevenbergMarquardt` update (`lm.m`: 11).
    pub lambda_up: f64,
    /// λ divisor after an accepted step, `LevenbergMarquardt` update (`lm.m`: 9).
    pub lambda_dn: f64,
    /// The λ update rule.
    pub update: UpdateType,
    /// The damping matrix.
    pub damping: Damping,
}

impl Default for LmOptions {
    /// Tight tolerances, Marquardt damping, Nielsen's update, `λ₀ = 1e-5`.
    fn default() -> Self {
        LmOptions {
            max_iterations: 200,
            epsilon_1: 1e-10,
            epsilon_2: 1e-10,
            epsilon_3: 0.0,
            epsilon_4: 1e-1,
            lambda_0: 1e-5,
            lambda_up: 11.0,
            lambda_dn: 9.0,
            update: UpdateType::Nielsen,
            damping: Damping::Marquardt,
        }
    }
}

impl LmOptions {
    /// The defaults of the course's `lm.m` with its Update_Type 1: loose tolerances
    /// (1e-3), `λ₀ = 1e-2`, up 11, down 9, at most `10·params` iterations.
    pub fn course(params: usize) -> Self {
        LmOptions {
            max_iterations: 10 * params,
            epsilon_1: 1e-3,
            epsilon_2: 1e-3,
            epsilon_3: 0.0,
            epsilon_4: 1e-1,
            lambda_0: 1e-2,
            lambda_up: 11.0,
            lambda_dn: 9.0,
            update: UpdateType::LevenbergMarquardt,
            damping: Damping::Marquardt,
        }
    }

    pub(super) fn check(&self) -> Result<(), LmError> {
        let non_negative = [
            ("epsilon_1", self.epsilon_1),
            ("epsilon_2", self.epsilon_2),
            ("epsilon_3", self.epsilon_3),
            ("epsilon_4", self.epsilon_4),
        ];
        for (option, v) in non_negative {
            if !(v >= 0.0 && v.is_finite()) {
                return Err(LmError::BadOption { option, problem: OptionProblem::Negative });
            }
        }
        let positive =
            [("lambda_0", self.lambda_0), ("lambda_up", self.lambda_up), ("lambda_dn", self.lambda_dn)];
        for (option, v) in positive {
            if !(v > 0.0 && v.is_finite()) {
                return Err(LmError::BadOption { option, problem: OptionProblem::NotPositive });
            }
        }
        Ok(())
    }
}

/// Box bounds `min ≤ p ≤ max`, one pair per parameter.
#[derive(Debug, Clone, PartialEq, Serialize, TS)]
pub struct Bounds {
    /// Lower bounds.
    pub min: Vec<f64>,
    /// Upper bounds.
    pub max: Vec<f64>,
}

impl Bounds {
    pub(super) fn check(&self, params: usize) -> Result<(), LmError> {
        for (option, v) in [("p_min", &self.min), ("p_max", &self.max)] {
            if v.len() != params {
                let problem = OptionProblem::WrongLength { expected: params, found: v.len() };
                return Err(LmError::BadOption { option, problem });
            }
            if v.iter().any(|x| x.is_nan()) {
                return Err(LmError::BadOption { option, problem: OptionProblem::NotFinite });
            }
        }
        if let Some(index) = self.min.iter().zip(&self.max).position(|(lo, hi)| lo > hi) {
            return Err(LmError::BadOption { option: "p_min", problem: OptionProblem::EmptyRange { index } });
        }
        Ok(())
    }

    pub(super) fn clamp(&self, p: &mut [f64]) {
        for ((v, lo), hi) in p.iter_mut().zip(&self.min).zip(&self.max) {
            *v = v.max(*lo).min(*hi);
        }
    }
}

/// What is wrong with an option.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, TS)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum OptionProblem {
    /// A vector option has the wrong length.
    WrongLength {
        /// One per parameter.
        expected: usize,
        /// Given.
        found: usize,
    },
    /// A value is NaN or infinite where a number is needed.
    NotFinite,
    /// A tolerance is negative.
    Negative,
    /// A factor or step is zero or negative.
    NotPositive,
    /// A finite-difference step is zero.
    Zero,
    /// `p_min > p_max` for parameter `index`.
    EmptyRange {
        /// The parameter.
        index: usize,
    },
}

impl OptionProblem {
    pub(crate) fn en(&self) -> String {
        match self {
            OptionProblem::WrongLength { expected, found } => {
                format!("has {found} values but the model has {expected} parameters; give one per parameter")
            }
            OptionProblem::NotFinite => "contains NaN or infinity; give finite numbers".to_string(),
            OptionProblem::Negative => "is negative; tolerances must be zero or positive".to_string(),
            OptionProblem::NotPositive => "must be a positive number".to_string(),
            OptionProblem::Zero => "is zero; give a small non-zero step such as -0.001".to_string(),
            OptionProblem::EmptyRange { index } => {
                format!("is above p_max for parameter {index}; make p_min ≤ p_max")
            }
        }
    }

    pub(crate) fn zh(&self) -> String {
        match self {
            OptionProblem::WrongLength { expected, found } => {
                format!("有 {found} 个值，但模型有 {expected} 个参数：请每个参数给一个值")
            }
            OptionProblem::NotFinite => "含有 NaN 或无穷大：请给有限的数".to_string(),
            OptionProblem::Negative => "为负数：容差必须为零或正数".to_string(),
            OptionProblem::NotPositive => "必须是正数".to_string(),
            OptionProblem::Zero => "为零：请给一个小的非零步长，例如 -0.001".to_string(),
            OptionProblem::EmptyRange { index } => {
                format!("在第 {index} 个参数上大于 p_max：请使 p_min ≤ p_max")
            }
        }
    }
}

crate::messages! {
    /// A problem with the solver's inputs (not with convergence, which is an outcome).
    #[derive(Debug, Clone, PartialEq)]
    pub enum LmError about Options impl Error {
        /// An option or the initial vector is unusable.
        BadOption {
            /// The option's name (`p_init`, `p_min`, `epsilon_1`, …).
            option: &'static str,
            /// What is wrong.
            problem: OptionProblem,
        } => "lm.bad_option",
            let problem_en = problem.en();
            let problem_zh = problem.zh();
            en: "option {option} {problem_en}",
            zh: "选项 {option} {problem_zh}",
            params {};
    }
}
