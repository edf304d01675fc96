//! The teacher's view (`index.html?teach=EXERCISE`): a class's answers graded in steps, so
//! that the worker that runs it can say how far it is, and the class's figures drawn on the
//! page's canvases by the code that draws `calib exercise grade --report`'s SVG.

use imucal::exercise::{self as ex, json::Json, Expected, StudentAnswers};
use imucal_bridge::{bad_argument, bilingual, from_js, to_js};
use imucal_plot::{Lang, Mistakes, QuantityBar, Scores};
use serde::Deserialize;
use wasm_bindgen::prelude::*;
use web_sys::HtmlCanvasElement;

/// A class being graded: `new Class(spec, courseBytes?)`, its answers read by `readCsv` or
/// `readResults`, graded by `grade(count)` a few students at a time, reported by `report()`.
#[wasm_bindgen]
#[derive(Debug)]
pub struct Class {
    exercise: ex::Exercise,
    course: Option<Vec<u8>>,
    answers: Vec<StudentAnswers>,
    graded: Vec<(usize, ex::Grade)>,
    shared: Option<Expected>,
    /// Each student's lab values, when worked out ahead (`expect`, `setExpected`).
    ahead: Vec<Option<Expected>>,
    report: Option<ex::ClassReport>,
}

/// One result file as the page read it: its name and its `JSON.parse`d value.
#[derive(Debug, Deserialize)]
struct ResultFile {
    name: String,
    value: Json,
}

#[wasm_bindgen]
impl Class {
    /// The exercise (its JSON as `JSON.parse` returns it) and, for an exercise on a course
    /// file, the file's bytes.
    #[wasm_bindgen(constructor)]
    pub fn new(spec: JsValue, course_bytes: Option<Vec<u8>>) -> Result<Class, JsValue> {
        let tree: Json = from_js(spec, "exercise")?;
        let exercise = ex::Exercise::from_json(&tree).map_err(|e| bilingual(&e))?;
        let (answers, graded, shared, ahead, report) = (Vec::new(), Vec::new(), None, Vec::new(), None);
        Ok(Class { exercise, course: course_bytes, answers, graded, shared, ahead, report })
    }

    /// Reads the answers file (`student,K_x,…`); the number of students.
    #[wasm_bindgen(js_name = readCsv)]
    pub fn read_csv(&mut self, text: &str) -> Result<usize, JsValue> {
        let answers = ex::answers_csv(text, &self.exercise).map_err(|e| bilingual(&e))?;
        Ok(self.start(answers))
    }

    /// Reads the results students downloaded (`[{name, value}]`); the number of students.
    #[wasm_bindgen(js_name = readResults)]
    pub fn read_results(
        &mut self,
        #[wasm_bindgen(unchecked_param_type = "{name: string, value: unknown}[]")] files: JsValue,
    ) -> Result<usize, JsValue> {
        let files: Vec<ResultFile> = from_js(files, "results")?;
        let files: Vec<(String, Json)> = files.into_iter().map(|f| (f.name, f.value)).collect();
        let answers = ex::answers_results(&files, &self.exercise).map_err(|e| bilingual(&e))?;
        Ok(self.start(answers))
    }

    fn start(&mut self, answers: Vec<StudentAnswers>) -> usize {
        self.ahead = vec![None; answers.len()];
        (self.answers, self.graded, self.report) = (answers, Vec::new(), None);
        self.answers.len()
    }

    /// Whether each student has data of their own (simulated), so that students can be
    /// worked out in separate workers (`expect`); a course file's values are computed once.
    #[wasm_bindgen(getter)]
    pub fn independent(&self) -> bool {
        matches!(self.exercise.data, ex::DataSource::Simulator)
    }

    /// Works out the lab's values of students `from..to` (the expensive part: each
    /// student's data simulated and fitted), for `expectedRange` or `grade`.
    pub fn expect(&mut self, from: usize, to: usize) -> Result<(), JsValue> {
        let exercise = &self.exercise;
        for (a, slot) in self.answers.iter().zip(&mut self.ahead).take(to).skip(from) {
            if slot.is_none() {
                let data = ex::student_data_to_grade(exercise, &a.student).map_err(|e| bilingual(&e))?;
                *slot = Some(ex::expected_for(exercise, &data, &a.answers).map_err(|e| bilingual(&e))?);
            }
        }
        Ok(())
    }

