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
    let note = FieldsNote::Fields {
        fields: roles::label(vector, 3),
        role: role_names(role),
        as_chosen: fields.is_some(),
        points_fields: points.map(|f| roles::label(f, 3)),
        gyro_fields: gyro.map(|g| roles::label(g, 3)),
    };
    Ok(FieldChoice {
        fields: vector,
        role,
        points_fields: points,
        gyro_fields: gyro,
        raw_counts,
        chosen,
        note: Note::of(&note),
    })
}

/// `label` between `before` and `after`, or nothing without a label.
fn around(label: &Option<String>, before: &str, after: &str) -> String {
    label.as_ref().map_or(String::new(), |l| format!("{before}{l}{after}"))
}

crate::messages! {
    /// Which fields an experiment fits.
    #[derive(Debug, Clone, PartialEq)]
    enum FieldsNote about File {
        /// The fields fitted, their role (English, Chinese), and the fields of the logged
        /// points and the gyroscope when used.
        Fields {
            fields: String,
            role: (&'static str, &'static str),
            as_chosen: bool,
            points_fields: Option<String>,
            gyro_fields: Option<String>,
        } => "experiment.fields",
            let ((role_en, role_zh), label) = (role, fields);
            let (chosen_en, chosen_zh) = if *as_chosen { (", as chosen", "，按所选") } else { ("", "") };
            let points_en = around(points_fields, "; feature points from fields ", "");
            let points_zh = around(points_fields, "；特征点取自第 ", " 个字段");
            let gyro_en = around(gyro_fields, "; stillness is judged from the gyroscope in fields ", "");
            let gyro_zh = around(gyro_fields, "；静止判断依据第 ", " 个字段的陀螺仪");
            en: "fields {label} are fitted ({role_en}{chosen_en}){points_en}{gyro_en}",
            zh: "拟合第 {label} 个字段（{role_zh}{chosen_zh}）{points_zh}{gyro_zh}",
            params = {
                let mut params = params! {"fields" => fields.as_str(), "role" => *role_en};
                if let Some(l) = points_fields {
                    params.insert("points_fields", l.as_str().into());
                }
                if let Some(l) = gyro_fields {
                    params.insert("gyro_fields", l.as_str().into());
                }
                params
            };
    }
}
