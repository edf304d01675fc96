//! Checking answers ([`grade`]): each against the lab's own fit of the student's data (the
//! experiments the tabs run), and a wrong one against the numbers each known mistake gives
//! ([`Expected`]), so that the verdict can name the likely cause.

use std::collections::BTreeMap;
use std::ops::ControlFlow;
use ts_rs::TS;

use serde::{Deserialize, Serialize};

use crate::attitude::BiasSign;
use crate::exercise::data::{ExerciseRunError, StudentData};
use crate::exercise::spec::MistakeRule;
use crate::exercise::spec::{Exercise, Experiment};
use crate::experiment::{self, Directions, ExperimentError, GyroRequest, Outcome, Request};
use crate::lang::Note;
use crate::px4::{Calibration, Undo};

/// A known mistake, recognised when the answer equals what that mistake gives.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, TS)]
#[serde(rename_all = "snake_case")]
pub enum Cause {
    /// b with the opposite sign (PX4's OFF is −b).
    Sign,
    /// K given for b, or b for K.
    Swapped,
    /// Fitted to g = 1 where g = 9.8 was asked (K 9.8 times too small).
    GOne,
    /// Fitted to g = 9.8 where g = 1 was asked.
    GNine,
    /// The magnetometer's b in gauss where the normalised b was asked.
    Gauss,
    /// PX4's calibration was not undone.
    NotUndone,
    /// The attitude with the course script's K (x − b).
    CourseSign,
    /// An angle in radians where degrees were asked.
    Radians,
    /// A rate in °/s where rad/s was asked (the gyroscope's bias).
    Degrees,
    /// The gyroscope fitted to the gravity directions of the raw accelerometer, not
    /// calibrated first.
    AccNotCalibrated,
    /// One of the exercise's own mistakes (the verdict's `mistake` names it).
    Exercise,
}

impl Cause {
    /// The name in JSON (`"sign"`, `"g_one"`, …).
    pub fn id(self) -> &'static str {
        match self {
            Cause::Sign => "sign",
            Cause::Swapped => "swapped",
            Cause::GOne => "g_one",
            Cause::GNine => "g_nine",
            Cause::Gauss => "gauss",
            Cause::NotUndone => "not_undone",
            Cause::CourseSign => "course_sign",
            Cause::Radians => "radians",
            Cause::Degrees => "degrees",
            Cause::AccNotCalibrated => "acc_not_calibrated",
            Cause::Exercise => "exercise",
        }
    }
}

/// The lab's values for a student's data, and what each known mistake gives instead; in
/// JSON as the teacher's view moves it between its workers.
#[derive(Debug, Clone, Default, Serialize, Deserialize, TS)]
pub struct Expected {
    /// The right answers, by quantity name.
    pub values: BTreeMap<String, f64>,
    /// Per mistake, the answers it gives (the same names).
    pub mistakes: Vec<(Cause, BTreeMap<String, f64>)>,
    /// Per mistake of the exercise's own (by its id), the answers it gives.
    pub declared: Vec<(String, BTreeMap<String, f64>)>,
}

const AXES: [&str; 3] = ["x", "y", "z"];

fn no_progress(_: &crate::fit::lm::Iteration) -> ControlFlow<()> {
    ControlFlow::Continue(())
}

fn put_fit(values: &mut BTreeMap<String, f64>, prefix: &str, outcome: &Outcome) {
    let r = &outcome.report;
    for (i, a) in AXES.iter().enumerate() {
        values.insert(format!("K{prefix}_{a}"), r.scale[i]);
        values.insert(format!("b{prefix}_{a}"), r.bias[i]);
        if let Some(g) = outcome.bias_gauss {
            values.insert(format!("b_gauss_{a}"), g[i]);
        }
    }
    values.insert(format!("cost{prefix}_before"), r.cost_before);
    values.insert(format!("cost{prefix}_after"), r.cost_after);
    if let Some(m) = outcome.mean_norm {
        values.insert("mean_norm".to_string(), m);
    }
    if let Some(c) = outcome.cost_px4 {
        values.insert("cost_px4".to_string(), c);
    }
}

