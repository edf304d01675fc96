//! A class's results at a glance ([`ClassReport`]): every student's grade, the score
//! histogram, per quantity how many got it right and which named mistakes were made how
//! often, and the students whose answers are another student's (a copy); with the grades
//! as the CSV files Moodle's and Canvas's gradebook imports read ([`moodle_csv`],
//! [`canvas_csv`]).
//!
//! # Copies
//! Each student has their own data, so their right answers are theirs alone. A student is
//! flagged as a copy of another when at least [`copy_threshold`] of their answers (half the
//! quantities, and at least two) fit the other student's data (within the tolerance of the
//! other's right value) or equal the other's answers (within the tolerance), and more of
//! them do so than fit the student's own data. The other student is the one with the most
//! such answers (the first in the file on a tie). A student whose answers are right for
//! their own data is never flagged; two students who handed in the same wrong answers are
//! both flagged, each naming the other. The check is O(students² × quantities) number
//! comparisons, no fit. With a course file every student has the same data, so only equal
//! wrong answers can flag.

use serde::Serialize;
use ts_rs::TS;

use crate::exercise::answers::StudentAnswers;
use crate::exercise::data::{ExerciseRunError, StudentData};
use crate::exercise::grade::{expected, expected_for, grade_with, Cause, Expected, Grade};
use crate::exercise::spec::{DataSource, Exercise};

/// One student's line of the class.
#[derive(Debug, Clone, Serialize, TS)]
pub struct StudentReport {
    /// The row of the answers file (or the result's index), from 1.
    pub row: usize,
    #[serde(flatten)]
    pub grade: Grade,
    /// The flagged copy, if any.
    pub copy: Option<Copy>,
}

/// Why a student is flagged as a copy.
#[derive(Debug, Clone, PartialEq, Serialize, TS)]
pub struct Copy {
    /// The student whose data or answers theirs fit.
    pub of: String,
    /// That student's row.
    pub of_row: usize,
    /// How many of the answers fit the other student's data or answers.
    pub matches: usize,
    /// How many fit the student's own data (the score).
    pub own: usize,
}

/// How often a named mistake was made on one quantity.
#[derive(Debug, Clone, PartialEq, Serialize, TS)]
pub struct MistakeCount {
    pub cause: Cause,
    /// The exercise's own mistake's id (`cause` is `exercise`).
    pub mistake: Option<String>,
    pub count: usize,
}

impl MistakeCount {
    /// Its name: the exercise's own mistake's id, or the built-in cause's.
    pub fn name(&self) -> &str {
        self.mistake.as_deref().unwrap_or(self.cause.id())
    }
}

/// One quantity over the class.
#[derive(Debug, Clone, PartialEq, Serialize, TS)]
pub struct QuantitySummary {
    pub quantity: String,
    pub right: usize,
    /// Wrong answers (a number, but not the right one; named mistakes included).
    pub wrong: usize,
    /// Empty, or not a number.
    pub unanswered: usize,
    /// The named mistakes among the wrong answers, the most frequent first.
    pub mistakes: Vec<MistakeCount>,
}

/// The class's results: what `calib exercise grade --json` prints, the report's page and
/// the teacher's view show.
#[derive(Debug, Clone, Serialize, TS)]
pub struct ClassReport {
    pub exercise: String,
    /// The quantities asked, in the exercise's order.
    pub quantities: Vec<String>,
    /// The number of quantities (the highest score).
    pub total: usize,
    pub students: Vec<StudentReport>,
    /// `histogram[s]`: how many students scored `s`, for `s` from 0 to `total`.
    pub histogram: Vec<usize>,
    /// The mean score.
    pub mean: f64,
    pub per_quantity: Vec<QuantitySummary>,
    /// The flagged students' names, in the answers' order.
    pub copies: Vec<String>,
}

/// The answers needed to flag a copy for an exercise of `total` quantities: half of them,
/// rounded up, and at least two.
pub fn copy_threshold(total: usize) -> usize {
    total.div_ceil(2).max(2)
}

/// How many of `a`'s numeric answers are within their tolerance of `values` (one per
/// quantity, in the exercise's order; `None` where there is none).
fn fits(a: &Grade, values: impl Iterator<Item = Option<f64>>) -> usize {
    a.answers
        .iter()
        .zip(values)
        .filter(|(v, other)| match (v.value, other) {
            (Some(x), Some(y)) => (x - y).abs() <= v.tolerance,
            _ => false,
        })
        .count()
}

