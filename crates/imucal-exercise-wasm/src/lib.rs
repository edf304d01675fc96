//! The exercise module: the page's exercise panel (`web/exercise.js`, loaded only when the
//! address has `?exercise=`) calls it, so the lab's first visit does not carry it. A thin
//! adapter over `imucal::exercise`, the same functions `calib exercise` calls.
//!
//! Its own module rather than an export of the lab's (`imucal-wasm`): the checking runs the
//! experiments again from new call sites, which LTO inlines, and the lab's module grew by
//! 33.6 KB gzipped (284.4 → 318.0 KB) with it, against a first visit that has 1.8 KB left
//! under its 350 KB budget.
//!
//! # Messages and errors
//! As the lab's module: a failed call throws a JS `Error` whose `message` is the English
//! sentence, with the properties `en`, `zh`, `code` and `params` of the core's Note. An
//! exercise that is not valid is `exercise.missing_field`, `exercise.wrong_type`,
//! `exercise.unknown_field` or `exercise.bad_value`, with `params.field` the path of the
//! field (`quantities[2].tolerance`).
//!
//! # `new Class(spec, courseBytes?)`, `drawClass(canvas, figure, report, lang, ratio)`
//! The teacher's view (`class.rs`): `readCsv(text)` or `readResults([{name, value}])` (the
//! number of students; a bad file throws its error naming the row), `grade(count)` (the
//! next `count` students; the number graded), `report() → ClassReport` (what `calib
//! exercise grade --json` prints), `moodleCsv()`, `canvasCsv()` (the gradebooks, after
//! `report()`); `drawClass` draws `"scores"` or `"mistakes"` from a `ClassReport`.
//!
//! # `exercise(spec, student: string, answers?, courseBytes?) → ExerciseResult`
//! `spec` is the exercise's JSON as `JSON.parse` returns it; `answers` `{quantity: text as
//! typed}` or `null`; `courseBytes` (Uint8Array) the course file the student loaded, for an
//! exercise whose `data.source` is `"course"`. `data` is `null` when `student` is empty (the
//! exercise is only read and checked), `grade` without answers. The types are declared in
//! TypeScript from the Rust types (`types.d.ts`, in the `.d.ts` beside the module).
//!
//! # `exerciseText(spec) → string`, `experiments() → [[name, quantities]]`
//! The exercise form (`web/exercise-form.js`, `?write`): `spec` read and checked as
//! `exercise()` reads it (the same errors), and its file's canonical text returned, the
//! bytes `calib exercise check --print` prints (`Exercise::to_json_text`); and each
//! experiment with the quantities an exercise of it may ask, the form's choices.
//!
//! `exerciseRecording(spec, student, answers, bin, params?)`: the same for an exercise on the
//! student's own recording, with the recording's check (`recording.rs`).

mod class;
mod recording;

use std::collections::BTreeMap;

use imucal::exercise::{self as ex, json::Json};
use imucal_bridge::{bad_argument, bilingual};
use serde::Serialize;
use ts_rs::TS;
use wasm_bindgen::prelude::*;

#[wasm_bindgen(typescript_custom_section)]
const TYPES: &str = include_str!("types.d.ts");

/// The exercise as read, the student's data, and the verdicts on their answers.
#[derive(Debug, Serialize, TS)]
#[ts(rename = "ExerciseResult")]
pub struct Out<'a> {
    exercise: &'a ex::Exercise,
    data: Option<DataOut<'a>>,
    grade: Option<&'a ex::Grade>,
}

/// The student's data with the recording itself.
#[derive(Debug, Serialize, TS)]
#[ts(rename = "StudentRecording")]
pub struct DataOut<'a> {
    #[serde(flatten)]
    data: &'a ex::StudentData,
    /// The `.bin` (the course logger's MWLOGV01, float32), or the course file as loaded; set
    /// as a `Uint8Array` after serialising the rest.
    #[serde(skip_serializing)]
    #[ts(type = "Uint8Array")]
    bin: &'a [u8],
}

