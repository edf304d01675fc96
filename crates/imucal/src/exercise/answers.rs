//! A class's answers ([`StudentAnswers`]), read from the answers file a teacher collects
//! ([`answers_csv`]: `student,K_x,…`, one row per student) or from the results the students
//! downloaded from the page ([`answers_results`]: `{type: "imucal-exercise-result", …}`).
//! Every problem is an [`AnswersError`] that names the row (the file's line, counted from 1
//! with the header) or the result file.

use std::collections::BTreeMap;

use crate::exercise::json::Json;
use crate::exercise::spec::Exercise;

crate::messages! {
    /// What is wrong with a class's answers, naming the row or the file.
    #[derive(Debug, Clone, PartialEq)]
    pub enum AnswersError about Exercise impl Error {
        /// No header, or one whose first column is not `student`.
        Header => "answers.header",
            en: "the answers file must start with the header student,K_x,… (the quantities' names): its first column is not \"student\"",
            zh: "答案文件的第一行应为表头 student,K_x,…（各量的名称）：第一列不是 \"student\"";
        /// A column the exercise does not ask for.
        Column { column: String, exercise: String, list: String } => "answers.column",
            let (unknown, id) = (column, exercise);
            en: "the answers file has a column {unknown:?}, which the exercise {id} does not ask for; its quantities are {list}",
            zh: "答案文件中的列 {unknown:?} 不是练习 {id} 要求的量；应为 {list}",
            params { "column" => column.as_str() };
        /// A column named twice in the header.
        ColumnTwice { column: String } => "answers.column_twice",
            en: "the answers file's header names the column {column:?} twice: keep one",
            zh: "答案文件的表头中列 {column:?} 出现了两次：请只保留一列";
        /// A row with more or fewer cells than the header.
        Cells { row: usize, found: usize, expected: usize } => "answers.cells",
            en: "row {row} of the answers file has {found} cells, the header {expected}: a column is missing or one too many (an unanswered quantity is an empty cell between two commas)",
            zh: "答案文件第 {row} 行有 {found} 个单元格，表头有 {expected} 个：缺少一列或多了一列（未作答的量请留空单元格，两个逗号之间不填）";
        /// A row without a student id.
        NoStudent { row: usize } => "answers.no_student",
            en: "row {row} of the answers file has no student id: fill in the first column",
            zh: "答案文件第 {row} 行没有学号：请填写第一列";
        /// The same student in two rows.
        Twice { student: String, row: usize, first: usize } => "answers.twice",
            en: "row {row} of the answers file is the student {student:?} again (first in row {first}): keep one row per student",
            zh: "答案文件第 {row} 行的学生 {student:?} 重复出现（首次出现在第 {first} 行）：每位学生只保留一行";
        /// A cell that is not a number.
        NotANumber { row: usize, column: String, text: String } => "answers.not_a_number",
            en: "row {row} of the answers file has {text:?} in the column {column}, which is not a number: write numbers with a decimal point (0.9912, -1.2e-3) and leave an unanswered cell empty",
            zh: "答案文件第 {row} 行 {column} 列的 {text:?} 不是数字：请用小数点书写数字（0.9912、-1.2e-3），未作答的单元格请留空";
        /// A result file that is not the page's result.
        NotAResult { file: String } => "answers.not_a_result",
            en: "{file} is not a result downloaded from an exercise page: expected {{\"type\": \"imucal-exercise-result\", \"student\", \"answers\", …}}",
            zh: "{file} 不是从练习页面下载的结果：应为 {{\"type\": \"imucal-exercise-result\", \"student\", \"answers\", …}}";
        /// A result of another exercise.
        OtherExercise { file: String, found: String, exercise: String } => "answers.other_exercise",
            en: "{file} is a result of the exercise {found:?}, not of {exercise:?}: open the teacher's view of that exercise",
            zh: "{file} 是练习 {found:?} 的结果，而不是 {exercise:?} 的：请打开该练习的教师视图";
        /// The same student in two result files.
        TwiceInFiles { student: String, file: String, first: String } => "answers.twice_in_files",
            en: "{file} is the student {student:?} again (first in {first}): keep one result per student",
            zh: "{file} 中的学生 {student:?} 重复出现（首次出现在 {first}）：每位学生只保留一份结果";
        /// An empty class.
        Empty => "answers.empty",
            en: "the answers hold no student: one row per student under the header student,K_x,…",
            zh: "答案中没有学生：请在表头 student,K_x,… 下每位学生写一行";
    }
}

/// One student's answers, and where they were read.
#[derive(Debug, Clone, PartialEq)]
pub struct StudentAnswers {
    /// The student id, without surrounding white space.
    pub student: String,
    /// The answers file's line (counted from 1, the header being line 1), or the result's
    /// index among the files (from 1).
    pub row: usize,
    /// Quantity name → the answer as given.
    pub answers: BTreeMap<String, String>,
}