fn copy_of(i: usize, graded: &[(usize, Grade)], threshold: usize) -> Option<Copy> {
    let (_, a) = &graded[i];
    let own = a.score;
    let mut best: Option<Copy> = None;
    for (j, (row, b)) in graded.iter().enumerate() {
        if j == i {
            continue;
        }
        let data = fits(a, b.answers.iter().map(|v| Some(v.expected)));
        let answers = fits(a, b.answers.iter().map(|v| v.value));
        let matches = data.max(answers);
        if matches >= threshold && matches > own && best.as_ref().is_none_or(|c| matches > c.matches) {
            best = Some(Copy { of: b.student.clone(), of_row: *row, matches, own });
        }
    }
    best
}

fn summary(exercise: &Exercise, grades: &[&Grade]) -> Vec<QuantitySummary> {
    exercise
        .quantities
        .iter()
        .enumerate()
        .map(|(k, q)| {
            let verdicts: Vec<_> = grades.iter().filter_map(|g| g.answers.get(k)).collect();
            let right = verdicts.iter().filter(|v| v.correct).count();
            let unanswered = verdicts.iter().filter(|v| v.value.is_none()).count();
            let mut mistakes: Vec<MistakeCount> = Vec::new();
            for v in verdicts.iter().filter(|v| v.cause.is_some()) {
                let (cause, mistake) = (v.cause.unwrap_or(Cause::Exercise), v.mistake.clone());
                match mistakes.iter_mut().find(|m| m.cause == cause && m.mistake == mistake) {
                    Some(m) => m.count += 1,
                    None => mistakes.push(MistakeCount { cause, mistake, count: 1 }),
                }
            }
            mistakes.sort_by_key(|m| std::cmp::Reverse(m.count));
            QuantitySummary {
                quantity: q.name.clone(),
                right,
                wrong: verdicts.len() - right - unanswered,
                unanswered,
                mistakes,
            }
        })
        .collect()
}

impl ClassReport {
    /// The report of a class's grades, each with its row (the order is kept).
    pub fn new(exercise: &Exercise, graded: Vec<(usize, Grade)>) -> ClassReport {
        let total = exercise.quantities.len();
        let threshold = copy_threshold(total);
        let copies: Vec<Option<Copy>> = (0..graded.len()).map(|i| copy_of(i, &graded, threshold)).collect();
        let mut histogram = vec![0; total + 1];
        for (_, g) in &graded {
            if let Some(h) = histogram.get_mut(g.score) {
                *h += 1;
            }
        }
        let grades: Vec<&Grade> = graded.iter().map(|(_, g)| g).collect();
        let per_quantity = summary(exercise, &grades);
        let mean = if graded.is_empty() {
            0.0
        } else {
            graded.iter().map(|(_, g)| g.score as f64).sum::<f64>() / graded.len() as f64
        };
        let students: Vec<StudentReport> = graded
            .into_iter()
            .zip(copies)
            .map(|((row, grade), copy)| StudentReport { row, grade, copy })
            .collect();
        let copies = students.iter().filter(|s| s.copy.is_some()).map(|s| s.grade.student.clone()).collect();
        ClassReport {
            exercise: exercise.id.clone(),
            quantities: exercise.quantities.iter().map(|q| q.name.clone()).collect(),
            total,
            students,
            histogram,
            mean,
            per_quantity,
            copies,
        }
    }
}

/// Grades each student's answers against their data (`data_for(student id)`: the
/// simulator's [`crate::exercise::student_data`], or [`crate::exercise::course_data`]), and
/// reports the class. With a course file the lab's values are computed once: every student
/// has the same data.
pub fn grade_class(
    exercise: &Exercise,
    answers: &[StudentAnswers],
    data_for: impl Fn(&str) -> Result<StudentData, ExerciseRunError> + Sync,
) -> Result<ClassReport, ExerciseRunError> {
    let mut data_for = &data_for;
    let grades = if matches!(exercise.data, DataSource::Course { .. }) {
        let mut shared = None;
        answers.iter().map(|a| grade_student(exercise, a, &mut data_for, &mut shared)).collect()
    } else {
        // Each student's own data: the students are independent, spread over the cores.
        crate::par::map_each(answers, |a| grade_student(exercise, a, &mut &data_for, &mut None))
    };
    let graded = answers.iter().zip(grades).map(|(a, g)| g.map(|g| (a.row, g))).collect::<Result<_, _>>()?;
    Ok(ClassReport::new(exercise, graded))
}

