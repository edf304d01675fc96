//! Which fields an experiment uses ([`FieldChoice`]): the request's `fields` and
//! `points_fields` when given, otherwise the fields' roles ([`crate::io::roles`]): the
//! first accelerometer (or magnetometer) group, else a group of raw counts, else fields
//! 1–3; the logged feature points; a gyroscope for the stillness detector.

use serde::Serialize;
use ts_rs::TS;

use crate::io::roles::{self, FieldRole, Role};
use crate::lang::Note;
use crate::params;
use crate::samples::Samples;

/// The fields an experiment used, and why.
#[derive(Debug, Clone, PartialEq, Serialize, TS)]
pub struct FieldChoice {
    /// First field (0-based) of the fitted 3-vector.
    pub fields: usize,
    /// Its role, as classified (whatever was asked for).
    pub role: Role,
    /// First field of the logged feature points, if any.
    pub points_fields: Option<usize>,
    /// First field of the gyroscope used by the stillness detector, if any.
    pub gyro_fields: Option<usize>,
    /// The fitted vector looks like raw counts: the fit works in counts.
    pub raw_counts: bool,
    /// Whether the request chose the fields (`--fields`, `--points-fields`).
    pub chosen: bool,
    /// Which fields are used, in both languages.
    pub note: Note,
}

/// Why the fields cannot be chosen; an [`ExperimentError`](super::ExperimentError) says it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum FieldsError {
    /// Fewer than three fields per record.
    TooFew { fields: usize },
    /// A chosen group beyond the last field.
    OutOfRange { first: usize, fields: usize },
}

/// English and Chinese names of a role, for sentences.
pub(crate) fn role_names(role: Role) -> (&'static str, &'static str) {
    match role {
        Role::Accelerometer => ("accelerometer", "加速度计"),
        Role::Magnetometer => ("magnetometer", "磁力计"),
        Role::Gyroscope => ("gyroscope", "陀螺仪"),
        Role::Counts => ("raw counts", "原始计数"),
        Role::LoggedPoints => ("logged feature points", "记录的特征点"),
        Role::Time => ("time", "时间"),
        Role::Constant => ("constant", "常量"),
        Role::Other => ("unrecognised", "未识别"),
    }
}

fn in_range(samples: &Samples, first: usize) -> Result<usize, FieldsError> {
    if first + 3 > samples.fields {
        return Err(FieldsError::OutOfRange { first, fields: samples.fields });
    }
    Ok(first)
}

/// The fields to use for the accelerometer (`mag = false`) or the magnetometer.
pub(crate) fn choose(
    samples: &Samples,
    roles: &[FieldRole],
    fields: Option<usize>,
    points_fields: Option<usize>,
    mag: bool,
) -> Result<FieldChoice, FieldsError> {
    if samples.fields < 3 {
        return Err(FieldsError::TooFew { fields: samples.fields });
    }
    let wanted = if mag { Role::Magnetometer } else { Role::Accelerometer };
    let vector = match fields {
        Some(f) => in_range(samples, f)?,
        None => roles::find(roles, wanted).or_else(|| roles::find(roles, Role::Counts)).unwrap_or(0),
    };
    let role = roles
        .iter()
        .find(|r| r.first == vector && r.count == 3)
        .map(|r| r.role)
        .or_else(|| roles::classify_vector(samples, vector).map(|r| r.role))
        .unwrap_or(Role::Other);
    let points = match points_fields {
        Some(f) => Some(in_range(samples, f)?),
        None if mag => None,
        None => roles::find(roles, Role::LoggedPoints).filter(|&p| p != vector),
    };
    let gyro = if mag { None } else { roles::find(roles, Role::Gyroscope).filter(|&g| g != vector) };
    let raw_counts = role == Role::Counts;
    let chosen = fields.is_some() || points_fields.is_some();
    let label = roles::label(vector, 3);
    let (en, zh) = role_names(role);
    let mut text_en =
        format!("fields {label} are fitted ({en}{})", if fields.is_some() { ", as chosen" } else { "" });
    let mut text_zh =
        format!("拟合第 {label} 个字段（{zh}{}）", if fields.is_some() { "，按所选" } else { "" });
    let mut p = params! {"fields" => label.as_str(), "role" => en};
    if let Some(f) = points {
        let l = roles::label(f, 3);
        text_en.push_str(&format!("; feature points from fields {l}"));
        text_zh.push_str(&format!("；特征点取自第 {l} 个字段"));
        p.insert("points_fields", l.into());
    }
    if let Some(g) = gyro {
        let l = roles::label(g, 3);
        text_en.push_str(&format!("; stillness is judged from the gyroscope in fields {l}"));
        text_zh.push_str(&format!("；静止判断依据第 {l} 个字段的陀螺仪"));
        p.insert("gyro_fields", l.into());
    }
    Ok(FieldChoice {
        fields: vector,
        role,
        points_fields: points,
        gyro_fields: gyro,
        raw_counts,
        chosen,
        note: Note::new("experiment.fields", text_en, text_zh).with(p),
    })
}