/// The verdicts on `answers` (`{quantity: text as typed}`), none without answers.
fn graded(
    exercise: &ex::Exercise,
    data: &ex::StudentData,
    answers: JsValue,
) -> Result<Option<ex::Grade>, JsValue> {
    if answers.is_undefined() || answers.is_null() {
        return Ok(None);
    }
    let given: BTreeMap<String, String> =
        serde_wasm_bindgen::from_value(answers).map_err(|e| bad_argument("answers", e))?;
    ex::grade(exercise, data, &given).map(Some).map_err(|e| bilingual(&e))
}

/// The exercise read, the student's data and, with answers, the verdicts (module docs).
#[wasm_bindgen(unchecked_return_type = "ExerciseResult")]
pub fn exercise(
    spec: JsValue,
    student: &str,
    #[wasm_bindgen(unchecked_param_type = "Record<string, string> | null | undefined")] answers: JsValue,
    course_bytes: Option<Vec<u8>>,
) -> Result<JsValue, JsValue> {
    let tree: Json = serde_wasm_bindgen::from_value(spec).map_err(|e| bad_argument("exercise", e))?;
    let exercise = ex::Exercise::from_json(&tree).map_err(|e| bilingual(&e))?;
    if student.trim().is_empty() {
        let out = Out { exercise: &exercise, data: None, grade: None };
        return out
            .serialize(&serde_wasm_bindgen::Serializer::json_compatible())
            .map_err(|e| bad_argument("result", e));
    }
    let data = match &course_bytes {
        Some(bytes) => ex::course_data(&exercise, student, bytes),
        None => ex::student_data(&exercise, student),
    }
    .map_err(|e| bilingual(&e))?;
    let grade = graded(&exercise, &data, answers)?;
    let recording = DataOut { data: &data, bin: &data.bin };
    let bin = js_sys::Uint8Array::from(recording.bin);
    let out = Out { exercise: &exercise, data: Some(recording), grade: grade.as_ref() }
        .serialize(&serde_wasm_bindgen::Serializer::json_compatible())
        .map_err(|e| bad_argument("result", e))?;
    let data_js = js_sys::Reflect::get(&out, &"data".into())?;
    js_sys::Reflect::set(&data_js, &"bin".into(), &bin)?;
    Ok(out)
}

/// The exercise's file in its canonical text, or its first problem (module docs).
#[wasm_bindgen(js_name = exerciseText)]
pub fn exercise_text(spec: JsValue) -> Result<String, JsValue> {
    let tree: Json = serde_wasm_bindgen::from_value(spec).map_err(|e| bad_argument("exercise", e))?;
    Ok(ex::Exercise::from_json(&tree).map_err(|e| bilingual(&e))?.to_json_text())
}

/// Each experiment's name and the quantities an exercise of it may ask, in the schema's
/// order: the exercise form's choices.
#[wasm_bindgen(unchecked_return_type = "Array<[string, string[]]>")]
pub fn experiments() -> Result<JsValue, JsValue> {
    use ex::Experiment::{AccBasic, AccG, GyroBasic, MagDesign};
    let all: Vec<(&str, &[&str])> =
        [AccBasic, AccG, MagDesign, GyroBasic].iter().map(|e| (e.id(), e.quantities())).collect();
    all.serialize(&serde_wasm_bindgen::Serializer::json_compatible())
        .map_err(|e| bad_argument("experiments", e))
}

pub use class::Class;
pub use recording::exercise_recording;

/// Draws a class's figure, `"scores"` or `"mistakes"`, on `canvas` from the report
/// `Class.report()` returned (the teacher's view).
#[wasm_bindgen(js_name = drawClass)]
pub fn draw_class(
    canvas: web_sys::HtmlCanvasElement,
    figure: &str,
    #[wasm_bindgen(unchecked_param_type = "ClassReport")] report: JsValue,
    lang: &str,
    pixel_ratio: f64,
) -> Result<(), JsValue> {
    class::draw_class(canvas, figure, report, lang, pixel_ratio)
}

/// This module's declarations.
pub fn declarations() -> imucal_bridge::types::Declarations {
    imucal_bridge::types::Declarations::default()
        .add::<Out<'static>>()
        .add::<ex::ClassReport>()
        .add::<ex::Expected>()
        .add::<recording::RecordingOut<'static>>()
}

imucal_bridge::types_test!(declarations());
