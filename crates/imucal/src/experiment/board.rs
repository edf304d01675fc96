//! Whether a fit's PX4 parameters may be written to a board ([`unwritable`]): only after a
//! verdict that is not a failure, and only for a model PX4 stores exactly, so that what the
//! board applies afterwards, `(raw − OFF) ∘ SCALE` or `S (raw − OFF)`, is the fitted
//! calibration (the accelerometer's `diag`; the magnetometer's `diag` and `sym`, whose
//! off-diagonals are CAL_MAG0_*ODIAG). The values are the outcome's `px4_params`.

use crate::experiment::outcome::Outcome;
use crate::fit::model::ModelKind;
use crate::fit::Level;
use crate::lang::Note;

/// Why `outcome.px4_params` must not be written to a board, or `None` when they may be.
pub(super) fn unwritable(outcome: &Outcome, mag: bool) -> Option<Note> {
    if outcome.fields.raw_counts {
        return Some(Note::new(
            "board.counts",
            "a fit in raw counts has no PX4 parameters to write; fit a log in m/s²",
            "以原始计数拟合的结果没有可写入的 PX4 参数；请拟合以 m/s² 为单位的记录",
        ));
    }
    let model = outcome.report.model;
    let stored = match model {
        ModelKind::Diag => true,
        ModelKind::Sym => mag && !outcome.px4_params.is_empty(),
        ModelKind::Seed => false,
    };
    if !stored {
        let name = match model {
            ModelKind::Diag => "diag",
            ModelKind::Seed => "seed",
            ModelKind::Sym => "sym",
        };
        return Some(if mag {
            Note::new(
                "board.model",
                format!("PX4 stores a symmetric magnetometer matrix only: the {name} model cannot be written; fit diag or sym"),
                format!("PX4 只能存储对称的磁力计矩阵：{name} 模型无法写入；请拟合 diag 或 sym 模型"),
            )
            .with(crate::params! {"model" => name})
        } else {
            Note::new(
                "board.model",
                format!("PX4 stores only OFF and SCALE for the accelerometer: the {name} model cannot be written; fit the diag model"),
                format!("PX4 的加速度计只存储 OFF 和 SCALE：{name} 模型无法写入；请拟合 diag 模型"),
            )
            .with(crate::params! {"model" => name})
        });
    }
    let verdict = &outcome.report.verdict;
    if verdict.level == Level::Fail {
        return Some(
            Note::new(
                "board.verdict_fail",
                format!(
                    "nothing is written to the board after a failing fit ({}); capture again and fit again",
                    verdict.reason.en
                ),
                format!("拟合未通过（{}），不会写入飞控；请重新采集并重新拟合", verdict.reason.zh),
            )
            .with(crate::params! {"reason" => verdict.reason.code}),
        );
    }
    if let Some((name, _)) =
        outcome.px4_params.iter().find(|(_, v)| !v.is_finite() || v.abs() > f64::from(f32::MAX))
    {
        return Some(
            Note::new(
                "board.not_finite",
                format!("{name} is not a number a board can store; check the fit"),
                format!("{name} 不是飞控可以存储的数值；请检查拟合"),
            )
            .with(crate::params! {"name" => name.as_str()}),
        );
    }
    None
}