    /// The values `expect` worked out for students `from..to`, for another worker's
    /// `setExpected`.
    #[wasm_bindgen(js_name = expectedRange, unchecked_return_type = "(Expected | null)[]")]
    pub fn expected_range(&self, from: usize, to: usize) -> Result<JsValue, JsValue> {
        to_js(&self.ahead.get(from..to.min(self.ahead.len())).unwrap_or_default())
    }

    /// Takes the values another worker worked out for students `from..`.
    #[wasm_bindgen(js_name = setExpected)]
    pub fn set_expected(
        &mut self,
        from: usize,
        #[wasm_bindgen(unchecked_param_type = "(Expected | null)[]")] values: JsValue,
    ) -> Result<(), JsValue> {
        let values: Vec<Option<Expected>> = from_js(values, "expected")?;
        for (slot, value) in self.ahead.iter_mut().skip(from).zip(values) {
            *slot = value.or(slot.take());
        }
        Ok(())
    }

    /// Grades the next `count` students (with the values worked out ahead, where there
    /// are); the number graded so far.
    pub fn grade(&mut self, count: usize) -> Result<usize, JsValue> {
        let (exercise, course) = (&self.exercise, &self.course);
        let mut data_for = |student: &str| match course {
            Some(bytes) => ex::course_data(exercise, student, bytes),
            None => ex::student_data_to_grade(exercise, student),
        };
        let from = self.graded.len();
        for (a, ahead) in self.answers.iter().zip(&self.ahead).skip(from).take(count) {
            let grade = match ahead {
                Some(values) => ex::grade_answers(exercise, &a.student, values, &a.answers),
                None => ex::grade_student(exercise, a, &mut data_for, &mut self.shared)
                    .map_err(|e| bilingual(&e))?,
            };
            self.graded.push((a.row, grade));
        }
        Ok(self.graded.len())
    }

    /// The class's report (`calib exercise grade --json`'s), once every student is graded.
    #[wasm_bindgen(unchecked_return_type = "ClassReport")]
    pub fn report(&mut self) -> Result<JsValue, JsValue> {
        let report = ex::ClassReport::new(&self.exercise, self.graded.clone());
        let out = to_js(&report);
        self.report = Some(report);
        out
    }

    /// The grades for Moodle's CSV import (after `report()`).
    #[wasm_bindgen(js_name = moodleCsv)]
    pub fn moodle_csv(&self) -> String {
        self.report.as_ref().map(ex::moodle_csv).unwrap_or_default()
    }

    /// The grades for Canvas's gradebook import (after `report()`).
    #[wasm_bindgen(js_name = canvasCsv)]
    pub fn canvas_csv(&self) -> String {
        self.report.as_ref().map(ex::canvas_csv).unwrap_or_default()
    }
}

/// The parts of a `ClassReport` its figures show.
#[derive(Debug, Deserialize)]
struct Figures {
    histogram: Vec<usize>,
    per_quantity: Vec<QuantityCounts>,
}

#[derive(Debug, Deserialize)]
struct QuantityCounts {
    quantity: String,
    right: usize,
    wrong: usize,
    unanswered: usize,
    mistakes: Vec<MistakeCount>,
}

#[derive(Debug, Deserialize)]
struct MistakeCount {
    cause: String,
    mistake: Option<String>,
    count: usize,
}

/// Draws one of a class's figures, `"scores"` (the histogram) or `"mistakes"` (per
/// quantity), from the report `report()` returned.
pub fn draw_class(
    canvas: HtmlCanvasElement,
    figure: &str,
    report: JsValue,
    lang: &str,
    pixel_ratio: f64,
) -> Result<(), JsValue> {
    let fig: Figures = from_js(report, "report")?;
    let lang = Lang::from_tag(lang);
    match figure {
        "scores" => {
            let scores = Scores { counts: &fig.histogram };
            imucal_bridge::canvas::draw(canvas, pixel_ratio, |area| {
                imucal_plot::draw_scores(area, &scores, lang)
            })
        }
        "mistakes" => {
            let bars = fig
                .per_quantity
                .iter()
                .map(|q| {
                    let mistakes = q
                        .mistakes
                        .iter()
                        .map(|m| (m.mistake.as_deref().unwrap_or(&m.cause), m.count))
                        .collect();
                    QuantityBar::new(&q.quantity, q.right, q.wrong, q.unanswered, mistakes)
                })
                .collect();
            let mistakes = Mistakes { bars };
            imucal_bridge::canvas::draw(canvas, pixel_ratio, |area| {
                imucal_plot::draw_mistakes(area, &mistakes, lang)
            })
        }
        other => Err(bad_argument("figure", format!("{other:?} is not \"scores\" or \"mistakes\""))),
    }
}
