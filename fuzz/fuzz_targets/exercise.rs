//! The exercise file (`imucal::exercise`): any JSON a teacher writes is read or refused with
//! a field named; an exercise that reads makes a student's data and checks empty answers.
#![no_main]
use imucal::exercise::{grade, json::Json, student_data, Exercise};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(tree) = serde_json::from_slice::<Json>(data) else { return };
    match Exercise::from_json(&tree) {
        Ok(exercise) => {
            if let Ok(d) = student_data(&exercise, "fuzz") {
                let _ = grade(&exercise, &d, &Default::default());
            }
        }
        Err(e) => assert!(!e.field().is_empty()),
    }
});
