//! Whether a fit's PX4 parameters may be written to a board ([`unwritable`]): only after a
//! verdict that is not a failure, and only for a model PX4 stores exactly, so that what the
//! board applies afterwards, `(raw − OFF) ∘ SCALE` or `S (raw − OFF)`, is the fitted
//! calibration (the accelerometer's `diag`; the magnetometer's `diag` and `sym`, whose
//! off-diagonals are CAL_MAG0_*ODIAG). The values are the outcome's `px4_params`.

use crate::experiment::outcome::Outcome;
use crate::fit::model::ModelKind;
use crate::fit::Level;
use crate::lang::Note;

/// Sets `outcome.px4_unwritable`. After a failing verdict the parameters are withdrawn as
/// well, so no surface prints or offers a failed fit's values: the reason stands in for them.
pub(super) fn settle(outcome: &mut Outcome, mag: bool) {
    outcome.px4_unwritable = unwritable(outcome, mag);
    if outcome.report.verdict.level == Level::Fail {
        outcome.px4_params.clear();
    }
}

/// Why `outcome.px4_params` must not be written to a board, or `None` when they may be.
fn unwritable(outcome: &Outcome, mag: bool) -> Option<Note> {
    // First, since a failing fit's values are withdrawn ([`settle`]) whatever else holds.
    let verdict = &outcome.report.verdict;
    if verdict.level == Level::Fail {
        return Some(Note::of(&BoardNote::VerdictFail { reason: verdict.reason.clone() }));
    }
    if outcome.fields.raw_counts {
        return Some(Note::of(&BoardNote::Counts));
    }
    let model = outcome.report.model;
    let stored = match model {
        ModelKind::Diag => true,
        ModelKind::Sym => mag && !outcome.px4_params.is_empty(),
        // PX4 has no triangular matrix: its scales and offsets are exported, the
        // misalignments are the report's, so what the board would apply is not the fit.
        ModelKind::Seed | ModelKind::Tri => false,
    };
    if !stored {
        let model = model.name();
        return Some(Note::of(&if mag {
            BoardNote::MagModel { model }
        } else {
            BoardNote::AccModel { model }
        }));
    }
    if let Some((name, _)) =
        outcome.px4_params.iter().find(|(_, v)| !v.is_finite() || v.abs() > f64::from(f32::MAX))
    {
        return Some(Note::of(&BoardNote::NotFinite { name: name.clone() }));
    }
    None
}

crate::messages! {
    /// Why a fit's parameters are not written to a board.
    #[derive(Debug, Clone, PartialEq)]
    enum BoardNote about Fit {
        /// A fit in raw counts.
        Counts => "board.counts",
            en: "a fit in raw counts has no PX4 parameters to write; fit a log in m/s²",
            zh: "以原始计数拟合的结果没有可写入的 PX4 参数；请拟合以 m/s² 为单位的记录";
        /// A magnetometer model PX4 cannot store.
        MagModel { model: &'static str } => "board.model",
            let name = model;
            en: "PX4 stores a symmetric magnetometer matrix only: the {name} model cannot be written; fit diag or sym",
            zh: "PX4 只能存储对称的磁力计矩阵：{name} 模型无法写入；请拟合 diag 或 sym 模型";
        /// An accelerometer model PX4 cannot store.
        AccModel { model: &'static str } => "board.model",
            let name = model;
            en: "PX4 stores only OFF and SCALE for the accelerometer: the {name} model cannot be written; fit the diag model",
            zh: "PX4 的加速度计只存储 OFF 和 SCALE：{name} 模型无法写入；请拟合 diag 模型";
        /// The fit failed; `reason` is its verdict's.
        VerdictFail { reason: Note } => "board.verdict_fail",
            let (reason_en, reason_zh) = (&reason.en, &reason.zh);
            en: "nothing is written to the board after a failing fit ({reason_en}); capture again and fit again",
            zh: "拟合未通过（{reason_zh}），不会写入飞控；请重新采集并重新拟合",
            params { "reason" => reason.code };
        /// A parameter a board cannot store.
        NotFinite { name: String } => "board.not_finite",
            en: "{name} is not a number a board can store; check the fit",
            zh: "{name} 不是飞控可以存储的数值；请检查拟合";
    }
}
