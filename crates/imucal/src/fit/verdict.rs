//! The overall judgement of a fit ([`Verdict`]): pass, warn or fail, with the reason.

use crate::fit::coverage::{pose_hint, Coverage, FLAT};
use crate::fit::lm::{self, Termination};
use crate::fit::model::ModelKind;
use crate::fit::report::{Level, Unidentifiable, Verdict};
use crate::lang::Note;
use crate::params;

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
    let percent = params! {"rms_percent" => 100.0 * rel};
    if run.termination == Termination::NotFinite {
        return fail(Note::new(
            "verdict.not_finite",
            "the cost is not finite at the start: check the data's units and the initial parameters",
            "初始代价不是有限数：请检查数据单位和初始参数",
        ));
    }
    // The seed's angles are never determined; any other group makes the fit fail.
    let geometric = unidentifiable.iter().find(|u| !u.indices.iter().all(|&j| kind.is_angle(j)));
    if let Some(u) = geometric {
        return fail(u.reason.clone());
    }
    if coverage.flatness < FLAT {
        return fail(pose_hint(coverage));
    }
    // Unchanged parameters are right for data that already fit; otherwise the solver stalled.
    let moved = start.iter().zip(params).any(|(a, b)| a != b);
    if !moved && rel > 0.02 {
        return fail(Note::new(
            "verdict.no_progress",
            "the parameters did not move from their initial values: the solver made no progress; check the data and options",
            "参数没有离开初始值：求解器没有进展；请检查数据和选项",
        ).with(percent));
    }
    if rel > 0.1 {
        let p = 100.0 * rel;
        return fail(Note::new(
            "verdict.poor_fit",
            format!("residual RMS is {p:.1}% of the target: the data do not fit the model (wrong units, moving board, or magnetic disturbance)"),
            format!("残差均方根为目标值的 {p:.1}%：数据与模型不符（单位错误、板子在动或磁干扰）"),
        ).with(percent));
    }
    if run.termination == Termination::MaxIterations {
        return warn(Note::new(
            "verdict.max_iterations",
            "LM did not converge within the iteration limit",
            "LM 在迭代次数上限内没有收敛",
        ));
    }
    if kind == ModelKind::Seed {
        return warn(Note::new(
            "verdict.seed_angles",
            "scale and bias are determined, the misalignment angles are not (see unidentifiable)",
            "比例因子和零偏已确定，安装误差角无法确定（见不可辨识项）",
        ));
    }
    if !coverage.missing_faces.is_empty() {
        return warn(pose_hint(coverage));
    }
    if rel > 0.02 {
        let p = 100.0 * rel;
        return warn(Note::new(
            "verdict.rms_high",
            format!("residual RMS is {p:.1}% of the target: usable, but check for disturbances or try the sym model"),
            format!("残差均方根为目标值的 {p:.1}%：可用，但请检查干扰或尝试 sym 模型"),
        ).with(percent));
    }
    let p = 100.0 * rel;
    Verdict {
        level: Level::Pass,
        reason: Note::new(
            "verdict.pass",
            format!("all parameters determined; residual RMS {p:.3}% of the target"),
            format!("所有参数均已确定；残差均方根为目标值的 {p:.3}%"),
        )
        .with(percent),
    }
}