/// The cells of one CSV line (RFC 4180: a cell in double quotes may hold commas, and `""`
/// is a quote), each without surrounding white space.
fn cells(line: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut cell = String::new();
    let mut quoted = false;
    let mut chars = line.chars().peekable();
    while let Some(c) = chars.next() {
        match (c, quoted) {
            ('"', true) if chars.peek() == Some(&'"') => {
                cell.push('"');
                chars.next();
            }
            ('"', _) => quoted = !quoted,
            (',', false) => out.push(std::mem::take(&mut cell).trim().to_string()),
            _ => cell.push(c),
        }
    }
    out.push(cell.trim().to_string());
    out
}

/// The first row of `row` for a student seen before, by id.
fn first_seen(seen: &mut BTreeMap<String, usize>, student: &str, row: usize) -> Option<usize> {
    match seen.get(student) {
        Some(&first) => Some(first),
        None => {
            seen.insert(student.to_string(), row);
            None
        }
    }
}

/// The answers file: a header `student,K_x,…` (any of the exercise's quantities, in any
/// order), then one row per student; blank lines are skipped, an empty cell is no answer,
/// every other cell must be a number.
pub fn answers_csv(text: &str, exercise: &Exercise) -> Result<Vec<StudentAnswers>, AnswersError> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut lines = text.lines().enumerate().filter(|(_, l)| !l.trim().is_empty());
    let header = lines.next().map(|(_, l)| cells(l)).unwrap_or_default();
    if header.first().map(String::as_str) != Some("student") {
        return Err(AnswersError::Header);
    }
    let columns = &header[1..];
    for (i, column) in columns.iter().enumerate() {
        if exercise.quantity(column).is_none() {
            let names: Vec<&str> = exercise.quantities.iter().map(|q| q.name.as_str()).collect();
            let (column, id, list) = (column.clone(), exercise.id.clone(), names.join(", "));
            return Err(AnswersError::Column { column, exercise: id, list });
        }
        if columns[..i].contains(column) {
            return Err(AnswersError::ColumnTwice { column: column.clone() });
        }
    }
    let mut seen = BTreeMap::new();
    let mut out = Vec::new();
    for (index, line) in lines {
        let row = index + 1;
        let cells = cells(line);
        if cells.len() != header.len() {
            return Err(AnswersError::Cells { row, found: cells.len(), expected: header.len() });
        }
        let student = cells[0].clone();
        if student.is_empty() {
            return Err(AnswersError::NoStudent { row });
        }
        if let Some(first) = first_seen(&mut seen, &student, row) {
            return Err(AnswersError::Twice { student, row, first });
        }
        let mut answers = BTreeMap::new();
        for (column, text) in columns.iter().zip(&cells[1..]) {
            if !text.is_empty() && !text.parse::<f64>().is_ok_and(f64::is_finite) {
                return Err(AnswersError::NotANumber { row, column: column.clone(), text: text.clone() });
            }
            answers.insert(column.clone(), text.clone());
        }
        out.push(StudentAnswers { student, row, answers });
    }
    if out.is_empty() {
        return Err(AnswersError::Empty);
    }
    Ok(out)
}

/// One result the page downloaded: `{type: "imucal-exercise-result", exercise, student,
/// answers: {quantity: text}, …}`; only the answers are read (they are graded again).
fn result(
    value: &Json,
    file: &str,
    exercise: &Exercise,
) -> Result<(String, BTreeMap<String, String>), AnswersError> {
    let not_a_result = || AnswersError::NotAResult { file: file.to_string() };
    if value.get("type") != Some(&Json::String("imucal-exercise-result".into())) {
        return Err(not_a_result());
    }
    let student = match value.get("student") {
        Some(Json::String(s)) if !s.trim().is_empty() => s.trim().to_string(),
        _ => return Err(not_a_result()),
    };
    match value.get("exercise") {
        Some(Json::String(found)) if *found == exercise.id => {}
        Some(Json::String(found)) => {
            let (file, found, exercise) = (file.to_string(), found.clone(), exercise.id.clone());
            return Err(AnswersError::OtherExercise { file, found, exercise });
        }
        _ => return Err(not_a_result()),
    }
    let Some(Json::Object(members)) = value.get("answers") else { return Err(not_a_result()) };
    let mut answers = BTreeMap::new();
    for (name, text) in members {
        let text = match text {
            Json::String(t) => t.clone(),
            Json::Number(x) => format!("{x}"),
            Json::Null => String::new(),
            _ => return Err(not_a_result()),
        };
        if exercise.quantity(name).is_some() {
            answers.insert(name.clone(), text);
        }
    }
    Ok((student, answers))
}

