//! An exercise ([`Exercise`]): what the page shows, what the student answers, how it is
//! checked; and [`ExerciseError`], what is wrong with a file, naming the field by its path
//! (`read.rs` reads the file, [`Exercise::from_json`]).

use std::collections::BTreeMap;
use ts_rs::TS;

use serde::Serialize;

use crate::px4::Undo;

/// A text in both languages.
#[derive(Debug, Clone, PartialEq, Serialize, TS)]
pub struct Text {
    pub en: String,
    pub zh: String,
}

/// The experiment of the lecture an exercise belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, TS)]
pub enum Experiment {
    /// The basic experiment: the accelerometer fitted to g = 9.8.
    #[serde(rename = "acc-basic")]
    AccBasic,
    /// The analysis experiment: g = 9.8 against g = 1, and the attitude.
    #[serde(rename = "acc-g")]
    AccG,
    /// The design experiment: the magnetometer.
    #[serde(rename = "mag-design")]
    MagDesign,
    /// The whole IMU: the gyroscope between still poses (tab 5, `calib fit gyro`).
    #[serde(rename = "gyro-basic")]
    GyroBasic,
}

/// The names of `experiment` in the schema.
pub const EXPERIMENTS: [&str; 4] = ["acc-basic", "acc-g", "mag-design", "gyro-basic"];

const ACC_BASIC: &[&str] = &["K_x", "K_y", "K_z", "b_x", "b_y", "b_z", "cost_before", "cost_after"];
const ACC_G: &[&str] = &[
    "K_x",
    "K_y",
    "K_z",
    "b_x",
    "b_y",
    "b_z",
    "cost_before",
    "cost_after",
    "K1_x",
    "K1_y",
    "K1_z",
    "b1_x",
    "b1_y",
    "b1_z",
    "cost1_after",
    "pitch",
    "roll",
];
const MAG_DESIGN: &[&str] = &[
    "K_x",
    "K_y",
    "K_z",
    "b_x",
    "b_y",
    "b_z",
    "b_gauss_x",
    "b_gauss_y",
    "b_gauss_z",
    "mean_norm",
    "cost_before",
    "cost_after",
    "cost_px4",
];
const GYRO_BASIC: &[&str] = &["bg_x", "bg_y", "bg_z", "Kg_x", "Kg_y", "Kg_z"];

impl Experiment {
    /// The name in the schema.
    pub fn id(self) -> &'static str {
        match self {
            Experiment::AccBasic => "acc-basic",
            Experiment::AccG => "acc-g",
            Experiment::MagDesign => "mag-design",
            Experiment::GyroBasic => "gyro-basic",
        }
    }

    /// The quantities an exercise of this experiment can ask for.
    pub fn quantities(self) -> &'static [&'static str] {
        match self {
            Experiment::AccBasic => ACC_BASIC,
            Experiment::AccG => ACC_G,
            Experiment::MagDesign => MAG_DESIGN,
            Experiment::GyroBasic => GYRO_BASIC,
        }
    }

    /// The magnetometer's experiment.
    pub fn is_mag(self) -> bool {
        self == Experiment::MagDesign
    }
}

/// Where a student's data come from.
#[derive(Debug, Clone, PartialEq, Serialize, TS)]
#[serde(tag = "source", rename_all = "snake_case")]
pub enum DataSource {
    /// The simulator, seeded from the exercise's id and the student's id: each student has
    /// their own recording.
    Simulator,
    /// A course file every student loads themselves (it is not shipped with the lab), with
    /// the CAL_* parameters the board had applied.
    Course { file: String, cal: BTreeMap<String, f64> },
    /// The student's own recording from the course logger, with the board's `.params`: the
    /// recording is checked first (`recording.rs`), its CAL_* come from the `.params`.
    Recording,
}

/// One quantity to answer.
#[derive(Debug, Clone, PartialEq, Serialize, TS)]
pub struct Quantity {
    /// One of the experiment's [`Experiment::quantities`]; the answer form's input name.
    pub name: String,
    /// Largest accepted |answer − the lab's value|, in the quantity's unit.
    pub tolerance: f64,
    /// `pitch`, `roll`: the record, counted from 1 as MATLAB counts columns.
    pub record: Option<usize>,
}

