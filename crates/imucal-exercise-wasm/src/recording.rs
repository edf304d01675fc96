//! `exerciseRecording(spec, student, answers, bin, params?) → RecordingResult`: an exercise
//! on the student's own recording (`data.source` `"recording"`): what `exercise(...)`
//! returns for the `.bin` the student loaded, with the recording's check (its SHA-256, each
//! rule's finding, the verdict) as `recording`. `params` is the board's `.params` as bytes,
//! or `null` when the student gave none (the params finding then fails).

use imucal::exercise as ex;
use imucal_bridge::{bad_argument, bilingual};
use serde::Serialize;
use ts_rs::TS;
use wasm_bindgen::prelude::*;

use super::{DataOut, Out};

/// [`Out`] with the recording's check.
#[derive(Debug, Serialize, TS)]
#[ts(rename = "RecordingResult")]
pub struct RecordingOut<'a> {
    #[serde(flatten)]
    out: Out<'a>,
    recording: &'a ex::RecordingCheck,
}

/// The student's recording checked, their data and, with answers, the verdicts.
#[wasm_bindgen(js_name = exerciseRecording, unchecked_return_type = "RecordingResult")]
pub fn exercise_recording(
    spec: JsValue,
    student: &str,
    #[wasm_bindgen(unchecked_param_type = "Record<string, string> | null | undefined")] answers: JsValue,
    bin: Vec<u8>,
    params: Option<Vec<u8>>,
) -> Result<JsValue, JsValue> {
    let tree: ex::json::Json =
        serde_wasm_bindgen::from_value(spec).map_err(|e| bad_argument("exercise", e))?;
    let exercise = ex::Exercise::from_json(&tree).map_err(|e| bilingual(&e))?;
    let check = ex::check_recording(&exercise, &bin, params.as_deref()).map_err(|e| bilingual(&e))?;
    let data = ex::recording_data(&exercise, student, &bin, params.as_deref()).map_err(|e| bilingual(&e))?;
    let grade = super::graded(&exercise, &data, answers)?;
    let out = Out {
        exercise: &exercise,
        data: Some(DataOut { data: &data, bin: &data.bin }),
        grade: grade.as_ref(),
    };
    let js = RecordingOut { out, recording: &check }
        .serialize(&serde_wasm_bindgen::Serializer::json_compatible())
        .map_err(|e| bad_argument("result", e))?;
    let data_js = js_sys::Reflect::get(&js, &"data".into())?;
    js_sys::Reflect::set(&data_js, &"bin".into(), &js_sys::Uint8Array::from(data.bin.as_slice()))?;
    Ok(js)
}