/// Every value of the experiment with the given CAL_*; pitch and roll (degrees) at the
/// exercise's records with `sign`.
fn values(
    exercise: &Exercise,
    data: &StudentData,
    cal: &[(String, f64)],
    sign: BiasSign,
) -> Result<BTreeMap<String, f64>, ExerciseRunError> {
    values_with(exercise, data, cal, sign, Request::default().g, exercise.undo)
}

/// [`values`] with the accelerometer fitted to `g` and PX4 undone by `undo`.
fn values_with(
    exercise: &Exercise,
    data: &StudentData,
    cal: &[(String, f64)],
    sign: BiasSign,
    g: f64,
    undo: Undo,
) -> Result<BTreeMap<String, f64>, ExerciseRunError> {
    let cal = Calibration::from_params(&cal.iter().cloned().collect()).map_err(ExperimentError::from)?;
    let request = Request { cal, undo, g, ..Request::default() };
    let mut out = BTreeMap::new();
    match exercise.experiment {
        Experiment::AccBasic => {
            put_fit(&mut out, "", &experiment::calibrate_acc(&data.samples, &request, &mut no_progress)?);
        }
        Experiment::MagDesign => {
            put_fit(&mut out, "", &experiment::calibrate_mag(&data.samples, &request, &mut no_progress)?);
        }
        Experiment::GyroBasic => out = gyro_values(data, Directions::Calibrated)?,
        Experiment::AccG => {
            let comparison = experiment::compare_g(&data.samples, &request)?;
            put_fit(&mut out, "", &comparison.g98);
            put_fit(&mut out, "1", &comparison.g1);
            let angled: Vec<_> =
                exercise.quantities.iter().filter_map(|q| Some((q.name.as_str(), q.record?))).collect();
            let model = comparison.g98.report.error_model();
            for (name, record) in angled {
                let records = data.samples.len();
                let angles = experiment::attitude_of_record(&data.samples, &model, sign, record - 1)?
                    .ok_or(ExerciseRunError::RecordOutOfRange { record, records })?;
                let value = if name == "pitch" { angles.pitch } else { angles.roll };
                out.insert(name.to_string(), value.to_degrees());
            }
        }
    }
    Ok(out)
}

/// The whole IMU's values: the gyroscope's `b` (rad/s) and `K` as tab 5 and `calib fit
/// gyro` fit the session (the default request), with the gravity directions read as
/// `directions` says.
fn gyro_values(
    data: &StudentData,
    directions: Directions,
) -> Result<BTreeMap<String, f64>, ExerciseRunError> {
    let out = experiment::calibrate_imu_tables_with(
        &data.samples,
        None,
        None,
        &GyroRequest::default(),
        directions,
    )?;
    let m = &out.gyro.model;
    let mut values = BTreeMap::new();
    for (i, a) in AXES.iter().enumerate() {
        values.insert(format!("bg_{a}"), m.bias[i]);
        values.insert(format!("Kg_{a}"), m.scale[i]);
    }
    Ok(values)
}

/// The lab's values for `data`, and the known mistakes' (the module docs).
pub fn expected(exercise: &Exercise, data: &StudentData) -> Result<Expected, ExerciseRunError> {
    with_mistakes(exercise, data, values(exercise, data, &data.cal, BiasSign::Fit)?)
}

/// [`expected`] for these answers: the mistakes' values, which take fits of their own, only
/// when an answer is a number the lab's value does not accept (no other answer is compared
/// with them), so a right answer sheet costs one fit.
pub fn expected_for(
    exercise: &Exercise,
    data: &StudentData,
    answers: &BTreeMap<String, String>,
) -> Result<Expected, ExerciseRunError> {
    let right = values(exercise, data, &data.cal, BiasSign::Fit)?;
    let wrong = exercise.quantities.iter().any(|q| {
        let given = answers.get(&q.name).and_then(|t| t.trim().parse::<f64>().ok()).filter(|v| v.is_finite());
        let e = right.get(&q.name).copied().unwrap_or(f64::NAN);
        let accepted = |v: f64| (v - e).abs() <= q.tolerance;
        given.is_some_and(|v| !accepted(v))
    });
    if wrong {
        with_mistakes(exercise, data, right)
    } else {
        Ok(Expected { values: right, ..Expected::default() })
    }
}