/// The results students downloaded, one per file (`(file name, JSON)`) or a list of them in
/// one file; a student in two results is refused. An answer as the student typed it is kept
/// as it is: a text that is not a number gets its verdict, as on the student's page.
pub fn answers_results(
    files: &[(String, Json)],
    exercise: &Exercise,
) -> Result<Vec<StudentAnswers>, AnswersError> {
    let mut seen: BTreeMap<String, usize> = BTreeMap::new();
    let mut names = Vec::new();
    let mut out = Vec::new();
    for (name, value) in files {
        let items: Vec<(String, &Json)> = match value {
            Json::Array(items) => {
                items.iter().enumerate().map(|(i, v)| (format!("{name}[{i}]"), v)).collect()
            }
            v => vec![(name.clone(), v)],
        };
        for (file, value) in items {
            let (student, answers) = result(value, &file, exercise)?;
            let row = out.len() + 1;
            if let Some(first) = first_seen(&mut seen, &student, row) {
                let first = names.get(first - 1).cloned().unwrap_or_default();
                return Err(AnswersError::TwiceInFiles { student, file, first });
            }
            names.push(file);
            out.push(StudentAnswers { student, row, answers });
        }
    }
    if out.is_empty() {
        return Err(AnswersError::Empty);
    }
    Ok(out)
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use super::*;
    use crate::exercise::tests::builtin_exercise;
    use crate::lang::Bilingual;

    #[test]
    fn a_class_file_is_read_with_its_rows() {
        let text = "\u{feff}student,K_x,\"b_x\"\n\n s1 ,0.99,\n\"s,2\",1e0,-0.1\n";
        let read = answers_csv(text, &builtin_exercise("acc-basic")).unwrap();
        assert_eq!(read.len(), 2);
        assert_eq!((read[0].student.as_str(), read[0].row), ("s1", 3));
        assert_eq!(read[0].answers["b_x"], "");
        assert_eq!(
            (read[1].student.as_str(), read[1].row, read[1].answers["b_x"].as_str()),
            ("s,2", 4, "-0.1")
        );
    }

    #[test]
    fn a_bad_class_file_names_the_row_in_both_languages() {
        let cases = [
            ("name,K_x\na,1\n", "answers.header", "first column", "第一列"),
            ("student,K_q\na,1\n", "answers.column", "\"K_q\"", "\"K_q\""),
            ("student,K_x,K_x\na,1,1\n", "answers.column_twice", "\"K_x\" twice", "两次"),
            (
                "student,K_x,b_x\na,1,0\nb,1\n",
                "answers.cells",
                "row 3 of the answers file has 2 cells, the header 3",
                "第 3 行有 2 个单元格",
            ),
            ("student,K_x\na,1\n,1\n", "answers.no_student", "row 3", "第 3 行"),
            (
                "student,K_x\na,1\nb,1\n\na,2\n",
                "answers.twice",
                "row 5 of the answers file is the student \"a\" again (first in row 2)",
                "第 5 行的学生 \"a\" 重复出现（首次出现在第 2 行）",
            ),
            ("student,K_x\na,1\nb,0,99\n", "answers.cells", "row 3", "第 3 行"),
            (
                "student,K_x\na,1\nb,abc\n",
                "answers.not_a_number",
                "row 3 of the answers file has \"abc\" in the column K_x",
                "第 3 行 K_x 列的 \"abc\" 不是数字",
            ),
            ("student,K_x\n", "answers.empty", "no student", "没有学生"),
        ];
        for (text, code, en, zh) in cases {
            let e = answers_csv(text, &builtin_exercise("acc-basic")).unwrap_err();
            assert_eq!(e.code(), code, "{text}");
            assert!(e.to_string().contains(en), "{e}");
            assert!(e.zh().contains(zh), "{}", e.zh());
        }
    }

    #[test]
    fn downloaded_results_are_read_and_checked() {
        let one: Json = serde_json::from_str(
            r#"{"type": "imucal-exercise-result", "exercise": "acc-basic", "student": " s1 ",
                "answers": {"K_x": "0.99", "b_x": "abc", "nonsense": "1"}, "score": 7, "total": 7}"#,
        )
        .unwrap();
        let list = Json::Array(vec![one.clone()]);
        let read =
            answers_results(&[("a.json".into(), one.clone())], &builtin_exercise("acc-basic")).unwrap();
        assert_eq!(read[0].student, "s1");
        // The text as typed is kept; a quantity the exercise does not ask is dropped.
        assert_eq!(read[0].answers.len(), 2);
        assert_eq!(read[0].answers["b_x"], "abc");
        let e = answers_results(
            &[("a.json".into(), one), ("b.json".into(), list)],
            &builtin_exercise("acc-basic"),
        )
        .unwrap_err();
        assert_eq!(
            e.to_string(),
            "b.json[0] is the student \"s1\" again (first in a.json): keep one result per student"
        );
        let other: Json = serde_json::from_str(
            r#"{"type": "imucal-exercise-result", "exercise": "mag-design", "student": "s", "answers": {}}"#,
        )
        .unwrap();
        let e = answers_results(&[("m.json".into(), other)], &builtin_exercise("acc-basic")).unwrap_err();
        assert_eq!(e.code(), "answers.other_exercise");
        let e =
            answers_results(&[("x.json".into(), Json::Null)], &builtin_exercise("acc-basic")).unwrap_err();
        assert!(e.zh().starts_with("x.json 不是从练习页面下载的结果"), "{}", e.zh());
    }
}
