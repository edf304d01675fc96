//! The overall judgement of a fit ([`Verdict`]): pass, warn or fail, with the reason.

use crate::fit::coverage::{pose_hint, Coverage, FLAT};
use crate::fit::lm::{self, Termination};
use crate::fit::model::ModelKind;
use crate::fit::report::{Level, Unidentifiable, Verdict};
use crate::lang::Note;

crate::messages! {
    /// Why a fit passes, warns or fails (the other reasons come from coverage and
    /// identifiability).
    #[derive(Debug, Clone, PartialEq)]
    enum VerdictNote about Fit {
        /// The cost at the start is NaN or infinite.
        NotFinite => "verdict.not_finite",
            en: "the cost is not finite at the start: check the data's units and the initial parameters",
            zh: "初始代价不是有限数：请检查数据单位和初始参数";
        /// The parameters never left their start.
        NoProgress { rms_percent: f64 } => "verdict.no_progress",
            en: "the parameters did not move from their initial values: the solver made no progress; check the data and options",
            zh: "参数没有离开初始值：求解器没有进展；请检查数据和选项";
        /// The residual is above 10 % of the target.
        PoorFit { rms_percent: f64 } => "verdict.poor_fit",
            en: "residual RMS is {rms_percent:.1}% of the target: the data do not fit the model (wrong units, moving board, or magnetic disturbance)",
            zh: "残差均方根为目标值的 {rms_percent:.1}%：数据与模型不符（单位错误、板子在动或磁干扰）";
        /// LM stopped at its iteration limit.
        MaxIterations => "verdict.max_iterations",
            en: "LM did not converge within the iteration limit",
            zh: "LM 在迭代次数上限内没有收敛";
        /// The seed model leaves its angles undetermined, by design.
        SeedAngles => "verdict.seed_angles",
            en: "scale and bias are determined, the misalignment angles are not (see unidentifiable)",
            zh: "比例因子和零偏已确定，安装误差角无法确定（见不可辨识项）";
        /// The residual is above 2 % of the target.
        RmsHigh { rms_percent: f64 } => "verdict.rms_high",
            en: "residual RMS is {rms_percent:.1}% of the target: usable, but check for disturbances or try the sym model",
            zh: "残差均方根为目标值的 {rms_percent:.1}%：可用，但请检查干扰或尝试 sym 模型";
        /// All is well.
        Pass { rms_percent: f64 } => "verdict.pass",
            en: "all parameters determined; residual RMS {rms_percent:.3}% of the target",
            zh: "所有参数均已确定；残差均方根为目标值的 {rms_percent:.3}%";
    }
}

#[allow(clippy::too_many_arguments)]
pub(super) fn verdict(
    run: &lm::LmReport,
    unidentifiable: &[Unidentifiable],
    coverage: &Coverage,
    rms_after: f64,
    target: f64,
    kind: ModelKind,
    start: &[f64],
    params: &[f64],
) -> Verdict {
    let fail = |reason: Note| Verdict { level: Level::Fail, reason };
    let warn = |reason: Note| Verdict { level: Level::Warn, reason };
    let rel = rms_after / target;
    let rms_percent = 100.0 * rel;
    if run.termination == Termination::NotFinite {
        return fail(Note::of(&VerdictNote::NotFinite));
    }
    // The seed's angles are never determined; any other group makes the fit fail.
    let geometric = unidentifiable.iter().find(|u| !u.indices.iter().all(|&j| kind.is_angle(j)));
    if let Some(u) = geometric {
        return fail(u.reason.clone());
    }
    if coverage.flatness < FLAT {
        return fail(Note::of(&pose_hint(coverage)));
    }
    // Unchanged parameters are right for data that already fit; otherwise the solver stalled.
    let moved = start.iter().zip(params).any(|(a, b)| a != b);
    if !moved && rel > 0.02 {
        return fail(Note::of(&VerdictNote::NoProgress { rms_percent }));
    }
    if rel > 0.1 {
        return fail(Note::of(&VerdictNote::PoorFit { rms_percent }));
    }
    if run.termination == Termination::MaxIterations {
        return warn(Note::of(&VerdictNote::MaxIterations));
    }
    if kind == ModelKind::Seed {
        return warn(Note::of(&VerdictNote::SeedAngles));
    }
    if !coverage.missing_faces.is_empty() {
        return warn(Note::of(&pose_hint(coverage)));
    }
    if rel > 0.02 {
        return warn(Note::of(&VerdictNote::RmsHigh { rms_percent }));
    }
    Verdict { level: Level::Pass, reason: Note::of(&VerdictNote::Pass { rms_percent }) }
}
