//! Exercises for a course website: a task, each student's own data, the answers checked.
//! One definition of each exercise (a JSON file) is read by the page, `calib` and the tests.
//!
//! # The exercise file
//! A JSON object (unknown keys are refused, so a misspelt key is not silently ignored):
//!
//! | field | what |
//! |---|---|
//! | `id` | letters, digits, `-`, `_` (at most 64); part of each student's seed |
//! | `title`, `statement` | `{en, zh}`: the task in both languages |
//! | `experiment` | `"acc-basic"` (accelerometer, g = 9.8), `"acc-g"` (g = 9.8 against g = 1, and the attitude), `"mag-design"` (magnetometer), `"gyro-basic"` (the whole IMU: the gyroscope between still poses) |
//! | `data` | `{source: "simulator"}` (each student's own recording), or `{source: "course", file, cal: {CAL_…: value}}` (a course file every student loads, with the CAL_* it was recorded with), or `{source: "recording"}` (the student's own board: the logger's `.bin` and the `.params`, checked first, [`check_recording`]) |
//! | `undo` | optional, `"course"` (default: `(x + OFF) ./ SCALE`) or `"px4"`: how the lab's own fit undoes PX4 |
//! | `quantities` | `[{name, tolerance, record?}]`: the answers asked for (below), each accepted within ±`tolerance` of the lab's value, in its unit |
//! | `hints` | optional `[{en, zh}]` |
//! | `mistakes` | optional `[{id, text: {en, zh}, g \| undo \| factor, quantities?}]`: the exercise's own mistakes (below) |
//! | `origin` | optional: the course site's origin (`https://course.example.edu`) the page sends the result to with `postMessage` |
//!
//! Quantities: `acc-basic`: `K_x K_y K_z b_x b_y b_z` (m/s²) `cost_before cost_after`;
//! `acc-g`: those (g = 9.8), `K1_* b1_* cost1_after` (g = 1), `pitch`, `roll` (degrees, with
//! `record`, counted from 1: the g = 9.8 fit applied to the log's rows 1–3, `M (x + b)`);
//! `mag-design`: `K_*`, `b_*` (normalised), `b_gauss_*` (gauss), `mean_norm` (gauss),
//! `cost_before cost_after cost_px4`; `gyro-basic`: the gyroscope's `bg_x bg_y bg_z` (rad/s)
//! and `Kg_x Kg_y Kg_z`. [`Exercise::from_json`] reads the tree
//! ([`json::Json`]) and names the field of any problem by its path ([`ExerciseError`]);
//! [`Exercise::to_json_text`] writes it back in the one layout of the built-in files (the
//! page's exercise form downloads it, `calib exercise check --print` prints it).
//!
//! # Each student's data
//! [`student_data`]: FNV-1a 64 of `exercise id + "\n" + student id` ([`student_seed`])
//! seeds SplitMix64, which draws the board and then the simulator's seed:
//! - accelerometer: per axis `K = 1 ± U(0.01, 0.04)`, `b = ±U(0.05, 0.35)` m/s², σ = 0.02,
//!   g = 9.8; CAL_ACC0_*OFF = −b + U(−0.03, 0.03) and *SCALE = K + U(−0.003, 0.003) (an
//!   earlier calibration, rounded to 4 decimals); the course's 10 poses;
//! - magnetometer: `K = 1 ± U(0.01, 0.05)`, `b = ±U(0.03, 0.15)` gauss, field U(0.45, 0.55)
//!   gauss, σ = 0.002; CAL_MAG0_*OFF = −b + U(−0.02, 0.02), SCALE 1, ODIAG 0; six faces;
//! - whole IMU ([`crate::simulate::ImuSimTruth`], raw readings, no CAL_*): the
//!   accelerometer's `tri` model with `K` and `b` as above and misalignments U(−0.01, 0.01),
//!   the gyroscope's `T K (x + b)` with `K = 1 ± U(0.005, 0.03)`, `b = ±U(0.005, 0.03)`
//!   rad/s and `T`'s six off-diagonal misalignments U(−0.015, 0.015); the simulator's
//!   still-and-turn session ([`crate::simulate::simulate_imu`]'s defaults: 30 s still, 14
//!   turns, 100 Hz, σ 0.01 m/s² and 0.003 rad/s).
//!
//! The `.bin` is the course logger's MWLOGV01 (float32), and the `.params` file the board's
//! parameters ([`crate::simulate::board_params`]) as QGroundControl writes them. The whole
//! IMU's session is a `.csv` (`time,ax,ay,az,gx,gy,gz`, [`crate::simulate::imu_table`]),
//! which tab 5 and `calib fit gyro` read, with no `.params`.
//!
//! # Checking
//! [`grade`]: each answer against the lab's own fit of the student's data
//! ([`crate::experiment`], as the tabs run it with the board's CAL_*; the whole IMU as tab 5
//! and `calib fit gyro` fit it, the default request). A wrong answer is
//! compared with what each known mistake gives ([`Cause`]): b with the opposite sign, K and
//! b swapped, g = 1 instead of 9.8 (and 9.8 for 1), the magnetometer's b in gauss, PX4's
//! calibration not undone (the fit of the data as logged), the attitude with the course
//! script's `K (x − b)`, radians for degrees; the gyroscope's b in °/s, and its fit to the
//! gravity directions of the raw accelerometer (not calibrated first: the lab's own fit with
//! the accelerometer's model left out of the directions, the intervals as chosen); an answer
//! is correct first, and a mistake is named only when its value differs from the right one
//! by more than the tolerance.
//!
//! `gyro-basic`'s tolerances: K ±0.002, at least 5σ of the σ the fit reports for K
//! (1–4·10⁻⁴ over students); b ±0.0002 rad/s, about 5σ of the still average's σ
//! (0.003 rad/s over about 7000 still records: 3.5·10⁻⁵; the fit does not fit b, so reports
//! no σ for it).
//!
//! # A class
//! [`answers_csv`] and [`answers_results`] read a class's answers (each problem naming its
//! row or file); [`grade_class`] grades them all into one [`ClassReport`]: the grades, the
//! score histogram, per quantity the right answers and the named mistakes, and the copies
//! (the rule is in `class.rs`); [`moodle_csv`] and [`canvas_csv`] write the grades for the
//! course platform's gradebook import.
//!
//! # Files
//! `json.rs` (the tree), `spec.rs` (the exercise and its errors), `read.rs` (it read from the
//! tree), `write.rs` (its canonical text, [`Exercise::to_json_text`]), `builtin.rs` (the four
//! built in), `data.rs` (the student's data), `recording.rs` (the student's own recording
//! checked, with its rules' limits), `grade.rs` (the checking), `answers.rs` (a class's
//! answers), `class.rs` (the class's report and gradebooks).

mod answers;
mod builtin;
mod class;
mod data;
mod grade;
pub mod json;
mod read;
mod recording;
mod spec;
mod write;

pub use answers::{answers_csv, answers_results, AnswersError, StudentAnswers};
pub use builtin::{builtin, BUILTIN};
pub use class::{
    canvas_csv, copy_threshold, grade_class, grade_student, moodle_csv, ClassReport, Copy, MistakeCount,
    QuantitySummary, StudentReport,
};
pub use data::{
    course_data, student_data, student_data_to_grade, student_seed, ExerciseRunError, StudentData,
};
pub use grade::{expected, expected_for, grade, grade_answers, grade_with, Cause, Expected, Grade, Verdict};
pub use recording::{check_recording, recording_data, sha256_hex, Bound, Finding, RecordingCheck, Rule};
pub use spec::{
    DataSource, Exercise, ExerciseError, Experiment, Mistake, MistakeRule, Quantity, Text, EXPERIMENTS,
};

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests;