/// The known mistakes' values beside the lab's `right` ones.
fn with_mistakes(
    exercise: &Exercise,
    data: &StudentData,
    right: BTreeMap<String, f64>,
) -> Result<Expected, ExerciseRunError> {
    let gyro = exercise.experiment == Experiment::GyroBasic;
    let mut mistakes = Vec::new();
    let derived = |f: &dyn Fn(&str, f64) -> Option<f64>| -> BTreeMap<String, f64> {
        right.iter().filter_map(|(k, &v)| Some((k.clone(), f(k, v)?))).collect()
    };
    mistakes.push((Cause::Sign, derived(&|k, v| k.starts_with('b').then_some(-v))));
    mistakes.push((
        Cause::Swapped,
        derived(&|k, _| {
            let partner = if let Some(rest) = k.strip_prefix('K') {
                format!("b{rest}")
            } else if let Some(rest) = k.strip_prefix('b').filter(|r| !r.starts_with("_gauss")) {
                format!("K{rest}")
            } else {
                return None;
            };
            right.get(&partner).copied()
        }),
    ));
    if gyro {
        mistakes.push((Cause::Degrees, derived(&|k, v| k.starts_with("bg_").then_some(v.to_degrees()))));
        mistakes.push((Cause::AccNotCalibrated, gyro_values(data, Directions::Raw)?));
    } else if !exercise.experiment.is_mag() {
        mistakes.push((
            Cause::GOne,
            derived(&|k, v| match k {
                "K_x" | "K_y" | "K_z" => Some(v / 9.8),
                "cost_after" | "cost_before" => Some(v / (9.8 * 9.8)),
                _ => None,
            }),
        ));
        mistakes
            .push((Cause::GNine, derived(&|k, v| matches!(k, "K1_x" | "K1_y" | "K1_z").then_some(v * 9.8))));
    } else {
        mistakes.push((
            Cause::Gauss,
            derived(&|k, _| {
                let axis = k.strip_prefix("b_").filter(|a| a.len() == 1)?;
                right.get(&format!("b_gauss_{axis}")).copied()
            }),
        ));
    }
    if !data.cal.is_empty() {
        mistakes.push((Cause::NotUndone, values(exercise, data, &[], BiasSign::Fit)?));
    }
    if exercise.quantities.iter().any(|q| q.record.is_some()) {
        let course = values(exercise, data, &data.cal, BiasSign::CourseScript)?;
        mistakes.push((
            Cause::CourseSign,
            course.into_iter().filter(|(k, _)| k == "pitch" || k == "roll").collect(),
        ));
        mistakes
            .push((Cause::Radians, derived(&|k, v| (k == "pitch" || k == "roll").then_some(v.to_radians()))));
    }
    // Only the quantities asked for, and only the mistakes that touch one of them.
    for (_, values) in &mut mistakes {
        values.retain(|k, _| exercise.quantity(k).is_some());
    }
    mistakes.retain(|(_, values)| !values.is_empty());
    let mut declared = Vec::new();
    for m in &exercise.mistakes {
        let mut values = match m.rule {
            MistakeRule::G(g) => values_with(exercise, data, &data.cal, BiasSign::Fit, g, exercise.undo)?,
            MistakeRule::Undo(None) => values(exercise, data, &[], BiasSign::Fit)?,
            MistakeRule::Undo(Some(undo)) => {
                values_with(exercise, data, &data.cal, BiasSign::Fit, Request::default().g, undo)?
            }
            MistakeRule::Factor(f) => derived(&|_, v| Some(v * f)),
        };
        values.retain(|k, _| m.quantities.contains(k));
        declared.push((m.id.clone(), values));
    }
    Ok(Expected { values: right, mistakes, declared })
}

/// The verdict on one answer.
#[derive(Debug, Clone, Serialize, TS)]
pub struct Verdict {
    pub quantity: String,
    /// The answer as given.
    pub text: String,
    /// The answer as a number (`None`: empty or not a number).
    pub value: Option<f64>,
    /// The lab's value.
    pub expected: f64,
    pub tolerance: f64,
    pub correct: bool,
    /// The likely cause of a wrong answer, when one is known.
    pub cause: Option<Cause>,
    /// The exercise's own mistake's id, when the cause is one (`cause` is `exercise`).
    pub mistake: Option<String>,
    /// What the student reads.
    pub note: Note,
}