/// How an exercise's own mistake computes the answers it gives from the student's data.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, TS)]
#[serde(rename_all = "snake_case")]
pub enum MistakeRule {
    /// The accelerometer fitted to this g (m/s²) instead of 9.8 (`acc-basic`).
    G(f64),
    /// PX4's calibration undone with this convention (`null`: not undone at all).
    Undo(Option<Undo>),
    /// The right value times this factor (a unit mistaken: degrees for radians, …).
    Factor(f64),
}

/// A mistake the exercise names besides the built-in ones: the one its class keeps making.
#[derive(Debug, Clone, PartialEq, Serialize, TS)]
pub struct Mistake {
    /// Its name in the verdicts and the class's counts (letters, digits, `_`).
    pub id: String,
    /// What the student reads after the answer given.
    pub text: Text,
    pub rule: MistakeRule,
    /// The quantities it concerns (every one asked when the file names none).
    pub quantities: Vec<String>,
}

/// An exercise: what the page shows, what the student answers, how it is checked.
#[derive(Debug, Clone, PartialEq, Serialize, TS)]
pub struct Exercise {
    pub id: String,
    pub title: Text,
    pub statement: Text,
    pub experiment: Experiment,
    pub data: DataSource,
    /// How PX4's calibration is undone for the lab's own fit: the course's convention unless
    /// the exercise says `"px4"`.
    pub undo: Undo,
    pub quantities: Vec<Quantity>,
    pub hints: Vec<Text>,
    /// The exercise's own mistakes, checked after the built-in ones.
    pub mistakes: Vec<Mistake>,
    /// The embedding course site's origin (`https://course.example.edu`) the page sends the
    /// result to with `postMessage`; none: the result is only shown and downloadable.
    pub origin: Option<String>,
}

crate::messages! {
    /// What is wrong with an exercise file, naming the field by its path.
    #[derive(Debug, Clone, PartialEq)]
    pub enum ExerciseError about Exercise impl Error {
        Missing { field: String } => "exercise.missing_field",
            en: "the exercise has no field \"{field}\": add it (see the exercise schema in the README)",
            zh: "练习文件缺少字段“{field}”：请补上（练习文件格式见 README）",
            params { "field" => field.as_str() };
        /// The field has another type; the types are named in English and Chinese.
        WrongType {
            field: String,
            expected: (&'static str, &'static str),
            found: (&'static str, &'static str),
        } => "exercise.wrong_type",
            let (expected_en, expected_zh) = expected;
            let (found_en, found_zh) = found;
            en: "the exercise's field \"{field}\" must be {expected_en}, not {found_en}",
            zh: "练习文件的字段“{field}”应为{expected_zh}，而不是{found_zh}",
            params { "field" => field.as_str() };
        UnknownField { field: String, expected: String } => "exercise.unknown_field",
            en: "the exercise has an unknown field \"{field}\": expected one of {expected}",
            zh: "练习文件中有未知字段“{field}”：应为 {expected} 之一",
            params { "field" => field.as_str() };
        BadValue { field: String, en: String, zh: String } => "exercise.bad_value",
            en: "the exercise's field \"{field}\" is invalid: {en}",
            zh: "练习文件的字段“{field}”无效：{zh}",
            params { "field" => field.as_str() };
    }
}

impl ExerciseError {
    /// The path of the field concerned.
    pub fn field(&self) -> &str {
        match self {
            ExerciseError::Missing { field }
            | ExerciseError::WrongType { field, .. }
            | ExerciseError::UnknownField { field, .. }
            | ExerciseError::BadValue { field, .. } => field,
        }
    }
}

impl Exercise {
    /// The quantity named `name`, if asked for.
    pub fn quantity(&self, name: &str) -> Option<&Quantity> {
        self.quantities.iter().find(|q| q.name == name)
    }
}