/// One student of [`grade_class`]; `shared` keeps a course file's values between students.
pub fn grade_student(
    exercise: &Exercise,
    answers: &StudentAnswers,
    data_for: &mut impl FnMut(&str) -> Result<StudentData, ExerciseRunError>,
    shared: &mut Option<Expected>,
) -> Result<Grade, ExerciseRunError> {
    let data = data_for(&answers.student)?;
    let course = matches!(exercise.data, DataSource::Course { .. });
    let own;
    let values = match shared {
        Some(values) if course => &*values,
        _ => {
            own = if course {
                expected(exercise, &data)?
            } else {
                expected_for(exercise, &data, &answers.answers)?
            };
            if course {
                &*shared.insert(own)
            } else {
                &own
            }
        }
    };
    Ok(grade_with(exercise, &data, values, &answers.answers))
}

/// One CSV cell, quoted when it holds a comma, a quote or a line break (RFC 4180).
fn csv_cell(text: &str) -> String {
    if text.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", text.replace('"', "\"\""))
    } else {
        text.to_string()
    }
}

fn csv_line(cells: &[&str]) -> String {
    let cells: Vec<String> = cells.iter().map(|c| csv_cell(c)).collect();
    cells.join(",") + "\r\n"
}

/// The grades for Moodle's "Import grades from CSV" (Grade administration → Import → CSV
/// file): a column `ID number` holding the student id, to map to the user field
/// `useridnumber` ("Identify user by": Map from "ID number", Map to "ID number"), and one
/// column named for the grade item, the exercise's id, holding the score (out of the
/// exercise's number of quantities: set the grade item's maximum to that).
pub fn moodle_csv(report: &ClassReport) -> String {
    let mut out = csv_line(&["ID number", &report.exercise]);
    for s in &report.students {
        out += &csv_line(&[&s.grade.student, &s.grade.score.to_string()]);
    }
    out
}