/// A student's verdicts and score.
#[derive(Debug, Clone, Serialize, TS)]
pub struct Grade {
    pub exercise: String,
    pub student: String,
    /// Answers within tolerance.
    pub score: usize,
    /// Quantities asked.
    pub total: usize,
    pub answers: Vec<Verdict>,
}

/// `x` with 6 significant digits.
fn show(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    let digits = (5 - x.abs().log10().floor() as i64).clamp(0, 12) as usize;
    let text = format!("{x:.digits$}");
    if text.contains('.') {
        text.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        text
    }
}

fn cause_note(cause: Cause, name: &str, value: f64, expected: &Expected) -> Note {
    let quantity = name.to_string();
    Note::of(&match cause {
        Cause::Sign if name.starts_with("bg_") => GradeNote::GyroSign { quantity, value },
        Cause::Sign => GradeNote::Sign { quantity, value },
        Cause::Swapped => GradeNote::Swapped { quantity, value },
        Cause::GOne => GradeNote::GOne { quantity, value },
        Cause::GNine => GradeNote::GNine { quantity, value },
        Cause::Gauss => {
            GradeNote::Gauss { quantity, value, mean_norm: expected.values.get("mean_norm").copied() }
        }
        Cause::NotUndone => GradeNote::NotUndone { quantity, value },
        Cause::CourseSign => GradeNote::CourseSign { quantity, value },
        Cause::Radians => GradeNote::Radians { quantity, value },
        Cause::Degrees => GradeNote::Degrees { quantity, value },
        Cause::AccNotCalibrated => GradeNote::AccNotCalibrated { quantity, value },
        // The exercise's own mistakes have their own note (judge).
        Cause::Exercise => GradeNote::Wrong { quantity, value, tolerance: 0.0 },
    })
}

