//! The exported call as JavaScript sees it, run in Node by wasm-bindgen-test
//! (`wasm-pack test --node crates/imucal-exercise-wasm`, in `make test-node`): the exercise
//! given as a JS object, the student's .bin pinned to the native tests' bytes.
#![cfg(target_arch = "wasm32")]
#![allow(clippy::unwrap_used, clippy::panic)]

use imucal_exercise_wasm::{exercise, Class};
use js_sys::{Reflect, Uint8Array, JSON};
use wasm_bindgen::{JsCast, JsValue};
use wasm_bindgen_test::wasm_bindgen_test;

fn spec(id: &str) -> JsValue {
    JSON::parse(imucal::exercise::builtin(id).unwrap()).unwrap()
}

fn get(v: &JsValue, path: &str) -> JsValue {
    path.split('.').fold(v.clone(), |v, key| Reflect::get(&v, &key.into()).unwrap())
}

fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3))
}

#[wasm_bindgen_test]
fn the_students_bin_is_the_native_one() {
    let out = exercise(spec("mag-design"), "2024001", JsValue::NULL, None).unwrap();
    let bin = get(&out, "data.bin").dyn_into::<Uint8Array>().unwrap().to_vec();
    assert_eq!((bin.len(), fnv1a(&bin)), (2_896, 0xcf4c_775e_db4e_1a27));
    assert_eq!(get(&out, "data.seed").as_string().unwrap().len(), 16);
}

#[wasm_bindgen_test]
fn answers_are_graded_and_a_bad_exercise_names_its_field() {
    let answers = JSON::parse(r#"{"K_x": "1.0", "b_x": "zero"}"#).unwrap();
    let out = exercise(spec("acc-basic"), "2024001", answers, None).unwrap();
    assert_eq!(get(&out, "grade.total").as_f64(), Some(7.0));
    let first = Reflect::get_u32(&get(&out, "grade.answers"), 3).unwrap();
    assert_eq!(get(&first, "note.code").as_string().as_deref(), Some("exercise.not_a_number"));
    let bad = spec("acc-basic");
    Reflect::set(&bad, &"experiment".into(), &"acc-fancy".into()).unwrap();
    let err = exercise(bad, "1", JsValue::NULL, None).unwrap_err();
    assert_eq!(get(&err, "code").as_string().as_deref(), Some("exercise.bad_value"));
    assert_eq!(get(&err, "params.field").as_string().as_deref(), Some("experiment"));
}

#[wasm_bindgen_test]
fn a_class_is_graded_in_steps_and_reported() {
    let mut class = Class::new(spec("acc-basic"), None).unwrap();
    assert_eq!(class.read_csv("student,K_x\na,1.0\nb,\nc,0.99\n").unwrap(), 3);
    assert_eq!(class.grade(2).unwrap(), 2);
    assert_eq!(class.grade(2).unwrap(), 3);
    let report = class.report().unwrap();
    assert_eq!(get(&report, "total").as_f64(), Some(7.0));
    assert_eq!(Reflect::get_u32(&get(&report, "histogram"), 0).unwrap().as_f64(), Some(3.0));
    let b = Reflect::get_u32(&get(&report, "students"), 1).unwrap();
    assert_eq!((get(&b, "student").as_string().as_deref(), get(&b, "row").as_f64()), (Some("b"), Some(3.0)));
    assert!(class.moodle_csv().starts_with("ID number,acc-basic\r\na,0\r\n"));
    assert!(class.canvas_csv().contains("    Points Possible,,,,,7\r\n"));
    // A bad file names its row.
    let err = class.read_csv("student,K_x\na,1\na,2\n").unwrap_err();
    assert_eq!(get(&err, "code").as_string().as_deref(), Some("answers.twice"));
    assert_eq!(get(&err, "params.row").as_f64(), Some(3.0));
}