/// The grades for Canvas's gradebook import (Grades → Import): the export's leading columns
/// `Student`, `ID`, `SIS User ID`, `SIS Login ID`, `Section`, then one assignment column
/// named for the exercise, and under the header the `Points Possible` row with the
/// exercise's number of quantities. The student id is written as the SIS User ID (and as
/// the name, which Canvas does not match on); `ID`, `SIS Login ID` and `Section` are left
/// empty, as Canvas needs one identifier only.
pub fn canvas_csv(report: &ClassReport) -> String {
    let mut out = csv_line(&["Student", "ID", "SIS User ID", "SIS Login ID", "Section", &report.exercise]);
    out += &csv_line(&["    Points Possible", "", "", "", "", &report.total.to_string()]);
    for s in &report.students {
        out += &csv_line(&[&s.grade.student, "", &s.grade.student, "", "", &s.grade.score.to_string()]);
    }
    out
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use std::collections::BTreeMap;

    use super::*;
    use crate::exercise::student_data;
    use crate::exercise::tests::builtin_exercise;

    fn right(ex: &Exercise, student: &str) -> BTreeMap<String, f64> {
        expected(ex, &student_data(ex, student).unwrap()).unwrap().values
    }

    fn row(student: &str, row: usize, values: &BTreeMap<String, f64>, ex: &Exercise) -> StudentAnswers {
        let answers = ex
            .quantities
            .iter()
            .filter_map(|q| Some((q.name.clone(), format!("{}", values.get(&q.name)?))))
            .collect();
        StudentAnswers { student: student.to_string(), row, answers }
    }

    /// s1 right; s2 hands in s1's values (their data differ); s3 and s4 the same wrong
    /// answers; s5 the sign of b wrong; s6 nothing.
    fn class() -> (Exercise, ClassReport) {
        let ex = builtin_exercise("acc-basic");
        let s1 = right(&ex, "s1");
        let mut sign = right(&ex, "s5");
        for axis in ["b_x", "b_y", "b_z"] {
            sign.insert(axis.into(), -sign[axis]);
        }
        let junk: BTreeMap<String, f64> = ex.quantities.iter().map(|q| (q.name.clone(), 0.5)).collect();
        let answers = vec![
            row("s1", 2, &s1, &ex),
            row("s2", 3, &s1, &ex),
            row("s3", 4, &junk, &ex),
            row("s4", 5, &junk, &ex),
            row("s5", 6, &sign, &ex),
            StudentAnswers { student: "s6".into(), row: 7, answers: BTreeMap::new() },
        ];
        let report = grade_class(&ex, &answers, |s| student_data(&ex, s)).unwrap();
        (ex, report)
    }

    #[test]
    fn a_class_is_counted_and_its_copies_flagged() {
        let (ex, r) = class();
        let total = ex.quantities.len();
        assert_eq!((r.total, r.students.len()), (total, 6));
        let scores: Vec<usize> = r.students.iter().map(|s| s.grade.score).collect();
        // s2's data are near s1's: one of s1's values may happen to fit them too.
        let own = scores[1];
        assert!(own < copy_threshold(total), "{scores:?}");
        assert_eq!(scores, [total, own, 0, 0, total - 3, 0]);
        let mut histogram = vec![0; total + 1];
        for s in &scores {
            histogram[*s] += 1;
        }
        assert_eq!(r.histogram, histogram);
        assert_eq!(histogram[0] + histogram[total - 3] + histogram[total], 6 - usize::from(own > 0));
        assert!((r.mean - (2 * total - 3 + own) as f64 / 6.0).abs() < 1e-12);
        // s2's answers fit s1's data, not their own; s3 and s4 handed in the same answers.
        assert_eq!(r.copies, ["s2", "s3", "s4"]);
        assert_eq!(r.students[1].copy, Some(Copy { of: "s1".into(), of_row: 2, matches: total, own }));
        assert_eq!(r.students[2].copy.as_ref().unwrap().of, "s4");
        assert_eq!(r.students[3].copy.as_ref().unwrap().of, "s3");
        assert!(r.students[0].copy.is_none() && r.students[4].copy.is_none() && r.students[5].copy.is_none());
        for q in &r.per_quantity {
            let bias = q.quantity.starts_with('b');
            let s2 = usize::from(
                r.students[1].grade.answers.iter().any(|v| v.quantity == q.quantity && v.correct),
            );
            assert_eq!(q.right, (if bias { 1 } else { 2 }) + s2, "{q:?}");
            assert_eq!((q.right + q.wrong, q.unanswered), (5, 1), "{q:?}");
            let want = if bias {
                vec![MistakeCount { cause: Cause::Sign, mistake: None, count: 1 }]
            } else {
                vec![]
            };
            assert_eq!(q.mistakes, want, "{q:?}");
        }
    }

    #[test]
    fn a_right_class_has_no_copies() {
        let ex = builtin_exercise("acc-basic");
        let answers: Vec<StudentAnswers> =
            (0..8).map(|i| row(&format!("r{i}"), i + 2, &right(&ex, &format!("r{i}")), &ex)).collect();
        let r = grade_class(&ex, &answers, |s| student_data(&ex, s)).unwrap();
        assert!(r.copies.is_empty());
        assert_eq!(r.histogram[ex.quantities.len()], 8);
    }

    #[test]
    fn the_gradebooks_have_the_platforms_columns() {
        let (ex, r) = class();
        let moodle = moodle_csv(&r);
        let lines: Vec<&str> = moodle.lines().collect();
        assert_eq!(lines[0], "ID number,acc-basic");
        assert_eq!(lines[1], format!("s1,{}", ex.quantities.len()));
        assert_eq!(lines.len(), 7);
        let canvas = canvas_csv(&r);
        let lines: Vec<&str> = canvas.lines().collect();
        assert_eq!(lines[0], "Student,ID,SIS User ID,SIS Login ID,Section,acc-basic");
        assert_eq!(lines[1], format!("    Points Possible,,,,,{}", ex.quantities.len()));
        assert_eq!(lines[3], format!("s2,,s2,,,{}", r.students[1].grade.score));
        assert!(canvas.ends_with("\r\n"));
        assert_eq!(csv_cell("a,\"b\""), "\"a,\"\"b\"\"\"");
    }
}