crate::messages! {
    /// What a student's answer is: correct, wrong, or a known mistake (the answer `value`
    /// given for `quantity`).
    #[derive(Debug, Clone, PartialEq)]
    enum GradeNote about Exercise {
        /// The lab's b with the opposite sign.
        Sign { quantity: String, value: f64 } => "exercise.cause.sign",
            let v = show(*value);
            en: "{v} is the lab's b with the opposite sign: the model is h = K (x + b), and PX4's CAL_*OFF is −b; give the fitted b",
            zh: "{v} 与实验得到的 b 符号相反：模型是 h = K (x + b)，PX4 的 CAL_*OFF 等于 −b；请填写拟合得到的 b";
        /// The gyroscope's b with the opposite sign.
        GyroSign { quantity: String, value: f64 } => "exercise.cause.gyro_sign",
            let v = show(*value);
            en: "{v} is the lab's b with the opposite sign: the model is ω = T K (x + b), so at rest b = −mean x, and PX4's CAL_GYRO0_*OFF is −b; give the fitted b",
            zh: "{v} 与实验得到的 b 符号相反：模型是 ω = T K (x + b)，静止时 b = −mean x，PX4 的 CAL_GYRO0_*OFF 等于 −b；请填写拟合得到的 b";
        /// K and b swapped.
        Swapped { quantity: String, value: f64 } => "exercise.cause.swapped",
            let v = show(*value);
            en: "{v} is the lab's value of the other parameter: K and b are swapped; K is the scale (about 1), b the bias added to x",
            zh: "{v} 是另一个参数的值：K 与 b 填反了；K 是比例系数（约为 1），b 是加到 x 上的偏置";
        /// The fit to g = 1 where g = 9.8 is asked for.
        GOne { quantity: String, value: f64 } => "exercise.cause.g_one",
            let v = show(*value);
            en: "{v} is what the fit to g = 1 gives: K is 9.8 times too small; fit to g = 9.8 m/s²",
            zh: "{v} 是以 g = 1 拟合的结果：K 小了 9.8 倍；请以 g = 9.8 m/s² 拟合";
        /// The fit to g = 9.8 where g = 1 is asked for.
        GNine { quantity: String, value: f64 } => "exercise.cause.g_nine",
            let v = show(*value);
            en: "{v} is what the fit to g = 9.8 gives: this quantity is of the fit to g = 1",
            zh: "{v} 是以 g = 9.8 拟合的结果：这个量要求的是以 g = 1 拟合的结果";
        /// b in gauss where the normalised b is asked for.
        Gauss { quantity: String, value: f64, mean_norm: Option<f64> } => "exercise.cause.gauss",
            let v = show(*value);
            let m = mean_norm.map_or_else(String::new, show);
            en: "{v} is b in gauss: b is asked for normalised, divided by the mean norm ({m} gauss)",
            zh: "{v} 是以高斯为单位的 b：这里要求归一化的 b，即除以平均模长（{m} 高斯）",
            params { "quantity" => quantity.as_str(), "value" => *value };
        /// PX4's calibration not undone.
        NotUndone { quantity: String, value: f64 } => "exercise.cause.not_undone",
            let v = show(*value);
            en: "{v} is what a fit of the data as PX4 calibrated them gives: first undo PX4's calibration, (x + OFF) ./ SCALE with the CAL_* of the .params file",
            zh: "{v} 是直接拟合 PX4 标定后数据的结果：请先用 .params 文件中的 CAL_* 参数撤销 PX4 标定，(x + OFF) ./ SCALE";
        /// The course script's K (x − b).
        CourseSign { quantity: String, value: f64 } => "exercise.cause.course_sign",
            let v = show(*value);
            en: "{v} is the angle with the bias subtracted, K (x − b), as the course's attitude script does: apply the model as fitted, K (x + b)",
            zh: "{v} 是减去偏置 K (x − b) 得到的角度（课程姿态脚本的做法）：请按拟合的模型 K (x + b) 计算";
        /// An angle in radians.
        Radians { quantity: String, value: f64 } => "exercise.cause.radians",
            let v = show(*value);
            en: "{v} is the angle in radians: give it in degrees",
            zh: "{v} 是以弧度表示的角度：请换算成度";
        /// A rate in °/s.
        Degrees { quantity: String, value: f64 } => "exercise.cause.degrees",
            let v = show(*value);
            en: "{v} is the bias in degrees per second: give it in rad/s, the unit of the session's rates (multiply by π/180)",
            zh: "{v} 是以度每秒表示的偏置：请以数据中角速度的单位 rad/s 填写（乘以 π/180）";
        /// The gyroscope fitted to the raw accelerometer's gravity directions.
        AccNotCalibrated { quantity: String, value: f64 } => "exercise.cause.acc_not_calibrated",
            let v = show(*value);
            en: "{v} is what the gyroscope's fit gives with the gravity directions of the raw accelerometer: calibrate the accelerometer first, T K (x + b) on the still poses, and fit the gyroscope's turns to the calibrated directions",
            zh: "{v} 是用未标定的加速度计读数作为重力方向时陀螺仪拟合的结果：请先标定加速度计（在静止姿态上用 T K (x + b)），再用标定后的重力方向拟合陀螺仪的转动";
        /// One of the exercise's own mistakes, in the words of the exercise file.
        Declared { quantity: String, value: f64, mistake: String, en: String, zh: String } => "exercise.cause.declared",
            let v = show(*value);
            let (text_en, text_zh) = (en, zh);
            en: "{v}: {text_en}",
            zh: "{v}：{text_zh}",
            params { "quantity" => quantity.as_str(), "value" => *value, "mistake" => mistake.as_str() };
        /// Nothing typed.
        NoAnswer { quantity: String } => "exercise.no_answer",
            en: "no answer given",
            zh: "未作答";
        /// Not a number; `text` as typed, trimmed.
        NotANumber { quantity: String, text: String } => "exercise.not_a_number",
            en: "{text:?} is not a number: write it with a decimal point, e.g. 0.9912 or -1.2e-3",
            zh: "{text:?} 不是数字：请用小数点书写，例如 0.9912 或 -1.2e-3",
            params { "quantity" => quantity.as_str() };
        /// Within the tolerance.
        Correct { quantity: String, value: f64, tolerance: f64 } => "exercise.correct",
            let (v, t) = (show(*value), show(*tolerance));
            en: "{v} is within {t} of the lab's fit of your data",
            zh: "{v} 与实验对你的数据的拟合结果相差不超过 {t}";
        /// Outside the tolerance, and no known mistake.
        Wrong { quantity: String, value: f64, tolerance: f64 } => "exercise.wrong",
            let (v, t) = (show(*value), show(*tolerance));
            en: "{v} is not the lab's fit of your data (off by more than the tolerance {t}); check each step of the experiment",
            zh: "{v} 与实验对你的数据的拟合结果不符（超出容差 {t}）；请逐步检查实验过程";
    }
}

fn judge(exercise: &Exercise, name: &str, text: &str, tolerance: f64, expected: &Expected) -> Verdict {
    let e = expected.values.get(name).copied().unwrap_or(f64::NAN);
    let trimmed = text.trim();
    let parsed = trimmed.parse::<f64>().ok().filter(|v| v.is_finite());
    let verdict = |value, correct, cause, note| Verdict {
        quantity: name.to_string(),
        text: text.to_string(),
        value,
        expected: e,
        tolerance,
        correct,
        cause,
        mistake: None,
        note,
    };
    let Some(v) = parsed else {
        let quantity = name.to_string();
        let note = if trimmed.is_empty() {
            GradeNote::NoAnswer { quantity }
        } else {
            GradeNote::NotANumber { quantity, text: trimmed.to_string() }
        };
        return verdict(None, false, None, Note::of(&note));
    };
    if (v - e).abs() <= tolerance {
        let note = GradeNote::Correct { quantity: name.to_string(), value: v, tolerance };
        return verdict(Some(v), true, None, Note::of(&note));
    }
    for (cause, values) in &expected.mistakes {
        let Some(&a) = values.get(name) else { continue };
        // A mistake that scales the answer scales its precision too.
        let scaled =
            if matches!(cause, Cause::GOne | Cause::GNine | Cause::Radians | Cause::Degrees | Cause::Gauss)
                && e != 0.0
            {
                tolerance * (a / e).abs()
            } else {
                tolerance
            };
        if (v - a).abs() <= scaled && (a - e).abs() > tolerance {
            return verdict(Some(v), false, Some(*cause), cause_note(*cause, name, v, expected));
        }
    }
    for ((id, values), m) in expected.declared.iter().zip(&exercise.mistakes) {
        let Some(&a) = values.get(name) else { continue };
        let scaled = if e != 0.0 { tolerance * (a / e).abs().max(1.0) } else { tolerance };
        if (v - a).abs() <= scaled && (a - e).abs() > tolerance {
            let (quantity, mistake, en, zh) =
                (name.to_string(), id.clone(), m.text.en.clone(), m.text.zh.clone());
            let note = Note::of(&GradeNote::Declared { quantity, value: v, mistake, en, zh });
            return Verdict {
                mistake: Some(id.clone()),
                ..verdict(Some(v), false, Some(Cause::Exercise), note)
            };
        }
    }
    let note = GradeNote::Wrong { quantity: name.to_string(), value: v, tolerance };
    verdict(Some(v), false, None, Note::of(&note))
}

/// Checks a student's answers (`quantity name → text as typed`) against the lab's fit of
/// their data: one [`Verdict`] per quantity the exercise asks for, in its order.
pub fn grade(
    exercise: &Exercise,
    data: &StudentData,
    answers: &BTreeMap<String, String>,
) -> Result<Grade, ExerciseRunError> {
    let expected = expected(exercise, data)?;
    Ok(grade_with(exercise, data, &expected, answers))
}

/// [`grade`] with the expected values already computed.
pub fn grade_with(
    exercise: &Exercise,
    data: &StudentData,
    expected: &Expected,
    answers: &BTreeMap<String, String>,
) -> Grade {
    grade_answers(exercise, &data.student, expected, answers)
}

/// [`grade_with`] by the student's id alone: the values were worked out elsewhere (another
/// worker of the teacher's view).
pub fn grade_answers(
    exercise: &Exercise,
    student: &str,
    expected: &Expected,
    answers: &BTreeMap<String, String>,
) -> Grade {
    let verdicts: Vec<Verdict> = exercise
        .quantities
        .iter()
        .map(|q| {
            judge(exercise, &q.name, answers.get(&q.name).map_or("", String::as_str), q.tolerance, expected)
        })
        .collect();
    Grade {
        exercise: exercise.id.clone(),
        student: student.trim().to_string(),
        score: verdicts.iter().filter(|v| v.correct).count(),
        total: verdicts.len(),
        answers: verdicts,
    }
}
